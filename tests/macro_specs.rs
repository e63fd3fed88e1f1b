//! Every declared brake in `specs`: the generated model (exact integrals baked at compile time)
//! against the runtime road (`RuntimeModel::new`, Gauss-Legendre quadrature) on the same spec.

use model_core::brakes;
use model_core::modes::eigenvalues;
use model_core::{Model, RuntimeModel, Spec};
use nalgebra::DMatrix;

/// Sets coefficient `name` of `model` through its slot (the one setter).
fn set_named<M: model_core::Model + ?Sized>(
    model: &mut M,
    name: &str,
    value: f64,
) -> Result<(), model_core::CoefficientError> {
    let slot = model.slot(name)?;
    model.set(slot, value)
}

/// `||a - b||_F / ||b||_F` (absolute when `b` is zero).
fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    let d = (a - b).norm();
    let n = b.norm();
    if n == 0.0 {
        d
    } else {
        d / n
    }
}

/// Largest relative distance of each eigenvalue of `a` to its nearest unmatched one in `b`.
/// Eigenvalues are `(re, im)` pairs.
fn eigen_distance(a: &[(f64, f64)], b: &[(f64, f64)]) -> f64 {
    assert_eq!(a.len(), b.len());
    let mut free: Vec<(f64, f64)> = b.to_vec();
    let mut worst: f64 = 0.0;
    for s in a {
        let (k, d) = free
            .iter()
            .enumerate()
            .map(|(k, t)| (k, (s.0 - t.0).hypot(s.1 - t.1)))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .expect("same length");
        worst = worst.max(d / s.0.hypot(s.1).max(1e-300));
        free.swap_remove(k);
    }
    worst
}

/// Generated and runtime models agree: M, K0, K_FF, K_LD to 1e-10 (Frobenius), eigenvalues to
/// 1e-9, and the same dofs, labels, layout and coefficients.
fn cross_check(generated: &mut dyn Model) {
    let spec = generated.spec().expect("a beam brake");
    let runtime = RuntimeModel::new(&spec).expect("a generated model's spec is valid");
    assert_eq!(generated.ndof(), runtime.ndof());
    assert_eq!(generated.dof_labels(), runtime.dof_labels());
    assert_eq!(generated.layout(), runtime.layout());
    assert_eq!(generated.coefficients(), runtime.coefficients());
    let name = spec.name.clone();
    match (generated.damping_parts(), runtime.damping_parts()) {
        (None, None) => {}
        (Some(g), Some(r)) => {
            for (part, a, b) in [("C", &g.c, &r.c), ("K_imag", &g.k_imag, &r.k_imag)] {
                let e = rel(a, b);
                assert!(e < 1e-10, "{name}: {part} differs by {e:e}");
            }
        }
        (g, r) => panic!(
            "{name}: damping declared on one road only ({:?} vs {:?})",
            g.is_some(),
            r.is_some()
        ),
    }
    let (gm, rm) = (generated.mass(), runtime.mass());
    assert!(
        rel(&gm, &rm) < 1e-10,
        "{name}: M differs by {:e}",
        rel(&gm, &rm)
    );
    let (g, r) = (generated.stiffness_parts(), runtime.stiffness_parts());
    let mut worst = rel(&gm, &rm);
    for (part, a, b) in [
        ("K0", &g.k0, &r.k0),
        ("K_FF", &g.kff, &r.kff),
        ("K_LD", &g.kld, &r.kld),
    ] {
        let e = rel(a, b);
        assert!(e < 1e-10, "{name}: {part} differs by {e:e}");
        worst = worst.max(e);
    }
    let sg: Vec<(f64, f64)> = eigenvalues(&gm, &g.total())
        .expect("solves")
        .iter()
        .map(|s| (s.re, s.im))
        .collect();
    let sr: Vec<(f64, f64)> = eigenvalues(&rm, &r.total())
        .expect("solves")
        .iter()
        .map(|s| (s.re, s.im))
        .collect();
    let e = eigen_distance(&sg, &sr);
    assert!(e < 1e-9, "{name}: eigenvalues differ by {e:e}");
    println!(
        "{name}: {} dofs, matrices agree to {worst:.1e}, eigenvalues to {e:.1e}",
        generated.ndof()
    );
}

/// The spec without its name and doc (what "describes the same brake" means).
fn anonymous(mut s: Spec) -> Spec {
    s.name.clear();
    s.doc.clear();
    s
}

#[test]
fn heavy_vehicle_air_disc_is_the_calibrated_brake() {
    let m = specs::HeavyVehicleAirDisc::default();
    assert_eq!(anonymous(m.spec()), anonymous(brakes::calibrated()));
    assert_eq!(m.spec().name, "HeavyVehicleAirDisc");
    assert_eq!(specs::HeavyVehicleAirDisc::NDOF, 66);
}

#[test]
fn appendix_b_is_the_appendix_b_brake() {
    let m = specs::HeavyVehicleAirDiscAppendixB::default();
    assert_eq!(anonymous(m.spec()), anonymous(brakes::appendix_b()));
}

#[test]
fn heavy_vehicle_air_disc_matches_runtime() {
    cross_check(&mut specs::HeavyVehicleAirDisc::default());
}

#[test]
fn appendix_b_matches_runtime() {
    cross_check(&mut specs::HeavyVehicleAirDiscAppendixB::default());
}

#[test]
fn offset_pads_match_runtime() {
    cross_check(&mut specs::OffsetPads::default());
}

#[test]
fn short_pads_match_runtime() {
    let m = specs::ShortPads::default();
    let spec = m.spec();
    let outer = spec.body("outer").expect("outer pad");
    match &outer.kind {
        model_core::spec::BodyKind::Pad(p) => assert_eq!(p.length, 0.20),
        _ => panic!("outer is a pad"),
    }
    assert!(spec
        .springs
        .iter()
        .any(|s| s.a == "outer" && s.b == "ground" && s.at == [0.10]));
    cross_check(&mut specs::ShortPads::default());
}

#[test]
fn abutment_other_end_matches_runtime() {
    let spec = specs::AbutmentOtherEnd::default().spec();
    assert!(spec
        .springs
        .iter()
        .any(|s| s.b == "ground" && s.at == [-0.125]));
    cross_check(&mut specs::AbutmentOtherEnd::default());
}

#[test]
fn single_pad_rig_matches_runtime() {
    assert_eq!(specs::SinglePadRig::NDOF, 40);
    cross_check(&mut specs::SinglePadRig::default());
}

#[test]
fn simple_beam_matches_runtime() {
    assert_eq!(specs::SimpleBeam::NDOF, 20);
    cross_check(&mut specs::SimpleBeam::default());
}

#[test]
fn reduced_matches_runtime() {
    assert_eq!(specs::HeavyVehicleAirDiscReduced::NDOF, 36);
    cross_check(&mut specs::HeavyVehicleAirDiscReduced::default());
}

/// Changing coefficients at run time (a parameter, a literal, one entry of a spring array)
/// changes both roads alike, through fields and through `Model::set`.
#[test]
fn runtime_coefficients_follow_both_roads() {
    let mut m = specs::HeavyVehicleAirDisc {
        mu: 0.5,
        ..Default::default()
    };
    m.outer_finger_stiffness_1[3] = 1.0e12;
    set_named(&mut m, "bodies.disc.ei", 7.0e4).expect("known");
    set_named(&mut m, "springs[6].stiffness[0]", 6.0e8).expect("known");
    assert_eq!(m.disc_ei, 7.0e4);
    assert_eq!(m.housing_ground_stiffness, 6.0e8);
    assert!(set_named(&mut m, "no_such", 1.0).is_err());
    let spec = m.spec();
    assert_eq!(spec.params[0].value, 0.5);
    cross_check(&mut m);
    let mut runtime = RuntimeModel::new(&brakes::calibrated()).expect("valid");
    for c in m.coefficients() {
        set_named(&mut runtime, &c.name, c.value).expect("same names");
    }
    let e = rel(&Model::stiffness(&m), &Model::stiffness(&runtime));
    assert!(e < 1e-10, "{e:e}");
}

/// The inherent fixed-size matrices are the trait's dense ones.
#[test]
fn fixed_size_matrices_equal_the_trait_matrices() {
    let m = specs::HeavyVehicleAirDisc::default();
    let k: nalgebra::SMatrix<f64, 66, 66> = m.stiffness();
    let (k0, kff, kld) = m.stiffness_parts();
    assert_eq!(k, k0 + kff + kld);
    let dense = Model::stiffness(&m);
    assert_eq!(DMatrix::from_column_slice(66, 66, k.as_slice()), dense);
    assert_eq!(specs::HeavyVehicleAirDisc::DOF_LABELS[0], "disc: sin 1");
    // K0 symmetric, M diagonal.
    assert!((k0 - k0.transpose()).norm() <= 1e-12 * k0.norm());
    let mass = m.mass();
    assert!(
        (mass - nalgebra::SMatrix::<f64, 66, 66>::from_diagonal(&mass.diagonal())).norm()
            < 1e-9 * mass.norm()
    );
}

specs::brake_model! {
    /// Every feature of the grammar at once: pads off centre with different lengths and counts,
    /// a pitching body with a given inertia, a translating body off centre, the consistent
    /// moment form, backward rotation, `K_LD` and `K_FF` switched off, a ground lining over a
    /// span, springs with different positions on the two bodies, a stiffness list mixing a
    /// parameter and literals.
    pub(crate) struct Everything;

    params { mu = 0.4, n0 = 2.0e5, k_l = 1.0e10, t = 0.02, k_c = 2.0e9, j_h = 0.25, k_m = 1.0e9 }

    disc disc { length: 1.2, ei: 6.0e4, mass: 30.0, thickness: 0.04, foundation: k_m, functions: 12 }
    pad outer { side: +z, length: 0.2, centre: 0.05, ei: 1.2e3, mass: 8.0, offset: t, functions: 8 }
    pad inner { side: -z, length: 0.22, centre: -0.03, ei: 1.1e3, mass: 7.5, offset: 0.018, functions: 6 }
    rigid housing { mass: 18.0, pitch: 0.36, inertia: j_h }
    rigid piston { mass: 1.0, centre: -0.03 }
    rigid finger { mass: 12.0, centre: 0.01, pitch: 0.32 }

    lining disc ~ outer { stiffness: k_l, friction: mu, preload: n0, form: consistent, rotation: backward }
    lining disc ~ inner { stiffness: 1.2e10, friction: mu, preload: n0, lining_deformation: false }
    lining disc ~ ground {
        span: [0.3, 0.4], stiffness: 5.0e8, friction: 0.2, preload: 1.0e4, follower_force: false,
    }

    springs outer -- finger at [-0.04, 0.0, 0.04] stiffness [k_c, 4.0e9, 4.5e9];
    spring outer at 0.15 -- ground at 0.5 stiffness 4.0e8;
    spring inner -- piston at [-0.1, 0.05] stiffness 3.0e9;
    spring piston at -0.03 -- housing at -0.06 stiffness k_c;
    spring housing -- ground at [-0.15, 0.15] stiffness 5.0e8;
    spring housing at [-0.16, 0.16] -- finger at [-0.12, 0.14] stiffness 2.3e8;
    spring inner -- ground at -0.14 stiffness 4.0e8;
}

#[test]
fn every_grammar_feature_matches_runtime() {
    let mut m = Everything::default();
    assert_eq!(Everything::NDOF, 12 + 8 + 6 + 2 + 1 + 2);
    // Field names built from the drawing.
    assert_eq!(m.inner_offset, 0.018);
    assert_eq!(m.inner_lining_stiffness, 1.2e10);
    assert_eq!(m.ground_lining_friction, 0.2);
    assert_eq!(m.outer_finger_stiffness_1, 4.0e9);
    assert_eq!(m.outer_finger_stiffness_2, 4.5e9);
    assert_eq!(m.housing_finger_stiffness, 2.3e8);
    assert_eq!(m.j_h, 0.25);
    let spec = m.spec();
    use model_core::spec::{MomentForm, Rotation};
    assert_eq!(spec.linings[0].form, MomentForm::Consistent);
    assert_eq!(spec.linings[0].rotation, Rotation::Backward);
    assert!(!spec.linings[1].lining_deformation);
    assert!(!spec.linings[2].follower_force);
    assert_eq!(spec.linings[2].span, Some([0.3, 0.4]));
    assert_eq!(spec.springs[3].at_b, Some(vec![-0.06]));
    assert!(spec.doc.starts_with("Every feature of the grammar at once"));
    cross_check(&mut m);
    m.mu = 0.1;
    m.j_h = 0.5;
    m.ground_lining_preload = 3.0e4;
    cross_check(&mut m);
}

/// The generated paper brake squeals where the paper says (Table 3, within about 1 %).
#[test]
fn generated_paper_brake_squeals_at_6452_hz_with_6_nodal_diameters() {
    let brake = specs::HeavyVehicleAirDisc::default();
    let modes = model_core::modes::complex_modes(&brake).expect("solves");
    let hit = modes.unstable().find(|m| {
        (m.frequency_hz - 6452.0).abs() < 0.01 * 6452.0 && m.nodal_diameters() == Some(6)
    });
    let m = hit.expect("an unstable 6 nodal-diameter mode near 6452 Hz");
    assert!(
        m.direction().expect("disc wave") > 0.5,
        "travels forward: {m}"
    );
}

#[test]
fn damped_brake_matches_runtime() {
    let m = specs::HeavyVehicleAirDiscDamped::default();
    const { assert!(specs::HeavyVehicleAirDiscDamped::DAMPED) };
    let d = Model::damping_parts(&m).expect("declared damping");
    // Every kind of damping is there: C is not diagonal (dashpots), K_imag is not zero.
    assert!(d.c.norm() > 0.0 && d.k_imag.norm() > 0.0);
    let n = d.c.nrows();
    assert!((0..n).any(|i| (0..n).any(|j| i != j && d.c[(i, j)] != 0.0)));
    cross_check(&mut specs::HeavyVehicleAirDiscDamped::default());
    // Damping coefficients are runtime coefficients on both roads alike.
    let mut m = specs::HeavyVehicleAirDiscDamped {
        zeta_pad: 0.01,
        damping_alpha: 0.0,
        ..Default::default()
    };
    set_named(&mut m, "linings[0].damping", 5.0e4).expect("known");
    assert_eq!(m.outer_lining_damping, 5.0e4);
    cross_check(&mut m);
}

#[test]
fn undamped_brakes_have_no_damping_parts() {
    const { assert!(!specs::HeavyVehicleAirDisc::DAMPED) };
    assert!(Model::damping_parts(&specs::HeavyVehicleAirDisc::default()).is_none());
    let runtime = RuntimeModel::new(&brakes::calibrated()).expect("valid");
    assert!(runtime.damping_parts().is_none());
}

/// Both roads refuse the same values with the same typed error.
#[test]
fn set_is_validated_alike_on_both_roads() {
    let mut generated = specs::HeavyVehicleAirDisc::default();
    let mut runtime = RuntimeModel::new(&brakes::calibrated()).expect("valid");
    for (name, value) in [
        ("mu", -0.2),
        ("mu", f64::NAN),
        ("bodies.disc.ei", 0.0),
        ("k_l", -1.0),
        ("springs[6].stiffness[0]", f64::INFINITY),
        ("bodies.housing.mass", 0.0),
        ("muu", 0.3),
        ("bodies.disc.e", 1.0),
    ] {
        let g = set_named(&mut generated, name, value).unwrap_err();
        let r = set_named(&mut runtime, name, value).unwrap_err();
        // NaN != NaN: compare the messages, which name the coefficient, value and rule.
        assert_eq!(g.to_string(), r.to_string(), "{name} = {value}");
        assert_eq!(
            std::mem::discriminant(&g),
            std::mem::discriminant(&r),
            "{name}"
        );
        assert!(g.to_string().contains(name), "{g}");
    }
    // Nothing was changed by the refused values.
    assert_eq!(generated, specs::HeavyVehicleAirDisc::default());
    assert_eq!(generated.mu, 0.35);
    set_named(&mut generated, "mu", 0.0).expect("zero friction is valid");
    set_named(&mut runtime, "mu", 0.0).expect("zero friction is valid");
}

/// Exact derivatives from the shared engine: the same on both roads, and equal to central
/// differences of the assembled matrices (for a coefficient of every kind, damping included).
#[test]
fn exact_derivatives_match_central_differences_on_both_roads() {
    let generated = specs::HeavyVehicleAirDiscDamped::default();
    let spec = Model::spec(&generated).expect("a beam brake");
    let runtime = RuntimeModel::new(&spec).expect("valid");
    let coefs = generated.coefficients();
    let names = [
        "mu",
        "k_l",
        "t",
        "zeta_pad",
        "bodies.disc.ei",
        "bodies.disc.mass",
        "bodies.disc.damping_ratio",
        "bodies.outer.loss_factor",
        "linings[0].damping",
        "springs[6].damping[1]",
        "damping.beta",
    ];
    let all = |m: &dyn Model| {
        let d = m.damping_parts().expect("damped");
        let k = m.stiffness_parts();
        [m.mass(), k.k0, k.kff, k.kld, d.c, d.k_imag]
    };
    for name in names {
        let i = coefs.iter().position(|c| c.name == name).expect(name);
        let dg = generated.derivatives(i).expect("exact");
        let dr = runtime.derivatives(i).expect("exact");
        let flat = |d: &model_core::Derivatives| {
            let c = d.damping.clone().expect("damped");
            [
                d.mass.clone(),
                d.stiffness.k0.clone(),
                d.stiffness.kff.clone(),
                d.stiffness.kld.clone(),
                c.c,
                c.k_imag,
            ]
        };
        let (g, r) = (flat(&dg), flat(&dr));
        let x = coefs[i].value;
        let h = 1e-6 * x.abs().max(1e-12);
        let mut up = runtime.clone();
        let mut down = runtime.clone();
        set_named(&mut up, name, x + h).expect("valid");
        set_named(&mut down, name, x - h).expect("valid");
        let (a, b) = (all(&up), all(&down));
        for k in 0..6 {
            let fd = (&a[k] - &b[k]) / (2.0 * h);
            let scale = fd.norm().max(r[k].norm());
            if scale == 0.0 {
                continue;
            }
            assert!(
                (&g[k] - &r[k]).norm() <= 1e-10 * scale,
                "{name}, part {k}: roads differ"
            );
            let e = (&r[k] - &fd).norm() / scale;
            assert!(e < 1e-5, "{name}, part {k}: exact vs difference {e:e}");
        }
    }
    assert!(generated.derivatives(coefs.len()).is_none());
}

/// The generated groups are the runtime road's on exact integrals, bit for bit (the same grouping
/// function on the same baked tables), and so are the matrices and a re-assembly after a change.
fn same_groups_as_runtime_exact(generated: &mut dyn Model) {
    use model_core::__private::assembly::Method;
    let bits = |m: &DMatrix<f64>| m.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let spec = generated.spec().expect("a beam brake");
    let name = spec.name.clone();
    let runtime = RuntimeModel::with(
        &spec,
        model_core::__private::check::CheckOptions::default(),
        Method::Exact,
    )
    .expect("valid");
    let ((g, gv), (r, rv)) = (
        generated.groups().expect("groups"),
        runtime.groups().unwrap(),
    );
    assert_eq!(gv, rv, "{name}: coefficient values");
    assert_eq!(
        (g.n, g.parts, g.slot_starts, g.slots),
        (r.n, r.parts, r.slot_starts, r.slots)
    );
    assert_eq!(
        (g.run_starts, g.runs),
        (r.run_starts, r.runs),
        "{name}: patterns"
    );
    for k in 0..g.len() {
        let differ = g
            .entries(k)
            .zip(r.entries(k))
            .filter(|(a, b)| a.2.to_bits() != b.2.to_bits())
            .map(|(a, b)| (a.0, a.1, a.2, b.2))
            .collect::<Vec<_>>();
        assert!(
            differ.is_empty(),
            "{name}: group {k} ({:?} {:?}) differs at {} entries, first {:?}",
            g.part(k),
            g.slots(k),
            differ.len(),
            differ.first()
        );
    }
    assert_eq!(generated.has_modal_damping(), runtime.has_modal_damping());
    let (pg, pr) = (generated.stiffness_parts(), runtime.stiffness_parts());
    assert_eq!(bits(&pg.k0), bits(&pr.k0), "{name}: K0");
    assert_eq!(bits(&pg.kld), bits(&pr.kld), "{name}: K_LD");
    assert_eq!(bits(&generated.mass()), bits(&runtime.mass()), "{name}: M");
    if let (Some(a), Some(b)) = (generated.damping_parts(), runtime.damping_parts()) {
        assert_eq!(bits(&a.c), bits(&b.c), "{name}: C");
        assert_eq!(bits(&a.k_imag), bits(&b.k_imag), "{name}: K_imag");
    }
    // Re-assembly into buffers equals stiffness_parts bit for bit after each change.
    let mut buffers = model_core::__private::assembly::Reassembly::new(generated.ndof());
    let names: Vec<String> = generated
        .coefficients()
        .into_iter()
        .map(|c| c.name)
        .collect();
    for (i, c) in names.iter().enumerate().take(6) {
        let value = generated.coefficients()[i].value * 1.25;
        set_named(generated, c, value).expect("a valid value");
        let expected = generated.stiffness_parts();
        let got = generated.reassemble(&mut buffers);
        assert_eq!(
            bits(&got.kff),
            bits(&expected.kff),
            "{name}: K_FF after {c}"
        );
        assert_eq!(got, &expected, "{name}: after {c}");
    }
}

#[test]
fn generated_groups_are_the_runtime_exact_groups_bit_for_bit() {
    same_groups_as_runtime_exact(&mut specs::HeavyVehicleAirDisc::default());
    same_groups_as_runtime_exact(&mut specs::HeavyVehicleAirDiscAppendixB::default());
    same_groups_as_runtime_exact(&mut specs::HeavyVehicleAirDiscDamped::default());
    same_groups_as_runtime_exact(&mut specs::OffsetPads::default());
    same_groups_as_runtime_exact(&mut specs::SinglePadRig::default());
    same_groups_as_runtime_exact(&mut specs::SimpleBeam::default());
    same_groups_as_runtime_exact(&mut specs::HeavyVehicleAirDiscReduced::default());
    // The inherent re-assembly of the generated model, into the same buffers type.
    let mut brake = specs::HeavyVehicleAirDisc::default();
    let mut buffers = brake.reassembly();
    for mu in [0.3, 0.5, 0.5] {
        brake.mu = mu;
        let (k0, kff, kld) = brake.stiffness_parts();
        let got = brake.reassemble(&mut buffers);
        assert_eq!(got.k0.as_slice(), k0.as_slice());
        assert_eq!(got.kff.as_slice(), kff.as_slice());
        assert_eq!(got.kld.as_slice(), kld.as_slice());
    }
}
