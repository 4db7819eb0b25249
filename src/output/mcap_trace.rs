//! `trace.mcap`: the trace as protobuf messages with their schemas embedded (encoding `protobuf`,
//! a serialized `google.protobuf.FileDescriptorSet` per schema), which Foxglove decodes without
//! any `.proto` file at hand. Two messages per sample:
//!
//! - `/tf`: `foxglove.FrameTransform` from frame `world` to frame `boat`, so that Foxglove's 3D
//!   panel can follow the boat. Foxglove frames are z-up, the model's are z-down: both the earth
//!   frame and the body frame are turned half a turn about their x axis ([`world_pose`](super::world_pose()),
//!   docs/traces.md).
//! - `/sample` ([`SAMPLE_TOPIC`]): `subsim.Sample`, every trace channel in file units, named as in
//!   the CSV header: field 1 is the `google.protobuf.Timestamp`, then one `double` per channel of
//!   [`CHANNELS`] from field 2 on, then the run's extra channels (named as given, their unit in
//!   the name). Schema and message come from the same channel table as the CSV, so names and
//!   units cannot drift apart. NaN and infinities are written as they are.
//!
//! Log and publish time are the simulation time in ns; every message also carries it as
//! `timestamp`. The file is assembled in memory ([`McapFile`], uncompressed chunks) and written
//! in one piece on commit. Messages are encoded into
//! one reused buffer: no allocation per sample.

use std::io::Write;
use std::path::{Path, PathBuf};

use super::atomic::AtomicFile;
use super::buffers;
use super::channels::CHANNELS;
use super::checksum::FileSum;
use super::mcap_file::McapFile;
use super::protobuf::{
    self, Field, FieldType, MessageType, file_descriptor_set, put_double, put_message,
    put_timestamp, timestamp_type,
};
use super::world_pose::{BOAT_FRAME, WORLD_FRAME, world_pose};
use super::{OutputError, TraceSink, check_extra_channels};
use crate::physics::sample::Sample;

/// The topic of the boat's pose as a `foxglove.FrameTransform`.
pub const TF_TOPIC: &str = "/tf";
/// Schema name of [`TF_TOPIC`].
pub const FRAME_TRANSFORM: &str = "foxglove.FrameTransform";
/// The topic of every channel of a sample.
pub const SAMPLE_TOPIC: &str = "/sample";
/// Schema name of [`SAMPLE_TOPIC`].
pub const SAMPLE_SCHEMA: &str = "subsim.Sample";

/// Field number of the first channel of `subsim.Sample` (`t_s`); channel k of [`CHANNELS`] is
/// field `FIRST_FIELD + k`, extra channel j field `FIRST_FIELD + 26 + j`.
const FIRST_FIELD: u32 = 2;

/// A protobuf field name for the channel name `name`: letters, digits and `_` kept, anything
/// else `_`, and a leading `_` before a digit (protobuf identifiers start with a letter or `_`).
fn field_name(name: &str) -> String {
    let mut out: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, '_');
    }
    out
}

/// The `subsim.Sample` message type of a run whose extra channels are named `extra`.
pub fn sample_type(extra: &[String]) -> MessageType {
    let mut fields = vec![Field {
        name: "timestamp".into(),
        number: 1,
        ty: FieldType::Message(".google.protobuf.Timestamp"),
    }];
    let names = CHANNELS
        .iter()
        .map(|c| c.name.to_string())
        .chain(extra.iter().map(|n| field_name(n)));
    fields.extend(names.zip(FIRST_FIELD..).map(|(name, number)| Field {
        name: name.into(),
        number,
        ty: FieldType::Double,
    }));
    MessageType {
        file: "subsim/Sample.proto",
        package: "subsim",
        name: "Sample",
        imports: vec!["google/protobuf/timestamp.proto"],
        fields,
    }
}

/// Append the `subsim.Sample` message of `s` (with `n_extra` extra channels) to `out`.
fn write_sample_message(
    out: &mut Vec<u8>,
    scratch: &mut Vec<u8>,
    stamp: Stamp,
    s: &Sample,
    n_extra: usize,
) {
    put_timestamp(out, scratch, 1, stamp.sec, stamp.nsec);
    let values = CHANNELS
        .iter()
        .map(|c| c.value(s))
        .chain(s.extra[..n_extra].iter().copied());
    for (v, number) in values.zip(FIRST_FIELD..) {
        put_double(out, number, v);
    }
}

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

/// Streams samples to `trace.mcap`; the file appears under its name on
/// [`finish`](TraceSink::finish) (or [`commit`](Self::commit)).
pub struct McapTraceWriter {
    file: AtomicFile,
    mcap: McapFile,
    /// Channel ids of `/tf` and `/sample`.
    tf: u16,
    sample: u16,
    n_extra: usize,
    samples: u32,
    buf: Vec<u8>,
    scratch: Vec<u8>,
}

impl std::fmt::Debug for McapTraceWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapTraceWriter")
            .field("path", &self.file.path())
            .field("samples", &self.samples)
            .finish_non_exhaustive()
    }
}

impl McapTraceWriter {
    /// Start writing `path` (no fsync on commit), the 26 channels only.
    pub fn create(path: impl AsRef<Path>) -> Result<Self, OutputError> {
        Self::from_file(AtomicFile::create(path)?)
    }

    /// Start writing `path` for a run with the extra channels `extra` (at most
    /// [`N_EXTRA_CHANNELS`](crate::physics::sample::N_EXTRA_CHANNELS), [`Sample::extra`] in this order).
    pub fn create_with_channels(
        path: impl AsRef<Path>,
        extra: &[String],
    ) -> Result<Self, OutputError> {
        Self::with_channels(AtomicFile::create(path)?, extra)
    }

    /// Write into an already opened atomic file (e.g. one with `sync_on_commit(true)`).
    pub fn from_file(file: AtomicFile) -> Result<Self, OutputError> {
        Self::with_channels(file, &[])
    }

    /// Write into an already opened atomic file, with the extra channels `extra`.
    pub fn with_channels(file: AtomicFile, extra: &[String]) -> Result<Self, OutputError> {
        check_extra_channels(file.path(), extra)?;
        let mut mcap = McapFile::new(concat!("subsim ", env!("CARGO_PKG_VERSION")), 64 << 10);
        let tf_schema = mcap.add_schema(
            FRAME_TRANSFORM,
            "protobuf",
            protobuf::frame_transform_schema(),
        );
        let tf = mcap.add_channel(tf_schema, TF_TOPIC, "protobuf");
        let sample_schema = mcap.add_schema(
            SAMPLE_SCHEMA,
            "protobuf",
            file_descriptor_set(&[&timestamp_type(), &sample_type(extra)]),
        );
        let sample = mcap.add_channel(sample_schema, SAMPLE_TOPIC, "protobuf");
        Ok(McapTraceWriter {
            file,
            mcap,
            tf,
            sample,
            n_extra: extra.len(),
            samples: 0,
            buf: Vec::with_capacity(512),
            scratch: Vec::with_capacity(64),
        })
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        self.file.path()
    }

    /// Samples written so far.
    pub fn samples(&self) -> u32 {
        self.samples
    }

    fn io_error(&self, e: std::io::Error) -> OutputError {
        OutputError::io(self.file.path(), "write", e)
    }

    /// Append the `/tf` and `/sample` messages of `s`.
    pub fn write_sample(&mut self, s: &Sample) -> Result<(), OutputError> {
        let stamp = Stamp::from_seconds(s.t).ok_or_else(|| OutputError::Time {
            path: PathBuf::from(self.file.path()),
            t: s.t,
        })?;
        self.buf.clear();
        write_frame_transform(&mut self.buf, &mut self.scratch, stamp, s);
        self.mcap
            .write_message(self.tf, self.samples, stamp.ns, &self.buf)
            .map_err(|e| self.io_error(e))?;
        self.buf.clear();
        write_sample_message(&mut self.buf, &mut self.scratch, stamp, s, self.n_extra);
        self.mcap
            .write_message(self.sample, self.samples, stamp.ns, &self.buf)
            .map_err(|e| self.io_error(e))?;
        self.samples = self.samples.wrapping_add(1);
        Ok(())
    }

    /// Write the summary section and move the file into place.
    pub fn commit(self) -> Result<(), OutputError> {
        self.commit_summed().map(|_| ())
    }

    /// Commits like [`commit`](Self::commit) and returns the file's size and checksum,
    /// computed from the bytes in memory.
    pub fn commit_summed(self) -> Result<FileSum, OutputError> {
        let McapTraceWriter { mut file, mcap, .. } = self;
        let bytes = mcap
            .finish()
            .map_err(|e| OutputError::io(file.path(), "compress", e))?;
        let written = file
            .write_all(&bytes)
            .map_err(|e| OutputError::io(file.path(), "write", e));
        buffers::give(bytes);
        written?;
        file.commit_summed()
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

    fn write_mcap(path: &Path, samples: &[Sample], extra: &[String]) {
        let mut w = McapTraceWriter::create_with_channels(path, extra).expect("create");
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
    fn sample_message_carries_every_channel_bit_for_bit() {
        let mut s = random_samples(7, 1)[0];
        s.n = f64::NAN;
        s.thrust = f64::NEG_INFINITY;
        s.extra[0] = 4.25;
        s.extra[1] = -1e-300;
        let stamp = Stamp::from_seconds(12.25).expect("stamp");
        let mut buf = Vec::new();
        write_sample_message(&mut buf, &mut Vec::new(), stamp, &s, 2);
        let fields = decode(&buf);
        assert_eq!(fields.len(), 1 + CHANNELS.len() + 2);
        assert_eq!(
            nested(&fields[0].1),
            [(1, Value::Varint(12)), (2, Value::Varint(250_000_000))]
        );
        for ((number, value), c) in fields[1..].iter().zip(&CHANNELS) {
            assert_eq!(
                double(value).to_bits(),
                c.value(&s).to_bits(),
                "{} field {number}",
                c.name
            );
        }
        assert_eq!(double(&fields[27].1), 4.25);
        assert_eq!(double(&fields[28].1), -1e-300);
        let numbers: Vec<u32> = fields.iter().map(|(n, _)| *n).collect();
        let expected: Vec<u32> = (1..=fields.len() as u32).collect();
        assert_eq!(numbers, expected);
    }

    #[test]
    fn schema_declares_the_fields_the_message_carries() {
        let extra = ["pitch_error_deg".to_string(), "9 bad-name".to_string()];
        let t = sample_type(&extra);
        assert_eq!(t.full_name(), SAMPLE_SCHEMA);
        assert_eq!(t.fields[0].name, "timestamp");
        let names: Vec<&str> = t.fields[1..].iter().map(|f| f.name.as_ref()).collect();
        let mut expected: Vec<&str> = CHANNELS.iter().map(|c| c.name).collect();
        expected.extend(["pitch_error_deg", "_9_bad_name"]);
        assert_eq!(names, expected);
        assert!(t.fields[1..].iter().all(|f| f.ty == FieldType::Double));
        let numbers: Vec<u32> = t.fields.iter().map(|f| f.number).collect();
        assert_eq!(numbers, (1..=29).collect::<Vec<u32>>());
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
        let extra = vec!["clock_s".to_string()];
        write_mcap(&path, &samples, &extra);
        let bytes = std::fs::read(&path).expect("read");

        let summary = mcap::Summary::read(&bytes)
            .expect("summary parses")
            .expect("summary present");
        assert_eq!(summary.channels.len(), 2);
        let stats = summary.stats.as_ref().expect("statistics");
        assert_eq!(stats.message_count, (2 * samples.len()) as u64);
        assert_eq!(stats.message_start_time, 0);
        assert_eq!(stats.message_end_time, 149_500_000_000);
        assert!(!summary.chunk_indexes.is_empty());
        assert!(
            summary
                .chunk_indexes
                .iter()
                .all(|c| c.compression.is_empty())
        );
        for channel in summary.channels.values() {
            assert_eq!(channel.message_encoding, "protobuf");
            let schema = channel.schema.as_ref().expect("schema");
            assert_eq!(schema.encoding, "protobuf");
            if channel.topic == TF_TOPIC {
                assert_eq!(schema.name, FRAME_TRANSFORM);
                assert_eq!(&schema.data[..], protobuf::frame_transform_schema());
            } else {
                assert_eq!(channel.topic, SAMPLE_TOPIC);
                assert_eq!(schema.name, SAMPLE_SCHEMA);
                let expected = file_descriptor_set(&[&timestamp_type(), &sample_type(&extra)]);
                assert_eq!(&schema.data[..], expected);
            }
        }

        let messages: Vec<mcap::Message> = mcap::MessageStream::new(&bytes)
            .expect("stream")
            .collect::<Result<_, _>>()
            .expect("messages decode");
        assert_eq!(messages.len(), 2 * samples.len());
        let k = 17;
        let sample = messages
            .iter()
            .find(|m| m.channel.topic == SAMPLE_TOPIC && m.sequence == k)
            .expect("sample message of sample 17");
        assert_eq!(sample.log_time, 8_500_000_000);
        assert_eq!(sample.publish_time, sample.log_time);
        let fields = decode(&sample.data);
        // timestamp, then t_s, x0_m, ..., psi_deg (channel 6, field 8)
        assert_eq!(
            double(&fields[7].1).to_bits(),
            samples[k as usize].psi.to_degrees().to_bits()
        );
        assert_eq!(
            nested(&fields[0].1),
            [(1, Value::Varint(8)), (2, Value::Varint(500_000_000))]
        );
        assert_eq!(fields.len(), 1 + CHANNELS.len() + 1);
    }

    #[test]
    fn two_writes_are_byte_identical() {
        let dir = scratch_dir("mcap_determinism");
        let samples = random_samples(3, 200);
        let (a, b) = (dir.join("a.mcap"), dir.join("b.mcap"));
        write_mcap(&a, &samples, &[]);
        write_mcap(&b, &samples, &[]);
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
    fn too_many_extra_channels_are_an_error() {
        let dir = scratch_dir("mcap_too_many");
        let names: Vec<String> = (0..=crate::physics::sample::N_EXTRA_CHANNELS)
            .map(|k| format!("c{k}"))
            .collect();
        let err = McapTraceWriter::create_with_channels(dir.join("trace.mcap"), &names)
            .expect_err("17 channels");
        assert!(err.to_string().contains("at most 16"), "{err}");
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
