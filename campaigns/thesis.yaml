# yaml-language-server: $schema=../docs/campaign.schema.json
# Every test of Thune (KTH 2015) Ch. 6-7 and App. C with the thesis inputs, as MODEL.md Sec. 14
# defines them, on Flipper Topolino. `subsim run campaigns/thesis.yaml` is the README's main job.
name: thesis
description: Every thesis test (Ch. 6-7, App. C) with the thesis inputs on Flipper Topolino
vessel: ../coefficients/flipper_topolino.yaml
defaults: {depth_m: 200, duration_s: 200, sample_s: 0.5}
manoeuvres:
  - name: straight-line            # Sec 6.1
    kind: straight_line
    with: {speed_kn: 5}
  - name: bowplane-step            # Sec 6.2
    kind: step_response
    with: {speed_kn: 5, plane: bow, steps: [[0, 10], [100, 5], [200, -5], [300, -10]], duration_s: 400}
  - name: acceleration             # Sec 6.3
    kind: acceleration
    with: {speed_kn: 0, rpm: 100, max_rpm_rate: 25, max_torque_knm: 50}
  - name: turning-circle           # Sec 6.4
    kind: turning_circle
    with: {speed_kn: 5, rudder_deg: -20, duration_s: 300}
  - name: sternplane               # Sec 6.5
    kind: stern_plane_deflection
    with: {speed_kn: 5, stern_deg: 10}
  - name: meander                  # Sec 7.1
    kind: meander
    with: {speed_kn: 5, stern_deg: 5, bow_deg: -10, trim_deg: 5}
  - name: control-failure          # Sec 7.2
    kind: control_system_failure
    with: {speed_kn: 5, depth_m: 100, stern_deg: 35, bow_deg: -35, counter_after_s: 11, neutral_after_s: 40}
  - name: hydroplane-failure       # Sec 7.3
    kind: hydroplane_failure
    with: {speed_kn: 5, depth_m: 100, jammed_plane: 3, jam_deg: 35, counter_after_s: 11, neutral_after_s: 40}
  - name: zigzag-horizontal        # Sec 7.4.1, 10/10
    kind: zigzag
    with: {speed_kn: 5, plane: horizontal, deflection_deg: 10, switch_deg: 10, duration_s: 400}
  - name: zigzag-vertical          # Sec 7.4.2, 5/5 on pitch
    kind: zigzag
    with: {speed_kn: 5, plane: vertical, deflection_deg: 5, switch_deg: 5}
  - name: step-horizontal          # Sec 7.5.1
    kind: step_response
    with: {speed_kn: 5, plane: rudder, steps: [[0, 10], [100, 5], [200, -5], [300, -10]], duration_s: 400}
  - name: step-vertical            # Sec 7.5.2
    kind: step_response
    with: {speed_kn: 5, plane: stern, steps: [[0, 10], [100, 5], [200, -5], [300, -10]], duration_s: 400}
  - name: appendix-c-20kn          # App. C
    kind: turning_circle
    with: {speed_kn: 20, rudder_deg: 10, duration_s: 101}
