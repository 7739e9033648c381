"""The capability summary of a campaign (a time-domain dynamic capability analysis): per design,
wave direction and seed, the largest significant wave height H_s of the sweep at which the
design holds the vessel (:class:`dpdesign.sim.campaign.Criteria`: footprint, heading, thrust
utilisation, saturation; a diverged or failed run does not hold) in that sea state and in every
lower one of the sweep; with several T_p, currents or winds in the sweep, the design must hold
in all of them.  A capability of 0 means that it does not hold even in the lowest H_s swept;
at the highest swept H_s the true limit may be higher (the table marks it ``>=``).

Over the seeds: median, minimum and maximum (the seed spread).  Compute
(:func:`capability`), render (:func:`render_capability_section`, :func:`capability_csv`) and plot
(:func:`capability_png`, a polar plot over the wave direction, designs overlaid) are separate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from dpdesign.core.plotting import png_bytes, pyplot
from dpdesign.sim.campaign import Criteria


@dataclass(frozen=True)
class SeedCapability:
    design: str
    direction_deg: float
    seed: int
    hs_limit_m: float          # largest H_s held (0: none)
    at_top: bool               # held at the highest H_s swept (the limit is at least that)


@dataclass(frozen=True)
class CapabilityRow:
    """One design and direction over the seeds."""

    design: str
    direction_deg: float
    median_m: float
    min_m: float
    max_m: float
    n_seeds: int
    at_top: bool               # every seed held at the highest H_s swept
    n_runs: int
    n_diverged: int
    n_failed: int
    n_lost: int = 0


@dataclass(frozen=True)
class Capability:
    criteria: Criteria
    hs_swept: tuple[float, ...]
    seeds: tuple[SeedCapability, ...]
    rows: tuple[CapabilityRow, ...]
    #: with a failure axis: per (design [failure case], direction) the largest position excursion of
    #: any run (m, the footprint metric after the failure, which happens when the analysis starts)
    excursions: dict[tuple[str, float], float] | None = None
    failure_cases: tuple[str, ...] = ()

    @property
    def designs(self) -> list[str]:
        return list(dict.fromkeys(r.design for r in self.rows))


def criteria_from_meta(meta: dict) -> Criteria:
    c = meta["criteria"]
    return Criteria(float(c["footprint_radius_m"]), float(c["thrust_utilisation"]),
                    None if c.get("heading_deg") is None else float(c["heading_deg"]),
                    None if c.get("saturated_fraction") is None else float(c["saturated_fraction"]),
                    None if c.get("lost_offset_m") is None else float(c["lost_offset_m"]))


def case_label(design: str, failure: str) -> str:
    """The curve of one design in one failure case (``design [case]``)."""
    return f"{design} [{failure}]"


def capability(rows: list[dict], criteria: Criteria) -> Capability:
    """The capability of every design, direction and seed, and its spread over seeds (module
    docstring).  With a failure axis (rows whose ``failure`` is not ``intact``) every design and
    failure case is a curve of its own, ``design [case]``, and the largest excursion per direction
    is kept."""
    cases = tuple(dict.fromkeys(str(r.get("failure") or "intact") for r in rows))
    excursions = None
    if cases != ("intact",):
        rows = [{**r, "design": case_label(r["design"], str(r.get("failure") or "intact"))} for r in rows]
        excursions = {}
        for r in rows:
            k = (r["design"], float(r["direction_deg"]))
            v = float(r["max_offset_m"]) if r["status"] == "ok" else float("inf")
            excursions[k] = max(excursions.get(k, 0.0), v)
    hs_all = tuple(sorted({float(r["Hs_m"]) for r in rows}))
    held: dict[tuple, bool] = {}
    count: dict[tuple, list[int]] = {}
    for r in rows:
        cell = (r["design"], float(r["direction_deg"]), int(r["seed"]), float(r["Hs_m"]))
        held[cell] = held.get(cell, True) and criteria.holds(r)
        c = count.setdefault((r["design"], float(r["direction_deg"])), [0, 0, 0, 0])
        c[0] += 1
        c[1] += r["status"] == "diverged"
        c[2] += r["status"] == "failed"
        c[3] += r["status"] == "lost"
    seeds = []
    for (d, direc, seed) in dict.fromkeys((k[0], k[1], k[2]) for k in held):
        limit, top = 0.0, False
        for hs in hs_all:
            ok = held.get((d, direc, seed, hs))
            if not ok:
                break
            limit = hs
            top = hs == hs_all[-1]
        seeds.append(SeedCapability(d, direc, seed, limit, top))
    out = []
    for (d, direc), (n, ndiv, nfail, nlost) in count.items():
        v = np.array([s.hs_limit_m for s in seeds if s.design == d and s.direction_deg == direc])
        top = all(s.at_top for s in seeds if s.design == d and s.direction_deg == direc)
        out.append(CapabilityRow(d, direc, float(np.median(v)), float(v.min()), float(v.max()), int(v.size), top,
                                 n, ndiv, nfail, nlost))
    order = list(dict.fromkeys(k[0] for k in count))
    out.sort(key=lambda r: (order.index(r.design), r.direction_deg % 360.0))
    return Capability(criteria, hs_all, tuple(seeds), tuple(out), excursions, cases if excursions else ())


def capability_csv(cap: Capability) -> str:
    lines = ["design,direction_deg,hs_limit_median_m,hs_limit_min_m,hs_limit_max_m,n_seeds,held_at_highest_swept,"
             "runs,lost,diverged,failed"]
    for r in cap.rows:
        lines.append(f"{r.design},{r.direction_deg:g},{r.median_m:g},{r.min_m:g},{r.max_m:g},{r.n_seeds},"
                     f"{str(r.at_top).lower()},{r.n_runs},{r.n_lost},{r.n_diverged},{r.n_failed}")
    return "\n".join(lines) + "\n"


def _cell(r: CapabilityRow) -> str:
    ge = ">= " if r.at_top else ""
    if r.min_m == r.max_m:
        return f"{ge}{r.median_m:g}"
    return f"{ge}{r.median_m:g} [{r.min_m:g}-{r.max_m:g}]"


def render_capability_section(cap: Capability, name: str, figure: str | None, level: int = 2,
                              description: str = "") -> str:
    """Markdown: the criteria, the polar figure and the table (design x direction: median H_s
    limit over seeds, [min-max] when the seeds differ)."""
    c = cap.criteria
    crit = [f"footprint radius <= {c.footprint_radius_m:g} m", f"mean thrust utilisation <= {c.thrust_utilisation:g}"]
    if c.heading_deg is not None:
        crit.append(f"heading error <= {c.heading_deg:g} deg")
    if c.saturated_fraction is not None:
        crit.append(f"thrusters saturated <= {100 * c.saturated_fraction:g} % of the time")
    lost = (f" A run is stopped and recorded as lost when its low-frequency position leaves "
            f"{c.lost_offset_m:g} m of the set-point." if c.lost_offset_m is not None else "")
    h = "#" * level
    lines = [f"{h} Capability: {name}", ""]
    if description:
        lines += [description, ""]
    lines += [f"Largest significant wave height H_s (m) of the sweep {list(cap.hs_swept)} at which the design "
              f"holds the vessel, per wave direction (coming from, relative to the bow, 0 = head seas): "
              f"{'; '.join(crit)}; a diverged run does not hold. Median over the seeds, [min-max] when they "
              f"differ; '>=' where the highest H_s swept was held; 0 where not even the lowest was.{lost}", ""]
    if figure:
        lines += [f"![capability {name}]({figure})", ""]
    designs = cap.designs
    dirs = sorted({r.direction_deg for r in cap.rows}, key=lambda d: d % 360.0)
    by = {(r.design, r.direction_deg): r for r in cap.rows}
    lines.append("| direction (deg) | " + " | ".join(designs) + " |")
    lines.append("|---|" + "---|" * len(designs))
    for d in dirs:
        lines.append(f"| {d:g} | " + " | ".join(_cell(by[(x, d)]) if (x, d) in by else "-" for x in designs) + " |")
    if cap.excursions:
        lines += ["", "Largest position excursion (m) over the runs of each direction, per design and failure case "
                  "(the failure acts at the start of the analysed window; inf: a run lost position or diverged):", ""]
        lines.append("| direction (deg) | " + " | ".join(designs) + " |")
        lines.append("|---|" + "---|" * len(designs))
        for d in dirs:
            lines.append(f"| {d:g} | " + " | ".join(f"{cap.excursions[(x, d)]:.2f}" if (x, d) in cap.excursions
                                                   else "-" for x in designs) + " |")
    ndiv = sum(r.n_diverged for r in cap.rows)
    nfail = sum(r.n_failed for r in cap.rows)
    nlost = sum(r.n_lost for r in cap.rows)
    nruns = sum(r.n_runs for r in cap.rows)
    lines += ["", f"{nruns} runs: {nlost} lost position, {ndiv} diverged, {nfail} failed.", ""]
    return "\n".join(lines)


def capability_png(cap: Capability, title: str) -> bytes:
    """Polar plot over the wave direction of the H_s limit per design (median line, seed
    min-max band, open markers where the highest swept H_s was held), designs overlaid."""
    plt = pyplot()
    fig = plt.figure(figsize=(7.5, 6))
    ax = fig.add_subplot(111, projection="polar")
    ax.set_theta_zero_location("N")
    ax.set_theta_direction(-1)
    styles = [("-", "o"), ("--", "s"), ("-.", "^"), (":", "v"), ("-", "D"), ("--", "P")]
    for k, d in enumerate(cap.designs):
        rs = sorted((r for r in cap.rows if r.design == d), key=lambda r: r.direction_deg % 360.0)
        th = np.deg2rad([r.direction_deg % 360.0 for r in rs])
        med = np.array([r.median_m for r in rs])
        lo = np.array([r.min_m for r in rs])
        hi = np.array([r.max_m for r in rs])
        close = (lambda a: np.append(a, a[0])) if len(rs) > 2 else (lambda a: a)
        ls, mk = styles[k % len(styles)]
        line, = ax.plot(close(th), close(med), linestyle=ls, marker=mk, markersize=5, label=d)
        ax.fill_between(close(th), close(lo), close(hi), color=line.get_color(), alpha=0.15, linewidth=0)
        top = np.array([r.at_top for r in rs])
        if top.any():
            ax.plot(th[top], med[top], linestyle="none", marker=mk, markersize=9, markerfacecolor="none",
                    markeredgecolor=line.get_color())
    from matplotlib.ticker import FuncFormatter

    ax.set_rmin(0.0)                    # the radial axis starts at zero, labelled there, in metres of H_s
    ax.set_rmax(max(cap.hs_swept) * 1.05 if cap.hs_swept else 1.0)
    ax.set_rticks(sorted({0.0, *cap.hs_swept}))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g} m"))
    ax.set_rlabel_position(135)
    ax.set_title(f"{title}\nlargest H_s [m] held vs wave direction [deg, 0 = head seas]", fontsize=10)
    ax.legend(loc="upper left", bbox_to_anchor=(1.05, 1.0), fontsize=8, frameon=False)
    return png_bytes(fig, bbox_tight=True)
