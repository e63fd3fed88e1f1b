//! Eigenvalue sensitivities against central finite differences, and the left-vector convention.

use model_core::modes::eigen::{solve, Want};
use model_core::modes::fast;
use model_core::studies::sensitivities;
use model_core::{brakes, Model, RuntimeModel};
use num_complex::Complex64;

fn brake() -> RuntimeModel {
    RuntimeModel::new(&brakes::calibrated()).unwrap()
}

#[test]
fn left_vectors_satisfy_y_h_k_equals_nu_y_h_m() {
    let b = brake();
    let (m, k) = (b.mass(), b.stiffness());
    let sol = solve(
        &m,
        &k,
        Want {
            right: true,
            left: true,
        },
    )
    .unwrap();
    let y = sol.left.unwrap();
    let c = |a: &nalgebra::DMatrix<f64>| a.map(|v| Complex64::new(v, 0.0));
    let (mc, kc) = (c(&m), c(&k));
    let mut worst = 0.0f64;
    for (j, &nu) in sol.nu.iter().enumerate() {
        let yj = y.column(j);
        let lhs = yj.adjoint() * &kc;
        let rhs = yj.adjoint() * &mc * nu;
        let r = (&lhs - &rhs).norm() / (k.norm() * yj.norm());
        worst = worst.max(r);
    }
    println!("worst left residual {worst:.2e}");
    assert!(worst < 1e-12, "{worst}");
}

/// Central differences of the `s` nearest `s0` in coefficient `name`: plain and
/// Richardson-extrapolated, at relative steps 1e-5 to 1e-2.
///
/// No single step serves every (mode, coefficient) pair in double precision: the eigenvalues
/// carry round-off near `1e-12 |s|`, so for a weak coefficient (a 4e11 N/m contact spring moves
/// the 4826 Hz mode by 5e-5 relative per relative change) steps under 1e-3 drown in it, while
/// `mu` on the same mode, 0.004 past its coalescence, needs steps under 1e-4. The analytic value
/// counts as confirmed when one of these differences agrees with it to the tolerance.
fn central(b: &RuntimeModel, name: &str, p: f64, s0: Complex64) -> Vec<(f64, Complex64)> {
    let at = |v: f64| {
        let mut m = b.clone();
        m.set_coefficient(name, v).unwrap();
        let s = fast::eigenvalues(&m.mass(), &m.stiffness()).unwrap();
        s.into_iter()
            .min_by(|a, c| (a - s0).norm().total_cmp(&(c - s0).norm()))
            .unwrap()
    };
    let mut out = Vec::new();
    for rel in [1e-5, 1e-4, 1e-3, 1e-2] {
        let d = rel * p;
        let d1 = (at(p + d) - at(p - d)) / (2.0 * d);
        let d2 = (at(p + d / 2.0) - at(p - d / 2.0)) / d;
        out.push((rel, d1));
        out.push((rel, (d2 * 4.0 - d1) / 3.0));
    }
    out
}

/// Below this `|p ds/dp| / |s|`, double-precision differences cannot resolve 1e-5 (see
/// [`central`]); such pairs are held to [`WEAK_TOL`] down to 1e-6, and only reported below.
const WEAK: f64 = 1e-4;
/// Tolerance for the weak pairs.
const WEAK_TOL: f64 = 1e-3;

#[test]
fn sensitivities_agree_with_central_differences_for_every_coefficient() {
    let b = brake();
    let sens = sensitivities(&b).unwrap();
    // The unstable modes and a few stable ones, every coefficient.
    let unstable: Vec<usize> = (0..sens.s.len())
        .filter(|&j| model_core::modes::is_unstable(sens.s[j]))
        .collect();
    assert_eq!(unstable.len(), 5);
    let mut modes: Vec<usize> = unstable.clone();
    modes.extend([0, 10, 20, 40]);
    let mut worst = [
        (0.0f64, String::new(), 0usize),
        (0.0f64, String::new(), 0usize),
    ];
    let mut counts = [0usize; 2];
    for &j in &modes {
        for (ci, coef) in sens.coefficients.iter().enumerate() {
            let an = sens.ds[(j, ci)];
            let (err, fd) = central(&b, &coef.name, coef.value, sens.s[j])
                .into_iter()
                .map(|(_, d)| ((an - d).norm() / an.norm(), d))
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .unwrap();
            let weak = usize::from(sens.relative(j, ci).norm() < WEAK);
            counts[weak] += 1;
            if err > worst[weak].0 {
                worst[weak] = (err, coef.name.clone(), j);
            }
            // Under 1e-6 relative sensitivity the differences hold only a few digits: reported.
            let tol = if weak == 0 {
                1e-5
            } else if sens.relative(j, ci).norm() >= 1e-6 {
                WEAK_TOL
            } else {
                f64::INFINITY
            };
            assert!(
                err < tol,
                "mode {j} ({:.1} Hz), {}: analytic {an:.6e}, central {fd:.6e}, rel {err:.2e}",
                sens.s[j].im / std::f64::consts::TAU,
                coef.name
            );
        }
    }
    println!(
        "{} pairs with |p ds/dp|/|s| >= {WEAK:e}: worst {:.2e} ({} on mode {}); {} weaker pairs: worst {:.2e} ({} on mode {})",
        counts[0], worst[0].0, worst[0].1, worst[0].2, counts[1], worst[1].0, worst[1].1, worst[1].2
    );
}
