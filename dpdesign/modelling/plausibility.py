"""Plausibility, not only validity: values that pass validation but are almost surely a unit
mistake, each turned into a :class:`~dpdesign.core.diagnostics.SpecWarning` naming the file, the
key path, the value and what was probably meant.  Every bound is a named constant below with
the reason for it; docs/spec-reference.md ("Plausibility warnings") states them for users.  The
checks are wide on purpose: a unit mistake is a factor of 57 (deg and rad), 1000 (t and kg) or
more, and none of the shipped specs may trigger one (tests/test_plausibility.py).

The vessel's scales: L its ``length_m`` (else the length of a hull of Cybership II's form and
its surge mass, :meth:`~dpdesign.modelling.froude.Froude.from_inertia`), the time sqrt(L / g)
and the thrust F (:func:`thrust_scale_N`).
"""

from __future__ import annotations

import math

import numpy as np

from dpdesign.core.diagnostics import SpecWarning, WarningCode
from dpdesign.modelling.environment import WATER_DENSITY_KG_M3
from dpdesign.modelling.froude import REF_LENGTH_M, Froude
from dpdesign.modelling.vessel import Vessel

G_M_S2 = 9.81

#: A yaw-rate limit (deg/s) below this is not a vessel's: a 300 m tanker turning in transit
#: still reaches about 1 deg/s, a DP vessel's limit is 2-10 deg/s at full scale (specs/vessels/
#: supply-vessel.yaml: 3 deg/s) and tens of deg/s for a model; below 1 it is most often a limit in
#: rad/s (1 rad/s = 57.3 deg/s) written under the deg/s key.
YAW_RATE_LIMIT_MIN_DEG_S = 1.0

#: Natural frequencies of the position loops, rad/s: above this for a vessel longer than
#: :data:`LARGE_VESSEL_LENGTH_M` a loop's period is under 3 s, inside the wave band of any sea
#: (wave periods 4-20 s) and far beyond what thrusters deliver; the thesis's 1.2 rad/s is for a
#: 1.255 m model, 0.14 rad/s at 76 m after Froude scaling.  Most often Omega in deg/s.
OMEGA_MAX_RAD_S = 2.0
#: the length (m) from which :data:`OMEGA_MAX_RAD_S` applies (full-scale vessels)
LARGE_VESSEL_LENGTH_M = 20.0
#: Any vessel: the natural frequency normalised by the vessel's time, Omega sqrt(L / g), above
#: this is implausible (the thesis's tuning is at most 0.43, the 2 rad/s of a 20 m vessel 2.9):
#: deg/s given as rad/s on a model, or a typo of exponents (1e8).  Such a loop's time scales
#: also leave the range in which the float64 certificates resolve the design: a failure that
#: follows is reported as caused by this input, not as a property of the design.
OMEGA_NORMALISED_MAX = 10.0

#: Block coefficient C_b = displacement / (L B T): from 0.35 (fast, fine hulls) to 0.90 (barges,
#: tankers); the supply vessel's is 0.75, Cybership II's 0.67.
BLOCK_COEFFICIENT_RANGE = (0.35, 0.90)
#: the mass checked is m11 of M = M_RB + M_A, the rigid-body mass plus the surge added mass, which
#: is at most this fraction of it (about 5-15 % for a ship; 13 % for the supply vessel)
SURGE_ADDED_MASS_MAX = 0.25
#: Without the beam: the ratios a ship's form takes, B / L from 0.10 to 0.35 (L / B from 10 to 2.9:
#: slender hulls to tugs) and draught T / L from 0.02 to 0.12.  With C_b they bound
#: m / (rho L^3) = C_b (B / L) (T / L) to [7e-4, 4.7e-2] (the supply vessel: 0.015).
BEAM_LENGTH_RANGE = (0.10, 0.35)
DRAUGHT_LENGTH_RANGE = (0.02, 0.12)

#: The thrust of a vessel without thrusters in its spec, as a fraction of its weight m11 g:
#: installed DP thrust is about 1-3 % of the displacement's weight (supply vessel: 1.1 MN for
#: 6000 t, 1.9 %; Cybership II: 3.7 N for 23.8 kg, 1.6 %).
THRUST_FRACTION_OF_WEIGHT = 0.02
#: A certified gain is impractical above this many times the vessel's thrust per metre of error
#: (1 mm of position error, or 1 mm/s of velocity, asks for the full thrust): the loop then
#: saturates on sensor noise, and its certificates hold only for a plant the thrusters cannot be.
#: The shipped designs are at most 93 times (cs2-lmi-hinf-rmax's Kd, per m/s); a pure H-inf design without a pole
#: region 1e4 times (Cybership II and the supply vessel).
GAIN_RATIO_MAX = 1e3


def scales(vessel: Vessel) -> tuple[float, float]:
    """The vessel's length L (m) and time sqrt(L / g) (s) (module docstring)."""
    L = vessel.length_m if vessel.length_m is not None else Froude.from_inertia(vessel.M).lam * REF_LENGTH_M
    return float(L), math.sqrt(L / G_M_S2)


def thrust_scale_N(vessel: Vessel) -> tuple[float, str]:
    """The vessel's thrust F, N, and where it comes from: the sum of its thrusters' largest thrust
    (k_Tp n_max^2 of a shaft-speed device), else :data:`THRUST_FRACTION_OF_WEIGHT` of m11 g."""
    total = 0.0
    for t in vessel.thrusters:
        f = t.thrust_cap_N if t.thrust_level else float(t.thrust(t.max_shaft_speed_hz))
        total += max(f, t.reverse_cap_N if t.thrust_level else 0.0)
    if vessel.thrusters and math.isfinite(total) and total > 0:
        return total, "the sum of its thrusters' largest thrust"
    return THRUST_FRACTION_OF_WEIGHT * float(vessel.M[0, 0]) * G_M_S2, \
        f"{THRUST_FRACTION_OF_WEIGHT:g} of its weight m11 g (no thruster with a finite thrust in the spec)"


def vessel_warnings(vessel: Vessel, file: str | None, current_frontal_area_m2: float | None = None
                    ) -> tuple[SpecWarning, ...]:
    """The yaw-rate limit and the mass of a parsed vessel; ``current_frontal_area_m2``: the
    underwater frontal area B T of its current table, when it has one (then the block coefficient
    is checked, else the displacement-length ratio)."""
    out = []
    lim = vessel.yaw_rate_limit_deg_s
    if lim < YAW_RATE_LIMIT_MIN_DEG_S:
        out.append(SpecWarning(
            WarningCode.YAW_RATE_LIMIT, file, "yaw_rate_limit_deg_s", f"{lim:g} deg/s",
            f"yaw_rate_limit_deg_s = {lim:g} deg/s is below {YAW_RATE_LIMIT_MIN_DEG_S:g} deg/s, slower than any "
            "vessel turns (a DP vessel reaches 2-10 deg/s, a model tens)",
            f"probably the limit in rad/s: {lim:g} rad/s = {math.degrees(lim):.4g} deg/s"))
    if vessel.length_m is not None:
        out.extend(_mass_warning(vessel, file, current_frontal_area_m2))
    return tuple(out)


def _mass_warning(vessel: Vessel, file: str | None, area: float | None) -> tuple[SpecWarning, ...]:
    m11, L, rho = float(vessel.M[0, 0]), float(vessel.length_m), WATER_DENSITY_KG_M3
    cb_lo, cb_hi = BLOCK_COEFFICIENT_RANGE
    hi_added = 1.0 + SURGE_ADDED_MASS_MAX
    if area is not None:
        volume, what = L * area, ("L B T", f"B T = environment.current.frontal_area_m2 = {area:g} m^2")
        lo, hi = cb_lo, cb_hi * hi_added
        bound = (f"block coefficient C_b = m / (rho L B T) in [{cb_lo:g}, {cb_hi:g}], plus up to "
                 f"{100 * SURGE_ADDED_MASS_MAX:g} % surge added mass in m11")
    else:
        volume, what = L ** 3, ("L^3", "no beam in the spec")
        lo = cb_lo * BEAM_LENGTH_RANGE[0] * DRAUGHT_LENGTH_RANGE[0]
        hi = cb_hi * hi_added * BEAM_LENGTH_RANGE[1] * DRAUGHT_LENGTH_RANGE[1]
        bound = (f"m / (rho L^3) = C_b (B/L) (T/L) in [{lo:.2g}, {hi:.2g}] for C_b in [{cb_lo:g}, {cb_hi:g}], "
                 f"B/L in [{BEAM_LENGTH_RANGE[0]:g}, {BEAM_LENGTH_RANGE[1]:g}], T/L in "
                 f"[{DRAUGHT_LENGTH_RANGE[0]:g}, {DRAUGHT_LENGTH_RANGE[1]:g}]")
    what, source = what
    ratio = m11 / (rho * volume)
    if lo <= ratio <= hi:
        return ()
    typical = math.sqrt(lo * hi) * rho * volume
    hint = ""
    for factor, unit in ((1e3, "tonnes (1 t = 1000 kg)"), (1e-3, "grams")):
        if lo <= ratio * factor <= hi:
            hint = f"probably the mass in {unit}: m11 = {m11 * factor:.4g} kg would fit; "
    return (SpecWarning(
        WarningCode.MASS, file, "M[0][0]", f"{m11:g} kg",
        f"M[0][0] = m11 = {m11:g} kg gives m11 / (rho {what}) = {ratio:.3g} (sea water rho = {rho:g} kg/m^3, "
        f"L = length_m = {L:g} m, {source}), outside the plausible {bound}",
        hint + f"a hull of this size has m11 near {typical:.3g} kg; check the units of M (kg, kg, kg m^2) "
               "and length_m (m)"),)


def omega_warnings(omega_rad_s, vessel: Vessel, file: str | None, key: str) -> tuple[SpecWarning, ...]:
    """Natural frequencies ``omega_rad_s`` (the 3 DOFs) at ``key``, against the vessel's size."""
    w = np.asarray(omega_rad_s, dtype=float)
    L, T = scales(vessel)
    w_max = float(np.max(w))
    value = "[" + ", ".join(f"{x:g}" for x in w) + "] rad/s"
    deg = "[" + ", ".join(f"{math.radians(x):.3g}" for x in w) + "] rad/s"
    length = f"L = {L:g} m" + ("" if vessel.length_m is not None else " (from its surge mass; no length_m)")
    big = L > LARGE_VESSEL_LENGTH_M

    def fits(x: float) -> bool:
        return x * T <= OMEGA_NORMALISED_MAX and not (big and x > OMEGA_MAX_RAD_S)

    hint = (f"probably Omega in deg/s: {deg}; " if fits(math.radians(w_max)) else
            "no unit mistake explains it (a typo of the exponent?); ")
    hint += f"the thesis's tuning Froude-scaled to this vessel is {_froude_omega(L)}"
    if w_max * T > OMEGA_NORMALISED_MAX:
        return (SpecWarning(
            WarningCode.NATURAL_FREQUENCY, file, key, value,
            f"{key} = {value} is implausible for a vessel of {length}: Omega sqrt(L/g) = {w_max * T:.3g} exceeds "
            f"{OMEGA_NORMALISED_MAX:g} (the thesis's tuning: 0.43); a synthesis or certificate that fails after "
            "this is a numerical artefact of the input, not a property of the design", hint),)
    if big and w_max > OMEGA_MAX_RAD_S:
        return (SpecWarning(
            WarningCode.NATURAL_FREQUENCY, file, key, value,
            f"{key} = {value} exceeds {OMEGA_MAX_RAD_S:g} rad/s for a vessel of {length} (over "
            f"{LARGE_VESSEL_LENGTH_M:g} m): a loop period under {2 * math.pi / w_max:.3g} s, in the wave band",
            hint),)
    return ()


def _froude_omega(L: float) -> str:
    from dpdesign.modelling.froude import REF_OMEGA_RAD_S

    w = Froude.of(L).rate(REF_OMEGA_RAD_S)
    return "[" + ", ".join(f"{x:.3g}" for x in w) + "] rad/s"


def normalised_gain(vessel: Vessel, Ki: np.ndarray, Kp: np.ndarray, Kd: np.ndarray, Ka: np.ndarray
                    ) -> dict[str, float]:
    """The spectral norm of each gain in units of the vessel's thrust F per metre of error: forces
    in F, moments in F L, every error in metres (the heading as the bow's lateral displacement,
    L times the angle), per second of a rate: Kp per m, Kd per m/s, Ki per m s, Ka per m/s^2."""
    L, _ = scales(vessel)
    F, _ = thrust_scale_N(vessel)
    rows = np.diag([1.0 / F, 1.0 / F, 1.0 / (F * L)])
    cols = np.diag([1.0, 1.0, 1.0 / L])
    res = {k: float(np.linalg.norm(rows @ K @ cols, 2)) for k, K in (("Ki", Ki), ("Kp", Kp), ("Kd", Kd))}
    if Ka.size:
        res["Ka"] = float(np.linalg.norm(rows @ Ka, 2))   # a_f of the measured DOFs (surge, sway), m/s^2
    return res


#: the error each gain multiplies, in the units of :func:`normalised_gain`
_ERROR_UNIT = {"Ki": "m s", "Kp": "m", "Kd": "m/s", "Ka": "m/s^2"}


def gain_warnings(vessel: Vessel, Ki: np.ndarray, Kp: np.ndarray, Kd: np.ndarray, Ka: np.ndarray,
                  file: str | None, gain_norm: float, bounded: bool) -> tuple[SpecWarning, ...]:
    """A certified design's gains against :data:`GAIN_RATIO_MAX` (:func:`normalised_gain`);
    ``bounded``: the design already had a gain bound (then the advice is to lower it)."""
    ng = normalised_gain(vessel, Ki, Kp, Kd, Ka)
    worst = max(ng, key=ng.get)
    if ng[worst] <= GAIN_RATIO_MAX:
        return ()
    F, how = thrust_scale_N(vessel)
    fix = ("lower design.max_gain" if bounded else
           "bound the gain with design.max_gain (||K||_2 <= max_gain; docs/spec-reference.md, docs/tuning-guide.md)")
    return (SpecWarning(
        WarningCode.IMPRACTICAL_GAIN, file, "design", f"||K||_2 = {gain_norm:.4g}",
        f"the certified gains are impractical: {worst} is {ng[worst]:.3g} times the vessel's thrust per "
        f"{_ERROR_UNIT[worst]} of error (F = {F:.4g} N, {how}; moments in F L, heading errors as L times the angle; "
        f"at most {GAIN_RATIO_MAX:g} is plausible), ||K||_2 = {gain_norm:.4g}; "
        "the loop would saturate on sensor noise",
        f"{fix}, or add a pole region (design.region: a disk bounds the bandwidth)"),)
