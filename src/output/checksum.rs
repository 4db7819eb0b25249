//! The checksum of the manifests: XXH64 (seed 0), written here from its published
//! description, fed while a file is written so that no output is read back to be summed.
//!
//! It detects truncated, damaged or replaced files, not tampering (it is not a cryptographic
//! hash). Streaming: [`Xxh64::update`] takes the bytes in any pieces and gives the hash of their
//! concatenation.

use std::io::Read;
use std::path::Path;

const P1: u64 = 0x9E37_79B1_85EB_CA87;
const P2: u64 = 0xC2B2_AE3D_27D4_EB4F;
const P3: u64 = 0x1656_67B1_9E37_79F9;
const P4: u64 = 0x85EB_CA77_C2B2_AE63;
const P5: u64 = 0x27D4_EB2F_1656_67C5;

/// The size and XXH64 of a file's bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FileSum {
    pub bytes: u64,
    pub xxh64: u64,
}

impl FileSum {
    /// The hash as 16 lower-case hex digits (the manifests' form).
    pub fn hex(&self) -> String {
        format!("{:016x}", self.xxh64)
    }
}

/// A streaming XXH64 hasher with seed 0.
#[derive(Debug, Clone)]
pub struct Xxh64 {
    v: [u64; 4],
    total: u64,
    buf: [u8; 32],
    buffered: usize,
}

impl Default for Xxh64 {
    fn default() -> Self {
        Xxh64 {
            v: [P1.wrapping_add(P2), P2, 0, 0u64.wrapping_sub(P1)],
            total: 0,
            buf: [0; 32],
            buffered: 0,
        }
    }
}

fn round(acc: u64, input: u64) -> u64 {
    acc.wrapping_add(input.wrapping_mul(P2))
        .rotate_left(31)
        .wrapping_mul(P1)
}

fn merge_round(acc: u64, v: u64) -> u64 {
    (acc ^ round(0, v)).wrapping_mul(P1).wrapping_add(P4)
}

fn u64_at(b: &[u8], i: usize) -> u64 {
    let mut w = [0u8; 8];
    w.copy_from_slice(&b[i..i + 8]);
    u64::from_le_bytes(w)
}

impl Xxh64 {
    /// A hasher of no bytes yet.
    pub fn new() -> Self {
        Self::default()
    }

    fn stripe(v: &mut [u64; 4], s: &[u8]) {
        for (k, lane) in v.iter_mut().enumerate() {
            *lane = round(*lane, u64_at(s, 8 * k));
        }
    }

    /// Adds `data` after the bytes so far.
    pub fn update(&mut self, mut data: &[u8]) {
        self.total += data.len() as u64;
        if self.buffered > 0 {
            let take = (32 - self.buffered).min(data.len());
            self.buf[self.buffered..self.buffered + take].copy_from_slice(&data[..take]);
            self.buffered += take;
            data = &data[take..];
            if self.buffered < 32 {
                return;
            }
            let buf = self.buf;
            Self::stripe(&mut self.v, &buf);
            self.buffered = 0;
        }
        let mut chunks = data.chunks_exact(32);
        for s in &mut chunks {
            Self::stripe(&mut self.v, s);
        }
        let rest = chunks.remainder();
        self.buf[..rest.len()].copy_from_slice(rest);
        self.buffered = rest.len();
    }

    /// The hash and byte count of everything added.
    pub fn sum(&self) -> FileSum {
        let [v1, v2, v3, v4] = self.v;
        let mut h = if self.total >= 32 {
            let h = v1
                .rotate_left(1)
                .wrapping_add(v2.rotate_left(7))
                .wrapping_add(v3.rotate_left(12))
                .wrapping_add(v4.rotate_left(18));
            [v1, v2, v3, v4].into_iter().fold(h, merge_round)
        } else {
            P5
        };
        h = h.wrapping_add(self.total);
        let tail = &self.buf[..self.buffered];
        let mut i = 0;
        while i + 8 <= tail.len() {
            h ^= round(0, u64_at(tail, i));
            h = h.rotate_left(27).wrapping_mul(P1).wrapping_add(P4);
            i += 8;
        }
        if i + 4 <= tail.len() {
            let mut w = [0u8; 4];
            w.copy_from_slice(&tail[i..i + 4]);
            h ^= u64::from(u32::from_le_bytes(w)).wrapping_mul(P1);
            h = h.rotate_left(23).wrapping_mul(P2).wrapping_add(P3);
            i += 4;
        }
        for &b in &tail[i..] {
            h ^= u64::from(b).wrapping_mul(P5);
            h = h.rotate_left(11).wrapping_mul(P1);
        }
        h ^= h >> 33;
        h = h.wrapping_mul(P2);
        h ^= h >> 29;
        h = h.wrapping_mul(P3);
        h ^= h >> 32;
        FileSum {
            bytes: self.total,
            xxh64: h,
        }
    }
}

/// The sum of `bytes`.
pub fn sum_of(bytes: &[u8]) -> FileSum {
    let mut h = Xxh64::new();
    h.update(bytes);
    h.sum()
}

/// The sum of the file at `path`, read in pieces (for verifying, never for writing).
pub fn sum_file(path: &Path) -> std::io::Result<FileSum> {
    let mut f = std::fs::File::open(path)?;
    let mut h = Xxh64::new();
    let mut buf = vec![0u8; 1 << 16];
    loop {
        let n = f.read(&mut buf)?;
        if n == 0 {
            return Ok(h.sum());
        }
        h.update(&buf[..n]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn published_test_values() {
        assert_eq!(sum_of(b"").xxh64, 0xEF46_DB37_51D8_E999);
        assert_eq!(sum_of(b"a").xxh64, 0xD24E_C4F1_A98C_6E5B);
        assert_eq!(sum_of(b"abc").xxh64, 0x44BC_2CF5_AD77_0999);
        assert_eq!(sum_of(b"abc").bytes, 3);
    }

    #[test]
    fn any_split_gives_the_hash_of_the_whole() {
        let data: Vec<u8> = (0..1000u32).map(|i| (i * 7 + i / 13) as u8).collect();
        let whole = sum_of(&data);
        for split in [1, 3, 8, 31, 32, 33, 64, 100, 999] {
            let mut h = Xxh64::new();
            for piece in data.chunks(split) {
                h.update(piece);
            }
            assert_eq!(h.sum(), whole, "pieces of {split}");
        }
        let mut other = data.clone();
        other[500] ^= 1;
        assert_ne!(sum_of(&other), whole);
        assert_ne!(sum_of(&data[..999]).xxh64, whole.xxh64);
    }
}
