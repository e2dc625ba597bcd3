//! The paper's 2-input, 25-rule singleton system: the fast grid system (GridFls) against the
//! general engine of the same size (25 rules, triangles, weighted average), a Mamdani engine
//! of the same size (centroid, resolution 100), and batch evaluation over rows.

use adaptfuzz_core::fuzzy::defuzzifier::WeightedKind;
use adaptfuzz_core::fuzzy::engine::{Activation, EngineSpec, InputSpec, OutputSpec, RuleBlockSpec, TermSpec};
use adaptfuzz_core::fuzzy::{bridge, rule, Defuzzifier, Engine, SNorm, TNorm};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;

const LABELS: [&str; 5] = ["NL", "NS", "Z", "PS", "PL"];
const TABLE1: &str = "e2\\e1 NL NS Z PS PL\nPL Z PL PL PL PL\nPS NL Z PS PL PL\nZ NL NS Z PS PL\nNS NL NL NS Z PL\nNL NL NL NL NL Z\n";

fn paper_engine(mamdani: bool) -> Engine {
    let input = |name: &str, span: f64| {
        let b: Vec<f64> = (0..5).map(|i| -span + span * 0.5 * i as f64).collect();
        let terms = (0..5).map(|i| TermSpec::new(LABELS[i], "Triangle", &[b[i.saturating_sub(1)], b[i], b[(i + 1).min(4)]])).collect();
        let mut v = InputSpec::new(name, -span, span, terms);
        v.lock_range = true;
        v
    };
    let output = if mamdani {
        let terms = (0..5).map(|i| {
            let c = (i as f64 - 2.0) * 5.0;
            TermSpec::new(LABELS[i], "Triangle", &[(c - 5.0).max(-10.0), c, (c + 5.0).min(10.0)])
        });
        OutputSpec::new("u", -10.0, 10.0, Defuzzifier::Centroid(100), Some(SNorm::Maximum), terms.collect())
    } else {
        let terms = (0..5).map(|i| TermSpec::new(LABELS[i], "Constant", &[(i as f64 - 2.0) * 5.0]));
        OutputSpec::new("u", -10.0, 10.0, Defuzzifier::WeightedAverage(WeightedKind::TakagiSugeno), None, terms.collect())
    };
    let rules = rule::table_rules(TABLE1, "u").unwrap();
    Engine::new(EngineSpec {
        name: "paper".into(),
        inputs: vec![input("e1", 0.5), input("e2", 2.0)],
        outputs: vec![output],
        blocks: vec![RuleBlockSpec {
            name: String::new(),
            enabled: true,
            conjunction: Some(TNorm::AlgebraicProduct),
            disjunction: None,
            implication: Some(TNorm::Minimum),
            activation: Activation::General,
            rules,
        }],
        firing_threshold: 0.0,
        remainder: Default::default(),
        hedges: Vec::new(),
    })
    .unwrap()
}

fn inputs(n: usize) -> Vec<f64> {
    let mut s = 12345u64;
    let mut next = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..n).flat_map(|_| [0.5 * next(), 2.0 * next()]).collect()
}

fn bench(c: &mut Criterion) {
    let general = paper_engine(false);
    let mamdani = paper_engine(true);
    let (grid, theta) = bridge::to_grid(&general).unwrap();
    let xs = inputs(1024);
    let mut g = c.benchmark_group("paper_25_rules");
    g.throughput(Throughput::Elements(1));
    let mut k = 0usize;
    g.bench_function("grid_fls", |b| {
        b.iter(|| {
            k = (k + 2) & 2047;
            black_box(grid.output(black_box(&xs[k..k + 2]), &theta).unwrap())
        })
    });
    let mut ws = general.workspace();
    let mut out = [0.0];
    g.bench_function("general_weighted_average", |b| {
        b.iter(|| {
            k = (k + 2) & 2047;
            general.evaluate(black_box(&xs[k..k + 2]), &mut out, &mut ws).unwrap();
            black_box(out[0])
        })
    });
    let mut wm = mamdani.workspace();
    g.bench_function("general_mamdani_centroid100", |b| {
        b.iter(|| {
            k = (k + 2) & 2047;
            mamdani.evaluate(black_box(&xs[k..k + 2]), &mut out, &mut wm).unwrap();
            black_box(out[0])
        })
    });
    g.finish();

    let n = 100_000;
    let rows = inputs(n);
    let mut ys = vec![0.0; n];
    let mut g = c.benchmark_group("paper_25_rules_batch");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(20);
    g.bench_function("general_rows_rayon", |b| b.iter(|| general.evaluate_rows(black_box(&rows), &mut ys).unwrap()));
    g.bench_function("grid_rows_serial", |b| {
        b.iter(|| {
            for (i, y) in ys.iter_mut().enumerate() {
                *y = grid.output(&rows[2 * i..2 * i + 2], &theta).unwrap();
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
