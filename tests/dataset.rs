//! The vessel data-file loader against the shipped data set and the check values of docs/model.md,
//! and one bad file per kind of error (docs/vessel-format.md Sec. 5).
//!
//! Most bad files are the shipped file with one small edit, so that each test shows exactly the
//! problem it is about and every other value stays valid; the line of the edit is looked up in
//! the edited text rather than hard-coded.

use std::path::{Path, PathBuf};

use approx::assert_relative_eq;
use sha2::{Digest, Sha256};
use subsim::dataset::{DatasetError, Diagnostic, LoadedVessel, load_vessel, parse_vessel};

const FILE: &str = "bad.yaml";

fn shipped_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("coefficients/flipper_topolino.yaml")
}

fn shipped_text() -> String {
    std::fs::read_to_string(shipped_path()).expect("the shipped data set is readable")
}

fn shipped() -> LoadedVessel {
    load_vessel(&shipped_path()).expect("the shipped data set loads")
}

/// The shipped file with the one occurrence of `from` replaced by `to`.
fn edited(from: &str, to: &str) -> String {
    edited_all(&[(from, to)])
}

fn edited_all(edits: &[(&str, &str)]) -> String {
    let mut text = shipped_text();
    for (from, to) in edits {
        assert_eq!(
            text.matches(from).count(),
            1,
            "edit target {from:?} is not unique"
        );
        text = text.replacen(from, to, 1);
    }
    text
}

/// The 1-based line of `text` that is exactly `needle` or else the one line that contains it.
fn line_of(text: &str, needle: &str) -> usize {
    let lines = |pred: &dyn Fn(&str) -> bool| -> Vec<usize> {
        text.lines()
            .enumerate()
            .filter(|(_, l)| pred(l))
            .map(|(i, _)| i + 1)
            .collect()
    };
    let mut hits = lines(&|l| l == needle);
    if hits.is_empty() {
        hits = lines(&|l| l.contains(needle));
    }
    assert_eq!(hits.len(), 1, "{needle:?} is on lines {hits:?}");
    hits[0]
}

/// The diagnostics of a file that must be rejected.
fn errors(text: &str) -> Vec<Diagnostic> {
    match parse_vessel(text, FILE) {
        Ok(_) => panic!("the file was accepted"),
        Err(DatasetError::Invalid { file, diagnostics }) => {
            assert_eq!(file, FILE);
            assert!(!diagnostics.is_empty());
            diagnostics
        }
        Err(e) => panic!("unexpected error {e}"),
    }
}

/// The single diagnostic of a file with exactly one problem.
fn only_error(text: &str) -> Diagnostic {
    let mut list = errors(text);
    assert_eq!(list.len(), 1, "{list:#?}");
    list.remove(0)
}

/// Asserts file, line, path and a message fragment; also that the displayed text has them.
fn assert_diag(d: &Diagnostic, line: usize, path: &str, message: &str) {
    assert_eq!(d.file, FILE);
    assert_eq!((d.line, d.path.as_str()), (line, path), "{d}");
    assert!(d.message.contains(message), "{d}");
    let shown = d.to_string();
    assert!(
        shown.starts_with(&format!("{FILE}:{line}:{}: ", d.column)),
        "{shown}"
    );
    assert!(shown.contains(path) && shown.contains(message), "{shown}");
}

fn find<'d>(list: &'d [Diagnostic], path: &str) -> &'d Diagnostic {
    list.iter()
        .find(|d| d.path == path)
        .unwrap_or_else(|| panic!("no diagnostic for {path}: {list:#?}"))
}

// ---------------------------------------------------------------------------------------------
// The shipped data set and the check values of docs/model.md

#[test]
fn shipped_data_set_loads_cleanly_with_its_metadata() {
    let loaded = shipped();
    assert!(loaded.warnings.is_empty(), "{:#?}", loaded.warnings);
    assert!(loaded.defaulted.is_empty(), "{:?}", loaded.defaulted);
    assert_eq!(loaded.vessel.data.name, "Flipper Topolino");
    assert!(
        loaded
            .description
            .as_deref()
            .unwrap_or("")
            .starts_with("FOI 2009-2010")
    );
    assert_eq!(loaded.sources.len(), 2);
    assert_eq!(loaded.provenance["X_udot"], "thesis Table E.1");
    assert!(loaded.provenance["Cd"].starts_with("estimated:"));
    let bytes = std::fs::read(shipped_path()).unwrap();
    let hex: String = Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    assert_eq!(loaded.sha256, hex);
    // Same result from text in memory.
    let parsed = parse_vessel(&shipped_text(), "flipper_topolino.yaml").unwrap();
    assert_eq!(parsed.vessel.data, loaded.vessel.data);
    assert_eq!(parsed.sha256, loaded.sha256);
}

#[test]
fn nondimensionalisation_weight_and_inertias_match_model_1_5_and_1_6() {
    let v = shipped().vessel;
    assert_relative_eq!(v.p2, 1_970_050.0, max_relative = 1e-12);
    assert_relative_eq!(v.p3, 122_143_100.0, max_relative = 1e-12);
    assert_relative_eq!(v.p4, 7_572_872_200.0, max_relative = 1e-12);
    assert_relative_eq!(v.p5, 469_518_076_400.0, max_relative = 1e-12);
    assert_relative_eq!(v.w, 19_531_047.825, max_relative = 1e-12);
    assert_relative_eq!(v.b, 19_531_047.825, max_relative = 1e-12);
    let [ixx, iyy, izz] = v.i_diag;
    let [ixy, izx, iyz] = v.i_prod;
    assert_relative_eq!(ixx, 1.33463004e7, max_relative = 1e-8);
    assert_relative_eq!(iyy, 4.41262056e8, max_relative = 1e-8);
    assert_relative_eq!(izz, 4.35620173e8, max_relative = 1e-8);
    assert_relative_eq!(ixy, 8123.95136, max_relative = 1e-8);
    assert_relative_eq!(izx, 7.59094005e6, max_relative = 1e-8);
    assert_relative_eq!(iyz, 36930.1792, max_relative = 1e-8);
}

#[test]
fn inertia_matrix_matches_model_3_1() {
    #[rustfmt::skip]
    let expected: [[f64; 6]; 6] = [
        [2049718.75, 0.0, 0.0, 0.0, -730612.5, 0.0],
        [0.0, 4121108.16, 0.0, 4508945.63, 0.0, 12613375.9],
        [0.0, 0.0, 3620321.45, 0.0, 1542896.98, 0.0],
        [0.0, 4508945.63, 0.0, 26904573.9, -8123.95136, 20216268.0],
        [-730612.5, 0.0, 4215742.23, -8123.95136, 837469580.0, -36930.1792],
        [0.0, -485966.355, 0.0, 20216268.0, -36930.1792, 906405949.0],
    ];
    let a = shipped().vessel.a;
    for (i, row) in expected.iter().enumerate() {
        for (j, &e) in row.iter().enumerate() {
            let tol = if e == 0.0 { 1e-6 } else { 1e-8 * e.abs() };
            assert!(
                (a[(i, j)] - e).abs() <= tol,
                "A[{i}][{j}] = {} vs {e}",
                a[(i, j)]
            );
        }
    }
}

#[test]
fn self_propulsion_matches_model_8_2() {
    let v = shipped().vessel;
    let c_sp = subsim::physics::vessel::self_propulsion_constant(&v.data, v.p2);
    assert_relative_eq!(c_sp, 0.3172715509, max_relative = 1e-9);
    assert_relative_eq!(v.j_ss, 0.63559973224, max_relative = 1e-10);
    let five_knots = 5.0 * 1852.0 / 3600.0;
    assert_relative_eq!(five_knots, 2.5722222, max_relative = 1e-7);
    assert_relative_eq!(v.rpm_for_speed(five_knots), 49.8755731, max_relative = 1e-8);
    assert_relative_eq!(
        v.rpm_for_speed(20.0 * 1852.0 / 3600.0),
        199.502292,
        max_relative = 1e-8
    );
}

#[test]
fn stern_keys_are_scaled_by_sigma_and_bow_and_roll_keys_are_not() {
    let v = shipped().vessel;
    assert_eq!(v.sigma, 4.0);
    let h = &v.data.hydro;
    assert_eq!(v.stern.y_dr, 4.0 * 0.0034403);
    assert_eq!(v.stern.x_dsds, 4.0 * -0.0015181);
    assert_eq!(v.stern.m_ds, 4.0 * -0.0015498);
    assert_eq!(v.stern.n_dr_eta, 4.0 * -0.00015498);
    // The file values themselves stay per plane.
    assert_eq!(h.y_dr, 0.0034403);
    assert_eq!(h.k_dr1, 0.00023426);
    assert_eq!(h.x_dbdb, -0.0017798);
}

#[test]
fn units_degrees_become_radians_once_and_rpm_stay_rpm() {
    let d = shipped().vessel.data;
    assert_relative_eq!(
        d.control_surfaces.delta_max,
        35f64.to_radians(),
        max_relative = 1e-15
    );
    assert_relative_eq!(
        d.control_surfaces.delta_rate_max,
        7f64.to_radians(),
        max_relative = 1e-15
    );
    assert_eq!(d.propeller.n_max_rpm, 250.0);
    assert_eq!(d.propeller.ndot_max_rpm_s, 25.0);
    assert_eq!(d.vortex.n_points, 20);
    assert_eq!(d.hull_sections.len(), 41);
    let v = shipped().vessel;
    assert_relative_eq!(v.section_x[0], -33.978, max_relative = 1e-12);
    assert_relative_eq!(v.section_x[40], 28.022, max_relative = 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Rules 1-2: structure and types

#[test]
fn yaml_syntax_error_has_line_and_column() {
    let text = "vessel:\n  name: Tiny\nenvironment:\n  rho: 1025.0\n   g: 9.81\n";
    let d = only_error(text);
    assert_eq!(d.path, "");
    assert!(d.message.starts_with("YAML syntax error"), "{d}");
    assert_eq!(d.line, 5, "{d}");
    assert!(d.column > 0);
}

#[test]
fn unknown_key_suggests_the_nearest_valid_name() {
    let text = edited("  X_qabsq: 0.0\n", "  X_qabq: 0.0\n");
    let d = only_error(&text);
    let line = line_of(&text, "X_qabq");
    assert_eq!(
        d.to_string(),
        format!("{FILE}:{line}:3: hydrodynamics.X_qabq: unknown key, did you mean `X_qabsq`?")
    );
}

#[test]
fn misspelt_required_key_is_both_unknown_and_missing() {
    let text = edited("  Cd: 0.7", "  cd: 0.7");
    let list = errors(&text);
    assert_eq!(list.len(), 2, "{list:#?}");
    // The missing key is placed at the mapping that should hold it.
    assert_diag(
        find(&list, "cross_flow.Cd"),
        line_of(&text, "cross_flow:"),
        "cross_flow.Cd",
        "required key is missing",
    );
    assert_diag(
        find(&list, "cross_flow.cd"),
        line_of(&text, "  cd: 0.7"),
        "cross_flow.cd",
        "did you mean `Cd`?",
    );
}

#[test]
fn unknown_section_is_reported_with_a_suggestion() {
    let text = edited("cross_flow:\n", "crossflow:\n");
    let list = errors(&text);
    assert_diag(
        find(&list, "crossflow"),
        line_of(&text, "crossflow:"),
        "crossflow",
        "did you mean `cross_flow`?",
    );
    assert!(
        find(&list, "cross_flow")
            .message
            .contains("required section is missing")
    );
}

#[test]
fn missing_required_key_is_placed_at_its_section() {
    let text = edited("  g: 9.81\n", "");
    let d = only_error(&text);
    assert_diag(
        &d,
        line_of(&text, "environment:"),
        "environment.g",
        "required key is missing",
    );
}

#[test]
fn missing_required_section_is_reported() {
    let text = edited("cross_flow:\n  Cd: 0.7\n", "");
    let d = only_error(&text);
    assert_diag(
        &d,
        line_of(&text, "vessel:"),
        "cross_flow",
        "required section is missing",
    );
}

#[test]
fn unknown_key_in_a_hull_section() {
    let text = edited(
        "- x_from_aft: 0.0\n  breadth: 0.73\n",
        "- x_from_aft: 0.0\n  bredth: 0.73\n",
    );
    let list = errors(&text);
    assert_eq!(list.len(), 2, "{list:#?}");
    let line = line_of(&text, "bredth");
    assert_diag(
        find(&list, "hull_sections[0].bredth"),
        line,
        "hull_sections[0].bredth",
        "did you mean `breadth`?",
    );
    assert_diag(
        find(&list, "hull_sections[0].breadth"),
        line - 1,
        "hull_sections[0].breadth",
        "missing",
    );
}

#[test]
fn duplicate_key_is_reported_with_the_first_occurrence() {
    let text = edited("  g: 9.81\n", "  g: 9.81\n  rho: 1000.0\n");
    let d = only_error(&text);
    let first = line_of(&text, "  rho: 1025.0");
    assert_diag(
        &d,
        line_of(&text, "rho: 1000.0"),
        "environment.rho",
        &format!("duplicate key (first given at line {first})"),
    );
}

#[test]
fn quoted_number_is_a_string_not_a_number() {
    let text = edited("  rho: 1025.0", "  rho: '1025.0'");
    let d = only_error(&text);
    assert_diag(
        &d,
        line_of(&text, "rho: '1025.0'"),
        "environment.rho",
        "expected a number, found the string \"1025.0\"",
    );
    assert_eq!(d.column, 8);
}

#[test]
fn nan_and_infinity_are_rejected() {
    let text = edited_all(&[
        ("  length: 62.0", "  length: .nan"),
        ("  Q_max: 180000.0", "  Q_max: .inf"),
    ]);
    let list = errors(&text);
    assert_eq!(list.len(), 2, "{list:#?}");
    assert_diag(
        &list[0],
        line_of(&text, "length: .nan"),
        "geometry.length",
        "expected a finite number, found the number `.nan`",
    );
    assert_diag(
        &list[1],
        line_of(&text, "Q_max: .inf"),
        "propeller.Q_max",
        "expected a finite number, found the number `.inf`",
    );
}

#[test]
fn n_points_must_be_an_integer() {
    let text = edited("  n_points: 20\n", "  n_points: 20.5\n");
    let d = only_error(&text);
    assert_diag(
        &d,
        line_of(&text, "n_points: 20.5"),
        "vortex.n_points",
        "expected an integer",
    );
    let text = edited(
        "  n_points: 20\n",
        "  n_points: 100000000000000000000000000000\n",
    );
    let d = only_error(&text);
    assert_diag(
        &d,
        line_of(&text, "n_points: 1000"),
        "vortex.n_points",
        "is too large",
    );
}

#[test]
fn kt_must_have_exactly_five_numbers() {
    let text = edited("  kt:\n  - 0.33\n", "  kt:\n");
    let d = only_error(&text);
    assert_diag(
        &d,
        line_of(&text, "  kt:"),
        "propeller.kt",
        "exactly 5 numbers",
    );
    assert!(d.message.contains("found 4 items"), "{d}");
    let text = edited("  - -0.241265\n", "  - slope\n");
    let d = only_error(&text);
    assert_diag(
        &d,
        line_of(&text, "slope"),
        "propeller.kt[1]",
        "expected a number",
    );
}

#[test]
fn stern_configuration_must_be_cross_or_cruciform() {
    let text = edited("stern_configuration: cross", "stern_configuration: crosss");
    let d = only_error(&text);
    assert_diag(
        &d,
        line_of(&text, "crosss"),
        "control_surfaces.stern_configuration",
        "expected `cross` or `cruciform`",
    );
    assert!(d.message.ends_with("did you mean `cross`?"), "{d}");
}

#[test]
fn booleans_are_only_true_and_false() {
    let text = edited(
        "stern_coefficients_per_plane: true",
        "stern_coefficients_per_plane: yes",
    );
    let d = only_error(&text);
    assert_diag(
        &d,
        line_of(&text, "per_plane: yes"),
        "control_surfaces.stern_coefficients_per_plane",
        "expected `true` or `false`",
    );
}

#[test]
fn strings_are_required_where_text_belongs() {
    let text = edited("  name: Flipper Topolino", "  name: [Flipper]");
    let d = only_error(&text);
    assert_diag(
        &d,
        line_of(&text, "name: [Flipper]"),
        "vessel.name",
        "expected a string, found a list",
    );
    let text = edited("  X_udot: thesis Table E.1", "  X_udot: ''");
    let d = only_error(&text);
    assert_diag(
        &d,
        line_of(&text, "X_udot: ''"),
        "provenance.X_udot",
        "expected a non-empty string",
    );
}

#[test]
fn a_document_that_is_not_a_mapping_is_rejected() {
    let d = only_error("- vessel\n");
    assert_eq!((d.line, d.column, d.path.as_str()), (1, 1, ""));
    assert!(
        d.message
            .contains("expected a mapping with the sections vessel, environment"),
        "{d}"
    );
    assert!(only_error("").message.contains("found nothing"));
}

// ---------------------------------------------------------------------------------------------
// Rules 3-7: values

#[test]
fn positive_quantities_and_ranges() {
    let text = edited_all(&[
        ("  Tn: 2.0", "  Tn: 0"),
        ("  delta_max_deg: 35.0", "  delta_max_deg: 95.0"),
        ("  kxy: 0.0010303", "  kxy: -0.0010303"),
        ("  n_points: 20\n", "  n_points: 1\n"),
    ]);
    let list = errors(&text);
    assert_eq!(list.len(), 4, "{list:#?}");
    assert_diag(
        find(&list, "propeller.Tn"),
        line_of(&text, "  Tn: 0"),
        "propeller.Tn",
        "must be > 0, found 0",
    );
    assert_diag(
        find(&list, "control_surfaces.delta_max_deg"),
        line_of(&text, "delta_max_deg: 95"),
        "control_surfaces.delta_max_deg",
        "in (0, 90] degrees, found 95",
    );
    assert_diag(
        find(&list, "mass.kxy"),
        line_of(&text, "kxy: -0.0010303"),
        "mass.kxy",
        "must be >= 0",
    );
    assert_diag(
        find(&list, "vortex.n_points"),
        line_of(&text, "n_points: 1"),
        "vortex.n_points",
        "must be >= 2, found 1",
    );
}

#[test]
fn body_origin_must_lie_inside_the_hull() {
    let text = edited("  xap: -33.978", "  xap: 5.0");
    let list = errors(&text);
    assert_eq!(list.len(), 2, "{list:#?}");
    assert_diag(
        &list[0],
        line_of(&text, "xap: 5.0"),
        "geometry.xap",
        "between -length and 0",
    );
    // xfp is an informational copy of xap + length, and now disagrees.
    assert_diag(
        &list[1],
        line_of(&text, "xfp: 28.022"),
        "geometry.xfp",
        "equal to xap + length (67)",
    );
}

#[test]
fn vortex_start_must_lie_on_the_hull() {
    let text = edited("  x1: 10.825", "  x1: 40.0");
    let d = only_error(&text);
    assert_diag(
        &d,
        line_of(&text, "x1: 40.0"),
        "vortex.x1",
        "xap < x1 <= xap + length",
    );
}

#[test]
fn hull_sections_must_be_strictly_increasing_and_not_negative() {
    let text = edited_all(&[
        ("- x_from_aft: 3.1\n", "- x_from_aft: 1.0\n"),
        ("  breadth: 0.73\n", "  breadth: -0.73\n"),
    ]);
    let list = errors(&text);
    assert_eq!(list.len(), 2, "{list:#?}");
    assert_diag(
        find(&list, "hull_sections[0].breadth"),
        line_of(&text, "breadth: -0.73"),
        "hull_sections[0].breadth",
        "must be >= 0",
    );
    assert_diag(
        find(&list, "hull_sections[2].x_from_aft"),
        line_of(&text, "x_from_aft: 1.0"),
        "hull_sections[2].x_from_aft",
        "greater than hull_sections[1].x_from_aft (1.55;",
    );
}

#[test]
fn at_least_two_hull_sections() {
    let text = shipped_text();
    let start = text.find("hull_sections:\n").unwrap();
    let end = text.find("cross_flow:\n").unwrap();
    let one = "hull_sections:\n- x_from_aft: 0.0\n  breadth: 7.3\n  height: 7.3\n";
    let text = format!("{}{one}{}", &text[..start], &text[end..]);
    let d = only_error(&text);
    assert_diag(
        &d,
        line_of(&text, "hull_sections:"),
        "hull_sections",
        "at least 2 sections are required, found 1",
    );
}

#[test]
fn inertia_tensor_must_be_positive_definite() {
    let text = edited("  kzx: 0.031494", "  kzx: 0.3");
    let list = errors(&text);
    assert_diag(
        find(&list, "mass"),
        line_of(&text, "mass:"),
        "mass",
        "is not positive definite",
    );
    // The same products make the symmetric part of A indefinite.
    assert!(
        find(&list, "hydrodynamics")
            .message
            .contains("positive definite symmetric part")
    );
}

#[test]
fn inertia_matrix_needs_a_positive_diagonal() {
    let text = edited("  Y_vdot: -0.01744", "  Y_vdot: 0.1");
    let list = errors(&text);
    assert_diag(
        find(&list, "hydrodynamics.Y_vdot"),
        line_of(&text, "Y_vdot: 0.1"),
        "hydrodynamics.Y_vdot",
        "A[1][1] = m - P3 Y_vdot",
    );
    assert!(
        find(&list, "hydrodynamics")
            .message
            .contains("positive definite symmetric part")
    );
}

#[test]
fn resistance_and_self_propulsion_bracket() {
    let text = edited("  X_uu: -0.0011095", "  X_uu: 0.0011095");
    let list = errors(&text);
    assert_diag(
        find(&list, "hydrodynamics.X_uu"),
        line_of(&text, "X_uu: 0.0011095"),
        "hydrodynamics.X_uu",
        "must be < 0",
    );
    let text = edited("  kt:\n  - 0.33\n", "  kt:\n  - -0.1\n");
    let d = only_error(&text);
    assert_diag(
        &d,
        line_of(&text, "  kt:"),
        "propeller.kt",
        "no self-propulsion point",
    );
}

#[test]
fn empty_hydrodynamics_fails_the_resistance_rule() {
    let text = shipped_text();
    let start = text.find("hydrodynamics:\n").unwrap();
    let end = text.find("hull_sections:\n").unwrap();
    let text = format!("{}hydrodynamics: {{}}\n{}", &text[..start], &text[end..]);
    // Every coefficient defaults to 0, so X_uu = 0 is no resistance (rule 6), reported at the
    // section since the key is absent. With this mass data A stays positive definite.
    let d = only_error(&text);
    assert_diag(
        &d,
        line_of(&text, "hydrodynamics: {}"),
        "hydrodynamics.X_uu",
        "must be < 0",
    );
}

#[test]
fn copies_must_agree() {
    let text = edited_all(&[
        ("  dbp: 5.0\n  z1: -1.0", "  dbp: 5.0\n  z1: -2.0"),
        ("stern_multiplier: 4", "stern_multiplier: 2.8284271"),
        (
            "bow_plane_vertical_lever_dbp: 5.0",
            "bow_plane_vertical_lever_dbp: 4.0",
        ),
        ("  hull_diameter: 7.3", "  hull_diameter: 7.0"),
        ("  Ki: 0.0", "  Ki: 0.1"),
        (
            "stern_coefficients_per_plane: true",
            "stern_coefficients_per_plane: false",
        ),
    ]);
    let list = errors(&text);
    assert_eq!(list.len(), 6, "{list:#?}");
    assert_diag(
        &list[0],
        line_of(&text, "hull_diameter: 7.0"),
        "geometry.hull_diameter",
        "equal to the largest hull_sections breadth (7.3)",
    );
    assert_diag(
        &list[1],
        line_of(&text, "z1: -2.0"),
        "geometry.z1",
        "equal to vortex.z1 (-1)",
    );
    assert_diag(
        &list[2],
        line_of(&text, "Ki: 0.1"),
        "vortex.Ki",
        "equal to hydrodynamics.K_i (0)",
    );
    assert_diag(
        &list[3],
        line_of(&text, "per_plane: false"),
        "control_surfaces.stern_coefficients_per_plane",
        "must be `true`",
    );
    assert_diag(
        &list[4],
        line_of(&text, "stern_multiplier:"),
        "control_surfaces.stern_multiplier",
        "equal to sigma of stern_configuration `cross` (4), found 2.8284271",
    );
    assert_diag(
        &list[5],
        line_of(&text, "bow_plane_vertical_lever_dbp"),
        "control_surfaces.bow_plane_vertical_lever_dbp",
        "equal to geometry.dbp (5)",
    );
}

// ---------------------------------------------------------------------------------------------
// All problems together; defaults; warnings

#[test]
fn every_problem_of_a_file_is_reported_in_file_order() {
    let text = edited_all(&[
        ("  rho: 1025.0", "  rho: '1025.0'"),
        ("  X_qabsq: 0.0\n", "  X_qabq: 0.0\n"),
        ("  breadth: 0.73\n", "  breadth: -0.73\n"),
        ("  n_points: 20\n", "  n_points: twenty\n"),
        ("  Tn: 2.0", "  Tn: -2.0"),
        ("stern_configuration: cross", "stern_configuration: plus"),
    ]);
    let e = parse_vessel(&text, FILE).unwrap_err();
    let DatasetError::Invalid { diagnostics, .. } = &e else {
        panic!("{e}");
    };
    let paths: Vec<&str> = diagnostics.iter().map(|d| d.path.as_str()).collect();
    assert_eq!(
        paths,
        [
            "environment.rho",
            "hydrodynamics.X_qabq",
            "hull_sections[0].breadth",
            "vortex.n_points",
            "propeller.Tn",
            "control_surfaces.stern_configuration",
        ]
    );
    // One line per diagnostic after the summary line.
    let shown = e.to_string();
    let lines: Vec<&str> = shown.lines().collect();
    assert_eq!(
        lines[0],
        format!("{FILE}: invalid vessel data set (6 problems)")
    );
    for (line, d) in lines[1..].iter().zip(diagnostics) {
        assert_eq!(*line, d.to_string());
    }
    assert_eq!(lines.len(), 7);
}

#[test]
fn a_small_broken_file_reports_all_its_problems() {
    let text = "vessel:\n  name: Tiny\nenvironment:\n  rho: \"1025\"\n  g: 9.81\ngeometry:\n  length: -5\n";
    let list = errors(text);
    for path in [
        "mass",
        "hydrodynamics",
        "hull_sections",
        "cross_flow",
        "vortex",
        "propeller",
        "control_surfaces",
    ] {
        assert!(
            find(&list, path)
                .message
                .contains("required section is missing")
        );
    }
    assert!(
        find(&list, "environment.rho")
            .message
            .contains("expected a number")
    );
    assert_eq!(find(&list, "geometry.xap").line, 6);
    assert!(
        find(&list, "geometry.length")
            .message
            .contains("must be > 0")
    );
    assert_eq!(list.len(), 11, "{list:#?}");
}

#[test]
fn absent_optional_values_are_defaulted_and_listed() {
    let text = edited_all(&[
        ("  X_qabsq: 0.0\n", ""),
        ("  Y_wr: 0.0\n", ""),
        ("  kxy: 0.0010303\n", ""),
        ("  C: 1.0\n", ""),
    ]);
    let loaded = parse_vessel(&text, FILE).expect("optional values may be absent");
    assert_eq!(loaded.defaulted, ["X_qabsq", "Y_wr"]);
    assert_eq!(loaded.vessel.data.hydro.x_qabsq, 0.0);
    assert_eq!(loaded.vessel.data.k_prod[0], 0.0);
    assert_eq!(loaded.vessel.data.propeller.c, 1.0);
    assert!(loaded.warnings.is_empty());
}

#[test]
fn warnings_do_not_stop_loading() {
    let text = edited_all(&[
        ("  X_rrxi: 0.0", "  X_rrxi: 0.5"),
        ("  weight: 19531048.1", "  weight: 19531148.1"),
        ("  buoyancy: 19531048.1", "  buoyancy: 19531148.1"),
    ]);
    let loaded = parse_vessel(&text, FILE).expect("warnings only");
    assert_eq!(loaded.warnings.len(), 2, "{:#?}", loaded.warnings);
    let weight = &loaded.warnings[0];
    assert_eq!(
        (weight.line, weight.path.as_str()),
        (line_of(&text, "weight: 19531148.1"), "mass.weight")
    );
    assert!(
        weight.message.contains("the model uses W = mass * g"),
        "{weight}"
    );
    let unused = &loaded.warnings[1];
    assert_eq!(
        (unused.line, unused.path.as_str()),
        (line_of(&text, "X_rrxi: 0.5"), "hydrodynamics.X_rrxi")
    );
    assert!(
        unused.message.contains("does not use this term"),
        "{unused}"
    );
    // W - B is still 0: the model uses W = m g and only the difference from the file.
    let v = loaded.vessel;
    assert_relative_eq!(v.w, 19_531_047.825, max_relative = 1e-12);
    assert_eq!(v.w, v.b);
}

#[test]
fn load_vessel_names_the_path_and_rejects_non_utf8() {
    let dir = std::env::temp_dir().join(format!("subsim-dataset-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("latin1.yaml");
    std::fs::write(&path, b"vessel:\n  name: Gr\xf6nland\n").unwrap();
    let e = load_vessel(&path).unwrap_err();
    let DatasetError::Invalid { file, diagnostics } = &e else {
        panic!("{e}");
    };
    assert_eq!(file, &path.display().to_string());
    assert_eq!((diagnostics[0].line, diagnostics[0].column), (2, 11));
    assert!(diagnostics[0].message.contains("not UTF-8"));
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------------------------
// The `ballast` section (docs/vessel-format.md Sec. 3.12)

/// The block of the shipped file that describes tank group `name`.
fn tank_block(name: &str) -> String {
    let text = shipped_text();
    let start = text
        .find(&format!("  - name: {name}\n"))
        .expect("the tank group");
    let len = text[start..].find("}\n").unwrap() + 2;
    text[start..start + len].to_string()
}

#[test]
fn shipped_ballast_section_is_read_with_its_provenance() {
    let loaded = shipped();
    let b = loaded.vessel.data.ballast.as_ref().expect("ballast");
    assert_eq!(b.sea_temperature, 288.15);
    let tanks: Vec<(&str, f64, [f64; 3])> = b
        .tanks
        .iter()
        .map(|t| (t.name.as_str(), t.volume, t.at))
        .collect();
    assert_eq!(
        tanks,
        [
            ("fwd", 110.0, [24.0, 0.0, 0.5]),
            ("aft", 110.0, [-25.0, 0.0, 0.5])
        ]
    );
    let air = &b.tanks[1].air;
    assert_eq!(
        (
            air.bottle_volume,
            air.pressure,
            air.temperature,
            air.valve_area,
            air.valve_cd
        ),
        (2.0, 25e6, 288.15, 0.0008, 0.8)
    );
    let rooms: Vec<(&str, f64, [f64; 3], f64)> = b
        .compartments
        .iter()
        .map(|c| (c.name.as_str(), c.volume, c.at, c.hole_cd))
        .collect();
    assert_eq!(
        rooms,
        [
            ("engine_room", 250.0, [-18.0, 0.0, 1.5], 0.6),
            ("torpedo_room", 150.0, [20.0, 0.0, 1.5], 0.6)
        ]
    );
    assert!(loaded.provenance["ballast"].starts_with("design assumption"));
    assert_eq!(loaded.vessel.contributions.len(), 1);
    assert_eq!(loaded.vessel.contributions[0].states().len(), 6);
}

#[test]
fn ballast_defaults_sea_temperature_and_the_lateral_position() {
    let text = edited_all(&[
        ("  sea_temperature_K: 288.15\n", ""),
        ("    x_m: 24.0\n    y_m: 0.0\n", "    x_m: 24.0\n"),
    ]);
    let b = parse_vessel(&text, FILE)
        .unwrap()
        .vessel
        .data
        .ballast
        .unwrap();
    assert_eq!(b.sea_temperature, 288.15);
    assert_eq!(b.tanks[0].at, [24.0, 0.0, 0.5]);
}

#[test]
fn ballast_unknown_and_missing_keys_are_located() {
    let text = edited(
        "    volume_m3: 110.0\n    x_m: 24.0",
        "    volum_m3: 110.0\n    x_m: 24.0",
    );
    let list = errors(&text);
    assert_eq!(list.len(), 2, "{list:#?}");
    let line = line_of(&text, "    volum_m3: 110.0");
    assert_diag(
        find(&list, "ballast.main_ballast_tanks[0].volum_m3"),
        line,
        "ballast.main_ballast_tanks[0].volum_m3",
        "unknown key, did you mean `volume_m3`?",
    );
    assert_diag(
        find(&list, "ballast.main_ballast_tanks[0].volume_m3"),
        line_of(&text, "  - name: fwd"),
        "ballast.main_ballast_tanks[0].volume_m3",
        "required key is missing",
    );
    let block = tank_block("aft");
    let text = edited(
        &block,
        &block.replace("valve_cd: 0.8", "valve_cd: 0.8, valve_diameter_m: 0.03"),
    );
    assert_diag(
        &only_error(&text),
        line_of(&text, "valve_diameter_m"),
        "ballast.main_ballast_tanks[1].air.valve_diameter_m",
        "unknown key",
    );
    let text = edited("  main_ballast_tanks:\n", "  main_ballast_tank:\n");
    let list = errors(&text);
    assert_diag(
        find(&list, "ballast.main_ballast_tank"),
        line_of(&text, "  main_ballast_tank:"),
        "ballast.main_ballast_tank",
        "did you mean `main_ballast_tanks`?",
    );
    assert_diag(
        find(&list, "ballast.main_ballast_tanks"),
        line_of(&text, "ballast:"),
        "ballast.main_ballast_tanks",
        "required key is missing",
    );
}

#[test]
fn ballast_values_out_of_range_are_located() {
    let text = edited(
        "name: engine_room, volume_m3: 250.0",
        "name: engine_room, volume_m3: -250.0",
    );
    assert_diag(
        &only_error(&text),
        line_of(&text, "engine_room"),
        "ballast.compartments[0].volume_m3",
        "must be > 0, found -250",
    );
    let block = tank_block("fwd");
    let text = edited(
        &block,
        &block
            .replace("valve_cd: 0.8", "valve_cd: 1.2")
            .replace("pressure_Pa: 25000000.0", "pressure_Pa: 0"),
    );
    let list = errors(&text);
    assert_eq!(list.len(), 2, "{list:#?}");
    let line = line_of(&text, "valve_cd: 1.2");
    assert_diag(
        find(&list, "ballast.main_ballast_tanks[0].air.valve_cd"),
        line,
        "ballast.main_ballast_tanks[0].air.valve_cd",
        "must be in (0, 1], found 1.2",
    );
    assert_diag(
        find(&list, "ballast.main_ballast_tanks[0].air.pressure_Pa"),
        line,
        "ballast.main_ballast_tanks[0].air.pressure_Pa",
        "must be > 0, found 0",
    );
    let text = edited(
        "hole_cd: 0.6}\n  - {name: torpedo_room",
        "hole_cd: 0}\n  - {name: torpedo_room",
    );
    assert_diag(
        &only_error(&text),
        line_of(&text, "engine_room"),
        "ballast.compartments[0].hole_cd",
        "must be in (0, 1], found 0",
    );
    let text = edited("  sea_temperature_K: 288.15", "  sea_temperature_K: -1");
    assert_diag(
        &only_error(&text),
        line_of(&text, "sea_temperature_K"),
        "ballast.sea_temperature_K",
        "must be > 0",
    );
}

#[test]
fn ballast_points_must_lie_inside_the_hull() {
    let text = edited(
        "torpedo_room, volume_m3: 150.0, x_m: 20.0",
        "torpedo_room, volume_m3: 150.0, x_m: 40.0",
    );
    assert_diag(
        &only_error(&text),
        line_of(&text, "torpedo_room"),
        "ballast.compartments[1].x_m",
        "inside the hull, xap <= x <= xap + length (-33.978 <= x <= 28.022), found 40",
    );
    let text = edited("    x_m: -25.0", "    x_m: -34.0");
    assert_diag(
        &only_error(&text),
        line_of(&text, "x_m: -34.0"),
        "ballast.main_ballast_tanks[1].x_m",
        "inside the hull",
    );
}

#[test]
fn ballast_names_are_unique_across_tanks_and_compartments() {
    let text = edited("{name: torpedo_room,", "{name: fwd,");
    let d = only_error(&text);
    assert_diag(
        &d,
        line_of(&text, "{name: fwd,"),
        "ballast.compartments[1].name",
        "must be unique across tanks and compartments, found `fwd` again",
    );
    assert!(
        d.message
            .contains(&format!("line {}", line_of(&text, "  - name: fwd"))),
        "{d}"
    );
    let text = edited("{name: engine_room,", "{name: engine room,");
    assert_diag(
        &only_error(&text),
        line_of(&text, "{name: engine room,"),
        "ballast.compartments[0].name",
        "letters, digits and `_`",
    );
}

#[test]
fn ballast_types_are_checked() {
    let text = edited(
        "pressure_Pa: 25000000.0, temperature_K: 288.15, valve_area_m2: 0.0008, valve_cd: 0.8}\n  - name: aft",
        "pressure_Pa: '250 bar', temperature_K: 288.15, valve_area_m2: 0.0008, valve_cd: 0.8}\n  - name: aft",
    );
    assert_diag(
        &only_error(&text),
        line_of(&text, "pressure_Pa: '250 bar'"),
        "ballast.main_ballast_tanks[0].air.pressure_Pa",
        "expected a number",
    );
    let shipped = shipped_text();
    let start = shipped.find("  compartments:\n").unwrap();
    let end = shipped.find("\nprovenance:\n").unwrap() + 1;
    let text = edited(&shipped[start..end], "  compartments: engine_room\n");
    let list = errors(&text);
    assert_diag(
        find(&list, "ballast.compartments"),
        line_of(&text, "compartments: engine_room"),
        "ballast.compartments",
        "expected a list",
    );
}
