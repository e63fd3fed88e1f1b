//! The exact and quadrature roads build the same matrices on random valid brakes.

use model_core::assembly::Method;
use model_core::brakes;
use model_core::check::CheckOptions;
use model_core::spec::*;
use model_core::{Model, RuntimeModel};
use proptest::prelude::*;

fn rel(a: &nalgebra::DMatrix<f64>, b: &nalgebra::DMatrix<f64>) -> f64 {
    let scale = a.norm().max(b.norm());
    if scale == 0.0 {
        0.0
    } else {
        (a - b).norm() / scale
    }
}

/// The paper's brake with random geometry, counts, forms and rotation.
fn variant(
    (disc_n, pad_n, inner_n): (usize, usize, usize),
    (len, centre, shift): (f64, f64, f64),
    (consistent, backward, inertia): (bool, bool, bool),
) -> Spec {
    let mut s = brakes::calibrated();
    for b in &mut s.bodies {
        match &mut b.kind {
            BodyKind::Disc(d) => d.functions = 2 * disc_n,
            BodyKind::Pad(p) => {
                p.length = len;
                p.centre = if b.name == "outer" {
                    centre
                } else {
                    centre + shift
                };
                p.functions = if b.name == "outer" { pad_n } else { inner_n };
            }
            BodyKind::Rigid(r) => {
                if let Some(p) = r.pitch.as_mut() {
                    // Long enough to carry the moved pad springs.
                    p.length = 1.0;
                    p.inertia = inertia.then_some(0.2.into());
                }
            }
        }
    }
    for l in &mut s.linings {
        l.form = if consistent {
            MomentForm::Consistent
        } else {
            MomentForm::Paper
        };
        l.rotation = if backward {
            Rotation::Backward
        } else {
            Rotation::Forward
        };
    }
    // Keep every spring on its pad: scale the pad springs into the new span.
    let centres = [("outer", centre), ("inner", centre + shift)];
    for sp in &mut s.springs {
        if let Some((_, c)) = centres.iter().find(|(n, _)| *n == sp.a) {
            for x in &mut sp.at {
                *x = c + *x * len / 0.25;
            }
        }
    }
    s
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn exact_and_quadrature_assemble_the_same_matrices(
        counts in (1usize..31, 2usize..61, 2usize..25),
        geometry in (0.12f64..0.32, -0.15f64..0.15, -0.05f64..0.05),
        switches in (any::<bool>(), any::<bool>(), any::<bool>()),
    ) {
        let spec = variant(counts, geometry, switches);
        let q = RuntimeModel::with(&spec, CheckOptions::default(), Method::Quadrature).unwrap();
        let e = RuntimeModel::with(&spec, CheckOptions::default(), Method::Exact).unwrap();
        let (pq, pe) = (q.stiffness_parts(), e.stiffness_parts());
        prop_assert!(rel(&q.mass(), &e.mass()) < 1e-11);
        prop_assert!(rel(&pq.k0, &pe.k0) < 1e-11, "K0 {:e}", rel(&pq.k0, &pe.k0));
        prop_assert!(rel(&pq.kff, &pe.kff) < 1e-11, "K_FF {:e}", rel(&pq.kff, &pe.kff));
        prop_assert!(rel(&pq.kld, &pe.kld) < 1e-11, "K_LD {:e}", rel(&pq.kld, &pe.kld));
    }
}
