# yaml-language-server: $schema=../docs/campaign.schema.json
# Nightly requirement review of Flipper Topolino (L = 62 m): turning circles both sides at 4-16 kn
# and 10-35 deg and 10/10 and 20/20 zig-zags at ordered depth (depth autopilot on, as real trials
# are run), depth changes and course changes with the autopilots, open-loop vertical zig-zags and
# meanders at increasing speed, and stern-plane jam recovery at several speeds and depths, all
# from the neutral-trim start. Cases that surface or reach the depth limit fail the requirements
# whose metric they could not reach, as in a real review. The depth autopilot keeps 7 deg of the
# x-stern travel for depth against the rudder order (depth_reserve_deg): with the rudder at full
# priority the bow planes alone lose about 7 m in the 16 kn, 35 deg turn.
name: nightly
description: Requirement review of Flipper Topolino (IMO MSC.137(76)-style limits, depth safety)
vessel: ../coefficients/flipper_topolino.yaml
defaults:
  depth_m: 150
  duration_s: 600
  start_trim: neutral
  surface_limit_m: 10
  depth_limit_m: 300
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
  - name: depth-change
    kind: depth_change
    with: {duration_s: 400}
    sweep: {speed_kn: [4, 8, 12], to_depth_m: [100, 200]}
    requirements:
      - {id: REQ-DC-01, metric: depth_overshoot_m, limit: "<= 2 m", source: "depth changes (design spec 4.4)"}
      - {id: REQ-DC-02, metric: settling_time_s, limit: "<= 300 s", source: "depth changes (design spec 4.4)"}
      - {id: REQ-DC-03, metric: max_abs_theta_deg, limit: "<= 11 deg", source: "pitch limit 10 deg + 1 (design spec 4.4)"}
  - name: course-change
    kind: course_change
    with: {change_deg: 90, duration_s: 400}
    sweep: {speed_kn: [4, 8, 12]}
    requirements:
      - {id: REQ-CC-01, metric: heading_overshoot_deg, limit: "<= 5 deg", source: "course changes (design spec 3.5)"}
      - {id: REQ-CC-02, metric: max_depth_error_m, limit: "<= 3 m", source: "depth keeping at ordered depth (design spec 3.3)"}
  - name: zigzag-vertical
    kind: zigzag
    with: {plane: vertical, deflection_deg: 5, switch_deg: 5, executes: 5, duration_s: 300}
    sweep: {speed_kn: [4, 8, 12]}
    requirements:
      - {id: REQ-VZZ-01, metric: first_overshoot_deg, limit: "<= 5 deg", source: "pitch control (design spec 4.1)"}
      - {id: REQ-VZZ-02, metric: first_depth_overshoot_m, limit: "<= 15 m", source: "depth control (design spec 4.2)"}
      - {id: REQ-VZZ-03, metric: max_depth_change_m, limit: "<= 50 m", source: "depth keeping (design spec 4.2)"}
  - name: meander
    kind: meander
    with: {stern_deg: 5, bow_deg: -10, trim_deg: 5, duration_s: 300}
    sweep: {speed_kn: [4, 6, 8, 10, 12]}
    requirements:
      - {id: REQ-MEA-01, metric: max_depth_change_m, limit: "<= 20 m", source: "depth keeping (design spec 4.3)"}
      - {id: REQ-MEA-02, metric: max_abs_theta_deg, limit: "<= 10 deg", severity: advisory}
  - name: stern-plane-jam
    kind: control_system_failure
    with: {stern_deg: 35, bow_deg: -35, counter_after_s: 11, neutral_after_s: 40, duration_s: 300}
    sweep: {speed_kn: [5, 8, 12], depth_m: [100, 150, 250]}
    requirements:
      - {id: REQ-JAM-01, metric: max_depth_change_m, limit: "<= 40 m", source: "safe operating envelope (design spec 5.1): |depth change| either way"}
      - {id: REQ-JAM-02, metric: max_abs_theta_deg, limit: "<= 25 deg", source: "safe operating envelope (design spec 5.2)"}
  - name: hydroplane-jam
    kind: hydroplane_failure
    with: {jammed_plane: 3, jam_deg: 35, counter_after_s: 11, neutral_after_s: 40, duration_s: 300}
    sweep: {speed_kn: [5, 8, 12], depth_m: [100, 250]}
    requirements:
      - {id: REQ-HPJ-01, metric: max_depth_change_m, limit: "<= 40 m", source: "safe operating envelope (design spec 5.3): |depth change| either way"}
