"""Objectives and constraints of the multiobjective state-feedback synthesis, thesis
5.3.2, eq. (5.29)-(5.43), all in the variables X = X^T > 0 and Y with K = -Y X^-1
(5.32), so that A_cl X = A X + B_u Y for u = -K x.  With
L(X, Y) = A X + X A^T + B_u Y + Y^T B_u^T:

* H-inf, bounded-real lemma (5.31) in its linear-in-gamma form
  [[L, B_w, X C_z^T + Y^T D_zu^T], [B_w^T, -g I, D_zw^T], [C_z X + D_zu Y, D_zw, -g I]] < 0
  => ||T_zw||_inf < g (alone, the congruence X -> g X gives the thesis's -g^2 I / -I form);
  When H2 is also present (mixed design) the gamma^2-normalised form
  [[L, B_w, (C_z X + D_zu Y)^T], [B_w^T, -I, D_zw^T], [C_z X + D_zu Y, D_zw, -t I]] < 0,
  t = g^2, is used instead (see :func:`hinf_form`);
* H2 (5.33, with the sign misprint "X2 < 0" corrected): L + B_w B_w^T < 0,
  [[Z, C_2 X + D_2u Y], [(C_2 X + D_2u Y)^T, X]] > 0, trace Z < nu^2 => ||T_zw||_2 < nu;
* pole region (5.37): alpha (x) X + beta (x) V + beta^T (x) V^T < 0, V = A X + B_u Y;
* prescribed r_max (5.41): L +/- r_max (S_T X + X S_T^T) < 0 (Theorem 5.3).

Objectives share the one X: the combination is conservative (each norm is bounded with
its own Lyapunov function in the exact analysis) but every bound is certified.

Strict inequalities are imposed with a margin, F <= -eps I, in the scaled coordinates
of :mod:`dpdesign.control.lmi.conditioning`; every inequality is re-checked in float64 by
:func:`check_lmis` at the decoded solution with a round-off tolerance.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.control.lmi.regions import RegionPiece

if TYPE_CHECKING:  # pragma: no cover - annotations only; cvxpy is imported where a problem is built
    import cvxpy as cp

#: margin of the strict LMIs in scaled coordinates (F <= -EPS_LMI I)
EPS_LMI = 1e-7
#: the r_max constraint is imposed at r_max (1 + RMAX_DESIGN_MARGIN) so that the
#: independent bisection (relative bracket 1e-3) certifies at least the prescribed value
RMAX_DESIGN_MARGIN = 2.5e-3
#: leave out X > 0 when a disk LMI implies it
DROP_X_CONE = True


@dataclass(frozen=True)
class DesignGoals:
    """What the synthesis must achieve (original units; rates in rad/s).

    ``objective`` ('hinf' or 'h2') is minimised; ``hinf_bound`` and ``h2_bound`` are
    upper bounds (either may bound the objective itself); ``region`` the LMI-region
    pieces intersected (5.36); ``rmax_rad_s`` the prescribed yaw-rate bound (5.41).
    """

    objective: str
    hinf_bound: float | None = None
    h2_bound: float | None = None
    region: tuple[RegionPiece, ...] = ()
    rmax_rad_s: float | None = None
    #: accept only designs with ||K||_2 <= max_gain (original units; :mod:`.gainbound`); None:
    #: automatic, and only when the unbounded problem's infimum is approached by high gain
    max_gain: float | None = None
    #: accepted relative suboptimality of a pure H-inf objective's Riccati design (:mod:`.riccati`;
    #: None: its default); near the optimum the gain grows without bound
    suboptimality: float | None = None
    #: the user's time budget of the synthesis in seconds (a run setting carried with the goals: the
    #: spec's ``design.time_limit_s`` or ``dpdesign synth --time-limit``); None: no budget
    time_limit_s: float | None = None

    def __post_init__(self):
        if self.objective not in OBJECTIVES:
            raise ValueError(f"objective must be one of {sorted(OBJECTIVES)}; got {self.objective!r}")

    @property
    def single_objective(self) -> bool:
        """A pure H-inf or H2 objective: no bound, region, r_max or gain bound."""
        return not self.groups() and self.max_gain is None

    @property
    def uses_hinf(self) -> bool:
        return self.objective == "hinf" or self.hinf_bound is not None

    @property
    def uses_h2(self) -> bool:
        return self.objective == "h2" or self.h2_bound is not None

    def groups(self) -> tuple[str, ...]:
        """The constraint sets that can be dropped to diagnose an infeasible design."""
        g = []
        if self.hinf_bound is not None:
            g.append("hinf_bound")
        if self.h2_bound is not None:
            g.append("h2_bound")
        if self.region:
            g.append("region")
        if self.rmax_rad_s is not None:
            g.append("rmax")
        return tuple(g)


OBJECTIVES = {"hinf": "H-inf norm (bounded-real lemma, (5.31))", "h2": "H2 norm ((5.33))"}
GROUP_TEXT = {
    "hinf_bound": "the H-inf bound",
    "h2_bound": "the H2 bound",
    "region": "the pole region",
    "rmax": "the prescribed r_max (5.41)",
}


def hinf_form(uses_hinf: bool, uses_h2: bool) -> str:
    """'square' for mixed H2 + H-inf designs, else 'linear'.

    The two forms of the bounded-real LMI are related by X_lin = X_sq / g (congruence with
    diag(g^-1/2 I, g^1/2 I, g^-1/2 I)); every other LMI except the H2 ones is homogeneous
    in (X, Y), so for H-inf alone (with regions and r_max) both give the same optimum.  With
    H2, whose LMIs L + B_w B_w^T < 0 and [[Z, C_2 X + D_2u Y], [., X]] > 0 are not
    homogeneous, a common X in the linear form couples the H2 Gramian bound X with g times
    the H-inf one, g being the H-inf level in the *internally scaled* outputs z / g_inf:
    the feasible set would depend on the heuristic output scaling g_inf.  In the squared
    form X^-1 is the storage function of both objectives (the standard mixed design of
    Scherer, Gahinet and Chilali), and every internal scaling is an exact congruence of it:
    outputs z -> z / s (C_z, D_zu, D_zw and t scaled by 1/s, 1/s, 1/s, 1/s^2: congruence
    with diag(I, I, s I)), states x -> T x (X -> T X T, congruence with diag(T, I, I)),
    inputs (Y -> S_u^-1 Y T); so the feasible set in the original units does not depend on
    any of them."""
    return "square" if (uses_hinf and uses_h2) else "linear"


def _sym(F):
    return 0.5 * (F + F.T)


def lyap(p: LtiPlant, X, Y):
    """L(X, Y) = A X + X A^T + B_u Y + Y^T B_u^T (cvxpy or numpy)."""
    V = p.A @ X + p.B_u @ Y
    return V + V.T


def brl_matrix(p: LtiPlant, X, Y, g, lib=np):
    """The bounded-real matrix of (5.31), linear in g."""
    nz, nw = p.C_z.shape[0], p.B_w.shape[1]
    CX = p.C_z @ X + p.D_zu @ Y
    if lib is np:
        return np.block([[lyap(p, X, Y), p.B_w, CX.T],
                         [p.B_w.T, -g * np.eye(nw), p.D_zw.T],
                         [CX, p.D_zw, -g * np.eye(nz)]])
    return lib.bmat([[lyap(p, X, Y), p.B_w, CX.T],
                     [p.B_w.T, -g * np.eye(nw), p.D_zw.T],
                     [CX, p.D_zw, -g * np.eye(nz)]])


def brl_sq_matrix(p: LtiPlant, X, Y, t, lib=np):
    """The gamma^2-normalised bounded-real matrix, linear in t = g^2 (mixed designs)."""
    nz, nw = p.C_z.shape[0], p.B_w.shape[1]
    CX = p.C_z @ X + p.D_zu @ Y
    if lib is np:
        return np.block([[lyap(p, X, Y), p.B_w, CX.T],
                         [p.B_w.T, -np.eye(nw), p.D_zw.T],
                         [CX, p.D_zw, -t * np.eye(nz)]])
    return lib.bmat([[lyap(p, X, Y), p.B_w, CX.T],
                     [p.B_w.T, -np.eye(nw), p.D_zw.T],
                     [CX, p.D_zw, -t * np.eye(nz)]])


def h2_matrices(p: LtiPlant, X, Y, Z, lib=np):
    """(L + B_w B_w^T, [[Z, C_2 X + D_2u Y], [., X]]) of (5.33)."""
    CX = p.h2_C @ X + p.h2_D @ Y
    L = lyap(p, X, Y) + p.B_w @ p.B_w.T
    if lib is np:
        return L, np.block([[Z, CX], [CX.T, X]])
    return L, lib.bmat([[Z, CX], [CX.T, X]])


def region_matrix(piece: RegionPiece, p: LtiPlant, X, Y, lib=np):
    """alpha (x) X + beta (x) V + beta^T (x) V^T of (5.37)."""
    V = p.A @ X + p.B_u @ Y
    if lib is np:
        return piece.lmi(X, V)
    return lib.kron(piece.alpha, X) + lib.kron(piece.beta, V) + lib.kron(piece.beta.T, V.T)


def rmax_matrices(p: LtiPlant, X, Y, r):
    """L +/- r (S_T X + X S_T^T) of (5.41)."""
    L = lyap(p, X, Y)
    R = p.S_T @ X + X @ p.S_T.T
    return L + r * R, L - r * R


@dataclass
class LmiVariables:
    X: cp.Variable
    Y: cp.Variable
    g: cp.Variable | None = None      # H-inf level (scaled); t = g^2 in the 'square' form
    Z: cp.Variable | None = None      # H2 slack (scaled)
    params: dict = field(default_factory=dict)
    hinf_form: str = "linear"


def hinf_level(v) -> float | None:
    """The (scaled) H-inf level g of a solved problem, whatever its form."""
    if v.g is None or v.g.value is None:
        return None
    val = float(v.g.value)
    return float(np.sqrt(max(val, 0.0))) if v.hinf_form == "square" else val


def build_constraints(p: LtiPlant, goals: DesignGoals, groups: tuple[str, ...], eps: float = EPS_LMI):
    """cvxpy variables, constraints and objective of the design restricted to ``groups``
    (the objective's own LMIs are always present; ``goals.objective`` is minimised).  Bounds and r_max are Parameters so
    that the compiled problem is reused when only their values change."""
    import cvxpy as cp

    n, m = p.n, p.m
    X = cp.Variable((n, n), symmetric=True)
    Y = cp.Variable((m, n))
    v = LmiVariables(X, Y)
    # X > 0; implied by a disk LMI (its diagonal blocks are -q X < 0), then left out to keep
    # the conic problem small (the interior-point cost grows with the cube of the cone sizes)
    has_disk = "region" in groups and any(pc.kind == "disk" for pc in goals.region)
    cons = [] if (has_disk and DROP_X_CONE) else [X >> eps * np.eye(n)]
    use_hinf = goals.objective == "hinf" or "hinf_bound" in groups
    use_h2 = goals.objective == "h2" or "h2_bound" in groups
    if not use_hinf and not use_h2:  # pragma: no cover - objective always present
        raise ValueError("no norm objective")
    v.hinf_form = hinf_form(use_hinf, use_h2)
    if use_hinf:
        v.g = cp.Variable(nonneg=True)
        if v.hinf_form == "square":
            F = brl_sq_matrix(p, X, Y, v.g, lib=cp)
        else:
            F = brl_matrix(p, X, Y, v.g, lib=cp)
        cons.append(_sym(F) << -eps * np.eye(F.shape[0]))
        if "hinf_bound" in groups:
            key = "hinf_bound_sq" if v.hinf_form == "square" else "hinf_bound"
            v.params[key] = cp.Parameter(nonneg=True)
            cons.append(v.g <= v.params[key])
    if use_h2:
        n2 = p.h2_C.shape[0]
        v.Z = cp.Variable((n2, n2), symmetric=True)
        L, W = h2_matrices(p, X, Y, v.Z, lib=cp)
        cons.append(_sym(L) << -eps * np.eye(n))
        cons.append(_sym(W) >> 0)
        if "h2_bound" in groups:
            v.params["h2_bound_sq"] = cp.Parameter(nonneg=True)
            cons.append(cp.trace(v.Z) <= v.params["h2_bound_sq"])
    if "region" in groups:
        for piece in goals.region:
            F = region_matrix(piece, p, X, Y, lib=cp)
            cons.append(_sym(F) << -eps * np.eye(F.shape[0]))
    if "rmax" in groups:
        if p.S_T is None:
            raise ValueError("a prescribed r_max needs the rotation structure S_T of the plant")
        r = cp.Parameter(nonneg=True)
        v.params["rmax"] = r
        Lp, Lm = rmax_matrices(p, X, Y, r)
        cons.append(_sym(Lp) << -eps * np.eye(n))
        cons.append(_sym(Lm) << -eps * np.eye(n))
    obj = v.g if goals.objective == "hinf" else cp.trace(v.Z)
    return v, cons, cp.Minimize(obj)


@dataclass(frozen=True)
class LmiCheck:
    """Float64 re-check of one inequality: lambda_max of the matrix that must be negative."""

    name: str
    lambda_max: float
    tol: float
    #: where the matrix was formed: "float64", or "double-double" (:mod:`dpdesign.certify.brl`: formed
    #: with a rigorous rounding bound, which ``tol`` includes)
    arithmetic: str = "float64"

    @property
    def ok(self) -> bool:
        return self.lambda_max < -self.tol

    def as_dict(self) -> dict:
        d = {"lambda_max": self.lambda_max, "tol": self.tol, "ok": self.ok}
        if self.arithmetic != "float64":
            d["arithmetic"] = self.arithmetic
        return d


def _neg_check(name: str, F: np.ndarray) -> LmiCheck:
    F = _sym(F)
    tol = 100.0 * F.shape[0] * np.finfo(float).eps * max(np.linalg.norm(F, 2), 1e-300)
    return LmiCheck(name, float(np.linalg.eigvalsh(F)[-1]), float(tol))


#: the relative back-offs of a level tried in turn by the float64 re-check, smallest first (finer
#: between 1e-6 and 1e-4, where the stiff near-optimal Riccati designs of 40-80 states first pass:
#: random_plant(40) pure H-inf certified 8e-5 above the optimum instead of 1.1e-4)
LADDER = (0.0, 1e-9, 1e-8, 1e-7, 1e-6, 2e-6, 5e-6, 1e-5, 2e-5, 3e-5, 5e-5, 7e-5, 1e-4)

#: the float64 re-check of one inequality and the symmetric part, for the other synthesis modules
neg_check = _neg_check
sym = _sym


def certify_hinf_level(p: LtiPlant, X: np.ndarray, Y: np.ndarray, g: float,
                       form: str = "linear") -> tuple[float, LmiCheck]:
    """Smallest g (1 + delta), delta on a ladder, at which (5.31) holds in float64.  In the
    'square' form ``g`` is t = gamma^2 and the certified gamma = sqrt(t (1 + delta)) is returned."""
    chk = None
    for d in LADDER:
        gc = g * (1 + d)
        F = brl_sq_matrix(p, X, Y, gc) if form == "square" else brl_matrix(p, X, Y, gc)
        chk = _neg_check("hinf_brl", F)
        if chk.ok:
            return (float(np.sqrt(gc)) if form == "square" else gc), chk
    return float("nan"), chk


def certify_h2_level(p: LtiPlant, X: np.ndarray, Y: np.ndarray, Z: np.ndarray) -> tuple[float, LmiCheck, LmiCheck]:
    """trace of the smallest Z + delta I (delta on a ladder) with [[Z, CX], [., X]] > 0; the
    Lyapunov part L + B_w B_w^T < 0 is checked as is."""
    L, _ = h2_matrices(p, X, Y, Z)
    lchk = _neg_check("h2_lyapunov", L)
    zn = max(np.linalg.norm(Z, 2), 1e-300)
    wchk = None
    for d in LADDER:
        Zc = Z + d * zn * np.eye(Z.shape[0])
        _, W = h2_matrices(p, X, Y, Zc)
        wchk = _neg_check("h2_schur", -W)
        if wchk.ok:
            return float(np.trace(Zc)), lchk, wchk
    return float("nan"), lchk, wchk


def check_lmis(p: LtiPlant, goals: DesignGoals, groups: tuple[str, ...], X: np.ndarray, Y: np.ndarray,
               g: float | None, Z: np.ndarray | None, r_design: float | None, form: str = "linear") -> dict:
    """Float64 re-check of every inequality at the decoded (scaled) solution.

    Returns ``{"checks": {name: LmiCheck}, "hinf_level": gamma_c, "h2_level_sq": trace Z_c}`` 
    """
    checks: dict[str, LmiCheck] = {}
    X = _sym(X)
    checks["X_positive"] = _neg_check("X_positive", -X)
    out = {"checks": checks, "hinf_level": None, "h2_level_sq": None}
    if g is not None:
        gc, c = certify_hinf_level(p, X, Y, g, form)
        checks["hinf_brl"] = c
        out["hinf_level"] = gc
    if Z is not None:
        tz, lc, wc = certify_h2_level(p, X, Y, _sym(Z))
        checks["h2_lyapunov"], checks["h2_schur"] = lc, wc
        out["h2_level_sq"] = tz
    if "region" in groups:
        for piece in goals.region:
            checks[f"region: {piece.label}"] = _neg_check(f"region {piece.label}", region_matrix(piece, p, X, Y))
    if "rmax" in groups and r_design is not None:
        Lp, Lm = rmax_matrices(p, X, Y, r_design)
        checks["rmax_plus"] = _neg_check("rmax +", Lp)
        checks["rmax_minus"] = _neg_check("rmax -", Lm)
    return out
