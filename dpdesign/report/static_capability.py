"""The quasi-static DP capability report (:mod:`dpdesign.allocation.static_capability`): the
document (JSON), the table (CSV), the Markdown section and the figures, each a separate function:

* :func:`capability_document` -- every number of the analysis (the ``--json`` output and
  ``capability.json``);
* :func:`capability_csv` -- one row per failure case and direction;
* :func:`render_static_capability` -- the Markdown: what was computed and from what, the limiting
  wind speed and Beaufort number per direction and case, and the statement that it is not a class
  approval;
* :func:`fig_polar` -- the DP capability plot: the limiting wind speed (m/s, radial from 0) per
  direction, one curve per failure case, the Beaufort wind speeds as rings;
* :func:`fig_utilisation` -- the thrust utilisation of every thruster at the limit, per case;
* :func:`fig_static_vs_dynamic` -- the static envelope and a time-domain campaign's envelope
  (each design), on one polar figure.
"""

from __future__ import annotations

import numpy as np

from dpdesign.allocation.static_capability import StaticCapability
from dpdesign.core.plotting import png_bytes, pyplot
from dpdesign.modelling.beaufort import BeaufortTable

#: what the report says of its standing
NOT_CLASS_APPROVAL = ("This is a quasi-static analysis in the style of DNV-ST-0111 levels 1 and 2 (mean loads "
                      "balanced against the available thrust, no dynamics); it is not a class approval and not "
                      "a DNV DP capability number.")


def _binding(p) -> str:
    if not p.binding:
        return "-"
    return f"{p.binding_kind}: " + ", ".join(p.binding)


def capability_document(cap: StaticCapability, table: BeaufortTable) -> dict:
    """Every number of the analysis: ``{"cases": [{"name", "failed", "points": [{"direction_deg",
    "wind_speed_m_s", "beaufort", "binding", ...}]}], ...}`` (the keys named stay)."""
    return {
        "schema": "dpdesign.static-capability/1", "vessel": cap.vessel, "beaufort_table": cap.table,
        "margin": cap.margin, "loads": list(cap.loads), "wind_tol_m_s": cap.wind_tol_m_s,
        "alignment_deg": {"wind": cap.alignment.wind_deg, "current": cap.alignment.current_deg,
                          "waves": cap.alignment.waves_deg},
        "polygon_radius_loss_bound": cap.polygon_loss_bound,
        "beaufort": [{"beaufort": r.beaufort, "wind_speed_m_s": r.wind_speed_m_s, "Hs_m": r.Hs_m, "Tp_s": r.Tp_s,
                      "current_m_s": r.current_m_s} for r in table.rows],
        "cases": [{"name": c.name, "failed": list(c.failed), "points": [
            {"direction_deg": p.direction_deg, "wind_speed_m_s": p.wind_speed_m_s, "beaufort": p.beaufort,
             "binding": _binding(p), "binding_thrusters": list(p.binding), "binding_kind": p.binding_kind,
             "at_top": p.at_top, "scale": p.scale, "utilisation": p.utilisation, "load_N": list(p.load_N),
             "sea_at_limit": dict(zip(("Hs_m", "Tp_s", "current_m_s"), table.sea_at(p.wind_speed_m_s)))}
            for p in c.points]} for c in cap.cases]}


def capability_rows(cap: StaticCapability) -> list[dict]:
    """One flat row per case and direction (the CSV's columns, for Parquet)."""
    out = []
    for c in cap.cases:
        for p in c.points:
            out.append({"case": c.name, "direction_deg": p.direction_deg, "wind_speed_m_s": p.wind_speed_m_s,
                        "beaufort": -1 if p.beaufort is None else int(p.beaufort), "at_top": bool(p.at_top),
                        "binding": _binding(p), "scale": p.scale,
                        **{f"util_{n}": float(u) for n, u in p.utilisation.items()}})
    return out


def capability_csv(cap: StaticCapability) -> str:
    names = list(cap.cases[0].points[0].utilisation) if cap.cases and cap.cases[0].points else []
    lines = ["case,direction_deg,wind_speed_m_s,beaufort,at_top,binding," + ",".join(f"util_{n}" for n in names)]
    for c in cap.cases:
        for p in c.points:
            b = "" if p.beaufort is None else str(p.beaufort)
            util = ",".join("" if not np.isfinite(p.utilisation[n]) else f"{p.utilisation[n]:.4f}" for n in names)
            lines.append(f"{c.name},{p.direction_deg:g},{p.wind_speed_m_s:.3f},{b},{str(p.at_top).lower()},"
                         f"\"{_binding(p)}\",{util}")
    return "\n".join(lines) + "\n"


def render_static_capability(cap: StaticCapability, table: BeaufortTable, figures: dict[str, str],
                             level: int = 2, title: str | None = None) -> str:
    """Markdown; ``figures``: role (``polar``, ``utilisation``, ``static_vs_dynamic``) -> file name."""
    h = "#" * level
    L = [f"{h} {title or f'Quasi-static DP capability: {cap.vessel}'}", ""]
    loads = ", ".join(cap.loads)
    missing = [x for x in ("wind", "current", "wave drift") if x not in cap.loads]
    L.append(f"Per environment direction (coming from, relative to the bow, heading held at 0), the largest "
             f"environment of the Beaufort table `{cap.table}` whose mean load ({loads}"
             + (f"; not included, the vessel has no table: {', '.join(missing)}" if missing else "")
             + ") the thrusters can balance, with their thrust caps, power limits, losses and sectors; wind, "
             "waves and current collinear" + ("" if cap.alignment == type(cap.alignment)() else
                                             f" (offsets {cap.alignment})") +
             (f"; dynamic allowance: the thrusters must balance {1 + cap.margin:g} times the mean load"
              if cap.margin else "; no dynamic allowance (margin 0)") +
             f". The thrust domains are polygons inscribed in each device's thrust disc (at most "
             f"{100 * (1 - cap.polygon_loss_bound):.2f} % of the radius lost), so each limit is on the safe "
             f"side; wind speed to {cap.wind_tol_m_s:g} m/s.")
    L.append("")
    L.append(NOT_CLASS_APPROVAL)
    L.append("")
    for role in ("polar", "utilisation", "static_vs_dynamic"):
        if role in figures:
            L.append(f"![{role}]({figures[role]})")
            L.append("")
    names = [c.name for c in cap.cases]
    L.append("Limiting mean wind speed at 10 m (m/s) and the Beaufort number held, per case "
             "('>=': held at the table's strongest environment; 0: not even the current of the calmest row):")
    L.append("")
    L.append("| direction (deg) | " + " | ".join(names) + " |")
    L.append("|---|" + "---|" * len(names))
    for k, p0 in enumerate(cap.cases[0].points):
        cells = []
        for c in cap.cases:
            p = c.points[k]
            bf = "-" if p.beaufort is None else f"BF {p.beaufort}"
            cells.append(f"{'>= ' if p.at_top else ''}{p.wind_speed_m_s:.1f} ({bf})")
        L.append(f"| {p0.direction_deg:g} | " + " | ".join(cells) + " |")
    L.append("")
    L.append("What binds at the limit (devices at their largest thrust in the direction they push, or at a "
             "sector edge):")
    L.append("")
    for c in cap.cases:
        worst = min(c.points, key=lambda p: p.wind_speed_m_s)
        failed = f" (failed: {', '.join(c.failed)})" if c.failed else ""
        L.append(f"- {c.name}{failed}: weakest direction {worst.direction_deg:g} deg at "
                 f"{worst.wind_speed_m_s:.1f} m/s, {_binding(worst)}")
    L.append("")
    return "\n".join(L)


def _polar_axes(fig, sub=111):
    ax = fig.add_subplot(sub, projection="polar")
    ax.set_theta_zero_location("N")
    ax.set_theta_direction(-1)
    return ax


def _finish_polar(fig, ax, r_max: float, title: str) -> bytes:
    """Radial axis from 0, its tick labels in m/s (0 labelled), title, legend outside; the PNG."""
    from matplotlib.ticker import FuncFormatter

    ax.set_rmin(0.0)
    ax.set_rmax(r_max * 1.02)
    ticks = [t for t in ax.get_yticks() if 0.0 <= t <= r_max * 1.02]
    ax.set_rticks(sorted({0.0, *ticks}))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g} m/s"))
    ax.set_rlabel_position(135)
    ax.set_title(title, fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.05, 1.0), fontsize=8, frameon=False)
    return png_bytes(fig, bbox_tight=True)


def _close(a):
    return np.append(a, a[0])


def _beaufort_rings(ax, table: BeaufortTable, r_max: float) -> None:
    for r in table.rows:
        if 0 < r.wind_speed_m_s <= r_max:
            th = np.linspace(0, 2 * np.pi, 200)
            ax.plot(th, np.full(th.size, r.wind_speed_m_s), color="0.8", lw=0.5, zorder=0)
            ax.text(np.deg2rad(100), r.wind_speed_m_s, f"BF{r.beaufort}", fontsize=6, color="0.5")


def fig_polar(cap: StaticCapability, table: BeaufortTable) -> bytes:
    """The DP capability plot: limiting wind speed (m/s, radial from 0, Beaufort rings) per
    direction (deg, coming from; 0 = ahead, clockwise), one curve per failure case."""
    fig = pyplot().figure(figsize=(7.5, 6.5))
    ax = _polar_axes(fig)
    r_max = max(float(table.wind_speeds_m_s[-1]), 1.0)
    _beaufort_rings(ax, table, r_max)
    styles = ["-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1))]
    for k, c in enumerate(cap.cases):
        th = np.deg2rad([p.direction_deg for p in c.points])
        v = np.array([p.wind_speed_m_s for p in c.points])
        lab = c.name if not c.failed else f"{c.name} lost ({', '.join(c.failed)})"
        ax.plot(_close(th), _close(v), linestyle=styles[k % len(styles)], marker="o", ms=3, label=lab)
    return _finish_polar(fig, ax, r_max, f"{cap.vessel}: quasi-static DP capability\nlimiting mean wind speed at "
                         "10 m [m/s] vs environment direction [deg, coming from, 0 = ahead]")


def fig_utilisation(cap: StaticCapability) -> bytes:
    """Thrust utilisation of every thruster at each direction's limit, one panel per case."""
    n = len(cap.cases)
    fig, ax = pyplot().subplots(n, 1, figsize=(8, 2.4 * n + 0.6), sharex=True, squeeze=False)
    for k, c in enumerate(cap.cases):
        a = ax[k, 0]
        d = [p.direction_deg for p in c.points]
        for name in c.points[0].utilisation:
            u = np.array([p.utilisation[name] for p in c.points])
            if np.all(np.isnan(u)):
                continue
            a.plot(d, u, marker=".", lw=0.9, label=name)
        a.set_ylim(0.0, 1.05)
        a.set_ylabel("utilisation")
        a.set_title(c.name if not c.failed else f"{c.name} lost", fontsize=9)
        a.grid(True, lw=0.3)
    ax[-1, 0].set_xlabel("environment direction [deg, coming from]")
    ax[0, 0].legend(loc="lower left", bbox_to_anchor=(0.0, 1.15), ncol=3, fontsize=8, frameon=False)
    fig.suptitle(f"{cap.vessel}: thrust utilisation at the limit (|f| / (cap x efficiency))", fontsize=10)
    fig.tight_layout()
    return png_bytes(fig, bbox_tight=True)


def fig_static_vs_dynamic(cap: StaticCapability, table: BeaufortTable,
                          dynamic: dict[str, list[tuple[float, float]]]) -> bytes:
    """The static envelope of every case and, per design (``dynamic``: label -> [(direction_deg,
    limiting wind speed m/s)]), the time-domain campaign's envelope, on one polar plot."""
    fig = pyplot().figure(figsize=(7.5, 6.5))
    ax = _polar_axes(fig)
    r_max = max(float(table.wind_speeds_m_s[-1]), 1.0)
    _beaufort_rings(ax, table, r_max)
    for c in cap.cases:
        th = np.deg2rad([p.direction_deg for p in c.points])
        v = np.array([p.wind_speed_m_s for p in c.points])
        ax.plot(_close(th), _close(v), "-", lw=1.6, label=f"static: {c.name}")
    for lab, pts in dynamic.items():
        pts = sorted(pts, key=lambda x: x[0] % 360.0)
        th = np.deg2rad([x[0] for x in pts])
        v = np.array([x[1] for x in pts])
        ax.plot(_close(th) if len(pts) > 2 else th, _close(v) if len(pts) > 2 else v, "--", marker="s", ms=4,
                label=f"time domain: {lab}")
    return _finish_polar(fig, ax, r_max, f"{cap.vessel}: static (mean balance) vs time-domain capability\n"
                         "limiting mean wind speed [m/s] vs direction [deg, coming from]")
