# Runs that end early, for the honest-values tests (tests/report_honest.rs): the nightly
# stern-plane jam at 12 kn reaches the depth limit 30 s after starting from 250 m (its deepest
# change, 50 m, looked better than the 76 m from 150 m only because the run stopped there), and
# a hydroplane jam at 12 kn from 100 m surfaces. Their maxima are lower bounds, their minima
# upper bounds, their final values not reached.
name: honest
description: Runs that end early on the depth limit and on surfacing, judged on bounds
vessel: ../../coefficients/flipper_topolino.yaml
defaults: {duration_s: 300, start_trim: neutral, surface_limit_m: 10, depth_limit_m: 300}
manoeuvres:
  - name: stern-plane-jam
    kind: control_system_failure
    with: {stern_deg: 35, bow_deg: -35, counter_after_s: 11, neutral_after_s: 40}
    sweep: {speed_kn: [5, 8, 12], depth_m: [150, 250]}
    requirements:
      # 12 kn from 250 m: at least 50 m, undecided (not passed); from 150 m: 76 m, failed
      - {id: REQ-H-DEPTH, metric: max_depth_change_m, limit: "<= 60 m"}
      # 12 kn from 250 m: at least 46.8 deg, which passes whatever the rest of the run
      - {id: REQ-H-PITCH, metric: max_abs_theta_deg, limit: ">= 10 deg", severity: advisory}
      # 12 kn from 250 m: the final depth of a run that stopped is not reached
      - {id: REQ-H-FINAL, metric: final_depth_m, limit: "<= 290 m", severity: advisory}
  - name: hydroplane-jam
    kind: hydroplane_failure
    with: {speed_kn: 12, depth_m: 100, jammed_plane: 3, jam_deg: 35, counter_after_s: 11, neutral_after_s: 40}
    requirements:
      # surfaced: the shallowest point is at most 10 m, which misses ">= 20 m" for sure
      - {id: REQ-H-SHALLOW, metric: min_depth_m, limit: ">= 20 m"}
