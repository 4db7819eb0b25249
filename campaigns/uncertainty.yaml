# yaml-language-server: $schema=../docs/campaign.schema.json
# Uncertainty review of Flipper Topolino (L = 62 m): how sure the nightly turning circles and
# zig-zags at ordered depth and the stern-plane jam recovery at ordered depth (from
# campaigns/nightly.yaml and campaigns/casualties.yaml, same settings and requirements) are to
# pass when the data set's coefficients are off. The hydrodynamic derivatives are regression
# estimates over other boats (thesis Sec. 4.7, App. E): 10 % relative standard deviation each;
# the cross-flow drag and sail lift coefficients 20 %. 200 Latin-hypercube samples, the same
# boats in every case; the autopilot keeps the gains designed on the nominal data set.
name: uncertainty
description: P(pass) of the nightly manoeuvres and the jam recovery under coefficient uncertainty
vessel: ../coefficients/flipper_topolino.yaml
defaults:
  depth_m: 150
  duration_s: 600
  start_trim: neutral
  surface_limit_m: 10
  depth_limit_m: 300
traces: failed
uncertainty:
  samples: 200
  method: lhs
  seed: 2015
  confidence: 0.95
  coefficients:
    "hydrodynamics.*": {rel_sd: 0.10}
    cross_flow.Cd: {rel_sd: 0.20}
    vortex.Cl: {rel_sd: 0.20}
manoeuvres:
  - name: turning-circle
    kind: turning_circle
    with: {control: {depth: hold, depth_reserve_deg: 7}}
    sweep: {speed_kn: [4, 8, 12, 16], rudder_deg: [-35, -20, -10, 10, 20, 35]}
    requirements:
      - {id: REQ-TURN-01, metric: tactical_diameter_m, limit: "<= 5 L", source: "IMO MSC.137(76) 5.3.1.2"}
      - {id: REQ-TURN-05, metric: max_depth_error_m, limit: "<= 3 m", source: "depth keeping at ordered depth (design spec 3.3)"}
      - {id: REQ-TURN-06, metric: plane_saturation_pct, limit: "<= 20 %", severity: advisory, source: "autopilot margin (design spec 3.3)"}
      - {id: REQ-TURN-02, metric: advance_m, limit: "<= 4.5 L", source: "IMO MSC.137(76) 5.3.1.1"}
      - {id: REQ-TURN-03, metric: max_depth_change_m, limit: "<= 50 m", source: "depth keeping in turns (design spec 3.2)"}
      - {id: REQ-TURN-04, metric: max_heel_deg, limit: "<= 15 deg", severity: advisory, source: "crew comfort (design spec 3.4)"}
  - name: zigzag-10-10
    kind: zigzag
    with: {plane: horizontal, deflection_deg: 10, switch_deg: 10, executes: 5, control: {depth: hold, depth_reserve_deg: 7}}
    sweep: {speed_kn: [4, 8, 12]}
    requirements:
      - {id: REQ-ZZ10-01, metric: first_overshoot_deg, limit: "<= clamp(5 + 0.5*L/V, 10, 20) deg", source: "IMO MSC.137(76) 5.4.1"}
      - {id: REQ-ZZ10-02, metric: second_overshoot_deg, limit: "<= clamp(17.5 + 0.75*L/V, 25, 40) deg", source: "IMO MSC.137(76) 5.4.2"}
      - {id: REQ-ZZ10-03, metric: time_to_first_execute_s, limit: "<= 60 s", severity: advisory, source: "initial turning ability (design spec 3.1)"}
  - name: zigzag-20-20
    kind: zigzag
    with: {plane: horizontal, deflection_deg: 20, switch_deg: 20, executes: 5, control: {depth: hold, depth_reserve_deg: 7}}
    sweep: {speed_kn: [4, 8, 12]}
    requirements:
      - {id: REQ-ZZ20-01, metric: first_overshoot_deg, limit: "<= 25 deg", source: "IMO MSC.137(76) 5.4.3"}
  - name: jam-dive
    kind: casualty
    with:
      duration_s: 300
      surface_limit_m: 2
      depth_limit_m: 350
      control: {depth: hold}
      events:
        - {name: jam, at_s: 10, jam: {mode: stern, deg: 35}}
        - {name: react, after: jam, delay_s: 5, control: off, bow_deg: 35, rpm: 30}
        - {name: blow, after: jam, when: "depth_m > 260", blow: [fwd, aft]}
    sweep: {speed_kn: [4, 8, 12, 16], depth_m: [100, 150, 200, 250]}
    requirements:
      - {id: REQ-JAMD-01, metric: max_depth_m, limit: "<= 300 m", source: "test depth (design spec 4.1)"}
      - {id: REQ-JAMD-02, metric: min_depth_m, limit: ">= 10 m", severity: advisory, source: "no broaching (design spec 4.2)"}
      - {id: REQ-JAMD-03, metric: max_abs_theta_deg, limit: "<= 45 deg", severity: advisory, source: "crew and equipment (design spec 4.3)"}
  - name: jam-rise
    kind: casualty
    with:
      duration_s: 300
      surface_limit_m: 2
      depth_limit_m: 350
      control: {depth: hold}
      events:
        - {name: jam, at_s: 10, jam: {mode: stern, deg: -35}}
        - {name: react, after: jam, delay_s: 5, control: off, bow_deg: -35, rpm: 30}
    sweep: {speed_kn: [4, 8, 12, 16], depth_m: [100, 150, 200, 250]}
    requirements:
      - {id: REQ-JAMR-01, metric: min_depth_m, limit: ">= 10 m", source: "no broaching (design spec 4.2)"}
      - {id: REQ-JAMR-02, metric: max_depth_m, limit: "<= 300 m", source: "test depth (design spec 4.1)"}
# Closing note (run of 2026-12-17, `subsim run campaigns/uncertainty.yaml --jobs 2` on the shared
# 2-core machine, about 63 % of a core available): 62 cases x 201 runs, 2 min 57 s wall, 113 s
# user CPU, 19.6 MB max RSS; no sample diverged or failed to trim. Lowest P(pass):
# 1. REQ-JAMR-01 (jam to rise, no broaching, required) at 16 kn from 100 m: P = 0.000 (the
#    nominal fails too). Not a coefficient question: every boat broaches (|Spearman| <= 0.16
#    for all 68 coefficients); the recovery procedure is too slow at that speed and depth.
# 2. REQ-JAMD-02 (jam to dive, no broaching, advisory) at 8-16 kn from 200-250 m: P = 0.000; the
#    emergency blow brings every boat to the surface (min depth 2.0 m in all samples), again
#    whatever the coefficients: the procedure, not the data set, decides it.
# 3. REQ-JAMD-03 (jam to dive, pitch <= 45 deg, advisory) at 16 kn: P = 0.000 (max pitch 63-83 deg
#    from 5 to 95 %), and at 8 kn P = 0.60 (lower bound 0.54) with a nominal pass: driven by the
#    stern-plane moment M_ds (Spearman -0.78), then Cd (-0.37) and M_q (+0.30).
# Among requirements the nominal boat passes, the lowest are REQ-TURN-04 (heel <= 15 deg, 16 kn,
# 35 deg rudder; P = 0.53, driven by K_r +0.53, Y_v +0.46, K_v -0.44) and REQ-TURN-05 (depth
# error <= 3 m in the same turn; P = 0.61, driven by Cd -0.58, Y_v +0.43, K_r +0.35): margins
# the nominal verdict calls passes that a 10 % error in the roll and sway derivatives takes away.
