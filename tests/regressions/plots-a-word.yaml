# args: --list
# exit: 2
# expect: plots-a-word.yaml:9:5: manoeuvres[0].plots: invalid value: string "some", expected `all`, `none` or a list of case ids and mappings of swept keys to values
vessel: ../../coefficients/flipper_topolino.yaml
manoeuvres:
  - name: turn
    kind: turning_circle
    sweep: {speed_kn: [4, 8]}
    plots: some
    with: {rudder_deg: 20, duration_s: 100}
