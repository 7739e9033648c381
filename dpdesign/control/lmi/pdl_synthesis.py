"""Robust state feedback over a loading set with a parameter-dependent Lyapunov matrix: ONE gain
u = -K x for every plant of the convex hull of the vertex plants, each vertex with its own X_i and
one common slack G (dilated LMIs), opt-in beside the common-X synthesis of :mod:`.robust_synthesis`
(``design.robust: parameter_dependent``; ``true`` stays the common X).

**The inequality used** (a Finsler-type dilation of the dual Lyapunov / bounded-real inequality with
a fixed scalar a > 0, as in Pipeleers, Demeulenaere, Swevers and Vandenberghe, "Extended LMI
characterizations for stability and performance of linear systems", Systems & Control Letters 58
(2009) 510-518, and Ebihara and Hagiwara, "New dilated LMI characterizations for continuous-time
multiobjective controller synthesis", Automatica 40 (2004) 2003-2009; the exact statement and its
proof are these, checked numerically in ``tests/test_pdl_synthesis.py``).  Let Q be symmetric,
E, F (q x n) and X = X^T (n x n); for any G (n x n) and a > 0 put

    M = [[Q + E G F^T + F G^T E^T,  F (X - G^T) + a E G],
         [(X - G) F^T + a G^T E^T,  -a (G + G^T)]].

With N = [I_q, E]:  N M N^T = Q + E X F^T + F X E^T  (expand: the G terms cancel).  N has full row
rank, so **M < 0 implies Q + E X F^T + F X E^T < 0**, and M < 0 forces G + G^T > 0 (G invertible).

Applied, in the variables (X_i, G, Y, g) with the gain **K = -Y G^-1** (so A_cl G = A G + B_u Y,
C_cl G = C_z G + D_zu Y, the sign convention of (5.32)), to the bounded-real lemma (5.31) in its dual
form: E = [A_cl; 0; C_cl], F = [I; 0; 0], Q = [[0, B_w, 0], [B_w^T, -g I, D_zw^T], [0, D_zw, -g I]]
(:func:`dilated_brl`).  M_brl < 0 with X_i > 0 gives [[A_cl X + X A_cl^T, B_w, X C_cl^T],
[., -g I, D_zw^T], [C_cl X, D_zw, -g I]] < 0, hence A_cl Hurwitz and ||T_zw||_inf < g.

**Theorem used (scope** :attr:`PdlScope.HINF`, **the default).**  If, for a fixed a > 0, a symmetric
G > 0, Y, g and X_1..X_N > 0 satisfy at every vertex plant i

    M_brl(plant_i, X_i, G, Y, g, a) < 0,   region (5.37) and r_max (5.41) LMIs of :mod:`.objectives`
    at plant_i with X := G and Y,

then with K = -Y G^-1 every plant of the convex hull sum_i l_i plant_i (l_i >= 0, sum l_i = 1) has
||T_zw||_inf < g (its own Lyapunov matrix X(l)^-1, X(l) = sum_i l_i X_i), its poles in the region and
r_max (Corollary 5.1) at least r (the one Lyapunov matrix G^-1, as the common-X synthesis).
Proof: M_brl is, for fixed (G, Y, g, a), jointly affine in the plant data (A, B_u, B_w, C_z, D_zu,
D_zw) and X, so M_brl(plant(l), X(l)) = sum_i l_i M_brl(plant_i, X_i) < 0, and the lemma applies at
every l; the region and r_max LMIs are affine in the plant data (the rotation term r S_T is affine
in r, so its vertices are +/- r at every loading vertex) with G common.  With the scope
:attr:`PdlScope.ALL` G is a general matrix and the region pieces and the r_max are dilated too, each
with X_i: E = beta (x) A_cl, Q = alpha (x) X, slack I (x) G for a piece of (5.37)
(:func:`dilated_region`; for a disk |z + c| < q the parameter-free discrete-time form
[[-q X, V], [V^T, -q (G + G^T - X)]] < 0, V = (A + c I) G + B_u Y, of de Oliveira, Bernussou and
Geromel, "A new discrete-time robust stability condition", Systems & Control Letters 37 (1999) 261-265:
G + G^T - X <= G^T X^-1 G and the congruence diag(I, G^-1) give the disk LMI (5.37) at X), and
E = A_cl +/- r S_T for (5.41) (:func:`dilated_stability`): every goal then has its own X(l).  On the
shipped problem its sector cones (4 n) make one Clarabel solve take minutes (``ALL`` is measured in
benchmarks/bench_robust_synthesis.py only on request), hence the default.

**Mirror symmetry.**  With one port-starboard signature J for every plant
(:func:`.conic.common_mirror_signature`), the mirror image (J X_i J, J G J, J_u Y J, g) of a feasible
point is feasible (each dilated inequality is mapped onto itself by the congruence with the signature
of its rows, the two r_max inequalities onto each other), so the average, with exact zeros where the
signatures differ, is feasible with the same level: the solver's point is replaced by it before the
float64 re-check and K = -Y G^-1 has J_u K J = K exactly (as in :mod:`.robust_synthesis`).

**Common X is a special case only as a -> 0.**  With G = X_i = X and Y the common-X point, M_brl is
[[Phi, a V], [a V^T, -2 a X]] with Phi the common-X BRL matrix and V = [A_cl X; 0; C_cl X]; by the
Schur complement it is negative iff Phi + (a / 2) V X^-1 V^T < 0, true for every a below some
a_0 > 0 when Phi < 0 strictly, not in general for a larger a (the region and r_max LMIs of the
default scope are those of the common X itself).  At a fixed a the dilated level can therefore
exceed the common-X level (by O(a)); the line search over the fixed grid :data:`ALPHA_GRID` (relative
to the time scale 1 / ||A_nominal|| of the scaled nominal plant) includes a small a so that the best
level is the common-X level up to O(a) or better.

A nominal plant inside the hull of the vertices (:func:`hull_weights`: the shipped loading box is,
its centre being the mean of two vertex plants) gets no LMIs of its own; it is re-checked in float64
at X_nominal = sum_i l_i X_i.

Scope: objective ``hinf`` with optional ``hinf_bound``, every region piece and the prescribed
r_max.  H2 objectives or bounds and a gain bound are refused with a SpecError naming the key
(:func:`check_scope`).

Numerics and certification, as the common-X path: the problem is posed in the scaled coordinates of
the nominal plant (:func:`.conditioning.choose_scaling`), one problem per grid point a,
solved with Clarabel, then SCS; a solve that does not end ``optimal`` is never certified.  At the
decoded point every inequality (X_i > 0 and every M at every vertex, with Y = -K_s G recomputed from
the decoded gain) is re-checked in float64 (:func:`.objectives.neg_check`) with the level on the
ladder :data:`.objectives.LADDER`; the closed loop of K is certified independently at every vertex
(:func:`.certificate.certify_closed_loop`: Hamiltonian H-inf norm at most the bound, poles in the
region, r_max at least the prescribed value) and over the set by the robust r_max of one P
(:func:`dpdesign.certify.robust.robust_rmax`), and when one P does not reach the prescribed rate,
by one P_i per vertex (:func:`dpdesign.certify.pdl.pdl_rmax`, started from the one-P certificate).
There is no second stage (:mod:`.unique`): the gain is the solver's point.

Measured (benchmarks/bench_robust_synthesis.py, same run, min of 2, a loaded 2-core machine): on the
shipped cs2-lmi-robust (nominal + 8 vertices; the nominal lies in the hull, so 8 vertex LMI sets)
the default scope takes 27.0 s against 18.2 s for the common X (ratio 1.48; SDP solves 21.1 s
against 13.2 s, 1.61), bound 0.064197295 against 0.064197311: the shipped level is not lowered
(it is set by the thrust weight's DC floor and the common region and r_max), only certified with
per-vertex Lyapunov matrices.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from dpdesign.certify.pdl import PdlRmaxResult, pdl_rmax
from dpdesign.certify.robust import RobustRmaxResult, robust_rmax
from dpdesign.control.lmi.certificate import IndependentCertificate, certify_closed_loop
from dpdesign.control.lmi.conditioning import Scaling, choose_scaling
from dpdesign.control.lmi.conic import common_mirror_signature
from dpdesign.control.lmi.objectives import (
    DROP_X_CONE,
    EPS_LMI,
    LADDER,
    RMAX_DESIGN_MARGIN,
    DesignGoals,
    LmiCheck,
    neg_check,
    region_matrix,
    rmax_matrices,
)
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.control.lmi.regions import RegionPiece
from dpdesign.control.lmi.results import Attempt, LmiResult
from dpdesign.control.lmi.robust_synthesis import RobustLmiResult
from dpdesign.control.lmi.unique import SecondStage, Uniqueness
from dpdesign.core.errors import NumericalError, SpecError
from dpdesign.core.solvers import SolverStatus, solve, solver_version

SOLVERS = ("CLARABEL", "SCS")
#: why a parameter-dependent design keeps its first-stage point
NO_SECOND_STAGE = ("no second stage (unique gain) for the parameter-dependent synthesis: its gain is the solver's "
                   "point and may depend on the BLAS kernel")
#: the dilation parameter a tried, times 1 / ||A_nominal||_2 of the scaled nominal plant (fixed and
#: deterministic; the smallest keeps the common-X point feasible up to O(a))
ALPHA_GRID = (0.01, 0.1)
class PdlOutcome(StrEnum):
    """How a parameter-dependent synthesis ended."""

    CERTIFIED = "certified"                 # every check passed, every vertex and the set
    NOT_CERTIFIED = "not_certified"         # the LMIs re-verified, an independent certificate did not pass


class PdlScope(StrEnum):
    """Which inequalities get one X_i per vertex (the rest use the one symmetric G as Lyapunov matrix)."""

    HINF = "hinf"       # the bounded-real lemma dilated with X_i; region and r_max with the common G = G^T
    ALL = "all"         # every inequality dilated with X_i and a general slack G (far larger cones)


def check_scope(goals: DesignGoals) -> None:
    """Raise SpecError naming the key of a goal the dilated formulation does not cover."""
    if goals.objective != "hinf":
        raise SpecError(None, "design.objective", "objective: hinf for design.robust: parameter_dependent",
                        f"objective: {goals.objective}")
    if goals.h2_bound is not None:
        raise SpecError(None, "design.h2_bound", "no h2_bound for design.robust: parameter_dependent (H-inf, "
                        "region and r_max only)", f"h2_bound: {goals.h2_bound}")
    if goals.max_gain is not None:
        raise SpecError(None, "design.max_gain", "no max_gain for design.robust: parameter_dependent",
                        f"max_gain: {goals.max_gain}")


def _block(rows, lib):
    return np.block(rows) if lib is np else lib.bmat(rows)


def dilated_stability(EG, X, G, a, lib=np):
    """M of the module docstring with Q = 0, F = I: [[EG + EG^T, X - G^T + a EG], [., -a (G + G^T)]]
    (``EG`` = E G = (A +/- r S_T) G + B_u Y for the r_max (5.41))."""
    return _block([[EG + EG.T, X - G.T + a * EG], [X - G + a * EG.T, -a * (G + G.T)]], lib)


def dilated_region(piece: RegionPiece, p: LtiPlant, X, G, Y, a, lib=np):
    """The dilated inequality of one region piece (5.37) at plant ``p`` (must be negative definite):
    for a disk |z + c| < q, [[-q X, V], [V^T, -q (G + G^T - X)]], V = (A + c I) G + B_u Y (module docstring,
    de Oliveira, Bernussou and Geromel); else M of the module docstring with Q = alpha (x) X,
    E = beta (x) A_cl, F = I and the slack I (x) G."""
    AG = p.A @ G + p.B_u @ Y
    kron = np.kron if lib is np else lib.kron
    if piece.kind == "disk":
        q, c = -float(piece.alpha[0, 0]), float(piece.alpha[0, 1])
        V = AG + c * G
        return _block([[-q * X, V], [V.T, -q * (G + G.T - X)]], lib)
    Ik = np.eye(piece.order)
    BG = kron(piece.beta, AG)
    return _block([[kron(piece.alpha, X) + BG + BG.T, kron(Ik, X - G.T) + a * BG],
                   [kron(Ik, X - G) + a * BG.T, -a * kron(Ik, G + G.T)]], lib)


def dilated_brl(p: LtiPlant, X, G, Y, g, a, lib=np):
    """M of the module docstring for the dual bounded-real lemma (5.31): rows (x, w, z, slack)."""
    n, nw, nz = p.n, p.B_w.shape[1], p.C_z.shape[0]
    AG = p.A @ G + p.B_u @ Y
    CG = p.C_z @ G + p.D_zu @ Y
    Z = np.zeros
    return _block([[AG + AG.T, p.B_w, CG.T, X - G.T + a * AG],
                   [p.B_w.T, -g * np.eye(nw), p.D_zw.T, Z((nw, n))],
                   [CG, p.D_zw, -g * np.eye(nz), a * CG],
                   [X - G + a * AG.T, Z((n, nw)), a * CG.T, -a * (G + G.T)]], lib)


def dilated_matrices(p: LtiPlant, goals: DesignGoals, X, G, Y, a, r: float | None,
                     lib=np) -> list[tuple[str, object]]:
    """(name, matrix that must be negative definite) of every dilated inequality but the BRL at ``p``:
    every region piece, and the r_max (5.41) with E = A_cl +/- r S_T (none without r)."""
    out = [(f"region: {pc.label}", dilated_region(pc, p, X, G, Y, a, lib)) for pc in goals.region]
    if r is not None:
        AG = p.A @ G + p.B_u @ Y
        SG = p.S_T @ G
        out += [("rmax_plus", dilated_stability(AG + r * SG, X, G, a, lib)),
                ("rmax_minus", dilated_stability(AG - r * SG, X, G, a, lib))]
    return out


def _sym(F):
    return 0.5 * (F + F.T)


@dataclass(frozen=True)
class VertexCheck:
    """The float64 re-check at one vertex: every inequality and the level it certifies."""

    vertex: str
    checks: tuple[LmiCheck, ...]
    level: float            # certified H-inf level (original units), nan if none

    @property
    def ok(self) -> bool:
        return all(c.ok for c in self.checks) and bool(np.isfinite(self.level))


def quadratic_matrices(p: LtiPlant, goals: DesignGoals, G, Y, r: float | None, lib=np) -> list[tuple[str, object]]:
    """(name, matrix that must be negative definite) of the region (5.37) and r_max (5.41) LMIs of
    the common-X synthesis with the symmetric slack G as its X (:mod:`.objectives`): scope
    :attr:`PdlScope.HINF`."""
    out = [(f"region: {pc.label}", region_matrix(pc, p, G, Y, lib=lib)) for pc in goals.region]
    if r is not None:
        Lp, Lm = rmax_matrices(p, G, Y, r)
        out += [("rmax_plus", Lp), ("rmax_minus", Lm)]
    return out


def recheck_vertex(label: str, ps: LtiPlant, goals: DesignGoals, Xi: np.ndarray, G: np.ndarray, Y: np.ndarray,
                   g: float, a: float, r: float | None, g_inf: float, scope: PdlScope = PdlScope.HINF) -> VertexCheck:
    """Every inequality of the dilated formulation at one (scaled) vertex, in float64; the level is
    the smallest g (1 + delta), delta on :data:`.objectives.LADDER`, at which M_brl < 0."""
    Xi = _sym(Xi)
    checks = [neg_check("X_positive", -Xi)]
    if scope is PdlScope.ALL:
        pieces = dilated_matrices(ps, goals, Xi, G, Y, a, r)
    else:
        checks.append(neg_check("G_symmetric_positive", -_sym(G)))
        pieces = quadratic_matrices(ps, goals, _sym(G), Y, r)
    for name, F in pieces:
        checks.append(neg_check(name, F))
    level, brl = float("nan"), None
    for d in LADDER:
        brl = neg_check("hinf_brl", dilated_brl(ps, Xi, G, Y, g * (1 + d), a))
        if brl.ok:
            level = g * (1 + d) * g_inf
            break
    assert brl is not None
    return VertexCheck(label, tuple(checks) + (brl,), float(level))


@dataclass(frozen=True)
class PdlSynthesisResult:
    """A certified parameter-dependent robust design (original units): the gain, the level that
    bounds the H-inf norm at every plant of the hull, the per-vertex re-checks and certificates."""

    outcome: PdlOutcome
    K: np.ndarray
    hinf_bound: float
    alpha: float                                       # the dilation parameter a (scaled time units)
    vertices: tuple[str, ...]
    vertex_checks: tuple[VertexCheck, ...]
    vertex_certificates: tuple[IndependentCertificate, ...]
    robust_rmax: RobustRmaxResult | None               # one P over the set
    pdl_rmax: PdlRmaxResult | None                     # one P_i per vertex, when one P is not enough
    solver: str
    status: str
    attempts: tuple[Attempt, ...]
    alpha_levels: tuple[tuple[float, float], ...]      # (a, certified level or nan) of every grid point
    solve_s: float                                     # time in the SDP solves
    elapsed_s: float
    failures: tuple[str, ...] = ()                     # why an independent certificate did not pass
    scaling: Scaling | None = None                     # the coordinates the LMIs were posed in
    X_nominal: np.ndarray | None = None                # the nominal plant's X (scaled; sum l_i X_i inside the hull)
    rmax_design_rad_s: float | None = None             # the rate at which (5.41) was imposed

    @property
    def ok(self) -> bool:
        return self.outcome is PdlOutcome.CERTIFIED

    @property
    def set_rmax_rad_s(self) -> float | None:
        """The r_max certified over the set by the analysis (P_i when it was needed, else one P)."""
        if self.pdl_rmax is not None:
            return self.pdl_rmax.rmax_rad_s
        return None if self.robust_rmax is None else self.robust_rmax.rmax_rad_s

    @property
    def worst_hinf_achieved(self) -> tuple[float, str]:
        return max((c.hinf_achieved or 0.0, n) for c, n in zip(self.vertex_certificates, self.vertices))

    def as_robust(self, nominal: LtiPlant, goals: DesignGoals) -> RobustLmiResult:
        """The design as the common-X synthesis reports one (:class:`.robust_synthesis.RobustLmiResult`,
        what the gain file's ``lmi`` section holds), its nominal view with X the nominal plant's X_i and
        Y = -K X; the dilated record in ``parameter_dependent``."""
        sc, Xs = self.scaling, self.X_nominal
        assert sc is not None and Xs is not None
        Ks = (self.K / sc.S_u[:, None]) / sc.T[None, :]
        Ys = -Ks @ Xs
        res = LmiResult(nominal, goals, self.K, sc.unscale_X(Xs), (sc.S_u[:, None] * Ys) / sc.T[None, :],
                        self.hinf_bound, None, self.rmax_design_rad_s,
                        {c.name: c for c in self.vertex_checks[0].checks}, self.vertex_certificates[0], self.solver,
                        self.status, solver_version(self.solver), sc, attempts=list(self.attempts),
                        synthesis_s=self.elapsed_s)
        res.second_stage = SecondStage(Uniqueness.FIRST_STAGE, reason=NO_SECOND_STAGE)
        return RobustLmiResult(res, self.vertices, self.hinf_bound, self.vertex_certificates, self.robust_rmax,
                               tuple(c.level for c in self.vertex_checks), list(self.attempts), self.elapsed_s,
                               parameter_dependent=self.as_dict())

    def as_dict(self) -> dict:
        w = self.worst_hinf_achieved
        return {"lyapunov": "parameter_dependent", "outcome": str(self.outcome), "hinf_bound": self.hinf_bound,
                "alpha": self.alpha, "vertices": list(self.vertices),
                "vertex_hinf_levels": [c.level for c in self.vertex_checks],
                "worst_hinf_achieved": w[0], "worst_hinf_at": w[1],
                "alpha_levels": [list(t) for t in self.alpha_levels],
                "set_rmax_rad_s": self.set_rmax_rad_s, "solver": self.solver, "status": self.status,
                "solve_s": self.solve_s, "elapsed_s": self.elapsed_s,
                "failures": list(self.failures)}


def hull_weights(p: LtiPlant, vertices: list[LtiPlant]) -> np.ndarray | None:
    """Weights l >= 0, sum l = 1, with p = sum_i l_i vertices_i in every matrix of the plant (the
    nominal loading inside the box: the plant is affine in (M^-1, M^-1 D)), or None if there are none
    to 1e-12 relative (non-negative least squares)."""
    from scipy.optimize import nnls

    def data(q: LtiPlant) -> np.ndarray:
        return np.concatenate([np.ravel(x) for x in (q.A, q.B_u, q.B_w, q.C_z, q.D_zu, q.D_zw)])

    if not vertices:
        return None
    cols = np.column_stack([np.r_[data(v), 1.0] for v in vertices])
    rhs = np.r_[data(p), 1.0]
    scale = np.max(np.abs(cols), axis=1)
    scale[scale == 0] = 1.0
    w, _ = nnls(cols / scale[:, None], rhs / scale)
    res = np.max(np.abs(cols @ w - rhs) / scale)
    return w / np.sum(w) if res <= 1e-12 else None


def pdl_lmi_synthesis(nominal: LtiPlant, vertex_plants: list[LtiPlant], names: list[str], goals: DesignGoals,
                      rmax_rtol: float = 1e-3, alphas: tuple[float, ...] = ALPHA_GRID,
                      scope: PdlScope = PdlScope.HINF) -> PdlSynthesisResult:
    """One K for ``nominal`` and every plant of ``vertex_plants`` (named ``names``) with one X_i per
    plant and a common slack G (module docstring); raises SpecError for a goal out of scope
    (:func:`check_scope`) and NumericalError when no grid point and solver re-verifies.

    Parameters
    ----------
    nominal : LtiPlant
        The nominal plant (a vertex of its own; its scaling is used for all).
    vertex_plants : list of LtiPlant
        The vertex plants of the set.
    names : list of str
        Their names.
    goals : DesignGoals
        Objective ``hinf``, optional ``hinf_bound``, half-plane region pieces, r_max.
    rmax_rtol : float
        Relative bracket of the independent r_max certificates.
    alphas : tuple of float
        The dilation grid, relative to 1 / ||A_nominal||_2 in scaled coordinates.
    scope : PdlScope
        Which inequalities have one X_i per vertex (:attr:`PdlScope.HINF`: the bounded-real lemma).

    Returns
    -------
    PdlSynthesisResult
    """
    import cvxpy as cp

    t0 = time.perf_counter()
    check_scope(goals)
    plants = [nominal] + list(vertex_plants)
    labels = ["nominal"] + list(names)
    if goals.rmax_rad_s is not None and nominal.S_T is None:
        raise SpecError(None, "design.rmax_deg_s", "a plant with the rotation structure S_T for a prescribed r_max")
    sc = choose_scaling(nominal)
    scaled = [sc.scale_plant(p) for p in plants]
    # port-starboard symmetry of every plant: the solver's point averaged with its mirror image (the
    # dilated, region and r_max LMIs map onto themselves or each other under the mirror congruence, so
    # the average is feasible with the same level), the gain exactly symmetric
    sig = common_mirror_signature(plants)
    mirror = None if sig is None else sig.x
    # the nominal plant inside the hull of the vertices needs no LMIs of its own: X_nominal = sum l_i X_i
    w_nom = hull_weights(scaled[0], scaled[1:])
    lmi_plants = scaled if w_nom is None else scaled[1:]
    n, m = nominal.n, nominal.m
    r_design = None if goals.rmax_rad_s is None else goals.rmax_rad_s * (1 + RMAX_DESIGN_MARGIN)
    t_scale = 1.0 / max(float(np.linalg.norm(scaled[0].A, 2)), 1e-12)
    has_disk = any(pc.kind == "disk" for pc in goals.region)

    def problem(av: float):
        """The dilated problem at a = av (a plain number: a cvxpy Parameter multiplying every slack
        block makes the compilation far slower than the solve)."""
        full = scope is PdlScope.ALL
        G = cp.Variable((n, n)) if full else cp.Variable((n, n), symmetric=True)
        Y = cp.Variable((m, n))
        Xs = [cp.Variable((n, n), symmetric=True) for _ in lmi_plants]
        g = cp.Variable(nonneg=True)
        cons = [] if full or (has_disk and DROP_X_CONE) else [G >> EPS_LMI * np.eye(n)]
        for ps, X in zip(lmi_plants, Xs):
            if not (full and has_disk and DROP_X_CONE):   # a dilated disk's (1, 1) block -q X_i < 0 implies X_i > 0
                cons.append(X >> EPS_LMI * np.eye(n))
            F = dilated_brl(ps, X, G, Y, g, av, lib=cp)
            cons.append(_sym(F) << -EPS_LMI * np.eye(F.shape[0]))
            pieces = (dilated_matrices(ps, goals, X, G, Y, av, r_design, lib=cp) if full
                      else quadratic_matrices(ps, goals, G, Y, r_design, lib=cp))
            for _, F in pieces:
                cons.append(_sym(F) << -EPS_LMI * np.eye(F.shape[0]))
        if goals.hinf_bound is not None:
            cons.append(g <= goals.hinf_bound / sc.g_inf)
        return cp.Problem(cp.Minimize(g), cons), G, Y, Xs, g

    groups = goals.groups()
    attempts: list[Attempt] = []
    reasons: list[str] = []
    grid: list[tuple[float, float]] = []
    best = None
    solve_s = 0.0
    for rel in alphas:
        av = rel * t_scale
        prob, G, Y, Xs, g = problem(av)
        found = None
        for solver in SOLVERS:
            ts = time.perf_counter()
            out = solve(prob, solver)
            dt = time.perf_counter() - ts
            solve_s += dt
            attempts.append(Attempt(groups, solver, sc.method, out.status, dt, out.error,
                                    note=f"parameter-dependent, a = {rel:g} / ||A||, {len(plants)} plants"))
            if out.status != SolverStatus.OPTIMAL or G.value is None or Y.value is None or g.value is None or any(
                    X.value is None for X in Xs):
                reasons.append(f"a = {rel:g}, {solver}: {out.status}")
                continue
            Gv, Yv = np.array(G.value), np.array(Y.value)
            Xv = [np.array(X.value) for X in Xs]
            if sig is not None:
                Gv, Yv, Xv = sig.symmetric_X(Gv), sig.symmetric_gain(Yv), [sig.symmetric_X(Xi) for Xi in Xv]
            try:
                Ks = -np.linalg.solve(Gv.T, Yv.T).T       # K_s = -Y G^-1
            except np.linalg.LinAlgError:
                reasons.append(f"a = {rel:g}, {solver}: G singular")
                continue
            if sig is not None:
                Ks = sig.symmetric_gain(Ks)
            Yc = -Ks @ Gv
            gv = float(np.asarray(g.value))
            if w_nom is not None:
                Xv = [sum(wi * Xi for wi, Xi in zip(w_nom, Xv))] + Xv
            vc = tuple(recheck_vertex(lab, ps, goals, Xi, Gv, Yc, gv, av, r_design, sc.g_inf, scope)
                       for lab, ps, Xi in zip(labels, scaled, Xv))
            bad = [f"{c.vertex}: {k.name}" for c in vc for k in c.checks if not k.ok]
            if bad or not all(c.ok for c in vc):
                reasons.append(f"a = {rel:g}, {solver}: float64 re-check failed at " + ", ".join(bad[:4]))
                continue
            level = max(c.level for c in vc)
            if goals.hinf_bound is not None and level > goals.hinf_bound:
                reasons.append(f"a = {rel:g}, {solver}: certified level {level:.8g} exceeds the bound")
                continue
            found = (level, av, sc.unscale_gain(Ks), vc, solver, str(out.status), Xv[0])
            break
        grid.append((rel, float("nan") if found is None else found[0]))
        if found is not None and (best is None or found[0] < best[0]):
            best = found
    if best is None:
        raise NumericalError("numerical trouble in the parameter-dependent robust LMI synthesis (not a proof of "
                             f"infeasibility): no grid point re-verified at every vertex ({'; '.join(reasons)}). "
                             "What to change in the spec: a smaller loading set, a looser design.rmax_deg_s or "
                             "design.hinf_bound, or design.robust: true (common X)")
    level, av, K, vc, solver, status, X_nom = best
    certs = tuple(certify_closed_loop(p, goals, K, level, None, rmax_rtol, mirror) for p in plants)
    rr = pr = None
    if goals.rmax_rad_s is not None:
        As = [p.closed_loop(K)["A"] for p in plants]
        rr = robust_rmax(As, labels, nominal.S_T, rmax_rtol, mirror)
        if rr.rmax_rad_s < goals.rmax_rad_s:
            pr = pdl_rmax(As, labels, nominal.S_T, rmax_rtol, mirror, start=(rr.rmax_rad_s, rr.P))
    fails = [f"{lab}: {f}" for lab, c in zip(labels, certs) for f in c.failures]
    set_r = None if rr is None else (pr.rmax_rad_s if pr is not None else rr.rmax_rad_s)
    if set_r is not None and goals.rmax_rad_s is not None and set_r < goals.rmax_rad_s:
        fails.append(f"r_max over the set {set_r:.6g} rad/s below the prescribed {goals.rmax_rad_s:.6g} rad/s")
    outcome = PdlOutcome.NOT_CERTIFIED if fails else PdlOutcome.CERTIFIED
    return PdlSynthesisResult(outcome, K, float(level), av, tuple(labels), vc, certs, rr, pr, solver,
                              status, tuple(attempts), tuple(grid), solve_s, time.perf_counter() - t0, tuple(fails),
                              sc, X_nom, r_design)


__all__ = ["ALPHA_GRID", "PdlOutcome", "PdlScope", "PdlSynthesisResult", "VertexCheck", "check_scope", "dilated_brl",
           "dilated_matrices", "dilated_region", "dilated_stability", "hull_weights", "pdl_lmi_synthesis",
           "quadratic_matrices", "recheck_vertex"]
