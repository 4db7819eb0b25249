# args: --list
# exit: 2
# expect: nan.trace.csv:3: column 1 `t_s`: `NaN` is not a finite number
vessel: ../../coefficients/flipper_topolino.yaml
manoeuvres:
  - name: turn
    kind: turning_circle
    with: {speed_kn: 8, rudder_deg: 20, duration_s: 20}
    reference: {file: nan.trace.csv, channels: {z0_m: {band: 1}}}
