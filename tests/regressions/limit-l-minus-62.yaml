# args: --list
# exit: 2
# expect: limit-l-minus-62.yaml:10:54: manoeuvres[0].requirements[0].limit: limit `<= L/(L-62)` cannot be evaluated for L = 62 m, V = 4.116 m/s
vessel: ../../coefficients/flipper_topolino.yaml
manoeuvres:
  - name: turn
    kind: turning_circle
    with: {speed_kn: 8, rudder_deg: 20, duration_s: 20}
    requirements:
      - {id: R1, metric: tactical_diameter_m, limit: "<= L/(L-62)", severity: advisory}
