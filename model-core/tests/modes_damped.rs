//! Damped complex modes on the full (unsymmetric) brake against closed forms: mass-proportional
//! damping, damping proportional to the whole stiffness, a uniform loss factor, and zero damping
//! given explicitly (docs/model.md, damping).
//!
//! How close two roads can agree: each is backward stable to round-off of the largest matrix
//! entries, so an eigenvalue carries an error of about `eps |s|max^2 / |s|` on either road (the
//! brake's `|s|` spans about three decades, so the lowest modes hold about 1e-10 relative). The
//! tests hold every mode to its own `|s|` where the brief asks for that (mass-proportional
//! damping, 1e-10, or the round-off floor `4 eps (|s|max / |s|)^2` of the mode where that is larger:
//! the undamped reference `s0` itself carries `eps |s|max^2 / 2|s|`, so no road in double
//! precision can do better there) and to the largest `|s|` elsewhere (1e-12), printing both.

mod common;
use common::set_named;

use model_core::__private::model::DampingParts;
use model_core::__private::modes::{self, nearest_assignment, solve_damped, Want};
use model_core::{brakes, Model, RuntimeModel};
use nalgebra::DMatrix;
use num_complex::Complex64;

fn brake() -> (DMatrix<f64>, DMatrix<f64>) {
    let b = RuntimeModel::new(&brakes::calibrated()).unwrap();
    (b.mass(), b.stiffness())
}

/// Largest `|a_i - b_j| / |b_j|` over the nearest matching of `a` to `b`, where, and the
/// largest `|a_i - b_j| / max|b|`.
fn worst_relative(a: &[Complex64], b: &[Complex64]) -> (f64, Complex64, f64) {
    assert_eq!(a.len(), b.len());
    let order = nearest_assignment(a, b);
    let scale = b.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let (mut own, mut at, mut of_max) = (0.0f64, Complex64::new(0.0, 0.0), 0.0f64);
    for (x, j) in a.iter().zip(order) {
        let d = (x - b[j]).norm();
        if d / b[j].norm() > own {
            own = d / b[j].norm();
            at = b[j];
        }
        of_max = of_max.max(d / scale);
    }
    println!("worst {own:.1e} of |s| (at {at:.1}), {of_max:.1e} of max |s|");
    (own, at, of_max)
}

/// Largest `|a_i - b_j| / |b_j|` over the nearest matching, as a multiple of each mode's
/// tolerance `max(1e-10, 4 eps (max|b| / |b_j|)^2)` (1e-10 relative, or the mode's round-off
/// floor where that is larger; see the module docs), and where: below 1 passes.
fn worst_of_own_tolerance(a: &[Complex64], b: &[Complex64]) -> (f64, Complex64) {
    let order = nearest_assignment(a, b);
    let scale = b.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let (mut worst, mut at) = (0.0f64, Complex64::new(0.0, 0.0));
    for (x, j) in a.iter().zip(order) {
        let own = b[j].norm();
        let tol = 1e-10_f64.max(4.0 * f64::EPSILON * (scale / own).powi(2));
        let r = (x - b[j]).norm() / own / tol;
        if r > worst {
            (worst, at) = (r, b[j]);
        }
    }
    (worst, at)
}

/// The root of `s^2 + a s + b = 0` that the damped road reports for one mode: `Im s >= 0`, and
/// of two real roots the larger.
fn reported_root(a: Complex64, b: Complex64) -> Complex64 {
    let r = (a * a / 4.0 - b).sqrt();
    let (p, m) = (-a / 2.0 + r, -a / 2.0 - r);
    if p.im > m.im || (p.im == m.im && p.re >= m.re) {
        p
    } else {
        m
    }
}

#[test]
fn mass_proportional_damping_shifts_every_eigenvalue_by_the_closed_form() {
    let (m, k) = brake();
    let n = m.nrows();
    let s0 = modes::eigenvalues(&m, &k).unwrap();
    assert!(
        s0.iter().any(|s| modes::is_unstable(*s)),
        "the brake flutters at its declared mu, so the test sees flutter pairs"
    );
    for alpha in [0.5, 20.0, 300.0] {
        let d = DampingParts {
            c: &m * alpha,
            k_imag: DMatrix::zeros(n, n),
        };
        // s = -alpha/2 + sqrt(alpha^2/4 + s0^2), the branch with Im s >= 0 (the other sign for
        // the decaying partner of a flutter pair).
        let want: Vec<Complex64> = s0
            .iter()
            .map(|&s| {
                let r = (alpha * alpha / 4.0 + s * s).sqrt();
                let p = -alpha / 2.0 + r;
                if p.im >= 0.0 {
                    p
                } else {
                    -alpha / 2.0 - r
                }
            })
            .collect();
        let values = modes::damped_eigenvalues(&m, &k, &d).unwrap();
        worst_relative(&values, &want);
        let (err, at) = worst_of_own_tolerance(&values, &want);
        assert!(err < 1.0, "alpha {alpha}: {err:.2} tolerances at {at}");
        let sol = solve_damped(&m, &k, &d, Want::RIGHT).unwrap();
        worst_relative(&sol.s, &want);
        let (err, at) = worst_of_own_tolerance(&sol.s, &want);
        assert!(
            err < 1.0,
            "alpha {alpha}, with vectors: {err:.2} tolerances at {at}"
        );
        let worst = sol.residuals.iter().copied().fold(0.0, f64::max);
        assert!(worst < 1e-12, "alpha {alpha}: residual {worst:e}");
    }
}

#[test]
fn damping_proportional_to_the_whole_stiffness_follows_the_scalar_quadratic() {
    // C = beta K commutes with M^-1 K: every mode solves s^2 + beta nu s + nu = 0.
    let (m, k) = brake();
    let n = m.nrows();
    let beta = 2e-7;
    let nu: Vec<Complex64> = modes::eigenvalues(&m, &k)
        .unwrap()
        .iter()
        .map(|s| -s * s)
        .collect();
    let want: Vec<Complex64> = nu.iter().map(|&b| reported_root(b * beta, b)).collect();
    let d = DampingParts {
        c: &k * beta,
        k_imag: DMatrix::zeros(n, n),
    };
    let got = modes::damped_eigenvalues(&m, &k, &d).unwrap();
    let (_, at, err) = worst_relative(&got, &want);
    assert!(err < 1e-12, "{err:e} at {at}");
}

#[test]
fn a_uniform_loss_factor_rotates_nu_on_the_complex_road() {
    // K (1 + i eta): s^2 = -nu (1 + i eta), the root with Im s >= 0.
    let (m, k) = brake();
    let eta = 0.02;
    let want: Vec<Complex64> = modes::eigenvalues(&m, &k)
        .unwrap()
        .iter()
        .map(|s| reported_root(Complex64::new(0.0, 0.0), -s * s * Complex64::new(1.0, eta)))
        .collect();
    let d = DampingParts {
        c: DMatrix::zeros(m.nrows(), m.nrows()),
        k_imag: &k * eta,
    };
    let got = modes::damped_eigenvalues(&m, &k, &d).unwrap();
    let (_, at, err) = worst_relative(&got, &want);
    assert!(err < 1e-12, "values: {err:e} at {at}");
    let sol = solve_damped(&m, &k, &d, Want::BOTH).unwrap();
    let (_, at, err) = worst_relative(&sol.s, &want);
    assert!(err < 1e-12, "with vectors: {err:e} at {at}");
    let worst = sol.residuals.iter().copied().fold(0.0, f64::max);
    assert!(worst < 1e-12, "residual {worst:e}");
}

#[test]
fn zero_damping_given_explicitly_equals_the_undamped_road() {
    let (m, k) = brake();
    let n = m.nrows();
    let zero = DampingParts {
        c: DMatrix::zeros(n, n),
        k_imag: DMatrix::zeros(n, n),
    };
    let undamped = modes::solve(&m, &k, Want::RIGHT).unwrap();
    let damped = solve_damped(&m, &k, &zero, Want::RIGHT).unwrap();
    // Matched by nearest eigenvalue (a flutter pair's members share a frequency to round-off,
    // so their order may differ), the shapes compared by MAC.
    let (_, _, err) = worst_relative(&damped.s, &undamped.s);
    assert!(err < 1e-12, "{err:e} of max |s|");
    let order = nearest_assignment(&damped.s, &undamped.s);
    let (qu, qd) = (undamped.right.unwrap(), damped.right.unwrap());
    for (j, &u) in order.iter().enumerate() {
        let mac = qd.column(j).dotc(&qu.column(u)).norm_sqr();
        assert!(mac > 1.0 - 1e-6, "mode {j}: MAC {mac}");
        assert!(
            damped.residuals[j] < 1e-12,
            "mode {j}: residual {}",
            damped.residuals[j]
        );
    }
}

/// The calibrated brake with global Rayleigh damping and a dashpot on each lining.
fn damped_brake(alpha: f64, beta: f64, lining: Option<f64>) -> RuntimeModel {
    RuntimeModel::new(&common::damped_spec(alpha, beta, lining)).unwrap()
}

#[test]
fn a_model_that_declares_damping_takes_the_damped_road() {
    // Mass-proportional damping declared in the spec: complex_modes and eigenvalues_of dispatch
    // on damping_parts and follow the closed form of the undamped brake.
    let alpha = 20.0;
    let model = damped_brake(alpha, 0.0, None);
    assert!(model.damping_parts().is_some());
    let s0 = modes::eigenvalues_of(&RuntimeModel::new(&brakes::calibrated()).unwrap()).unwrap();
    let want: Vec<Complex64> = s0
        .iter()
        .map(|&s| reported_root(Complex64::new(alpha, 0.0), -s * s))
        .collect();
    let values = modes::eigenvalues_of(&model).unwrap();
    worst_relative(&values, &want);
    let (err, at) = worst_of_own_tolerance(&values, &want);
    assert!(err < 1.0, "values: {err:.2} tolerances at {at}");
    let found = modes::complex_modes(&model).unwrap();
    let s: Vec<Complex64> = found.modes.iter().map(|m| m.s).collect();
    worst_relative(&s, &want);
    let (err, at) = worst_of_own_tolerance(&s, &want);
    assert!(err < 1.0, "modes: {err:.2} tolerances at {at}");
    assert!(found.max_residual() < 1e-12, "{}", found.max_residual());
    for m in &found.modes {
        assert!((m.damping_ratio - (-m.s.re / m.s.norm())).abs() < 1e-15);
    }
}

#[test]
fn sensitivities_of_damping_coefficients_agree_with_central_differences() {
    use model_core::studies::sensitivities;
    let model = damped_brake(2.0, 1e-7, Some(2.0e4));
    let sens = sensitivities(&model).unwrap();
    let names: Vec<String> = sens
        .coefficients
        .iter()
        .map(|c| c.name.clone())
        .filter(|n| n.contains("damping") || n == "mu")
        .collect();
    assert!(names.len() >= 3, "alpha, beta, lining dashpots: {names:?}");
    let unstable: Vec<usize> = (0..sens.s.len())
        .filter(|&j| modes::is_unstable(sens.s[j]))
        .collect();
    let mut checked = 0;
    for name in &names {
        let ci = sens.column(name).unwrap();
        let p = sens.coefficients[ci].value;
        for &j in unstable.iter().chain(&[0, 15, 30]) {
            let an = sens.ds[(j, ci)];
            let s0 = sens.s[j];
            let at = |v: f64| {
                let mut m = model.clone();
                set_named(&mut m, name, v).unwrap();
                modes::eigenvalues_of(&m)
                    .unwrap()
                    .into_iter()
                    .min_by(|a, c| (a - s0).norm().total_cmp(&(c - s0).norm()))
                    .unwrap()
            };
            // Damping enters C linearly and s smoothly: a Richardson-extrapolated central
            // difference at 1e-3 relative resolves it well past the tolerance.
            let h = 1e-3 * p;
            let d1 = (at(p + h) - at(p - h)) / (2.0 * h);
            let d2 = (at(p + h / 2.0) - at(p - h / 2.0)) / h;
            let fd = (d2 * 4.0 - d1) / 3.0;
            // Weak pairs (|p ds/dp| far below round-off of s) are not resolvable by differences.
            if (an * p).norm() < 1e-7 * s0.norm() {
                continue;
            }
            // The differences cannot resolve below the eigenvalues' own round-off (about 1e-10
            // of |s| on the lowest modes, see the module docs): that floor, over the step, is
            // added to the tolerance.
            let floor = 1e-9 * s0.norm() / h;
            let err = (an - fd).norm();
            assert!(
                err < 1e-5 * an.norm() + floor,
                "{name}, mode {j} ({s0:.1}): analytic {an:.6e}, central {fd:.6e}, diff {err:.1e}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 10, "{checked} pairs checked");
}
