"""Bundled verification simulator (issue 6): Cybership II in irregular waves with drift,
sensors, an estimator, the controller of a gain file and thrust allocation.

One concept per module:

* :mod:`.plant` -- 3-DOF vessel (2.63)-(2.68) with Coriolis, nonlinear damping, current
  (2.69)-(2.72); the ``truth_model`` keys of a vessel spec.
* :mod:`.thrusters` -- the plant-side thruster physics (E.5)-(E.8) with rate limits.
* :mod:`.waves` -- JONSWAP wave components, elevation ``zeta`` and first-order motion.
* :mod:`.drift` -- Newman's slowly-varying drift (2.79)-(2.82), current and wind (2.73)-(2.78).
* :mod:`.sensors` -- position reference, IMU (3.2.2) and gravity compensation (3.3).
* :mod:`.estimators` -- pluggable state estimators (perfect, linear observer gain file).
* :mod:`.controller` -- the discretised gain-file control law (5.17), (5.44), or the backstepping
  law (5.78), (5.89)-(5.91) when the gain file holds one (:func:`.controller.make_controller`).
* :mod:`.reference` -- reference trajectory about a centre of rotation (5.8)-(5.10).
* :mod:`.actuation` -- allocation adapters feeding the thrusters.
* :mod:`.scenario` -- ``schema: dpdesign.scenario/1`` files.
* :mod:`.loop` -- the fixed-step closed loop.
* :mod:`.metrics` -- Table 6.3 indicators and Fig. 7.15 energy.
* :mod:`.output`, :mod:`.plots` -- CSV/JSON and figures (separate steps).
"""
