"""Bundled verification simulator: a vessel in irregular waves with drift, sensors, an
estimator, the controller of a gain file and thrust allocation (thesis 6.3, 7.4.2).

The vessel, waves and environmental loads are chapter 2's models (:mod:`dpdesign.modelling`:
plant (2.63)-(2.72), waves, drift, current and wind); the reference trajectory (5.8)-(5.10)
is :mod:`dpdesign.control.reference`; the allocation chapter 7's (:mod:`dpdesign.allocation`).
This package holds what only the simulator needs, one concept per module:

* :mod:`.kernel` -- the ONE closed loop: every block written once, array-shaped, for B runs of
  one design (the single run is B = 1, on Python floats through :mod:`dpdesign.core.backend`).
* :mod:`.loop` -- the single run (B = 1, every series recorded); :mod:`.batch` -- B runs with
  metrics accumulated per window (campaigns); :mod:`.runner` -- runs in worker processes.
* :mod:`.thrusters` -- the plant-side physics of the Appendix E devices (E.5)-(E.8) with rate limits.
* :mod:`.devices` -- the plant-side physics of thrust-level devices (azimuths, tunnels in thrust,
  propellers): thrust lag and rate, azimuth rate and pod range, losses, power, failures; and the
  check of a run's device limits from its series.
* :mod:`.actuation` -- the actuator-bank interface, ideal and chapter-7 rudder allocation;
  :mod:`.thrust_actuation` -- the constrained thrust-level allocation feeding :mod:`.devices`.
* :mod:`.failures` -- failure events, their schedule and the transient metrics.
* :mod:`.sensors` -- position reference, IMU (3.2.2) and gravity compensation (3.3).
* :mod:`.estimators` -- pluggable state estimators (perfect, the linear observer).
* :mod:`.controller` -- the discretised gain-file control law (5.17), (5.44), or the backstepping
  law (5.78), (5.89)-(5.91) when the gain file holds one (:func:`.controller.make_controller`).
* :mod:`.scenario` -- the typed scenario (files ``schema: dpdesign.scenario/1`` are read by
  :mod:`dpdesign.files.scenario_spec`); :mod:`.campaign` -- a campaign's runs, keys and tasks.
* :mod:`.metrics` -- Table 6.3 indicators, power (kW or |n|^3) and energy, failure transients.
* :mod:`.plots` -- figures (writing the results is :mod:`dpdesign.files.sim_results`).

The public functions (``__all__``) are attributes of the package, loaded on first use (PEP 562) so
that importing one module of the package loads no other; they carry numpydoc sections with
runnable examples.
"""

from dpdesign.core.lazy import lazy_attributes

#: the module of each public function
_HOME = {"simulate": "loop", "run_metrics": "metrics", "indicators": "metrics"}
__all__ = sorted(_HOME)

__getattr__, __dir__ = lazy_attributes(__name__, _HOME, globals())
