//! The extension's allocator: the system allocator, except that large blocks freed are kept (up
//! to [`CAP`] bytes) and handed out again to the next request of about their size.
//!
//! A run's logs are a few large vectors (a paper run's Theta-hat log is 4 MB), allocated in the
//! core's batch threads and freed in whatever thread drops the numpy arrays that own them. From
//! the system allocator each would be fresh memory: mapped anew, first touched page by page (a
//! page fault per 4 KiB) and unmapped when freed, which in a multi-threaded process also
//! interrupts every other core to flush its TLB. Runs of one batch have logs of the same sizes,
//! so a freed block is the next run's block, its pages already mapped.
//!
//! Small blocks, and blocks that do not fit in the cache, go to the system allocator as they
//! are. The kept blocks are memory that the process holds without using it:
//! `_core.release_memory` gives them back, and `simulate_many` calls it when it is done. The
//! lock is only tried, never waited for: under contention, or in a child process forked while
//! another thread held it, a request simply goes to the system allocator.

use pyo3::prelude::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::Mutex;

/// Blocks from this size up are kept when freed.
const LARGE: usize = 128 * 1024;
/// At most this many bytes are kept (a batch's chunk of full paper runs on two cores, 32 runs
/// of 5.8 MB, fits with room to spare).
const CAP: usize = 512 << 20;
/// At most this many blocks are kept.
const SLOTS: usize = 2048;
/// The system allocator's own alignment (malloc's): kept blocks serve requests up to it.
const MALLOC_ALIGN: usize = 16;

struct Kept {
    /// (address, usable size) of each kept block, the first `len` in use.
    blocks: [(usize, usize); SLOTS],
    len: usize,
    bytes: usize,
}

pub struct LogAllocator {
    kept: Mutex<Kept>,
}

#[global_allocator]
static ALLOCATOR: LogAllocator = LogAllocator { kept: Mutex::new(Kept { blocks: [(0, 0); SLOTS], len: 0, bytes: 0 }) };

fn cached(layout: Layout) -> bool {
    layout.size() >= LARGE && layout.align() <= MALLOC_ALIGN
}

impl LogAllocator {
    /// A kept block of at least `size` bytes and at most a quarter more (the smallest such), if any.
    fn take(&self, size: usize) -> Option<*mut u8> {
        let mut k = self.kept.try_lock().ok()?;
        let limit = size + size / 4;
        let mut best: Option<usize> = None;
        for (i, &(_, s)) in k.blocks[..k.len].iter().enumerate() {
            if s >= size && s <= limit && best.is_none_or(|b| s < k.blocks[b].1) {
                best = Some(i);
            }
        }
        let i = best?;
        let (addr, s) = k.blocks[i];
        let last = k.len - 1;
        k.blocks[i] = k.blocks[last];
        k.len = last;
        k.bytes -= s;
        Some(addr as *mut u8)
    }

    /// Give every kept block back to the system allocator; returns the bytes released (0 when the
    /// cache is busy).
    fn release(&self) -> usize {
        let Ok(mut k) = self.kept.try_lock() else { return 0 };
        let bytes = k.bytes;
        for &(addr, size) in &k.blocks[..k.len] {
            // SAFETY: a kept block came from the system allocator with malloc's alignment
            unsafe { System.dealloc(addr as *mut u8, Layout::from_size_align_unchecked(size, MALLOC_ALIGN)) };
        }
        k.len = 0;
        k.bytes = 0;
        bytes
    }

    /// Keep a freed block; false when the cache is full (or busy).
    fn keep(&self, ptr: *mut u8, size: usize) -> bool {
        let Ok(mut k) = self.kept.try_lock() else { return false };
        if k.len == SLOTS || k.bytes + size > CAP {
            return false;
        }
        let n = k.len;
        k.blocks[n] = (ptr as usize, size);
        k.len = n + 1;
        k.bytes += size;
        true
    }
}

unsafe impl GlobalAlloc for LogAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if cached(layout) {
            if let Some(p) = self.take(layout.size()) {
                return p;
            }
        }
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if cached(layout) {
            if let Some(p) = self.take(layout.size()) {
                unsafe { p.write_bytes(0, layout.size()) };
                return p;
            }
        }
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // every block of at most malloc's alignment came from malloc (kept or not), so it may be
        // kept under the size it was asked for, whatever its true size
        if cached(layout) && self.keep(ptr, layout.size()) {
            return;
        }
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // a kept block is a malloc block: the system allocator resizes it as its own
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Give the freed large blocks that the extension keeps for reuse back to the system; returns
/// how many bytes that was.
#[pyfunction]
fn release_memory() -> usize {
    ALLOCATOR.release()
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(release_memory, m)?)?;
    Ok(())
}
