//! `brake_model!` variants written as differences (`pub struct X: from "file.toml";` plus the
//! statements that change) against the specs crate's full declarations of the same brakes:
//! same spec, same matrices, bit for bit.

use model_core::Model;
use nalgebra::DMatrix;
use specs::brake_model;

brake_model! {
    /// The paper's brake with 200 mm pads; the pad-to-abutment springs move in with the pad ends.
    pub struct ShortPads: from "examples/heavy_vehicle.toml";

    pad outer { length: 200 mm }
    pad inner { length: 200 mm }
    spring outer -- ground at 100 mm stiffness 400 MN/m;
    spring inner -- ground at 100 mm stiffness 400 MN/m;
}

brake_model! {
    /// Pads moved 20 mm apart, their abutment springs with them.
    pub struct OffsetPads: from "examples/heavy_vehicle.toml";

    pad outer { centre: 20 mm }
    pad inner { centre: -20 mm }
    spring outer -- ground at 145 mm stiffness 4.0e8;
    spring inner -- ground at 105 mm stiffness 4.0e8;
}

brake_model! {
    /// Ten functions per flexible body.
    pub struct Reduced: from "examples/heavy_vehicle.toml";

    disc disc { functions: 10 }
    pad outer { functions: 10 }
    pad inner { functions: 10 }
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
}

#[test]
fn variants_equal_the_full_declarations() {
    same(&ShortPads::default(), &specs::ShortPads::default());
    same(&OffsetPads::default(), &specs::OffsetPads::default());
    same(
        &Reduced::default(),
        &specs::HeavyVehicleAirDiscReduced::default(),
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
