//! A small MCAP writer (format of mcap.dev/spec, version 0) for what `trace.mcap` needs: schemas
//! and channels up front, messages in time order, chunks, message indexes, and a summary
//! section with schemas, channels, statistics and chunk indexes (the layout Foxglove and the
//! `mcap` crate's reader seek with).
//!
//! Why not the `mcap` crate's writer: it hands its output one small write per record field
//! (seven per message). Here a chunk is assembled in memory and the whole file is built in
//! memory and handed to the output in one write.
//!
//! Chunks are stored uncompressed (compression `""`, which every MCAP reader takes). The
//! doubles of a trace compress poorly: zstd gave 1.70:1 at level 1, 1.53:1 at -3 and 1.36:1 at
//! its fast level -7, and at -7 it still cost about 11% of the CPU time of a traced campaign
//! (the 1,000-case sweep, whole process, pairs against uncompressed chunks), more than the
//! about 40% larger trace.mcap costs to write; lz4 compressed no better than zstd -3 and no faster.
//!
//! Records: opcode (1 byte), content length (u64), content; integers little-endian, strings and
//! byte arrays with a u32 length, maps with a u32 byte length. CRCs are CRC-32 (IEEE).

use super::buffers;

/// The MCAP magic, at both ends of the file.
const MAGIC: &[u8] = b"\x89MCAP0\r\n";

mod op {
    pub const HEADER: u8 = 0x01;
    pub const FOOTER: u8 = 0x02;
    pub const SCHEMA: u8 = 0x03;
    pub const CHANNEL: u8 = 0x04;
    pub const MESSAGE: u8 = 0x05;
    pub const CHUNK: u8 = 0x06;
    pub const MESSAGE_INDEX: u8 = 0x07;
    pub const CHUNK_INDEX: u8 = 0x08;
    pub const STATISTICS: u8 = 0x0B;
    pub const SUMMARY_OFFSET: u8 = 0x0E;
    pub const DATA_END: u8 = 0x0F;
}

/// Uncompressed chunk size [bytes] after which a chunk is closed.
const CHUNK_SIZE: usize = 4 << 20;

fn put_u16(out: &mut Vec<u8>, v: u16) {
    out.extend_from_slice(&v.to_le_bytes());
}
fn put_u32(out: &mut Vec<u8>, v: u32) {
    out.extend_from_slice(&v.to_le_bytes());
}
fn put_u64(out: &mut Vec<u8>, v: u64) {
    out.extend_from_slice(&v.to_le_bytes());
}
fn put_str(out: &mut Vec<u8>, s: &[u8]) {
    put_u32(out, s.len() as u32);
    out.extend_from_slice(s);
}

/// Append a record whose content `body` writes; the length is patched in afterwards.
fn record(out: &mut Vec<u8>, opcode: u8, body: impl FnOnce(&mut Vec<u8>)) {
    out.push(opcode);
    let at = out.len();
    put_u64(out, 0);
    body(out);
    let len = (out.len() - at - 8) as u64;
    out[at..at + 8].copy_from_slice(&len.to_le_bytes());
}

/// Append a map or array whose entries `body` writes, prefixed with its u32 byte length.
fn sized(out: &mut Vec<u8>, body: impl FnOnce(&mut Vec<u8>)) {
    let at = out.len();
    put_u32(out, 0);
    body(out);
    let len = (out.len() - at - 4) as u32;
    out[at..at + 4].copy_from_slice(&len.to_le_bytes());
}

struct Schema {
    id: u16,
    name: String,
    encoding: String,
    data: Vec<u8>,
}

struct Channel {
    id: u16,
    schema_id: u16,
    topic: String,
    message_encoding: String,
}

/// A chunk index entry (summary section).
struct ChunkIndex {
    start: u64,
    end: u64,
    offset: u64,
    length: u64,
    message_index_offsets: Vec<(u16, u64)>,
    message_index_length: u64,
    compressed_size: u64,
    uncompressed_size: u64,
}

/// An MCAP file being written into memory; [`finish`](Self::finish) returns its bytes.
pub struct McapFile {
    out: Vec<u8>,
    schemas: Vec<Schema>,
    channels: Vec<Channel>,
    /// The open chunk's records, uncompressed.
    chunk: Vec<u8>,
    chunk_bounds: Option<(u64, u64)>,
    /// Per channel (index = id - 1): (log time, offset in the chunk) of the open chunk.
    indexes: Vec<Vec<(u64, u64)>>,
    chunk_indexes: Vec<ChunkIndex>,
    message_counts: Vec<u64>,
    bounds: Option<(u64, u64)>,
}

impl McapFile {
    /// A file with its magic and header record; `library` names the writer.
    pub fn new(library: &str, capacity: usize) -> Self {
        let mut out = buffers::take(capacity);
        out.extend_from_slice(MAGIC);
        record(&mut out, op::HEADER, |o| {
            put_str(o, b"");
            put_str(o, library.as_bytes());
        });
        McapFile {
            out,
            schemas: Vec::new(),
            channels: Vec::new(),
            chunk: buffers::take(capacity),
            chunk_bounds: None,
            indexes: Vec::new(),
            chunk_indexes: Vec::new(),
            message_counts: Vec::new(),
            bounds: None,
        }
    }

    /// Add a schema (before any message); returns its id (1, 2, ...).
    pub fn add_schema(&mut self, name: &str, encoding: &str, data: Vec<u8>) -> u16 {
        let schema = Schema {
            id: self.schemas.len() as u16 + 1,
            name: name.to_string(),
            encoding: encoding.to_string(),
            data,
        };
        write_schema(&mut self.out, &schema);
        self.schemas.push(schema);
        self.schemas.len() as u16
    }

    /// Add a channel of schema `schema_id` (before any message); returns its id (1, 2, ...).
    pub fn add_channel(&mut self, schema_id: u16, topic: &str, message_encoding: &str) -> u16 {
        let channel = Channel {
            id: self.channels.len() as u16 + 1,
            schema_id,
            topic: topic.to_string(),
            message_encoding: message_encoding.to_string(),
        };
        write_channel(&mut self.out, &channel);
        self.channels.push(channel);
        self.indexes.push(Vec::new());
        self.message_counts.push(0);
        self.channels.len() as u16
    }

    /// Append a message on `channel_id` (an id [`add_channel`](Self::add_channel) returned);
    /// log time = publish time = `time_ns`. Closes the chunk when it reaches its size.
    pub fn write_message(
        &mut self,
        channel_id: u16,
        sequence: u32,
        time_ns: u64,
        data: &[u8],
    ) -> std::io::Result<()> {
        let k = usize::from(channel_id)
            .checked_sub(1)
            .filter(|&k| k < self.channels.len())
            .ok_or_else(|| std::io::Error::other(format!("unknown channel id {channel_id}")))?;
        self.indexes[k].push((time_ns, self.chunk.len() as u64));
        self.message_counts[k] += 1;
        let widen = |b: Option<(u64, u64)>| match b {
            None => Some((time_ns, time_ns)),
            Some((s, e)) => Some((s.min(time_ns), e.max(time_ns))),
        };
        self.chunk_bounds = widen(self.chunk_bounds);
        self.bounds = widen(self.bounds);
        let c = &mut self.chunk;
        c.push(op::MESSAGE);
        put_u64(c, (2 + 4 + 8 + 8 + data.len()) as u64);
        put_u16(c, channel_id);
        put_u32(c, sequence);
        put_u64(c, time_ns);
        put_u64(c, time_ns);
        c.extend_from_slice(data);
        if self.chunk.len() >= CHUNK_SIZE {
            self.close_chunk()?;
        }
        Ok(())
    }

    /// Write the open chunk and its message indexes.
    fn close_chunk(&mut self) -> std::io::Result<()> {
        let Some((start, end)) = self.chunk_bounds.take() else {
            return Ok(());
        };
        let offset = self.out.len() as u64;
        let crc = crc32fast::hash(&self.chunk);
        let uncompressed_size = self.chunk.len() as u64;
        let out = &mut self.out;
        out.push(op::CHUNK);
        let len_at = out.len();
        put_u64(out, 0);
        put_u64(out, start);
        put_u64(out, end);
        put_u64(out, uncompressed_size);
        put_u32(out, crc);
        put_str(out, b"");
        let compressed_size = uncompressed_size;
        put_u64(out, compressed_size);
        out.extend_from_slice(&self.chunk);
        let length = (out.len() - len_at - 8) as u64;
        out[len_at..len_at + 8].copy_from_slice(&length.to_le_bytes());
        let length = length + 9;

        let index_start = out.len() as u64;
        let mut message_index_offsets = Vec::new();
        for (entries, channel) in self.indexes.iter_mut().zip(&self.channels) {
            if entries.is_empty() {
                continue;
            }
            message_index_offsets.push((channel.id, out.len() as u64));
            record(out, op::MESSAGE_INDEX, |o| {
                put_u16(o, channel.id);
                sized(o, |o| {
                    for &(t, at) in entries.iter() {
                        put_u64(o, t);
                        put_u64(o, at);
                    }
                });
            });
            entries.clear();
        }
        self.chunk_indexes.push(ChunkIndex {
            start,
            end,
            offset,
            length,
            message_index_offsets,
            message_index_length: out.len() as u64 - index_start,
            compressed_size,
            uncompressed_size,
        });
        self.chunk.clear();
        Ok(())
    }

    /// Close the last chunk, write the data end, the summary section, the summary offsets and
    /// the footer; returns the file's bytes.
    pub fn finish(mut self) -> std::io::Result<Vec<u8>> {
        self.close_chunk()?;
        let data_crc = crc32fast::hash(&self.out);
        let out = &mut self.out;
        record(out, op::DATA_END, |o| put_u32(o, data_crc));

        let summary_start = out.len() as u64;
        let mut groups: Vec<(u8, u64, u64)> = Vec::new();
        let mut group = |out: &mut Vec<u8>, opcode: u8, write: &mut dyn FnMut(&mut Vec<u8>)| {
            let start = out.len() as u64;
            write(out);
            groups.push((opcode, start, out.len() as u64 - start));
        };
        group(out, op::SCHEMA, &mut |o| {
            self.schemas.iter().for_each(|s| write_schema(o, s))
        });
        group(out, op::CHANNEL, &mut |o| {
            self.channels.iter().for_each(|c| write_channel(o, c))
        });
        let (start, end) = self.bounds.unwrap_or((0, 0));
        let (channels, counts, chunks) =
            (&self.channels, &self.message_counts, &self.chunk_indexes);
        let n_schemas = self.schemas.len();
        group(out, op::STATISTICS, &mut |o| {
            record(o, op::STATISTICS, |o| {
                put_u64(o, counts.iter().sum());
                put_u16(o, n_schemas as u16);
                put_u32(o, channels.len() as u32);
                put_u32(o, 0);
                put_u32(o, 0);
                put_u32(o, chunks.len() as u32);
                put_u64(o, start);
                put_u64(o, end);
                sized(o, |o| {
                    for (c, &n) in channels.iter().zip(counts) {
                        put_u16(o, c.id);
                        put_u64(o, n);
                    }
                });
            })
        });
        group(out, op::CHUNK_INDEX, &mut |o| {
            chunks.iter().for_each(|c| write_chunk_index(o, c))
        });
        let summary_offset_start = out.len() as u64;
        for (opcode, start, length) in groups {
            record(out, op::SUMMARY_OFFSET, |o| {
                o.push(opcode);
                put_u64(o, start);
                put_u64(o, length);
            });
        }
        out.push(op::FOOTER);
        put_u64(out, 8 + 8 + 4);
        put_u64(out, summary_start);
        put_u64(out, summary_offset_start);
        let summary_crc = crc32fast::hash(&out[summary_start as usize..]);
        put_u32(out, summary_crc);
        out.extend_from_slice(MAGIC);
        buffers::give(std::mem::take(&mut self.chunk));
        Ok(self.out)
    }
}

fn write_schema(out: &mut Vec<u8>, s: &Schema) {
    record(out, op::SCHEMA, |o| {
        put_u16(o, s.id);
        put_str(o, s.name.as_bytes());
        put_str(o, s.encoding.as_bytes());
        put_str(o, &s.data);
    });
}

fn write_channel(out: &mut Vec<u8>, c: &Channel) {
    record(out, op::CHANNEL, |o| {
        put_u16(o, c.id);
        put_u16(o, c.schema_id);
        put_str(o, c.topic.as_bytes());
        put_str(o, c.message_encoding.as_bytes());
        sized(o, |_| {});
    });
}

fn write_chunk_index(out: &mut Vec<u8>, c: &ChunkIndex) {
    record(out, op::CHUNK_INDEX, |o| {
        put_u64(o, c.start);
        put_u64(o, c.end);
        put_u64(o, c.offset);
        put_u64(o, c.length);
        sized(o, |o| {
            for &(id, at) in &c.message_index_offsets {
                put_u16(o, id);
                put_u64(o, at);
            }
        });
        put_u64(o, c.message_index_length);
        put_str(o, b"");
        put_u64(o, c.compressed_size);
        put_u64(o, c.uncompressed_size);
    });
}

/// The per-channel message counts of a summary, by topic (tests).
#[cfg(test)]
fn counts_by_topic(summary: &mcap::Summary) -> std::collections::BTreeMap<String, u64> {
    let stats = summary.stats.as_ref().expect("statistics");
    stats
        .channel_message_counts
        .iter()
        .map(|(id, n)| (summary.channels[id].topic.clone(), *n))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file of two channels and `n` messages each, read back by the `mcap` crate: messages in
    /// order with their times and data, and a summary whose statistics and chunk indexes agree.
    fn round_trip(n: u32) {
        let mut f = McapFile::new("test", 1024);
        let a = f.add_schema("a.A", "protobuf", vec![1, 2, 3]);
        let b = f.add_schema("b.B", "protobuf", vec![4]);
        let ca = f.add_channel(a, "/a", "protobuf");
        let cb = f.add_channel(b, "/b", "protobuf");
        let payload = |k: u32| {
            (0..(k % 7 + 100))
                .map(|i| (i * k) as u8)
                .collect::<Vec<u8>>()
        };
        for k in 0..n {
            let t = u64::from(k) * 500_000_000;
            f.write_message(ca, k, t, &payload(k)).expect("a");
            f.write_message(cb, k, t, &payload(k + 1)).expect("b");
        }
        assert!(f.write_message(3, 0, 0, &[]).is_err(), "unknown channel");
        let bytes = f.finish().expect("finish");
        let messages: Vec<mcap::Message> = mcap::MessageStream::new(&bytes)
            .expect("stream")
            .map(|m| m.expect("message"))
            .collect();
        assert_eq!(messages.len() as u32, 2 * n);
        for (i, m) in messages.iter().enumerate() {
            let k = i as u32 / 2;
            let (topic, data) = if i % 2 == 0 {
                ("/a", payload(k))
            } else {
                ("/b", payload(k + 1))
            };
            assert_eq!(m.channel.topic, topic);
            assert_eq!(m.sequence, k);
            assert_eq!(m.log_time, u64::from(k) * 500_000_000);
            assert_eq!(m.publish_time, m.log_time);
            assert_eq!(&m.data[..], &data[..]);
        }
        let summary = mcap::Summary::read(&bytes)
            .expect("summary")
            .expect("present");
        let stats = summary.stats.as_ref().expect("statistics");
        assert_eq!(stats.message_count, u64::from(2 * n));
        assert_eq!(stats.channel_count, 2);
        assert_eq!(stats.schema_count, 2);
        assert_eq!(stats.chunk_count as usize, summary.chunk_indexes.len());
        let counts = counts_by_topic(&summary);
        assert_eq!(counts["/a"], u64::from(n));
        assert_eq!(counts["/b"], u64::from(n));
        let mut indexed = 0;
        for chunk in &summary.chunk_indexes {
            assert_eq!(chunk.compression, "");
            let index = summary.read_message_indexes(&bytes, chunk).expect("index");
            for entries in index.values() {
                indexed += entries.len();
            }
            let in_chunk = summary.stream_chunk(&bytes, chunk).expect("chunk").count();
            assert!(in_chunk > 0);
        }
        assert_eq!(indexed as u32, 2 * n);
    }

    #[test]
    fn small_file_reads_back() {
        round_trip(3);
    }

    #[test]
    fn empty_file_reads_back() {
        round_trip(0);
    }

    /// More than one chunk: 2 x 25,000 messages of about 130 bytes exceed the chunk size.
    #[test]
    fn multi_chunk_file_reads_back() {
        round_trip(25_000);
    }
}
