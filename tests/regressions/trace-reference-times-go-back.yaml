# args: --list
# exit: 2
# expect: trace-reference-times-go-back.yaml:10:23: manoeuvres[0].reference.file: 
# expect: times-go-back.trace.csv:4: column 1 `t_s`: t = 1 s does not come after the previous row's t = 2 s
vessel: ../../coefficients/flipper_topolino.yaml
manoeuvres:
  - name: turn
    kind: turning_circle
    with: {speed_kn: 8, rudder_deg: 20, duration_s: 20}
    reference: {file: times-go-back.trace.csv, channels: {z0_m: {band: 1}}}
