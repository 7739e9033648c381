# The project file of this repository (schema dpdesign.project/1, docs/project.md): `dpdesign build`
# synthesises the shipped designs, simulates the two thesis scenarios and writes the committed
# report; `dpdesign build --check` is the CI gate (regression against tests/golden and every
# certified r_max against its vessel's yaw-rate limit).
schema: dpdesign.project/1
name: dpdesign-shipped
description: Cybership II (thesis designs, backstepping, LMI), the full-scale supply vessel's LMI design and the wave-filtering observers.
designs:
  - specs/controllers/*.yaml
  - specs/observers/*.yaml
gains: out/gains
golden: tests/golden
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
reports:
  - output: reports/cybership2
    # the designs in reading order (simplest first); `designs: all` takes every design above
    designs: [cs2-pid, cs2-afb-low, cs2-afb-high, cs2-backstepping, cs2-lmi-hinf-rmax, cs2-lmi-robust, sv-lmi-hinf-rmax,
              cs2-position, cs2-imu, cs2-imu-dp]
    simulations: [cs2-head-seas, cs2-sway-step]
    # the capability summary of the shipped campaign (dpdesign campaign specs/campaigns/cs2-capability.yaml
    # -o reports/cs2-capability: 648 runs, about 3 minutes on 2 workers; not re-run by build)
    campaigns: [reports/cs2-capability]
