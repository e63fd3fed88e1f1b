//! Degenerate and bad models end in modes or a typed error after a bounded number of iterations,
//! never a hang: zero stiffness, a disc with `ei = 1e-6`, entries `1e300` apart, NaN.

use model_core::__private::modes::schur::{iteration_limit, real_schur};
use model_core::__private::modes::{self, SolveError, StandardForm, Want};
use model_core::{brakes, Model, RuntimeModel};
use nalgebra::DMatrix;

mod common;
use common::set_named;

/// Every outcome allowed for a degenerate input: finite modes, or one of the typed errors.
fn ends_cleanly(what: &str, r: Result<Vec<num_complex::Complex64>, SolveError>) {
    match r {
        Ok(s) => assert!(
            s.iter().all(|z| z.re.is_finite() && z.im.is_finite()),
            "{what}: a non-finite value returned as a result"
        ),
        Err(e) => {
            let msg = e.to_string();
            assert!(!msg.is_empty(), "{what}: an empty message");
            println!("{what}: {msg}");
        }
    }
}

#[test]
fn a_disc_with_ei_1e_minus_6_ends_within_the_iteration_limit() {
    for spec in [brakes::calibrated(), brakes::appendix_b()] {
        let mut b = RuntimeModel::new(&spec).unwrap();
        set_named(&mut b, "bodies.disc.ei", 1e-6).unwrap();
        let (m, k) = (b.mass(), b.stiffness());
        let n = m.nrows();
        // The bound is on iterations: the Schur iteration itself reports how many it took.
        let sf = StandardForm::new(&m, &k).unwrap();
        for vectors in [false, true] {
            match real_schur(sf.a.clone(), vectors) {
                Ok(schur) => assert!(schur.iterations <= n * iteration_limit(n)),
                Err(SolveError::NoConvergence {
                    iterations, limit, ..
                }) => {
                    assert_eq!(limit, iteration_limit(n));
                    assert!(iterations <= n * limit);
                }
                Err(e) => panic!("unexpected error {e}"),
            }
        }
        ends_cleanly("ei = 1e-6, values", modes::eigenvalues(&m, &k));
        ends_cleanly(
            "ei = 1e-6, vectors",
            modes::solve(&m, &k, Want::RIGHT).map(|s| s.s),
        );
    }
}

#[test]
fn zero_stiffness_gives_zero_frequencies_not_a_hang() {
    let b = RuntimeModel::new(&brakes::calibrated()).unwrap();
    let m = b.mass();
    let k = DMatrix::zeros(m.nrows(), m.nrows());
    let sol = modes::solve(&m, &k, Want::BOTH).unwrap();
    assert!(sol.s.iter().all(|s| s.norm() == 0.0));
    let s = modes::eigenvalues(&m, &k).unwrap();
    assert!(s.iter().all(|s| s.norm() == 0.0));
}

#[test]
fn entries_1e300_apart_and_nan_are_typed_errors_naming_the_matrix() {
    let b = RuntimeModel::new(&brakes::calibrated()).unwrap();
    let (m, k) = (b.mass(), b.stiffness());
    // A mass scaled down by 1e300 under the brake's stiffness: the standard form overflows,
    // and the message says how far apart the entries are.
    let tiny = &m * 1e-300;
    let e = modes::eigenvalues(&tiny, &k).unwrap_err();
    assert!(matches!(e, SolveError::Overflow { .. }), "{e}");
    assert!(
        e.to_string().contains("e-299"),
        "the magnitudes are named: {e}"
    );
    let e = modes::solve(&tiny, &k, Want::RIGHT).unwrap_err();
    assert!(matches!(e, SolveError::Overflow { .. }), "{e}");
    // One entry 1e300 off the others, still finite after scaling: ends, in modes or an error.
    let mut spike = k.clone();
    spike[(3, 7)] = 1e300 * 1e-30;
    ends_cleanly("one entry 1e270", modes::eigenvalues(&m, &spike));
    ends_cleanly(
        "one entry 1e270, vectors",
        modes::solve(&m, &spike, Want::RIGHT).map(|s| s.s),
    );
    let mut nan = m.clone();
    nan[(2, 2)] = f64::NAN;
    let e = modes::eigenvalues(&nan, &k).unwrap_err();
    assert!(
        matches!(
            e,
            SolveError::NonFinite {
                matrix: "mass",
                row: 2,
                col: 2,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn an_untrustworthy_mode_is_an_error_not_a_result() {
    // A mass of round-off size on one dof of a well-posed stiffness: the scaled problem has
    // eigenvalues 1e32 apart, so the vectors of the small ones cannot be resolved; whatever
    // comes back is finite with residuals under the threshold, or a typed error.
    let n = 6;
    let mut m = DMatrix::<f64>::identity(n, n);
    m[(0, 0)] = 1e-32;
    let k = DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            2.0
        } else if i.abs_diff(j) == 1 {
            -1.0 + 0.3 * (i as f64 - j as f64)
        } else {
            0.0
        }
    });
    match modes::solve(&m, &k, Want::RIGHT) {
        Ok(sol) => assert!(sol
            .residuals
            .iter()
            .all(|&r| r <= modes::eigen::TRUSTED_RESIDUAL)),
        Err(e) => assert!(
            matches!(
                e,
                SolveError::Inaccurate { .. } | SolveError::NoConvergence { .. }
            ),
            "{e}"
        ),
    }
}

/// The paper brake with one stiffness entry or one diagonal mass entry overwritten: a model
/// whose matrices hold what spec checks would refuse, to see what the solver's errors name.
struct Poisoned {
    inner: RuntimeModel,
    stiffness: Option<(usize, usize, f64)>,
    mass: Option<(usize, f64)>,
}

impl Model for Poisoned {
    fn ndof(&self) -> usize {
        self.inner.ndof()
    }
    fn dof_labels(&self) -> Vec<String> {
        self.inner.dof_labels()
    }
    fn layout(&self) -> model_core::__private::model::Layout {
        self.inner.layout()
    }
    fn mass(&self) -> DMatrix<f64> {
        let mut m = self.inner.mass();
        if let Some((i, v)) = self.mass {
            // Diagonal, so the refusal can name the dof.
            m = DMatrix::from_diagonal(&m.diagonal());
            m[(i, i)] = v;
        }
        m
    }
    fn stiffness_parts(&self) -> model_core::StiffnessParts {
        let mut p = self.inner.stiffness_parts();
        if let Some((i, j, v)) = self.stiffness {
            p.k0[(i, j)] = v;
        }
        p
    }
    fn spec(&self) -> Option<model_core::Spec> {
        self.inner.spec()
    }
    fn coefficients(&self) -> Vec<model_core::Coefficient> {
        self.inner.coefficients()
    }
    fn rule(&self, slot: model_core::Slot) -> Option<model_core::__private::coefficient::Rule> {
        self.inner.rule(slot)
    }
    fn value(&self, slot: model_core::Slot) -> Option<f64> {
        self.inner.value(slot)
    }
    fn apply(&mut self, value: model_core::Checked) {
        self.inner.apply(value)
    }
}

fn poisoned(stiffness: Option<(usize, usize, f64)>, mass: Option<(usize, f64)>) -> Poisoned {
    Poisoned {
        inner: RuntimeModel::new(&brakes::calibrated()).unwrap(),
        stiffness,
        mass,
    }
}

#[test]
fn a_model_error_names_the_dofs_by_body_and_function() {
    let model = poisoned(Some((19, 20, f64::INFINITY)), None);
    let want = "the stiffness matrix holds a non-finite entry \
                (inf at disc: cos 10 / outer: translation)";
    let e = modes::eigenvalues_of(&model).unwrap_err();
    assert_eq!(e.to_string(), want);
    let e = modes::solve_model(&model, Want::BOTH).unwrap_err();
    assert_eq!(e.to_string(), want);
    let e = modes::complex_modes(&model).unwrap_err();
    assert_eq!(e.to_string(), want);
    // The fields still hold the 0-based matrix position.
    assert!(
        matches!(
            e,
            SolveError::NonFinite {
                row: 19,
                col: 20,
                ..
            }
        ),
        "{e}"
    );

    let model = poisoned(None, Some((65, 0.0)));
    let e = modes::complex_modes(&model).unwrap_err();
    assert_eq!(
        e.to_string(),
        "the mass matrix is not symmetric positive definite \
         (the diagonal entry of finger: pitch is not positive)"
    );
}
