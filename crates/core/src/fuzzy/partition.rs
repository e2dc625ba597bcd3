//! Triangular partitions of one input (Fig. 5): N triangular sets whose peaks sit on N
//! strictly increasing breakpoints; each set falls to zero on its neighbours' peaks, and the
//! two outer sets are shoulders that stay at 1 beyond the first and last breakpoint. The
//! memberships therefore sum to one everywhere (a partition of unity) and at most two are
//! non-zero at any input.

use crate::error::check;
use crate::Error;
use alloc::{format, vec::Vec};

/// N >= 2 triangular sets with shoulders, uniform or on given breakpoints.
#[derive(Clone, Debug, PartialEq)]
pub struct TriangularPartition {
    breakpoints: Vec<f64>,
    /// For a uniform partition: (first breakpoint, 1 / spacing), so that locating a cell is
    /// one multiply instead of a search.
    uniform: Option<(f64, f64)>,
}

impl TriangularPartition {
    /// `sets` triangles evenly spaced on [-span, span] (Fig. 5 uses 5: NL NS Z PS PL).
    pub fn uniform(sets: usize, span: f64) -> crate::Result<Self> {
        if sets < 2 {
            return Err(Error::new("sets", format!("must be >= 2, got {sets}")));
        }
        if sets > super::grid::MAX_RULES {
            return Err(Error::new("sets", format!("must be at most {}, got {sets}", super::grid::MAX_RULES)));
        }
        check::positive("span", span)?;
        if !(2.0 * span).is_finite() {
            return Err(Error::new("span", format!("the width 2 span = {} overflows a double: at most {:e}", 2.0 * span, f64::MAX / 2.0)));
        }
        let dx = 2.0 * span / (sets - 1) as f64;
        let mut breakpoints: Vec<f64> = (0..sets).map(|i| -span + dx * i as f64).collect();
        breakpoints[sets - 1] = span;
        Ok(TriangularPartition { breakpoints, uniform: Some((-span, 1.0 / dx)) })
    }

    /// Sets peaking on the given strictly increasing breakpoints.
    pub fn new(breakpoints: Vec<f64>) -> crate::Result<Self> {
        if breakpoints.len() < 2 {
            return Err(Error::new("breakpoints", format!("needs at least 2 values, got {}", breakpoints.len())));
        }
        check::all_finite("breakpoints", &breakpoints)?;
        if let Some(i) = breakpoints.windows(2).position(|w| w[1] <= w[0]) {
            return Err(Error::new(
                "breakpoints",
                format!("must be strictly increasing, but element {} ({}) <= element {} ({})", i + 1, breakpoints[i + 1], i, breakpoints[i]),
            ));
        }
        if let Some(i) = breakpoints.windows(2).position(|w| !(w[1] - w[0]).is_finite()) {
            return Err(Error::new("breakpoints", format!("the cell from element {i} to element {} is wider than a double holds ({} - {} overflows)", i + 1, breakpoints[i + 1], breakpoints[i])));
        }
        Ok(TriangularPartition { breakpoints, uniform: None })
    }

    pub fn breakpoints(&self) -> &[f64] {
        &self.breakpoints
    }

    pub fn len(&self) -> usize {
        self.breakpoints.len()
    }

    /// For a uniform partition, (first breakpoint, 1 / spacing), with which [`locate`](Self::locate)
    /// finds the cell in one multiply; `None` for a partition on given breakpoints.
    pub fn uniform_cell(&self) -> Option<(f64, f64)> {
        self.uniform
    }

    pub fn is_empty(&self) -> bool {
        false
    }

    /// The cell of `x`: index `i` in 0..N-1 and the membership `w` of set `i + 1`; set `i` has
    /// membership `1 - w` and every other set 0. Inputs beyond the ends saturate on the
    /// shoulders (+inf gives the last set, -inf the first). `x` must not be NaN.
    #[inline(always)]
    pub fn locate(&self, x: f64) -> (usize, f64) {
        let b = &self.breakpoints;
        let n = b.len();
        if x <= b[0] {
            return (0, 0.0);
        }
        if x >= b[n - 1] {
            return (n - 2, 1.0);
        }
        let i = match self.uniform {
            // (x - x0) inv_dx > 0 here (x > x0): through i64, the same truncation in one
            // conversion instead of the saturating one of `as usize`
            Some((x0, inv_dx)) => ((((x - x0) * inv_dx) as i64) as usize).min(n - 2),
            None => b.partition_point(|&c| c <= x) - 1,
        };
        let w = (x - b[i]) / (b[i + 1] - b[i]);
        (i, w.clamp(0.0, 1.0))
    }

    /// Membership of set `j` at `x` (NaN in, NaN out).
    pub fn membership(&self, j: usize, x: f64) -> f64 {
        if x.is_nan() {
            return f64::NAN;
        }
        let (i, w) = self.locate(x);
        if j == i {
            1.0 - w
        } else if j == i + 1 {
            w
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn rejects_bad_input() {
        assert!(TriangularPartition::uniform(1, 1.0).unwrap_err().to_string().contains("sets: must be >= 2"));
        assert!(TriangularPartition::uniform(5, -1.0).unwrap_err().to_string().contains("span: must be > 0"));
        let e = TriangularPartition::new(alloc::vec![0.0, 1.0, 1.0]).unwrap_err();
        assert!(e.to_string().contains("strictly increasing"), "{e}");
    }

    #[test]
    fn peaks_and_shoulders() {
        let p = TriangularPartition::uniform(5, 1.0).unwrap();
        assert_eq!(p.breakpoints(), &[-1.0, -0.5, 0.0, 0.5, 1.0]);
        for (j, c) in p.breakpoints().iter().enumerate() {
            assert!((p.membership(j, *c) - 1.0).abs() < 1e-15);
        }
        assert_eq!(p.membership(0, -7.0), 1.0);
        assert_eq!(p.membership(4, f64::INFINITY), 1.0);
        assert_eq!(p.membership(0, f64::NEG_INFINITY), 1.0);
        assert!((p.membership(2, 0.25) - 0.5).abs() < 1e-15);
        assert!(p.membership(1, f64::NAN).is_nan());
    }

    proptest! {
        #[test]
        fn partition_of_unity(x in -10.0f64..10.0, span in 0.01f64..5.0, sets in 2usize..9) {
            let u = TriangularPartition::uniform(sets, span).unwrap();
            let g = TriangularPartition::new(u.breakpoints().to_vec()).unwrap();
            for p in [&u, &g] {
                let total: f64 = (0..sets).map(|j| p.membership(j, x)).sum();
                prop_assert!((total - 1.0).abs() < 1e-12);
                for j in 0..sets {
                    let m = p.membership(j, x);
                    prop_assert!((0.0..=1.0).contains(&m));
                }
            }
            // uniform fast path and binary search agree
            let (i1, w1) = u.locate(x);
            let (i2, w2) = g.locate(x);
            let m1 = [(i1, 1.0 - w1), (i1 + 1, w1)];
            for j in 0..sets {
                let a = m1.iter().filter(|(k, _)| *k == j).map(|(_, w)| *w).sum::<f64>();
                let b = if j == i2 { 1.0 - w2 } else if j == i2 + 1 { w2 } else { 0.0 };
                prop_assert!((a - b).abs() < 1e-9, "set {j}: {a} vs {b}");
            }
        }
    }
}
