# args: --list
# exit: 2
# expect: header-only.trace.csv: no data rows
vessel: ../../coefficients/flipper_topolino.yaml
manoeuvres:
  - name: turn
    kind: turning_circle
    with: {speed_kn: 8, rudder_deg: 20, duration_s: 20}
    reference: {file: header-only.trace.csv, channels: {z0_m: {band: 1}}}
