# yaml-language-server: $schema=../docs/campaign.schema.json
# 1,000 turning circles (25 speeds x 40 rudder angles, 200 s each) for the campaign-scale
# benchmark of the README (`subsim run campaigns/sweep1000.yaml --jobs 2`).
name: sweep1000
vessel: ../coefficients/flipper_topolino.yaml
defaults: {depth_m: 200, duration_s: 200, start_trim: neutral, surface_limit_m: 10}
manoeuvres:
  - name: turn
    kind: turning_circle
    sweep:
      speed_kn: [3, 3.5, 4, 4.5, 5, 5.5, 6, 6.5, 7, 7.5, 8, 8.5, 9, 9.5, 10, 10.5, 11, 11.5, 12, 12.5, 13, 13.5, 14, 14.5, 15]
      rudder_deg: [-35, -33.25, -31.5, -29.75, -28, -26.25, -24.5, -22.75, -21, -19.25, -17.5, -15.75, -14, -12.25, -10.5, -8.75, -7, -5.25, -3.5, -1.75, 1.75, 3.5, 5.25, 7, 8.75, 10.5, 12.25, 14, 15.75, 17.5, 19.25, 21, 22.75, 24.5, 26.25, 28, 29.75, 31.5, 33.25, 35]
    requirements:
      - {id: REQ-SWEEP-TD, metric: tactical_diameter_m, limit: "<= 5 L", source: "IMO MSC.137(76) 5.3.1.2"}
