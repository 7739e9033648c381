"""Quadratic stability and a quadratic H-inf bound over a polytope of linear systems: ONE Lyapunov
matrix P for every vertex (A_i, B_i, C_i, D_i), per exactly decoupled block, for systems too
large for the parameter-dependent certificates of :mod:`dpdesign.certify.pdl` and
:mod:`dpdesign.certify.pdl_brl` (their dense vertex-pair problems grow with N^2 n^4: the 40-state
observer-controller loop over 8 vertices needs gigabytes).

**Theorem** (quadratic stability and the bounded-real lemma on a polytope; Boyd, El Ghaoui, Feron
and Balakrishnan, *Linear Matrix Inequalities in System and Control Theory*, SIAM 1994, sections
5.1 and 6.3.2; thesis (5.31)).  Let (A, B, C, D)(lambda) = sum_i lambda_i (A_i, B_i, C_i, D_i) over
the unit simplex.  With P fixed, A^T P + P A and

    Phi(A, B, C, D, P, g) = [[A^T P + P A, P B, C^T], [B^T P, -g I, D^T], [C, D, -g I]]

are affine in (A, B, C, D), hence in lambda; so if P > 0 and A_i^T P + P A_i < 0 at every vertex,
then A(lambda)^T P + P A(lambda) < 0 at every lambda (every A(lambda) Hurwitz, also for a parameter
varying in time); and if P > 0 and Phi(A_i, B_i, C_i, D_i, P, g) < 0 at every vertex, then
||C(lambda) (sI - A(lambda))^-1 B(lambda) + D(lambda)||_inf < g at every lambda.

**Blocks.** The states, inputs and outputs are split into the connected components of the union
over the vertices of the sparsity pattern of (A_i, B_i, C_i, D_i) (exact zeros: the system is
exactly block-diagonal after a permutation, at every vertex and so at every lambda; for the DP loop
at psi = 0: surge, and sway with yaw).  The norm of a block-diagonal system is the largest norm of
its blocks, and it is stable iff every block is; so a certificate per block certifies the whole.
One P per block (assembled block-diagonally for the result), each checked on its block: a check of
the whole system at once would set its rounding tolerance by the largest block's entries (the
supply vessel's blocks differ by orders of magnitude) and fail a small block that is fine.

**The proof is the float64 check**: the theorem of :mod:`dpdesign.certify.pdl` with every P_i = P
(for a common P the pair terms are Q_ij + Q_ji = Q_ii + Q_jj and Phi_ij + Phi_ji = Phi_ii + Phi_jj,
so they follow from the vertex terms): :func:`~dpdesign.certify.pdl.check_pdl` and
:func:`~dpdesign.certify.pdl_brl.check_hull_bound` per block, with
rounding bounds on the unsafe side, in the original coordinates.  The SDPs: the stacked margin SDP
(:class:`~dpdesign.certify.margin_sdp.DirectMarginProblem` at r = 0) and the bound of
:func:`~dpdesign.certify.pdl_brl.hull_hinf_bound` with ``common=True``, Clarabel directly in balanced
coordinates.  For the bound, first in the balanced-realisation coordinates of the centre system
(mean_i A_i, [B_1 ... B_N], mean_i C_i; Moore 1981: both Gramians diag(sigma)), in which the P of a
loop with a slow bias pole (1/1856 s) and fast poles (10 rad/s) is well conditioned, its P mapped
back (T^T P T) and re-checked in the original coordinates; when that does not pass, in the
diagonally balanced coordinates alone (the Cybership II sway-yaw block: bound / grid maximum 1.16
against 4 before).  Only a P that passes the float64 check counts: an inaccurate or failed solve is
never a certificate on its own, and no solver status makes a result certified; a failure is
:attr:`QuadraticOutcome.NOT_CERTIFIED` (a common P may still exist, and a parameter-dependent one
for a loading constant in time is less demanding: this certificate is sufficient only).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from dpdesign.certify.margin_sdp import DirectMarginProblem
from dpdesign.certify.pdl import PdlCheck, check_pdl
from dpdesign.certify.pdl_brl import BoundOutcome, HinfHullBound, check_hull_bound, hull_hinf_bound
from dpdesign.certify.scaling import commuting_balance, similarity

#: the bound's SDP margins relative to the block's largest vertex norm, tried in turn: a larger margin
#: is more conservative and better conditioned (the 25-state sway-yaw block of the Cybership II loop
#: with its 1/1856 s bias pole fails at 1e-4 and passes at 1e-3)
EPS_REL = (1e-6, 1e-4, 1e-3, 1e-2)


class QuadraticOutcome(StrEnum):
    CERTIFIED = "certified"
    NOT_HURWITZ = "not-hurwitz"            # a vertex is not Hurwitz: no P can exist
    NOT_CERTIFIED = "not-certified"        # no P found that passes the float64 check (sufficient only)


@dataclass(frozen=True)
class Block:
    """One exactly decoupled part of the system: its states, inputs and outputs (indices)."""

    states: tuple[int, ...]
    inputs: tuple[int, ...]
    outputs: tuple[int, ...]


def decoupled_blocks(As, Bs=None, Cs=None, Ds=None) -> list[Block]:
    """The connected components of the union sparsity pattern (module docstring), each with at least
    one state; inputs and outputs that touch no state join the first block."""
    n = As[0].shape[0]
    m = 0 if Bs is None else Bs[0].shape[1]
    p = 0 if Cs is None else Cs[0].shape[0]
    N = n + m + p
    G = np.zeros((N, N), dtype=bool)
    G[:n, :n] = sum(np.abs(A) for A in As) > 0
    if m:
        G[:n, n:n + m] = sum(np.abs(B) for B in Bs) > 0
    if p:
        G[n + m:, :n] = sum(np.abs(C) for C in Cs) > 0
    if m and p and Ds is not None:
        G[n + m:, n:n + m] = sum(np.abs(D) for D in Ds) > 0
    G = G | G.T
    _, lab = connected_components(sp.csr_matrix(G), directed=False)
    groups = []
    for c in dict.fromkeys(lab[:n]):
        idx = np.flatnonzero(lab == c)
        groups.append([int(i) for i in idx])
    blocks = []
    for k, g in enumerate(groups):
        st = tuple(i for i in g if i < n)
        inp = [i - n for i in g if n <= i < n + m]
        out = [i - n - m for i in g if i >= n + m]
        if k == 0:   # inputs / outputs connected to no state
            inp += [j for j in range(m) if lab[n + j] not in lab[:n]]
            out += [j for j in range(p) if lab[n + m + j] not in lab[:n]]
        blocks.append(Block(st, tuple(sorted(inp)), tuple(sorted(out))))
    return blocks


@dataclass(frozen=True)
class QuadraticStability:
    """One P (block-diagonal) with A_i^T P + P A_i < 0 at every vertex, checked in float64, or why
    there is none."""

    outcome: QuadraticOutcome
    P: np.ndarray | None
    checks: tuple[PdlCheck, ...]       # per block, float64
    blocks: tuple[int, ...]            # the number of states of each block
    statuses: tuple[str, ...]          # the solver's status per block (a record: the check decides)
    elapsed_s: float
    detail: str = ""

    @property
    def ok(self) -> bool:
        return self.outcome is QuadraticOutcome.CERTIFIED


def quadratic_stability(As: list[np.ndarray], names: list[str] | None = None) -> QuadraticStability:
    """One P for the vertices ``As`` (module docstring), re-checked in float64 on every block."""
    t0 = time.perf_counter()
    As = [np.asarray(A, dtype=float) for A in As]
    names = names or [f"vertex {k + 1}" for k in range(len(As))]
    n = As[0].shape[0]
    for A, nm in zip(As, names):
        top = float(np.max(np.linalg.eigvals(A).real))
        if not top < 0:
            return QuadraticStability(QuadraticOutcome.NOT_HURWITZ, None, (), (), (), time.perf_counter() - t0,
                                      f"at '{nm}' the loop has a pole with real part {top:.4g}")
    blocks = decoupled_blocks(As)
    P = np.zeros((n, n))
    statuses: list[str] = []
    checks: list[PdlCheck] = []
    for b in blocks:
        idx = np.array(b.states)
        Ab = [A[np.ix_(idx, idx)] for A in As]
        k = len(idx)
        d = commuting_balance(Ab[0], None)
        # the trivial signature (all +1) keeps every variable and imposes the inequality once (S_T = 0)
        status, P_s, s = DirectMarginProblem([similarity(A, d) for A in Ab], np.zeros((k, k)), np.ones(k)).solve(0.0)
        statuses.append(str(status))
        if P_s is None or s is None or not s > 0:
            return QuadraticStability(QuadraticOutcome.NOT_CERTIFIED, None, tuple(checks),
                                      tuple(len(c.states) for c in blocks),
                                      tuple(statuses), time.perf_counter() - t0,
                                      f"no common P for the block of {k} states ({status}, margin {s})")
        Pb = d[:, None] * (0.5 * (P_s + P_s.T)) * d[None, :]
        P[np.ix_(idx, idx)] = Pb
        checks.append(check_pdl(Ab, np.zeros((k, k)), [Pb] * len(Ab), 0.0))
    ok = all(c.ok for c in checks)
    out = QuadraticOutcome.CERTIFIED if ok else QuadraticOutcome.NOT_CERTIFIED
    return QuadraticStability(out, P if ok else None, tuple(checks), tuple(len(c.states) for c in blocks),
                              tuple(statuses), time.perf_counter() - t0,
                              "" if ok else "the common P of a block failed the float64 check")


@dataclass(frozen=True)
class QuadraticBound:
    """The certified H-inf bound over the polytope: the largest of the blocks' bounds (each
    :func:`~dpdesign.certify.pdl_brl.hull_hinf_bound` with one P, re-checked in float64)."""

    outcome: BoundOutcome
    level: float                                   # nan when not certified
    blocks: tuple[Block, ...]
    bounds: tuple[HinfHullBound, ...]
    elapsed_s: float

    @property
    def ok(self) -> bool:
        return self.outcome is BoundOutcome.CERTIFIED


def balancing_transform(A, B, C) -> tuple[np.ndarray, np.ndarray] | None:
    """(T, T^-1) of the balanced realisation of a stable (A, B, C) (module docstring), or None; the
    Gramians' tiny eigenvalues are clipped at 1e-14 of the largest (T only conditions the SDP: the
    proof is the check in the original coordinates)."""
    try:
        Wc = sla.solve_continuous_lyapunov(A, -B @ B.T)
        Wo = sla.solve_continuous_lyapunov(A.T, -C.T @ C)
        lc, Vc = np.linalg.eigh(0.5 * (Wc + Wc.T))
        lc = np.maximum(lc, max(float(lc.max()), 1e-300) * 1e-14)
        R = Vc * np.sqrt(lc)[None, :]
        lo, U = np.linalg.eigh(0.5 * (R.T @ Wo @ R + (R.T @ Wo @ R).T))
        lo = np.maximum(lo, max(float(lo.max()), 1e-300) * 1e-14)
        Tinv = (R @ U) / (lo ** 0.25)[None, :]
        T = np.linalg.inv(Tinv)
    except (ValueError, np.linalg.LinAlgError):
        return None
    return (T, Tinv) if np.all(np.isfinite(T)) and np.all(np.isfinite(Tinv)) else None


def balanced_bound(As, Bs, Cs, Ds, scale: float) -> HinfHullBound | None:
    """:func:`hull_hinf_bound` (one P) in the balanced-realisation coordinates of the centre system,
    P mapped back and the bound re-checked in the original coordinates; None when it does not pass."""
    tr = balancing_transform(sum(As) / len(As), np.hstack(Bs), sum(Cs) / len(Cs))
    if tr is None:
        return None
    T, Ti = tr
    hb = hull_hinf_bound([T @ A @ Ti for A in As], [T @ B for B in Bs], [C @ Ti for C in Cs], Ds, scale, None,
                         common=True, eps_rel=EPS_REL)
    if not hb.ok:
        return None
    b, k = hb.io_scale
    P = T.T @ hb.P[0] @ T
    P = 0.5 * (P + P.T)
    chk = check_hull_bound(As, [B / b for B in Bs], [C / k for C in Cs], [D / (b * k) for D in Ds], [P] * len(As),
                           hb.level / (b * k))
    if not chk.ok:
        return None
    return HinfHullBound(BoundOutcome.CERTIFIED, hb.level, chk, hb.status, hb.solves, hb.elapsed_s,
                         tuple([P] * len(As)), hb.io_scale)


def quadratic_hinf_bound(As, Bs, Cs, Ds, scales) -> QuadraticBound:
    """The certified H-inf bound of the vertex channels with one P per block; ``scales(block)``: a norm
    of the order of that block's bound (e.g. its largest over the vertices), which sets the margin."""
    t0 = time.perf_counter()
    blocks = [b for b in decoupled_blocks(As, Bs, Cs, Ds) if b.inputs and b.outputs]
    out = []
    for b in blocks:
        s, i, o = np.array(b.states), np.array(b.inputs), np.array(b.outputs)
        data = ([A[np.ix_(s, s)] for A in As], [B[np.ix_(s, i)] for B in Bs], [C[np.ix_(o, s)] for C in Cs],
                [D[np.ix_(o, i)] for D in Ds])
        sc = float(scales(b))
        hb = balanced_bound(*data, sc)
        out.append(hb if hb is not None else hull_hinf_bound(*data, sc, None, common=True, eps_rel=EPS_REL))
    ok = bool(out) and all(r.ok for r in out)
    return QuadraticBound(BoundOutcome.CERTIFIED if ok else BoundOutcome.NOT_CERTIFIED,
                          max(r.level for r in out) if ok else float("nan"), tuple(blocks), tuple(out),
                          time.perf_counter() - t0)


def stability_from_bound(As, bound: QuadraticBound) -> QuadraticStability | None:
    """The stability certificate read off a certified bound: the top-left block of the bounded-real
    inequality is A_i^T P + P A_i < 0 (the io scaling leaves it alone), so the blocks' P, assembled
    block-diagonally, are re-checked as Lyapunov matrices of their blocks (float64); None when the
    bound is not certified, its blocks miss a state, or the check fails (then
    :func:`quadratic_stability` decides)."""
    t0 = time.perf_counter()
    As = [np.asarray(A, dtype=float) for A in As]
    n = As[0].shape[0]
    if not bound.ok or sorted(i for b in bound.blocks for i in b.states) != list(range(n)):
        return None
    P = np.zeros((n, n))
    checks = []
    for b, r in zip(bound.blocks, bound.bounds):
        idx = np.array(b.states)
        Pb = 0.5 * (r.P[0] + r.P[0].T)
        P[np.ix_(idx, idx)] = Pb
        Ab = [A[np.ix_(idx, idx)] for A in As]
        checks.append(check_pdl(Ab, np.zeros((len(idx), len(idx))), [Pb] * len(Ab), 0.0))
    if not all(c.ok for c in checks):
        return None
    return QuadraticStability(QuadraticOutcome.CERTIFIED, P, tuple(checks), tuple(len(b.states) for b in bound.blocks),
                              tuple(r.status for r in bound.bounds), time.perf_counter() - t0,
                              "the bounded-real P of the error bound")


__all__ = ["stability_from_bound", "QuadraticOutcome",
           "QuadraticStability", "QuadraticBound", "Block", "decoupled_blocks",
           "quadratic_stability", "quadratic_hinf_bound", "balancing_transform", "balanced_bound", "EPS_REL"]
