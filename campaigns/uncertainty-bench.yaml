# yaml-language-server: $schema=../docs/campaign.schema.json
# The scale benchmark of uncertainty campaigns (issue 12): 1,000 Latin-hypercube samples of the
# open-loop 400 s turning circle that `subsim bench` times (5 kn, rudder -20 deg, 200 m, straight
# and level start, default tolerances), every hydrodynamic derivative 10 % and Cd, Cl 20 %
# uncertain. Compare its wall time on 2 jobs with 1,000 x the `subsim bench` median / 2
# (docs/benchmarks.md, "Uncertainty").
name: uncertainty-bench
vessel: ../coefficients/flipper_topolino.yaml
traces: none
uncertainty:
  samples: 1000
  seed: 1
  coefficients:
    "hydrodynamics.*": {rel_sd: 0.10}
    cross_flow.Cd: {rel_sd: 0.20}
    vortex.Cl: {rel_sd: 0.20}
manoeuvres:
  - name: turning-circle-400s
    kind: turning_circle
    with: {speed_kn: 5, rudder_deg: -20, depth_m: 200, duration_s: 400}
    requirements:
      - {id: REQ-BENCH-01, metric: tactical_diameter_m, limit: "<= 5 L"}
      - {id: REQ-BENCH-02, metric: advance_m, limit: "<= 4.5 L"}
