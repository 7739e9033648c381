"""The constraint rows of B members at once for the batched thrust-level allocation
(:mod:`dpdesign.allocation.thrust_batch`): for the members whose every rotatable device's piece is
its rate window inside one forward arc (the common case, the piece of
:meth:`~dpdesign.allocation.thrust_problem.ThrustProblem.window_piece`), the rows are the device's
cached rate-window template rotated by its previous angle, vectorised over members and devices;
fixed devices' intervals as :func:`~dpdesign.allocation.domains.fixed_interval`.  Equal to the
per-member rows to rounding (tested)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from dpdesign.allocation.domains import piece_code
from dpdesign.allocation.qp_kernel import window_rows
from dpdesign.allocation.thrust_problem import ThrustProblem
from dpdesign.allocation.thrust_types import Layout

_ALL = np.logical_and.reduce


@dataclass(frozen=True)
class BatchPlan:
    """Constant parts of the batched rows of one layout and step (:meth:`BatchRows.plan`)."""

    m: int                     # rows
    G0: np.ndarray             # (1, m n) the constant entries (fixed devices' +-1), flattened
    inv_sc: np.ndarray         # (m,) 1 / scale of the row's device
    rot: np.ndarray            # rotatable devices (thruster indices) and their positions in lay.var
    rot_pos: np.ndarray
    fix: np.ndarray            # fixed devices and their positions in lay.var
    fix_pos: np.ndarray
    cap: np.ndarray            # (nrot,) per rotatable device
    rdt: np.ndarray
    astern: np.ndarray
    any_astern: bool
    half_w: np.ndarray
    arc_key: np.ndarray        # (arcs,) the rotatable devices' forward arcs, start + 360 q (q: device), sorted
    arc_first: np.ndarray      # (nrot,) each device's first and last arc in them
    arc_last: np.ndarray
    arc_off: np.ndarray        # (nrot,) 360 q
    arc_start: np.ndarray      # (arcs,) start, width, full circle, factors, piece code of each
    arc_width: np.ndarray
    arc_full: np.ndarray
    arc_fmin: np.ndarray
    arc_fmax: np.ndarray
    arc_code: np.ndarray
    rot_rows: np.ndarray       # (R,) the G rows of the rotatable devices' templates
    row_dev: np.ndarray        # (R,) their device (index into rot)
    phix: np.ndarray           # (R,) template normals
    phiy: np.ndarray
    hfac: np.ndarray           # (R,) template factors of the radius
    lower: np.ndarray          # (nrot,) index into the R rows of each device's lower-bound row
    lower_rows: np.ndarray
    rate_limited: np.ndarray   # the rotatable devices (index into rot) with a finite thrust rate
    flat: np.ndarray           # (2R,) flat positions in G (m n) of the x then y entries
    f_cap: np.ndarray          # (nfix,) per fixed device
    f_rev: np.ndarray
    f_rdt: np.ndarray
    f_etaf: np.ndarray
    f_etar: np.ndarray
    f_hi: np.ndarray           # their upper / lower rows
    f_lo: np.ndarray

    @cached_property
    def arrays(self) -> tuple:
        """The plan's arrays in the order :func:`~dpdesign.allocation.qp_kernel.window_rows` takes them
        (built once per plan: every control step passes them)."""
        return (self.G0.reshape(-1), self.inv_sc, self.rot, self.rot_pos, self.fix, self.cap, self.rdt, self.astern,
                self.half_w, self.arc_key, self.arc_first, self.arc_last, self.arc_off, self.arc_start,
                self.arc_width, self.arc_full, self.arc_fmin, self.arc_fmax, self.arc_code, self.rot_rows,
                self.row_dev, self.phix, self.phiy, self.hfac, self.lower, self.flat, self.f_cap, self.f_rev,
                self.f_rdt, self.f_etaf, self.f_etar, self.f_hi, self.f_lo)


class BatchRows:
    """The batched rows of a problem's layouts (module docstring); the constant parts cached per
    layout and step (:meth:`plan`)."""

    def __init__(self, problem: ThrustProblem):
        self.pb = problem
        self._plans: dict = {}

    def plan(self, lay: Layout, dt: float) -> BatchPlan | None:
        """The constant parts of the rows of a layout's single-piece members for the step dt (cached
        per layout and dt): the rate-window templates (:meth:`ThrustProblem.window_template`) of its rotatable
        devices stacked (a member's polygon is its template rotated by its previous angle:
        ``cos(prev + o) = cos prev cos o - sin prev sin o``), the fixed devices' +-1 rows in a
        constant G, the flat positions of the rotated entries, the padded arcs.  None when a
        rotatable device has no template (every member then takes the general pieces of
        :func:`~dpdesign.allocation.piece_kernel.combination_rows`)."""
        key = (lay.var, dt)
        plan = self._plans.get(key, False)
        if plan is not False:
            return plan
        plan = None
        rot, rot_pos, fix, fix_pos, tpls = [], [], [], [], []
        for q, i in enumerate(lay.var):
            if self.pb.domains[i].rotatable:
                tpl = self.pb.window_template(i, dt)
                if tpl is None:
                    self._plans[key] = None
                    return None
                rot.append(i)
                rot_pos.append(q)
                tpls.append(tpl)
            else:
                fix.append(i)
                fix_pos.append(q)
        n = lay.n
        G0, inv_sc, rot_rows, row_dev, phi, hfac, lower_rows, cols, fix_rows = [], [], [], [], [], [], [], [], []
        r = 0
        for i, off in zip(lay.var, lay.offs):
            d = self.pb.domains[i]
            if d.rotatable:
                ri = rot.index(i)
                _, ph, hf = tpls[ri]
                k = ph.shape[0]
                rot_rows += range(r, r + k)
                row_dev += [ri] * k
                phi.append(ph)
                hfac.append(hf)
                lower_rows.append(len(row_dev) - k + 2)
                cols.append(off)
                blk = np.zeros((k, n))
            else:
                k = 2
                fix_rows.append(r)
                blk = np.zeros((k, n))
                blk[0, off], blk[1, off] = 1.0, -1.0
            G0.append(blk)
            inv_sc += [1.0 / d.scale_N] * k
            r += k
        m = r
        rot_rows = np.array(rot_rows, dtype=int)
        row_dev = np.array(row_dev, dtype=int)
        phi = np.concatenate(phi) if phi else np.zeros((0, 2))
        col0 = np.array(cols, dtype=int)[row_dev] if rot else np.zeros(0, dtype=int)
        flat = np.concatenate((rot_rows * n + col0, rot_rows * n + col0 + 1))
        # the forward arcs of the rotatable devices, sorted by start per device, in one flat array
        # keyed by start + 360 q (q: the device): the arc that can hold a window starting at lo is
        # the last one starting at or before lo (else the device's last, which wraps past 360)
        keys, arcs_f, first, last = [], [], [], []
        for q, i in enumerate(rot):
            arcs = self.pb.domains[i].forward_arcs
            if not arcs or any(not 0.0 <= a.start_deg < 360.0 for a in arcs):
                self._plans[key] = None
                return None
            order = sorted(range(len(arcs)), key=lambda j: arcs[j].start_deg)
            srt = [arcs[j] for j in order]
            ends = [a.start_deg + a.width_deg for a in srt]
            if any(srt[t + 1].start_deg < ends[t] - 1e-9 for t in range(len(srt) - 1)) or \
                    (len(srt) > 1 and ends[-1] > srt[0].start_deg + 360.0 + 1e-9):
                self._plans[key] = None       # overlapping arcs: the general rows
                return None
            first.append(len(keys))
            for j in order:
                a = arcs[j]
                keys.append(a.start_deg + 360.0 * q)
                arcs_f.append((a.start_deg, a.width_deg, a.width_deg >= 360.0 - 1e-9, a.factor_min, a.factor_max,
                               piece_code(j, 0, 0, False)))
            last.append(len(keys) - 1)
        af = list(zip(*arcs_f)) if arcs_f else [()] * 6
        dr = [self.pb.domains[i] for i in rot]
        df = [self.pb.domains[i] for i in fix]
        fr = np.array(fix_rows, dtype=int)
        plan = BatchPlan(
            m=m, G0=np.concatenate(G0).reshape(1, m * n), inv_sc=np.array(inv_sc),
            rot=np.array(rot, dtype=int), rot_pos=np.array(rot_pos, dtype=int),
            fix=np.array(fix, dtype=int), fix_pos=np.array(fix_pos, dtype=int),
            cap=np.array([d.cap_N for d in dr]), rdt=np.array([d.thrust_rate_N_s * dt for d in dr]),
            astern=np.array([bool(d.reverse_cap_N > 0 and d.astern_arcs) for d in dr], dtype=bool),
            any_astern=any(d.reverse_cap_N > 0 and d.astern_arcs for d in dr),
            half_w=np.array([t[0] for t in tpls]), arc_key=np.array(keys), arc_first=np.array(first, dtype=int),
            arc_last=np.array(last, dtype=int), arc_off=360.0 * np.arange(len(rot)),
            arc_start=np.array(af[0], dtype=float), arc_width=np.array(af[1], dtype=float),
            arc_full=np.array(af[2], dtype=bool), arc_fmin=np.array(af[3], dtype=float),
            arc_fmax=np.array(af[4], dtype=float), arc_code=np.array(af[5], dtype=int),
            rot_rows=rot_rows, row_dev=row_dev, phix=phi[:, 0].copy(), phiy=phi[:, 1].copy(),
            hfac=np.concatenate(hfac) if hfac else np.zeros(0), lower=np.array(lower_rows, dtype=int),
            lower_rows=rot_rows[np.array(lower_rows, dtype=int)] if rot else np.zeros(0, dtype=int), flat=flat,
            rate_limited=np.array([q for q, d in enumerate(dr) if np.isfinite(d.thrust_rate_N_s * dt)], dtype=int),
            f_cap=np.array([d.cap_N for d in df]), f_rev=np.array([d.reverse_cap_N for d in df]),
            f_rdt=np.array([d.thrust_rate_N_s * dt for d in df]),
            f_etaf=np.array([d.eta_forward for d in df]), f_etar=np.array([d.eta_reverse for d in df]),
            f_hi=fr, f_lo=fr + 1)
        self._plans[key] = plan
        return plan

    def rows(self, plan: BatchPlan, lay: Layout, members, T_prev, a_prev):
        """The rows of the members whose every rotatable device's piece is its rate window in one
        arc (the condition and the rows of :meth:`window_piece`, vectorised over members and
        devices) and the fixed devices' intervals (:func:`~dpdesign.allocation.domains.fixed_interval`).
        Returns the mask of such members and their G (k, m, n), h (k, m) normalised, piece codes
        (k, number of var devices) and where a rotatable device has no lower bound (k, nrot) (its
        lower-bound row is the zero row 0 <= 1), or None without rotatable devices."""
        nb = members.size
        Tm, am = (T_prev, a_prev) if nb == T_prev.shape[0] else (T_prev[members], a_prev[members])
        fast, G, h, codes, nolo = window_rows(np.ascontiguousarray(Tm, dtype=float),
                                              np.ascontiguousarray(am, dtype=float), lay.n, *plan.arrays,
                                              len(lay.var))
        if not plan.rot.size:
            nolo = None
        if not _ALL(fast, axis=None):
            G, h, codes = G[fast], h[fast], codes[fast]
            if nolo is not None:
                nolo = nolo[fast]
        return fast, G, h, codes, nolo
