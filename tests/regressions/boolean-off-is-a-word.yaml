# args: --list
# exit: 0
# expect-stdout: "control":"off"
vessel: ../../coefficients/flipper_topolino.yaml
manoeuvres:
  - name: turn
    kind: turning_circle
    with: {speed_kn: 8, rudder_deg: 20, control: off}
