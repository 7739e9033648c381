# The project file of this repository (schema dpdesign.project/1, docs/project.md): `dpdesign build`
# synthesises the shipped designs, simulates the two thesis scenarios and writes the committed
# report; `dpdesign build --check` is the CI gate (regression against tests/golden and every
# certified r_max against its vessel's yaw-rate limit).
schema: dpdesign.project/1
name: dpdesign-shipped
description: Cybership II (thesis designs, backstepping, LMI), the full-scale supply vessel's LMI design with its thrusters and worst-case single failure, and the wave-filtering observers.
designs:
  - specs/controllers/*.yaml
  # the hand-tuned observers; the observers with loop_design (cs2-imu-loop, cs2-imu-loop-afb,
  # sv-imu-loop) run a search of about a minute in `dpdesign synth`: their gain files are committed
  # in specs/scenarios/gains (tests/test_observer_loop.py checks each is the design of its spec)
  - specs/observers/cs2-position.yaml
  - specs/observers/cs2-imu.yaml
  - specs/observers/cs2-imu-dp.yaml
gains: out/gains
golden: tests/golden
# certify every controller as the sampled loop the simulator runs too (the gain files' sampled_data
# section: the largest control period T_max at the yaw-rate limit; `dpdesign simulate` warns above it)
sampled_data: true
simulations:
  # thesis 6.3, Table 6.3: head seas, the three designs with the IMU observer tuned for the loop
  - scenario: specs/scenarios/cs2-head-seas.yaml
    designs: [cs2-pid, cs2-afb-low, cs2-afb-high]
    seeds: 5
    output: out/sim/cs2-head-seas
  # thesis 7.4.2, Fig. 7.14-7.16: the sway step with the experiment's fixed PD gains
  - scenario: specs/scenarios/cs2-sway-step.yaml
    designs: [specs/scenarios/gains/cs2-sway-step-pd.gains.yaml]
    output: out/sim/cs2-sway-step
  # the full-scale supply vessel with its LMI design and the loop-designed observer sv-imu-loop,
  # its truth model and its five thrusters (constrained allocation)
  - scenario: specs/scenarios/sv-head-seas.yaml
    designs: [sv-lmi-hinf-rmax]
    seeds: 2
    output: out/sim/sv-head-seas
  # its worst-case single failure: the starboard switchboard (3 of 5 thrusters) lost at 1500 s
  - scenario: specs/scenarios/sv-failure.yaml
    designs: [sv-lmi-hinf-rmax]
    seeds: 1
    output: out/sim/sv-failure
reports:
  - output: reports/cybership2
    # every observer over the loading set with the first controller of its model (loop stability
    # certified over the hull, the estimation-error gain bracketed: about 3 minutes; `all` for every
    # controller: about 20 minutes, the robust LMI design's loops being the slowest)
    observer_loading: first
    # the designs in reading order (simplest first); `designs: all` takes every design above
    designs: [cs2-pid, cs2-afb-low, cs2-afb-high, cs2-backstepping, cs2-lmi-hinf-rmax, cs2-lmi-robust, sv-lmi-hinf-rmax,
              cs2-position, cs2-imu, cs2-imu-dp, specs/scenarios/gains/cs2-imu-loop.gains.yaml,
              specs/scenarios/gains/cs2-imu-loop-afb.gains.yaml, specs/scenarios/gains/sv-imu-loop.gains.yaml]
    simulations: [cs2-head-seas, cs2-sway-step, sv-head-seas, sv-failure]
    # the capability summary of the shipped campaign (dpdesign campaign specs/campaigns/cs2-capability.yaml
    # -o reports/cs2-capability: 648 runs, about 3 minutes on 2 workers; not re-run by build)
    campaigns: [reports/cs2-capability, reports/sv-capability]
capabilities:
  # the full-scale supply vessel's quasi-static DP capability (dpdesign capability: mean wind, current
  # and wave-drift loads of its tables on the WMO Beaufort scale, balanced against its thrusters),
  # intact and after the loss of each redundancy group
  - vessel: specs/vessels/supply-vessel-truth.yaml
    output: reports/supply-vessel-capability
    # the time-domain envelope of the same vessel and thrusters (dpdesign campaign
    # specs/campaigns/sv-capability.yaml -o reports/sv-capability: 252 runs, about 1-2 minutes on
    # 2 workers; not re-run by build) on the static-vs-dynamic figure
    campaigns: [reports/sv-capability]
  # Cybership II with its Appendix E thrusters (rudder sectors, astern thrust, the bow tunnel) and
  # environment tables Froude-scaled from the supply vessel, on the WMO table at the same scale;
  # intact and after the loss of the bow tunnel or the port propeller-rudder (it has no groups)
  - vessel: specs/vessels/cybership2-capability.yaml
    output: reports/cybership2-capability
    beaufort: specs/environments/beaufort-wmo-cs2.yaml
    failures: [bow, port]
