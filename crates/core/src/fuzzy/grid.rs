//! Zero-order (singleton consequent) fuzzy system on a grid of triangular partitions,
//! eq. (11)-(13): one rule per cell of the grid, rule `l` firing with
//! mu_l = T(mu_{F_1^l}(x_1), ..., mu_{F_p^l}(x_p)); the regressor is Psi-hat_l = mu_l / sum mu_l
//! (eq. 13) and the output Psi-hat^T Theta-hat (eq. 12).
//!
//! Since each partition has at most two non-zero sets at any input, at most 2^p rules fire:
//! evaluation visits those corners only. Rules are numbered in C order of the set indices
//! (input 0 slowest): l = sum_k i_k * stride_k, stride_{p-1} = 1.

use super::{TNorm, TriangularPartition};
use crate::Error;
use alloc::{format, vec::Vec};

/// Most inputs a grid system takes (2^8 = 256 firing rules at most).
pub const MAX_INPUTS: usize = 8;

/// Most rules a grid system takes (2^26, half a GiB per vector of consequents): the product of
/// the set counts is checked against it before anything of that size is allocated.
pub const MAX_RULES: usize = 1 << 26;

#[derive(Clone, Debug, PartialEq)]
pub struct GridFls {
    partitions: Vec<TriangularPartition>,
    strides: Vec<usize>,
    tnorm: TNorm,
    n_rules: usize,
}

impl GridFls {
    pub fn new(partitions: Vec<TriangularPartition>, tnorm: TNorm) -> crate::Result<Self> {
        let p = partitions.len();
        if p == 0 || p > MAX_INPUTS {
            return Err(Error::new("partitions", format!("needs 1 to {MAX_INPUTS} inputs, got {p}")));
        }
        let mut strides = alloc::vec![1usize; p];
        let too_many = || {
            let sets: Vec<_> = partitions.iter().map(|q| format!("{}", q.len())).collect();
            Error::new("partitions", format!("{} sets make more than {MAX_RULES} rules", sets.join(" x ")))
        };
        for k in (0..p - 1).rev() {
            strides[k] = strides[k + 1].checked_mul(partitions[k + 1].len()).filter(|&s| s <= MAX_RULES).ok_or_else(too_many)?;
        }
        let n_rules = strides[0].checked_mul(partitions[0].len()).filter(|&s| s <= MAX_RULES).ok_or_else(too_many)?;
        Ok(GridFls { partitions, strides, tnorm, n_rules })
    }

    pub fn n_inputs(&self) -> usize {
        self.partitions.len()
    }

    pub fn n_rules(&self) -> usize {
        self.n_rules
    }

    /// Number of rules that can fire at once: 2^p.
    pub fn n_active(&self) -> usize {
        1 << self.partitions.len()
    }

    pub fn partitions(&self) -> &[TriangularPartition] {
        &self.partitions
    }

    pub fn tnorm(&self) -> &TNorm {
        &self.tnorm
    }

    /// The cell of each input: (index of the lower set, membership of the upper one).
    #[inline]
    fn cells(&self, x: &[f64]) -> crate::Result<[(usize, f64); MAX_INPUTS]> {
        let mut cell = [(0usize, 0.0f64); MAX_INPUTS];
        for (k, part) in self.partitions.iter().enumerate() {
            if x[k].is_nan() {
                return Err(Error::new("input", format!("input {k} is NaN")));
            }
            cell[k] = part.locate(x[k]);
        }
        Ok(cell)
    }

    /// The cells of a two-input system (the paper's case), without the general array.
    #[inline(always)]
    fn cells2(&self, x: &[f64]) -> crate::Result<[(usize, f64); 2]> {
        let (p0, p1) = (&self.partitions[0], &self.partitions[1]);
        if x[0].is_nan() {
            return Err(Error::new("input", "input 0 is NaN"));
        }
        let c0 = p0.locate(x[0]);
        if x[1].is_nan() {
            return Err(Error::new("input", "input 1 is NaN"));
        }
        Ok([c0, p1.locate(x[1])])
    }

    /// Whether the system is the bilinear one (two inputs, algebraic product) that
    /// [`bilinear`](Self::bilinear) evaluates.
    #[inline]
    pub fn is_bilinear(&self) -> bool {
        self.partitions.len() == 2 && self.tnorm == TNorm::AlgebraicProduct
    }

    /// The four firing rules at `x` of a bilinear system ([`is_bilinear`](Self::is_bilinear)):
    /// their indices and weights, as [`active`](Self::active) gives them (the same corners in
    /// the same order, the same products), in fixed-size arrays.
    #[inline(always)]
    pub fn bilinear(&self, x: &[f64]) -> crate::Result<([usize; 4], [f64; 4])> {
        debug_assert!(self.is_bilinear());
        let [(i0, w0), (i1, w1)] = self.cells2(x)?;
        let s0 = self.strides[0];
        let base = i0 * s0 + i1;
        let (a0, a1, b0, b1) = (1.0 - w0, w0, 1.0 - w1, w1);
        Ok(([base, base + s0, base + 1, base + s0 + 1], [a0 * b0, a1 * b0, a0 * b1, a1 * b1]))
    }

    /// The firing rules at `x`: writes 2^p rule indices and their normalised weights
    /// (Psi-hat entries, eq. 13) into `idx` and `w` (each at least [`n_active`](Self::n_active)
    /// long). Entries may repeat an index with weight 0 on a shoulder; all other regressor
    /// entries are 0. A NaN input is an error naming the input.
    #[inline]
    pub fn active(&self, x: &[f64], idx: &mut [usize], w: &mut [f64]) -> crate::Result<()> {
        let p = self.partitions.len();
        debug_assert!(x.len() >= p);
        if self.is_bilinear() {
            let (i, m) = self.bilinear(x)?;
            idx[..4].copy_from_slice(&i);
            w[..4].copy_from_slice(&m);
            return Ok(());
        }
        if p == 2 {
            let cell = self.cells2(x)?;
            let ((i0, w0), (i1, w1)) = (cell[0], cell[1]);
            let s0 = self.strides[0];
            let base = i0 * s0 + i1;
            idx[0] = base;
            idx[1] = base + s0;
            idx[2] = base + 1;
            idx[3] = base + s0 + 1;
            let (a0, a1, b0, b1) = (1.0 - w0, w0, 1.0 - w1, w1);
            let m = [(a0, b0), (a1, b0), (a0, b1), (a1, b1)];
            let mut total = 0.0;
            for c in 0..4 {
                w[c] = self.tnorm.apply(m[c].0, m[c].1);
                total += w[c];
            }
            return self.normalise(&cell, total, idx, w);
        }
        let cell = self.cells(x)?;
        let corners = 1usize << p;
        if p == 3 && self.tnorm == TNorm::AlgebraicProduct {
            // 3 inputs (3rd-order plants, 125 rules with 5 sets): trilinear weights, unrolled in
            // the corner order of the general loop (bit k of the corner selects input k's upper set).
            let ((i0, w0), (i1, w1), (i2, w2)) = (cell[0], cell[1], cell[2]);
            let (s0, s1) = (self.strides[0], self.strides[1]);
            let base = i0 * s0 + i1 * s1 + i2;
            let (a0, a1, b0, b1, c0, c1) = (1.0 - w0, w0, 1.0 - w1, w1, 1.0 - w2, w2);
            let (ab00, ab10, ab01, ab11) = (a0 * b0, a1 * b0, a0 * b1, a1 * b1);
            let (idx, w) = (&mut idx[..8], &mut w[..8]);
            idx[0] = base;
            idx[1] = base + s0;
            idx[2] = base + s1;
            idx[3] = base + s0 + s1;
            idx[4] = base + 1;
            idx[5] = base + s0 + 1;
            idx[6] = base + s1 + 1;
            idx[7] = base + s0 + s1 + 1;
            w[0] = ab00 * c0;
            w[1] = ab10 * c0;
            w[2] = ab01 * c0;
            w[3] = ab11 * c0;
            w[4] = ab00 * c1;
            w[5] = ab10 * c1;
            w[6] = ab01 * c1;
            w[7] = ab11 * c1;
            return Ok(());
        }
        let product = self.tnorm == TNorm::AlgebraicProduct;
        let mut total = 0.0;
        for c in 0..corners {
            let mut l = 0;
            let mut m = 1.0;
            for (k, &(i, wk)) in cell[..p].iter().enumerate() {
                let (j, mk) = if c >> k & 1 == 1 { (i + 1, wk) } else { (i, 1.0 - wk) };
                l += j * self.strides[k];
                m = if product || k == 0 { m * mk } else { self.tnorm.apply(m, mk) };
            }
            idx[c] = l;
            w[c] = m;
            total += m;
        }
        if product {
            // a product of partitions of unity: the weights already sum to one.
            return Ok(());
        }
        self.normalise(&cell[..p], total, idx, w)
    }

    #[inline]
    fn normalise(&self, cell: &[(usize, f64)], total: f64, idx: &mut [usize], w: &mut [f64]) -> crate::Result<()> {
        if total > 0.0 {
            let inv = 1.0 / total;
            w[..1usize << cell.len()].iter_mut().for_each(|v| *v *= inv);
            Ok(())
        } else {
            // bounded difference, drastic product and nilpotent minimum can zero every
            // corner: fall back on the product weights so that the regressor stays a
            // partition of unity.
            self.product_fallback(cell, idx, w)
        }
    }

    fn product_fallback(&self, cell: &[(usize, f64)], idx: &mut [usize], w: &mut [f64]) -> crate::Result<()> {
        for c in 0..1usize << cell.len() {
            let mut l = 0;
            let mut m = 1.0;
            for (k, &(i, wk)) in cell.iter().enumerate() {
                let (j, mk) = if c >> k & 1 == 1 { (i + 1, wk) } else { (i, 1.0 - wk) };
                l += j * self.strides[k];
                m *= mk;
            }
            idx[c] = l;
            w[c] = m;
        }
        Ok(())
    }

    /// Dense regressor Psi-hat (eq. 13) into `out` (length n_rules).
    pub fn regressor(&self, x: &[f64], out: &mut [f64]) -> crate::Result<()> {
        let mut idx = [0usize; 1 << MAX_INPUTS];
        let mut w = [0.0f64; 1 << MAX_INPUTS];
        self.active(x, &mut idx, &mut w)?;
        out.iter_mut().for_each(|v| *v = 0.0);
        for c in 0..self.n_active() {
            out[idx[c]] += w[c];
        }
        Ok(())
    }

    /// Output Psi-hat^T Theta-hat (eq. 12) for consequents `theta` (length n_rules).
    #[inline]
    pub fn output(&self, x: &[f64], theta: &[f64]) -> crate::Result<f64> {
        if self.is_bilinear() {
            // the paper's case without scratch buffers: bilinear interpolation on the cell
            let cell = self.cells2(x)?;
            let ((i0, w0), (i1, w1)) = (cell[0], cell[1]);
            let s0 = self.strides[0];
            let l = i0 * s0 + i1;
            let lo = (1.0 - w1) * theta[l] + w1 * theta[l + 1];
            let hi = (1.0 - w1) * theta[l + s0] + w1 * theta[l + s0 + 1];
            return Ok((1.0 - w0) * lo + w0 * hi);
        }
        let mut idx = [0usize; 1 << MAX_INPUTS];
        let mut w = [0.0f64; 1 << MAX_INPUTS];
        let k = self.n_active();
        self.active(x, &mut idx[..k], &mut w[..k])?;
        Ok((0..k).map(|c| w[c] * theta[idx[c]]).sum())
    }
}

impl GridFls {
    /// Outputs (eq. 12) at every row of `x` (row-major, n x n_inputs) into `out` (length n), in
    /// parallel over rows with the `std` feature.
    pub fn output_rows(&self, x: &[f64], theta: &[f64], out: &mut [f64]) -> crate::Result<()> {
        let p = self.n_inputs();
        if x.len() != out.len() * p {
            return Err(Error::new("x", format!("expected {} x {p} values, got {}", out.len(), x.len())));
        }
        if theta.len() != self.n_rules {
            return Err(Error::new("theta", format!("must have {} elements (one per rule), got {}", self.n_rules, theta.len())));
        }
        #[cfg(feature = "std")]
        if out.len() >= 4096 {
            use rayon::prelude::*;
            return out.par_iter_mut().zip(x.par_chunks(p)).with_min_len(1024).try_for_each(|(o, xi)| {
                *o = self.output(xi, theta)?;
                Ok(())
            });
        }
        for (o, xi) in out.iter_mut().zip(x.chunks(p)) {
            *o = self.output(xi, theta)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_input_fast_path_matches_the_general_corner_loop() {
        let g = GridFls::new(
            vec![TriangularPartition::uniform(5, 0.5).unwrap(), TriangularPartition::uniform(4, 2.0).unwrap(), TriangularPartition::uniform(5, 8.0).unwrap()],
            TNorm::AlgebraicProduct,
        )
        .unwrap();
        for (a, b, c) in [(0.13, -0.7, 3.1), (-0.6, 2.5, -9.0), (0.0, 0.0, 0.0), (0.49, -1.99, 7.99)] {
            let x = [a, b, c];
            let (mut idx, mut w) = ([0usize; 8], [0.0; 8]);
            g.active(&x, &mut idx, &mut w).unwrap();
            let cell = g.cells(&x).unwrap();
            for corner in 0..8 {
                let mut l = 0;
                let mut m = 1.0;
                for (k, &(i, wk)) in cell[..3].iter().enumerate() {
                    let (j, mk) = if corner >> k & 1 == 1 { (i + 1, wk) } else { (i, 1.0 - wk) };
                    l += j * g.strides[k];
                    m *= mk;
                }
                assert_eq!(idx[corner], l, "corner {corner} at {x:?}");
                assert!((w[corner] - m).abs() < 1e-15, "corner {corner} at {x:?}");
            }
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        }
    }
    use alloc::vec;
    use proptest::prelude::*;

    #[test]
    fn bilinear_fast_path_matches_the_general_corner_loop() {
        let g = paper();
        for x in [[0.13, -0.7], [-0.6, 2.5], [0.0, 0.0], [0.49, -1.99], [0.5, 2.0], [-0.25, 1.0]] {
            let (idx, w) = g.bilinear(&x).unwrap();
            let (mut gi, mut gw) = ([0usize; 4], [0.0; 4]);
            g.product_fallback(&g.cells(&x).unwrap()[..2], &mut gi, &mut gw).unwrap();
            assert_eq!(idx, gi, "{x:?}");
            assert_eq!(w.map(f64::to_bits), gw.map(f64::to_bits), "{x:?}");
        }
        assert_eq!(g.bilinear(&[f64::NAN, f64::NAN]).unwrap_err().to_string(), "input: input 0 is NaN");
    }

    fn paper() -> GridFls {
        GridFls::new(
            vec![TriangularPartition::uniform(5, 0.5).unwrap(), TriangularPartition::uniform(5, 2.0).unwrap()],
            TNorm::AlgebraicProduct,
        )
        .unwrap()
    }

    #[test]
    fn nan_is_an_error() {
        let mut out = vec![0.0; 25];
        let e = paper().regressor(&[0.0, f64::NAN], &mut out).unwrap_err();
        assert_eq!(e.to_string(), "input: input 1 is NaN");
    }

    #[test]
    fn rows_match_single_outputs() {
        let g = paper();
        let theta: alloc::vec::Vec<f64> = (0..25).map(|i| i as f64 * 0.1 - 1.0).collect();
        let x: alloc::vec::Vec<f64> = (0..20000).map(|i| ((i * 37 % 101) as f64 / 50.0 - 1.0) * if i % 2 == 0 { 0.6 } else { 2.2 }).collect();
        let mut out = vec![0.0; 10000];
        g.output_rows(&x, &theta, &mut out).unwrap();
        for i in 0..10000 {
            assert_eq!(out[i], g.output(&x[2 * i..2 * i + 2], &theta).unwrap());
        }
        assert_eq!(g.output_rows(&x[..3], &theta, &mut out[..1]).unwrap_err().to_string(), "x: expected 1 x 2 values, got 3");
    }

    #[test]
    fn rule_order_is_c_order() {
        let g = paper();
        let mut out = vec![0.0; 25];
        g.regressor(&[-0.5, 2.0], &mut out).unwrap();
        assert!((out[4] - 1.0).abs() < 1e-15, "{out:?}"); // (e1 set 0, e2 set 4)
    }

    proptest! {
        #[test]
        fn regressor_is_a_partition_of_unity(x0 in -1e3f64..1e3, x1 in -1e3f64..1e3, t in 0usize..7) {
            let mut g = paper();
            g.tnorm = TNorm::ALL[t].clone();
            let mut out = vec![0.0; 25];
            g.regressor(&[x0 * 1e-3, x1], &mut out).unwrap();
            prop_assert!(out.iter().all(|&v| v >= 0.0));
            prop_assert!((out.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            prop_assert!(out.iter().filter(|&&v| v != 0.0).count() <= 4);
            g.regressor(&[x0, x1 * 1e6], &mut out).unwrap();
            prop_assert!((out.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
    }
}

#[cfg(test)]
mod sizing_tests {
    use super::*;
    use alloc::vec;

    #[test]
    fn a_grid_over_the_rule_limit_is_refused_before_allocation() {
        let parts = vec![TriangularPartition::uniform(10_000, 1.0).unwrap(); 8];
        let e = GridFls::new(parts, TNorm::AlgebraicProduct).unwrap_err();
        assert_eq!(e.field, "partitions");
        assert!(e.message.contains("10000 x 10000"), "{e}");
        assert_eq!(TriangularPartition::uniform(MAX_RULES + 1, 1.0).unwrap_err().field, "sets");
    }
}
