//! Piecewise-linear and crisp membership functions: Triangle, Trapezoid, Rectangle, Discrete,
//! Arc, SemiEllipse, scikit-fuzzy's piecemf family: the shapes of fuzzylite, MATLAB (trimf,
//! trapmf, linsmf/linzmf as Ramp) and scikit-fuzzy built from lines and circles.
//! Every function returns a value in [0, 1] for any x other than NaN (NaN in, NaN out) and
//! accepts infinite breakpoints for open shoulders.

#[cfg(not(feature = "std"))]
#[allow(unused_imports)]
use num_traits::Float;

/// Triangle with feet `a`, `c` and peak `b` (a <= b <= c).
#[inline]
pub fn triangle(x: f64, a: f64, b: f64, c: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if x < a || x > c {
        return 0.0;
    }
    if x == b {
        return 1.0;
    }
    if x < b {
        if a == f64::NEG_INFINITY { 1.0 } else { (x - a) / (b - a) }
    } else if c == f64::INFINITY {
        1.0
    } else {
        (c - x) / (c - b)
    }
}

/// Trapezoid with feet `a`, `d` and plateau `[b, c]`.
#[inline]
pub fn trapezoid(x: f64, a: f64, b: f64, c: f64, d: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if x < a || x > d {
        return 0.0;
    }
    if x < b {
        return if a == f64::NEG_INFINITY { 1.0 } else { (x - a) / (b - a) };
    }
    if x <= c {
        return 1.0;
    }
    if x < d {
        return if d == f64::INFINITY { 1.0 } else { (d - x) / (d - c) };
    }
    // x == d with d > c
    if d == f64::INFINITY { 1.0 } else { 0.0 }
}

/// 1 on [start, end], 0 elsewhere.
#[inline]
pub fn rectangle(x: f64, start: f64, end: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if x >= start && x <= end { 1.0 } else { 0.0 }
}

/// Linear from 0 at `start` to 1 at `end` (decreasing when end < start), saturated outside;
/// NaN everywhere when start = end (fuzzylite: neither increasing nor decreasing).
#[inline]
pub fn ramp(x: f64, start: f64, end: f64) -> f64 {
    if x.is_nan() || start == end {
        return f64::NAN;
    }
    if start < end {
        if x <= start {
            0.0
        } else if x >= end {
            1.0
        } else {
            (x - start) / (end - start)
        }
    } else if x >= start {
        0.0
    } else if x <= end {
        1.0
    } else {
        (start - x) / (start - end)
    }
}

/// Crisp step: 1 from `start` towards `direction` (+inf: x >= start, -inf: x <= start).
#[inline]
pub fn binary(x: f64, start: f64, direction: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if (direction > start && x >= start) || (direction < start && x <= start) { 1.0 } else { 0.0 }
}

/// Linear interpolation between points sorted by x (at least one); constant beyond the ends.
pub fn discrete(x: f64, xs: &[f64], ys: &[f64]) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    let n = xs.len();
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let j = xs.partition_point(|&v| v <= x); // xs[j-1] <= x < xs[j]
    let (x0, x1, y0, y1) = (xs[j - 1], xs[j], ys[j - 1], ys[j]);
    if x1 == x0 {
        return y1;
    }
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

/// Concave (fuzzylite): (e - i) / (2e - i - x) rising to 1 at `end` when inflection <= end, and
/// its mirror image otherwise.
#[inline]
pub fn concave(x: f64, inflection: f64, end: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if inflection <= end {
        if x < end { (end - inflection) / (2.0 * end - inflection - x) } else { 1.0 }
    } else if x > end {
        (inflection - end) / (inflection - 2.0 * end + x)
    } else {
        1.0
    }
}

/// fuzzylite's Arc: a quarter circle of radius r = end - start centred at (end, 0), rising
/// from 0 at `start` to 1 at `end` (falling when end < start), 1 beyond `end`, 0 before
/// `start`; 0 everywhere when start = end.
#[inline]
pub fn arc(x: f64, start: f64, end: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    let r = end - start;
    let on = if start < end { start <= x && x <= end } else { end <= x && x <= start };
    if start != end && on {
        let d = x - end;
        (r * r - d * d).max(0.0).sqrt() / r.abs()
    } else if (start < end && x > end) || (start > end && x < end) {
        1.0
    } else {
        0.0
    }
}

/// fuzzylite's SemiEllipse: the upper half of the circle on [start, end] scaled to 1 at its
/// centre, 0 outside; NaN at the single point of a degenerate one (start = end), as
/// pyfuzzylite's 0/0.
#[inline]
pub fn semi_ellipse(x: f64, start: f64, end: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    let (s, e) = if start <= end { (start, end) } else { (end, start) };
    if x < s || x > e {
        return 0.0;
    }
    let r = 0.5 * (e - s);
    let d = x - (s + r);
    (r * r - d * d).max(0.0).sqrt() / r
}

/// scikit-fuzzy's piecemf [a, b, c] (0 <= b, a < b <= c, c > 0): 0 below a,
/// b (x - a) / (c (b - a)) on [a, b], x / c on [b, c], 1 above c.
#[inline]
pub fn piece(x: f64, a: f64, b: f64, c: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if x < a {
        0.0
    } else if x <= b {
        b * (x - a) / (c * (b - a))
    } else if x <= c {
        x / c
    } else {
        1.0
    }
}

/// scikit-fuzzy's gpiecemf [a, b, c] [e, f, g]: piecemf up to c and 1 - piecemf[e, f, g] from e
/// when c <= e (1 between); 1 - piecemf[e, f, g] up to g and piecemf from a when g <= a (0
/// between).
#[inline]
pub fn general_piece(x: f64, p: [f64; 6]) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    let [a, b, c, e, f, g] = p;
    if c <= e {
        if x <= c {
            piece(x, a, b, c)
        } else if x >= e {
            1.0 - piece(x, e, f, g)
        } else {
            1.0
        }
    } else if x <= g {
        1.0 - piece(x, e, f, g)
    } else if x >= a {
        piece(x, a, b, c)
    } else {
        0.0
    }
}
