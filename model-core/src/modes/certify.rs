//! The certificate of an eigenvalue: a first-order error bound from its backward error and its
//! condition number, and the three-state class it decides (docs/model.md 5.4).
//!
//! For the quadratic problem `P(s) = s^2 M + s C + K` and an approximate eigenpair `(s, x)` with
//! left vector `y` (`y^H P(s) = 0`), Tisseur (2000, "Backward error and condition of polynomial
//! eigenvalue problems", Linear Algebra Appl. 309, Theorems 1 and 5) gives, with the weights
//! `alpha(s) = |s|^2 ||M|| + |s| ||C|| + ||K||`:
//!
//! - the backward error `eta = ||P(s) x|| / (alpha(s) ||x||)`: the smallest relative change of
//!   `M`, `C`, `K` (each measured against its own norm) that makes `(s, x)` exact;
//! - the relative condition number
//!   `kappa = alpha(s) ||x|| ||y|| / (|s| |y^H P'(s) x|)`, `P'(s) = 2 s M + C`;
//! - to first order `|ds| <= kappa eta |s|`, that is
//!   `|ds| <= max(eta, u) alpha(s) ||x|| ||y|| / |y^H P'(s) x|`.
//!
//! `u` (machine epsilon) floors the backward error: the matrices themselves are rounded to
//! double precision, so no eigenvalue is determined better than `kappa u`, however small the
//! computed residual (a residual can cancel to zero; it cannot make the data exact). The floor is
//! what turns a stiffness of `1e30` next to bodies of `1e4` into bounds of `1e7` 1/s on the soft
//! modes, which the residual scaled by `||K||` hides.
//!
//! The undamped road solves `K x = nu M x` with `nu = -s^2`: its eigenvalue `nu` is simple where
//! `s = 0` is a double root of `P`, so the bound is taken on `nu` (the same formula with
//! `P(nu) = K - nu M`, `P' = -M`) and carried to `s` exactly: `|s - s'| |s + s'| = |nu - nu'|`
//! gives `|ds| <= min(sqrt(dnu), dnu / (|s| + sqrt(max(|s|^2 - dnu, 0))))`, which is
//! `dnu / (2 |s|)` (the quadratic formula above) when `dnu << |s|^2` and stays finite at `s = 0`.
//! Norms are Frobenius for the matrices (at least the 2-norm, so the bound only grows) and
//! 2-norms for vectors.

use crate::model::DampingParts;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// Whether a mode grows, decays, or cannot be told apart from round-off by its error bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum ModeClass {
    /// Growing beyond its error bound and the thresholds of [`super::classify::is_unstable`].
    Unstable,
    /// Not growing: its growth rate is below the thresholds, or negative beyond its bound.
    Stable,
    /// The error bound is at least `|Re s|` (and the mode would otherwise count as unstable
    /// or decaying): the sign of the growth rate is not determined.
    Unresolved,
}

impl ModeClass {
    /// The class of `s` with error bound `bound` (1/s): unresolved when the bound reaches
    /// `|Re s|` of a mode the thresholds would call unstable, or of a mode whose growth rate
    /// is above the thresholds' round-off band but could be of either sign.
    pub fn of(s: Complex64, bound: f64) -> ModeClass {
        // A NaN bound decides nothing.
        let undecided = bound.is_nan() || bound >= s.re.abs();
        if super::classify::is_unstable(s) {
            if undecided {
                ModeClass::Unresolved
            } else {
                ModeClass::Unstable
            }
        } else if undecided
            && bound > super::classify::UNSTABLE_GROWTH
            && bound > super::classify::UNSTABLE_RELATIVE * s.norm()
        {
            // The bound allows a growth rate above the thresholds: it could squeal.
            ModeClass::Unresolved
        } else {
            ModeClass::Stable
        }
    }

    /// `unstable`, `stable` or `unresolved`.
    pub fn name(self) -> &'static str {
        match self {
            ModeClass::Unstable => "unstable",
            ModeClass::Stable => "stable",
            ModeClass::Unresolved => "unresolved",
        }
    }
}

/// The matrices of `s^2 M + s C + K` (`K = K_re + i K_imag`) a certificate is taken against,
/// with their Frobenius norms computed once.
pub struct Problem<'a> {
    mass: &'a DMatrix<f64>,
    stiffness: &'a DMatrix<f64>,
    damping: Option<&'a DampingParts>,
    norms: (f64, f64, f64),
}

impl<'a> Problem<'a> {
    /// The problem `s^2 M + s C + K` (undamped when `damping` is `None`).
    pub fn new(
        mass: &'a DMatrix<f64>,
        stiffness: &'a DMatrix<f64>,
        damping: Option<&'a DampingParts>,
    ) -> Self {
        let (cn, kin) = damping.map_or((0.0, 0.0), |d| (d.c.norm(), d.k_imag.norm()));
        let kn = stiffness.norm().hypot(kin);
        Problem {
            mass,
            stiffness,
            damping,
            norms: (mass.norm(), cn, kn),
        }
    }

    /// `alpha(s) = |s|^2 ||M|| + |s| ||C|| + ||K||`.
    fn alpha(&self, s: Complex64) -> f64 {
        let (mn, cn, kn) = self.norms;
        s.norm_sqr() * mn + s.norm() * cn + kn
    }

    /// `(P(s) x, P'(s) x)` for the right vector `x`.
    fn apply(
        &self,
        s: Complex64,
        x: &DVector<Complex64>,
    ) -> (DVector<Complex64>, DVector<Complex64>) {
        let real = |a: &DMatrix<f64>| {
            let (re, im) = (a * x.map(|z| z.re), a * x.map(|z| z.im));
            DVector::from_fn(re.len(), |i, _| Complex64::new(re[i], im[i]))
        };
        let mx = real(self.mass);
        let mut p = real(self.stiffness) + &mx * (s * s);
        let mut dp = &mx * (s * 2.0);
        if let Some(d) = self.damping {
            let cx = real(&d.c);
            p += &cx * s + real(&d.k_imag) * Complex64::i();
            dp += cx;
        }
        (p, dp)
    }

    /// The first-order error bound of the eigenvalue `s` with right vector `x` and left vector
    /// `y` (module docs), 1/s; infinite when `y^H P'(s) x` vanishes (a defective eigenvalue, or
    /// `s = 0` on the damped road).
    pub fn bound(&self, s: Complex64, x: &DVector<Complex64>, y: &DVector<Complex64>) -> f64 {
        let (p, dp) = self.apply(s, x);
        let (xn, yn) = (x.norm(), y.norm());
        let alpha = self.alpha(s);
        let floor = f64::EPSILON * alpha * xn;
        let r = p.norm().max(floor);
        if self.damping.is_none() {
            // On nu = -s^2: |y^H P'(nu) x| = |y^H M x| = |y^H P'(s) x| / (2 |s|).
            let (re, im) = (self.mass * x.map(|z| z.re), self.mass * x.map(|z| z.im));
            let ymx: Complex64 = (0..x.len())
                .map(|i| y[i].conj() * Complex64::new(re[i], im[i]))
                .sum();
            let dnu = r * yn / ymx.norm();
            return nu_to_s(dnu, s.norm());
        }
        let ydpx: Complex64 = y.iter().zip(dp.iter()).map(|(a, b)| a.conj() * b).sum();
        let b = r * yn / ydpx.norm();
        if b.is_nan() {
            f64::INFINITY
        } else {
            b
        }
    }

    /// [`Problem::bound`] of every column of `right` and `left` with `s[j]`.
    pub fn bounds(
        &self,
        s: &[Complex64],
        right: &DMatrix<Complex64>,
        left: &DMatrix<Complex64>,
    ) -> Vec<f64> {
        s.iter()
            .enumerate()
            .map(|(j, &sj)| {
                self.bound(
                    sj,
                    &right.column(j).into_owned(),
                    &left.column(j).into_owned(),
                )
            })
            .collect()
    }
}

/// The bound on `s` from a bound `dnu` on `nu = -s^2` (module docs).
fn nu_to_s(dnu: f64, s_norm: f64) -> f64 {
    if dnu.is_nan() || dnu.is_infinite() {
        return f64::INFINITY;
    }
    let root = (s_norm * s_norm - dnu).max(0.0).sqrt();
    dnu.sqrt().min(dnu / (s_norm + root))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modes::{solve, solve_damped, Want};

    /// A non-normal 2-dof pair (eigenvectors 9 degrees apart): `K = [1 100; 0 1.21]`, `M = I`.
    fn skew() -> (DMatrix<f64>, DMatrix<f64>) {
        (
            DMatrix::identity(2, 2),
            DMatrix::from_row_slice(2, 2, &[1.0, 100.0, 0.0, 1.21]),
        )
    }

    /// `nu` of `K x = nu x` for a 2x2 `K`, closed form.
    fn nu_2x2(k: &DMatrix<f64>) -> [Complex64; 2] {
        let tr = k[(0, 0)] + k[(1, 1)];
        let det = k[(0, 0)] * k[(1, 1)] - k[(0, 1)] * k[(1, 0)];
        let disc = Complex64::new(tr * tr / 4.0 - det, 0.0).sqrt();
        [tr / 2.0 - disc, tr / 2.0 + disc]
    }

    #[test]
    fn the_bound_covers_the_error_of_a_perturbed_pair_and_is_not_loose() {
        // The exact pairs of K + dK are approximate pairs of K: their distance to the exact
        // eigenvalues of K (closed form) must be within the bound, and not far inside it.
        let (m, k) = skew();
        let exact: Vec<Complex64> = nu_2x2(&k).iter().map(|&nu| (-nu).sqrt()).collect();
        for eps in [1e-9, 1e-7, 1e-5] {
            let mut kp = k.clone();
            kp[(1, 0)] += eps;
            kp[(0, 0)] -= 0.5 * eps;
            let sol = solve(&m, &kp, Want::BOTH).unwrap();
            let (x, y) = (sol.right.unwrap(), sol.left.unwrap());
            let problem = Problem::new(&m, &k, None);
            for (j, &s) in sol.s.iter().enumerate() {
                let bound = problem.bound(s, &x.column(j).into_owned(), &y.column(j).into_owned());
                let err = exact
                    .iter()
                    .map(|e| (e - s).norm().min((e.conj() - s).norm()))
                    .fold(f64::INFINITY, f64::min);
                assert!(err <= bound, "eps {eps}: error {err:e} > bound {bound:e}");
                assert!(
                    bound <= 50.0 * err,
                    "eps {eps}: bound {bound:e} vs error {err:e}"
                );
            }
        }
    }

    #[test]
    fn the_bound_grows_with_the_condition_number() {
        // The same eigenvalues, normal (diagonal K) and non-normal: kappa is larger for the
        // non-normal pair by about 1 / sin(angle between its eigenvectors).
        let (m, k) = skew();
        let diag = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 1.21]));
        let bound_of = |k: &DMatrix<f64>| {
            let sol = solve(&m, k, Want::BOTH).unwrap();
            let (x, y) = (sol.right.unwrap(), sol.left.unwrap());
            Problem::new(&m, k, None).bound(
                sol.s[0],
                &x.column(0).into_owned(),
                &y.column(0).into_owned(),
            )
        };
        let (normal, skewed) = (bound_of(&diag), bound_of(&k));
        assert!(
            skewed > 100.0 * normal,
            "normal {normal:e}, skewed {skewed:e}"
        );
        assert!(normal < 1e-14, "{normal:e}");
    }

    #[test]
    fn damped_and_undamped_bounds_agree_without_damping() {
        let (m, k) = skew();
        let zero = DampingParts {
            c: DMatrix::zeros(2, 2),
            k_imag: DMatrix::zeros(2, 2),
        };
        let mut kp = k.clone();
        kp[(1, 0)] = 1e-6;
        let a = solve(&m, &kp, Want::BOTH).unwrap();
        let b = solve_damped(&m, &kp, &zero, Want::BOTH).unwrap();
        let (pa, pb) = (
            Problem::new(&m, &k, None),
            Problem::new(&m, &k, Some(&zero)),
        );
        for j in 0..2 {
            let ba = pa.bound(
                a.s[j],
                &a.right.as_ref().unwrap().column(j).into_owned(),
                &a.left.as_ref().unwrap().column(j).into_owned(),
            );
            let bb = pb.bound(
                b.s[j],
                &b.right.as_ref().unwrap().column(j).into_owned(),
                &b.left.as_ref().unwrap().column(j).into_owned(),
            );
            assert!((ba - bb).abs() <= 0.05 * ba, "{j}: {ba:e} vs {bb:e}");
        }
    }

    #[test]
    fn the_brake_is_certified_and_a_rigid_spring_leaves_its_soft_modes_unresolved() {
        use crate::modes::{complex_modes, modes_of};
        use crate::{brakes, Model, RuntimeModel};
        let modes = complex_modes(&RuntimeModel::new(&brakes::calibrated()).unwrap()).unwrap();
        assert_eq!(modes.unstable().count(), 5);
        assert_eq!(modes.unresolved().count(), 0);
        for m in &modes.modes {
            assert!(
                m.error_bound < 1e-9 * m.s.norm(),
                "{m}: bound {:e}",
                m.error_bound
            );
        }
        for m in modes.unstable() {
            assert!(
                m.error_bound < 1e-6 * m.growth_rate,
                "{m}: bound {:e}",
                m.error_bound
            );
        }
        // k_p6 = 1e30: refused before a solve; solved anyway (the matrices directly), the 0 Hz
        // modes "growing" at 3.5e6 1/s carry bounds larger than their growth.
        let mut spec = brakes::calibrated();
        spec.params
            .iter_mut()
            .find(|p| p.name == "k_p6")
            .unwrap()
            .value = 1e30;
        let model = RuntimeModel::new(&spec).unwrap();
        let e = complex_modes(&model).unwrap_err();
        assert!(e.to_string().starts_with("k_p6 = 1.000e30"), "{e}");
        let modes = modes_of(&model.mass(), &model.stiffness(), &model.layout()).unwrap();
        let spurious: Vec<_> = modes
            .modes
            .iter()
            .filter(|m| m.frequency_hz.abs() < 1.0 && m.growth_rate > 1e3)
            .collect();
        assert!(spurious.len() >= 6, "{}", modes.modes.len());
        for m in spurious {
            assert_eq!(
                m.class,
                ModeClass::Unresolved,
                "{m}: bound {:e}",
                m.error_bound
            );
            assert!(!m.unstable);
        }
    }

    #[test]
    fn classes() {
        let s = |re: f64| Complex64::new(re, 1e4);
        assert_eq!(ModeClass::of(s(10.0), 1e-9), ModeClass::Unstable);
        assert_eq!(ModeClass::of(s(10.0), 10.0), ModeClass::Unresolved);
        assert_eq!(ModeClass::of(s(-10.0), 1e-9), ModeClass::Stable);
        assert_eq!(ModeClass::of(s(-10.0), 20.0), ModeClass::Unresolved);
        // Round-off growth with a round-off bound: stable, as before.
        assert_eq!(ModeClass::of(s(1e-12), 1e-11), ModeClass::Stable);
        assert_eq!(ModeClass::of(s(10.0), f64::INFINITY), ModeClass::Unresolved);
        assert_eq!(ModeClass::of(s(10.0), f64::NAN), ModeClass::Unresolved);
        assert_eq!(nu_to_s(0.0, 0.0), 0.0);
        assert_eq!(nu_to_s(4.0, 0.0), 2.0);
        assert!((nu_to_s(1e-6, 1.0) - 5e-7).abs() < 1e-12);
    }
}
