//! Eigenvalue sensitivities: the groups road against the dense `derivatives()` road, every
//! road against central differences of the eigenvalues themselves (an independent road), the
//! closed form of mass-proportional damping, and the left-vector convention.

mod common;

use model_core::__private::assembly::Method;
use model_core::__private::check::CheckOptions;
use model_core::__private::model::{DampingParts, Derivatives, Layout};
use model_core::__private::modes::{self, solve, solve_damped, solve_model, Want};
use model_core::__private::studies::sensitivity::{
    eigenvalue_derivatives, sensitivities_of, MatrixDerivatives, Road, Sensitivity,
};
use model_core::studies::sensitivities;
use model_core::{brakes, Coefficient, Model, RuntimeModel, Spec, StiffnessParts};
use nalgebra::DMatrix;
use num_complex::Complex64;
use std::path::Path;

fn brake() -> RuntimeModel {
    RuntimeModel::new(&brakes::calibrated()).unwrap()
}

/// The calibrated brake with damping of every kind (Rayleigh, modal ratios, loss factors,
/// lining and spring dashpots): the `specs` crate's declaration file, read as a runtime spec.
fn damped_every_kind() -> RuntimeModel {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../specs/brakes/heavy_vehicle_damped.toml");
    let spec = model_core::__private::variant::load_spec(&path).unwrap();
    RuntimeModel::new(&spec).unwrap()
}

/// The calibrated brake with only the damping given: Rayleigh `alpha M + beta K0`, lining
/// dashpots, a loss factor on the outer pad, a modal ratio on the disc.
fn damped(
    alpha: f64,
    beta: f64,
    lining: Option<f64>,
    eta: Option<f64>,
    zeta: Option<f64>,
) -> RuntimeModel {
    let mut spec = common::damped_spec(alpha, beta, lining);
    set_body_damping(&mut spec, eta, zeta);
    RuntimeModel::new(&spec).unwrap()
}

/// Loss factor `eta` on the outer pad and damping ratio `zeta` on the disc.
fn set_body_damping(spec: &mut Spec, eta: Option<f64>, zeta: Option<f64>) {
    use model_core::spec::BodyKind;
    for b in &mut spec.bodies {
        match &mut b.kind {
            BodyKind::Disc(d) => d.damping_ratio = zeta.map(Into::into),
            BodyKind::Pad(p) if b.name == "outer" => p.loss_factor = eta.map(Into::into),
            _ => {}
        }
    }
}

#[test]
fn left_vectors_satisfy_y_h_k_equals_nu_y_h_m() {
    let b = brake();
    let (m, k) = (b.mass(), b.stiffness());
    let sol = solve(&m, &k, Want::BOTH).unwrap();
    let y = sol.left.unwrap();
    let c = |a: &nalgebra::DMatrix<f64>| a.map(|v| Complex64::new(v, 0.0));
    let (mc, kc) = (c(&m), c(&k));
    let mut worst = 0.0f64;
    for (j, &s) in sol.s.iter().enumerate() {
        let nu = -s * s;
        let yj = y.column(j);
        let lhs = yj.adjoint() * &kc;
        let rhs = yj.adjoint() * &mc * nu;
        let r = (&lhs - &rhs).norm() / (k.norm() * yj.norm());
        worst = worst.max(r);
    }
    println!("worst left residual {worst:.2e}");
    assert!(worst < 1e-12, "{worst}");
}

/// Worst difference of two sensitivity tables: each entry against the largest `|ds/dp|` of its
/// coefficient's column (an entry far below the column is a difference of large terms and
/// carries their round-off, not its own).
fn column_relative(a: &Sensitivity, b: &Sensitivity) -> (f64, usize, usize) {
    assert_eq!(a.ds.shape(), b.ds.shape());
    let mut worst = (0.0, 0, 0);
    for p in 0..b.ds.ncols() {
        let scale = b.ds.column(p).iter().map(|z| z.norm()).fold(0.0, f64::max);
        for j in 0..b.ds.nrows() {
            let d = (a.ds[(j, p)] - b.ds[(j, p)]).norm();
            let r = if scale > 0.0 { d / scale } else { d };
            if r > worst.0 || r.is_nan() {
                worst = (r, j, p);
            }
        }
    }
    worst
}

#[test]
fn groups_road_equals_the_dense_derivatives_road_damped_and_undamped() {
    let exact = RuntimeModel::with(
        &brakes::calibrated(),
        CheckOptions::default(),
        Method::Exact,
    )
    .unwrap();
    let cases: Vec<(&str, RuntimeModel)> = vec![
        ("undamped", brake()),
        ("undamped, exact integrals", exact),
        (
            "Rayleigh and lining dashpots",
            damped(2.0, 1e-7, Some(2e4), None, None),
        ),
        ("loss factor", damped(0.0, 0.0, None, Some(0.01), None)),
        ("modal ratio", damped(0.0, 0.0, None, None, Some(0.002))),
        ("every kind (specs' damped brake)", damped_every_kind()),
    ];
    for (what, model) in &cases {
        assert!(model.groups().is_some(), "{what}");
        let sol = solve_model(model, Want::BOTH).unwrap();
        let fast = sensitivities_of(model, &sol, Road::Groups).unwrap();
        let dense = sensitivities_of(model, &sol, Road::Derivatives).unwrap();
        let (err, j, p) = column_relative(&fast, &dense);
        println!(
            "{what}: worst {err:.2e} (mode {j}, {})",
            dense.coefficients[p].name
        );
        assert!(
            err < 1e-10,
            "{what}: mode {j}, {}: groups {} vs derivatives {}",
            dense.coefficients[p].name,
            fast.ds[(j, p)],
            dense.ds[(j, p)]
        );
        assert!(
            fast.ds.iter().all(|z| z.re.is_finite() && z.im.is_finite()),
            "{what}"
        );
        // The study's default road is the groups road, bit for bit.
        assert_eq!(sensitivities(model).unwrap(), fast, "{what}");
    }
}

/// `s` of every mode of `model` at coefficient `name = v`.
fn values_at<M: Model + Clone>(model: &M, name: &str, v: f64) -> Vec<Complex64> {
    let mut m = model.clone();
    let slot = m.slot(name).unwrap();
    m.set(slot, v).unwrap();
    modes::eigenvalues_of(&m).unwrap()
}

/// The eigenvalue of `list` nearest `s0`.
fn nearest(list: &[Complex64], s0: Complex64) -> Complex64 {
    list.iter()
        .copied()
        .min_by(|a, c| (a - s0).norm().total_cmp(&(c - s0).norm()))
        .unwrap()
}

/// Central differences of every mode's `s` in coefficient `name` at `p`: plain and
/// Richardson-extrapolated, at the relative `steps` (e.g. 1e-5 to 1e-2; one solve per point,
/// every mode matched to the nearest eigenvalue there). Entry `[mode]` lists the candidates.
///
/// No single step serves every (mode, coefficient) pair in double precision: the eigenvalues
/// carry round-off near `1e-12 |s|`, so for a weak coefficient (a 4e11 N/m contact spring moves
/// the 4826 Hz mode by 5e-5 relative per relative change) steps under 1e-3 drown in it, while
/// `mu` on the same mode, 0.004 past its coalescence, needs steps under 1e-4. The analytic value
/// counts as confirmed when one of these differences agrees with it to the tolerance.
fn central<M: Model + Clone>(
    model: &M,
    name: &str,
    p: f64,
    s0: &[Complex64],
    steps: &[f64],
) -> Vec<Vec<Complex64>> {
    let mut out = vec![Vec::new(); s0.len()];
    for &rel in steps {
        let d = rel * p;
        let pts = [p + d, p - d, p + d / 2.0, p - d / 2.0].map(|v| values_at(model, name, v));
        for (j, &s) in s0.iter().enumerate() {
            let [a, b, c, e] = [0, 1, 2, 3].map(|k| nearest(&pts[k], s));
            let d1 = (a - b) / (2.0 * d);
            let d2 = (c - e) / d;
            out[j].push(d1);
            out[j].push((d2 * 4.0 - d1) / 3.0);
        }
    }
    out
}

/// The best a difference of [`central`] can do for a pair with `rel = |p ds/dp| / |s|` when
/// the solver's eigenvalues carry round-off `noise |s|`: the largest step (1e-2 relative)
/// moves `s` by `1e-2 rel |s|`, so the difference is good to about `noise / (1e-2 rel)`, and
/// never asked for better than 1e-5. Pairs under `rel = 1e-6` are only reported.
fn tolerance(rel: f64, noise: f64) -> f64 {
    if rel < 1e-6 {
        f64::INFINITY
    } else {
        (noise / (1e-2 * rel)).max(1e-5)
    }
}

/// Checks every coefficient's `ds/dp` of `modes` against [`central`], each pair to the
/// [`tolerance`] its size allows with eigenvalue round-off `noise`.
fn check_against_differences<M: Model + Clone>(
    what: &str,
    model: &M,
    sens: &Sensitivity,
    modes: &[usize],
    noise: f64,
    steps: &[f64],
) {
    let s0: Vec<Complex64> = modes.iter().map(|&j| sens.s[j]).collect();
    // Worst error of the pairs held to 1e-5 and of the others held, and how many of each.
    let mut worst = [
        (0.0f64, String::new(), 0usize),
        (0.0f64, String::new(), 0usize),
    ];
    let mut counts = [0usize; 3];
    for (ci, coef) in sens.coefficients.iter().enumerate() {
        if coef.value == 0.0 {
            // A relative step has no size here; the value is also a rule's edge for most
            // coefficients (a damping of 0). The closed form below covers alpha = 0.
            continue;
        }
        let fd = central(model, &coef.name, coef.value, &s0, steps);
        for (k, &j) in modes.iter().enumerate() {
            let an = sens.ds[(j, ci)];
            let (err, best) = fd[k]
                .iter()
                .map(|&d| ((an - d).norm() / an.norm().max(f64::MIN_POSITIVE), d))
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .unwrap();
            let rel = sens.relative(j, ci).norm();
            let tol = tolerance(rel, noise);
            let class = if tol == 1e-5 {
                0
            } else if tol.is_finite() {
                1
            } else {
                2
            };
            counts[class] += 1;
            if class < 2 && err > worst[class].0 {
                worst[class] = (err, coef.name.clone(), j);
            }
            assert!(
                err < tol,
                "{what}: mode {j} ({:.1} Hz), {}: analytic {an:.6e}, central {best:.6e}, \
                 rel {err:.2e} (|p ds/dp|/|s| = {rel:.1e}, tolerance {tol:.1e})",
                sens.s[j].im / std::f64::consts::TAU,
                coef.name
            );
        }
    }
    println!(
        "{what}: {} pairs held to 1e-5: worst {:.2e} ({} on mode {}); {} weaker pairs held to \
         what their size allows: worst {:.2e} ({} on mode {}); {} pairs under 1e-6 not held",
        counts[0],
        worst[0].0,
        worst[0].1,
        worst[0].2,
        counts[1],
        worst[1].0,
        worst[1].1,
        worst[1].2,
        counts[2]
    );
    assert!(counts[0] > 0, "{what}: no strong pair checked");
}

/// The unstable modes and a few stable ones.
fn some_modes(sens: &Sensitivity, expect_unstable: Option<usize>) -> Vec<usize> {
    let mut modes: Vec<usize> = (0..sens.s.len())
        .filter(|&j| modes::is_unstable(sens.s[j]))
        .collect();
    if let Some(n) = expect_unstable {
        assert_eq!(modes.len(), n);
    }
    modes.extend([0, 10, 20, 40]);
    modes
}

#[test]
fn sensitivities_agree_with_central_differences_for_every_coefficient() {
    let b = brake();
    let sens = sensitivities(&b).unwrap();
    // The undamped road's eigenvalues carry round-off of some 1e-11 |s| on its lowest modes.
    let steps = [1e-5, 1e-4, 1e-3, 1e-2];
    check_against_differences(
        "undamped",
        &b,
        &sens,
        &some_modes(&sens, Some(5)),
        3e-11,
        &steps,
    );
}

#[test]
fn damped_sensitivities_of_every_kind_agree_with_central_differences() {
    // Every damping the model knows, so the modal ratios' share (from derivatives(), less the
    // groups') and the loss factors' i K_imag weight are both checked against the eigenvalues.
    let b = damped_every_kind();
    assert!(b.has_modal_damping());
    let sens = sensitivities(&b).unwrap();
    // The damped (complex, 2n) road's round-off is larger: about 2e-11 |s| on its lowest mode.
    check_against_differences(
        "every kind of damping",
        &b,
        &sens,
        &some_modes(&sens, None),
        1e-10,
        // Steps under 1e-4 only resolve that round-off (and each step is four damped solves).
        &[1e-4, 1e-3, 1e-2],
    );
}

#[test]
fn mass_proportional_damping_gives_the_closed_form_in_alpha() {
    // C = alpha M: every mode solves s^2 + alpha s + nu = 0 with the undamped nu, so
    // ds/dalpha = -s / (2 s + alpha): -1/2 at alpha = 0.
    for alpha in [0.0, 20.0] {
        let model = damped(alpha, 0.0, None, None, None);
        let sens = sensitivities(&model).unwrap();
        let col = sens
            .column("damping.alpha")
            .expect("alpha is a runtime coefficient");
        let mut worst = 0.0f64;
        for (j, &s) in sens.s.iter().enumerate() {
            let want = -s / (s * 2.0 + alpha);
            worst = worst.max((sens.ds[(j, col)] - want).norm() / want.norm());
        }
        println!("alpha {alpha}: worst {worst:.2e}");
        assert!(worst < 1e-9, "alpha {alpha}: {worst:e}");
    }
}

/// A model that gives neither groups nor derivatives (the trait allows it): the brake behind
/// the trait's defaults.
#[derive(Clone)]
struct Plain(RuntimeModel);

impl Model for Plain {
    fn ndof(&self) -> usize {
        self.0.ndof()
    }
    fn dof_labels(&self) -> Vec<String> {
        self.0.dof_labels()
    }
    fn layout(&self) -> Layout {
        self.0.layout()
    }
    fn mass(&self) -> DMatrix<f64> {
        self.0.mass()
    }
    fn stiffness_parts(&self) -> StiffnessParts {
        self.0.stiffness_parts()
    }
    fn damping_parts(&self) -> Option<DampingParts> {
        self.0.damping_parts()
    }
    fn spec(&self) -> Option<Spec> {
        self.0.spec()
    }
    fn coefficients(&self) -> Vec<Coefficient> {
        self.0.coefficients()
    }
    // `slot`, `check` and `set` are the trait's defaults.
    fn rule(&self, slot: model_core::Slot) -> Option<model_core::__private::coefficient::Rule> {
        self.0.rule(slot)
    }
    fn value(&self, slot: model_core::Slot) -> Option<f64> {
        self.0.value(slot)
    }
    fn apply(&mut self, value: model_core::Checked) {
        self.0.apply(value)
    }
}

#[test]
fn a_model_without_groups_or_derivatives_takes_the_differences_road() {
    let model = Plain(brake());
    assert!(model.groups().is_none() && model.derivatives(0).is_none());
    let sol = solve_model(&model, Want::BOTH).unwrap();
    let auto = sensitivities_of(&model, &sol, Road::Auto).unwrap();
    assert_eq!(
        auto,
        sensitivities_of(&model, &sol, Road::Differences).unwrap()
    );
    for road in [Road::Groups, Road::Derivatives] {
        let e = sensitivities_of(&model, &sol, road)
            .unwrap_err()
            .to_string();
        assert!(e.contains(&format!("{road:?}")), "{e}");
    }
    // Differences of matrices linear or quadratic in each coefficient are exact up to the
    // round-off of the subtraction.
    let exact = sensitivities_of(&model.0, &sol, Road::Groups).unwrap();
    let (err, j, p) = column_relative(&auto, &exact);
    assert!(
        err < 1e-7,
        "mode {j}, {}: {err:e}",
        exact.coefficients[p].name
    );
}

#[test]
fn a_solution_without_left_vectors_or_of_another_size_is_an_error() {
    let b = brake();
    let right = solve_model(&b, Want::RIGHT).unwrap();
    let e = sensitivities_of(&b, &right, Road::Auto)
        .unwrap_err()
        .to_string();
    assert!(e.contains("left vectors"), "{e}");
    let mut spec = brakes::calibrated();
    assert!(spec.set_functions("disc", 6));
    let small = RuntimeModel::new(&spec).unwrap();
    let sol = solve_model(&small, Want::BOTH).unwrap();
    let e = sensitivities_of(&b, &sol, Road::Groups)
        .unwrap_err()
        .to_string();
    assert!(e.contains("expected 66 x"), "{e}");
}

/// A small damped family `M(p)`, `C(p)`, `K(p)` (non-diagonal mass, unsymmetric stiffness, a loss
/// factor) with the exact derivatives of each matrix at `p`.
fn damped_family(p: f64, structural: bool) -> (DMatrix<f64>, DMatrix<f64>, DampingParts) {
    let m = DMatrix::from_row_slice(
        3,
        3,
        &[2.0 + 0.1 * p, 0.3, 0.0, 0.3, 1.5, 0.1, 0.0, 0.1, 1.0],
    );
    let k = DMatrix::from_row_slice(
        3,
        3,
        &[
            40.0,
            -5.0 - 2.0 * p,
            1.0,
            -7.0,
            30.0 + 3.0 * p,
            -2.0,
            0.5,
            -2.0,
            90.0,
        ],
    );
    let c = DMatrix::from_row_slice(3, 3, &[0.4 + p, 0.1, 0.0, 0.1, 0.2, 0.0, 0.0, 0.0, 0.9 * p]);
    let ki = if structural {
        DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![0.8 * p, 0.0, 1.8]))
    } else {
        DMatrix::zeros(3, 3)
    };
    (m, k, DampingParts { c, k_imag: ki })
}

#[test]
fn damped_sensitivities_from_left_and_right_vectors_agree_with_central_differences() {
    // p is a damping coefficient (it also moves M and K, so every term of the formula counts).
    for structural in [false, true] {
        let p = 0.7;
        let (m, k, d) = damped_family(p, structural);
        let (m1, k1, d1) = damped_family(p + 1.0, structural);
        let dp = MatrixDerivatives {
            mass: &m1 - &m,
            stiffness: &k1 - &k,
            damping: Some(DampingParts {
                c: &d1.c - &d.c,
                k_imag: &d1.k_imag - &d.k_imag,
            }),
        };
        let sol = solve_damped(&m, &k, &d, Want::BOTH).unwrap();
        let an = eigenvalue_derivatives(&sol, &m, Some(&d), &dp).unwrap();
        let at = |v: f64, s0: Complex64| {
            let (m, k, d) = damped_family(v, structural);
            nearest(&modes::damped_eigenvalues(&m, &k, &d).unwrap(), s0)
        };
        for (j, &s0) in sol.s.iter().enumerate() {
            let h = 1e-4;
            // Richardson-extrapolated central difference: error O(h^4).
            let d1 = (at(p + h, s0) - at(p - h, s0)) / (2.0 * h);
            let d2 = (at(p + h / 2.0, s0) - at(p - h / 2.0, s0)) / h;
            let fd = (d2 * 4.0 - d1) / 3.0;
            let err = (an[j] - fd).norm() / an[j].norm();
            assert!(
                err < 1e-7,
                "structural {structural}, mode {j}: analytic {}, central {fd}, rel {err:e}",
                an[j]
            );
        }
    }
}

#[test]
fn matrix_derivatives_are_the_models_exact_ones() {
    use model_core::__private::studies::sensitivity::matrix_derivatives;
    let b = damped_every_kind();
    for (i, c) in b.coefficients().iter().enumerate().step_by(7) {
        let d: Derivatives = b.derivatives(i).unwrap();
        let got = matrix_derivatives(&b, b.slot(&c.name).unwrap()).unwrap();
        assert_eq!(got, MatrixDerivatives::from(d), "{}", c.name);
    }
    let e = b.slot("muu").unwrap_err().to_string();
    assert!(e.contains("mu"), "{e}");
}

#[test]
fn a_brake_given_as_matrices_takes_the_exact_derivatives_road() {
    // K = K0 + mu K_mu: dK/dmu = K_mu exactly, which the differences of the matrices (exact for
    // an affine model) confirm to round-off.
    use model_core::__private::matrix_model::MatrixModel;
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/minimal_2dof");
    for manifest in ["model.toml", "model_damped_uneven.toml"] {
        let model = MatrixModel::load(dir.join(manifest)).unwrap();
        assert!(model.groups().is_none() && model.derivatives(0).is_some());
        let sol = solve_model(&model, Want::BOTH).unwrap();
        let auto = sensitivities_of(&model, &sol, Road::Auto).unwrap();
        assert_eq!(
            auto,
            sensitivities_of(&model, &sol, Road::Derivatives).unwrap()
        );
        let diff = sensitivities_of(&model, &sol, Road::Differences).unwrap();
        let (err, j, _) = column_relative(&auto, &diff);
        assert!(err < 1e-9, "{manifest}: mode {j}: {err:e}");
    }
}
