# args: --list
# exit: 2
# expect: reference-dev-zero.yaml:9:23: manoeuvres[0].reference.file: /dev/zero: cannot read: not a regular file (a character device)
vessel: ../../coefficients/flipper_topolino.yaml
manoeuvres:
  - name: turn
    kind: turning_circle
    with: {speed_kn: 8, rudder_deg: 20, duration_s: 20}
    reference: {file: /dev/zero, channels: {z0_m: {band: 1}}}
