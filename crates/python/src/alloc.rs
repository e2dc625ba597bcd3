//! The extension's allocator: mimalloc instead of the system's.
//!
//! A run's logs are a few large vectors (5.8 MB for a paper run, 4 MB of it the Theta-hat log),
//! allocated in the core's batch threads and freed in whatever thread drops the numpy arrays that
//! own them. glibc hands such blocks out as fresh memory each time (a mapping per block, or a
//! thread arena's heap given back as soon as it empties): every page of every log is faulted in
//! again by every run, and unmapping it interrupts the other cores to flush their TLBs. mimalloc
//! keeps freed memory in its pages for the next allocations of its thread, and gives it back to
//! the system after a short delay rather than at once (measured over 200 full paper runs of
//! `simulate_many` on 2 threads: 0-11 page faults per run against 450-566, 0.2 ms of system time
//! per run against 0.8-1.1). The core crate names no allocator (it is `no_std` + `alloc`): only
//! the extension chooses one.

#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;
