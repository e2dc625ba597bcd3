//! Rule activation: each rule's antecedent degree from the membership cache (a fold for
//! plain conjunctions, a postfix program otherwise), the blocks' activation methods, and the
//! firing of consequents into the output accumulators.

use super::evaluate::Workspace;
use super::spec::Activation;
use super::Engine;
use crate::fuzzy::hedge::Hedge;
use crate::fuzzy::rule::{Op, VarRef};
use crate::fuzzy::{SNorm, TNorm};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use num_traits::Float;

#[derive(Clone, Copy, Debug)]
pub(super) struct Act {
    pub(super) out: usize,
    pub(super) term: usize,
    pub(super) degree: f64,
    /// The block that fired it (whose implication shapes its set).
    pub(super) block: usize,
}

impl Engine {
    pub(super) fn antecedent(&self, r: usize, conj: Option<&TNorm>, disj: Option<&SNorm>, ws: &mut Workspace) -> f64 {
        if let Some(slots) = &self.conj[r] {
            let mut v = ws.mu[slots[0]];
            let mut nan = v.is_nan();
            if slots.len() > 1 {
                let t = conj.unwrap_or(&TNorm::Minimum); // checked at construction
                for &s in &slots[1..] {
                    let m = ws.mu[s];
                    nan |= m.is_nan();
                    v = t.apply(v, m);
                }
            }
            return if nan { f64::NAN } else { self.rules[r].weight * v };
        }
        self.antecedent_program(r, conj, disj, ws)
    }

    fn antecedent_program(&self, r: usize, conj: Option<&TNorm>, disj: Option<&SNorm>, ws: &mut Workspace) -> f64 {
        let rule = &self.rules[r];
        let slots = &self.slots[r];
        let mut sp = 0usize;
        for op in &rule.antecedent {
            match *op {
                Op::Prop(p) => {
                    let prop = &rule.propositions[p as usize];
                    let s = slots[p as usize];
                    let mut v = match prop.var {
                        VarRef::Input(i) if !self.inputs[i].enabled => 0.0,
                        VarRef::Output(o) if !self.outputs[o].enabled => 0.0,
                        _ if s == usize::MAX => f64::NAN, // `any`: hedges give 1
                        VarRef::Input(_) => ws.mu[s],
                        VarRef::Output(_) => ws.acc[s],
                    };
                    for h in prop.hedges.iter().rev() {
                        v = h.apply(v);
                    }
                    ws.stack[sp] = v;
                    sp += 1;
                }
                Op::Not => {
                    let v = ws.stack[sp - 1];
                    ws.stack[sp - 1] = Hedge::Not.apply(v);
                }
                Op::And | Op::Or => {
                    let (a, b) = (ws.stack[sp - 2], ws.stack[sp - 1]);
                    sp -= 1;
                    ws.stack[sp - 1] = if a.is_nan() || b.is_nan() {
                        f64::NAN
                    } else if *op == Op::And {
                        conj.map_or(f64::NAN, |t| t.apply(a, b))
                    } else {
                        disj.map_or(f64::NAN, |s| s.apply(a, b))
                    };
                }
            }
        }
        rule.weight * ws.stack[0]
    }

    /// Fire rule `r` with `degree` into its consequents; `DETAIL` records the degree per rule.
    #[inline]
    fn fire<const DETAIL: bool>(&self, r: usize, degree: f64, block: usize, ws: &mut Workspace) {
        if !(degree > 0.0 && degree >= self.spec.firing_threshold) {
            return;
        }
        if DETAIL {
            ws.fired[r] = degree;
        }
        for c in &self.rules[r].consequents {
            let out = &self.outputs[c.output];
            if !out.enabled {
                continue;
            }
            let mut d = degree;
            for h in c.hedges.iter().rev() {
                d = h.apply(d);
            }
            let slot = out.acc + c.term;
            ws.acc[slot] = match &out.aggregation {
                Some(s) if ws.hits[slot] > 0 => s.apply(ws.acc[slot], d),
                Some(_) => d,
                None => ws.acc[slot] + d,
            };
            ws.hits[slot] += 1;
            ws.count[c.output] += 1;
            if self.needs_acts {
                ws.acts.push(Act { out: c.output, term: c.term, degree: d, block });
            }
        }
    }

    pub(super) fn activate_blocks<const DETAIL: bool>(&self, ws: &mut Workspace) {
        if DETAIL {
            ws.fired.iter_mut().for_each(|v| *v = 0.0);
        }
        ws.acc.iter_mut().for_each(|v| *v = 0.0);
        ws.hits.iter_mut().for_each(|v| *v = 0);
        ws.count.iter_mut().for_each(|v| *v = 0);
        ws.acts.clear();
        for &bi in &self.order {
            let b = &self.blocks[bi];
            if !b.enabled {
                continue;
            }
            match b.activation {
                Activation::General => {
                    for &r in &b.rules {
                        let d = self.antecedent(r, b.conjunction.as_ref(), b.disjunction.as_ref(), ws);
                        ws.degrees[r] = d;
                        self.fire::<DETAIL>(r, d, bi, ws);
                    }
                }
                act => {
                    for &r in &b.rules {
                        ws.degrees[r] = self.antecedent(r, b.conjunction.as_ref(), b.disjunction.as_ref(), ws);
                        ws.picked[r] = false;
                    }
                    let positive = |d: f64| d > 0.0;
                    match act {
                        Activation::Proportional => {
                            let sum: f64 = b.rules.iter().map(|&r| ws.degrees[r]).filter(|d| positive(*d)).sum();
                            for &r in &b.rules {
                                let d = ws.degrees[r];
                                if positive(d) {
                                    self.fire::<DETAIL>(r, d / sum, bi, ws);
                                }
                            }
                        }
                        Activation::First { n, threshold } | Activation::Last { n, threshold } => {
                            let mut fired = 0;
                            let first = matches!(act, Activation::First { .. });
                            for k in 0..b.rules.len() {
                                let r = if first { b.rules[k] } else { b.rules[b.rules.len() - 1 - k] };
                                let d = ws.degrees[r];
                                if fired < n && positive(d) && d >= threshold {
                                    self.fire::<DETAIL>(r, d, bi, ws);
                                    fired += 1;
                                }
                            }
                        }
                        Activation::Highest(n) | Activation::Lowest(n) => {
                            let hi = matches!(act, Activation::Highest(_));
                            for _ in 0..n {
                                let mut best: Option<usize> = None;
                                for &r in &b.rules {
                                    let d = ws.degrees[r];
                                    if ws.picked[r] || !positive(d) {
                                        continue;
                                    }
                                    if best.is_none_or(|q| if hi { d > ws.degrees[q] } else { d < ws.degrees[q] }) {
                                        best = Some(r);
                                    }
                                }
                                let Some(r) = best else { break };
                                ws.picked[r] = true;
                                self.fire::<DETAIL>(r, ws.degrees[r], bi, ws);
                            }
                        }
                        Activation::Threshold(c, v) => {
                            for &r in &b.rules {
                                let d = ws.degrees[r];
                                if c.holds(d, v) {
                                    self.fire::<DETAIL>(r, d, bi, ws);
                                }
                            }
                        }
                        Activation::General => unreachable!(),
                    }
                }
            }
        }
    }

}
