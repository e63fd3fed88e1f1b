//! Faster solution paths for studies that solve many nearby problems (sweeps, maps).
//!
//! [`eigenvalues`] returns the `s` of every mode without vectors through nalgebra's real Schur
//! form: at 66 dofs it takes about half the time of faer's eigenvalue-only path. Vectors still
//! come from [`super::eigen::solve`] (faer); [`align_vectors`] lines faer's columns up with a
//! list of `s` from this path, so a study can mix the two.

use super::classify::s_from_nu;
use super::eigen::SolveError;
use nalgebra::DMatrix;
use num_complex::Complex64;

/// The standard-form matrix `A = L^-1 K L^-T` (`M = L L^T`) whose eigenvalues are `nu`.
pub fn standard_form(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
) -> Result<DMatrix<f64>, SolveError> {
    let n = mass.nrows();
    if mass.iter().any(|x| !x.is_finite()) {
        return Err(SolveError::NonFinite("mass"));
    }
    if stiffness.iter().any(|x| !x.is_finite()) {
        return Err(SolveError::NonFinite("stiffness"));
    }
    // Diagonal up to round-off (see `eigen::DIAGONAL_MASS_TOLERANCE`): an exact-zero test
    // sent the brakes' masses, orthogonal only to round-off, through Cholesky and an inverse.
    if super::eigen::is_diagonal(mass) {
        if (0..n).any(|i| mass[(i, i)] <= 0.0) {
            return Err(SolveError::MassNotPositive);
        }
        let d: Vec<f64> = (0..n).map(|i| mass[(i, i)].sqrt().recip()).collect();
        Ok(DMatrix::from_fn(n, n, |i, j| {
            d[i] * stiffness[(i, j)] * d[j]
        }))
    } else {
        let chol = nalgebra::Cholesky::new(mass.clone()).ok_or(SolveError::MassNotPositive)?;
        let linv = chol.l().try_inverse().ok_or(SolveError::MassNotPositive)?;
        Ok(&linv * stiffness * linv.transpose())
    }
}

/// Sort order of every mode list in the studies: by frequency, then by decreasing growth.
pub fn by_frequency(a: &Complex64, b: &Complex64) -> std::cmp::Ordering {
    a.im.total_cmp(&b.im).then(b.re.total_cmp(&a.re))
}

/// Eigenvalues `s` of `s^2 M q + K q = 0` (no vectors), sorted by [`by_frequency`].
pub fn eigenvalues(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
) -> Result<Vec<Complex64>, SolveError> {
    let a = standard_form(mass, stiffness)?;
    let nu = a.complex_eigenvalues();
    if nu.iter().any(|z| !z.re.is_finite() || !z.im.is_finite()) {
        return Err(SolveError::NoConvergence);
    }
    let mut s: Vec<Complex64> = nu.iter().map(|&z| s_from_nu(z)).collect();
    s.sort_by(by_frequency);
    Ok(s)
}

/// Right vectors (columns, unit 2-norm) in the order of `s`: solves with faer and pairs each
/// of `s` with the nearest faer eigenvalue not yet taken. Also returns faer's `s`, in that order.
pub fn align_vectors(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    s: &[Complex64],
) -> Result<(DMatrix<Complex64>, Vec<Complex64>), SolveError> {
    let sol = super::eigen::solve(
        mass,
        stiffness,
        super::eigen::Want {
            right: true,
            left: false,
        },
    )?;
    let right = sol.right.expect("asked for");
    let theirs: Vec<Complex64> = sol.nu.iter().map(|&z| s_from_nu(z)).collect();
    let order = nearest_assignment(s, &theirs);
    let n = mass.nrows();
    let mut out = DMatrix::zeros(n, s.len());
    for (i, &j) in order.iter().enumerate() {
        out.set_column(i, &right.column(j));
    }
    Ok((out, order.iter().map(|&j| theirs[j]).collect()))
}

/// For each of `ours`, the index of a distinct entry of `theirs`, closest pairs first.
pub fn nearest_assignment(ours: &[Complex64], theirs: &[Complex64]) -> Vec<usize> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(ours.len() * theirs.len());
    for (i, a) in ours.iter().enumerate() {
        for (j, b) in theirs.iter().enumerate() {
            pairs.push(((a - b).norm(), i, j));
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
    let mut out = vec![usize::MAX; ours.len()];
    let mut taken = vec![false; theirs.len()];
    for (_, i, j) in pairs {
        if out[i] == usize::MAX && !taken[j] {
            out[i] = j;
            taken[j] = true;
        }
    }
    out
}
