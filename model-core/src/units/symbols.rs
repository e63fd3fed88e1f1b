//! The unit symbols accepted (base units and SI prefixes), the symbols refused with what to
//! write instead, and the hint for an unknown symbol.

use super::dimension::{Dimension, Unit, UnitError};
use crate::suggest::did_you_mean;

/// The base units: symbol, dimension, decade.
const BASE_UNITS: [(&str, Dimension, i32); 7] = [
    ("m", Dimension::LENGTH, 0),
    ("g", Dimension::MASS, -3),
    ("s", Dimension::TIME, 0),
    ("N", Dimension::FORCE, 0),
    ("Pa", Dimension::PRESSURE, 0),
    ("Hz", Dimension::FREQUENCY, 0),
    ("rad", Dimension::NONE, 0),
];

/// The SI prefixes: letter, decade (`µ` is accepted as well as `u`).
const PREFIXES: [(char, i32); 8] = [
    ('n', -9),
    ('u', -6),
    ('µ', -6),
    ('m', -3),
    ('c', -2),
    ('k', 3),
    ('M', 6),
    ('G', 9),
];

/// Symbols people write that are not units here, with what to write instead.
const NOT_UNITS: [(&str, &str); 12] = [
    ("min", "minutes are not a unit here; write seconds (`60 s`)"),
    ("h", "hours are not a unit here; write seconds (`3600 s`)"),
    ("deg", "degrees are not a unit here; write radians (`rad`)"),
    ("rpm", "rpm is not a unit here; write a frequency in `Hz`"),
    ("t", "tonnes are not a unit here; write `Mg` or `1000 kg`"),
    (
        "bar",
        "bar is not a unit here; write `Pa` (1 bar = 100 kPa)",
    ),
    ("psi", "only SI units: write `Pa`"),
    ("in", "only SI units: write `m` or `mm`"),
    ("ft", "only SI units: write `m`"),
    ("lb", "only SI units: write `kg`"),
    ("lbf", "only SI units: write `N`"),
    ("kgf", "kilogram-force is not a unit here; write `N`"),
];

/// Symbols that start products people run together (`Nm`, `Ns`, `Pas`, `kgm`).
const RUN_TOGETHER: [&str; 4] = ["N", "Pa", "Hz", "kg"];

/// Every unit symbol, base units first, then prefixed in prefix order.
fn symbols() -> Vec<String> {
    let mut out: Vec<String> = BASE_UNITS.iter().map(|(s, ..)| s.to_string()).collect();
    for (p, _) in PREFIXES {
        for (s, ..) in BASE_UNITS {
            out.push(format!("{p}{s}"));
        }
    }
    out
}

/// Looks up one unit symbol (`mm`, `kN`, `Hz`).
pub(super) fn lookup(sym: &str) -> Option<Unit> {
    let base = |s: &str| {
        BASE_UNITS
            .iter()
            .find(|(b, ..)| *b == s)
            .map(|(_, dimension, decade)| Unit {
                dimension: *dimension,
                decade: *decade,
            })
    };
    if let Some(u) = base(sym) {
        return Some(u);
    }
    let mut chars = sym.chars();
    let first = chars.next()?;
    let (_, d) = PREFIXES.iter().find(|(p, _)| *p == first)?;
    let u = base(chars.as_str())?;
    Some(Unit {
        dimension: u.dimension,
        decade: u.decade + d,
    })
}

/// The error for an unknown symbol, with the most useful hint.
pub(super) fn unknown(sym: &str) -> UnitError {
    UnitError::UnknownUnit {
        unit: sym.to_string(),
        hint: hint(sym, None),
    }
}

/// SI prefixes that are not accepted here, with their names (for `dm`, `hPa`, `TPa`).
const OTHER_PREFIXES: [(char, &str); 8] = [
    ('d', "deci"),
    ('h', "hecto"),
    ('p', "pico"),
    ('f', "femto"),
    ('a', "atto"),
    ('T', "tera"),
    ('P', "peta"),
    ('E', "exa"),
];

/// Full-width ASCII forms (U+FF01 to U+FF5E, and the ideographic space) as ASCII: the part of
/// NFKC that an East Asian input method produces in unit symbols (`ｍｍ` for `mm`).
fn ascii_width(s: &str) -> String {
    s.chars()
        .map(|c| match c {
            '\u{FF01}'..='\u{FF5E}' => char::from_u32(c as u32 - 0xFEE0).unwrap_or(c),
            '\u{3000}' => ' ',
            c => c,
        })
        .collect()
}

/// The hint for an unknown symbol: a symbol written another way, a product run together, an
/// unsupported prefix, or the one nearest symbol (of the `expected` dimension when the caller
/// knows it); nothing when no candidate is close or several are equally close.
pub(super) fn hint(sym: &str, expected: Option<Dimension>) -> String {
    let narrow = ascii_width(sym);
    if narrow != sym {
        return match lookup(&narrow) {
            Some(_) => format!(" (full-width characters; write `{narrow}`)"),
            None => format!(" (full-width characters; `{narrow}` is not a unit either)"),
        };
    }
    if let Some((_, why)) = NOT_UNITS.iter().find(|(s, _)| *s == sym) {
        return format!(" ({why})");
    }
    if let Some(split) = (1..sym.len())
        .filter(|&i| sym.is_char_boundary(i))
        .find(|&i| RUN_TOGETHER.contains(&&sym[..i]) && lookup(&sym[i..]).is_some())
    {
        // `Nm` for `N m`: a product run together. Only after the symbols such products start
        // with, so that a typo like `mmm` suggests `mm`, not `m mm`.
        return format!(" (did you mean `{} {}`?)", &sym[..split], &sym[split..]);
    }
    let mut chars = sym.chars();
    if let (Some(p), rest) = (chars.next(), chars.as_str()) {
        let base = BASE_UNITS.iter().any(|(b, ..)| *b == rest);
        if let Some((_, name)) = OTHER_PREFIXES
            .iter()
            .find(|(q, _)| *q == p)
            .filter(|_| base)
        {
            return format!(
                " (the prefix `{p}` ({name}) is not used here; prefixes are n, u or µ, m, c, k, M, G)"
            );
        }
    }
    let fits = |c: &str| expected.is_none_or(|d| lookup(c).is_some_and(|u| u.dimension == d));
    let all: Vec<String> = symbols().into_iter().filter(|c| fits(c)).collect();
    // Case slips first (`hz`, `KN`), then the nearest symbol within two edits, if only one is.
    if let Some(c) = all.iter().find(|c| c.to_lowercase() == sym.to_lowercase()) {
        return format!(" (did you mean `{c}`?)");
    }
    let scored: Vec<(usize, &str)> = all
        .iter()
        .map(|c| (crate::suggest::edit_distance(sym, c), c.as_str()))
        .filter(|(d, c)| *d <= 2.max(sym.len() / 3) && *d < c.chars().count().max(1))
        .collect();
    let best = scored.iter().map(|(d, _)| *d).min();
    let nearest: Vec<&str> = scored
        .iter()
        .filter(|(d, _)| Some(*d) == best)
        .map(|(_, c)| *c)
        .collect();
    match nearest.as_slice() {
        [only] => did_you_mean(sym, &[only]),
        _ => String::new(),
    }
}
