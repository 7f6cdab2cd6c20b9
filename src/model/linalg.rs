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
pub(super) fn solve_spd<S: Real>(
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
/// D square roots; no allocation.
fn cholesky_solve_fixed<S: Real, const D: usize>(m: &[S], b: &[S], x: &mut [S]) -> bool {
    if m.len() != D * D || b.len() != D || x.len() != D {
        return false;
    }
    // l[c][r]: column-major like `m`; only r >= c is used.
    let mut l = [[S::zero(); D]; D];
    for (c, col) in l.iter_mut().enumerate() {
        col.copy_from_slice(&m[c * D..(c + 1) * D]);
    }
    let mut inv_diag = [S::zero(); D];
    for j in 0..D {
        // Columns 0..j are final; column j is being computed.
        let (done, rest) = l.split_at_mut(j);
        let col_j = &mut rest[0];
        let mut pivot = col_j[j];
        for col in done.iter() {
            pivot -= col[j] * col[j];
        }
        if pivot.re().is_nan() || pivot.re() <= 0.0 {
            return false;
        }
        let l_jj = pivot.sqrt();
        col_j[j] = l_jj;
        let inv = S::one() / l_jj;
        inv_diag[j] = inv;
        for i in (j + 1)..D {
            let mut v = col_j[i];
            for col in done.iter() {
                v -= col[i] * col[j];
            }
            col_j[i] = v * inv;
        }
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
}
