# yaml-language-server: $schema=../docs/campaign.schema.json
# Every test of Thune (KTH 2015) Ch. 6-7 and App. C with the thesis inputs, as docs/model.md Sec. 14
# defines them, on Flipper Topolino. `subsim run campaigns/thesis.yaml` is the README's main job.
name: thesis
description: Every thesis test (Ch. 6-7, App. C) with the thesis inputs on Flipper Topolino
vessel: ../coefficients/flipper_topolino.yaml
defaults: {depth_m: 200, duration_s: 200, sample_s: 0.5}
manoeuvres:
  - name: straight-line            # Sec 6.1
    kind: straight_line
    with: {speed_kn: 5}
    reference:
      file: ../reference/flipper_topolino/straight_line.csv
      channels: {x0_m: {band: 1.0}, y0_m: {band: 1.0}, z0_m: {band: 1.0}, phi_deg: {band: 0.25}, theta_deg: {band: 0.25}, psi_deg: {band: 0.25}, u_mps: {band: 0.01}, n_rpm: {band: 0.2}}
  - name: bowplane-step            # Sec 6.2
    kind: step_response
    with: {speed_kn: 5, plane: bow, steps: [[0, 10], [100, 5], [200, -5], [300, -10]], duration_s: 400}
    reference:
      file: ../reference/flipper_topolino/bowplane_step.csv
      channels: {x0_m: {band: 1.0}, y0_m: {band: 1.0}, z0_m: {band: 1.0}, phi_deg: {band: 0.25}, theta_deg: {band: 0.25}, psi_deg: {band: 0.25}, u_mps: {band: 0.01}, n_rpm: {band: 0.2}}
  - name: acceleration             # Sec 6.3
    kind: acceleration
    with: {speed_kn: 0, rpm: 100, max_rpm_rate: 25, max_torque_knm: 50}
    reference:
      file: ../reference/flipper_topolino/acceleration.legacy.txt
      channels: {x0_m: {band: 1.0}, y0_m: {band: 1.0}, z0_m: {band: 1.0}, phi_deg: {band: 0.25}, theta_deg: {band: 0.25}, psi_deg: {band: 0.25}, u_mps: {band: 0.01}, n_rpm: {band: 0.2}}
      metrics: {final_speed_kn: {tol: 0.01}, torque_limited_until_s: {tol: 1.0}}
  - name: turning-circle           # Sec 6.4
    kind: turning_circle
    with: {speed_kn: 5, rudder_deg: -20, duration_s: 300}
    requirements:
      - {id: THESIS-TC-TD, metric: tactical_diameter_m, limit: "<= 5 L", source: "IMO MSC.137(76) 5.3.1.2"}
      - {id: THESIS-TC-ADV, metric: advance_m, limit: "<= 4.5 L", source: "IMO MSC.137(76) 5.3.1.1"}
    reference:
      file: ../reference/flipper_topolino/turning_circle.legacy.txt
      channels: {x0_m: {band: 1.0}, y0_m: {band: 1.0}, z0_m: {band: 1.0}, phi_deg: {band: 0.25}, theta_deg: {band: 0.25}, psi_deg: {band: 0.25}, u_mps: {band: 0.01}, n_rpm: {band: 0.2}}
      metrics: {advance_m: {tol: 0.5}, transfer_m: {tol: 0.5}, tactical_diameter_m: {tol: 0.5}}
  - name: sternplane               # Sec 6.5
    kind: stern_plane_deflection
    with: {speed_kn: 5, stern_deg: 10}
    reference:
      file: ../reference/flipper_topolino/sternplane.legacy.txt
      channels: {x0_m: {band: 1.0}, y0_m: {band: 1.0}, z0_m: {band: 1.0}, phi_deg: {band: 0.25}, theta_deg: {band: 0.25}, psi_deg: {band: 0.25}, u_mps: {band: 0.01}, n_rpm: {band: 0.2}}
      metrics: {min_theta_deg: {tol: 0.1}}
  - name: meander                  # Sec 7.1
    kind: meander
    with: {speed_kn: 5, stern_deg: 5, bow_deg: -10, trim_deg: 5}
  - name: control-failure          # Sec 7.2
    kind: control_system_failure
    with: {speed_kn: 5, depth_m: 100, stern_deg: 35, bow_deg: -35, counter_after_s: 11, neutral_after_s: 40}
    requirements:
      - {id: THESIS-CSF-DEPTH, metric: max_depth_m, limit: "<= 110 m", source: "thesis Sec 7.2: deepest point 107 m after the jam at 100 m"}
  - name: hydroplane-failure       # Sec 7.3
    kind: hydroplane_failure
    with: {speed_kn: 5, depth_m: 100, jammed_plane: 3, jam_deg: 35, counter_after_s: 11, neutral_after_s: 40}
  - name: zigzag-horizontal        # Sec 7.4.1, 10/10
    kind: zigzag
    with: {speed_kn: 5, plane: horizontal, deflection_deg: 10, switch_deg: 10, duration_s: 400}
    requirements:
      - {id: THESIS-ZZ-OS1, metric: first_overshoot_deg, limit: "<= clamp(5 + 0.5*L/V, 10, 20) deg", source: "IMO MSC.137(76) 5.4.1"}
      - {id: THESIS-ZZ-OS2, metric: second_overshoot_deg, limit: "<= clamp(17.5 + 0.75*L/V, 25, 40) deg", source: "IMO MSC.137(76) 5.4.2"}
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
