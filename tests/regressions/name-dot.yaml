# args: --list
# exit: 2
# expect: name-dot.yaml:6:11: manoeuvres[0].name: `.` cannot be a manoeuvre name
vessel: ../../coefficients/flipper_topolino.yaml
manoeuvres:
  - name: .
    kind: straight_line
    with: {speed_kn: 8}
