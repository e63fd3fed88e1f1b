//! Unit tests of quantities and units: parsing, prefixes, conversion, rendering, hints.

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
