//! Design helpers for the integration tests (the library leaves design maths to Python/scipy).
#![allow(dead_code)]

/// Gains k_1..k_n of the monic polynomial with the given real roots: prod (s - r) =
/// s^n + k_n s^(n-1) + .. + k_1.
pub fn gains_from_poles(poles: &[f64]) -> Vec<f64> {
    let mut c = vec![1.0]; // coefficients, highest power first
    for &r in poles {
        let mut d = vec![0.0; c.len() + 1];
        for (i, &ci) in c.iter().enumerate() {
            d[i] += ci;
            d[i + 1] -= r * ci;
        }
        c = d;
    }
    // c = [1, k_n, .., k_1]
    c[1..].iter().rev().copied().collect()
}

/// P solving A^T P + P A = -Q for the companion matrix of `gains`, Q = q I (row-major).
pub fn lyapunov_p(gains: &[f64], q: f64) -> Vec<f64> {
    let n = gains.len();
    let mut a = vec![0.0; n * n];
    for i in 0..n - 1 {
        a[i * n + i + 1] = 1.0;
    }
    for j in 0..n {
        a[(n - 1) * n + j] = -gains[j];
    }
    let m = n * n;
    // unknown index i*n+j for P_ij; equation (i,j): sum_k A_ki P_kj + P_ik A_kj = -Q_ij
    let mut mat = vec![0.0; m * (m + 1)];
    for i in 0..n {
        for j in 0..n {
            let row = i * n + j;
            for k in 0..n {
                mat[row * (m + 1) + k * n + j] += a[k * n + i];
                mat[row * (m + 1) + i * n + k] += a[k * n + j];
            }
            mat[row * (m + 1) + m] = if i == j { -q } else { 0.0 };
        }
    }
    // Gaussian elimination with partial pivoting
    for col in 0..m {
        let piv = (col..m).max_by(|&x, &y| mat[x * (m + 1) + col].abs().partial_cmp(&mat[y * (m + 1) + col].abs()).unwrap()).unwrap();
        for c in 0..=m {
            mat.swap(col * (m + 1) + c, piv * (m + 1) + c);
        }
        let d = mat[col * (m + 1) + col];
        for r in 0..m {
            if r != col {
                let f = mat[r * (m + 1) + col] / d;
                for c in col..=m {
                    mat[r * (m + 1) + c] -= f * mat[col * (m + 1) + c];
                }
            }
        }
    }
    let mut p: Vec<f64> = (0..m).map(|r| mat[r * (m + 1) + m] / mat[r * (m + 1) + r]).collect();
    // symmetrise round-off
    for i in 0..n {
        for j in 0..i {
            let s = 0.5 * (p[i * n + j] + p[j * n + i]);
            p[i * n + j] = s;
            p[j * n + i] = s;
        }
    }
    p
}
