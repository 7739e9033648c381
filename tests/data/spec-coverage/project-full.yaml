# Every key of a project file (schema dpdesign.project/1), paths relative to this file.
schema: dpdesign.project/1
name: coverage-project
description: All sections and keys.
designs:
  - ../../../specs/controllers/cs2-pid.yaml
gains: out/gains
golden: golden
state: out/state.json
simulations:
  - scenario: ../../../specs/scenarios/cs2-sway-step.yaml
    designs: [cs2-pid, ../../../specs/scenarios/gains/cs2-sway-step-pd.gains.yaml]
    seeds: 2
    output: out/sim/step
    csv: true
    plots: false
    baseline: cs2-pid
reports:
  - output: out/report
    designs: [cs2-pid]
    simulations: [cs2-sway-step]
    baseline: cs2-pid
    sweep: false
    campaigns: [../../../reports/cs2-capability]
