//! The paper's closed loop through the core's `simulate` (logs and monitors included), timed
//! like benchmarks/c/paper_loop.c: `cargo run --release -p adaptfuzz-core --example paper_loop -- REPS`
//! prints the median and the best ns per control step over REPS runs, in the thread's CPU time
//! (clock_gettime of CLOCK_THREAD_CPUTIME_ID, as the C loop: on a shared machine it leaves out the
//! time other processes held the core; Linux) and in wall time, then a hash of the bits of every
//! log of the last run (equal hashes: bit-identical runs). A second argument thins the Theta-hat
//! log (`Settings::theta_every`).

#[path = "../benches/paper/mod.rs"]
mod paper;

use adaptfuzz_core::sim::{simulate, Actuator, Sensor};
use paper::{paper_controller, paper_setup, X0};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let reps: usize = std::env::args().nth(1).map_or(50, |a| a.parse().expect("REPS must be a whole number"));
    let theta_every: usize = std::env::args().nth(2).map_or(1, |a| a.parse().expect("THETA_EVERY must be a whole number"));
    let (plant, reference, disturbance, mut settings) = paper_setup();
    settings.theta_every = theta_every;
    let controller = paper_controller();
    let n = settings.n_steps() as f64;
    let (mut cpu, mut wall) = (Vec::with_capacity(reps), Vec::with_capacity(reps));
    let mut last = None;
    for _ in 0..reps {
        let mut ctl = controller.clone();
        // the previous run's logs go before this run allocates its own, as the C loop frees
        drop(last.take());
        let (c0, t0) = (cpu_ns(), Instant::now());
        let (logs, _) = simulate(&plant, &mut ctl, &reference, &disturbance, &X0, &settings, &Sensor::default(), &Actuator::default()).unwrap();
        wall.push(t0.elapsed().as_secs_f64() * 1e9 / n);
        cpu.push((cpu_ns() - c0) as f64 / n);
        last = Some(black_box(logs));
    }
    // FNV-1a over the bits of every logged value of the last run
    let logs = last.expect("REPS must be >= 1");
    let mut hash = 0xcbf2_9ce4_8422_2325u64;
    for v in [&logs.t, &logs.x, &logs.x_ref, &logs.e, &logs.u_cmd, &logs.u, &logs.theta, &logs.theta_t, &logs.e1, &logs.v, &logs.regressor] {
        for x in v.iter() {
            hash = (hash ^ x.to_bits()).wrapping_mul(0x100_0000_01b3);
        }
    }
    cpu.sort_by(f64::total_cmp);
    wall.sort_by(f64::total_cmp);
    println!("cpu {:.2} {:.2} wall {:.2} {:.2} {hash:016x}", cpu[reps / 2], cpu[0], wall[reps / 2], wall[0]);
}

#[repr(C)]
struct Timespec {
    tv_sec: i64,
    tv_nsec: i64,
}

extern "C" {
    fn clock_gettime(clock: i32, out: *mut Timespec) -> i32;
}

/// The nanoseconds this thread has run on a CPU (CLOCK_THREAD_CPUTIME_ID of Linux).
fn cpu_ns() -> i64 {
    let mut ts = Timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec into the valid, exclusively borrowed `ts`
    let rc = unsafe { clock_gettime(3, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    ts.tv_sec * 1_000_000_000 + ts.tv_nsec
}
