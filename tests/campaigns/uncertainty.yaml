# A small uncertainty campaign for tests/uncertainty.rs: two short turning circles and a depth
# hold under the autopilot, 24 Latin-hypercube samples of the hydrodynamic derivatives and the
# cross-flow drag.
vessel: ../../coefficients/flipper_topolino.yaml
defaults: {depth_m: 150, duration_s: 120, start_trim: neutral}
uncertainty:
  samples: 24
  seed: 3
  traces: 2
  coefficients:
    "hydrodynamics.N_*": {rel_sd: 0.10}
    "hydrodynamics.Y_*": {rel_sd: 0.10}
    cross_flow.Cd: {rel_sd: 0.20}
manoeuvres:
  - name: turn
    kind: turning_circle
    sweep: {speed_kn: [8], rudder_deg: [-35, 35]}
    requirements:
      - {id: REQ-ADV, metric: advance_m, limit: "<= 4 L"}
      - {id: REQ-TD, metric: tactical_diameter_m, limit: "<= 4 L", probability: ">= 0.5"}
  - name: hold
    kind: course_change
    with: {speed_kn: 8, change_deg: 30, control: {depth: hold, heading: hold}}
    uncertainty:
      samples: 8
      coefficients:
        M_q: {rel_range: 0.3}
    requirements:
      - {id: REQ-HOLD, metric: max_depth_change_m, limit: "<= 5 m"}
