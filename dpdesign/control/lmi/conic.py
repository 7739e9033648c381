"""Direct Clarabel formulation of the synthesis LMIs (no cvxpy in the loop), with the
mirror-symmetry reduction.

The LMIs of :mod:`dpdesign.control.lmi.objectives` are affine in the decision vector
x = [X entries, Y entries, g (or t = g^2), Z entries]:  F(x) = F_0 + sum_k x_k F_k.  Each
one is built once as a sparse map x -> vec F (column-major) by :class:`Aff`, and each
cone F <= -eps I becomes ``A x + s = b``, s in the PSD triangle cone, with
A = svec(F_k) columns and b = svec(-F_0 - eps I) (Clarabel: upper triangle stacked by
columns, off-diagonal entries scaled by sqrt(2), as in :mod:`dpdesign.certify.margin_sdp`).  The
norm bounds sit in b and the prescribed r_max in A = A_0 + r A_1, so re-solving with new
values re-uses all of it; one Clarabel call costs only its own factorisations.

Mirror symmetry (:func:`mirror_signature`).  Let J, J_u, J_w, J_z, J_2 be +/-1 signatures
of states, inputs, disturbances, H-inf and H2 outputs with J A J = A, J B_u J_u = B_u,
J B_w J_w = B_w, J_z C_z J = C_z, J_z D_zu J_u = D_zu, J_z D_zw J_w = D_zw, J_2 C_2 J = C_2,
J_2 D_2u J_u = D_2u and J S_T J = -S_T (Cybership II and every port-starboard symmetric
vessel: +1 for x, u, surge, -1 for y, psi, v, r, sway, yaw).  If (X, Y, g, Z) is feasible,
so is (J X J, J_u Y J, g, J_2 Z J_2): the bounded-real, H2 and region LMIs are mapped onto
themselves by the congruences diag(J, J_w, J_z), diag(J_2, J) and I (x) J, and the two
r_max LMIs (5.41) onto each other.  By convexity the average is feasible with the same
levels, so restricting to X = J X J, Y = J_u Y J, Z = J_2 Z J_2 loses nothing (the optimum
is unchanged).  Then every LMI is block diagonal after sorting its rows by signature
(two PSD cones of about half the size instead of one), and L + r R < 0 implies
L - r R < 0 (one r_max cone instead of two).  The interior-point cost is dominated by
the dense (d (d+1)/2)^2 blocks of the cones, so halving d cuts it by about 10.
The gain K = -Y X^-1 then satisfies J_u K J = K exactly, so the closed loop keeps the
symmetry and the independent r_max certificate can use it too.
"""

from __future__ import annotations

import time

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from dpdesign.certify.margin_sdp import clarabel
from dpdesign.control.lmi.plant import LtiPlant
from dpdesign.core.solvers import SolverStatus, clarabel_solve, clarabel_status, scs_status, time_limit_reached

try:  # pragma: no cover - import guard
    import scs
except ImportError:  # pragma: no cover
    scs = None

SQRT2 = float(np.sqrt(2.0))
#: settings tried, in order, after an undecided Clarabel outcome
RETRY_SETTINGS = ({"equilibrate_enable": False},)
#: SCS settings of the large-problem path (:meth:`DirectLmiProblem.solve` with solver 'SCS');
#: a first-order solution is only a candidate: the float64 re-check decides what is certified
SCS_SETTINGS = {"eps_abs": 1e-6, "eps_rel": 1e-6, "max_iters": 200_000, "verbose": False}
_SETTING_KEYS = ("max_iter", "time_limit", "verbose", "tol_gap_abs", "tol_gap_rel", "tol_feas", "tol_infeas_abs",
                 "tol_infeas_rel", "tol_ktratio", "equilibrate_enable", "direct_solve_method", "max_threads")


# -- signatures ---------------------------------------------------------------------------
@dataclass(frozen=True)
class Signature:
    """+/-1 signatures of states, inputs, disturbances, H-inf outputs and H2 outputs."""

    x: np.ndarray
    u: np.ndarray
    w: np.ndarray
    z: np.ndarray
    z2: np.ndarray

    def symmetric_gain(self, K: np.ndarray) -> np.ndarray:
        """K with the entries that couple states and inputs of opposite signature set to exact zeros
        (K = J_u K J_x), so that the closed loop keeps the mirror symmetry exactly; also the mask of the
        LMI variable Y (= -K X), which has the same signatures."""
        return np.where(np.outer(self.u, self.x) > 0, K, 0.0)

    def symmetric_X(self, X: np.ndarray) -> np.ndarray:
        """(X + J X J) / 2: the entries of X that couple states of opposite signature set to exact
        zeros (the average of X and its mirror image)."""
        return np.where(np.outer(self.x, self.x) > 0, X, 0.0)

    def symmetric_Z(self, Z: np.ndarray) -> np.ndarray:
        """(Z + J_2 Z J_2) / 2 for the H2 slack Z (exact zeros, as :meth:`symmetric_X`)."""
        return np.where(np.outer(self.z2, self.z2) > 0, Z, 0.0)


def _parity_find(parent, parity, i):
    root, par = i, 0
    while parent[root] != root:
        par ^= parity[root]
        root = parent[root]
    # path compression
    j, pj = i, par
    while parent[j] != root:
        nxt, pn = parent[j], pj ^ parity[j]
        parent[j], parity[j] = root, pj
        j, pj = nxt, pn
    return root, par


def mirror_signature(p: LtiPlant) -> Signature | None:
    """The signatures of the module docstring, found from the sparsity pattern of the plant
    (a two-colouring: nonzero couplings join equal signs, S_T joins opposite ones), or None
    if only the trivial one exists.  Exact: the identities hold with exact zeros."""
    n, m, nw = p.n, p.m, p.B_w.shape[1]
    nz, n2 = p.C_z.shape[0], p.h2_C.shape[0]
    off_u, off_w, off_z = n, n + m, n + m + nw
    off_2 = off_z + nz
    N = off_2 + n2
    parent = list(range(N))
    parity = [0] * N

    def join(a, b, odd):
        ra, pa = _parity_find(parent, parity, a)
        rb, pb = _parity_find(parent, parity, b)
        if ra == rb:
            return (pa ^ pb) == odd
        parent[rb] = ra
        parity[rb] = pa ^ pb ^ odd
        return True

    blocks = [(p.A, 0, 0, 0), (p.B_u, 0, off_u, 0), (p.B_w, 0, off_w, 0), (p.C_z, off_z, 0, 0),
              (p.D_zu, off_z, off_u, 0), (p.D_zw, off_z, off_w, 0), (p.h2_C, off_2, 0, 0),
              (p.h2_D, off_2, off_u, 0)]
    if p.S_T is not None:
        blocks.append((p.S_T, 0, 0, 1))
    for M, r0, c0, odd in blocks:
        for i, j in zip(*np.nonzero(np.asarray(M))):
            if not join(r0 + int(i), c0 + int(j), odd):
                return None
    comps: dict[int, list[tuple[int, int]]] = {}
    for i in range(N):
        r, par = _parity_find(parent, parity, i)
        comps.setdefault(r, []).append((i, par))
    # orient the components so that the two state groups are as balanced as possible
    sizes = []
    for r, members in comps.items():
        a = sum(1 for i, par in members if i < n and par == 0)
        b = sum(1 for i, par in members if i < n and par == 1)
        sizes.append((a + b, a, b, r))
    sizes.sort(reverse=True)
    orient, plus, minus = {}, 0, 0
    for _, a, b, r in sizes:
        if abs((plus + a) - (minus + b)) <= abs((plus + b) - (minus + a)):
            orient[r], plus, minus = 0, plus + a, minus + b
        else:
            orient[r], plus, minus = 1, plus + b, minus + a
    if plus == 0 or minus == 0:
        return None
    sig = np.empty(N)
    for r, members in comps.items():
        for i, par in members:
            sig[i] = 1.0 if (par ^ orient[r]) == 0 else -1.0
    return Signature(sig[:n], sig[off_u:off_w], sig[off_w:off_z], sig[off_z:off_2], sig[off_2:])


def common_mirror_signature(plants) -> Signature | None:
    """The mirror signature shared by every plant of ``plants`` (the vertices of a loading set), or
    None when one has none or two differ: with it, the mirror image of a point feasible for the LMIs
    of every plant is feasible for all of them, so their average (exact zeros where the signatures
    differ) is too."""
    sigs = [mirror_signature(p) for p in plants]
    s0 = sigs[0] if sigs else None
    if s0 is None:
        return None
    for s in sigs[1:]:
        if s is None or not all(np.array_equal(getattr(s, k), getattr(s0, k)) for k in ("x", "u", "w", "z", "z2")):
            return None
    return s0


# -- affine matrix expressions -------------------------------------------------------------
class Aff:
    """F(x) = c + mat(M x): ``M`` sparse (r c, N) acting on x, vec column-major; ``c`` dense."""

    __slots__ = ("M", "c")

    def __init__(self, M: sp.spmatrix, c: np.ndarray):
        self.M = sp.csr_matrix(M)
        self.c = np.asarray(c, dtype=float)

    @property
    def shape(self):
        return self.c.shape

    @staticmethod
    def const(C, N: int) -> "Aff":
        C = np.atleast_2d(np.asarray(C, dtype=float))
        return Aff(sp.csr_matrix((C.size, N)), C)

    def lmul(self, P: np.ndarray) -> "Aff":
        P = np.asarray(P, dtype=float)
        r, c = self.shape
        return Aff(sp.kron(sp.identity(c, format="csr"), sp.csr_matrix(P), format="csr") @ self.M, P @ self.c)

    @property
    def T(self) -> "Aff":
        r, c = self.shape
        # entry (i, j) of F sits at j r + i; in F^T (c x r) entry (j, i) sits at i c + j
        i, j = np.meshgrid(np.arange(r), np.arange(c), indexing="ij")
        perm = np.empty(r * c, dtype=int)
        perm[(i * c + j).ravel()] = (j * r + i).ravel()
        return Aff(self.M[perm], self.c.T.copy())

    def __add__(self, other: "Aff") -> "Aff":
        return Aff(self.M + other.M, self.c + other.c)

    def __sub__(self, other: "Aff") -> "Aff":
        return Aff(self.M - other.M, self.c - other.c)

    def __neg__(self) -> "Aff":
        return Aff(-self.M, -self.c)

    def scale(self, a: float) -> "Aff":
        return Aff(a * self.M, a * self.c)

    @staticmethod
    def bmat(blocks: list[list["Aff | None"]], N: int) -> "Aff":
        rows = [next(b.shape[0] for b in row if b is not None) for row in blocks]
        cols = [next(blocks[i][j].shape[1] for i in range(len(blocks)) if blocks[i][j] is not None)
                for j in range(len(blocks[0]))]
        R, C = sum(rows), sum(cols)
        ro, co = np.concatenate([[0], np.cumsum(rows)]), np.concatenate([[0], np.cumsum(cols)])
        cst = np.zeros((R, C))
        rr, cc, vv = [], [], []
        for bi, row in enumerate(blocks):
            for bj, b in enumerate(row):
                if b is None:
                    continue
                r, c = b.shape
                cst[ro[bi]:ro[bi] + r, co[bj]:co[bj] + c] = b.c
                coo = b.M.tocoo()
                i, j = coo.row % r, coo.row // r
                rr.append((co[bj] + j) * R + ro[bi] + i)
                cc.append(coo.col)
                vv.append(coo.data)
        if rr:
            M = sp.csr_matrix((np.concatenate(vv), (np.concatenate(rr), np.concatenate(cc))), shape=(R * C, N))
        else:  # pragma: no cover
            M = sp.csr_matrix((R * C, N))
        return Aff(M, cst)


def _svec_rows(R: int, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """vec positions of F[idx_i, idx_j] and F[idx_j, idx_i] (i <= j, column-major upper
    triangle) and the svec weights."""
    d = len(idx)
    jj, ii = [], []
    for j in range(d):
        for i in range(j + 1):
            ii.append(i)
            jj.append(j)
    ii, jj = np.array(ii, dtype=int), np.array(jj, dtype=int)
    up = idx[jj] * R + idx[ii]
    lo = idx[ii] * R + idx[jj]
    w = np.where(ii == jj, 1.0, SQRT2)
    return up, lo, w


# -- the problem ---------------------------------------------------------------------------
class _Val:
    """Holds a value, like a cvxpy Variable/Parameter (``.value``)."""

    __slots__ = ("value",)

    def __init__(self, value=None):
        self.value = value


@dataclass
class DirectVariables:
    """Same attributes as :class:`dpdesign.control.lmi.objectives.LmiVariables` (values only)."""

    X: _Val
    Y: _Val
    g: _Val | None
    Z: _Val | None
    params: dict
    hinf_form: str = "linear"


def _symmetric_layout(J: np.ndarray, nv: int) -> tuple[np.ndarray, int]:
    """Variable numbers, from ``nv`` on, of a symmetric matrix variable's upper triangle
    (column by column), keeping only the entries the mirror signature ``J`` allows
    (J_i J_j > 0); -1 elsewhere.  Returns the index matrix and the next free number."""
    k = len(J)
    idx = -np.ones((k, k), dtype=int)
    for j in range(k):
        for i in range(j + 1):
            if J[i] * J[j] > 0:
                idx[i, j] = idx[j, i] = nv
                nv += 1
    return idx, nv


class DirectLmiProblem:
    """The synthesis LMIs of :func:`dpdesign.control.lmi.objectives.build_constraints` as one
    Clarabel problem, with the mirror-symmetry reduction when ``sig`` is given.

    Duck-typed like a cvxpy Problem for :func:`dpdesign.core.solvers.solve`:
    ``solve(solver=...)``, ``status``, ``value``; the solution is in ``variables``."""

    interface = "direct"

    def __init__(self, p: LtiPlant, goals, groups: tuple[str, ...], eps: float, sig: Signature | None,
                 hinf_form: str = "linear", drop_x_cone: bool = True, settings: dict | None = None,
                 scs_settings: dict | None = None, feasibility: bool = False):
        if clarabel is None:  # pragma: no cover
            raise ImportError("clarabel is not installed")
        n, m = p.n, p.m
        self.n, self.m = n, m
        self.sig = sig
        ones = lambda k: np.ones(k)  # noqa: E731
        Jx = sig.x if sig is not None else ones(n)
        Ju = sig.u if sig is not None else ones(m)
        Jw = sig.w if sig is not None else ones(p.B_w.shape[1])
        Jz = sig.z if sig is not None else ones(p.C_z.shape[0])
        J2 = sig.z2 if sig is not None else ones(p.h2_C.shape[0])
        use_hinf = goals.objective == "hinf" or "hinf_bound" in groups
        use_h2 = goals.objective == "h2" or "h2_bound" in groups
        if not use_hinf and not use_h2:  # pragma: no cover
            raise ValueError("no norm objective")
        # -- variable layout ---------------------------------------------------------------
        Xidx, nv = _symmetric_layout(Jx, 0)
        Yidx = -np.ones((m, n), dtype=int)
        for j in range(n):
            for k in range(m):
                if Ju[k] * Jx[j] > 0:
                    Yidx[k, j] = nv
                    nv += 1
        gidx = None
        if use_hinf:
            gidx = nv
            nv += 1
        Zidx = None
        if use_h2:
            Zidx, nv = _symmetric_layout(J2, nv)
        N = nv
        self.N = N
        self._Xidx, self._Yidx, self._gidx, self._Zidx = Xidx, Yidx, gidx, Zidx

        def var(idx):
            r, c = idx.shape
            ii, jj = np.nonzero(idx >= 0)
            M = sp.csr_matrix((np.ones(len(ii)), (jj * r + ii, idx[ii, jj])), shape=(r * c, N))
            return Aff(M, np.zeros((r, c)))

        X, Y = var(Xidx), var(Yidx)

        def const(C):
            return Aff.const(C, N)

        def scal_eye(k, coef):  # coef * x_g * I_k
            M = sp.csr_matrix((np.full(k, coef), (np.arange(k) * k + np.arange(k), np.full(k, gidx))),
                              shape=(k * k, N))
            return Aff(M, np.zeros((k, k)))

        V = X.lmul(p.A) + Y.lmul(p.B_u)
        L = V + V.T
        # -- cones ------------------------------------------------------------------------
        self._A0, self._A1, self._b, self._cones = [], [], [], []
        self.cone_dims: list[tuple[str, int]] = []
        self._psd_dims: list[int] = []

        def lmi(name, F: Aff, rowsig: np.ndarray, sense: int = -1, eps_: float = eps, F1: Aff | None = None):
            """sense -1: F + r F1 <= -eps I; sense +1: F >= 0.  Split by the row signature."""
            R = F.shape[0]
            for part in (rowsig > 0, rowsig < 0):
                idx = np.nonzero(part)[0]
                if idx.size == 0:
                    continue
                up, lo, w = _svec_rows(R, idx)
                M = F.M
                Ablk = sp.diags(0.5 * w) @ (M[up] + M[lo])
                cst = 0.5 * (F.c.ravel(order="F")[up] + F.c.ravel(order="F")[lo]) * w
                diag = np.where(w == 1.0, 1.0, 0.0)
                if sense < 0:  # slack = -F - eps I = b - A x
                    A0, b = Ablk, -cst - eps_ * diag
                else:          # slack = F = b - A x
                    A0, b = -Ablk, cst
                A1 = (sp.diags(0.5 * w) @ (F1.M[up] + F1.M[lo]) if F1 is not None
                      else sp.csr_matrix(A0.shape))
                self._A0.append(sp.csr_matrix(A0))
                self._A1.append(sp.csr_matrix(A1))
                self._b.append(b)
                self._cones.append(clarabel.PSDTriangleConeT(int(idx.size)))
                self.cone_dims.append((name, int(idx.size)))
                self._psd_dims.append(int(idx.size))

        self.params: dict = {}
        self._bound_rows: dict[str, int] = {}
        has_disk = "region" in groups and any(pc.kind == "disk" for pc in goals.region)
        if not (has_disk and drop_x_cone):
            lmi("X_positive", -X, Jx, eps_=eps)  # -X <= -eps I
        self.hinf_form = hinf_form
        if use_hinf:
            nz, nw = p.C_z.shape[0], p.B_w.shape[1]
            CX = X.lmul(p.C_z) + Y.lmul(p.D_zu)
            if hinf_form == "linear":
                e_w, e_z = scal_eye(nw, -1.0), scal_eye(nz, -1.0)
            else:  # [[L, B_w, (CX)^T], [B_w^T, -I, D_zw^T], [CX, D_zw, -t I]], t = g^2
                e_w, e_z = const(-np.eye(nw)), scal_eye(nz, -1.0)
            F = Aff.bmat([[L, const(p.B_w), CX.T], [const(p.B_w.T), e_w, const(p.D_zw.T)],
                          [CX, const(p.D_zw), e_z]], N)
            lmi("hinf_brl", F, np.concatenate([Jx, Jw, Jz]))
        if use_h2:
            Zv = var(Zidx)
            C2X = X.lmul(p.h2_C) + Y.lmul(p.h2_D)
            lmi("h2_lyapunov", L + const(p.B_w @ p.B_w.T), Jx)
            W = Aff.bmat([[Zv, C2X], [C2X.T, X]], N)
            lmi("h2_schur", W, np.concatenate([J2, Jx]), sense=+1)
        if "region" in groups:
            for piece in goals.region:
                d = piece.order
                al, be = piece.alpha, piece.beta
                blocks = [[X.scale(al[a, b]) + V.scale(be[a, b]) + V.T.scale(be[b, a]) for b in range(d)]
                          for a in range(d)]
                lmi(f"region: {piece.label}", Aff.bmat(blocks, N), np.tile(Jx, d))
        if "rmax" in groups:
            if p.S_T is None:
                raise ValueError("a prescribed r_max needs the rotation structure S_T of the plant")
            RX = X.lmul(p.S_T)
            R = RX + RX.T
            self.params["rmax"] = _Val()
            # R is odd under the mirror (J R J = -R): L + r R is not block diagonal, one full cone
            lmi("rmax +", L, np.ones(n), F1=R)
            if sig is None:  # with the mirror symmetry L - r R < 0 follows from L + r R < 0
                lmi("rmax -", L, np.ones(n), F1=-R)
        # scalar bounds (nonnegative cone): bound - level >= 0
        lin_rows, lin_b = [], []
        if "hinf_bound" in groups:
            self.params["hinf_bound_sq" if hinf_form == "square" else "hinf_bound"] = _Val()
            row = np.zeros(N)
            row[gidx] = 1.0
            lin_rows.append(row)
            lin_b.append(0.0)
            self._bound_rows["hinf"] = len(lin_rows) - 1
        if "h2_bound" in groups:
            self.params["h2_bound_sq"] = _Val()
            row = np.zeros(N)
            for i in range(Zidx.shape[0]):
                row[Zidx[i, i]] = 1.0
            lin_rows.append(row)
            lin_b.append(0.0)
            self._bound_rows["h2"] = len(lin_rows) - 1
        self._n_lin = len(lin_rows)
        if lin_rows:
            self._A0.insert(0, sp.csr_matrix(np.vstack(lin_rows)))
            self._A1.insert(0, sp.csr_matrix((len(lin_rows), N)))
            self._b.insert(0, np.array(lin_b))
            self._cones.insert(0, clarabel.NonnegativeConeT(len(lin_rows)))
        self._A0m = sp.vstack(self._A0, format="csc")
        self._A1m = sp.vstack(self._A1, format="csc")
        self._bm = np.concatenate(self._b)
        q = np.zeros(N)
        if goals.objective == "hinf":
            q[gidx] = 1.0
        else:
            for i in range(Zidx.shape[0]):
                q[Zidx[i, i]] = 1.0
        #: ``feasibility``: no objective (the norm level fixed by its bound): an interior-point solver
        #: then returns a central point of the feasible set, not a boundary point where X may be
        #: singular (:mod:`dpdesign.control.lmi.gainbound`)
        self._q = np.zeros(N) if feasibility else q
        self._P = sp.csc_matrix((N, N))
        # SCS (large-problem path): PSD cones as the lower triangle stacked by columns (the
        # upper triangle by rows), same sqrt(2) scaling; a row permutation of the Clarabel data
        perm = [np.arange(self._n_lin)]
        off = self._n_lin
        for d in self._psd_dims:
            jj, ii = np.nonzero(np.tril(np.ones((d, d), dtype=bool)).T)  # (j, i), i >= j, by column j
            perm.append(off + ii * (ii + 1) // 2 + jj)                   # Clarabel slot of (j, i), j <= i
            off += d * (d + 1) // 2
        self._scs_perm = np.concatenate(perm).astype(int)
        self._scs_cone = {"l": self._n_lin, "s": list(self._psd_dims)}
        self.scs_settings = {**SCS_SETTINGS, **(scs_settings or {})}
        self._scs_solver = None   # (rmax value, scs.SCS): re-used while only b changes
        self.hit_time_limit = False
        st = clarabel.DefaultSettings()
        st.verbose = False
        for key, val in (settings or {}).items():
            setattr(st, key, val)
        self.settings = st
        self.variables = DirectVariables(_Val(), _Val(), _Val() if use_hinf else None,
                                         _Val() if use_h2 else None, self.params, hinf_form)
        self.status: str | None = None
        self.value: float | None = None
        self.iterations = 0

    # -- solve ---------------------------------------------------------------------------
    def data(self):
        """(P, q, A, b, cones) for the current parameter values."""
        b = self._bm.copy()
        for key, row in self._bound_rows.items():
            name = {"hinf": "hinf_bound_sq" if self.hinf_form == "square" else "hinf_bound", "h2": "h2_bound_sq"}[key]
            b[row] = float(self.params[name].value)
        A = self._A0m
        if "rmax" in self.params:
            A = (self._A0m + float(self.params["rmax"].value) * self._A1m).tocsc()
        return self._P, self._q, A, b, self._cones

    def solve(self, solver: str | None = None, **_opts):
        """Solve with the current parameter values.  An undecided outcome (inaccurate status or
        solver error) is retried once with the alternative settings of :data:`RETRY_SETTINGS`
        (Clarabel's equilibration can blur a near-infeasibility certificate); the last
        outcome stands, and inaccurate statuses are never promoted."""
        if solver == "SCS":
            return self._solve_scs()
        P, q, A, b, cones = self.data()
        self.iterations = 0
        t0 = time.perf_counter()
        limit = float(getattr(self.settings, "time_limit", float("inf")))
        for attempt, extra in enumerate([{}] + list(RETRY_SETTINGS)):
            st = self.settings
            if extra:
                left = limit - (time.perf_counter() - t0)
                if left <= 0:      # a time limit (the caller's budget) is not extended by the retry
                    break
                st = clarabel.DefaultSettings()
                for key in dir(self.settings):
                    if not key.startswith("_") and key in _SETTING_KEYS:
                        setattr(st, key, getattr(self.settings, key))
                for key, val in extra.items():
                    setattr(st, key, val)
                if np.isfinite(limit):
                    st.time_limit = left
            sol = clarabel_solve(P, q, A, b, cones, st)
            self.status = clarabel_status(sol.status)
            self.iterations += int(getattr(sol, "iterations", 0))
            if self.status in (SolverStatus.OPTIMAL, SolverStatus.INFEASIBLE) or time_limit_reached(self.status):
                break
        return self._decode(np.asarray(sol.x, dtype=float))

    def _solve_scs(self):
        """One SCS solve (first order) on the same conic data, rows permuted to SCS's order.
        The SCS workspace (its factorisation of the data) is kept while only b changes (the
        norm bounds), and then warm-started from the previous solution; a new r_max value
        changes A and rebuilds it.  ``scs_settings`` (e.g. ``time_limit_secs``) apply."""
        if scs is None:  # pragma: no cover
            raise ImportError("scs is not installed")
        _, q, A, b, _ = self.data()
        rkey = None if "rmax" not in self.params else float(self.params["rmax"].value)
        bs = b[self._scs_perm]
        if self._scs_solver is not None and self._scs_solver[0] == rkey:
            solver = self._scs_solver[1]
            solver.update(b=bs)
            sol = solver.solve(warm_start=True)
        else:
            data = {"A": sp.csc_matrix(A[self._scs_perm]), "b": bs, "c": q}
            solver = scs.SCS(data, self._scs_cone, **self.scs_settings)
            self._scs_solver = (rkey, solver)
            sol = solver.solve()
        info = sol["info"]
        self.status = scs_status(info)
        self.scs_status = str(info["status"])
        self.hit_time_limit = "time" in self.scs_status.lower()
        self.iterations = int(info.get("iter", 0))
        return self._decode(np.asarray(sol["x"], dtype=float))

    def _decode(self, x: np.ndarray):
        v = self.variables
        if x.size != self.N or not np.all(np.isfinite(x)):
            v.X.value = v.Y.value = None
            self.value = None
            return self.value
        self.value = float(self._q @ x)

        def mat(idx):
            out = np.where(idx >= 0, x[np.maximum(idx, 0)], 0.0)
            return out

        v.X.value = mat(self._Xidx)
        v.Y.value = mat(self._Yidx)
        if v.g is not None:
            v.g.value = float(x[self._gidx])
        if v.Z is not None:
            v.Z.value = mat(self._Zidx)
        return self.value
