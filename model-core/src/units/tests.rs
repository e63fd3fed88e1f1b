use super::*;
use proptest::prelude::*;

fn q(text: &str) -> (f64, Dimension) {
    parse_quantity(text).unwrap_or_else(|e| panic!("{text}: {e}"))
}

fn err(text: &str) -> String {
    match parse(text) {
        Ok(q) => panic!("{text} parsed as {q:?}"),
        Err(e) => e.to_string(),
    }
}

const KG: Dimension = Dimension::MASS;
const M: Dimension = Dimension::LENGTH;
const S: Dimension = Dimension::TIME;

#[test]
fn every_base_unit() {
    // Written out by hand from the SI definitions, not from BASE_UNITS.
    let cases = [
        ("1 m", 1.0, Dimension::new(0, 1, 0)),
        ("1 g", 1e-3, Dimension::new(1, 0, 0)),
        ("1 s", 1.0, Dimension::new(0, 0, 1)),
        ("1 N", 1.0, Dimension::new(1, 1, -2)),
        ("1 Pa", 1.0, Dimension::new(1, -1, -2)),
        ("1 Hz", 1.0, Dimension::new(0, 0, -1)),
        ("1 rad", 1.0, Dimension::new(0, 0, 0)),
    ];
    for (text, value, dim) in cases {
        assert_eq!(q(text), (value, dim), "{text}");
    }
}

#[test]
fn every_prefix_on_every_unit() {
    let prefixes = [
        ("n", "e-9"),
        ("u", "e-6"),
        ("µ", "e-6"),
        ("m", "e-3"),
        ("c", "e-2"),
        ("k", "e3"),
        ("M", "e6"),
        ("G", "e9"),
    ];
    for (p, e) in prefixes {
        for (unit, extra) in [
            ("m", 0),
            ("s", 0),
            ("N", 0),
            ("Pa", 0),
            ("Hz", 0),
            ("rad", 0),
            ("g", -3),
        ] {
            let (v, d) = q(&format!("2.5 {p}{unit}"));
            let (_, base) = q(&format!("1 {unit}"));
            let exp: i32 = e[1..].parse::<i32>().unwrap() + extra;
            let want: f64 = format!("2.5e{exp}").parse().unwrap();
            assert_eq!(v, want, "{p}{unit}");
            assert_eq!(d, base, "{p}{unit}");
        }
    }
    assert_eq!(q("7.873 kg"), (7.873, KG));
}

#[test]
fn the_issue_examples() {
    assert_eq!(q("250 mm"), (0.25, Dimension::LENGTH));
    assert_eq!(q("1.179e3 N m^2"), (1179.0, Dimension::new(1, 3, -2)));
    assert_eq!(q("4.09e9 N/m"), (4.09e9, Dimension::new(1, 0, -2)));
    assert_eq!(q("1.215e10 N/m^2"), (1.215e10, Dimension::new(1, -1, -2)));
    assert_eq!(q("7.873 kg/m"), (7.873, Dimension::new(1, -1, 0)));
    assert_eq!(q("100 kN/m"), (1e5, Dimension::new(1, 0, -2)));
    assert_eq!(q("2e3 N s/m"), (2e3, Dimension::new(1, 0, -1)));
}

#[test]
fn products_quotients_powers() {
    let nm = Dimension::new(1, 2, -2);
    assert_eq!(q("3 N m").1, nm);
    assert_eq!(q("3 N*m").1, nm);
    assert_eq!(q("3 N * m").1, nm);
    assert_eq!(q("3 m N").1, nm);
    assert_eq!(q("1 N/m/m"), q("1 N/m^2"));
    assert_eq!(q("1 N/(m s)").1, Dimension::new(1, 0, -3));
    assert_eq!(q("1 m^2").1, Dimension::new(0, 2, 0));
    assert_eq!(q("1 s^-1"), q("1 Hz"));
    assert_eq!(q("1 1/s"), q("1 Hz"));
    assert_eq!(q("1 s^+2").1, Dimension::new(0, 0, 2));
    assert_eq!(q("1 (m/s)^2").1, Dimension::new(0, 2, -2));
    // Prefixes go with the symbol before the power: 1 mm^2 = 1e-6 m^2.
    assert_eq!(q("1 mm^2"), (1e-6, Dimension::new(0, 2, 0)));
    assert_eq!(q("3 GPa"), q("3e9 N/m^2"));
    assert_eq!(q("5 kg m^2"), (5.0, Dimension::new(1, 2, 0)));
    assert_eq!(q("12 N s/m^2").1, Dimension::new(1, -1, -1));
    // The kilogram as a kilo-gram: kg/m is SI (no factor).
    assert_eq!(q("30.32 kg/m").0, 30.32);
}

#[test]
fn metre_millimetre_millisecond() {
    assert_eq!(q("1 m"), (1.0, M));
    assert_eq!(q("1 mm"), (1e-3, M));
    assert_eq!(q("1 ms"), (1e-3, S));
    assert_eq!(q("1 m s").1, M.checked_mul(S).unwrap());
    assert_eq!(q("1 mN").1, Dimension::FORCE);
    assert!(
        err("1 min").contains("minutes are not a unit here"),
        "{}",
        err("1 min")
    );
}

#[test]
fn numbers_and_their_forms() {
    assert_eq!(parse("0.25").unwrap().dimension, None);
    assert_eq!(parse("0.25").unwrap().value, 0.25);
    assert_eq!(q("-32.5 mm").0, -0.0325);
    assert_eq!(q("+5 m").0, 5.0);
    assert_eq!(q(".5 m").0, 0.5);
    assert_eq!(q("5. m").0, 5.0);
    assert_eq!(q("250mm"), (0.25, M));
    assert_eq!(q("1E3 mm"), (1.0, M));
    assert_eq!(q("  4e8 N/m  ").0, 4e8);
    assert!(is_quantity("250 mm") && is_quantity("-1") && is_quantity(".5"));
    assert!(!is_quantity("k_l") && !is_quantity("mu") && !is_quantity("-z") && !is_quantity(""));
}

#[test]
fn conversion_is_bit_exact_decimal_shift() {
    // A product `x * 1e-3` is not always the correctly rounded decimal: the shift is.
    for (with_unit, si) in [
        ("32.5 mm", 0.0325),
        ("41.7 mm", 0.0417),
        ("50.8 mm", 0.0508),
        ("69.2 mm", 0.0692),
        ("78.3 mm", 0.0783),
        ("87.5 mm", 0.0875),
        ("21.4711 mm", 0.0214711),
        ("1301 mm", 1.301),
        ("0.1 mm", 0.0001),
        ("1.3653 GPa", 1.3653e9),
        ("7873 g/m", 7.873),
        ("36 cm", 0.36),
        ("64.2 mm", 0.0642),
        ("4.1 mm", 0.0041),
    ] {
        assert_eq!(q(with_unit).0.to_bits(), f64::to_bits(si), "{with_unit}");
    }
    // The multiplication really is off for some of these (so the test can fail).
    let off = ["64.2", "4.1", "41.7", "69.2"]
        .iter()
        .filter(|x| {
            let x: f64 = x.parse().unwrap();
            let d: f64 = format!("{x}e-3").parse().unwrap();
            (x * 1e-3).to_bits() != d.to_bits()
        })
        .count();
    assert!(off > 0);
}

#[test]
fn unknown_units_suggest() {
    let e = err("3 mmm");
    assert!(e.contains("unknown unit `mmm`"), "{e}");
    let e = err("50 hz");
    assert!(e.contains("did you mean `Hz`"), "{e}");
    let e = err("4 KN/m");
    assert!(e.contains("did you mean `kN`"), "{e}");
    let e = err("3 Nm");
    assert!(e.contains("did you mean `N m`"), "{e}");
    let e = err("3 kgm^2");
    assert!(e.contains("did you mean `kg m`"), "{e}");
    let e = err("3 Nwt");
    assert!(e.contains("unknown unit `Nwt`"), "{e}");
    let e = err("3 deg");
    assert!(e.contains("radians"), "{e}");
    let e = err("2 h");
    assert!(e.contains("hours"), "{e}");
    let e = err("3 Pas");
    assert!(e.contains("did you mean `Pa s`"), "{e}");
}

#[test]
fn malformed_quantities() {
    assert!(err("3 ^2").contains("a power needs a unit"));
    assert!(err("3^2").contains("a power needs a unit"));
    assert!(err("1 N/m s").contains("ambiguous"));
    assert!(err("1 N/m*s").contains("ambiguous"));
    assert!(err("1 m2").contains("write powers with `^`"));
    assert!(err("1 m^").contains("integer power"));
    assert!(err("1 m^x").contains("integer power"));
    assert!(err("1 m^99").contains("out of range"));
    assert!(err("1 (m").contains("without `)`"));
    assert!(err("1 m)").contains("without `(`"));
    assert!(err("1 N/").contains("unit expected"));
    assert!(err("1 m % s").contains("unexpected `%`"));
    assert!(err("1e999 m").contains("out of range"));
    assert!(err("1e99999999999999999999 m").contains("out of range"));
    assert!(err("abc").contains("not a number"));
    assert_eq!(parse(""), Err(UnitError::Empty));
    assert!(matches!(
        parse(&"1 m".repeat(100)),
        Err(UnitError::TooLong(_))
    ));
    assert!(err(&format!("1 {}m{}", "(".repeat(9), ")".repeat(9))).contains("too deep"));
    // Huge nested powers overflow the exponents without a panic.
    assert!(err("1 ((m^12)^12)^12").contains("out of range"));
    assert!(err(&format!("1 {}", "Gm ".repeat(60))).contains("out of range"));
}

#[test]
fn units_render_as_written_in_the_docs() {
    let cases = [
        (Dimension::NONE, "1"),
        (M, "m"),
        (KG, "kg"),
        (S, "s"),
        (Dimension::FORCE, "N"),
        (Dimension::new(1, 0, -2), "N/m"),
        (Dimension::new(1, -1, -2), "N/m^2"),
        (Dimension::new(1, 3, -2), "N m^2"),
        (Dimension::new(1, -1, 0), "kg/m"),
        (Dimension::new(1, 2, 0), "kg m^2"),
        (Dimension::new(0, 0, -1), "1/s"),
        (Dimension::new(1, 0, -1), "N s/m"),
        (Dimension::new(1, -1, -1), "N s/m^2"),
        (Dimension::new(0, 1, -1), "m/s"),
        (Dimension::new(0, -1, -1), "1/(m s)"),
    ];
    for (d, text) in cases {
        assert_eq!(d.to_string(), text);
    }
}

#[test]
fn field_table_matches_the_documented_units() {
    // The unit each field is documented with (spec.rs doc comments), parsed: an independent road.
    use FieldKind::*;
    let documented = [
        (Length, "m"),
        (BendingStiffness, "N m^2"),
        (MassPerLength, "kg/m"),
        (Mass, "kg"),
        (PitchInertia, "kg m^2"),
        (Thickness, "m"),
        (Offset, "m"),
        (Foundation, "N/m/m"),
        (LiningStiffness, "N/m/m"),
        (Preload, "N/m"),
        (Friction, "1"),
        (SpringStiffness, "N/m"),
        (DampingAlpha, "1/s"),
        (DampingBeta, "s"),
        (DampingRatio, "1"),
        (LossFactor, "1"),
        (Dashpot, "N s/m"),
        (LiningDashpot, "N s/m^2"),
    ];
    for (kind, unit) in documented {
        assert_eq!(
            kind.dimension(),
            parse_unit(unit).unwrap().dimension,
            "{kind:?}"
        );
    }
    assert_eq!(
        Length.check(parse_unit("N/m").unwrap().dimension),
        Err("expects a length (m), got N/m".to_string())
    );
    assert_eq!(field_kind(Section::Rigid, "mass"), Some(Mass));
    assert_eq!(field_kind(Section::Pad, "mass"), Some(MassPerLength));
    assert_eq!(field_kind(Section::Spring, "damping"), Some(Dashpot));
    assert_eq!(field_kind(Section::Lining, "damping"), Some(LiningDashpot));
    assert_eq!(field_kind(Section::Pad, "functions"), None);
}

proptest! {
    #[test]
    fn rendered_units_parse_back(kg in -4i32..5, m in -4i32..5, s in -4i32..5) {
        let d = Dimension::new(kg, m, s);
        let u = parse_unit(&d.unit()).unwrap();
        prop_assert_eq!(u.dimension, d);
        prop_assert_eq!(u.decade, 0);
    }

    #[test]
    fn any_text_is_an_answer_not_a_panic(text in "[0-9a-zA-Z .^*/()+-]{0,40}") {
        let _ = parse(&text);
    }
}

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

/// Full-width symbols are named as such, an unsupported prefix is named, and the did-you-mean
/// keeps to the field's dimension or stays silent when several symbols are as near.
#[test]
fn unknown_unit_hints_are_not_astray() {
    let e = err("3 ｍｍ");
    assert!(e.contains("full-width") && e.contains("`mm`"), "{e}");
    assert!(!e.contains("µN"), "{e}");
    let e = err("3 dm");
    assert!(e.contains("deci") && !e.contains("Gm"), "{e}");
    let e = parse_as("3 dm", Dimension::LENGTH).unwrap_err().to_string();
    assert!(e.contains("deci") && !e.contains("Gm"), "{e}");
    // `mNm`: `mN` and `mm` are one edit away; a length field means `mm`, without a field
    // nothing is suggested.
    let e = parse_as("3 mNm", Dimension::LENGTH)
        .unwrap_err()
        .to_string();
    assert!(e.contains("did you mean `mm`"), "{e}");
    assert!(!err("3 mNm").contains("did you mean"), "{}", err("3 mNm"));
    let e = parse_as("3 Hzz", Dimension::FREQUENCY)
        .unwrap_err()
        .to_string();
    assert!(e.contains("did you mean `Hz`"), "{e}");
    assert!(!err("3 xyzzy").contains("did you mean"));
    // A unit in a compound expression keeps the general hint.
    assert!(parse_as("3 N/hz", Dimension::new(1, 0, -1))
        .unwrap_err()
        .to_string()
        .contains("`Hz`"));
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
