//! The built-in brake of the paper: the heavy-vehicle air disc brake, in two parameter sets.
//!
//! Every value is docs/model.md section 6. Appendix B of the paper gives the disc, pad, lining and
//! spring data; it never lists the mounting foundation `k_m`, the friction-surface offset `t`,
//! the piston and caliper data, so those are the values docs/model.md section 6 chose (fitted to Table 1 and
//! eq. 15, or assumed for a heavy-vehicle brake). The `calibrated` set replaces Appendix B's
//! `EI1`, which contradicts the paper's own Table 1, by the value that makes Table 1 exact.

use crate::spec::{MomentForm, Spec};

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

/// The paper's brake with the calibrated set as a TOML spec: `examples/heavy_vehicle.toml`, the
/// one description of it (the CLI's example, the specs crate's base and this module read it).
pub const HEAVY_VEHICLE_TOML: &str = include_str!("../../examples/heavy_vehicle.toml");
/// The Appendix B set as its difference from [`HEAVY_VEHICLE_TOML`]:
/// `examples/heavy_vehicle_appendix_b.toml` (`base = "heavy_vehicle.toml"`).
pub const APPENDIX_B_TOML: &str = include_str!("../../examples/heavy_vehicle_appendix_b.toml");

/// Reads one of this module's TOML texts, its base resolved among them.
fn from_toml(text: &str) -> Spec {
    // The texts are compiled in and `brakes::tests` reads both, so this cannot fail at run time
    // unless the files were broken, which that test reports first.
    crate::variant::spec_from_texts(text, &[("heavy_vehicle.toml", HEAVY_VEHICLE_TOML)])
        .unwrap_or_else(|e| panic!("the built-in brake files are invalid: {e}"))
}

/// The paper's brake (66 dofs, paper moment form) with the calibrated set.
pub fn calibrated() -> Spec {
    from_toml(HEAVY_VEHICLE_TOML)
}

/// The paper's brake with Appendix B as printed.
pub fn appendix_b() -> Spec {
    from_toml(APPENDIX_B_TOML)
}

/// The paper's brake with a parameter set: disc, pads `outer` (+z, finger side) and `inner`
/// (-z, piston side), pistons `piston_a` (-x) and `piston_b` (+x), caliper halves `housing`
/// (piston side) and `finger`. Runtime parameters: `mu`, `n0`, `k_l`, `t`, `k_p6`.
pub fn heavy_vehicle(set: ParameterSet) -> Spec {
    match set {
        ParameterSet::Calibrated => calibrated(),
        ParameterSet::AppendixB => appendix_b(),
    }
}

/// Sets the moment form of every lining.
pub fn with_form(mut spec: Spec, form: MomentForm) -> Spec {
    for l in &mut spec.linings {
        l.form = form;
    }
    spec
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::{BodyKind, Value, GROUND};

    /// Both built-in files load, and hold the values of docs/model.md section 6 (checked here
    /// field by field against the paper's Appendix B, not against the loader's own output).
    #[test]
    fn brakes_files_are_valid_and_hold_the_paper_values() {
        let cal = crate::variant::spec_from_texts(HEAVY_VEHICLE_TOML, &[]).expect("calibrated");
        let app = crate::variant::spec_from_texts(
            APPENDIX_B_TOML,
            &[("heavy_vehicle.toml", HEAVY_VEHICLE_TOML)],
        )
        .expect("appendix B");
        assert_eq!(cal, calibrated());
        assert_eq!(app, appendix_b());
        let disc_ei = |s: &Spec| match &s.bodies[0].kind {
            BodyKind::Disc(d) => d.ei.clone(),
            other => panic!("first body is not the disc: {other:?}"),
        };
        assert_eq!(disc_ei(&cal), Value::Num(6.5706e4));
        assert_eq!(disc_ei(&app), Value::Num(8.994e4));
        let param = |s: &Spec, n: &str| s.params.iter().find(|p| p.name == n).map(|p| p.value);
        assert_eq!(param(&cal, "k_p6"), Some(3.0e9));
        assert_eq!(param(&app, "k_p6"), Some(1.0e9));
        for s in [&cal, &app] {
            assert_eq!(s.bodies.len(), 7);
            assert_eq!(s.linings.len(), 2);
            assert_eq!(s.springs.len(), 10);
            let profile: Vec<Value> = CONTACT_PROFILE.iter().map(|&k| k.into()).collect();
            let neg: Vec<f64> = FINGER_POINTS.iter().map(|x| -x).collect();
            assert_eq!(s.springs[0].at, neg);
            assert_eq!(s.springs[1].at, FINGER_POINTS.to_vec());
            assert_eq!(s.springs[3].at, PISTON_POINTS.to_vec());
            assert!(s.springs[..4].iter().all(|sp| sp.stiffness == profile));
            assert_eq!(s.springs[4].b, GROUND);
        }
        // Appendix B changes only what its file says.
        let mut back = app.clone();
        back.name.clone_from(&cal.name);
        back.doc.clone_from(&cal.doc);
        back.set_param("k_p6", 3.0e9);
        for b in &mut back.bodies {
            match &mut b.kind {
                BodyKind::Disc(d) => d.ei = Value::Num(6.5706e4),
                BodyKind::Rigid(r) if b.name.starts_with("piston") => r.mass = Value::Num(1.0),
                _ => {}
            }
        }
        assert_eq!(back, cal);
    }

    #[test]
    fn a_missing_base_text_is_an_error_not_a_panic() {
        let err = crate::variant::spec_from_texts(APPENDIX_B_TOML, &[]).unwrap_err();
        assert!(err.contains("heavy_vehicle.toml"), "{err}");
    }
}
