//! The exact and quadrature roads build the same matrices on random valid brakes.

use model_core::__private::assembly::Method;
use model_core::__private::check::CheckOptions;
use model_core::brakes;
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

    /// The groups (`sum_g c_g T_g`, pre-summed) give the term-by-term sum to 1e-14 on both roads'
    /// tables, and a model's matrices are exactly the groups' (tests/groups.rs has the details).
    #[test]
    fn groups_equal_the_term_by_term_sum(
        counts in (1usize..31, 2usize..61, 2usize..25),
        geometry in (0.12f64..0.32, -0.15f64..0.15, -0.05f64..0.05),
        switches in (any::<bool>(), any::<bool>(), any::<bool>()),
    ) {
        use model_core::__private::{bake, Part, Plan};
        use model_core::__private::assembly::GroupedTables;
        let spec = variant(counts, geometry, switches);
        let c = model_core::__private::check::check_with(&spec, CheckOptions::default()).unwrap();
        let n = c.ndof();
        let values: Vec<f64> = c.coefficients().iter().map(|k| k.value).collect();
        for method in [Method::Exact, Method::Quadrature] {
            let baked = bake(&c, &Plan::new(&c), method);
            let grouped = GroupedTables::new(&baked, n);
            let model = RuntimeModel::with(&spec, CheckOptions::default(), method).unwrap();
            let parts = model.stiffness_parts();
            for (part, from_model) in [
                (Part::Mass, model.mass()),
                (Part::K0, parts.k0),
                (Part::Kff, parts.kff),
                (Part::Kld, parts.kld),
            ] {
                let mut terms = nalgebra::DMatrix::zeros(n, n);
                baked.tables().add_part(part, &values, terms.as_mut_slice(), n);
                let mut groups = nalgebra::DMatrix::zeros(n, n);
                grouped.groups().write_part(part, &values, groups.as_mut_slice(), n);
                let e = (&groups - &terms).amax() / terms.amax().max(1e-300);
                prop_assert!(e <= 1e-14, "{:?} {:?}: {:e}", method, part, e);
                prop_assert_eq!(&groups, &from_model);
            }
        }
    }
}

/// Damping terms are the declared multiples of the model's own blocks (docs/model.md, damping),
/// checked against the undamped matrices: Rayleigh `alpha M + beta K0`, a loss factor times the
/// body's own stiffness, a modal ratio `2 zeta sqrt(k_jj m_jj)` on the body's own diagonal, and
/// declared zero damping adds nothing.
#[test]
fn damping_terms_are_the_declared_multiples_of_the_blocks() {
    use model_core::__private::check::CheckOptions;
    let plain = RuntimeModel::new(&brakes::calibrated()).unwrap();
    let m = plain.mass();
    let k = plain.stiffness_parts();
    assert!(plain.damping_parts().is_none());

    // Zero declared: same M and K bit for bit, C and K_imag exactly zero.
    let mut s = brakes::calibrated();
    s.damping = Some(Damping {
        alpha: 0.0.into(),
        beta: 0.0.into(),
    });
    let zero = RuntimeModel::new(&s).unwrap();
    let d = zero.damping_parts().expect("declared");
    assert_eq!(zero.mass(), m);
    assert_eq!(zero.stiffness_parts(), k);
    assert!(d.c.iter().all(|&x| x == 0.0) && d.k_imag.iter().all(|&x| x == 0.0));

    // Rayleigh.
    let (alpha, beta) = (3.0, 2.0e-6);
    s.damping = Some(Damping {
        alpha: alpha.into(),
        beta: beta.into(),
    });
    let d = RuntimeModel::new(&s).unwrap().damping_parts().unwrap();
    let expected = &m * alpha + &k.k0 * beta;
    assert!(rel(&d.c, &expected) < 1e-14, "{:e}", rel(&d.c, &expected));

    // Loss factor on the outer pad: its own stiffness block (bending only) times eta.
    let mut s = brakes::calibrated();
    let eta = 0.05;
    let outer = s.bodies.iter().position(|b| b.name == "outer").unwrap();
    if let BodyKind::Pad(p) = &mut s.bodies[outer].kind {
        p.loss_factor = Some(eta.into());
    }
    let damped = RuntimeModel::new(&s).unwrap();
    let layout = damped.layout();
    let o = &layout.bodies[outer];
    let ki = damped.damping_parts().unwrap().k_imag;
    // The pad's own K0 block without lining and springs: the bare pad's K0.
    let mut bare = brakes::calibrated();
    bare.bodies.retain(|b| b.name == "outer");
    bare.linings.clear();
    bare.springs.clear();
    let bare = RuntimeModel::with(
        &bare,
        CheckOptions {
            require_held: false,
        },
        Method::Quadrature,
    )
    .unwrap();
    let own = bare.stiffness_parts().k0;
    let block = ki.view((o.offset, o.offset), (o.len, o.len)).clone_owned();
    assert!(rel(&block, &(&own * eta)) < 1e-14);
    assert_eq!(ki.norm(), block.norm(), "nothing outside the pad's block");

    // Modal ratio on the bare disc: 2 zeta sqrt(k_jj m_jj) on the diagonal, nothing else.
    let zeta = 0.01;
    let mut disc = brakes::calibrated();
    disc.bodies.truncate(1);
    disc.linings.clear();
    disc.springs.clear();
    let undamped = RuntimeModel::new(&disc).unwrap();
    if let BodyKind::Disc(d) = &mut disc.bodies[0].kind {
        d.damping_ratio = Some(zeta.into());
    }
    let damped = RuntimeModel::new(&disc).unwrap();
    let c = damped.damping_parts().unwrap().c;
    let (mm, kk) = (undamped.mass(), undamped.stiffness());
    for i in 0..c.nrows() {
        for j in 0..c.ncols() {
            let expected = if i == j {
                2.0 * zeta * (kk[(i, i)] * mm[(i, i)]).sqrt()
            } else {
                0.0
            };
            assert!((c[(i, j)] - expected).abs() <= 1e-12 * expected.abs().max(1.0));
        }
    }
}
