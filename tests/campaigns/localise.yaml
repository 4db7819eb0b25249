# A turning circle compared with the legacy program's trace, which has the horizontal position
# (so the report overlays both tracks), with a discrepancy localisation over the two rudder
# coefficients and the model switches; and the same turn against a heading band so tight
# (0.001 deg) that it fails, so that the cover's reference line counts a failure and names it
# as the worst share of a tolerance. For tests/report_comparison.rs. Localisation makes about
# 28 runs per coefficient; the whole campaign runs in well under a second.
name: localise
description: Turning circle against the legacy trace, with a localisation of the rudder terms
vessel: ../../coefficients/flipper_topolino.yaml
defaults: {depth_m: 200, duration_s: 300, sample_s: 0.5}
manoeuvres:
  - name: turning-circle
    kind: turning_circle
    with: {speed_kn: 5, rudder_deg: -20}
    reference:
      file: ../../reference/flipper_topolino/turning_circle.legacy.txt
      channels: {x0_m: {band: 1.0}, y0_m: {band: 1.0}, psi_deg: {band: 0.25}, u_mps: {band: 0.01}}
      metrics: {advance_m: {tol: 0.5}, transfer_m: {tol: 0.5}, tactical_diameter_m: {tol: 0.5}}
      localise: {coefficients: [Y_dr, N_dr], switches: true}
  - name: turning-circle-tight
    kind: turning_circle
    with: {speed_kn: 5, rudder_deg: -20}
    reference:
      file: ../../reference/flipper_topolino/turning_circle.legacy.txt
      channels: {psi_deg: {band: 0.001}}
