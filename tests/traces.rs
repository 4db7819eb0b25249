//! The traces a run writes: the pose on `/tf` and the channels on `/sample` of `trace.mcap`
//! (decoded here with a minimal protobuf reader) against `trace.csv` at the same times, and
//! which cases keep their traces under `--traces all|failed|none` (and the campaign's
//! `traces:`).

mod common;

use std::path::{Path, PathBuf};

use common::{root, stderr, subsim, tempdir};

/// One field of a protobuf message: its number and raw value.
#[derive(Debug, Clone, PartialEq)]
enum Wire {
    Varint(u64),
    Fixed64(u64),
    Bytes(Vec<u8>),
}

fn varint(bytes: &[u8], at: &mut usize) -> u64 {
    let mut v = 0u64;
    let mut shift = 0;
    loop {
        let b = bytes[*at];
        *at += 1;
        v |= u64::from(b & 0x7f) << shift;
        if b < 0x80 {
            return v;
        }
        shift += 7;
    }
}

/// The fields of an encoded message, in order.
fn decode(bytes: &[u8]) -> Vec<(u32, Wire)> {
    let mut at = 0;
    let mut out = Vec::new();
    while at < bytes.len() {
        let key = varint(bytes, &mut at);
        let value = match key & 7 {
            0 => Wire::Varint(varint(bytes, &mut at)),
            1 => {
                let b: [u8; 8] = bytes[at..at + 8].try_into().unwrap();
                at += 8;
                Wire::Fixed64(u64::from_le_bytes(b))
            }
            2 => {
                let n = varint(bytes, &mut at) as usize;
                at += n;
                Wire::Bytes(bytes[at - n..at].to_vec())
            }
            w => panic!("wire type {w}"),
        };
        out.push(((key >> 3) as u32, value));
    }
    out
}

fn field(fields: &[(u32, Wire)], number: u32) -> &Wire {
    &fields
        .iter()
        .find(|(n, _)| *n == number)
        .unwrap_or_else(|| panic!("field {number} missing"))
        .1
}

fn doubles(bytes: &Wire) -> Vec<f64> {
    let Wire::Bytes(b) = bytes else {
        panic!("not a message")
    };
    decode(b)
        .iter()
        .map(|(_, v)| match v {
            Wire::Fixed64(bits) => f64::from_bits(*bits),
            other => panic!("not a double: {other:?}"),
        })
        .collect()
}

type Matrix = [[f64; 3]; 3];

fn mul(a: &Matrix, b: &Matrix) -> Matrix {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// Body-to-earth rotation of the model, z down: Rz(psi) Ry(theta) Rx(phi).
fn ned_attitude(phi: f64, theta: f64, psi: f64) -> Matrix {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    let rz = [[cp, -sp, 0.0], [sp, cp, 0.0], [0.0, 0.0, 1.0]];
    let ry = [[ct, 0.0, st], [0.0, 1.0, 0.0], [-st, 0.0, ct]];
    let rx = [[1.0, 0.0, 0.0], [0.0, cf, -sf], [0.0, sf, cf]];
    mul(&rz, &mul(&ry, &rx))
}

/// The rotation matrix of the unit quaternion `[x, y, z, w]`.
fn quaternion_matrix(q: &[f64]) -> Matrix {
    let (x, y, z, w) = (q[0], q[1], q[2], q[3]);
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}

fn csv_rows(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// The `/tf` messages of `trace.mcap` decode to the pose of `trace.csv` at the same times:
/// translation (x0, -y0, -z0) and a rotation equal to C R C with C = diag(1, -1, -1), R the
/// model's attitude built here from the CSV's Euler angles (docs/traces.md).
#[test]
fn tf_pose_matches_trace_csv() {
    let out = tempdir("tf_pose");
    let vessel = root().join("coefficients/flipper_topolino.yaml");
    let o = subsim(&[
        "simulate",
        "--vessel",
        vessel.to_str().unwrap(),
        "--speed-kn",
        "8",
        "--duration-s",
        "120",
        "--rudder-deg",
        "-30",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = csv_rows(&out.join("trace.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let bytes = std::fs::read(out.join("trace.mcap")).unwrap();
    let tf: Vec<mcap::Message> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .filter(|m| m.channel.topic == "/tf")
        .collect();
    assert_eq!(tf.len(), rows.len());
    let schema = tf[0].channel.schema.as_ref().unwrap();
    assert_eq!(schema.name, "foxglove.FrameTransform");
    assert_eq!(schema.encoding, "protobuf");
    assert_eq!(tf[0].channel.message_encoding, "protobuf");
    // The schema is a FileDescriptorSet that holds FrameTransform's file and its imports.
    let files: Vec<String> = decode(&schema.data)
        .iter()
        .map(|(_, f)| {
            let Wire::Bytes(f) = f else { panic!("file") };
            let Wire::Bytes(name) = field(&decode(f), 1).clone() else {
                panic!("file name")
            };
            String::from_utf8(name).unwrap()
        })
        .collect();
    assert!(files.contains(&"foxglove/FrameTransform.proto".to_string()));
    assert!(files.contains(&"google/protobuf/timestamp.proto".to_string()));

    let c = [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]];
    let mut max_roll = 0.0f64;
    for (m, row) in tf.iter().zip(&rows) {
        let t = row[col("t_s")];
        assert_eq!(m.log_time, (t * 1e9).round() as u64, "t = {t}");
        let fields = decode(&m.data);
        let Wire::Bytes(stamp) = field(&fields, 1) else {
            panic!("timestamp")
        };
        let stamp = decode(stamp);
        let (Wire::Varint(sec), Wire::Varint(nsec)) = (field(&stamp, 1), field(&stamp, 2)) else {
            panic!("seconds, nanos")
        };
        assert_eq!(sec * 1_000_000_000 + nsec, m.log_time);
        assert_eq!(field(&fields, 2), &Wire::Bytes(b"world".to_vec()));
        assert_eq!(field(&fields, 3), &Wire::Bytes(b"boat".to_vec()));

        // Non-angle CSV values round-trip bit for bit, so the translation is exact.
        let translation = doubles(field(&fields, 4));
        let expected = [row[col("x0_m")], -row[col("y0_m")], -row[col("z0_m")]];
        assert_eq!(translation, expected, "t = {t}");

        let q = doubles(field(&fields, 5));
        let norm: f64 = q.iter().map(|x| x * x).sum();
        assert!((norm - 1.0).abs() < 1e-14, "t = {t}: |q|^2 = {norm}");
        let (phi, theta, psi) = (
            row[col("phi_deg")].to_radians(),
            row[col("theta_deg")].to_radians(),
            row[col("psi_deg")].to_radians(),
        );
        max_roll = max_roll.max(phi.abs());
        let expected = mul(&c, &mul(&ned_attitude(phi, theta, psi), &c));
        let got = quaternion_matrix(&q);
        for i in 0..3 {
            for j in 0..3 {
                assert!(
                    (got[i][j] - expected[i][j]).abs() < 1e-12,
                    "t = {t}: R[{i}][{j}] = {} vs {}",
                    got[i][j],
                    expected[i][j]
                );
            }
        }
    }
    // `/sample` carries every CSV column, bit for bit (the CSV's numbers round-trip), in
    // header order from field 2 on.
    let samples: Vec<mcap::Message> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .filter(|m| m.channel.topic == "/sample")
        .collect();
    assert_eq!(samples.len(), rows.len());
    assert_eq!(
        samples[0].channel.schema.as_ref().unwrap().name,
        "subsim.Sample"
    );
    for (m, row) in samples.iter().zip(&rows) {
        let fields = decode(&m.data);
        assert_eq!(fields.len(), 1 + header.len());
        for (k, name) in header.iter().enumerate() {
            let Wire::Fixed64(bits) = field(&fields, k as u32 + 2) else {
                panic!("{name}: not a double")
            };
            assert_eq!(*bits, row[k].to_bits(), "{name} at t = {}", row[0]);
        }
    }
    // The turn heels the boat and turns it through more than a full circle: the check saw every
    // angle, not only level flight.
    let psi_end = rows[rows.len() - 1][col("psi_deg")];
    assert!(max_roll > 1e-3, "max roll {max_roll} rad");
    assert!(psi_end.abs() > 90.0, "psi at the end {psi_end} deg");
}

/// A campaign whose required tactical-diameter limit passes for some cases and fails for
/// others.
fn campaign(dir: &Path, traces: Option<&str>) -> PathBuf {
    let vessel = root().join("coefficients/flipper_topolino.yaml");
    let traces = traces.map_or(String::new(), |t| format!("traces: {t}\n"));
    let text = format!(
        "vessel: {}\n{traces}defaults: {{depth_m: 200, duration_s: 200}}\nmanoeuvres:\n  - name: turn\n    kind: turning_circle\n    sweep: {{speed_kn: [5, 12], rudder_deg: [-35, -15]}}\n    requirements:\n      - {{id: REQ-TD, metric: tactical_diameter_m, limit: \"<= 150 m\"}}\n",
        vessel.display()
    );
    let path = dir.join("sweep.yaml");
    std::fs::write(&path, text).unwrap();
    path
}

fn run(campaign: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "run",
        campaign.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        "2",
    ];
    args.extend_from_slice(extra);
    subsim(&args)
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// (id, status) of every case of a results.json.
fn statuses(out: &Path) -> Vec<(String, bool)> {
    let r = json(&out.join("results.json"));
    r["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let passed = c["verdicts"]
                .as_array()
                .unwrap()
                .iter()
                .all(|v| v["status"] == "pass")
                && c["outcome"]["kind"] == "completed";
            (c["id"].as_str().unwrap().to_string(), passed)
        })
        .collect()
}

fn has_traces(out: &Path, id: &str) -> bool {
    let dir = out.join("cases").join(id);
    let (csv, mcap) = (
        dir.join("trace.csv").exists(),
        dir.join("trace.mcap").exists(),
    );
    assert_eq!(csv, mcap, "{id}: trace.csv and trace.mcap go together");
    csv
}

#[test]
fn traces_all_failed_none_keep_what_they_say() {
    let dir = tempdir("trace_modes");
    let c = campaign(&dir, None);
    let all = dir.join("all");
    let o = run(&c, &all, &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let cases = statuses(&all);
    assert!(cases.iter().any(|(_, pass)| *pass), "{cases:?}");
    assert!(cases.iter().any(|(_, pass)| !*pass), "{cases:?}");
    assert!(cases.iter().all(|(id, _)| has_traces(&all, id)));

    let failed = dir.join("failed");
    let o = run(&c, &failed, &["--traces", "failed"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    for (id, pass) in &cases {
        assert_eq!(has_traces(&failed, id), !pass, "{id}");
    }

    let none = dir.join("none");
    let o = run(&c, &none, &["--traces", "none"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(cases.iter().all(|(id, _)| !has_traces(&none, id)));
    // The report still renders and says which traces it lacks.
    let report = std::fs::read_to_string(none.join("report.html")).unwrap();
    assert!(
        report.contains("no trace"),
        "the report notes the missing traces"
    );

    // Everything but the traces and wall times is the same whatever is kept.
    for out in [&failed, &none] {
        for name in ["results.json", "junit.xml"] {
            assert_eq!(
                std::fs::read(all.join(name)).unwrap(),
                std::fs::read(out.join(name)).unwrap(),
                "{name} of {}",
                out.display()
            );
        }
    }

    // A later run without traces into the same folder removes the old ones.
    let o = run(&c, &all, &["--traces", "none"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(cases.iter().all(|(id, _)| !has_traces(&all, id)));
}

#[test]
fn the_campaign_key_sets_the_mode_and_the_flag_overrides_it() {
    let dir = tempdir("trace_key");
    let c = campaign(&dir, Some("none"));
    let out = dir.join("out");
    let o = run(&c, &out, &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let cases = statuses(&out);
    assert!(cases.iter().all(|(id, _)| !has_traces(&out, id)));
    let o = run(&c, &out, &["--traces", "all"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(cases.iter().all(|(id, _)| has_traces(&out, id)));

    let bad = campaign(&dir, Some("some"));
    let o = run(&bad, &dir.join("bad"), &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("sweep.yaml") && e.contains("some"), "{e}");
    let o = run(&c, &dir.join("bad"), &["--traces", "some"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("expected one of all, failed, none"));
}

#[test]
fn timings_give_the_stages_of_every_case_and_the_report() {
    let dir = tempdir("trace_timings");
    let c = campaign(&dir, None);
    let out = dir.join("out");
    let o = run(&c, &out, &[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let t = json(&out.join("timings.json"));
    let wall = t["wall_s"].as_f64().unwrap();
    let report = t["report_s"].as_f64().unwrap();
    assert!(
        report > 0.0 && report < wall,
        "report {report} s, wall {wall} s"
    );
    let cases = t["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 4);
    for case in cases {
        let stage = |k: &str| case[k].as_f64().unwrap_or_else(|| panic!("{k}: {case}"));
        let (sim, metrics, write) = (stage("simulate_s"), stage("metrics_s"), stage("write_s"));
        assert!(sim > 0.0 && metrics > 0.0 && write > 0.0, "{case}");
        assert!(sim + metrics + write <= stage("wall_s"), "{case}");
    }
}
