//! Unit tests of spec documents with units: normalizing a whole spec, the problems it
//! reports by field, and the reverse (`with_units`).

use super::*;

/// The paper's brake (examples/heavy_vehicle.toml) written with units everywhere.
const WITH_UNITS: &str = r#"
name = "HeavyVehicleAirDisc"
doc = "Heavy-vehicle air disc brake of Flint & Hulten (2002), docs/model.md section 6."

[[params]]
name = "mu"
value = "0.35"

[[params]]
name = "n0"
value = "100 kN/m"

[[params]]
name = "k_l"
value = "12.15 GPa"

[[params]]
name = "t"
value = "21.4711 mm"

[[params]]
name = "k_p6"
value = "3 GN/m"

[[bodies]]
name = "disc"
kind = "disc"
length = "1301 mm"
ei = "65.706 kN m^2"
mass = "30.32 kg/m"
thickness = "4.5 cm"
foundation = "1.3653 GN/m^2"
functions = 20

[[bodies]]
name = "outer"
kind = "pad"
side = "+z"
length = "250 mm"
centre = "0 mm"
ei = "1.179e3 N m^2"
mass = "7873 g/m"
offset = "t"
functions = 20

[[bodies]]
name = "inner"
kind = "pad"
side = "-z"
length = "0.25 m"
centre = "0 m"
ei = "1179 N*m^2"
mass = "7.873 kg/m"
offset = "t"
functions = 20

[[bodies]]
name = "piston_a"
kind = "rigid"
mass = "1 kg"
centre = "0 m"

[[bodies]]
name = "piston_b"
kind = "rigid"
mass = "1000 g"
centre = "0 m"

[[bodies]]
name = "housing"
kind = "rigid"
mass = "18 kg"
centre = "0 m"

[bodies.pitch]
length = "36 cm"

[[bodies]]
name = "finger"
kind = "rigid"
mass = "0.012 Mg"
centre = "0 m"

[bodies.pitch]
length = "360 mm"

[[linings]]
disc = "disc"
pad = "outer"
stiffness = "k_l"
friction = "mu"
preload = "n0"
form = "paper"
rotation = "forward"
lining_deformation = true
follower_force = true

[[linings]]
disc = "disc"
pad = "inner"
stiffness = "k_l"
friction = "mu"
preload = "n0"
form = "paper"
rotation = "forward"
lining_deformation = true
follower_force = true

[[springs]]
a = "outer"
b = "finger"
at = ["-32.5 mm", "-41.7 mm", "-50.8 mm", "-60 mm", "-69.2 mm", "-78.3 mm", "-87.5 mm"]
stiffness = ["4.09 GN/m", "40.9 GN/m", "409 GN/m", "4090 GN/m", "409e9 N/m", "40.9e6 kN/m", "4.09e9 N/m"]

[[springs]]
a = "outer"
b = "finger"
at = ["32.5 mm", "41.7 mm", "50.8 mm", "60 mm", "69.2 mm", "78.3 mm", "87.5 mm"]
stiffness = ["4.09 GN/m", "40.9 GN/m", "409 GN/m", "4.09e12 N/m", "409 GN/m", "40.9 GN/m", "4.09 N/nm"]

[[springs]]
a = "inner"
b = "piston_a"
at = ["-82.5 mm", "-73.3 mm", "-64.2 mm", "-55 mm", "-45.8 mm", "-36.7 mm", "-27.5 mm"]
stiffness = ["4.09 GN/m", "40.9 GN/m", "409 GN/m", "4090 GN/m", "409 GN/m", "40.9 GN/m", "4.09 kN/um"]

[[springs]]
a = "inner"
b = "piston_b"
at = ["82.5 mm", "73.3 mm", "64.2 mm", "55 mm", "45.8 mm", "36.7 mm", "27.5 mm"]
stiffness = ["4.09 GN/m", "40.9 GN/m", "409 GN/m", "4090 GN/m", "409 GN/m", "40.9 GN/m", "4.09 GN/m"]

[[springs]]
a = "outer"
b = "ground"
at = ["125 mm"]
stiffness = ["400 MN/m"]

[[springs]]
a = "inner"
b = "ground"
at = ["12.5 cm"]
stiffness = ["0.4 GN/m"]

[[springs]]
a = "housing"
b = "ground"
at = ["-150 mm", "150 mm"]
stiffness = ["500 MN/m"]

[[springs]]
a = "housing"
b = "finger"
at = ["-160 mm", "0.16 m"]
stiffness = ["234 kN/mm"]

[[springs]]
a = "piston_a"
b = "housing"
at = ["-55 mm"]
stiffness = ["k_p6"]

[[springs]]
a = "piston_b"
b = "housing"
at = ["55 mm"]
stiffness = ["k_p6"]
"#;

const SI: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../examples/heavy_vehicle.toml"
));

fn doc(text: &str) -> toml::Value {
    toml::Value::Table(toml::from_str(text).unwrap())
}

#[test]
fn the_paper_brake_with_units_equals_the_si_file_bit_for_bit() {
    let mut with_units = doc(WITH_UNITS);
    normalize_units(&mut with_units).unwrap();
    let mut si = doc(SI);
    // Bare numbers stay as they are.
    let unchanged = si.clone();
    normalize_units(&mut si).unwrap();
    assert_eq!(si, unchanged);
    let a: crate::spec::Spec = with_units.try_into().unwrap();
    let b: crate::spec::Spec = toml::from_str(SI).unwrap();
    // Debug prints each f64 in its shortest round-trip form: equal strings, equal bits.
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
    assert_eq!(a, b);
}

fn problems(text: &str) -> Vec<String> {
    let mut v = doc(text);
    match normalize_units(&mut v) {
        Ok(()) => Vec::new(),
        Err(p) => p.iter().map(ToString::to_string).collect(),
    }
}

/// The SI file with one line replaced.
fn si_with(from: &str, to: &str) -> String {
    assert!(SI.contains(from), "{from}");
    SI.replacen(from, to, 1)
}

#[test]
fn wrong_dimensions_name_the_field() {
    let p = problems(&si_with("length = 0.25", "length = \"250 N/m\""));
    assert_eq!(p, ["bodies.outer.length: expects a length (m), got N/m"]);
    // The commonest slip: a spring stiffness (N/m) for a lining's stiffness per length.
    let p = problems(&si_with(
        "stiffness = \"k_l\"",
        "stiffness = \"1.2e10 N/m\"",
    ));
    assert_eq!(
        p,
        ["linings[0].stiffness: expects a lining stiffness per length (N/m^2), got N/m"]
    );
    // kg for kg/m, and kg/m for kg.
    let p = problems(&si_with("mass = 30.32", "mass = \"30.32 kg\""));
    assert_eq!(
        p,
        ["bodies.disc.mass: expects a mass per length (kg/m), got kg"]
    );
    let p = problems(&si_with("mass = 18.0", "mass = \"18 kg/m\""));
    assert_eq!(p, ["bodies.housing.mass: expects a mass (kg), got kg/m"]);
    // An element of a spring array, and an unknown unit with its suggestion.
    let p = problems(&si_with(
        "4.09e10, 4.09e11",
        "\"4.09e10 N/m\", \"4.09e11 Nm\"",
    ));
    assert_eq!(
        p,
        ["springs[0].stiffness[2]: unknown unit `Nm` (did you mean `N m`?)"]
    );
    let p = problems(&si_with("length = 0.36", "length = \"0.36 m^2\""));
    assert_eq!(
        p,
        ["bodies.housing.pitch.length: expects a length (m), got m^2"]
    );
}

#[test]
fn every_problem_is_reported() {
    let text = si_with("length = 1.301", "length = \"1.301 s\"");
    let text = text.replacen("thickness = 0.045", "thickness = \"45 mmm\"", 1);
    let text = text.replacen("value = 0.35", "value = \"0.35 ^2\"", 1);
    let p = problems(&text);
    assert_eq!(p.len(), 3, "{p:?}");
    assert!(p[0].starts_with("params.mu: "), "{p:?}");
    assert!(p
        .iter()
        .any(|m| m.starts_with("bodies.disc.length: expects a length (m), got s")));
    assert!(p
        .iter()
        .any(|m| m.starts_with("bodies.disc.thickness: unknown unit `mmm`")));
}

#[test]
fn a_parameter_has_one_dimension() {
    // k_p6 (a spring stiffness) used for a lining stiffness too: an error on the second use.
    let text = si_with("stiffness = \"k_l\"", "stiffness = \"k_p6\"");
    let p = problems(&text);
    let second = |i: usize| {
        format!(
            "springs[{i}].stiffness[0]: parameter `k_p6` is used here as a spring stiffness \
             (N/m), but as a lining stiffness per length (N/m^2) at linings[0].stiffness"
        )
    };
    assert_eq!(p, [second(8), second(9)]);
    // A parameter's own unit fixes its dimension.
    let text = si_with("value = 1.215e10", "value = \"1.215e10 N/m\"");
    let p = problems(&text);
    assert_eq!(
        p,
        [
            "linings[0].stiffness: parameter `k_l` is used here as a lining stiffness per length \
             (N/m^2), but its value at params.k_l is in N/m",
            "linings[1].stiffness: parameter `k_l` is used here as a lining stiffness per length \
             (N/m^2), but its value at params.k_l is in N/m"
        ]
    );
    // Same dimension from two kinds of field (thickness and offset are both m): fine.
    let text = si_with("thickness = 0.045", "thickness = \"t\"");
    assert!(problems(&text).is_empty());
}

#[test]
fn damping_fields_have_their_dimensions() {
    let text = format!("{SI}\n[damping]\nalpha = \"2 Hz\"\nbeta = \"10 us\"\n");
    let mut v = doc(&text);
    normalize_units(&mut v).unwrap();
    assert_eq!(v["damping"]["alpha"].as_float(), Some(2.0));
    assert_eq!(v["damping"]["beta"].as_float(), Some(1e-5));
    let text = format!("{SI}\n[damping]\nalpha = \"2 s\"\n");
    assert_eq!(
        problems(&text),
        ["damping.alpha: expects a mass-proportional damping rate (1/s), got s"]
    );
}

#[test]
fn with_units_is_the_reverse_of_normalize() {
    let mut v = doc(SI);
    with_units(&mut v).unwrap();
    let outer = &v["bodies"][1];
    assert_eq!(outer["length"].as_str(), Some("0.25 m"));
    assert_eq!(outer["ei"].as_str(), Some("1179 N m^2"));
    assert_eq!(outer["mass"].as_str(), Some("7.873 kg/m"));
    assert_eq!(
        v["bodies"][0]["foundation"].as_str(),
        Some("1.3653e9 N/m^2")
    );
    assert_eq!(v["bodies"][5]["mass"].as_str(), Some("18 kg"));
    assert_eq!(
        v["springs"][0]["stiffness"][3].as_str(),
        Some("4.09e12 N/m")
    );
    assert_eq!(v["springs"][0]["at"][0].as_str(), Some("-0.0325 m"));
    // Parameters take the unit of their use; friction stays a bare number.
    let param = |i: usize| v["params"][i]["value"].clone();
    assert_eq!(param(0).as_float(), Some(0.35));
    assert_eq!(param(2).as_str(), Some("1.215e10 N/m^2"));
    assert_eq!(param(3).as_str(), Some("0.0214711 m"));
    assert_eq!(param(4).as_str(), Some("3e9 N/m"));
    normalize_units(&mut v).unwrap();
    let back: crate::spec::Spec = v.try_into().unwrap();
    let si: crate::spec::Spec = toml::from_str(SI).unwrap();
    assert_eq!(format!("{back:?}"), format!("{si:?}"));
}

/// A spec field in full-width characters is reported with the field and the hint.
#[test]
fn a_full_width_unit_in_a_spec_names_the_field() {
    let p = problems("[[bodies]]\nname = \"disc\"\nkind = \"disc\"\nlength = \"250 ｍｍ\"\n");
    assert!(
        p.iter()
            .any(|m| m.contains("bodies.disc.length") && m.contains("write `mm`")),
        "{p:?}"
    );
}
