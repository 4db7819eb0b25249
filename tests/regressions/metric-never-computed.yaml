# args: --list
# exit: 2
# expect: metric-never-computed.yaml:10:26: manoeuvres[0].requirements[0].metric: metric `first_depth_overshoot_m` is never computed for this manoeuvre's cases
vessel: ../../coefficients/flipper_topolino.yaml
manoeuvres:
  - name: zz
    kind: zigzag
    with: {plane: horizontal, deflection_deg: 10, switch_deg: 10, speed_kn: 8}
    requirements:
      - {id: R1, metric: first_depth_overshoot_m, limit: "<= 3 m", severity: advisory}
