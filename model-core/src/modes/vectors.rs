//! Eigenvalues of a model with every mode's residual checked, and the vector of any mode from
//! that check (what propensity solves per sample: the disc wave of its squealing modes).
//!
//! Undamped: the standard form `A = L^-1 K L^-T` and its real Schur form `A = Z T Z^T` (the
//! bounded iteration of `modes::schur`); the residual check every other command makes
//! needs the right vector of every mode (one back-substitution on `T` each, then `Z` and
//! `L^-T`), so those vectors, packed as real columns, are kept: a mode's shape is then a column
//! copy, with no second solve. Damped: [`solve_damped`] with right vectors, which checks every
//! residual itself, and its vectors.

use crate::model::{Layout, Model};
use crate::modes::classify::{disc_wave, s_from_nu, DiscWave};
use crate::modes::eigen::{packed_residuals, TRUSTED_RESIDUAL};
use crate::modes::schur::{real_schur, right_vectors_packed};
use crate::modes::{solve_damped, Magnitudes, SolveError, StandardForm, Want};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// The eigenvalues `s` of one solve whose every residual is at most [`TRUSTED_RESIDUAL`], with
/// the right vectors that check computed.
pub struct Vectors {
    /// Eigenvalues `s`, 1/s (undamped in the solver's order, damped by frequency).
    pub s: Vec<Complex64>,
    /// The right vectors in dof coordinates, column `j` for `s[j]`.
    shapes: Shapes,
}

/// How the right vectors are held.
enum Shapes {
    /// Undamped: packed real columns (a real mode one column; a complex pair its `+wi` vector's
    /// real and imaginary parts in two), with per mode its first column and the sign of the
    /// imaginary part (`0` real, `+1` the `+wi` member, `-1` its conjugate).
    Packed {
        p: DMatrix<f64>,
        column: Vec<(usize, f64)>,
    },
    /// Damped: one complex column per mode.
    Columns(DMatrix<Complex64>),
}

impl Vectors {
    /// The eigenvalues of a model and their right vectors, once every mode's residual is at most
    /// [`TRUSTED_RESIDUAL`] (the check every other command makes); otherwise the solver's
    /// [`SolveError::Inaccurate`].
    pub fn solve<M: Model + ?Sized>(model: &M) -> Result<Vectors, SolveError> {
        let (mass, stiffness) = (model.mass(), model.stiffness());
        match model.damping_parts() {
            Some(damping) => {
                // `solve_damped` with vectors checks every residual itself.
                let sol = solve_damped(&mass, &stiffness, &damping, Want::RIGHT)?;
                let n = mass.nrows();
                let right = sol.right.unwrap_or_else(|| DMatrix::zeros(n, 0));
                Ok(Vectors {
                    s: sol.s,
                    shapes: Shapes::Columns(right),
                })
            }
            None => {
                let sf = StandardForm::new(&mass, &stiffness)?;
                let schur = real_schur(sf.a, true)?;
                let nu = schur.eigenvalues();
                let s: Vec<Complex64> = nu.iter().copied().map(s_from_nu).collect();
                if let Some(&value) = s.iter().find(|z| !(z.re.is_finite() && z.im.is_finite())) {
                    return Err(SolveError::NonFiniteEigenvalue {
                        value,
                        magnitudes: Magnitudes::of(&[("M", &mass), ("K", &stiffness)]),
                    });
                }
                let p = sf.metric.to_dofs_real(right_vectors_packed(&schur));
                let residuals = packed_residuals(&mass, &stiffness, &nu, &p);
                check_trusted(&s, &residuals, &[("M", &mass), ("K", &stiffness)])?;
                let column = packed_columns(&schur.wi);
                Ok(Vectors {
                    s,
                    shapes: Shapes::Packed { p, column },
                })
            }
        }
    }

    /// The right vector (unit 2-norm, dof coordinates) of mode `j` (of `s[j]`), or `None` for
    /// no such mode or a zero vector.
    pub fn vector(&self, j: usize) -> Option<DVector<Complex64>> {
        let v = match &self.shapes {
            Shapes::Packed { p, column } => {
                let &(c, sign) = column.get(j)?;
                DVector::from_fn(p.nrows(), |i, _| {
                    let im = if sign == 0.0 {
                        0.0
                    } else {
                        sign * p[(i, c + 1)]
                    };
                    Complex64::new(p[(i, c)], im)
                })
            }
            Shapes::Columns(q) => (j < q.ncols()).then(|| q.column(j).into_owned())?,
        };
        let norm = v.norm();
        (norm.is_finite() && norm > 0.0).then(|| v / Complex64::new(norm, 0.0))
    }

    /// The disc wave of mode `j` on `layout` ([`disc_wave`] of [`Vectors::vector`]).
    pub fn disc_wave(&self, layout: &Layout, j: usize) -> Option<DiscWave> {
        layout.disc()?;
        disc_wave(layout, &self.vector(j)?)
    }
}

/// Per mode (eigenvalue order of a real Schur form with imaginary parts `wi`), its first packed
/// column and the sign of its imaginary part, as [`right_vectors_packed`] packs them.
fn packed_columns(wi: &[f64]) -> Vec<(usize, f64)> {
    let n = wi.len();
    let mut out = Vec::with_capacity(n);
    let mut j = 0;
    while j < n {
        if wi[j] != 0.0 && j + 1 < n {
            out.push((j, 1.0));
            out.push((j, -1.0));
            j += 2;
        } else {
            out.push((j, 0.0));
            j += 1;
        }
    }
    out
}

/// The mode of largest residual (or a NaN one) when it exceeds [`TRUSTED_RESIDUAL`], as the
/// solver's error (its mode numbered by frequency, as the tables count).
fn check_trusted(
    s: &[Complex64],
    residuals: &[f64],
    matrices: &[(&'static str, &DMatrix<f64>)],
) -> Result<(), SolveError> {
    let worst = (0..residuals.len())
        .filter(|&j| residuals[j].is_nan() || residuals[j] > TRUSTED_RESIDUAL)
        .max_by(|&a, &b| residuals[a].total_cmp(&residuals[b]).then(b.cmp(&a)));
    let Some(j) = worst else {
        return Ok(());
    };
    let mode = s
        .iter()
        .filter(|z| crate::modes::by_frequency(z, &s[j]).is_lt())
        .count();
    Err(SolveError::Inaccurate {
        mode,
        s: s[j],
        residual: residuals[j],
        magnitudes: Magnitudes::of(matrices),
    })
}

#[cfg(test)]
pub(crate) mod reference {
    //! The road the vectors took before they were kept from the residual check: inverse
    //! iteration at each eigenvalue (on `T` undamped, on the quadratic damped), the reference
    //! the classification of every sample is compared with.

    use crate::model::DampingParts;
    use crate::modes::standard::MassMetric;
    use faer::linalg::solvers::Solve;
    use nalgebra::{DMatrix, DVector};
    use num_complex::Complex64;

    /// Relative shift of the inverse-iteration eigenvalue, so the factor is not exactly singular.
    const SHIFT: f64 = 1e-10;
    /// Inverse-iteration steps (near an eigenvalue one step nearly converges; three are plenty).
    const STEPS: usize = 3;

    /// The right vector (unit 2-norm, dofs) of the mode `s` of `A = Z T Z^T`, by inverse iteration.
    pub(crate) fn schur_vector(
        t: &DMatrix<f64>,
        z: &DMatrix<f64>,
        metric: &MassMetric,
        s: Complex64,
    ) -> Option<DVector<Complex64>> {
        let nu = -(s * s) * Complex64::new(1.0 + SHIFT, SHIFT);
        let w = hessenberg_inverse_iteration(t, nu)?;
        let n = z.nrows();
        let y = DMatrix::from_fn(n, 1, |i, _| {
            (0..n).map(|k| w[k] * z[(i, k)]).sum::<Complex64>()
        });
        let v = metric.to_dofs(y).column(0).into_owned();
        let norm = v.norm();
        (norm.is_finite() && norm > 0.0).then(|| v / Complex64::new(norm, 0.0))
    }

    /// Inverse iteration on the upper Hessenberg `h - nu I` (LU with partial pivoting, where only
    /// rows `k` and `k + 1` hold column `k` below the diagonal).
    pub(crate) fn hessenberg_inverse_iteration(
        h: &DMatrix<f64>,
        nu: Complex64,
    ) -> Option<Vec<Complex64>> {
        let n = h.nrows();
        // Row-major copy: the elimination and the back-substitution walk rows.
        let mut t: Vec<Complex64> = (0..n * n)
            .map(|ij| {
                let (i, j) = (ij / n, ij % n);
                let x = Complex64::new(h[(i, j)], 0.0);
                if i == j {
                    x - nu
                } else {
                    x
                }
            })
            .collect();
        let mut swap = vec![false; n];
        let mut factor = vec![Complex64::new(0.0, 0.0); n];
        // A pivot this small stands for an exact zero (the shifted matrix is nearly singular by
        // design; a tiny pivot just makes that direction dominate, as inverse iteration wants).
        let tiny = (f64::EPSILON * h.norm() * 1e-6).max(f64::MIN_POSITIVE);
        for k in 0..n.saturating_sub(1) {
            if t[(k + 1) * n + k].norm() > t[k * n + k].norm() {
                swap[k] = true;
                for j in k..n {
                    t.swap(k * n + j, (k + 1) * n + j);
                }
            }
            if t[k * n + k].norm() < tiny {
                t[k * n + k] = Complex64::new(tiny, 0.0);
            }
            let l = t[(k + 1) * n + k] / t[k * n + k];
            factor[k] = l;
            for j in k..n {
                let a = t[k * n + j];
                t[(k + 1) * n + j] -= l * a;
            }
        }
        if n > 0 && t[(n - 1) * n + n - 1].norm() < tiny {
            t[(n - 1) * n + n - 1] = Complex64::new(tiny, 0.0);
        }
        let mut x: Vec<Complex64> = (0..n)
            .map(|i| Complex64::new(1.0, 0.1 * i as f64))
            .collect();
        for _ in 0..STEPS {
            for k in 0..n.saturating_sub(1) {
                if swap[k] {
                    x.swap(k, k + 1);
                }
                let a = x[k];
                x[k + 1] -= factor[k] * a;
            }
            for i in (0..n).rev() {
                let mut acc = x[i];
                for j in i + 1..n {
                    acc -= t[i * n + j] * x[j];
                }
                x[i] = acc / t[i * n + i];
            }
            let norm = x.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
            if !norm.is_finite() || norm == 0.0 {
                return None;
            }
            for z in &mut x {
                *z /= norm;
            }
        }
        Some(x)
    }

    /// Inverse iteration `Q(sigma) y = M x` on the damped quadratic problem (dense complex LU).
    pub(crate) fn quadratic_inverse_iteration(
        mass: &DMatrix<f64>,
        stiffness: &DMatrix<f64>,
        damping: &DampingParts,
        s: Complex64,
    ) -> Option<DVector<Complex64>> {
        let n = mass.nrows();
        let sigma = s * Complex64::new(1.0 + SHIFT, SHIFT);
        let sigma2 = sigma * sigma;
        let a = faer::Mat::<Complex64>::from_fn(n, n, |i, j| {
            Complex64::new(stiffness[(i, j)], damping.k_imag[(i, j)])
                + sigma2 * mass[(i, j)]
                + sigma * damping.c[(i, j)]
        });
        let lu = a.partial_piv_lu();
        let mut x: Vec<Complex64> = (0..n)
            .map(|i| Complex64::new(1.0, 0.1 * i as f64))
            .collect();
        for _ in 0..STEPS {
            let mx = faer::Mat::<Complex64>::from_fn(n, 1, |i, _| {
                (0..n).map(|j| x[j] * mass[(i, j)]).sum()
            });
            let y = lu.solve(&mx);
            let norm = (0..n).map(|i| y[(i, 0)].norm_sqr()).sum::<f64>().sqrt();
            if !norm.is_finite() || norm == 0.0 {
                return None;
            }
            x = (0..n).map(|i| y[(i, 0)] / norm).collect();
        }
        Some(DVector::from_vec(x))
    }
}

#[cfg(test)]
mod tests {
    use super::reference::{quadratic_inverse_iteration, schur_vector};
    use super::*;
    use crate::modes::{solve, StandardForm};
    use crate::spec::{BodyKind, Value};
    use crate::{brakes, RuntimeModel};

    /// `|q^H r| / (|q| |r|)`: 1 for the same direction.
    fn alignment(q: &DVector<Complex64>, r: &DVector<Complex64>) -> f64 {
        q.dotc(r).norm() / (q.norm() * r.norm())
    }

    #[test]
    fn kept_vectors_are_the_solver_s_and_the_inverse_iteration_s() {
        let model = RuntimeModel::new(&brakes::calibrated()).unwrap();
        let layout = model.layout();
        let (m, k) = (model.mass(), model.stiffness());
        let sol = solve(&m, &k, Want::RIGHT).unwrap();
        let right = sol.right.unwrap();
        let v = Vectors::solve(&model).unwrap();
        let sf = StandardForm::new(&m, &k).unwrap();
        let schur = real_schur(sf.a, true).unwrap();
        let z = schur.z.as_ref().unwrap();
        assert_eq!(v.s.len(), m.nrows());
        for (j, &s) in v.s.iter().enumerate() {
            let i = (0..sol.s.len())
                .min_by(|&a, &b| (sol.s[a] - s).norm().total_cmp(&(sol.s[b] - s).norm()))
                .unwrap();
            let q = v.vector(j).unwrap();
            assert!((q.norm() - 1.0).abs() < 1e-12, "mode {j}: not unit");
            let r = right.column(i).into_owned();
            let dot = alignment(&q, &r);
            assert!(
                (dot - 1.0).abs() < 1e-6,
                "mode {j}: {dot} against the solver"
            );
            let old = schur_vector(&schur.t, z, &sf.metric, s).unwrap();
            let dot = alignment(&q, &old);
            assert!(
                (dot - 1.0).abs() < 1e-6,
                "mode {j}: {dot} against inverse iteration"
            );
            // The residual of the kept vector itself: it is a vector of `s[j]`, not of its
            // conjugate partner (which has the opposite wave).
            let nu = -(s * s);
            let r = crate::modes::eigen::residual(&m, &k, nu, &q);
            assert!(r < 1e-12, "mode {j}: residual {r:e}");
            let (a, b) = (v.disc_wave(&layout, j), disc_wave(&layout, &old));
            assert_eq!(
                a.map(|w| (w.nodal_diameters, crate::modes::wave_name(w.direction))),
                b.map(|w| (w.nodal_diameters, crate::modes::wave_name(w.direction))),
                "mode {j}"
            );
        }
        assert!(v.vector(m.nrows()).is_none());
    }

    #[test]
    fn damped_vectors_are_the_quadratic_inverse_iteration_s() {
        let mut spec = brakes::calibrated();
        for body in &mut spec.bodies {
            match &mut body.kind {
                BodyKind::Disc(d) => d.damping_ratio = Some(Value::Num(0.01)),
                BodyKind::Pad(p) => p.damping_ratio = Some(Value::Num(0.01)),
                _ => {}
            }
        }
        let model = RuntimeModel::new(&spec).unwrap();
        let layout = model.layout();
        let damping = model.damping_parts().expect("a damped brake");
        let (m, k) = (model.mass(), model.stiffness());
        let v = Vectors::solve(&model).unwrap();
        assert_eq!(v.s.len(), m.nrows());
        for (j, &s) in v.s.iter().enumerate() {
            let q = v.vector(j).unwrap();
            let old = quadratic_inverse_iteration(&m, &k, &damping, s).unwrap();
            let dot = alignment(&q, &old);
            assert!((dot - 1.0).abs() < 1e-6, "mode {j}: {dot}");
            let w = |q: &DVector<Complex64>| {
                disc_wave(&layout, q)
                    .map(|w| (w.nodal_diameters, crate::modes::wave_name(w.direction)))
            };
            assert_eq!(w(&q), w(&old), "mode {j}");
        }
    }

    #[test]
    fn damped_inverse_iteration_solves_the_quadratic() {
        let n = 3;
        let mass = DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, 2.0, 1.5]));
        let stiffness =
            DMatrix::from_row_slice(3, 3, &[40.0, -3.0, 1.0, -2.0, 55.0, -4.0, 2.0, -1.0, 70.0]);
        let damping = crate::model::DampingParts {
            c: DMatrix::from_fn(n, n, |i, j| if i == j { 0.3 } else { 0.05 }),
            k_imag: DMatrix::zeros(n, n),
        };
        let s = crate::modes::damped_eigenvalues(&mass, &stiffness, &damping).unwrap();
        for &z in &s {
            let q = quadratic_inverse_iteration(&mass, &stiffness, &damping, z).unwrap();
            let qm = |x: &DMatrix<f64>| x.map(|v| Complex64::new(v, 0.0));
            let r = (qm(&mass) * z * z + qm(&damping.c) * z + qm(&stiffness)) * &q;
            assert!(r.norm() < 1e-6 * stiffness.norm(), "{z}: {}", r.norm());
        }
    }
}
