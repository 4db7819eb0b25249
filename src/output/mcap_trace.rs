//! `trace.mcap`: the trace as four Foxglove-readable topics ([`TOPICS`]), one JSON message per
//! topic and sample, each with a `jsonschema` schema generated from the same channel table as
//! the messages, so field names, units and descriptions cannot drift apart.
//!
//! Log and publish time are the simulation time in ns; every message also carries
//! `timestamp: {sec, nsec}` (the Foxglove time layout). Chunks are zstd-compressed on the calling
//! thread (`compression_threads(0)`): a campaign writes one file per rayon task, and a zstd worker
//! pool per writer would oversubscribe the cores. Messages are formatted by hand from
//! [`CHANNELS`]: numbers in shortest round-trip form, `null` for NaN and infinities.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use mcap::records::MessageHeader;
use mcap::{Compression, WriteOptions, Writer};
use serde_json::{Value, json};

use super::atomic::AtomicFile;
use super::channels::{CHANNELS, Channel, Num, channel_index as ch};
use super::{OutputError, TraceSink};
use crate::physics::sample::Sample;

/// One MCAP topic: a group of trace channels published together.
#[derive(Debug)]
pub struct Topic {
    /// Topic name, e.g. `/pose`.
    pub topic: &'static str,
    /// Schema name, e.g. `subsim.Pose`.
    pub schema_name: &'static str,
    /// One-line description, stored in the schema.
    pub description: &'static str,
    /// Indices into [`CHANNELS`], in message field order.
    channels: &'static [usize],
}

impl Topic {
    /// The channels of this topic, in field order.
    pub fn fields(&self) -> impl Iterator<Item = &'static Channel> + '_ {
        self.channels.iter().map(|&i| &CHANNELS[i])
    }

    /// The JSON Schema of this topic's messages.
    pub fn schema(&self) -> Value {
        let mut properties = serde_json::Map::new();
        properties.insert(
            "timestamp".into(),
            json!({
                "title": "time",
                "description": "simulation time",
                "type": "object",
                "properties": {
                    "sec": {"type": "integer", "minimum": 0},
                    "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}
                },
                "required": ["sec", "nsec"]
            }),
        );
        let mut required = vec![Value::from("timestamp")];
        for c in self.fields() {
            properties.insert(
                c.name.into(),
                // A single type: Foxglove's schema parser rejects type arrays such as
                // ["number", "null"], so the null written for NaN/inf is left undeclared.
                json!({
                    "type": "number",
                    "description": format!("{} (null if not finite)", c.description)
                }),
            );
            required.push(c.name.into());
        }
        json!({
            "$schema": "https://json-schema.org/draft/2020-12/schema",
            "title": self.schema_name,
            "description": self.description,
            "type": "object",
            "properties": properties,
            "required": required
        })
    }

    /// Append this topic's JSON message for `s` at time `stamp` to `out`.
    fn write_message(&self, out: &mut Vec<u8>, stamp: Stamp, s: &Sample) -> std::io::Result<()> {
        write!(
            out,
            "{{\"timestamp\":{{\"sec\":{},\"nsec\":{}}}",
            stamp.sec, stamp.nsec
        )?;
        for c in self.fields() {
            let v = c.value(s);
            if v.is_finite() {
                write!(out, ",\"{}\":{}", c.name, Num(v))?;
            } else {
                write!(out, ",\"{}\":null", c.name)?;
            }
        }
        out.write_all(b"}")
    }
}

/// The topics of `trace.mcap`, in channel-id order.
pub static TOPICS: [Topic; 4] = [
    Topic {
        topic: "/pose",
        schema_name: "subsim.Pose",
        description: "earth-fixed position and Euler angles",
        channels: &[
            ch("x0_m"),
            ch("y0_m"),
            ch("z0_m"),
            ch("phi_deg"),
            ch("theta_deg"),
            ch("psi_deg"),
        ],
    },
    Topic {
        topic: "/velocity",
        schema_name: "subsim.Velocity",
        description: "body-frame velocities and rates, total speed, drift angle",
        channels: &[
            ch("u_mps"),
            ch("v_mps"),
            ch("w_mps"),
            ch("p_degps"),
            ch("q_degps"),
            ch("r_degps"),
            ch("V_mps"),
            ch("beta_deg"),
        ],
    },
    Topic {
        topic: "/planes",
        schema_name: "subsim.Planes",
        description: "control-surface deflections and the mixed rudder/stern-plane angles",
        channels: &[
            ch("delta1_deg"),
            ch("delta2_deg"),
            ch("delta3_deg"),
            ch("delta4_deg"),
            ch("deltab_deg"),
            ch("dr_deg"),
            ch("ds_deg"),
        ],
    },
    Topic {
        topic: "/propulsion",
        schema_name: "subsim.Propulsion",
        description: "propeller speed, advance ratio, thrust and torque",
        channels: &[ch("n_rpm"), ch("J"), ch("T_N"), ch("Q_Nm")],
    },
];

/// A simulation time as MCAP log time (ns) and as Foxglove `{sec, nsec}`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Stamp {
    ns: u64,
    sec: u64,
    nsec: u32,
}

impl Stamp {
    /// `t` [s] rounded to the nearest ns; `None` unless 0 <= t < 2^32 s (Foxglove's `sec` is a
    /// uint32).
    fn from_seconds(t: f64) -> Option<Stamp> {
        if !(0.0..4_294_967_296.0).contains(&t) {
            return None;
        }
        let ns = (t * 1e9).round() as u64;
        Some(Stamp {
            ns,
            sec: ns / 1_000_000_000,
            nsec: (ns % 1_000_000_000) as u32,
        })
    }
}

/// Streams samples to `trace.mcap`; the file appears under its name on
/// [`finish`](TraceSink::finish) (or [`commit`](Self::commit)).
pub struct McapTraceWriter {
    path: PathBuf,
    writer: Writer<AtomicFile>,
    channel_ids: [u16; 4],
    samples: u32,
    buf: Vec<u8>,
}

impl std::fmt::Debug for McapTraceWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapTraceWriter")
            .field("path", &self.path)
            .field("samples", &self.samples)
            .finish_non_exhaustive()
    }
}

impl McapTraceWriter {
    /// Start writing `path` (no fsync on commit).
    pub fn create(path: impl AsRef<Path>) -> Result<Self, OutputError> {
        Self::from_file(AtomicFile::create(path)?)
    }

    /// Write into an already opened atomic file (e.g. one with `sync_on_commit(true)`).
    pub fn from_file(file: AtomicFile) -> Result<Self, OutputError> {
        let path = file.path().to_path_buf();
        let mcap_error = |source| OutputError::Mcap {
            path: path.clone(),
            source,
        };
        let mut writer = WriteOptions::new()
            .compression(Some(Compression::Zstd))
            .compression_level(1)
            .compression_threads(0)
            .library(concat!("subsim ", env!("CARGO_PKG_VERSION")))
            .create(file)
            .map_err(mcap_error)?;
        let no_metadata = BTreeMap::new();
        let mut channel_ids = [0u16; 4];
        for (id, topic) in channel_ids.iter_mut().zip(&TOPICS) {
            let schema =
                serde_json::to_vec(&topic.schema()).map_err(|source| OutputError::Json {
                    path: path.clone(),
                    source,
                })?;
            let schema_id = writer
                .add_schema(topic.schema_name, "jsonschema", &schema)
                .map_err(mcap_error)?;
            *id = writer
                .add_channel(schema_id, topic.topic, "json", &no_metadata)
                .map_err(mcap_error)?;
        }
        Ok(McapTraceWriter {
            path,
            writer,
            channel_ids,
            samples: 0,
            buf: Vec::with_capacity(512),
        })
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Samples written so far.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    /// Append one message per topic for `s`.
    pub fn write_sample(&mut self, s: &Sample) -> Result<(), OutputError> {
        let stamp = Stamp::from_seconds(s.t).ok_or_else(|| OutputError::Time {
            path: self.path.clone(),
            t: s.t,
        })?;
        for (topic, &channel_id) in TOPICS.iter().zip(&self.channel_ids) {
            self.buf.clear();
            topic
                .write_message(&mut self.buf, stamp, s)
                .map_err(|e| OutputError::io(&self.path, "format a message", e))?;
            let header = MessageHeader {
                channel_id,
                sequence: self.samples,
                log_time: stamp.ns,
                publish_time: stamp.ns,
            };
            self.writer
                .write_to_known_channel(&header, &self.buf)
                .map_err(|source| OutputError::Mcap {
                    path: self.path.clone(),
                    source,
                })?;
        }
        self.samples = self.samples.wrapping_add(1);
        Ok(())
    }

    /// Write the summary section and move the file into place.
    pub fn commit(mut self) -> Result<(), OutputError> {
        self.writer.finish().map_err(|source| OutputError::Mcap {
            path: self.path.clone(),
            source,
        })?;
        self.writer.into_inner().commit()
    }
}

impl TraceSink for McapTraceWriter {
    fn write(&mut self, s: &Sample) -> Result<(), OutputError> {
        self.write_sample(s)
    }

    fn finish(self: Box<Self>) -> Result<(), OutputError> {
        (*self).commit()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::atomic::tests::scratch_dir;
    use crate::output::csv_trace::tests::random_samples;

    /// serde_json parses floats fast but not always correctly rounded (1 ulp off without its
    /// `float_roundtrip` feature), so read-back values are compared to 2 ulp; the text itself is
    /// the shortest round-trip form (checked bit for bit in `channels`).
    fn assert_json_value(parsed: Option<f64>, expected: f64, what: &str) {
        let close = parsed.is_some_and(|p| (p - expected).abs() <= 4.5e-16 * expected.abs());
        assert!(close, "{what}: parsed {parsed:?}, expected {expected:?}");
    }

    fn write_mcap(path: &Path, samples: &[Sample]) {
        let mut w = McapTraceWriter::create(path).expect("create");
        for s in samples {
            w.write_sample(s).expect("write");
        }
        assert_eq!(w.samples() as usize, samples.len());
        w.commit().expect("commit");
    }

    #[test]
    fn topics_cover_every_channel_but_time_once() {
        let mut seen: Vec<&str> = TOPICS
            .iter()
            .flat_map(|t| t.fields().map(|c| c.name))
            .collect();
        seen.sort_unstable();
        let mut all: Vec<&str> = CHANNELS.iter().skip(1).map(|c| c.name).collect();
        all.sort_unstable();
        assert_eq!(seen, all);
    }

    #[test]
    fn messages_match_their_schema() {
        let s = random_samples(7, 1)[0];
        let stamp = Stamp::from_seconds(12.25).expect("stamp");
        for topic in &TOPICS {
            let mut buf = Vec::new();
            topic.write_message(&mut buf, stamp, &s).expect("format");
            let msg: Value = serde_json::from_slice(&buf).expect("valid JSON");
            let schema = topic.schema();
            let props = schema["properties"].as_object().expect("properties");
            let mut keys: Vec<&String> = msg.as_object().expect("object").keys().collect();
            let mut expected: Vec<&String> = props.keys().collect();
            keys.sort();
            expected.sort();
            assert_eq!(keys, expected, "{}", topic.topic);
            assert_eq!(msg["timestamp"], json!({"sec": 12, "nsec": 250_000_000}));
            for c in topic.fields() {
                assert_json_value(msg[c.name].as_f64(), c.value(&s), c.name);
            }
        }
    }

    /// Foxglove builds its datatypes from the schema and supports only a subset of JSON Schema:
    /// an object root, `properties`, and one string `type` per field (number -> float64,
    /// integer -> uint32, object -> nested). Keep every schema inside that subset.
    #[test]
    fn schemas_stay_inside_what_foxglove_parses() {
        fn check(schema: &Value, path: &str) {
            assert_eq!(schema["type"], "object", "{path}");
            let props = schema["properties"].as_object().expect("properties");
            for (name, field) in props {
                let ty = field["type"].as_str();
                assert!(
                    matches!(ty, Some("number" | "integer" | "object")),
                    "{path}.{name}: type {}",
                    field["type"]
                );
                if ty == Some("object") {
                    check(field, &format!("{path}.{name}"));
                }
            }
        }
        for topic in &TOPICS {
            let schema = topic.schema();
            check(&schema, topic.topic);
            let ts = &schema["properties"]["timestamp"]["properties"];
            assert_eq!(ts["sec"]["type"], "integer");
            assert_eq!(ts["nsec"]["type"], "integer");
        }
    }

    #[test]
    fn non_finite_values_become_null() {
        let s = Sample {
            n: f64::NAN,
            thrust: f64::NEG_INFINITY,
            ..Sample::default()
        };
        let mut buf = Vec::new();
        let stamp = Stamp::from_seconds(0.0).expect("stamp");
        TOPICS[3].write_message(&mut buf, stamp, &s).expect("fmt");
        assert_eq!(
            String::from_utf8_lossy(&buf),
            "{\"timestamp\":{\"sec\":0,\"nsec\":0},\"n_rpm\":null,\"J\":0,\"T_N\":null,\"Q_Nm\":0}"
        );
    }

    #[test]
    fn stamps_round_to_the_nanosecond() {
        let s = Stamp::from_seconds(0.1 * 3.0).expect("stamp");
        assert_eq!((s.ns, s.sec, s.nsec), (300_000_000, 0, 300_000_000));
        let s = Stamp::from_seconds(400.5).expect("stamp");
        assert_eq!((s.ns, s.sec, s.nsec), (400_500_000_000, 400, 500_000_000));
        for bad in [-0.5, f64::NAN, f64::INFINITY, 5e9] {
            assert!(Stamp::from_seconds(bad).is_none(), "{bad}");
        }
    }

    #[test]
    fn reads_back_with_the_mcap_reader() {
        let dir = scratch_dir("mcap_read_back");
        let path = dir.join("trace.mcap");
        let samples = random_samples(99, 300);
        write_mcap(&path, &samples);
        let bytes = std::fs::read(&path).expect("read");

        let summary = mcap::Summary::read(&bytes)
            .expect("summary parses")
            .expect("summary present");
        assert_eq!(summary.channels.len(), 4);
        let stats = summary.stats.as_ref().expect("statistics");
        assert_eq!(stats.message_count, 4 * samples.len() as u64);
        assert_eq!(stats.message_start_time, 0);
        assert_eq!(stats.message_end_time, 149_500_000_000);
        assert!(!summary.chunk_indexes.is_empty());
        assert!(
            summary
                .chunk_indexes
                .iter()
                .all(|c| c.compression == "zstd")
        );
        for channel in summary.channels.values() {
            assert_eq!(channel.message_encoding, "json");
            let schema = channel.schema.as_ref().expect("schema");
            assert_eq!(schema.encoding, "jsonschema");
            let topic = TOPICS
                .iter()
                .find(|t| t.topic == channel.topic)
                .expect("known topic");
            assert_eq!(schema.name, topic.schema_name);
            let parsed: Value = serde_json::from_slice(&schema.data).expect("schema JSON");
            assert_eq!(parsed, topic.schema());
        }

        let messages: Vec<mcap::Message> = mcap::MessageStream::new(&bytes)
            .expect("stream")
            .collect::<Result<_, _>>()
            .expect("messages decode");
        assert_eq!(messages.len(), 4 * samples.len());
        let k = 17;
        let pose = messages
            .iter()
            .find(|m| m.channel.topic == "/pose" && m.sequence == k)
            .expect("pose message of sample 17");
        assert_eq!(pose.log_time, 8_500_000_000);
        assert_eq!(pose.publish_time, pose.log_time);
        let msg: Value = serde_json::from_slice(&pose.data).expect("JSON");
        assert_json_value(
            msg["psi_deg"].as_f64(),
            samples[k as usize].psi.to_degrees(),
            "psi_deg",
        );
        assert_eq!(msg["timestamp"], json!({"sec": 8, "nsec": 500_000_000}));
    }

    #[test]
    fn two_writes_are_byte_identical() {
        let dir = scratch_dir("mcap_determinism");
        let samples = random_samples(3, 200);
        let (a, b) = (dir.join("a.mcap"), dir.join("b.mcap"));
        write_mcap(&a, &samples);
        write_mcap(&b, &samples);
        let (a, b) = (std::fs::read(a).expect("a"), std::fs::read(b).expect("b"));
        assert!(a.len() > 100);
        assert_eq!(a, b);
    }

    #[test]
    fn unfinished_writer_leaves_nothing() {
        let dir = scratch_dir("mcap_unfinished");
        let path = dir.join("trace.mcap");
        {
            let mut w: Box<dyn TraceSink> = Box::new(McapTraceWriter::create(&path).expect("c"));
            for s in random_samples(5, 50) {
                w.write(&s).expect("write");
            }
        }
        assert!(!path.exists());
        assert_eq!(std::fs::read_dir(&dir).expect("dir").count(), 0);
    }

    #[test]
    fn bad_time_is_an_error_naming_the_file() {
        let dir = scratch_dir("mcap_bad_time");
        let path = dir.join("trace.mcap");
        let mut w = McapTraceWriter::create(&path).expect("create");
        let err = w
            .write_sample(&Sample {
                t: f64::NAN,
                ..Sample::default()
            })
            .expect_err("NaN time");
        assert!(
            err.to_string()
                .contains("trace.mcap: sample time t = NaN s"),
            "{err}"
        );
    }
}
