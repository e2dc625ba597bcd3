//! Time signals: references (with their derivatives, which the tracking error and the
//! Theorem 1 law need) and disturbances.

use alloc::{boxed::Box, vec::Vec};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// A signal of time with analytic derivatives of any order.
#[derive(Clone, Debug, PartialEq)]
pub enum Signal {
    /// A constant value.
    Constant(f64),
    /// offset + amplitude sin(omega t + phase).
    Sine { amplitude: f64, omega: f64, phase: f64, offset: f64 },
    /// `before` until `time`, `after` from `time` on (derivatives taken as 0).
    Step { time: f64, before: f64, after: f64 },
    /// The sum of several signals.
    Sum(Vec<Signal>),
    /// A signal scaled by a constant.
    Scaled(f64, Box<Signal>),
}

impl Signal {
    /// The value at `t`: [`Signal::derivative`] of order 0, bit for bit, without its per-order
    /// dispatch (the loop evaluates the disturbance at every RK4 stage).
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        match self {
            // a sum of constants, sines and steps (the usual disturbance) in one flat loop
            Signal::Sum(parts) => parts.iter().map(|s| s.leaf_value(t)).sum(),
            Signal::Scaled(k, s) => k * s.leaf_value(t),
            leaf => leaf.leaf_value(t),
        }
    }

    /// The values at `ta` and at `tb`, each [`Signal::value`] bit for bit, in one pass over a
    /// sum's parts (the loop needs two stage times per RK4 step: t + h/2 and t + h).
    #[inline]
    pub fn value_pair(&self, ta: f64, tb: f64) -> (f64, f64) {
        match self {
            Signal::Sum(parts) => {
                // folded in order from the neutral element of f64's Sum, as `value` sums
                let zero: f64 = core::iter::empty::<f64>().sum();
                parts.iter().fold((zero, zero), |(a, b), s| (a + s.leaf_value(ta), b + s.leaf_value(tb)))
            }
            Signal::Scaled(k, s) => (k * s.leaf_value(ta), k * s.leaf_value(tb)),
            leaf => (leaf.leaf_value(ta), leaf.leaf_value(tb)),
        }
    }

    /// The value of a constant, sine or step inline; of a sum or a scaled signal through
    /// [`Signal::value`].
    #[inline(always)]
    fn leaf_value(&self, t: f64) -> f64 {
        match self {
            Signal::Constant(c) => *c,
            // amplitude * omega^0 * sin is amplitude * sin exactly
            Signal::Sine { amplitude, omega, phase, offset } => amplitude * (omega * t + phase).sin() + offset,
            Signal::Step { time, before, after } => {
                if t < *time { *before } else { *after }
            }
            nested => nested.nested_value(t),
        }
    }

    #[inline(never)]
    fn nested_value(&self, t: f64) -> f64 {
        self.value(t)
    }

    /// The `order`-th time derivative at `t` (order 0 is the value).
    pub fn derivative(&self, t: f64, order: usize) -> f64 {
        match self {
            Signal::Constant(c) => {
                if order == 0 { *c } else { 0.0 }
            }
            Signal::Sine { amplitude, omega, phase, offset } => {
                let arg = omega * t + phase;
                // d^k/dt^k sin(w t + p) = w^k sin(w t + p + k pi/2)
                let v = match order % 4 {
                    0 => arg.sin(),
                    1 => arg.cos(),
                    2 => -arg.sin(),
                    _ => -arg.cos(),
                };
                let d = amplitude * omega.powi(order as i32) * v;
                if order == 0 { d + offset } else { d }
            }
            Signal::Step { time, before, after } => {
                if order > 0 {
                    0.0
                } else if t < *time {
                    *before
                } else {
                    *after
                }
            }
            Signal::Sum(parts) => parts.iter().map(|s| s.derivative(t, order)).sum(),
            Signal::Scaled(k, s) => k * s.derivative(t, order),
        }
    }

    /// Values x*, x*', ..., x*^(n) at `t` into `out` (length n + 1), equal bit for bit to
    /// [`Signal::derivative`] of each order. Up to [`MAX_ORDERS`] values are computed in one pass:
    /// one sin_cos per sine serves every order and omega^k is a running product (the same
    /// products as `powi` up to k = 3; `powi` itself beyond).
    #[inline(always)]
    pub fn derivatives(&self, t: f64, out: &mut [f64]) {
        if out.len() <= MAX_ORDERS {
            // a sine (the usual reference) inline, anything else through the general pass
            match self {
                Signal::Sine { amplitude, omega, phase, offset } => sine_fill(*amplitude, *omega, *phase, *offset, t, out),
                _ => self.fill(t, out),
            }
        } else {
            for (k, o) in out.iter_mut().enumerate() {
                *o = self.derivative(t, k);
            }
        }
    }

    /// [`Signal::derivatives`] for `out.len() <= MAX_ORDERS`.
    fn fill(&self, t: f64, out: &mut [f64]) {
        match self {
            Signal::Constant(c) => {
                out.fill(0.0);
                if let Some(o) = out.first_mut() {
                    *o = *c;
                }
            }
            Signal::Sine { amplitude, omega, phase, offset } => sine_fill(*amplitude, *omega, *phase, *offset, t, out),
            Signal::Step { time, before, after } => {
                out.fill(0.0);
                if let Some(o) = out.first_mut() {
                    *o = if t < *time { *before } else { *after };
                }
            }
            Signal::Sum(parts) => {
                // the per-order sum folds the parts in order from the neutral element of f64's Sum
                out.fill(core::iter::empty::<f64>().sum());
                let mut part = [0.0; MAX_ORDERS];
                let part = &mut part[..out.len()];
                for p in parts {
                    p.fill(t, part);
                    for (o, v) in out.iter_mut().zip(part.iter()) {
                        *o += v;
                    }
                }
            }
            Signal::Scaled(k, s) => {
                s.fill(t, out);
                for o in out.iter_mut() {
                    // k * value, the operand order of Signal::derivative (a NaN's payload follows it)
                    #[allow(clippy::assign_op_pattern)]
                    {
                        *o = k * *o;
                    }
                }
            }
        }
    }
}

/// [`Signal::fill`] of a sine: one sin_cos serves every order, omega^k a running product.
#[inline(always)]
fn sine_fill(amplitude: f64, omega: f64, phase: f64, offset: f64, t: f64, out: &mut [f64]) {
    let (s, c) = (omega * t + phase).sin_cos();
    let mut wk = 1.0;
    for (k, o) in out.iter_mut().enumerate() {
        let v = match k % 4 {
            0 => s,
            1 => c,
            2 => -s,
            _ => -c,
        };
        // powi(k) multiplies the same factors for k <= 3 (omega (omega omega) is
        // (omega omega) omega): beyond, its squarings may round otherwise
        let w = if k <= 3 { wk } else { omega.powi(k as i32) };
        let d = amplitude * w * v;
        *o = if k == 0 { d + offset } else { d };
        wk *= omega;
    }
}

/// Most derivative orders (x*, x*', ..., x*^(MAX_ORDERS - 1)) that [`Signal::derivatives`]
/// computes in one pass; longer requests are served order by order.
pub const MAX_ORDERS: usize = 8;

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    #[test]
    fn sine_derivatives_match_finite_differences() {
        let s = Signal::Sum(vec![
            Signal::Sine { amplitude: 0.5, omega: 2.0, phase: 0.3, offset: 0.1 },
            Signal::Step { time: 5.0, before: 0.0, after: 1.0 },
            Signal::Scaled(2.0, Box::new(Signal::Constant(0.5))),
        ]);
        let h = 1e-5;
        for k in 0..4 {
            let fd = (s.derivative(1.0 + h, k) - s.derivative(1.0 - h, k)) / (2.0 * h);
            assert!((fd - s.derivative(1.0, k + 1)).abs() < 1e-6, "order {k}");
        }
        assert!((s.value(0.0) - (0.5 * 0.3f64.sin() + 0.1 + 1.0)).abs() < 1e-15);
        assert!((s.value(6.0) - s.derivative(6.0, 0)).abs() < 1e-15);
    }

    /// value and the one-pass derivatives give the bits of derivative(t, k), signed zeros and
    /// the order-by-order path beyond MAX_ORDERS included.
    #[test]
    fn one_pass_derivatives_equal_the_per_order_ones_bit_for_bit() {
        let sine = |amplitude, omega, phase, offset| Signal::Sine { amplitude, omega, phase, offset };
        let signals = [
            sine(core::f64::consts::PI / 6.0, 1.0, 0.0, 0.0),
            sine(0.37, 2.9, -1.3, 0.25),
            sine(1.0, 0.1 + core::f64::consts::E, 0.7, -0.0),
            Signal::Sum(vec![sine(0.5, 2.0, 0.0, 0.0), Signal::Step { time: 10.0, before: 0.0, after: 0.5 }]),
            Signal::Sum(vec![
                Signal::Scaled(-1.7, Box::new(sine(0.3, 7.3, 0.2, 1.0))),
                Signal::Sum(vec![Signal::Constant(-0.0), sine(2.0, 0.77, 0.0, 0.0)]),
                Signal::Scaled(3.0, Box::new(Signal::Constant(-0.0))),
            ]),
            Signal::Sum(vec![Signal::Constant(-0.0), Signal::Step { time: 1.0, before: -0.0, after: -0.0 }]),
            Signal::Sum(vec![]),
        ];
        let mut out = [0.0; MAX_ORDERS + 3];
        for s in &signals {
            for i in 0..2000 {
                let t = i as f64 * 1e-3 * 7.0 + if i % 2 == 0 { 0.0 } else { 0.5e-3 };
                assert_eq!(s.value(t).to_bits(), s.derivative(t, 0).to_bits(), "{s:?} at {t}");
                let (a, b) = s.value_pair(t, t + 0.5e-3);
                assert_eq!((a.to_bits(), b.to_bits()), (s.value(t).to_bits(), s.value(t + 0.5e-3).to_bits()), "{s:?} at {t}");
                for len in [1, 2, 3, 4, 5, MAX_ORDERS, MAX_ORDERS + 3] {
                    s.derivatives(t, &mut out[..len]);
                    for (k, o) in out[..len].iter().enumerate() {
                        assert_eq!(o.to_bits(), s.derivative(t, k).to_bits(), "{s:?} order {k} of {len} at {t}");
                    }
                }
            }
        }
    }
}
