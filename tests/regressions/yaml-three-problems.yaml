# args: --list
# exit: 2
# expect: yaml-three-problems.yaml:9:26: defaults.sampel_s: unknown key `sampel_s`
# expect: yaml-three-problems.yaml:15:17: manoeuvres[0].with.speed_kn: expected a number, found the string "five"
# expect: yaml-three-problems.yaml:19:9: manoeuvres[0].requirements[0].bogus: unknown key `bogus`
# Three problems of shape: serde stops at the first; every one is reported, each at its own
# key or value, with its YAML path.
vessel: ../../coefficients/flipper_topolino.yaml
defaults: {depth_m: 200, sampel_s: 0.5}
manoeuvres:
  - name: tc
    kind: turning_circle
    with:
      rudder_deg: 20
      speed_kn: five
    requirements:
      - id: R1
        metric: tactical_diameter_m
        bogus: 3
        limit: "<= 5 L"
