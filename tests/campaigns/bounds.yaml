# A duration that a run ending early makes a bound, for tests/report_bounds.rs: the nightly
# stern-plane jam at 12 kn, counter manoeuvre at 11 s. From 150 m the depth rate is arrested
# 29.05 s after the counter manoeuvre; from 250 m the run reaches the depth limit at 30.04 s
# before the arrest, so its time to arrest is at least 30.04 - 11 = 19.04 s.
name: bounds
description: A time to arrest the depth rate of a run that reached the depth limit, judged on its bound
vessel: ../../coefficients/flipper_topolino.yaml
defaults: {duration_s: 300, start_trim: neutral, surface_limit_m: 10, depth_limit_m: 300}
manoeuvres:
  - name: stern-plane-jam
    kind: control_system_failure
    with: {speed_kn: 12, stern_deg: 35, bow_deg: -35, counter_after_s: 11, neutral_after_s: 40}
    sweep: {depth_m: [150, 250]}
    requirements:
      # from 250 m: at least 19.04 s, which misses "<= 15 s" whatever the rest of the run
      - {id: REQ-B-FAST, metric: time_to_arrest_depth_rate_s, limit: "<= 15 s"}
      # from 250 m: at least 19.04 s, so "<= 40 s" is not decided (not passed)
      - {id: REQ-B-SLOW, metric: time_to_arrest_depth_rate_s, limit: "<= 40 s", severity: advisory}
      # from 250 m: at least 19.04 s passes ">= 10 s" for sure
      - {id: REQ-B-NOT-ABRUPT, metric: time_to_arrest_depth_rate_s, limit: ">= 10 s", severity: advisory}
