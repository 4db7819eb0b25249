# args: --list
# exit: 2
# expect: boolean-yes.yaml:8:53: manoeuvres[0].with.cross_flow: expected true or false, found "yes"
vessel: ../../coefficients/flipper_topolino.yaml
manoeuvres:
  - name: turn
    kind: turning_circle
    with: {speed_kn: 8, rudder_deg: 20, cross_flow: yes}
