//! The lanes of an ensemble: `L` independent `f64` values, one per run, stepped by one
//! instruction stream. Every operation is the `f64` operation lane by lane (written as loops over
//! a fixed-size array, which the compiler turns into SIMD instructions of the target: 4 doubles
//! per AVX2 register, 8 per AVX-512 register); nothing is fused or reordered (Rust contracts no
//! `a * b + c` into an FMA), so a lane computes exactly what the scalar code computes for its
//! run. See docs/ensemble.md for the layout.

use crate::control::Real;
use core::ops::{Add, Div, Mul, Neg, Sub};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// `L` runs' values of one quantity, side by side (one SIMD register or a few).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(64))]
pub struct Lanes<const L: usize>(pub [f64; L]);

/// One comparison result per lane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mask<const L: usize>(pub [bool; L]);

impl<const L: usize> Lanes<L> {
    /// `f` applied lane by lane.
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let mut o = [0.0; L];
        for j in 0..L {
            o[j] = f(self.0[j]);
        }
        Lanes(o)
    }

    #[inline(always)]
    fn zip(self, b: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut o = [0.0; L];
        for j in 0..L {
            o[j] = f(self.0[j], b.0[j]);
        }
        Lanes(o)
    }

    #[inline(always)]
    fn cmp(self, b: Self, f: impl Fn(f64, f64) -> bool) -> Mask<L> {
        let mut o = [false; L];
        for j in 0..L {
            o[j] = f(self.0[j], b.0[j]);
        }
        Mask(o)
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const L: usize> $tr for Lanes<L> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, b: Self) -> Self {
                self.zip(b, |x, y| x $op y)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl<const L: usize> Neg for Lanes<L> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|x| -x)
    }
}

impl<const L: usize> Real for Lanes<L> {
    type Mask = Mask<L>;
    type Index = [usize; L];

    #[inline(always)]
    fn splat(v: f64) -> Self {
        Lanes([v; L])
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self.map(f64::abs)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.map(<f64 as num_traits::Float>::sqrt)
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        self.zip(sign, f64::copysign)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Mask<L> {
        self.cmp(o, |a, b| a > b)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> Mask<L> {
        self.cmp(o, |a, b| a >= b)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Mask<L> {
        self.cmp(o, |a, b| a < b)
    }
    #[inline(always)]
    fn le(self, o: Self) -> Mask<L> {
        self.cmp(o, |a, b| a <= b)
    }
    #[inline(always)]
    fn ne(self, o: Self) -> Mask<L> {
        self.cmp(o, |a, b| a != b)
    }
    #[inline(always)]
    fn and(a: Mask<L>, b: Mask<L>) -> Mask<L> {
        let mut o = [false; L];
        for j in 0..L {
            o[j] = a.0[j] & b.0[j];
        }
        Mask(o)
    }
    #[inline(always)]
    fn or(a: Mask<L>, b: Mask<L>) -> Mask<L> {
        let mut o = [false; L];
        for j in 0..L {
            o[j] = a.0[j] | b.0[j];
        }
        Mask(o)
    }
    #[inline(always)]
    fn any(m: Mask<L>) -> bool {
        m.0.iter().any(|&b| b)
    }
    #[inline(always)]
    fn select(m: Mask<L>, a: Self, b: Self) -> Self {
        let mut o = [0.0; L];
        for j in 0..L {
            o[j] = if m.0[j] { a.0[j] } else { b.0[j] };
        }
        Lanes(o)
    }
    #[inline(always)]
    fn gather(v: &[Self], i: [usize; L]) -> Self {
        let mut o = [0.0; L];
        for j in 0..L {
            o[j] = v[i[j]].0[j];
        }
        Lanes(o)
    }
    #[inline(always)]
    fn scatter(v: &mut [Self], i: [usize; L], x: Self) {
        for j in 0..L {
            v[i[j]].0[j] = x.0[j];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each lane's result is the scalar operation's, bit for bit, for generated values.
    #[test]
    fn every_lane_is_the_scalar_operation() {
        let mut s = 0x9e3779b97f4a7c15u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let v = (s >> 11) as f64 / (1u64 << 53) as f64;
            (v - 0.5) * 10.0
        };
        for _ in 0..200 {
            let a = Lanes::<4>([next(), next(), -0.0, f64::NAN]);
            let b = Lanes::<4>([next(), 0.0, next(), next()]);
            type Op = fn(f64, f64) -> f64;
            let ops: [(Lanes<4>, Op); 5] = [(a + b, |x, y| x + y), (a - b, |x, y| x - y), (a * b, |x, y| x * y), (a / b, |x, y| x / y), (a.copysign(b), f64::copysign)];
            for (got, f) in ops {
                for j in 0..4 {
                    assert_eq!(got.0[j].to_bits(), f(a.0[j], b.0[j]).to_bits());
                }
            }
            let c = a.clamp_to(Lanes::splat(-1.0), Lanes::splat(1.0));
            for j in 0..4 {
                assert_eq!(c.0[j].to_bits(), a.0[j].clamp(-1.0, 1.0).to_bits());
            }
        }
        let mut v = [Lanes::<2>([1.0, 2.0]), Lanes([3.0, 4.0])];
        assert_eq!(Lanes::gather(&v, [1, 0]).0, [3.0, 2.0]);
        Lanes::scatter(&mut v, [0, 1], Lanes([5.0, 6.0]));
        assert_eq!(v, [Lanes([5.0, 2.0]), Lanes([3.0, 6.0])]);
    }

    /// The adaptive law in lanes is the law of each run alone, bit for bit: every modification,
    /// the sampled-data update (fused output and step) and the continuous-time rate, with
    /// per-lane Gamma, Theta-hat and firing rules.
    #[test]
    fn the_law_in_lanes_is_the_law_of_each_run() {
        use crate::control::law::kernel;
        use crate::control::{AdaptiveLaw, FilteredError, Modification, Regressor};
        use alloc::vec;
        use alloc::vec::Vec;
        let mods = [
            Modification::None,
            Modification::BallProjection { radius: 1.0 },
            Modification::BoxProjection { lower: vec![-0.3], upper: vec![0.3] },
            Modification::Sigma { sigma: 0.5 },
            Modification::SwitchingSigma { sigma: 0.5, threshold: 0.2 },
            Modification::EModification { nu: 0.7 },
            Modification::DeadZone { width: 0.05, tau_f: 0.0 },
            Modification::DeadZone { width: 0.05, tau_f: 0.02 },
        ];
        let mut s = 0x853c49e6748fea9bu64;
        let mut next = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        const L: usize = 4;
        let r = 9;
        for m in mods {
            let filter = FilteredError::new(vec![2.0, 0.5, 0.5, 1.0], 2, 1.5).unwrap();
            let mut laws: Vec<AdaptiveLaw> = (0..L)
                .map(|_| {
                    let gamma: Vec<f64> = (0..r).map(|_| 1.0 + 50.0 * next()).collect();
                    let theta0: Vec<f64> = (0..r).map(|_| 0.2 * next() - 0.1).collect();
                    AdaptiveLaw::new(filter.clone(), r, gamma, "rule", theta0, None).unwrap().with_modification(m.clone()).unwrap()
                })
                .collect();
            let mut theta: Vec<Lanes<L>> = (0..r).map(|l| Lanes(core::array::from_fn(|j| laws[j].theta()[l]))).collect();
            let gamma: Vec<Lanes<L>> = (0..r).map(|l| Lanes(core::array::from_fn(|j| laws[j].gamma()[l]))).collect();
            let adaptation = laws[0].adaptation().clone();
            let mut z = Lanes::<L>::splat(0.0);
            for _ in 0..50 {
                let idx: [[usize; L]; 4] = core::array::from_fn(|c| core::array::from_fn(|_| 2 * c + (next() < 0.5) as usize));
                let w: [Lanes<L>; 4] = core::array::from_fn(|_| Lanes(core::array::from_fn(|_| next())));
                let e1 = Lanes::<L>(core::array::from_fn(|_| 4.0 * next() - 2.0));
                // the continuous-time rate at the current Theta-hat
                let mut rate = vec![Lanes::<L>::splat(0.0); r];
                kernel::rate(&adaptation, &theta, &gamma, Regressor::Sparse { index: &idx, weight: &w }, e1, &mut rate);
                let u = kernel::output_and_step(&adaptation, &mut theta, &gamma, &mut z, &idx, &w, e1, 0.01);
                for (j, law) in laws.iter_mut().enumerate() {
                    let (i, wj): ([usize; 4], [f64; 4]) = (core::array::from_fn(|c| idx[c][j]), core::array::from_fn(|c| w[c].0[j]));
                    let mut want = vec![0.0; r];
                    law.rate(Regressor::Sparse { index: &i, weight: &wj }, e1.0[j], &mut want);
                    let uj = law.output_and_step(&i, &wj, e1.0[j], 0.01);
                    assert_eq!(u.0[j].to_bits(), uj.to_bits(), "{m:?}: u, lane {j}");
                    for l in 0..r {
                        assert_eq!(rate[l].0[j].to_bits(), want[l].to_bits(), "{m:?}: rate {l}, lane {j}");
                        assert_eq!(theta[l].0[j].to_bits(), law.theta()[l].to_bits(), "{m:?}: theta {l}, lane {j}");
                    }
                    assert_eq!(z.0[j].to_bits(), law.adaptation().e1_filtered().to_bits(), "{m:?}: filter, lane {j}");
                }
            }
        }
    }
}
