//! Small dense linear algebra: the symmetric positive definite solve of
//! M u_dot = rhs.

use nalgebra::{DMatrix, DVector};

use super::real::Real;

/// Solves `mass x = rhs` for a symmetric positive definite `mass` by
/// Cholesky's factorization M = L L^T and two triangular solves, L y = rhs
/// and L^T x = y (Golub and Van Loan, *Matrix Computations*, 4th ed.,
/// alg. 4.2.2 and sec. 3.1), reading the lower triangle of `mass`; writes x
/// into `x` and returns false if M is not positive definite (then `x` is
/// unspecified). `mass` may be overwritten by the factor.
///
/// For the sizes of tails with 1 to 4 links (d = 7 to 10) the factorization
/// runs in [`cholesky_solve_fixed`] on a stack array whose loop bounds are
/// constants (nalgebra's factorization works on dynamically sized column
/// views even for static sizes, and took a quarter of an evaluation at
/// d = 8); other sizes use nalgebra's in place (moved into the
/// decomposition and back, so nothing is allocated).
pub(in crate::model) fn solve_spd<S: Real>(
    mass: &mut DMatrix<S>,
    rhs: &DVector<S>,
    x: &mut DVector<S>,
) -> bool {
    let d = mass.nrows();
    if mass.ncols() != d || rhs.len() != d || x.len() != d {
        return false;
    }
    let (m, b, out) = (mass.as_slice(), rhs.as_slice(), x.as_mut_slice());
    match d {
        7 => cholesky_solve_fixed::<S, 7>(m, b, out),
        8 => cholesky_solve_fixed::<S, 8>(m, b, out),
        9 => cholesky_solve_fixed::<S, 9>(m, b, out),
        10 => cholesky_solve_fixed::<S, 10>(m, b, out),
        _ => {
            let owned = std::mem::replace(mass, DMatrix::zeros(0, 0));
            match owned.cholesky() {
                Some(chol) => {
                    x.copy_from(rhs);
                    chol.solve_mut(x);
                    *mass = chol.unpack_dirty();
                    true
                }
                None => {
                    // The matrix was consumed; allocate it again (errors only).
                    *mass = DMatrix::zeros(d, d);
                    false
                }
            }
        }
    }
}

/// [`solve_spd`] for a D x D matrix given column-major in `m` (D^2 values)
/// with right-hand side `b` and solution `x` (D values each); false if the
/// lengths differ or M is not positive definite (a pivot <= 0 or NaN).
///
/// Cholesky-Crout, column by column: for j = 0..D,
/// `l_jj = sqrt(m_jj - sum_{k<j} l_jk^2)` and, for i > j,
/// `l_ij = (m_ij - sum_{k<j} l_ik l_jk) / l_jj`; then forward substitution
/// `y_i = (b_i - sum_{k<i} l_ik y_k) / l_ii` and back substitution
/// `x_i = (y_i - sum_{k>i} l_ki x_k) / l_ii`. About D^3/3 + 2 D^2 flops and
/// D square roots; no allocation. D is at most 10.
fn cholesky_solve_fixed<S: Real, const D: usize>(m: &[S], b: &[S], x: &mut [S]) -> bool {
    const { assert!(D <= 10, "one `factor_column` call per column, 10 at most") };
    if m.len() != D * D || b.len() != D || x.len() != D {
        return false;
    }
    // l[c][r]: column-major like `m`; only r >= c is used.
    let mut l = [[S::zero(); D]; D];
    for (col, src) in l.iter_mut().zip(m.chunks_exact(D)) {
        col.copy_from_slice(src);
    }
    let mut inv_diag = [S::zero(); D];
    // One call per column with its index a constant: every loop of a column
    // then has constant bounds and the compiler unrolls the factorization
    // completely (as one loop over j it kept the short inner loops, at more
    // than twice the instructions). Columns from D on do nothing.
    let factored = factor_column::<S, D, 0>(&mut l, &mut inv_diag)
        && factor_column::<S, D, 1>(&mut l, &mut inv_diag)
        && factor_column::<S, D, 2>(&mut l, &mut inv_diag)
        && factor_column::<S, D, 3>(&mut l, &mut inv_diag)
        && factor_column::<S, D, 4>(&mut l, &mut inv_diag)
        && factor_column::<S, D, 5>(&mut l, &mut inv_diag)
        && factor_column::<S, D, 6>(&mut l, &mut inv_diag)
        && factor_column::<S, D, 7>(&mut l, &mut inv_diag)
        && factor_column::<S, D, 8>(&mut l, &mut inv_diag)
        && factor_column::<S, D, 9>(&mut l, &mut inv_diag);
    if !factored {
        return false;
    }
    let mut y = [S::zero(); D];
    for i in 0..D {
        let mut v = b[i];
        for (col, y_k) in l[..i].iter().zip(&y[..i]) {
            v -= col[i] * *y_k;
        }
        y[i] = v * inv_diag[i];
    }
    for i in (0..D).rev() {
        let mut v = y[i];
        for (l_ki, x_k) in l[i][i + 1..].iter().zip(&y[i + 1..]) {
            v -= *l_ki * *x_k;
        }
        y[i] = v * inv_diag[i];
    }
    x.copy_from_slice(&y);
    true
}

/// Column J of [`cholesky_solve_fixed`]'s factor, columns 0..J being final:
/// `l_JJ = sqrt(m_JJ - sum_{k<J} l_Jk^2)`, `1 / l_JJ` into `inv_diag[J]` and
/// `l_iJ = (m_iJ - sum_{k<J} l_ik l_Jk) / l_JJ` for i > J. False if the
/// pivot is <= 0 or NaN; nothing to do (true) for J >= D.
#[inline(always)]
fn factor_column<S: Real, const D: usize, const J: usize>(
    l: &mut [[S; D]; D],
    inv_diag: &mut [S; D],
) -> bool {
    if J >= D {
        return true;
    }
    let (done, rest) = l.split_at_mut(J);
    let col_j = &mut rest[0];
    let mut pivot = col_j[J];
    for col in done.iter() {
        pivot -= col[J] * col[J];
    }
    if pivot.re().is_nan() || pivot.re() <= 0.0 {
        return false;
    }
    let l_jj = pivot.sqrt();
    col_j[J] = l_jj;
    let inv = S::one() / l_jj;
    inv_diag[J] = inv;
    for i in (J + 1)..D {
        let mut v = col_j[i];
        for col in done.iter() {
            v -= col[i] * col[J];
        }
        col_j[i] = v * inv;
    }
    true
}

/// Cholesky's factorization M = L L^T in place (the same algorithm as
/// [`cholesky_solve_fixed`], for any size) of the d x d symmetric positive
/// definite `m`, column-major, reading its lower triangle: L overwrites
/// the lower triangle. False if the lengths differ or M is not positive
/// definite (a pivot <= 0 or NaN); no allocation.
pub(in crate::model) fn cholesky_in_place(m: &mut [f64], d: usize) -> bool {
    if m.len() != d * d {
        return false;
    }
    for j in 0..d {
        let mut pivot = m[j * d + j];
        for k in 0..j {
            pivot -= m[k * d + j] * m[k * d + j];
        }
        if pivot.is_nan() || pivot <= 0.0 {
            return false;
        }
        let l_jj = pivot.sqrt();
        m[j * d + j] = l_jj;
        for i in (j + 1)..d {
            let mut v = m[j * d + i];
            for k in 0..j {
                v -= m[k * d + i] * m[k * d + j];
            }
            m[j * d + i] = v / l_jj;
        }
    }
    true
}

/// Solves L L^T x = b in place of `b`, with L from [`cholesky_in_place`]
/// (d x d, column-major): forward then back substitution. Does nothing if
/// the lengths differ.
pub(in crate::model) fn cholesky_solve_in_place(l: &[f64], d: usize, b: &mut [f64]) {
    if l.len() != d * d || b.len() != d {
        return;
    }
    for i in 0..d {
        let mut v = b[i];
        for k in 0..i {
            v -= l[k * d + i] * b[k];
        }
        b[i] = v / l[i * d + i];
    }
    for i in (0..d).rev() {
        let mut v = b[i];
        for k in (i + 1)..d {
            v -= l[i * d + k] * b[k];
        }
        b[i] = v / l[i * d + i];
    }
}

/// LU factorization with partial pivoting, P A = L U, in place of the
/// m x m matrix `a` (row-major; Golub and Van Loan, *Matrix Computations*,
/// 4th ed., alg. 3.4.1): U in the upper triangle, the multipliers of the
/// unit lower L below it, whole rows swapped, the row swapped with row k at
/// step k in `piv[k]`. False if the lengths differ or a pivot is zero or
/// not finite (A singular to working precision); no allocation (nalgebra's
/// `LU::new` allocates the permutation of a dynamically sized matrix at
/// every factorization, once per step of the integrator).
pub(in crate::model) fn lu_in_place(a: &mut [f64], piv: &mut [usize], m: usize) -> bool {
    if a.len() != m * m || piv.len() != m {
        return false;
    }
    for k in 0..m {
        let mut p = k;
        let mut best = a[k * m + k].abs();
        for r in (k + 1)..m {
            let v = a[r * m + k].abs();
            if v > best {
                best = v;
                p = r;
            }
        }
        if !(best.is_finite() && best > 0.0) {
            return false;
        }
        piv[k] = p;
        if p != k {
            for c in 0..m {
                a.swap(k * m + c, p * m + c);
            }
        }
        let inv = 1.0 / a[k * m + k];
        for r in (k + 1)..m {
            let l = a[r * m + k] * inv;
            a[r * m + k] = l;
            for c in (k + 1)..m {
                a[r * m + c] -= l * a[k * m + c];
            }
        }
    }
    true
}

/// Solves A x = b in place of `b` with the factors of [`lu_in_place`]: the
/// row swaps in order, then L and U. Does nothing if the lengths differ.
pub(in crate::model) fn lu_solve_in_place(lu: &[f64], piv: &[usize], m: usize, b: &mut [f64]) {
    if lu.len() != m * m || piv.len() != m || b.len() != m {
        return;
    }
    for (k, &p) in piv.iter().enumerate() {
        if p < m {
            b.swap(k, p);
        }
    }
    for i in 0..m {
        let mut v = b[i];
        for k in 0..i {
            v -= lu[i * m + k] * b[k];
        }
        b[i] = v;
    }
    for i in (0..m).rev() {
        let mut v = b[i];
        for k in (i + 1)..m {
            v -= lu[i * m + k] * b[k];
        }
        b[i] = v / lu[i * m + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::test_support::Rng;

    /// M = A A^T + d I with A uniform in [-1, 1): symmetric positive definite
    /// with eigenvalues in [d, d + |A|^2] <= [d, d + d^2], so cond(M) <= 1 + d.
    fn spd(d: usize, rng: &mut Rng) -> DMatrix<f64> {
        let a = DMatrix::from_fn(d, d, |_, _| rng.next());
        &a * a.transpose() + DMatrix::identity(d, d) * d as f64
    }

    #[test]
    fn solve_spd_matches_nalgebra_for_every_size() {
        // Both are backward-stable Cholesky solves: their solutions agree to
        // a few eps * cond(M) <= 11 eps (d <= 10), relative to |x|;
        // 1e-13 leaves a margin of about 40. d = 12 takes the nalgebra path,
        // d = 1 and 6 check the bounds of the fixed-size dispatch.
        let mut rng = Rng(0x1234_5678_9abc_def1);
        for d in [1, 6, 7, 8, 9, 10, 12] {
            for _ in 0..10 {
                let m = spd(d, &mut rng);
                let b = DVector::from_fn(d, |_, _| rng.next());
                let expect = m.clone().cholesky().expect("SPD").solve(&b);
                let mut work = m.clone();
                let mut x = DVector::zeros(d);
                assert!(solve_spd(&mut work, &b, &mut x), "d = {d}");
                assert!(
                    (&x - &expect).norm() <= 1e-13 * expect.norm(),
                    "d = {d}: {x} vs {expect}"
                );
                // The residual of the solve itself (backward stability).
                assert!((&m * &x - &b).norm() <= 1e-13 * m.norm() * x.norm());
            }
        }
    }

    /// Cholesky-Crout as one loop over the columns (the form the kernel
    /// had before its columns were unrolled), with the same operations in
    /// the same order as [`cholesky_solve_fixed`].
    fn crout_by_loop(m: &DMatrix<f64>, b: &DVector<f64>) -> DVector<f64> {
        let d = m.nrows();
        let mut l = m.clone();
        let mut inv_diag = vec![0.0; d];
        for j in 0..d {
            let mut pivot = l[(j, j)];
            for k in 0..j {
                pivot -= l[(j, k)] * l[(j, k)];
            }
            let l_jj = pivot.sqrt();
            l[(j, j)] = l_jj;
            inv_diag[j] = 1.0 / l_jj;
            for i in (j + 1)..d {
                let mut v = l[(i, j)];
                for k in 0..j {
                    v -= l[(i, k)] * l[(j, k)];
                }
                l[(i, j)] = v * inv_diag[j];
            }
        }
        let mut y = b.clone();
        for i in 0..d {
            let mut v = b[i];
            for k in 0..i {
                v -= l[(i, k)] * y[k];
            }
            y[i] = v * inv_diag[i];
        }
        for i in (0..d).rev() {
            let mut v = y[i];
            for k in (i + 1)..d {
                v -= l[(k, i)] * y[k];
            }
            y[i] = v * inv_diag[i];
        }
        y
    }

    #[test]
    fn the_unrolled_columns_solve_bit_for_bit_as_one_loop() {
        let mut rng = Rng(0x5eed_c0de_0bad_f00d);
        for d in 7..=10 {
            for _ in 0..20 {
                let m = spd(d, &mut rng);
                let b = DVector::from_fn(d, |_, _| rng.next());
                let mut x = DVector::zeros(d);
                assert!(solve_spd(&mut m.clone(), &b, &mut x), "d = {d}");
                let expect = crout_by_loop(&m, &b);
                assert_eq!(x.map(f64::to_bits), expect.map(f64::to_bits), "d = {d}");
            }
        }
    }

    #[test]
    fn solve_spd_rejects_matrices_that_are_not_positive_definite() {
        for d in [8, 12] {
            let b = DVector::from_element(d, 1.0);
            let mut x = DVector::zeros(d);
            // Indefinite: one negative eigenvalue.
            let mut m = DMatrix::identity(d, d);
            m[(d - 1, d - 1)] = -1.0;
            assert!(!solve_spd(&mut m, &b, &mut x), "d = {d}");
            // Singular: a zero pivot.
            let mut m = DMatrix::identity(d, d);
            m[(3, 3)] = 0.0;
            assert!(!solve_spd(&mut m, &b, &mut x), "d = {d}");
            // NaN.
            let mut m = DMatrix::identity(d, d);
            m[(2, 2)] = f64::NAN;
            assert!(!solve_spd(&mut m, &b, &mut x), "d = {d}");
            // Mismatched lengths are refused, not indexed.
            let mut m = DMatrix::identity(d, d);
            let mut short = DVector::zeros(d - 1);
            assert!(!solve_spd(&mut m, &b, &mut short), "d = {d}");
        }
    }
    #[test]
    fn the_slice_factorizations_solve_to_rounding() {
        // Cholesky of SPD matrices and LU with partial pivoting of general
        // ones, d = 1 to 12: residuals of a backward-stable solve, a few
        // eps |A| |x| (1e-13 leaves a margin of about 40, as above; the
        // general matrices A + d I are diagonally dominant on average,
        // cond well below 1e2).
        let mut rng = Rng(0x0bad_5eed_1234_5678);
        for d in 1..=12 {
            let m = spd(d, &mut rng);
            let b = DVector::from_fn(d, |_, _| rng.next());
            let mut l = m.as_slice().to_vec();
            assert!(cholesky_in_place(&mut l, d), "d = {d}");
            let mut x = b.as_slice().to_vec();
            cholesky_solve_in_place(&l, d, &mut x);
            let x = DVector::from_vec(x);
            assert!(
                (&m * &x - &b).norm() <= 1e-13 * m.norm() * x.norm(),
                "d = {d}"
            );

            let a = DMatrix::from_fn(d, d, |_, _| rng.next()) + DMatrix::identity(d, d);
            // Row-major for the LU.
            let mut lu: Vec<f64> = (0..d * d).map(|k| a[(k / d, k % d)]).collect();
            let mut piv = vec![0; d];
            assert!(lu_in_place(&mut lu, &mut piv, d), "d = {d}");
            let mut x = b.as_slice().to_vec();
            lu_solve_in_place(&lu, &piv, d, &mut x);
            let x = DVector::from_vec(x);
            assert!(
                (&a * &x - &b).norm() <= 1e-13 * a.norm() * x.norm(),
                "d = {d}"
            );
        }
        // Refusals: not positive definite, singular, NaN, wrong lengths.
        let mut m = vec![1.0, 0.0, 0.0, -1.0];
        assert!(!cholesky_in_place(&mut m, 2));
        let mut m = vec![1.0, 2.0, 2.0, 4.0];
        let mut piv = vec![0; 2];
        assert!(!lu_in_place(&mut m, &mut piv, 2));
        let mut m = vec![f64::NAN, 0.0, 0.0, 1.0];
        assert!(!lu_in_place(&mut m, &mut piv, 2));
        assert!(!cholesky_in_place(&mut [1.0; 3], 2));
        assert!(!lu_in_place(&mut [1.0; 4], &mut [0; 1], 2));
    }
}
