//! The paper's closed loop through the core's `simulate` (logs and monitors included), timed
//! like benchmarks/c/paper_loop.c: `cargo run --release -p adaptfuzz-core --example paper_loop -- REPS`
//! prints the median and the best ns per control step over REPS runs, then a hash of the bits of
//! every log of the last run (equal hashes: bit-identical runs). A second argument thins the
//! Theta-hat log (`Settings::theta_every`).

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
    let mut times = Vec::with_capacity(reps);
    let mut last = None;
    for _ in 0..reps {
        let mut ctl = controller.clone();
        let t0 = Instant::now();
        let (logs, _) = simulate(&plant, &mut ctl, &reference, &disturbance, &X0, &settings, &Sensor::default(), &Actuator::default()).unwrap();
        times.push(t0.elapsed().as_secs_f64() * 1e9 / n);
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
    times.sort_by(f64::total_cmp);
    println!("{:.2} {:.2} {hash:016x}", times[reps / 2], times[0]);
}
