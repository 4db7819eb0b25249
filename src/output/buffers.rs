//! Byte buffers reused across the trace files a thread writes.
//!
//! A trace file is assembled in memory (a few hundred kB per case) and written in one piece. A
//! fresh buffer per file would be a fresh `mmap` of that size, page-faulted in and cleared by the
//! kernel and regrown (copied) while it fills, for every case; a buffer taken from this thread's
//! pool keeps the pages and the capacity of the previous file. The pool holds at most
//! [`POOL_SIZE`] buffers of at most [`MAX_KEPT`] bytes each, so memory stays flat in the number of
//! cases.

use std::cell::RefCell;

/// Buffers kept per thread (a case uses three at once: CSV text, MCAP file, MCAP chunk).
const POOL_SIZE: usize = 4;
/// Largest capacity [bytes] kept for reuse.
const MAX_KEPT: usize = 16 << 20;

thread_local! {
    static POOL: RefCell<Vec<Vec<u8>>> = const { RefCell::new(Vec::new()) };
}

/// An empty buffer, from this thread's pool if it has one, else new with `capacity`.
pub(crate) fn take(capacity: usize) -> Vec<u8> {
    POOL.with(|pool| pool.borrow_mut().pop())
        .unwrap_or_else(|| Vec::with_capacity(capacity))
}

/// Return a buffer to this thread's pool (cleared), or drop it if the pool is full or the buffer
/// is too large to keep.
pub(crate) fn give(mut buffer: Vec<u8>) {
    if buffer.capacity() > MAX_KEPT {
        return;
    }
    buffer.clear();
    POOL.with(|pool| {
        let mut pool = pool.borrow_mut();
        if pool.len() < POOL_SIZE {
            pool.push(buffer);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buffers_come_back_empty_with_their_capacity() {
        let mut b = take(10);
        b.extend_from_slice(&[1; 1000]);
        let capacity = b.capacity();
        give(b);
        let b = take(10);
        assert!(b.is_empty());
        assert_eq!(b.capacity(), capacity);
        give(b);
    }

    #[test]
    fn the_pool_is_bounded() {
        let taken: Vec<Vec<u8>> = (0..POOL_SIZE + 3).map(|_| take(8)).collect();
        taken.into_iter().for_each(give);
        give(Vec::with_capacity(MAX_KEPT + 1));
        let n = POOL.with(|p| p.borrow().len());
        assert!(n <= POOL_SIZE, "{n}");
        assert!(POOL.with(|p| p.borrow().iter().all(|b| b.capacity() <= MAX_KEPT)));
    }
}
