//! The number type the adaptive law is written for: one `f64` (a run alone) or the lanes of an
//! ensemble (`sim::lanes::Lanes`, L runs side by side). The law's source is generic over
//! [`Real`], so that a run in a lane of an ensemble takes the same floating-point operations, in
//! the same order, as the run alone: every lane operation is the `f64` operation applied lane by
//! lane, and a branch of the scalar law becomes a mask and a [`Real::select`] that picks, in each
//! lane, the value the scalar branch would have computed.

use core::ops::{Add, Div, Mul, Neg, Sub};
#[cfg(not(feature = "std"))]
#[allow(unused_imports)] // unused when a dev-dependency brings std into the build
use num_traits::Float;

/// A floating-point number or a vector of independent lanes of them.
pub trait Real: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self> {
    /// One comparison result per lane.
    type Mask: Copy;
    /// One position per lane into a slice of `Self` (a sparse regressor's rule, per lane).
    type Index: Copy;

    /// `v` in every lane.
    fn splat(v: f64) -> Self;
    fn abs(self) -> Self;
    fn sqrt(self) -> Self;
    /// The magnitude of `self` with the sign of `sign`.
    fn copysign(self, sign: Self) -> Self;
    fn gt(self, o: Self) -> Self::Mask;
    fn ge(self, o: Self) -> Self::Mask;
    fn lt(self, o: Self) -> Self::Mask;
    fn le(self, o: Self) -> Self::Mask;
    fn ne(self, o: Self) -> Self::Mask;
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    fn or(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// Whether the mask holds in any lane.
    fn any(m: Self::Mask) -> bool;
    /// `a` where the mask holds, `b` elsewhere, lane by lane.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// `v[i]` lane by lane: lane j of the result is lane j of `v[i_j]`.
    fn gather(v: &[Self], i: Self::Index) -> Self;
    /// `v[i] = x` lane by lane: lane j of `x` into lane j of `v[i_j]`.
    fn scatter(v: &mut [Self], i: Self::Index, x: Self);

    /// `x` clamped to [lo, hi] with the comparisons of `f64::clamp` (the same bits, a NaN kept).
    #[inline(always)]
    fn clamp_to(self, lo: Self, hi: Self) -> Self {
        let x = Self::select(self.lt(lo), lo, self);
        Self::select(x.gt(hi), hi, x)
    }
}

impl Real for f64 {
    type Mask = bool;
    type Index = usize;

    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        <f64 as num_traits::Float>::sqrt(self)
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        f64::copysign(self, sign)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> bool {
        self > o
    }
    #[inline(always)]
    fn ge(self, o: Self) -> bool {
        self >= o
    }
    #[inline(always)]
    fn lt(self, o: Self) -> bool {
        self < o
    }
    #[inline(always)]
    fn le(self, o: Self) -> bool {
        self <= o
    }
    #[inline(always)]
    fn ne(self, o: Self) -> bool {
        self != o
    }
    #[inline(always)]
    fn and(a: bool, b: bool) -> bool {
        a && b
    }
    #[inline(always)]
    fn or(a: bool, b: bool) -> bool {
        a || b
    }
    #[inline(always)]
    fn any(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn gather(v: &[Self], i: usize) -> Self {
        v[i]
    }
    #[inline(always)]
    fn scatter(v: &mut [Self], i: usize, x: Self) {
        v[i] = x;
    }
}

/// The sum of `v`, from -0.0 as `Iterator::sum` of `f64` starts (so the same bits).
#[inline(always)]
pub fn sum<T: Real>(v: impl Iterator<Item = T>) -> T {
    v.fold(T::splat(-0.0), |a, b| a + b)
}

/// Sum of squares of `v`.
#[inline(always)]
pub fn norm2<T: Real>(v: &[T]) -> T {
    sum(v.iter().map(|&x| x * x))
}
