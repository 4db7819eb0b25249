# args: --list
# exit: 2
# expect: limit-unit-at-its-character.yaml:12:60: manoeuvres[0].requirements[0].limit: unknown unit `Lx` at column 6
# expect: limit-unit-at-its-character.yaml:13:26: manoeuvres[0].requirements[1].metric: unknown metric `tactical_diametr_m`
# expect: limit-unit-at-its-character.yaml:14:25: manoeuvres[0].cases[0].ruder_deg: unknown key `ruder_deg` for a turning_circle; did you mean `rudder_deg`?
vessel: ../../coefficients/flipper_topolino.yaml
manoeuvres:
  - name: tc
    kind: turning_circle
    with: {speed_kn: 5}
    requirements:
      - {id: R1, metric: tactical_diameter_m, limit: "<= 5 Lx"}
      - {id: R2, metric: tactical_diametr_m, limit: "<= 5 L"}
    cases: [{ruder_deg: 20}]
