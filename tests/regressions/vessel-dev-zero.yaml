# args: --list
# exit: 2
# expect: vessel-dev-zero.yaml:4:9: vessel: cannot read the vessel file /dev/zero: not a regular file (a character device)
vessel: /dev/zero
manoeuvres:
  - name: turn
    kind: turning_circle
    with: {speed_kn: 8, rudder_deg: 20, duration_s: 20}
