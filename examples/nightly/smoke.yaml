# A small, fast stand-in for campaigns/nightly.yaml (a few seconds): the nightly job's smoke test
# (tests/nightly.rs) and a quick try of examples/nightly/nightly.sh. Turning circles both sides at
# 8 kn and a 10/10 zig-zag; one advisory criterion (heel) that no design meets, so that the job's
# exit code policy (advisory failures never fail it) is exercised, and a tight required turning
# criterion (REQ-TURN-07) that Flipper Topolino meets (tactical diameter 109 m) and a variant with
# the rudder coefficients Y_dr, N_dr (and their eta terms) scaled by 0.8 misses (125 m).
name: nightly-smoke
description: Smoke test of the nightly job (turning circles and a zig-zag)
vessel: ../../coefficients/flipper_topolino.yaml
defaults: {depth_m: 150, duration_s: 300, sample_s: 1, start_trim: neutral, surface_limit_m: 10, depth_limit_m: 300}
manoeuvres:
  - name: turning-circle
    kind: turning_circle
    sweep: {speed_kn: [8], rudder_deg: [-35, 35]}
    requirements:
      - {id: REQ-TURN-01, metric: tactical_diameter_m, limit: "<= 5 L", source: "IMO MSC.137(76) 5.3.1.2"}
      - {id: REQ-TURN-07, metric: tactical_diameter_m, limit: "<= 1.9 L", source: "smoke test: met by the design files, missed with the rudder forces 20 % smaller"}
      - {id: REQ-TURN-02, metric: advance_m, limit: "<= 4.5 L", source: "IMO MSC.137(76) 5.3.1.1"}
      - {id: REQ-TURN-04, metric: max_heel_deg, limit: "<= 0.01 deg", severity: advisory, source: "smoke test: always fails"}
  - name: zigzag-10-10
    kind: zigzag
    with: {plane: horizontal, deflection_deg: 10, switch_deg: 10, executes: 3, duration_s: 200}
    sweep: {speed_kn: [8]}
    requirements:
      - {id: REQ-ZZ10-01, metric: first_overshoot_deg, limit: "<= clamp(5 + 0.5*L/V, 10, 20) deg", source: "IMO MSC.137(76) 5.4.1"}
