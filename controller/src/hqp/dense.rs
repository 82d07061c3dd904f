//! In-place dense kernels on preallocated column-major storage: Householder QR (optionally
//! column-pivoted, i.e. rank revealing), explicit Q, triangular solves and Givens rotations.
//! They operate on the leading `rows × cols` block of a larger workspace and never allocate.

use nalgebra::{DMatrix, DVector};

/// `out[..rows, ..cols] = a[..rows, ..inner] · b[..inner, ..cols]` as column axpys (no
/// allocation, unlike nalgebra's `gemm` on dynamic views, which packs through
/// matrixmultiply at these sizes). Zero columns of `a` (a task's or an inequality's columns of
/// the variables it does not involve) and zero entries of `b` are skipped; every entry still
/// sums its terms in the order of `inner`, so the result is the same as without the skips.
pub(crate) fn matmul(
    out: &mut DMatrix<f64>,
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    rows: usize,
    inner: usize,
    cols: usize,
) {
    let (lo, la, lb) = (out.nrows(), a.nrows(), b.nrows());
    let (o, a, b) = (out.as_mut_slice(), a.as_slice(), b.as_slice());
    for j in 0..cols {
        o[j * lo..j * lo + rows].fill(0.0);
    }
    for t in 0..inner {
        let at = &a[t * la..t * la + rows];
        if at.iter().all(|&v| v == 0.0) {
            continue;
        }
        for j in 0..cols {
            let f = b[t + j * lb];
            if f != 0.0 {
                for (oi, ai) in o[j * lo..j * lo + rows].iter_mut().zip(at) {
                    *oi += f * ai;
                }
            }
        }
    }
}

/// Householder QR of the leading `rows × cols` block of `a`, in place (LAPACK layout: R on and
/// above the diagonal, the reflector vectors with implicit unit head below it, scalars in `tau`).
/// With `perm`, columns are pivoted by largest remaining norm (rank-revealing QR,
/// `A P = Q R` with `|R_00| ≥ |R_11| ≥ …`), and `perm[j]` is the original index of column j.
/// Performs `min(rows, cols)` reflections.
pub(crate) fn householder_qr(
    a: &mut DMatrix<f64>,
    rows: usize,
    cols: usize,
    tau: &mut DVector<f64>,
    mut perm: Option<&mut [usize]>,
) {
    let ld = a.nrows();
    if let Some(p) = perm.as_deref_mut() {
        for (j, pj) in p.iter_mut().take(cols).enumerate() {
            *pj = j;
        }
    }
    for k in 0..rows.min(cols) {
        if let Some(p) = perm.as_deref_mut() {
            let s = a.as_slice();
            let mut best = k;
            let mut best_norm = -1.0;
            for j in k..cols {
                let nrm: f64 = s[j * ld + k..j * ld + rows].iter().map(|v| v * v).sum();
                if nrm > best_norm {
                    best_norm = nrm;
                    best = j;
                }
            }
            if best != k {
                a.swap_columns(k, best);
                p.swap(k, best);
            }
        }
        let (head, right) = a.as_mut_slice().split_at_mut((k + 1) * ld);
        let ck = &mut head[k * ld..k * ld + rows];
        let x0 = ck[k];
        let tail: f64 = ck[k + 1..].iter().map(|v| v * v).sum();
        if tail == 0.0 {
            tau[k] = 0.0;
            continue;
        }
        let norm = (x0 * x0 + tail).sqrt();
        let beta = if x0 >= 0.0 { -norm } else { norm };
        let t = (beta - x0) / beta;
        tau[k] = t;
        let scale = 1.0 / (x0 - beta);
        for v in &mut ck[k + 1..] {
            *v *= scale;
        }
        ck[k] = beta;
        let v = &ck[k + 1..];
        for col in right.chunks_exact_mut(ld).take(cols - k - 1) {
            reflect(v, t, &mut col[k..rows]);
        }
    }
}

/// `x ← (I − τ [1; v] [1; v]ᵀ) x` for the reflector `[1; v]`: `w = τ (x₀ + v·x₁..)`, summed
/// in index order.
#[inline(always)]
fn reflect(v: &[f64], tau: f64, x: &mut [f64]) {
    let Some((x0, rest)) = x.split_first_mut() else {
        return;
    };
    let mut w = *x0;
    for (vi, xi) in v.iter().zip(rest.iter()) {
        w += vi * xi;
    }
    w *= tau;
    *x0 -= w;
    for (xi, vi) in rest.iter_mut().zip(v) {
        *xi -= w * vi;
    }
}

/// `v ← Qᵀ v` for the first `rows` entries of `v`, with Q from [`householder_qr`] (`nrefl`
/// reflectors stored in `a`).
pub(crate) fn apply_qt(
    a: &DMatrix<f64>,
    rows: usize,
    nrefl: usize,
    tau: &DVector<f64>,
    v: &mut DVector<f64>,
) {
    let (ld, s) = (a.nrows(), a.as_slice());
    let x = &mut v.as_mut_slice()[..rows];
    for k in 0..nrefl {
        reflect(&s[k * ld + k + 1..k * ld + rows], tau[k], &mut x[k..]);
    }
}

/// Writes the first `qcols` columns of the `rows × rows` orthogonal Q of [`householder_qr`]
/// into the leading block of `q`. Reflector k leaves the columns j < k unit vectors, so it
/// is applied to columns k.. only (as LAPACK's `dorg2r`).
pub(crate) fn form_q(
    a: &DMatrix<f64>,
    rows: usize,
    nrefl: usize,
    tau: &DVector<f64>,
    q: &mut DMatrix<f64>,
    qcols: usize,
) {
    let (la, lq) = (a.nrows(), q.nrows());
    let (s, qs) = (a.as_slice(), q.as_mut_slice());
    for (j, col) in qs.chunks_exact_mut(lq).take(qcols).enumerate() {
        for (i, v) in col[..rows].iter_mut().enumerate() {
            *v = if i == j { 1.0 } else { 0.0 };
        }
    }
    for k in (0..nrefl).rev() {
        let v = &s[k * la + k + 1..k * la + rows];
        for col in qs.chunks_exact_mut(lq).take(qcols).skip(k) {
            reflect(v, tau[k], &mut col[k..rows]);
        }
    }
}

/// Inverse of the leading `n × n` upper-triangular block of `r` into `out` (upper triangular,
/// zero below the diagonal). `r` must have a nonzero diagonal.
pub(crate) fn upper_inverse<R>(r: &R, n: usize, out: &mut DMatrix<f64>)
where
    R: std::ops::Index<(usize, usize), Output = f64>,
{
    for j in 0..n {
        for i in (0..n).rev() {
            if i > j {
                out[(i, j)] = 0.0;
                continue;
            }
            let mut s = if i == j { 1.0 } else { 0.0 };
            for k in i + 1..=j {
                s -= r[(i, k)] * out[(k, j)];
            }
            out[(i, j)] = s / r[(i, i)];
        }
    }
}

/// Solves `U x = b` in place (`x` holds b on entry) with U the leading `n × n` upper triangle.
pub(crate) fn solve_upper(u: &DMatrix<f64>, n: usize, x: &mut DVector<f64>) {
    for i in (0..n).rev() {
        let mut s = x[i];
        for k in i + 1..n {
            s -= u[(i, k)] * x[k];
        }
        x[i] = s / u[(i, i)];
    }
}

/// Solves `Uᵀ x = b` in place with U the leading `n × n` upper triangle.
pub(crate) fn solve_upper_transposed(u: &DMatrix<f64>, n: usize, x: &mut DVector<f64>) {
    for i in 0..n {
        let mut s = x[i];
        for k in 0..i {
            s -= u[(k, i)] * x[k];
        }
        x[i] = s / u[(i, i)];
    }
}

/// Givens rotation `(c, s, ρ)` with `[c s; −s c] [a; b] = [ρ; 0]`.
pub(crate) fn givens(a: f64, b: f64) -> (f64, f64, f64) {
    let rho = a.hypot(b);
    if rho == 0.0 {
        (1.0, 0.0, 0.0)
    } else {
        (a / rho, b / rho, rho)
    }
}

/// Columns `i < k` of the leading `rows` rows of `m` ← `(c m_i + s m_k, −s m_i + c m_k)`.
pub(crate) fn rotate_columns(
    m: &mut DMatrix<f64>,
    rows: usize,
    i: usize,
    k: usize,
    c: f64,
    s: f64,
) {
    let ld = m.nrows();
    let (left, right) = m.as_mut_slice().split_at_mut(k * ld);
    let (ci, ck) = (&mut left[i * ld..i * ld + rows], &mut right[..rows]);
    for (a, b) in ci.iter_mut().zip(ck.iter_mut()) {
        let (x, y) = (*a, *b);
        *a = c * x + s * y;
        *b = -s * x + c * y;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pivoted_qr_reconstructs_and_orders_the_diagonal() {
        let a0 = DMatrix::from_fn(5, 3, |i, j| ((i * 3 + j) as f64 * 0.7).sin() + (j as f64));
        let mut a = a0.clone();
        let mut tau = DVector::zeros(3);
        let mut perm = [0usize; 3];
        householder_qr(&mut a, 5, 3, &mut tau, Some(&mut perm));
        let mut q = DMatrix::zeros(5, 5);
        form_q(&a, 5, 3, &tau, &mut q, 5);
        let r = DMatrix::from_fn(5, 3, |i, j| if i <= j { a[(i, j)] } else { 0.0 });
        let qr = &q * r;
        for j in 0..3 {
            for i in 0..5 {
                assert!((qr[(i, j)] - a0[(i, perm[j])]).abs() < 1e-12);
            }
        }
        assert!((q.transpose() * &q - DMatrix::identity(5, 5)).norm() < 1e-12);
        assert!(a[(0, 0)].abs() >= a[(1, 1)].abs() && a[(1, 1)].abs() >= a[(2, 2)].abs());
        let mut v = DVector::from_fn(5, |i, _| i as f64 - 1.5);
        let expect = q.transpose() * &v;
        apply_qt(&a, 5, 3, &tau, &mut v);
        assert!((v - expect).norm() < 1e-12);
    }

    #[test]
    fn triangular_inverse_and_solves_agree() {
        let u = DMatrix::from_fn(4, 4, |i, j| {
            if i <= j {
                1.0 + (i + 2 * j) as f64
            } else {
                0.0
            }
        });
        let mut inv = DMatrix::zeros(4, 4);
        upper_inverse(&u, 4, &mut inv);
        assert!((&u * &inv - DMatrix::identity(4, 4)).norm() < 1e-12);
        let b = DVector::from_vec(vec![1.0, -2.0, 0.5, 3.0]);
        let mut x = b.clone();
        solve_upper(&u, 4, &mut x);
        assert!((&u * &x - &b).norm() < 1e-12);
        let mut y = b.clone();
        solve_upper_transposed(&u, 4, &mut y);
        assert!((u.transpose() * &y - &b).norm() < 1e-12);
    }
}
