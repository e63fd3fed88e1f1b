//! Seeded mutation test of unit strings (issue 18): random quantities built from numbers
//! (extreme exponents, signs, malformed), unit symbols (SI and not, prefixes, full-width and
//! other non-ASCII characters, control characters), operators, powers, parentheses and very long
//! runs, read by `units::parse` and `units::parse_unit` and as a field of the example spec
//! (`Brake::open` on the text, the CLI's road).
//!
//! Every case must end within the watchdog, never panic; an error is a short message (at most 4
//! lines of at most 160 characters); a quantity that reads is finite, and equals the bare
//! number times its unit's power of ten; a spec that opens has finite matrices. 600 cases by
//! default; `FUZZ_UNITS_CASES=N` changes the count.

mod fuzz;

use fuzz::{guarded, short_message, Rng, Tally};
use model_core::__private::brake::{Brake, Source};
use model_core::__private::units;
use model_core::Model;

/// The spec a unit string is put into.
const EXAMPLE: &str = include_str!("../../examples/heavy_vehicle.toml");

/// Numbers a quantity starts with.
const NUMBERS: &[&str] = &[
    "250",
    "1",
    "0",
    "-0",
    "-3.5",
    "+2",
    "1e3",
    "2.5E-3",
    ".5",
    "5.",
    "1e308",
    "1.7976931348623157e308",
    "1e-308",
    "5e-324",
    "1e400",
    "1e-400",
    "1e9999999999",
    "1e9223372036854775807",
    "1e-9223372036854775808",
    "1e99999999999999999999",
    "99999999999999999999999999999999999999999999999999999999999999999999999999999999",
    "--1",
    "1e",
    "1e+",
    "e5",
    "",
    "nan",
    "inf",
    "１２",
    "0x10",
    "1_000",
    "1,5",
];

/// Unit symbols and fragments.
const ATOMS: &[&str] = &[
    "m",
    "mm",
    "cm",
    "um",
    "µm",
    "μm",
    "nm",
    "km",
    "Gm",
    "Mm",
    "dm",
    "kg",
    "g",
    "mg",
    "s",
    "ms",
    "us",
    "N",
    "kN",
    "MN",
    "mN",
    "Pa",
    "kPa",
    "GPa",
    "MPa",
    "hPa",
    "Hz",
    "kHz",
    "rad",
    "mrad",
    "min",
    "h",
    "deg",
    "in",
    "ft",
    "lb",
    "psi",
    "ｍｍ",
    "Ｎ",
    "ｋｇ",
    "Nm",
    "kNm",
    "mmm",
    "NN",
    "1",
    "2",
    "0",
    "(",
    ")",
    "((",
    "))",
    "^",
    "^^",
    "//",
    "**",
    "µ",
    "é",
    "Å",
    "\u{0}",
    "\u{1b}[31m",
    "\u{202e}",
    "\t",
    "m²",
    "m³",
    "s⁻¹",
    "·",
    "×",
];

/// Operators between symbols.
const OPERATORS: &[&str] = &[" ", " ", "*", "/", "/", "-", "", "  ", " / ", "·"];

/// Powers after `^`.
const POWERS: &[&str] = &[
    "2",
    "-1",
    "3",
    "12",
    "13",
    "-12",
    "0",
    "24",
    "99",
    "99999999999",
    "-2147483648",
    "2147483647",
    "+2",
    "-",
    "",
    "2.5",
    "(2)",
];

/// Unit symbols that read, for expressions that mostly do.
const GOOD: &[&str] = &[
    "m", "mm", "um", "µm", "km", "Gm", "kg", "g", "s", "ms", "N", "kN", "Pa", "GPa", "Hz", "rad",
];

/// A random unit expression.
fn unit(rng: &mut Rng) -> String {
    if rng.chance(40) {
        let mut u = rng.pick(GOOD).to_string();
        for _ in 0..rng.below(3) {
            u.push_str(rng.pick::<&str>(&[" ", "*", "/"]));
            u.push_str(rng.pick::<&str>(GOOD));
            if rng.chance(30) {
                u.push_str(rng.pick::<&str>(&["^2", "^-1", "^3", "^12", "^-12"]));
            }
        }
        return u;
    }
    let mut u = String::new();
    let depth = if rng.chance(15) { rng.below(20) } else { 0 };
    u.push_str(&"(".repeat(depth));
    for k in 0..=rng.below(4) {
        if k > 0 {
            u.push_str(rng.pick::<&str>(OPERATORS));
        }
        u.push_str(rng.pick::<&str>(ATOMS));
        if rng.chance(25) {
            u.push('^');
            u.push_str(rng.pick::<&str>(POWERS));
        }
    }
    if rng.chance(80) {
        u.push_str(&")".repeat(depth));
    }
    if rng.chance(5) {
        // Very long: past the parser's limit or just under it.
        let atom = rng.pick(ATOMS).to_string();
        let n = 10 + rng.below(300);
        u = vec![atom; n].join(*rng.pick(OPERATORS));
    }
    u
}

/// A random quantity text: a number, a separator and (mostly) a unit.
fn quantity(rng: &mut Rng) -> (String, String, String) {
    let number = rng.pick(NUMBERS).to_string();
    let u = if rng.chance(85) {
        unit(rng)
    } else {
        String::new()
    };
    let sep = *rng.pick(&["", " ", " ", "  ", "\t", "*"]);
    let mut text = format!("{number}{sep}{u}");
    if rng.chance(5) {
        text = format!("  {text}  ");
    }
    (text, number, u)
}

/// Fields of the example spec a quantity is put into (`line start`, the value it replaces).
const FIELDS: &[&str] = &[
    "length = 1.301",
    "ei = 65706.0",
    "mass = 30.32",
    "thickness = 0.045",
    "foundation = 1.3653e9",
    "length = 0.25",
    "ei = 1179.0",
    "value = 0.35",
    "value = 1.215e10",
    "functions = 20",
];

/// How a case ended.
const READ: &str = "read";
const REFUSED: &str = "refused";

/// Checks one quantity text through the parser: `Err` when the contract is broken.
fn parsed(text: &str, number: &str, unit_text: &str) -> Result<&'static str, String> {
    let q = match units::parse(text) {
        Ok(q) => q,
        Err(e) => {
            short_message(&e.to_string(), None)?;
            return Ok(REFUSED);
        }
    };
    if !q.value.is_finite() {
        return Err(format!("parse({text:?}) gave {}", q.value));
    }
    // With a unit, the value is the bare number shifted by the unit's power of ten.
    if let (Ok(u), Ok(bare)) = (units::parse_unit(unit_text.trim()), units::parse(number)) {
        let want = bare.value * 10f64.powi(u.decade);
        let scale = want.abs().max(q.value.abs());
        if want.is_finite() && scale > 1e-290 && (q.value - want).abs() > 1e-12 * scale {
            return Err(format!(
                "parse({text:?}) gave {} but {number} times 1e{} is {want}",
                q.value, u.decade
            ));
        }
    }
    Ok(READ)
}

/// Checks the unit expression alone.
fn unit_parsed(unit_text: &str) -> Result<(), String> {
    match units::parse_unit(unit_text) {
        Ok(u) if u.decade.abs() > 300 => Err(format!(
            "parse_unit({unit_text:?}) has the scale 1e{}",
            u.decade
        )),
        Ok(_) => Ok(()),
        Err(e) => short_message(&e.to_string(), None),
    }
}

/// Checks the quantity as a field of the example spec, opened as the CLI does.
fn in_spec(text: &str, field: &str) -> Result<&'static str, String> {
    let key = field.split(" = ").next().unwrap_or(field);
    let quoted = format!("{key} = {}", toml_string(text));
    let spec = EXAMPLE.replacen(field, &quoted, 1);
    let brake = match Brake::open(Source::SpecText {
        text: spec,
        label: "fuzz.toml".into(),
    }) {
        Ok(b) => b,
        Err(e) => {
            short_message(&e.to_string(), None)?;
            return Ok(REFUSED);
        }
    };
    let (m, k) = (brake.mass(), brake.stiffness());
    if m.iter().chain(k.iter()).any(|x| !x.is_finite()) {
        return Err(format!(
            "{key} = {text:?} opened with a non-finite matrix entry"
        ));
    }
    Ok(READ)
}

/// `text` as a TOML basic string.
fn toml_string(text: &str) -> String {
    toml::Value::String(text.to_string()).to_string()
}

/// Every case through the parser, the unit parser and (one in four) a spec field.
#[test]
fn mutated_unit_strings_read_or_give_a_short_error() {
    let cases = fuzz::cases("FUZZ_UNITS_CASES", 600);
    let mut rng = Rng::new(0x756e_6974);
    let mut tally = Tally::default();
    for case in 0..cases {
        let (text, number, u) = quantity(&mut rng);
        let field = *rng.pick(FIELDS);
        let spec = case % 4 == 0;
        let (t, n, uu) = (text.clone(), number.clone(), u.clone());
        let r = guarded(move || {
            let end = parsed(&t, &n, &uu)?;
            unit_parsed(&uu)?;
            if spec {
                in_spec(&t, field)?;
            }
            Ok::<_, String>(end)
        });
        match r {
            Ok(Ok(end)) => tally.ended(end),
            Ok(Err(why)) | Err(why) => tally.failed(why, format!("    {text:?} (field {field})")),
        }
    }
    assert!(tally.count(READ) > 0, "no unit string read");
    tally.finish("unit strings");
}

/// Known quantities read as documented, so the mutation cases start from a working parser.
#[test]
fn plain_quantities_read_in_si() {
    assert_eq!(units::parse("250 mm").map(|q| q.value), Ok(0.25));
    assert_eq!(units::parse("4.09e9 N/m").map(|q| q.value), Ok(4.09e9));
    assert_eq!(in_spec("1301 mm", "length = 1.301"), Ok(READ));
}
