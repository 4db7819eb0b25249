# A small casualty campaign for the envelope tests (tests/envelope.rs): a stern-plane jam at
# two speeds, searched over the start depth, and the crew's delay in answering a flood.
name: envelope-test
vessel: ../../coefficients/flipper_topolino.yaml
defaults: {duration_s: 60, sample_s: 1, depth_limit_m: 400, surface_limit_m: 5}
manoeuvres:
  - name: jam-dive
    kind: casualty
    with:
      speed_kn: 6
      depth_m: 100
      events:
        - {name: jam, at_s: 0, jam: {mode: stern, deg: 15}}
        - {name: recover, after: jam, delay_s: 20, rpm: 0}
    envelope: {speeds_kn: [4, 8], search: depth_m, range: [10, 310], resolution: 2}
    requirements:
      - {id: REQ-DEEP, metric: max_depth_m, limit: "<= 300 m"}
      - {id: REQ-SHALLOW, metric: min_depth_m, limit: ">= 30 m"}
  - name: flood-crew
    kind: casualty
    with:
      speed_kn: 6
      depth_m: 150
      duration_s: 150
      events:
        - {name: flood, at_s: 0, flood: {compartment: engine_room, hole_area_m2: 0.02}}
        - {name: crew, after: flood, delay_s: 10, isolate: engine_room, blow: [fwd, aft]}
    envelope: {speeds_kn: [6], search: events.crew.delay_s, range: [0, 120], resolution: 1, coarse: 6}
    requirements:
      - {id: REQ-FLOOD-DEEP, metric: max_depth_m, limit: "<= 160 m"}
