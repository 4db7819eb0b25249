# args: --list
# exit: 2
# expect: plots-three-problems.yaml:12:23: manoeuvres[0].plots[0].depth_m: `depth_m` is not swept in this manoeuvre (swept keys: speed_kn, rudder_deg)
# expect: plots-three-problems.yaml:12:40: manoeuvres[0].plots[1].speed_kn: `7` is not a value of `speed_kn` in this manoeuvre (values: 4, 8)
# expect: plots-three-problems.yaml:12:44: manoeuvres[0].plots[2]: no case of this manoeuvre has the id `turn-speed_kn=4-rudder_deg=35`; did you mean `turn-speed_kn=4-rudder_deg=30`?
vessel: ../../coefficients/flipper_topolino.yaml
defaults: {depth_m: 150, duration_s: 100}
manoeuvres:
  - name: turn
    kind: turning_circle
    sweep: {speed_kn: [4, 8], rudder_deg: [-30, 30]}
    plots: [{depth_m: 150}, {speed_kn: 7}, turn-speed_kn=4-rudder_deg=35]
    requirements:
      - {id: REQ-1, metric: advance_m, limit: "<= 4.5 L"}
