//! `brake_model!` variants written as differences (`pub struct X: from "file.toml";` plus the
//! statements that change) against full declarations of the same brakes: same spec, same
//! matrices, bit for bit. The specs crate's brakes are all differences from
//! `examples/heavy_vehicle.toml`; their earlier full declarations were shown equal to them bit
//! for bit (commit "The paper's brake exists once") and then removed. What stays: the paper's
//! brake written in full (`tests/fixtures/heavy_vehicle_air_disc.rs`, the docs' example), and
//! each variant's spec checked against its description carried out in Rust.

use model_core::Model;
use nalgebra::DMatrix;
use specs::brake_model;

/// The paper's brake as a full declaration (each statement written out), the docs' example.
mod full {
    use specs::brake_model;
    include!("fixtures/heavy_vehicle_air_disc.rs");
}

brake_model! {
    /// The paper's brake with 200 mm pads; the pad-to-abutment springs move in with the pad ends.
    pub struct ShortPads: from "examples/heavy_vehicle.toml";

    pad outer { length: 200 mm }
    pad inner { length: 200 mm }
    spring outer -- ground at 100 mm stiffness 400 MN/m;
    spring inner -- ground at 100 mm stiffness 400 MN/m;
}

brake_model! {
    /// Only parameters and a lining changed.
    pub struct Slippery: from "examples/heavy_vehicle.toml";

    params { mu = 0.6 }
    lining disc ~ inner { preload: 50 kN/m }
}

fn bits(m: &DMatrix<f64>) -> Vec<u64> {
    m.iter().map(|x| x.to_bits()).collect()
}

/// Same spec (but for name and doc) and the same matrices, bit for bit.
fn same(a: &dyn Model, b: &dyn Model) {
    let (mut sa, sb) = (a.spec().unwrap(), b.spec().unwrap());
    sa.name.clone_from(&sb.name);
    sa.doc.clone_from(&sb.doc);
    assert_eq!(format!("{sa:?}"), format!("{sb:?}"));
    assert_eq!(bits(&a.mass()), bits(&b.mass()));
    let (pa, pb) = (a.stiffness_parts(), b.stiffness_parts());
    assert_eq!(bits(&pa.k0), bits(&pb.k0));
    assert_eq!(bits(&pa.kff), bits(&pb.kff));
    assert_eq!(bits(&pa.kld), bits(&pb.kld));
    match (a.damping_parts(), b.damping_parts()) {
        (None, None) => {}
        (Some(da), Some(db)) => {
            assert_eq!(bits(&da.c), bits(&db.c));
            assert_eq!(bits(&da.k_imag), bits(&db.k_imag));
        }
        (da, db) => panic!("one is damped, the other not: {da:?} / {db:?}"),
    }
}

#[test]
fn the_paper_brake_equals_its_full_declaration() {
    same(
        &specs::HeavyVehicleAirDisc::default(),
        &full::HeavyVehicleAirDisc::default(),
    );
}

#[test]
fn the_grammar_example_equals_the_specs_variant() {
    // model-macros/GRAMMAR.md's variant example, written with units.
    same(&ShortPads::default(), &specs::ShortPads::default());
}

#[test]
fn the_paper_brake_is_the_built_in_one() {
    // specs and brakes::calibrated() both read examples/heavy_vehicle.toml; the full
    // declaration is the independent road.
    let anon = |mut s: model_core::Spec| {
        s.name.clear();
        s.doc.clear();
        s
    };
    assert_eq!(
        anon(Model::spec(&full::HeavyVehicleAirDisc::default()).unwrap()),
        anon(model_core::brakes::calibrated())
    );
}

#[test]
fn a_variant_changes_only_what_it_says() {
    let mut want = Model::spec(&specs::HeavyVehicleAirDisc::default()).unwrap();
    want.set_param("mu", 0.6);
    want.linings[1].preload = model_core::spec::Value::Num(5e4);
    let mut got = Model::spec(&Slippery::default()).unwrap();
    got.name.clone_from(&want.name);
    got.doc.clone_from(&want.doc);
    assert_eq!(got, want);
    // The struct's own doc comment replaces the base's.
    assert_eq!(
        Model::spec(&Slippery::default()).unwrap().doc,
        "Only parameters and a lining changed."
    );
}

/// The calibrated spec with `edit` applied, named `name`: each variant's description (its doc
/// comment) carried out on the spec in Rust, an independent road to the merge.
fn calibrated_with(edit: impl FnOnce(&mut model_core::Spec)) -> model_core::Spec {
    let mut s = model_core::brakes::calibrated();
    edit(&mut s);
    s
}

/// The pad named `name` of a spec.
fn pad<'a>(s: &'a mut model_core::Spec, name: &str) -> &'a mut model_core::spec::Pad {
    match s
        .bodies
        .iter_mut()
        .find(|b| b.name == name)
        .map(|b| &mut b.kind)
    {
        Some(model_core::spec::BodyKind::Pad(p)) => p,
        _ => panic!("no pad {name}"),
    }
}

/// The only spring between `a` and `b`.
fn spring<'a>(s: &'a mut model_core::Spec, a: &str, b: &str) -> &'a mut model_core::spec::Spring {
    let mut found = s.springs.iter_mut().filter(|sp| sp.a == a && sp.b == b);
    let one = found.next().expect("the spring");
    assert!(found.next().is_none(), "one spring {a} -- {b}");
    one
}

#[test]
fn specs_differences_change_only_what_their_docs_say() {
    use model_core::spec::{BodyKind, Damping, Param, Value};
    let anon = |mut s: model_core::Spec| {
        s.name.clear();
        s.doc.clear();
        s
    };
    let got = |m: &dyn Model| anon(m.spec().unwrap());
    let want = anon;

    let short = calibrated_with(|s| {
        for p in ["outer", "inner"] {
            pad(s, p).length = 0.2;
            spring(s, p, "ground").at = vec![0.1];
        }
    });
    assert_eq!(got(&specs::ShortPads::default()), want(short));

    let offset = calibrated_with(|s| {
        pad(s, "outer").centre = 0.02;
        pad(s, "inner").centre = -0.02;
        spring(s, "outer", "ground").at = vec![0.145];
        spring(s, "inner", "ground").at = vec![0.105];
    });
    assert_eq!(got(&specs::OffsetPads::default()), want(offset));

    let abutment = calibrated_with(|s| {
        spring(s, "outer", "ground").at = vec![-0.125];
        spring(s, "inner", "ground").at = vec![-0.125];
    });
    assert_eq!(got(&specs::AbutmentOtherEnd::default()), want(abutment));

    let reduced = calibrated_with(|s| {
        for b in &mut s.bodies {
            match &mut b.kind {
                BodyKind::Disc(d) => d.functions = 10,
                BodyKind::Pad(p) => p.functions = 10,
                _ => {}
            }
        }
    });
    assert_eq!(
        got(&specs::HeavyVehicleAirDiscReduced::default()),
        want(reduced)
    );

    let damped = calibrated_with(|s| {
        s.params.push(Param {
            name: "zeta_pad".into(),
            value: 0.002,
        });
        for b in &mut s.bodies {
            match (&mut b.kind, b.name.as_str()) {
                (BodyKind::Disc(d), _) => {
                    d.damping_ratio = Some(Value::Num(0.0005));
                    d.loss_factor = Some(Value::Num(0.0002));
                }
                (BodyKind::Pad(p), name) => {
                    p.damping_ratio = Some("zeta_pad".into());
                    if name == "outer" {
                        p.loss_factor = Some(Value::Num(0.01));
                    }
                }
                _ => {}
            }
        }
        for l in &mut s.linings {
            l.damping = Some(Value::Num(2.0e4));
        }
        for (a, b, c) in [
            ("outer", "ground", vec![50.0]),
            ("inner", "ground", vec![50.0]),
            ("housing", "ground", vec![200.0, 300.0]),
            ("housing", "finger", vec![100.0]),
        ] {
            spring(s, a, b).damping = Some(c.into_iter().map(Value::Num).collect());
        }
        s.damping = Some(Damping {
            alpha: Value::Num(2.0),
            beta: Value::Num(1.0e-7),
        });
    });
    assert_eq!(
        got(&specs::HeavyVehicleAirDiscDamped::default()),
        want(damped)
    );
}
