//! `trace.mcap`: the trace as protobuf messages with their schemas embedded (encoding `protobuf`,
//! a serialized `google.protobuf.FileDescriptorSet` per schema), which Foxglove decodes without
//! any `.proto` file at hand.
//!
//! - `/tf`: `foxglove.FrameTransform` from frame `world` to frame `boat`, so that Foxglove's 3D
//!   panel can follow the boat. Foxglove frames are z-up, the model's are z-down: both the earth
//!   frame and the body frame are turned half a turn about their x axis ([`world_pose`](super::world_pose()),
//!   docs/traces.md).
//! - `/pose`, `/velocity`, `/planes`, `/propulsion` ([`TOPICS`]): messages of subsim's own schemas
//!   (`subsim.Pose`, ...) whose fields are the trace channels in file units, named as in the CSV
//!   header (field 1 is the `google.protobuf.Timestamp`, then one `double` per channel from
//!   field 2 on), generated from the same channel table as the CSV, so names and units cannot
//!   drift apart. NaN and infinities are written as they are (protobuf doubles carry them).
//!
//! Log and publish time are the simulation time in ns; every message also carries it as
//! `timestamp`. Chunks are zstd-compressed on the calling thread (`compression_threads(0)`): a
//! campaign writes one file per rayon task, and a zstd worker pool per writer would oversubscribe
//! the cores. Messages are encoded into one reused buffer: no allocation per sample.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use mcap::records::MessageHeader;
use mcap::{Compression, WriteOptions, Writer};

use super::atomic::AtomicFile;
use super::channels::{CHANNELS, Channel, channel_index as ch};
use super::protobuf::{
    self, Field, FieldType, MessageType, file_descriptor_set, put_double, put_message,
    put_timestamp, timestamp_type,
};
use super::world_pose::{BOAT_FRAME, WORLD_FRAME, world_pose};
use super::{OutputError, TraceSink};
use crate::physics::sample::Sample;

/// The topic of the boat's pose as a `foxglove.FrameTransform`.
pub const TF_TOPIC: &str = "/tf";
/// Schema name of [`TF_TOPIC`].
pub const FRAME_TRANSFORM: &str = "foxglove.FrameTransform";
/// One MCAP topic of subsim's own schema: a group of trace channels published together.
#[derive(Debug)]
pub struct Topic {
    /// Topic name, e.g. `/pose`.
    pub topic: &'static str,
    /// Schema name, e.g. `subsim.Pose`.
    pub schema_name: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// Indices into [`CHANNELS`], in message field order.
    channels: &'static [usize],
}

impl Topic {
    /// The channels of this topic, in field order (field numbers 2, 3, ...).
    pub fn fields(&self) -> impl Iterator<Item = &'static Channel> + '_ {
        self.channels.iter().map(|&i| &CHANNELS[i])
    }

    /// The protobuf message type: `timestamp` (1), then one `double` per channel.
    pub fn message_type(&self) -> MessageType {
        let name = self
            .schema_name
            .strip_prefix("subsim.")
            .unwrap_or(self.schema_name);
        let mut fields = vec![Field {
            name: "timestamp",
            number: 1,
            ty: FieldType::Message(".google.protobuf.Timestamp"),
        }];
        fields.extend(self.fields().zip(2..).map(|(c, number)| Field {
            name: c.name,
            number,
            ty: FieldType::Double,
        }));
        MessageType {
            file: self.proto_file(),
            package: "subsim",
            name,
            imports: vec!["google/protobuf/timestamp.proto"],
            fields,
        }
    }

    fn proto_file(&self) -> &'static str {
        match self.topic {
            "/pose" => "subsim/Pose.proto",
            "/velocity" => "subsim/Velocity.proto",
            "/planes" => "subsim/Planes.proto",
            _ => "subsim/Propulsion.proto",
        }
    }

    /// The schema data: a `FileDescriptorSet` with `google/protobuf/timestamp.proto` and this
    /// topic's file.
    pub fn schema(&self) -> Vec<u8> {
        file_descriptor_set(&[&timestamp_type(), &self.message_type()])
    }

    /// Append this topic's message for `s` at time `stamp` to `out`.
    fn write_message(&self, out: &mut Vec<u8>, scratch: &mut Vec<u8>, stamp: Stamp, s: &Sample) {
        put_timestamp(out, scratch, 1, stamp.sec, stamp.nsec);
        for (c, number) in self.fields().zip(2..) {
            put_double(out, number, c.value(s));
        }
    }
}
/// The topics of subsim's own schemas, in channel-id order after [`TF_TOPIC`].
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

/// A simulation time as MCAP log time (ns) and as protobuf `Timestamp` (seconds, nanos).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Stamp {
    ns: u64,
    sec: u64,
    nsec: u32,
}

impl Stamp {
    /// `t` [s] rounded to the nearest ns; `None` unless 0 <= t < 2^32 s (Foxglove's time
    /// seconds are a uint32).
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

/// Append the `foxglove.FrameTransform` of `s` to `out`.
fn write_frame_transform(out: &mut Vec<u8>, scratch: &mut Vec<u8>, stamp: Stamp, s: &Sample) {
    let pose = world_pose(s);
    put_timestamp(out, scratch, 1, stamp.sec, stamp.nsec);
    protobuf::put_bytes(out, 2, WORLD_FRAME.as_bytes());
    protobuf::put_bytes(out, 3, BOAT_FRAME.as_bytes());
    put_message(out, scratch, 4, |m| {
        for (v, number) in pose.translation.iter().zip(1..) {
            put_double(m, number, *v);
        }
    });
    put_message(out, scratch, 5, |m| {
        for (v, number) in pose.rotation.iter().zip(1..) {
            put_double(m, number, *v);
        }
    });
}

/// Number of channels (topics) in `trace.mcap`: `/tf` and [`TOPICS`].
const N_CHANNELS: usize = 1 + TOPICS.len();

/// Streams samples to `trace.mcap`; the file appears under its name on
/// [`finish`](TraceSink::finish) (or [`commit`](Self::commit)).
pub struct McapTraceWriter {
    path: PathBuf,
    writer: Writer<AtomicFile>,
    /// `/tf` first, then [`TOPICS`] in order.
    channel_ids: [u16; N_CHANNELS],
    samples: u32,
    buf: Vec<u8>,
    scratch: Vec<u8>,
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
        let mut channel_ids = [0u16; N_CHANNELS];
        let schemas = std::iter::once((
            FRAME_TRANSFORM,
            TF_TOPIC,
            protobuf::frame_transform_schema(),
        ))
        .chain(TOPICS.iter().map(|t| (t.schema_name, t.topic, t.schema())));
        for (id, (schema_name, topic, schema)) in channel_ids.iter_mut().zip(schemas) {
            let schema_id = writer
                .add_schema(schema_name, "protobuf", &schema)
                .map_err(mcap_error)?;
            *id = writer
                .add_channel(schema_id, topic, "protobuf", &no_metadata)
                .map_err(mcap_error)?;
        }
        Ok(McapTraceWriter {
            path,
            writer,
            channel_ids,
            samples: 0,
            buf: Vec::with_capacity(256),
            scratch: Vec::with_capacity(64),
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
        for (k, &channel_id) in self.channel_ids.iter().enumerate() {
            self.buf.clear();
            match k.checked_sub(1) {
                None => write_frame_transform(&mut self.buf, &mut self.scratch, stamp, s),
                Some(i) => TOPICS[i].write_message(&mut self.buf, &mut self.scratch, stamp, s),
            }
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
    use crate::output::protobuf::tests::{Value, decode};

    fn write_mcap(path: &Path, samples: &[Sample]) {
        let mut w = McapTraceWriter::create(path).expect("create");
        for s in samples {
            w.write_sample(s).expect("write");
        }
        assert_eq!(w.samples() as usize, samples.len());
        w.commit().expect("commit");
    }

    fn double(v: &Value) -> f64 {
        match v {
            Value::Fixed64(bits) => f64::from_bits(*bits),
            other => panic!("expected a double, found {other:?}"),
        }
    }

    fn nested(v: &Value) -> Vec<(u32, Value)> {
        match v {
            Value::Bytes(b) => decode(b),
            other => panic!("expected a message, found {other:?}"),
        }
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
    fn messages_carry_every_channel_bit_for_bit() {
        let mut s = random_samples(7, 1)[0];
        s.n = f64::NAN;
        s.thrust = f64::NEG_INFINITY;
        let stamp = Stamp::from_seconds(12.25).expect("stamp");
        for topic in &TOPICS {
            let mut buf = Vec::new();
            topic.write_message(&mut buf, &mut Vec::new(), stamp, &s);
            let fields = decode(&buf);
            assert_eq!(fields.len(), 1 + topic.fields().count(), "{}", topic.topic);
            assert_eq!(fields[0].0, 1);
            assert_eq!(
                nested(&fields[0].1),
                [(1, Value::Varint(12)), (2, Value::Varint(250_000_000))]
            );
            for ((number, value), c) in fields[1..].iter().zip(topic.fields()) {
                let expected = c.value(&s);
                assert_eq!(
                    double(value).to_bits(),
                    expected.to_bits(),
                    "{} field {number}",
                    c.name
                );
            }
            let numbers: Vec<u32> = fields.iter().map(|(n, _)| *n).collect();
            let expected: Vec<u32> = (1..=fields.len() as u32).collect();
            assert_eq!(numbers, expected);
        }
    }

    #[test]
    fn schemas_declare_the_fields_the_messages_carry() {
        for topic in &TOPICS {
            let t = topic.message_type();
            assert_eq!(t.full_name(), topic.schema_name);
            assert_eq!(t.fields[0].name, "timestamp");
            let names: Vec<&str> = t.fields[1..].iter().map(|f| f.name).collect();
            let channels: Vec<&str> = topic.fields().map(|c| c.name).collect();
            assert_eq!(names, channels);
            assert!(t.fields[1..].iter().all(|f| f.ty == FieldType::Double));
            // The set holds the timestamp file first, then this topic's file, which imports it.
            let set = decode(&topic.schema());
            assert_eq!(set.len(), 2);
        }
    }

    #[test]
    fn frame_transform_message_holds_the_world_pose() {
        let s = random_samples(11, 1)[0];
        let mut buf = Vec::new();
        let stamp = Stamp::from_seconds(3.5).expect("stamp");
        write_frame_transform(&mut buf, &mut Vec::new(), stamp, &s);
        let fields = decode(&buf);
        let numbers: Vec<u32> = fields.iter().map(|(n, _)| *n).collect();
        assert_eq!(numbers, [1, 2, 3, 4, 5]);
        assert_eq!(fields[1].1, Value::Bytes(b"world".to_vec()));
        assert_eq!(fields[2].1, Value::Bytes(b"boat".to_vec()));
        let pose = world_pose(&s);
        let t: Vec<f64> = nested(&fields[3].1)
            .iter()
            .map(|(_, v)| double(v))
            .collect();
        let q: Vec<f64> = nested(&fields[4].1)
            .iter()
            .map(|(_, v)| double(v))
            .collect();
        assert_eq!(t, pose.translation);
        assert_eq!(q, pose.rotation);
        let norm: f64 = q.iter().map(|c| c * c).sum();
        assert!((norm - 1.0).abs() < 1e-14, "{norm}");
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
        assert_eq!(summary.channels.len(), N_CHANNELS);
        let stats = summary.stats.as_ref().expect("statistics");
        assert_eq!(stats.message_count, (N_CHANNELS * samples.len()) as u64);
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
            assert_eq!(channel.message_encoding, "protobuf");
            let schema = channel.schema.as_ref().expect("schema");
            assert_eq!(schema.encoding, "protobuf");
            if channel.topic == TF_TOPIC {
                assert_eq!(schema.name, FRAME_TRANSFORM);
                assert_eq!(&schema.data[..], protobuf::frame_transform_schema());
                continue;
            }
            let topic = TOPICS
                .iter()
                .find(|t| t.topic == channel.topic)
                .expect("known topic");
            assert_eq!(schema.name, topic.schema_name);
            assert_eq!(&schema.data[..], topic.schema());
        }

        let messages: Vec<mcap::Message> = mcap::MessageStream::new(&bytes)
            .expect("stream")
            .collect::<Result<_, _>>()
            .expect("messages decode");
        assert_eq!(messages.len(), N_CHANNELS * samples.len());
        let k = 17;
        let pose = messages
            .iter()
            .find(|m| m.channel.topic == "/pose" && m.sequence == k)
            .expect("pose message of sample 17");
        assert_eq!(pose.log_time, 8_500_000_000);
        assert_eq!(pose.publish_time, pose.log_time);
        let fields = decode(&pose.data);
        // /pose: timestamp, x0_m, y0_m, z0_m, phi_deg, theta_deg, psi_deg
        assert_eq!(
            double(&fields[6].1).to_bits(),
            samples[k as usize].psi.to_degrees().to_bits()
        );
        assert_eq!(
            nested(&fields[0].1),
            [(1, Value::Varint(8)), (2, Value::Varint(500_000_000))]
        );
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
