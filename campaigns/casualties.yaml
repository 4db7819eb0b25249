# yaml-language-server: $schema=../docs/campaign.schema.json
# Casualty review of Flipper Topolino (L = 62 m, test depth 300 m): stern-plane jams to dive and
# to rise with the crew's recovery, aft and forward floods with isolation and an emergency blow,
# and the safe operating envelope these casualties leave at 4-16 kn. Every case starts in
# neutral trim at ordered depth with the depth autopilot on (normal operation); the casualty
# scripts switch it off when the crew takes the planes by hand.
#
# Recovery procedures (the crew reacts 5 s after a jam, 10 s after a flood):
# - jam to dive (all four x-stern planes at 35 deg dive): planes by hand, bow planes full rise,
#   shaft to 30 rpm; both main-ballast groups blown if the boat passes 260 m.
# - jam to rise (35 deg rise): bow planes full dive, shaft to 30 rpm.
# - flood: the compartment isolated and the depth autopilot ordered 50 m shallower; both groups
#   blown if the boat still goes 20 m deeper than it started.
# A run that reaches the depth limit (350 m) fails every required criterion; one that surfaces
# (2 m) is judged on the deepest point it reached and fails its broaching criterion. An emergency
# blow brings the boat to the surface, which is the aim of the blow: broaching after a dive
# casualty or a flood is advisory, after a jam to rise it is the casualty itself and required.
name: casualties
description: Casualty review of Flipper Topolino (jams, floods, emergency blow, safe operating envelope)
vessel: ../coefficients/flipper_topolino.yaml
defaults:
  duration_s: 300
  start_trim: neutral
  surface_limit_m: 2
  depth_limit_m: 350
  control: {depth: hold}
manoeuvres:
  - name: jam-dive
    kind: casualty
    with:
      events:
        - {name: jam, at_s: 10, jam: {mode: stern, deg: 35}}
        - {name: react, after: jam, delay_s: 5, control: off, bow_deg: 35, rpm: 30}
        - {name: blow, after: jam, when: "depth_m > 260", blow: [fwd, aft]}
    sweep: {speed_kn: [4, 8, 12, 16], depth_m: [100, 150, 200, 250]}
    envelope: {speeds_kn: [4, 6, 8, 10, 12, 14, 16], search: depth_m, range: [20, 320], resolution: 1}
    requirements:
      - {id: REQ-JAMD-01, metric: max_depth_m, limit: "<= 300 m", source: "test depth (design spec 4.1)"}
      - {id: REQ-JAMD-02, metric: min_depth_m, limit: ">= 10 m", severity: advisory, source: "no broaching (design spec 4.2)"}
      - {id: REQ-JAMD-03, metric: max_abs_theta_deg, limit: "<= 45 deg", severity: advisory, source: "crew and equipment (design spec 4.3)"}
  - name: jam-dive-reaction
    kind: casualty
    with:
      depth_m: 150
      events:
        - {name: jam, at_s: 10, jam: {mode: stern, deg: 35}}
        - {name: react, after: jam, delay_s: 5, control: off, bow_deg: 35, rpm: 30}
        - {name: blow, after: jam, when: "depth_m > 260", blow: [fwd, aft]}
    sweep: {speed_kn: [8, 12, 16]}
    envelope: {speeds_kn: [6, 8, 10, 12, 14, 16], search: events.react.delay_s, range: [0, 60], resolution: 0.5}
    requirements:
      - {id: REQ-JAMT-01, metric: max_depth_m, limit: "<= 300 m", source: "test depth (design spec 4.1)"}
  - name: jam-rise
    kind: casualty
    with:
      events:
        - {name: jam, at_s: 10, jam: {mode: stern, deg: -35}}
        - {name: react, after: jam, delay_s: 5, control: off, bow_deg: -35, rpm: 30}
    sweep: {speed_kn: [4, 8, 12, 16], depth_m: [100, 150, 200, 250]}
    envelope: {speeds_kn: [4, 6, 8, 10, 12, 14, 16], search: depth_m, range: [20, 320], resolution: 1}
    requirements:
      - {id: REQ-JAMR-01, metric: min_depth_m, limit: ">= 10 m", source: "no broaching (design spec 4.2)"}
      - {id: REQ-JAMR-02, metric: max_depth_m, limit: "<= 300 m", source: "test depth (design spec 4.1)"}
  - name: flood-aft-small
    kind: casualty
    with:
      events:
        - {name: hole, at_s: 10, flood: {compartment: engine_room, hole_area_m2: 0.01}}
        - {name: isolate, after: hole, delay_s: 10, isolate: engine_room, control: {depth: 50}}
        - {name: blow, after: hole, when: "depth_change_m > 20", blow: [fwd, aft]}
    sweep: {speed_kn: [4, 8, 12, 16], depth_m: [100, 250]}
    envelope: {speeds_kn: [4, 6, 8, 10, 12, 14, 16], search: depth_m, range: [20, 320], resolution: 1}
    requirements:
      - {id: REQ-FLAS-01, metric: max_depth_m, limit: "<= 300 m", source: "test depth (design spec 4.1)"}
      - {id: REQ-FLAS-02, metric: min_depth_m, limit: ">= 10 m", severity: advisory, source: "no broaching (design spec 4.2)"}
      - {id: REQ-FLAS-03, metric: final_flooded_m3, limit: "<= 40 m3", severity: advisory, source: "reserve buoyancy (design spec 4.4)"}
  - name: flood-aft-large
    kind: casualty
    with:
      events:
        - {name: hole, at_s: 10, flood: {compartment: engine_room, hole_area_m2: 0.05}}
        - {name: isolate, after: hole, delay_s: 10, isolate: engine_room, control: {depth: 50}}
        - {name: blow, after: hole, when: "depth_change_m > 20", blow: [fwd, aft]}
    sweep: {speed_kn: [4, 8, 12, 16], depth_m: [100, 250]}
    envelope: {speeds_kn: [4, 6, 8, 10, 12, 14, 16], search: depth_m, range: [20, 320], resolution: 1}
    requirements:
      - {id: REQ-FLAL-01, metric: max_depth_m, limit: "<= 300 m", source: "test depth (design spec 4.1)"}
      - {id: REQ-FLAL-02, metric: min_depth_m, limit: ">= 10 m", severity: advisory, source: "no broaching (design spec 4.2)"}
      - {id: REQ-FLAL-03, metric: final_flooded_m3, limit: "<= 40 m3", severity: advisory, source: "reserve buoyancy (design spec 4.4)"}
  - name: flood-fwd-small
    kind: casualty
    with:
      events:
        - {name: hole, at_s: 10, flood: {compartment: torpedo_room, hole_area_m2: 0.01}}
        - {name: isolate, after: hole, delay_s: 10, isolate: torpedo_room, control: {depth: 50}}
        - {name: blow, after: hole, when: "depth_change_m > 20", blow: [fwd, aft]}
    sweep: {speed_kn: [4, 8, 12, 16], depth_m: [100, 250]}
    envelope: {speeds_kn: [4, 6, 8, 10, 12, 14, 16], search: depth_m, range: [20, 320], resolution: 1}
    requirements:
      - {id: REQ-FLFS-01, metric: max_depth_m, limit: "<= 300 m", source: "test depth (design spec 4.1)"}
      - {id: REQ-FLFS-02, metric: min_depth_m, limit: ">= 10 m", severity: advisory, source: "no broaching (design spec 4.2)"}
      - {id: REQ-FLFS-03, metric: final_flooded_m3, limit: "<= 40 m3", severity: advisory, source: "reserve buoyancy (design spec 4.4)"}
  - name: flood-fwd-large
    kind: casualty
    with:
      events:
        - {name: hole, at_s: 10, flood: {compartment: torpedo_room, hole_area_m2: 0.05}}
        - {name: isolate, after: hole, delay_s: 10, isolate: torpedo_room, control: {depth: 50}}
        - {name: blow, after: hole, when: "depth_change_m > 20", blow: [fwd, aft]}
    sweep: {speed_kn: [4, 8, 12, 16], depth_m: [100, 250]}
    envelope: {speeds_kn: [4, 6, 8, 10, 12, 14, 16], search: depth_m, range: [20, 320], resolution: 1}
    requirements:
      - {id: REQ-FLFL-01, metric: max_depth_m, limit: "<= 300 m", source: "test depth (design spec 4.1)"}
      - {id: REQ-FLFL-02, metric: min_depth_m, limit: ">= 10 m", severity: advisory, source: "no broaching (design spec 4.2)"}
      - {id: REQ-FLFL-03, metric: final_flooded_m3, limit: "<= 40 m3", severity: advisory, source: "reserve buoyancy (design spec 4.4)"}
