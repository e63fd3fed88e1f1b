//! `brake_model!` with units: the paper's brake declared with a unit on every quantity (mm, cm,
//! kN, GN, GPa, g/m, Mg, ...) lowers to the SI declaration's spec and matrices, bit for bit.

use model_core::Model;
use nalgebra::DMatrix;
use specs::brake_model;

brake_model! {
    /// The paper's brake, calibrated set, with units everywhere.
    pub struct WithUnits;

    params { mu = 0.35, n0 = 100 kN/m, k_l = 12.15 GPa, t = 21.4711 mm, k_p6 = 3 GN/m }

    disc disc { length: 1301 mm, ei: 65.706 kN m^2, mass: 30.32 kg/m, thickness: 4.5 cm, foundation: 1.3653 GN/m^2, functions: 20 }
    pad outer { side: +z, length: 250 mm, ei: 1.179e3 N m^2, mass: 7873 g/m, offset: t, functions: 20 }
    pad inner { side: -z, length: 25 cm, ei: 1179 N*m^2, mass: 7.873 kg/m, offset: t, functions: 20 }
    rigid piston_a { mass: 1 kg }
    rigid piston_b { mass: 1000 g }
    rigid housing { mass: 18 kg, pitch: 36 cm }
    rigid finger { mass: 0.012 Mg, pitch: 360 mm }

    lining disc ~ outer { stiffness: k_l, friction: mu, preload: n0 }
    lining disc ~ inner { stiffness: k_l, friction: mu, preload: n0 }

    springs outer -- finger at [-32.5 mm, -41.7 mm, -50.8 mm, -60 mm, -69.2 mm, -78.3 mm, -87.5 mm]
        stiffness [4.09 GN/m, 40.9 GN/m, 409 GN/m, 4090 GN/m, 409e9 N/m, 40.9e6 kN/m, 4.09e9 N/m];
    springs outer -- finger at [32.5 mm, 41.7 mm, 50.8 mm, 60 mm, 69.2 mm, 78.3 mm, 87.5 mm]
        stiffness [4.09 GN/m, 40.9 GN/m, 409 GN/m, 4.09e12 N/m, 409 GN/m, 40.9 GN/m, 4.09 N/nm];
    springs inner -- piston_a at [-82.5 mm, -73.3 mm, -64.2 mm, -55 mm, -45.8 mm, -36.7 mm, -27.5 mm]
        stiffness [4.09 GN/m, 40.9 GN/m, 409 GN/m, 4090 GN/m, 409 GN/m, 40.9 GN/m, 4.09 kN/um];
    springs inner -- piston_b at [82.5mm, 73.3mm, 64.2mm, 55mm, 45.8mm, 36.7mm, 27.5mm]
        stiffness [4.09 GN/m, 40.9 GN/m, 409 GN/m, 4090 GN/m, 409 GN/m, 40.9 GN/m, 4.09 GN/m];
    spring outer -- ground at 125 mm stiffness 400 MN/m;
    spring inner -- ground at 12.5 cm stiffness 0.4 GN/m;
    spring housing -- ground at [-150 mm, 150 mm] stiffness 500 MN/m;
    spring housing -- finger at [-160 mm, 0.16 m] stiffness 234 kN/mm;
    spring piston_a -- housing at -55 mm stiffness k_p6;
    spring piston_b -- housing at 55 mm stiffness k_p6;
}

fn bits(m: &DMatrix<f64>) -> Vec<u64> {
    m.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn the_paper_brake_with_units_equals_the_si_declaration_bit_for_bit() {
    let (with, si) = (WithUnits::default(), specs::HeavyVehicleAirDisc::default());
    // Through the trait: the generated types' own `spec()`/`mass()` are typed differently.
    let (with, si): (&dyn Model, &dyn Model) = (&with, &si);
    let (mut a, b) = (with.spec().unwrap(), si.spec().unwrap());
    a.name.clone_from(&b.name);
    a.doc.clone_from(&b.doc);
    // Debug prints each f64 in its shortest round-trip form: equal strings, equal bits.
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
    assert_eq!(bits(&with.mass()), bits(&si.mass()));
    let (pa, pb) = (with.stiffness_parts(), si.stiffness_parts());
    assert_eq!(bits(&pa.k0), bits(&pb.k0));
    assert_eq!(bits(&pa.kff), bits(&pb.kff));
    assert_eq!(bits(&pa.kld), bits(&pb.kld));
    assert_eq!(bits(&with.stiffness()), bits(&si.stiffness()));
}

#[test]
fn the_declared_spec_reads_like_the_toml_road() {
    // The same quantities through the TOML road (model-core's normalize_units) agree too.
    let text = include_str!("../examples/heavy_vehicle.toml");
    let toml_spec = model_core::__private::variant::spec_from_str(text).unwrap();
    let mut a = Model::spec(&WithUnits::default()).unwrap();
    a.name.clone_from(&toml_spec.name);
    a.doc.clone_from(&toml_spec.doc);
    assert_eq!(a, toml_spec);
}
