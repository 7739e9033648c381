"""The central-family strategy: for an H-inf objective with a pole region of half-planes and disks, the
lowest member of the central H-inf family K(g) of the game Riccati equation with its poles in the region
(:func:`dpdesign.control.lmi.central.search`), certified on its closed loop with a Lyapunov matrix per
promise (:func:`dpdesign.control.lmi.decode.certify_closed_loop_gain`: each region piece (5.37), the
bounded-real inequality (5.31) just above the achieved norm, r_max by Corollary 5.1) and by the
independent certificate.  With a prescribed r_max the lowest member stands if its closed loop meets
r_max; else the members above it are searched with r_max as a further condition.

From :data:`.central.CENTRAL_STATES` states a certified member is the design (:meth:`CentralStrategy.final`:
the LMIs run only without one); below, the LMIs run as well and the lower certified H-inf level is kept
(:meth:`CentralStrategy.keep_lower`).
"""

from __future__ import annotations

import time

import numpy as np

from dpdesign.control.lmi import central, riccati
from dpdesign.control.lmi.certificate import certify_closed_loop
from dpdesign.control.lmi.context import SynthesisContext
from dpdesign.control.lmi.decode import rate_certificate
from dpdesign.control.lmi.gainbound import GainBound, GainBoundOrigin
from dpdesign.control.lmi.results import Attempt, LmiResult
from dpdesign.control.lmi.strategies.base import StrategyName
from dpdesign.core import progress
from dpdesign.core.solvers import SolverStatus


class CentralStrategy:
    """The lowest certified central H-inf controller in the region (module docstring)."""

    name = StrategyName.CENTRAL

    def accepts(self, ctx: SynthesisContext) -> bool:
        """A Riccati- and central-enabled synthesis whose goals the family applies to (:func:`.central.applies`).

        Parameters
        ----------
        ctx : SynthesisContext

        Returns
        -------
        bool
        """
        return bool(ctx.riccati and ctx.use_central and central.applies(ctx.plant, ctx.goals))

    def final(self, ctx: SynthesisContext) -> bool:
        """Whether a certified member is the design without the LMIs (from :data:`.central.CENTRAL_STATES` states).

        Parameters
        ----------
        ctx : SynthesisContext

        Returns
        -------
        bool
        """
        return ctx.plant.n >= central.CENTRAL_STATES

    def keep_lower(self, ctx: SynthesisContext, cres: LmiResult | None, res: LmiResult) -> LmiResult:
        """The lower certified H-inf level of the central member ``cres`` and the LMI design ``res``.

        Parameters
        ----------
        ctx : SynthesisContext
        cres : LmiResult or None
            The certified central member (None: the family had none).
        res : LmiResult
            The LMI strategies' design.

        Returns
        -------
        LmiResult
            The design, its note naming the other level.
        """
        if cres is not None and res.hinf_bound is not None and cres.hinf_bound < res.hinf_bound:
            cres.attempts = list(ctx.attempts)
            cres.note += f"; the common-X LMIs certified {res.hinf_bound:.8g}"
            return cres
        if cres is not None:
            res.note += f"; the central Riccati family certified {cres.hinf_bound:.8g} (not lower)"
        return res

    def solve(self, ctx: SynthesisContext) -> LmiResult | None:
        """The lowest member of the central H-inf family with its poles in the region, certified.

        Parameters
        ----------
        ctx : SynthesisContext

        Returns
        -------
        LmiResult or None
            None (the LMIs then run) when the family has no member in the region or it does not certify.
        """
        t0 = time.perf_counter()
        ps, sc = ctx.scaled[0], ctx.scalings[0]
        bracket = ctx.gamma_bracket()
        if bracket is None:
            return None
        kmax = ctx.goals.max_gain
        rmax_checks = [0]
        ctx.rate_hint.reset()     # this search's own history only

        def gain_ok(Ks: np.ndarray) -> bool:
            return kmax is None or float(np.linalg.norm(sc.unscale_gain(Ks), 2)) <= kmax

        def rate_ok(Ks: np.ndarray) -> bool:
            rmax_checks[0] += 1
            t1 = time.perf_counter()
            rm = rate_certificate(ctx, sc.unscale_gain(Ks))
            progress.report(f"lmi: central H-inf family: member {rmax_checks[0]} in the region, r_max "
                            f"{ctx.goals.rmax_rad_s:.6g} rad/s "
                            f"{'certified by ' + rm.solver if rm else 'not certified'} "
                            f"({time.perf_counter() - t1:.2f} s, {time.perf_counter() - t0:.1f} s so far)")
            return rm is not None

        # the lowest member in the region (and under the gain bound); with r_max, it stands if its closed loop
        # meets r_max, else the members above it are searched with r_max as a further condition
        d = central.search(ps, ctx.goals.region, bracket, None if kmax is None else gain_ok, ctx.time_left)
        if d is not None and ctx.goals.rmax_rad_s is not None and not rate_ok(d.K):
            d = central.search(ps, ctx.goals.region, bracket, lambda Ks: gain_ok(Ks) and rate_ok(Ks),
                               ctx.time_left, central.RMAX_EXCESS_RTOL, after=d.excess)
        elapsed = time.perf_counter() - t0
        where = f"central H-inf family ({sc.method})"
        if d is None:
            ctx.attempts.append(Attempt(ctx.goals.groups(), "riccati-central", sc.method,
                                        central.CentralOutcome.NO_MEMBER, elapsed,
                                        note=f"{where}: no level up to {central.MAX_EXCESS:g} times above the "
                                        "optimum puts the poles in the region; the LMIs follow", interface="riccati"))
            progress.report(f"lmi: {where}: no member in the region ({elapsed:.2f} s); the LMIs follow")
            return None
        # a mirror-symmetric plant's central gain is symmetric to round-off; the exact zeros keep the
        # closed loop's symmetry exact (what the r_max certificate's mirror reduction needs)
        Ks = d.K if ctx.signature is None else ctx.signature.symmetric_gain(d.K)
        ctx.rate_hint.quick = False        # the design's own certificate: every solver if the hint does not do
        res = ctx.certify_closed_loop_gain(Ks, 0, "riccati-central", SolverStatus.OPTIMAL)
        note = (f"{where}: level g* (1 + {d.excess:.3g}) with g* = {d.optimum * sc.g_inf:.8g}, {d.steps} Riccati "
                f"equations, region {'active' if d.region_active else 'inactive'}")
        if ctx.goals.rmax_rad_s is not None:
            note += f", r_max certified on {rmax_checks[0]} member(s) in the region"
        if res is not None and ctx.independent:
            t1 = time.perf_counter()
            res.certificate = certify_closed_loop(ctx.plant, ctx.goals, res.K, res.hinf_bound, None, ctx.rmax_rtol,
                                                  None if ctx.signature is None else ctx.signature.x,
                                                  None if ctx.deadline is None else ctx.time_left)
            res.certificate_s = time.perf_counter() - t1
            if not res.certificate.ok:
                note += "; independent closed-loop check failed: " + "; ".join(res.certificate.failures)
                res = None
        if res is not None:
            note += f"; certified H-inf level {res.hinf_bound:.8g}"
        ctx.attempts.append(Attempt(ctx.goals.groups(), "riccati-central", sc.method,
                                    central.CentralOutcome.CERTIFIED if res is not None
                                    else central.CentralOutcome.NOT_CERTIFIED,
                                    time.perf_counter() - t0, note=note, interface="riccati"))
        if res is None:
            progress.report(f"lmi: {where}: member not certified; the LMIs follow")
            return None
        res.solver_version = "scipy " + riccati.sla_version()
        if kmax is not None:
            res.gain_bound = GainBound(float(kmax), GainBoundOrigin.SPEC, ctx.lqr_gain_norm)
        res.note = (f"H-inf with the pole region by the central Riccati family (not the common-X LMIs): {note}; "
                    "each promise certified on the closed loop with its own Lyapunov matrix (region pieces, "
                    "bounded-real)")
        res.synthesis_s = time.perf_counter() - t0 + (0.0 if ctx.setup_counted else ctx.setup_s)
        ctx.setup_counted = True
        res.attempts = list(ctx.attempts)
        ctx.best = res
        progress.report(f"lmi: {where}: certified H-inf level {res.hinf_bound:.8g} in {res.synthesis_s:.2f} s")
        return res
