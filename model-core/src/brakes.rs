//! The built-in brake of the paper: the heavy-vehicle air disc brake, in two parameter sets.
//!
//! Every value is docs/model.md section 6. Appendix B of the paper gives the disc, pad, lining and
//! spring data; it never lists the mounting foundation `k_m`, the friction-surface offset `t`,
//! the piston and caliper data, so those are the values docs/model.md section 6 chose (fitted to Table 1 and
//! eq. 15, or assumed for a heavy-vehicle brake). The `calibrated` set replaces Appendix B's
//! `EI1`, which contradicts the paper's own Table 1, by the value that makes Table 1 exact.

use crate::spec::*;

/// Which parameter set of docs/model.md section 6.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ParameterSet {
    /// `EI1` fitted to Table 1, stiffer pistons (`k_p6 = 3e9`), `m4 = m5 = 1.0`: the default.
    #[default]
    Calibrated,
    /// Appendix B as printed (`EI1 = 8.994e4`), `k_p6 = 1e9`, `m4 = m5 = 0.75`.
    AppendixB,
}

/// Pad-to-backing contact stiffness profile `S`, N/m (Appendix B), outer to inner spring.
pub const CONTACT_PROFILE: [f64; 7] = [4.09e9, 4.09e10, 4.09e11, 4.09e12, 4.09e11, 4.09e10, 4.09e9];
/// Pad-to-finger spring positions `|x|`, m (Appendix B `a_27pq`).
pub const FINGER_POINTS: [f64; 7] = [0.0325, 0.0417, 0.0508, 0.0600, 0.0692, 0.0783, 0.0875];
/// Pad-to-piston spring positions `|x|`, m (Appendix B `a_3pq`).
pub const PISTON_POINTS: [f64; 7] = [0.0825, 0.0733, 0.0642, 0.0550, 0.0458, 0.0367, 0.0275];

/// The paper's brake (66 dofs, paper moment form) with the calibrated set.
pub fn calibrated() -> Spec {
    heavy_vehicle(ParameterSet::Calibrated)
}

/// The paper's brake with Appendix B as printed.
pub fn appendix_b() -> Spec {
    heavy_vehicle(ParameterSet::AppendixB)
}

/// The paper's brake with a parameter set: disc, pads `outer` (+z, finger side) and `inner`
/// (-z, piston side), pistons `piston_a` (-x) and `piston_b` (+x), caliper halves `housing`
/// (piston side) and `finger`. Runtime parameters: `mu`, `n0`, `k_l`, `t`, `k_p6`.
pub fn heavy_vehicle(set: ParameterSet) -> Spec {
    let (ei1, k_p6, m_piston) = match set {
        ParameterSet::Calibrated => (6.5706e4, 3.0e9, 1.0),
        ParameterSet::AppendixB => (8.994e4, 1.0e9, 0.75),
    };
    let param = |name: &str, value: f64| Param {
        name: name.into(),
        value,
    };
    let pad = |side| {
        BodyKind::Pad(Pad {
            side,
            length: 0.250,
            centre: 0.0,
            ei: 1.179e3.into(),
            mass: 7.873.into(),
            offset: "t".into(),
            functions: 20,
            damping_ratio: None,
            loss_factor: None,
        })
    };
    let rigid = |mass: f64, pitch: bool| {
        BodyKind::Rigid(Rigid {
            mass: mass.into(),
            pitch: pitch.then_some(Pitch {
                length: 0.36,
                inertia: None,
            }),
            centre: 0.0,
        })
    };
    let body = |name: &str, kind| Body {
        name: name.into(),
        kind,
    };
    let lining = |pad: &str| Lining {
        disc: "disc".into(),
        pad: pad.into(),
        stiffness: "k_l".into(),
        friction: "mu".into(),
        preload: "n0".into(),
        span: None,
        form: MomentForm::Paper,
        rotation: Rotation::Forward,
        lining_deformation: true,
        follower_force: true,
        damping: None,
    };
    let springs = |a: &str, b: &str, at: Vec<f64>, stiffness: Vec<Value>| Spring {
        a: a.into(),
        b: b.into(),
        at,
        at_b: None,
        stiffness,
        damping: None,
    };
    let profile: Vec<Value> = CONTACT_PROFILE.iter().map(|&k| k.into()).collect();
    let neg = |xs: &[f64]| xs.iter().map(|x| -x).collect::<Vec<_>>();
    Spec {
        name: match set {
            ParameterSet::Calibrated => "HeavyVehicleAirDisc".into(),
            ParameterSet::AppendixB => "HeavyVehicleAirDiscAppendixB".into(),
        },
        doc: "Heavy-vehicle air disc brake of Flint & Hulten (2002), docs/model.md section 6."
            .into(),
        params: vec![
            param("mu", 0.35),
            param("n0", 1.0e5),
            param("k_l", 1.215e10),
            param("t", 0.0214711),
            param("k_p6", k_p6),
        ],
        bodies: vec![
            body(
                "disc",
                BodyKind::Disc(Disc {
                    length: 1.301,
                    ei: ei1.into(),
                    mass: 30.32.into(),
                    thickness: 0.045.into(),
                    foundation: 1.3653e9.into(),
                    functions: 20,
                    damping_ratio: None,
                    loss_factor: None,
                }),
            ),
            body("outer", pad(Side::Plus)),
            body("inner", pad(Side::Minus)),
            body("piston_a", rigid(m_piston, false)),
            body("piston_b", rigid(m_piston, false)),
            body("housing", rigid(18.0, true)),
            body("finger", rigid(12.0, true)),
        ],
        linings: vec![lining("outer"), lining("inner")],
        springs: vec![
            springs("outer", "finger", neg(&FINGER_POINTS), profile.clone()),
            springs("outer", "finger", FINGER_POINTS.to_vec(), profile.clone()),
            springs("inner", "piston_a", neg(&PISTON_POINTS), profile.clone()),
            springs("inner", "piston_b", PISTON_POINTS.to_vec(), profile),
            springs("outer", GROUND, vec![0.125], vec![4.0e8.into()]),
            springs("inner", GROUND, vec![0.125], vec![4.0e8.into()]),
            springs("housing", GROUND, vec![-0.15, 0.15], vec![5.0e8.into()]),
            springs("housing", "finger", vec![-0.16, 0.16], vec![2.34e8.into()]),
            springs("piston_a", "housing", vec![-0.055], vec!["k_p6".into()]),
            springs("piston_b", "housing", vec![0.055], vec!["k_p6".into()]),
        ],
        damping: None,
    }
}

/// Sets the moment form of every lining.
pub fn with_form(mut spec: Spec, form: MomentForm) -> Spec {
    for l in &mut spec.linings {
        l.form = form;
    }
    spec
}
