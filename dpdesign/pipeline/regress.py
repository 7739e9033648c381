"""Regression of re-synthesised designs against committed golden gain files.

What must not drift, with the tolerances printed in the output:

* closed-loop poles (sorted), relative 1e-7 of max(1, |p|);
* certified r_max: relative 3 x the bisection tolerance (the bound is certified
  but its last digits depend on the solver's path);
* norms (H-inf, H2, energy-to-peak): relative 1e-6;
* raw gains Ki, Kp, Kd, Ka for deterministic methods (pole placement): 1e-9 relative, entry by
  entry (the worst entry is shown);
* LMI designs: the certified objective value 1e-3 and the promises of the spec exactly
  (certified, poles in the requested region, r_max >= requested, norms <= bounds); when the
  second stage made the gain unique (both files), the gains entry by entry 1e-3 and poles,
  norms and r_max as above (LMI_UNIQUE_GAIN_RTOL); otherwise poles, norms and r_max against the
  golden file 0.15 (the optimal K is not unique, see LMI_OBJECTIVE_RTOL).

Where either file's r_max bracket ended on numerical resolution rather than on a decided
upper end (``upper_reason`` "not certified (...)": a solver failure, or a positive margin
float64 cannot confirm, neither of which bounds the true r_max), the certified value is a
valid lower bound whose size depends on where the solver's accuracy gave out, which changes
with the BLAS kernel of the CPU (cs2-position: 32182 deg/s with OpenBLAS's AVX512 kernel,
26681 with its AVX2 kernels).  Compared with the golden value, such a number could only be
gated loosely (a 50 % one-sided tolerance caught nothing below it); it is gated as what it is:
the current certified lower bound (re-verified in float64 at synthesis) must reach the vessel's
yaw-rate limit.  The design itself is still gated tightly by its gains and state space
(observers: 1e-9), which catch a 1 % gain change.  Only a design without a vessel (``kind:
lti-plant``) falls back to the one-sided comparison, at most :data:`RESOLUTION_LIMITED_SHORTFALL`
below the golden value.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dpdesign.control.lmi.regions import RegionPiece, check_poles
from dpdesign.core.errors import GainFileError, InputError
from dpdesign.core.solvers import Certification
from dpdesign.files.controller_sections import RmaxSection
from dpdesign.files.gain_views import GAINS_SCHEMA, check_current
from dpdesign.files.gain_views import OBSERVER_GAINS_SCHEMA as OBSERVER_SCHEMA
from dpdesign.files.gainfile import GainFile
from dpdesign.files.gainfile import dump_gain_file as dump_gain_file  # a recorded file, for regress --update
from dpdesign.files.gainfile import load_golden as load_golden  # the golden files, read as compared
from dpdesign.files.gainfile import synthesised_gain_file as synthesised_gain_file  # a synthesis, read as compared
from dpdesign.files.observer_gains import ObserverGainFile
from dpdesign.files.observer_sections import ObserverRmaxSection
from dpdesign.files.reader import SpecReader
from dpdesign.files.robust_section import RobustSection
from dpdesign.files.specs import FileKind, file_kind, read_spec
from dpdesign.pipeline.inputs import read_gains

#: a gain file as the regression compares it (:meth:`~dpdesign.files.gainfile.GainFile.comparable`)
ComparedFile = GainFile | ObserverGainFile

POLE_RTOL = 1e-7
NORM_RTOL = 1e-6
GAIN_RTOL = 1e-9
RMAX_RTOL_FACTOR = 3.0
#: relative shortfall of r_max allowed when a bracket ended on numerical resolution and the design
#: has no vessel (``kind: lti-plant``); with a vessel the value is gated against its yaw-rate limit
RESOLUTION_LIMITED_SHORTFALL = 0.5
DETERMINISTIC_METHODS = ("pole-placement", "backstepping")


@dataclass
class Comparison:
    design: str
    quantity: str
    golden: float
    current: float
    rel_diff: float
    tol: float

    @property
    def ok(self) -> bool:
        return bool(self.rel_diff <= self.tol)


def _rel(a: float, b: float, floor: float = 1e-300) -> float:
    return float(abs(a - b) / max(abs(a), abs(b), floor))


def resolution_limited(rmax: RmaxSection | ObserverRmaxSection) -> bool:
    """True if the r_max bracket's upper end was set by solver accuracy, not decided
    (:attr:`dpdesign.certify.bracket.BracketEnd.undecided`).  An end "certificate verified only
    up to rc" is decided: the solver found r feasible and the float64 re-check confirmed up to
    rc, so the bracket [rc, r] holds the solver's r_max."""
    end = rmax.bracket_end
    return end is not None and end.undecided


def rmax_comparison(name: str, golden: RmaxSection | ObserverRmaxSection, current: RmaxSection | ObserverRmaxSection,
                    tol: float, limit_deg_s: float | None = None) -> Comparison:
    """Certified r_max: relative ``tol`` both ways; or, where either bracket ended on solver
    resolution (see the module docstring), the current value as what it is, a certified lower
    bound, gated against the vessel's yaw-rate limit ``limit_deg_s`` (golden column: the limit);
    without a limit (an ``lti-plant`` design has no vessel) one-sided against the golden value."""
    g, c = _stated(golden.deg_s), _stated(current.deg_s)
    if resolution_limited(golden) or resolution_limited(current):
        if limit_deg_s is not None and limit_deg_s > 0:
            return Comparison(name, "rmax_deg_s lower bound (bracket ended on solver resolution) >= yaw-rate limit",
                              float(limit_deg_s), c, max(0.0, (limit_deg_s - c) / limit_deg_s), 0.0)
        return Comparison(name, "rmax_deg_s (bracket ended on solver resolution: one-sided)", g, c,
                          max(0.0, (g - c) / g) if g > 0 else 0.0, RESOLUTION_LIMITED_SHORTFALL)
    return Comparison(name, "rmax_deg_s", g, c, _rel(g, c), tol)


def _stated(value: float | None) -> float:
    """A number the compared file states (:meth:`~dpdesign.files.gainfile.GainFile.comparable` validated
    it is there; NaN otherwise, which no tolerance accepts)."""
    return float("nan") if value is None else float(value)


def _rtol(rmax: RmaxSection | ObserverRmaxSection) -> float:
    """The bisection tolerance of a golden file's r_max bracket (``rmax.rtol``; 1e-3 where not stated)."""
    return 1e-3 if rmax.rtol is None else float(rmax.rtol)


#: LMI optima are not unique (any K meeting the bounds is optimal to solver accuracy, and a
#: solver, formulation or BLAS-kernel change picks another one), so for ``method: lmi`` what
#: must not drift is the certified objective value (tight) and the design's promises
#: (:func:`lmi_promises`, exact), while the closed loop it happens to pick (poles,
#: single-channel norms, r_max) is compared loosely: sv-lmi-hinf-rmax drifted by up to 4.7 %
#: with OpenBLAS's Haswell kernel and 8.6 % with its Sandybridge kernel.
LMI_OBJECTIVE_RTOL = 1e-3
LMI_POLE_RTOL = 0.15
LMI_NORM_RTOL = 0.15
#: an LMI design whose second stage made its gain unique (``lmi.second_stage.uniqueness: unique``
#: in both files: the strictly convex second stage has one minimiser, rounded to a power-of-two
#: grid; bit-identical across the OpenBLAS kernels tried, AVX512, Haswell, Sandybridge) is gated
#: like a deterministic one: its gains entry by entry to 1e-3 relative, so a 1 % gain change is
#: caught (entries below 1e-6 of the matrix's largest count against that floor), and its poles,
#: norms and r_max to the tolerances of the other designs.  Should a kernel ever round an entry to
#: the neighbouring grid point (one step is up to about 1 % of the smallest entries), the gate
#: reports it: a real, if tiny, change of the design.  A design whose second stage did not finish
#: keeps the loose LMI tolerances (its first-stage gain is not unique).
LMI_UNIQUE_GAIN_RTOL = 1e-3
#: the certified H-inf upper bound over the loading hull is the optimum of a parameter-dependent
#: SDP (certify.pdl_brl): its last digits follow the solver's path, which follows the BLAS kernel
#: (measured: up to 4.3e-6 relative between OpenBLAS's AVX512 and Sandybridge kernels), so it is
#: compared to 1e-4; the design itself is gated by its gains and norms
HULL_BOUND_RTOL = 1e-4
LMI_UNIQUE_GAIN_FLOOR = 1e-6
#: the independent H-inf computation may exceed the certified bound by its own accuracy
PROMISE_NORM_RTOL = 1e-6


def compare_documents(golden: GainFile, current: GainFile) -> list[Comparison]:
    """Compare a golden controller gain file with a freshly synthesised one, each as the regression
    reads it (:meth:`~dpdesign.files.gainfile.GainFile.comparable`)."""
    name = current.name
    out: list[Comparison] = []
    lmi = current.method == "lmi"
    unique = lmi and all(d.lmi is not None and d.lmi.unique_gain for d in (golden, current))
    loose = lmi and not unique
    pole_rtol = LMI_POLE_RTOL if loose else POLE_RTOL
    norm_rtol = LMI_NORM_RTOL if loose else NORM_RTOL
    gp = sorted(_poles(golden), key=lambda z: (z.real, z.imag))
    cp_ = sorted(_poles(current), key=lambda z: (z.real, z.imag))
    if len(gp) != len(cp_):
        out.append(Comparison(name, "number of poles", len(gp), len(cp_), float("inf"), 0.0))
    else:
        worst = max((abs(a - b) / max(1.0, abs(a)) for a, b in zip(gp, cp_)), default=0.0)
        k = int(np.argmax([abs(a - b) / max(1.0, abs(a)) for a, b in zip(gp, cp_)])) if gp else 0
        out.append(Comparison(name, f"poles (worst: #{k})", abs(gp[k]) if gp else 0.0,
                              abs(cp_[k]) if cp_ else 0.0, float(worst), pole_rtol))
    rtol = _rtol(golden.rmax)
    out.append(rmax_comparison(name, golden.rmax, current.rmax,
                               LMI_NORM_RTOL if loose else RMAX_RTOL_FACTOR * rtol, current.yaw_rate_limit_deg_s))
    if lmi:
        gv = None if golden.lmi is None else golden.lmi.objective_value
        cv = None if current.lmi is None else current.lmi.objective_value
        if gv is not None or cv is not None:
            out.append(Comparison(name, "LMI certified objective", gv if gv is not None else float("nan"),
                                  cv if cv is not None else float("nan"),
                                  _rel(gv, cv) if gv is not None and cv is not None else float("inf"),
                                  LMI_OBJECTIVE_RTOL))
        out.extend(lmi_promises(name, current))
    for label, gn in golden.norms.items():
        cn = current.norms.get(label)
        for q in ("hinf", "h2", "energy_to_peak"):
            gq = _stated(getattr(gn, q))
            if cn is None:
                out.append(Comparison(name, f"{label} {q}", gq, float("nan"), float("inf"), norm_rtol))
            else:
                cq = _stated(getattr(cn, q))
                out.append(Comparison(name, f"{label} {q}", gq, cq, _rel(gq, cq), norm_rtol))
    out.extend(robust_comparisons(name, golden.robust, current.robust,
                                  LMI_NORM_RTOL if loose else RMAX_RTOL_FACTOR * rtol, norm_rtol))
    if current.method in DETERMINISTIC_METHODS or unique:
        gtol, gfloor = (LMI_UNIQUE_GAIN_RTOL, LMI_UNIQUE_GAIN_FLOOR) if unique else (GAIN_RTOL, 1e-9)
        for g in ("Ki", "Kp", "Kd", "Ka"):
            a = np.asarray(getattr(golden, g), dtype=float)
            b = np.asarray(getattr(current, g), dtype=float)
            if a.shape != b.shape:
                out.append(Comparison(name, f"gain {g} shape", a.size, b.size, float("inf"), 0.0))
                continue
            if a.size == 0:
                continue
            # entry by entry, relative to each entry (a full-scale vessel's surge gains are 1e-4 of
            # its yaw gains: relative to the largest entry their drift would go unseen); entries
            # below 1e-9 of the largest count against that floor
            floor = gfloor * max(float(np.max(np.abs(a))), 1e-300)
            rel = np.abs(a - b) / np.maximum(np.abs(a), floor)
            i = np.unravel_index(int(np.argmax(rel)), rel.shape)
            out.append(Comparison(name, f"gain {g}" + "".join(f"[{int(k)}]" for k in i), float(a[i]), float(b[i]),
                                  float(rel[i]), gtol))
    return out


def _poles(gf: GainFile) -> tuple[complex, ...]:
    """The closed-loop poles a compared gain file states (``closed_loop.poles``)."""
    return () if gf.closed_loop_section is None else gf.closed_loop_section.poles


def robust_comparisons(name: str, golden: RobustSection | None, current: RobustSection | None, rmax_tol: float,
                       norm_tol: float) -> list[Comparison]:
    """The robust numbers over the loading set, gated as the nominal ones: the robust r_max, the
    worst-case H-inf and H2 of every channel, the number of vertices, the grid check, and the robust
    bracket (certified value, frozen-loading upper bound, the parameter-dependent interior check) and
    the certified H-inf upper bound over the hull of every channel.  A section
    in one file and not in the other is a drift (the loading set was added or removed)."""
    if golden is None and current is None:
        return []
    if golden is None or current is None:
        return [Comparison(name, "robust section (loading set) " + ("added" if golden is None else "removed"),
                           float(golden is not None), float(current is not None), float("inf"), 0.0)]
    gv, cv = len(golden.vertices), len(current.vertices)
    gr, cr = golden.rmax.bracket.deg_s, current.rmax.bracket.deg_s
    out = [Comparison(name, "robust vertices", gv, cv, 0.0 if gv == cv else float("inf"), 0.0),
           Comparison(name, "robust rmax_deg_s", gr, cr, _rel(gr, cr), rmax_tol)]
    for label, gw in golden.worst_case_norms.items():
        cw = current.worst_case_norms.get(label)
        for q in ("hinf", "h2"):
            gq = float(getattr(gw, q))
            if cw is None:
                out.append(Comparison(name, f"robust {label} worst {q}", gq, float("nan"), float("inf"), norm_tol))
            else:
                cq = float(getattr(cw, q))
                out.append(Comparison(name, f"robust {label} worst {q}", gq, cq, _rel(gq, cq), norm_tol))
        if cw is not None and (gw.hull is not None or cw.hull is not None):
            gu = None if gw.hull is None else gw.hull.hinf_upper
            cu = None if cw.hull is None else cw.hull.hinf_upper
            if gu is None or cu is None:       # certified in one file only (or not stated in the golden one)
                out.append(Comparison(name, f"robust {label} hinf upper bound over the hull",
                                      float("nan") if gu is None else gu, float("nan") if cu is None else cu,
                                      0.0 if gu is None and cu is None else float("inf"), norm_tol))
            else:
                out.append(Comparison(name, f"robust {label} hinf upper bound over the hull", gu, cu, _rel(gu, cu),
                                      max(norm_tol, HULL_BOUND_RTOL)))
    ok = bool(current.grid_ok)
    out.append(Comparison(name, "robust grid check (frozen parameters)", 1.0, 1.0 if ok else 0.0,
                          0.0 if ok else float("inf"), 0.0))
    gb, cb = golden.rmax_bracket, current.rmax_bracket
    if gb is not None or cb is not None:      # golden files written before the bracket existed carry neither
        if gb is None or cb is None:
            out.append(Comparison(name, "robust r_max bracket " + ("added" if gb is None else "removed"),
                                  float(gb is not None), float(cb is not None), float("inf"), 0.0))
        else:
            for q in ("certified_deg_s", "upper_deg_s"):
                gq, cq = float(getattr(gb, q)), float(getattr(cb, q))
                out.append(Comparison(name, f"robust bracket {q}", gq, cq, _rel(gq, cq), rmax_tol))
            pdl = current.rmax_parameter_dependent
            ic = pdl is not None and bool(pdl.interior_check.ok)
            out.append(Comparison(name, "robust parameter-dependent interior check", 1.0, 1.0 if ic else 0.0,
                                  0.0 if ic else float("inf"), 0.0))
    return out


def lmi_promises(name: str, gf: GainFile) -> list[Comparison]:
    """What an LMI design promises, checked on the re-synthesised gain file itself (these hold
    whichever optimal K the solver picked): status certified with every float64 LMI check and
    the independent closed-loop check passed; every closed-loop pole inside every requested
    region piece (5.34)-(5.35), recomputed here from the poles; certified r_max at least the
    requested one; achieved H-inf / H2 norms not above the certified bounds."""
    sec = gf.lmi
    cert = None if sec is None else sec.certificate
    certified = (sec is not None and cert is not None and sec.status == Certification.CERTIFIED
                 and cert.float64_checks_passed and cert.independent_ok)
    out = [Comparison(name, "LMI promise: certified (float64 LMI checks, independent check)", 1.0,
                      1.0 if certified else 0.0, 0.0 if certified else float("inf"), 0.0)]
    poles = np.array(_poles(gf), dtype=complex)
    pieces = () if sec is None else tuple(
        RegionPiece(pc.type, pc.label, np.asarray(pc.alpha, dtype=float), np.asarray(pc.beta, dtype=float))
        for pc in sec.requested.region)
    for label, worst in check_poles(poles, pieces).margins.items():
        out.append(Comparison(name, f"LMI promise: poles in {label} (lambda_max f_D <= 0)", 0.0, worst,
                              max(0.0, worst), 0.0))
    want = None if sec is None else sec.requested.rmax_rad_s
    if want is not None:
        got = _stated(gf.rmax.rad_s)
        out.append(Comparison(name, "LMI promise: r_max >= requested [rad/s]", float(want), got,
                              max(0.0, (float(want) - got) / float(want)), 0.0))
    for q in ("hinf", "h2"):
        bound = None if sec is None else sec.bounds.of_objective(q)
        achieved = None if cert is None else cert.achieved(q)
        if bound is not None and achieved is not None:
            out.append(Comparison(name, f"LMI promise: {q} achieved <= certified bound", float(bound),
                                  float(achieved), max(0.0, (float(achieved) - float(bound)) / float(bound)),
                                  PROMISE_NORM_RTOL))
    return out


def _matrix_comparison(name: str, label: str, a, b, tol: float) -> Comparison:
    a = np.array(a if a is not None else [], dtype=float)
    b = np.array(b if b is not None else [], dtype=float)
    if a.shape != b.shape:
        return Comparison(name, f"{label} shape", a.size, b.size, float("inf"), 0.0)
    if a.size == 0:
        return Comparison(name, label, 0.0, 0.0, 0.0, tol)
    scale = max(np.max(np.abs(a)), 1e-300)
    return Comparison(name, label, float(np.max(np.abs(a))), float(np.max(np.abs(b))),
                      float(np.max(np.abs(a - b)) / scale), tol)


def compare_observer_documents(golden: ObserverGainFile, current: ObserverGainFile) -> list[Comparison]:
    """Observer gain files: gains and the linear observer (deterministic tuning of 4.4.3), the
    certified observer r_max (bracket tolerance), and the structured-P verdict of Theorem 4.1."""
    name = current.name
    out = []
    gg = {} if golden.sections.gains is None else golden.sections.gains.matrices
    cg = {} if current.sections.gains is None else current.sections.gains.matrices
    for k in sorted(set(gg) | set(cg)):
        out.append(_matrix_comparison(name, f"gain {k}", gg.get(k), cg.get(k), GAIN_RTOL))
    gs_, cs_ = golden.sections.state_space, current.sections.state_space
    for k in ("A", "B", "C", "D"):
        out.append(_matrix_comparison(name, f"state_space {k}", getattr(gs_, k), getattr(cs_, k), GAIN_RTOL))
    rtol = _rtol(golden.sections.rmax)
    out.append(rmax_comparison(name, golden.sections.rmax, current.sections.rmax, RMAX_RTOL_FACTOR * rtol,
                               current.yaw_rate_limit_deg_s))
    gs, cs = golden.structured_status, current.structured_status
    out.append(Comparison(name, f"structured_P status ({gs} -> {cs})", 1.0, 1.0 if gs == cs else 0.0,
                          0.0 if gs == cs else float("inf"), 0.0))
    return out


def compare_any(golden: GainFile | ObserverGainFile, current: GainFile | ObserverGainFile) -> list[Comparison]:
    """Dispatch on the gain file's schema (the current one's): an observer's or a controller's; a
    golden file of the other schema is refused (exit 2, naming it)."""
    if isinstance(current, ObserverGainFile):
        if not isinstance(golden, ObserverGainFile):
            raise GainFileError(str(golden.path), "schema", f"{OBSERVER_SCHEMA} (the design is an observer)",
                                GAINS_SCHEMA)
        return compare_observer_documents(golden, current)
    if not isinstance(golden, GainFile):
        raise GainFileError(str(golden.path), "schema", f"{GAINS_SCHEMA} (the design is a controller)",
                            OBSERVER_SCHEMA)
    return compare_documents(golden, current)


def collect_design_specs(specdirs: list[Path], reader) -> tuple[list[Path], list[tuple[Path, FileKind]]]:
    """The design specs under ``specdirs`` (``*.yaml``, recursively, sorted) and the other
    YAML documents found there with their kind (vessel and scenario specs, gain files written
    next to the specs, ...), which regress skips and lists.  A folder that does not exist or
    holds no design spec is refused (exit 2)."""
    specs: list[Path] = []
    skipped: list[tuple[Path, FileKind]] = []
    for specdir in specdirs:
        if not specdir.is_dir():
            raise InputError(str(specdir), None, "a folder of specs", "not a folder")
        found = sorted(specdir.rglob("*.yaml"))
        mine = []
        for f in found:
            kind = file_kind(reader.load(f).data)
            (mine.append(f) if kind is FileKind.DESIGN else skipped.append((f, kind)))
        if not mine:
            raise InputError(str(specdir), None, "at least one design spec (*.yaml with schema "
                             "dpdesign.controller/1 or dpdesign.observer/1, or kind: lti-plant)",
                             f"none among {len(found)} YAML file(s)")
        specs.extend(mine)
    return specs, skipped


def significant_digits(a: float, b: float) -> int:
    """Digits that show where ``a`` and ``b`` differ (at least 6, at most 17)."""
    if a == b or not (np.isfinite(a) and np.isfinite(b)):
        return 6
    scale = max(abs(a), abs(b))
    return int(min(17, max(6, np.ceil(-np.log10(abs(a - b) / scale)) + 2)))


def drift_table(comps: list[Comparison]) -> str:
    """The comparisons as a fixed-width table; golden and current values with the digits that
    reveal their difference, the relative difference and the tolerance."""
    rows = []
    for c in comps:
        n = significant_digits(c.golden, c.current)
        rows.append((c.design, c.quantity, f"{c.golden:.{n}g}", f"{c.current:.{n}g}", f"{c.rel_diff:.2e}",
                     f"{c.tol:.0e}", "ok" if c.ok else "DRIFT"))
    head = ("design", "quantity", "golden", "current", "rel diff", "tol", "status")
    widths = [max([len(h)] + [len(r[i]) for r in rows]) for i, h in enumerate(head)]
    align = ["<", "<", ">", ">", ">", ">", "<"]
    fmt = "  ".join(f"{{:{a}{w}}}" for a, w in zip(align, widths))
    return "\n".join(fmt.format(*r).rstrip() for r in [head] + rows)


def recorded_gain_file(spec_path: Path, gains_dir: Path, reader) -> GainFile | ObserverGainFile | None:
    """The gain file that ``dpdesign synth`` wrote for the design spec at ``spec_path`` into
    ``gains_dir`` (``<name>.gains.yaml``), validated like a golden file (:func:`load_golden`), as
    the current design of a regression that does not re-synthesise (``regress --gains``).

    It must have been written from the spec as it is now: its ``provenance.spec_sha256`` must be
    the spec file's SHA-256 and, for designs of a vessel, its ``vessel.spec_sha256`` that of the
    vessel spec the design names; a missing file or a stale one is refused (exit 2, naming the
    file and the key), so that a regression never compares an old synthesis.  The file is read
    as every gain file is (:func:`~dpdesign.pipeline.inputs.read_gains`: validated, an
    observer's stored certificate re-checked in float64), so an edited number is refused too.

    Returns None for a spec that reads design inputs besides itself and its vessel (a backstepping
    spec's ``match.pid_spec``, a ``loop_design``'s controllers): the gain file records no SHA-256
    of those, so it cannot be proved current and the caller re-synthesises that spec."""
    probe = SpecReader()            # which files this spec alone reads
    read_spec(spec_path, probe)
    spec = read_spec(spec_path, reader)
    vessel = getattr(spec, "vessel", None)
    own = {Path(spec_path).resolve()}
    if vessel is not None and getattr(vessel, "source", None):
        own.add(Path(vessel.source).resolve())
    if set(probe.sources()) - own:
        return None
    path = gains_dir / f"{spec.name}.gains.yaml"
    if not path.is_file():
        raise InputError(str(path), None, f"the gain file of {spec_path} (dpdesign synth {spec_path} -o {gains_dir})",
                         "no such file")
    gf = read_gains(path, allow_lti=True).comparable()   # the file read once
    check_current(gf, spec_path, spec.sha256, getattr(vessel, "source", ""),
                  getattr(vessel, "sha256", "") if vessel is not None else "")
    return gf
