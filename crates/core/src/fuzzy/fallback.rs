//! What an output gives when no rule activates it, and how often that happened in a batch.
//!
//! The policy is data of the output's specification (its `default` and `lock_previous`),
//! which the engine reads: [`NoRuleFired::apply`] writes it, [`NoRuleFired::of`] reads it
//! back. fuzzylite's files give a default value (NaN unless set) and optionally keep the
//! previous value; MATLAB's evalfis gives the midpoint of the output range.

use super::engine::{Engine, OutputSpec, Workspace};
use crate::Error;
use alloc::{format, string::String, vec::Vec};
#[cfg(any(feature = "std", test))]
use alloc::vec;

/// The value of an output that no rule activated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NoRuleFired {
    /// A fixed value (fuzzylite's `default`).
    Default(f64),
    /// The midpoint of the output's range (MATLAB's evalfis).
    Midpoint,
    /// Not a number.
    Nan,
    /// The last finite value the output took (fuzzylite's `lock-previous`); before any, the
    /// default value the output had.
    Previous,
}

impl NoRuleFired {
    /// "midpoint", "nan", "previous", or a number (the default value).
    pub fn parse(text: &str) -> crate::Result<NoRuleFired> {
        let t = text.trim();
        Ok(match t.to_ascii_lowercase().as_str() {
            "midpoint" => NoRuleFired::Midpoint,
            "nan" => NoRuleFired::Nan,
            "previous" => NoRuleFired::Previous,
            _ => match t.parse::<f64>() {
                Ok(v) if v.is_nan() => NoRuleFired::Nan,
                Ok(v) => NoRuleFired::Default(v),
                Err(_) => return Err(Error::new("no_rule_fired", format!("expected 'midpoint', 'nan', 'previous' or a number, got {t:?}"))),
            },
        })
    }

    /// The text [`parse`](Self::parse) reads.
    pub fn to_text(&self) -> String {
        match self {
            NoRuleFired::Default(v) => format!("{v:?}"),
            NoRuleFired::Midpoint => "midpoint".into(),
            NoRuleFired::Nan => "nan".into(),
            NoRuleFired::Previous => "previous".into(),
        }
    }

    /// Write the policy into an output's specification.
    pub fn apply(&self, out: &mut OutputSpec) {
        match *self {
            NoRuleFired::Default(v) => {
                out.default = v;
                out.lock_previous = false;
            }
            NoRuleFired::Midpoint => {
                out.default = 0.5 * (out.min + out.max);
                out.lock_previous = false;
            }
            NoRuleFired::Nan => {
                out.default = f64::NAN;
                out.lock_previous = false;
            }
            NoRuleFired::Previous => out.lock_previous = true,
        }
    }

    /// The policy an output's specification holds. A default equal to the range's midpoint
    /// reads as [`Midpoint`](Self::Midpoint) (the two give the same values).
    pub fn of(out: &OutputSpec) -> NoRuleFired {
        if out.lock_previous {
            NoRuleFired::Previous
        } else if out.default.is_nan() {
            NoRuleFired::Nan
        } else if out.default == 0.5 * (out.min + out.max) {
            NoRuleFired::Midpoint
        } else {
            NoRuleFired::Default(out.default)
        }
    }
}

/// Like [`Engine::evaluate_rows`], and counts per output the rows in which no rule activated
/// it (`counts` has one entry per output; enabled outputs only are counted). In parallel over
/// rows unless an output keeps its previous value; then in order with `ws`, whose previous
/// values carry over from earlier calls.
pub fn evaluate_rows_counting(engine: &Engine, x: &[f64], out: &mut [f64], counts: &mut [u64], ws: &mut Workspace) -> crate::Result<()> {
    let (ni, no) = (engine.n_inputs(), engine.n_outputs());
    if counts.len() != no {
        return Err(Error::new("counts", format!("expected room for {no} counts, got {}", counts.len())));
    }
    counts.iter_mut().for_each(|c| *c = 0);
    if no == 0 {
        return Ok(());
    }
    let n = out.len() / no;
    if x.len() != n * ni || out.len() != n * no {
        return Err(Error::new("x", format!("expected {n} x {ni} inputs and {n} x {no} outputs, got {} and {}", x.len(), out.len())));
    }
    let enabled: Vec<bool> = engine.spec().outputs.iter().map(|o| o.enabled).collect();
    let tally = |ws: &Workspace, c: &mut [u64]| {
        for (o, k) in c.iter_mut().enumerate() {
            if enabled[o] && !ws.activated(o) {
                *k += 1;
            }
        }
    };
    #[cfg(feature = "std")]
    if !engine.is_stateful() && n >= 64 && ni > 0 {
        use rayon::prelude::*;
        let total = out
            .par_chunks_mut(no)
            .zip(x.par_chunks(ni))
            .with_min_len(256)
            .try_fold(
                || (engine.workspace(), vec![0u64; no]),
                |(mut ws, mut c), (o, xi)| {
                    engine.evaluate(xi, o, &mut ws)?;
                    tally(&ws, &mut c);
                    Ok::<_, Error>((ws, c))
                },
            )
            .map(|r| r.map(|(_, c)| c))
            .try_reduce(|| vec![0u64; no], |mut a, b| {
                a.iter_mut().zip(&b).for_each(|(a, b)| *a += b);
                Ok(a)
            })?;
        counts.copy_from_slice(&total);
        return Ok(());
    }
    for k in 0..n {
        engine.evaluate(&x[k * ni..(k + 1) * ni], &mut out[k * no..(k + 1) * no], ws)?;
        tally(ws, counts);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy::defuzzifier::{Defuzzifier, WeightedKind};
    use crate::fuzzy::engine::{Activation, EngineSpec, InputSpec, RuleBlockSpec, TermSpec};

    fn spec() -> EngineSpec {
        let input = InputSpec::new("x", 0.0, 1.0, vec![TermSpec::new("low", "Triangle", &[0.0, 0.25, 0.5])]);
        let output = OutputSpec::new("y", 2.0, 4.0, Defuzzifier::WeightedAverage(WeightedKind::TakagiSugeno), None, vec![TermSpec::new("c", "Constant", &[3.5])]);
        let block = RuleBlockSpec { name: String::new(), enabled: true, conjunction: None, disjunction: None, implication: None, activation: Activation::General, rules: vec![String::from("if x is low then y is c")] };
        EngineSpec { name: String::new(), inputs: vec![input], outputs: vec![output], blocks: vec![block], firing_threshold: 0.0, remainder: Default::default(), hedges: Vec::new() }
    }

    fn with(policy: NoRuleFired) -> Engine {
        let mut s = spec();
        policy.apply(&mut s.outputs[0]);
        Engine::new(s).unwrap()
    }

    #[test]
    fn policies_give_their_values_and_read_back() {
        // x = 0.75: no rule fires
        let x = [0.25, 0.75, 0.75];
        for (p, want) in [(NoRuleFired::Default(-1.0), -1.0), (NoRuleFired::Midpoint, 3.0), (NoRuleFired::Previous, 3.5)] {
            let e = with(p);
            let mut out = [0.0; 3];
            let mut counts = [0u64];
            evaluate_rows_counting(&e, &x, &mut out, &mut counts, &mut e.workspace()).unwrap();
            assert_eq!(out, [3.5, want, want], "{p:?}");
            assert_eq!(counts, [2]);
            assert_eq!(NoRuleFired::of(&e.spec().outputs[0]), p);
        }
        let e = with(NoRuleFired::Nan);
        let mut out = [0.0; 3];
        let mut counts = [9u64];
        evaluate_rows_counting(&e, &x, &mut out, &mut counts, &mut e.workspace()).unwrap();
        assert!(out[1].is_nan() && counts == [2]);
        for t in ["midpoint", "NaN", "previous", "0.25", "-3"] {
            let p = NoRuleFired::parse(t).unwrap();
            assert_eq!(NoRuleFired::parse(&p.to_text()).unwrap(), p, "{t}");
        }
        assert!(NoRuleFired::parse("sometimes").unwrap_err().to_string().starts_with("no_rule_fired: expected"));
    }

    #[test]
    fn parallel_counts_equal_sequential_counts() {
        let e = with(NoRuleFired::Midpoint);
        let n = 5000;
        let x: Vec<f64> = (0..n).map(|i| i as f64 / (n - 1) as f64).collect();
        let mut out = vec![0.0; n];
        let mut counts = [0u64];
        evaluate_rows_counting(&e, &x, &mut out, &mut counts, &mut e.workspace()).unwrap();
        // low fires on (0, 0.5): the others fall back
        let want = x.iter().filter(|&&v| !(v > 0.0 && v < 0.5)).count() as u64;
        assert_eq!(counts[0], want);
        let mut plain = vec![0.0; n];
        e.evaluate_rows(&x, &mut plain).unwrap();
        assert_eq!(out, plain);
        assert!(evaluate_rows_counting(&e, &x, &mut out, &mut [0u64; 2], &mut e.workspace()).unwrap_err().to_string().starts_with("counts:"));
    }
}
