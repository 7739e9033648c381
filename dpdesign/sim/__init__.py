"""Bundled verification simulator: a vessel in irregular waves with drift, sensors, an
estimator, the controller of a gain file and thrust allocation (thesis 6.3, 7.4.2).

The vessel, waves and environmental loads are chapter 2's models (:mod:`dpdesign.modelling`:
plant (2.63)-(2.72), waves, drift, current and wind); the reference trajectory (5.8)-(5.10)
is :mod:`dpdesign.control.reference`; the allocation chapter 7's (:mod:`dpdesign.allocation`).
This package holds what only the simulator needs, one concept per module:

* :mod:`.thrusters` -- the plant-side thruster physics (E.5)-(E.8) with rate limits.
* :mod:`.sensors` -- position reference, IMU (3.2.2) and gravity compensation (3.3).
* :mod:`.estimators` -- pluggable state estimators (perfect, the linear observer).
* :mod:`.controller` -- the discretised gain-file control law (5.17), (5.44), or the backstepping
  law (5.78), (5.89)-(5.91) when the gain file holds one (:func:`.controller.make_controller`).
* :mod:`.actuation` -- allocation adapters feeding the thrusters.
* :mod:`.scenario` -- the typed scenario (files ``schema: dpdesign.scenario/1`` are read by
  :mod:`dpdesign.files.scenario_spec`).
* :mod:`.loop` -- the fixed-step closed loop; :mod:`.runner` -- the runs in worker processes.
* :mod:`.metrics` -- Table 6.3 indicators and Fig. 7.15 energy.
* :mod:`.plots` -- figures (writing the results is :mod:`dpdesign.files.sim_results`).
"""
