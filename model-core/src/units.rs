//! Quantities with units: one dimension table and one unit parser, shared by `brake_model!`
//! (at lowering) and the TOML loader ([`normalize_units`], run once at load time).
//!
//! A quantity is a decimal number followed by a unit expression: `250 mm`, `1.179e3 N m^2`,
//! `4.09e9 N/m`, `1.215e10 N/m^2`, `100 kN/m`, `2e3 N s/m`. Without a unit a number is SI and
//! is not checked, so every existing declaration keeps its meaning.
//!
//! - Dimensions are integer exponents over (kg, m, s) ([`Dimension`]).
//! - Units: `m`, `g` (hence `kg`), `s`, `N`, `Pa`, `Hz`, `rad`; SI prefixes `n`, `u` (or `µ`),
//!   `m`, `c`, `k`, `M`, `G`. Products by a space or `*` (`N m`, `N*m`), quotients by `/`
//!   (`N/m`, `kg/m`, `N s/m`, `N/m/m`), integer powers by `^` (`m^2`, `s^-1`), parentheses
//!   (`N/(m s)`), and `1` as a factor (`1/s`).
//! - A letter run is one unit symbol: `m` is the metre, `mm` the millimetre, `ms` the
//!   millisecond, and `m s` a metre times a second; `mN` is a millinewton (write `N m` for a
//!   moment). A symbol is a whole base unit or one prefix letter before a base unit, so no
//!   symbol reads two ways. `min`, `h`, `deg` and other non-SI units are not units here: they are
//!   errors that say what to write instead.
//! - A product after a quotient (`N/m s`) is refused as ambiguous: write `N s/m` or `N/(m s)`.
//! - Every unit scale is an exact power of ten (the prefixes, `g` = 1e-3 kg; `N`, `Pa`, `Hz`,
//!   `rad` are coherent SI). Conversion therefore shifts the decimal exponent of the written
//!   number and parses the result once, so `32.5 mm` gives the same `f64`, bit for bit, as the
//!   literal `0.0325` (a multiplication `32.5 * 1e-3` could be one ulp off). That is also why
//!   units with other scales (minutes, degrees, inches) are left out.
//!
//! Why no crate: `uom` and `dimensioned` check dimensions in the type system at compile time and
//! parse no strings, and the macro needs to read a unit from tokens and the loader from a TOML
//! string with the same code; general unit-database crates (e.g. `rink-core`) accept far more
//! than a model deck should (minutes, inches, non-power-of-ten scales) and convert through their
//! own number types, losing the bit-exact decimal shift above. The algebra here is three
//! integer exponents and a power of ten, so a small parser is the smaller dependency.
//!
//! Each field of a spec has a [`FieldKind`] with its dimension ([`field_kind`] is the table);
//! a quantity of another dimension is an error naming the field:
//! `bodies.outer.length: expects a length (m), got N/m`.

use crate::brake::reader::echo;
use crate::suggest::did_you_mean;
use std::fmt;
use thiserror::Error;

/// Longest quantity or unit text accepted (bounds the parser's work on bad input).
pub const MAX_TEXT: usize = 200;
/// Deepest parenthesis nesting accepted in a unit expression.
const MAX_NESTING: usize = 8;
/// Largest power accepted after `^`.
const MAX_POWER: i32 = 12;
/// Largest exponent of kg, m or s a unit may reach (keeps the algebra far from overflow; no
/// physical unit comes near).
const MAX_EXPONENT: i32 = 24;
/// Largest power of ten a unit may reach (`Gm^12` is 1e108).
const MAX_DECADE: i32 = 120;

/// A physical dimension as integer exponents of kg, m and s.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Dimension {
    /// Exponent of the kilogram.
    pub kg: i32,
    /// Exponent of the metre.
    pub m: i32,
    /// Exponent of the second.
    pub s: i32,
}

impl Dimension {
    /// A dimensionless number (friction, ratios, radians).
    pub const NONE: Dimension = Dimension::new(0, 0, 0);
    /// Metre.
    pub const LENGTH: Dimension = Dimension::new(0, 1, 0);
    /// Kilogram.
    pub const MASS: Dimension = Dimension::new(1, 0, 0);
    /// Second.
    pub const TIME: Dimension = Dimension::new(0, 0, 1);
    /// Newton, kg m s^-2.
    pub const FORCE: Dimension = Dimension::new(1, 1, -2);
    /// Pascal, N/m^2 (also a stiffness per length per length).
    pub const PRESSURE: Dimension = Dimension::new(1, -1, -2);
    /// Hertz, 1/s.
    pub const FREQUENCY: Dimension = Dimension::new(0, 0, -1);

    /// The dimension kg^kg m^m s^s.
    pub const fn new(kg: i32, m: i32, s: i32) -> Dimension {
        Dimension { kg, m, s }
    }

    /// The product of two dimensions; `None` on exponent overflow.
    pub fn checked_mul(self, o: Dimension) -> Option<Dimension> {
        Some(Dimension::new(
            self.kg.checked_add(o.kg)?,
            self.m.checked_add(o.m)?,
            self.s.checked_add(o.s)?,
        ))
    }

    /// The quotient of two dimensions; `None` on exponent overflow.
    pub fn checked_div(self, o: Dimension) -> Option<Dimension> {
        self.checked_mul(o.checked_pow(-1)?)
    }

    /// The dimension to an integer power; `None` on exponent overflow.
    pub fn checked_pow(self, p: i32) -> Option<Dimension> {
        Some(Dimension::new(
            self.kg.checked_mul(p)?,
            self.m.checked_mul(p)?,
            self.s.checked_mul(p)?,
        ))
    }

    /// The SI unit of this dimension as this module parses it: `m`, `N/m^2`, `kg/m`, `N s/m`.
    pub fn unit(self) -> String {
        // Newtons whenever seconds appear in the denominator with a mass (forces, stiffnesses,
        // dashpots: N/m, N s/m^2 rather than kg/s^2, kg/(m s)); kg otherwise (kg/m, kg m^2).
        let plain = [("kg", self.kg), ("m", self.m), ("s", self.s)];
        let newtons = [
            ("N", self.kg),
            ("m", self.m.saturating_sub(self.kg)),
            ("s", self.s.saturating_add(self.kg.saturating_mul(2))),
        ];
        let use_n = self.kg > 0 && self.s < 0;
        render(if use_n { &newtons } else { &plain })
    }
}

/// Writes factors as `a b^2/(c d)`, `1/s` or `1`.
fn render(factors: &[(&str, i32)]) -> String {
    let part = |e: u32, sym: &str| {
        if e == 1 {
            sym.to_string()
        } else {
            format!("{sym}^{e}")
        }
    };
    let num: Vec<String> = factors
        .iter()
        .filter(|(_, e)| *e > 0)
        .map(|(s, e)| part(e.unsigned_abs(), s))
        .collect();
    let den: Vec<String> = factors
        .iter()
        .filter(|(_, e)| *e < 0)
        .map(|(s, e)| part(e.unsigned_abs(), s))
        .collect();
    let top = if num.is_empty() {
        "1".to_string()
    } else {
        num.join(" ")
    };
    match den.len() {
        0 => top,
        1 => format!("{top}/{}", den[0]),
        _ => format!("{top}/({})", den.join(" ")),
    }
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.unit())
    }
}

/// A parsed unit: its dimension and its scale, exactly `10^decade` SI units.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Unit {
    /// Dimension of the unit.
    pub dimension: Dimension,
    /// The unit is `10^decade` times the coherent SI unit of its dimension.
    pub decade: i32,
}

impl Unit {
    const ONE: Unit = Unit {
        dimension: Dimension::NONE,
        decade: 0,
    };

    fn mul(self, o: Unit) -> Option<Unit> {
        Unit {
            dimension: self.dimension.checked_mul(o.dimension)?,
            decade: self.decade.checked_add(o.decade)?,
        }
        .bounded()
    }

    fn pow(self, p: i32) -> Option<Unit> {
        Unit {
            dimension: self.dimension.checked_pow(p)?,
            decade: self.decade.checked_mul(p)?,
        }
        .bounded()
    }

    /// `None` when an exponent passes [`MAX_EXPONENT`] or the scale [`MAX_DECADE`].
    fn bounded(self) -> Option<Unit> {
        let d = self.dimension;
        let ok = [d.kg, d.m, d.s].iter().all(|e| e.abs() <= MAX_EXPONENT)
            && self.decade.abs() <= MAX_DECADE;
        ok.then_some(self)
    }
}

/// A number as written, converted to SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quantity {
    /// The value in SI units.
    pub value: f64,
    /// The dimension of the written unit; `None` when no unit was written (SI, unchecked).
    pub dimension: Option<Dimension>,
}

/// Why a quantity or unit could not be read.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum UnitError {
    /// Nothing to read.
    #[error("empty quantity")]
    Empty,
    /// Longer than [`MAX_TEXT`].
    #[error("`{}...` is too long for a quantity ({MAX_TEXT} characters at most)", echo(.0))]
    TooLong(String),
    /// The text does not start with a number.
    #[error("`{}` is not a number with a unit (like `250 mm`)", echo(.0))]
    NotANumber(String),
    /// The number converted to SI is not a finite `f64`.
    #[error("`{}` is out of range for a number", echo(.0))]
    OutOfRange(String),
    /// A unit symbol that is not known.
    #[error("unknown unit `{}`{hint}", echo(unit))]
    UnknownUnit {
        /// The symbol as written.
        unit: String,
        /// ` (did you mean ...)` or an explanation, possibly empty.
        hint: String,
    },
    /// `^` after a bare number.
    #[error("`{}`: a power needs a unit (`^` follows a number without one)", echo(.0))]
    PowerOnNumber(String),
    /// A product after a quotient.
    #[error("`{}` is ambiguous: a product after `/`; write the numerator first (`N s/m`) or use parentheses (`N/(m s)`)", echo(.0))]
    Ambiguous(String),
    /// Any other malformed unit expression.
    #[error("cannot read unit `{}`: {why}", echo(unit))]
    Syntax {
        /// The unit expression.
        unit: String,
        /// What is wrong.
        why: String,
    },
}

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
fn lookup(sym: &str) -> Option<Unit> {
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
fn unknown(sym: &str) -> UnitError {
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
fn hint(sym: &str, expected: Option<Dimension>) -> String {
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

/// [`parse`] for a field of dimension `expected`: an unknown unit written alone is matched
/// against the units of that dimension only (`dm` in a length field suggests no force).
pub fn parse_as(text: &str, expected: Dimension) -> Result<Quantity, UnitError> {
    match parse(text) {
        Err(UnitError::UnknownUnit { unit, .. })
            if text.trim().strip_suffix(unit.as_str()).is_some_and(|num| {
                number_prefix(num.trim_end()).is_some_and(|(_, end)| end == num.trim_end().len())
            }) =>
        {
            let hint = hint(&unit, Some(expected));
            Err(UnitError::UnknownUnit { unit, hint })
        }
        other => other,
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Sym(String),
    Int(String),
    Star,
    Slash,
    Caret,
    Open,
    Close,
}

fn tokenize(text: &str) -> Result<Vec<Tok>, UnitError> {
    let syntax = |why: String| UnitError::Syntax {
        unit: text.to_string(),
        why,
    };
    let mut out = Vec::new();
    let mut chars = text.chars().peekable();
    while let Some(&c) = chars.peek() {
        if c.is_whitespace() {
            chars.next();
        } else if c.is_alphabetic() {
            let mut s = String::new();
            while let Some(&c) = chars.peek().filter(|c| c.is_alphabetic()) {
                s.push(c);
                chars.next();
            }
            out.push(Tok::Sym(s));
        } else if c.is_ascii_digit() || ((c == '-' || c == '+') && out.last() == Some(&Tok::Caret))
        {
            let mut s = String::from(c);
            chars.next();
            while let Some(&c) = chars.peek().filter(|c| c.is_ascii_digit()) {
                s.push(c);
                chars.next();
            }
            out.push(Tok::Int(s));
        } else {
            chars.next();
            out.push(match c {
                '*' | '·' => Tok::Star,
                '/' => Tok::Slash,
                '^' => Tok::Caret,
                '(' => Tok::Open,
                ')' => Tok::Close,
                _ => return Err(syntax(format!("unexpected `{c}`"))),
            });
        }
    }
    Ok(out)
}

struct Parser<'a> {
    text: &'a str,
    toks: Vec<Tok>,
    pos: usize,
}

impl Parser<'_> {
    fn syntax(&self, why: impl Into<String>) -> UnitError {
        UnitError::Syntax {
            unit: self.text.to_string(),
            why: why.into(),
        }
    }

    fn overflow(&self) -> UnitError {
        self.syntax("powers out of range")
    }

    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos)
    }

    /// expr := term { ('*' | juxtaposition) term | '/' term }, no product after a quotient.
    fn expr(&mut self, depth: usize) -> Result<Unit, UnitError> {
        let mut acc = self.term(depth)?;
        let mut divided = false;
        loop {
            match self.peek() {
                None | Some(Tok::Close) => return Ok(acc),
                Some(Tok::Slash) => {
                    self.pos += 1;
                    let t = self.term(depth)?.pow(-1).ok_or_else(|| self.overflow())?;
                    acc = acc.mul(t).ok_or_else(|| self.overflow())?;
                    divided = true;
                }
                Some(_) => {
                    if divided {
                        return Err(UnitError::Ambiguous(self.text.to_string()));
                    }
                    if self.peek() == Some(&Tok::Star) {
                        self.pos += 1;
                    }
                    let t = self.term(depth)?;
                    acc = acc.mul(t).ok_or_else(|| self.overflow())?;
                }
            }
        }
    }

    /// term := atom [ '^' int ]
    fn term(&mut self, depth: usize) -> Result<Unit, UnitError> {
        let atom = self.atom(depth)?;
        if self.peek() != Some(&Tok::Caret) {
            return Ok(atom);
        }
        self.pos += 1;
        let Some(Tok::Int(p)) = self.peek().cloned() else {
            return Err(self.syntax("`^` needs an integer power (`m^2`, `s^-1`)"));
        };
        self.pos += 1;
        let p: i32 = p
            .parse()
            .ok()
            // `unsigned_abs`: `i32::MIN.abs()` overflows (`m^-2147483648`).
            .filter(|p: &i32| p.unsigned_abs() <= MAX_POWER.unsigned_abs())
            .ok_or_else(|| self.syntax(format!("power `{p}` out of range")))?;
        atom.pow(p).ok_or_else(|| self.overflow())
    }

    /// atom := symbol | '1' | '(' expr ')'
    fn atom(&mut self, depth: usize) -> Result<Unit, UnitError> {
        let tok = self.peek().cloned();
        self.pos += 1;
        match tok {
            Some(Tok::Sym(s)) => lookup(&s).ok_or_else(|| unknown(&s)),
            Some(Tok::Int(i)) if i == "1" => Ok(Unit::ONE),
            Some(Tok::Int(i)) => Err(self.syntax(format!(
                "a number `{i}` inside a unit; write powers with `^` (`m^2`)"
            ))),
            Some(Tok::Open) => {
                if depth >= MAX_NESTING {
                    return Err(self.syntax("parentheses nested too deep"));
                }
                let u = self.expr(depth + 1)?;
                if self.peek() != Some(&Tok::Close) {
                    return Err(self.syntax("`(` without `)`"));
                }
                self.pos += 1;
                Ok(u)
            }
            Some(Tok::Close) => Err(self.syntax("`)` without `(`")),
            Some(_) => Err(self.syntax("a unit expected before an operator")),
            None => Err(self.syntax("a unit expected at the end")),
        }
    }
}

/// Parses a unit expression (`N/m^2`, `kg m^2`, `N s/m`).
pub fn parse_unit(text: &str) -> Result<Unit, UnitError> {
    if text.len() > MAX_TEXT {
        return Err(UnitError::TooLong(text.chars().take(20).collect()));
    }
    let toks = tokenize(text)?;
    if toks.is_empty() {
        return Err(UnitError::Empty);
    }
    let mut p = Parser { text, toks, pos: 0 };
    let u = p.expr(0)?;
    if p.pos < p.toks.len() {
        return Err(p.syntax("`)` without `(`"));
    }
    Ok(u)
}

/// Length of the decimal number at the start of `s` (sign, digits, point, exponent), if any.
fn number_prefix(s: &str) -> Option<(usize, usize)> {
    let b = s.as_bytes();
    let mut i = 0;
    if matches!(b.first(), Some(b'+' | b'-')) {
        i += 1;
    }
    let digits = |i: &mut usize| {
        let start = *i;
        while b.get(*i).is_some_and(u8::is_ascii_digit) {
            *i += 1;
        }
        *i - start
    };
    let mut n = digits(&mut i);
    if b.get(i) == Some(&b'.') {
        i += 1;
        n += digits(&mut i);
    }
    if n == 0 {
        return None;
    }
    let mantissa = i;
    if matches!(b.get(i), Some(b'e' | b'E')) {
        let mut j = i + 1;
        if matches!(b.get(j), Some(b'+' | b'-')) {
            j += 1;
        }
        if digits(&mut j) > 0 {
            i = j;
        }
    }
    Some((mantissa, i))
}

/// Whether `text` starts like a number (so it is a quantity, not a parameter name).
pub fn is_quantity(text: &str) -> bool {
    number_prefix(text.trim_start()).is_some()
}

/// Reads a number with an optional unit and converts it to SI (`"250 mm"` -> 0.25 m).
pub fn parse(text: &str) -> Result<Quantity, UnitError> {
    if text.len() > MAX_TEXT {
        return Err(UnitError::TooLong(text.chars().take(20).collect()));
    }
    let t = text.trim();
    if t.is_empty() {
        return Err(UnitError::Empty);
    }
    let (mantissa, end) = number_prefix(t).ok_or_else(|| UnitError::NotANumber(t.to_string()))?;
    let rest = t[end..].trim();
    let exponent: i64 = match t[mantissa..end].get(1..) {
        Some(e) if !e.is_empty() => e
            .parse()
            .map_err(|_| UnitError::OutOfRange(t.to_string()))?,
        _ => 0,
    };
    let (decade, dimension) = if rest.is_empty() {
        (0, None)
    } else if rest.starts_with('^') {
        return Err(UnitError::PowerOnNumber(t.to_string()));
    } else {
        let u = parse_unit(rest)?;
        (u.decade, Some(u.dimension))
    };
    // The unit's power of ten joins the written exponent: one correctly rounded parse.
    // Checked: `1e9223372036854775807 km` would overflow the sum.
    let shifted = exponent
        .checked_add(i64::from(decade))
        .ok_or_else(|| UnitError::OutOfRange(t.to_string()))?;
    let value: f64 = format!("{}e{shifted}", &t[..mantissa])
        .parse()
        .map_err(|_| UnitError::NotANumber(t.to_string()))?;
    if !value.is_finite() {
        return Err(UnitError::OutOfRange(t.to_string()));
    }
    Ok(Quantity { value, dimension })
}

/// Reads a quantity as `(SI value, dimension)`; no unit reads as dimensionless.
pub fn parse_quantity(text: &str) -> Result<(f64, Dimension), UnitError> {
    let q = parse(text)?;
    Ok((q.value, q.dimension.unwrap_or(Dimension::NONE)))
}

/// The kind of quantity a spec field holds, which fixes its dimension.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FieldKind {
    /// Lengths and positions (`length`, `centre`, `at`, `span`), m.
    Length,
    /// Bending stiffness `EI`, N m^2.
    BendingStiffness,
    /// Mass per length of a disc or pad, kg/m.
    MassPerLength,
    /// Mass of a rigid body, kg.
    Mass,
    /// Pitch moment of inertia, kg m^2.
    PitchInertia,
    /// Disc thickness, m.
    Thickness,
    /// Pad offset from neutral axis to friction surface, m.
    Offset,
    /// Disc foundation stiffness per length, N/m^2.
    Foundation,
    /// Lining stiffness per length, N/m^2.
    LiningStiffness,
    /// Lining preload per length, N/m.
    Preload,
    /// Friction coefficient, dimensionless.
    Friction,
    /// Point spring stiffness, N/m.
    SpringStiffness,
    /// Rayleigh mass-proportional damping `alpha`, 1/s.
    DampingAlpha,
    /// Rayleigh stiffness-proportional damping `beta`, s.
    DampingBeta,
    /// Modal viscous damping ratio `zeta`, dimensionless.
    DampingRatio,
    /// Structural loss factor `eta`, dimensionless.
    LossFactor,
    /// Spring dashpot, N s/m.
    Dashpot,
    /// Lining dashpot per length, N s/m^2.
    LiningDashpot,
}

impl FieldKind {
    /// The dimension a value of this kind has.
    pub fn dimension(self) -> Dimension {
        use FieldKind::*;
        match self {
            Length | Thickness | Offset => Dimension::LENGTH,
            BendingStiffness => Dimension::new(1, 3, -2),
            MassPerLength => Dimension::new(1, -1, 0),
            Mass => Dimension::MASS,
            PitchInertia => Dimension::new(1, 2, 0),
            Foundation | LiningStiffness => Dimension::PRESSURE,
            Preload | SpringStiffness => Dimension::new(1, 0, -2),
            Friction | DampingRatio | LossFactor => Dimension::NONE,
            DampingAlpha => Dimension::FREQUENCY,
            DampingBeta => Dimension::TIME,
            Dashpot => Dimension::new(1, 0, -1),
            LiningDashpot => Dimension::new(1, -1, -1),
        }
    }

    /// What the field holds, with an article: `a length`, `a spring stiffness`.
    pub fn quantity(self) -> &'static str {
        use FieldKind::*;
        match self {
            Length => "a length",
            BendingStiffness => "a bending stiffness",
            MassPerLength => "a mass per length",
            Mass => "a mass",
            PitchInertia => "a moment of inertia",
            Thickness => "a thickness",
            Offset => "an offset",
            Foundation => "a foundation stiffness per length",
            LiningStiffness => "a lining stiffness per length",
            Preload => "a preload per length",
            Friction => "a friction coefficient",
            SpringStiffness => "a spring stiffness",
            DampingAlpha => "a mass-proportional damping rate",
            DampingBeta => "a stiffness-proportional damping time",
            DampingRatio => "a damping ratio",
            LossFactor => "a loss factor",
            Dashpot => "a dashpot",
            LiningDashpot => "a lining dashpot per length",
        }
    }

    /// `a length (m)`: the quantity and its SI unit, as messages name it.
    pub fn describe(self) -> String {
        format!("{} ({})", self.quantity(), self.dimension())
    }

    /// `Ok` when `got` is this kind's dimension, else `expects a length (m), got N/m`.
    pub fn check(self, got: Dimension) -> Result<(), String> {
        if got == self.dimension() {
            Ok(())
        } else {
            Err(format!("expects {}, got {got}", self.describe()))
        }
    }
}

/// A table of a spec document whose fields [`field_kind`] knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Section {
    /// The top level of a spec.
    Top,
    /// A `[[params]]` entry.
    Param,
    /// A body of kind `disc`.
    Disc,
    /// A body of kind `pad`.
    Pad,
    /// A body of kind `rigid`.
    Rigid,
    /// The `pitch` table of a rigid body.
    Pitch,
    /// A `[[linings]]` entry.
    Lining,
    /// A `[[springs]]` entry.
    Spring,
    /// The top-level `[damping]` table.
    Damping,
}

impl Section {
    /// The section of a body of the given `kind` (`disc`, `pad`, `rigid`).
    pub fn of_body(kind: &str) -> Option<Section> {
        match kind {
            "disc" => Some(Section::Disc),
            "pad" => Some(Section::Pad),
            "rigid" => Some(Section::Rigid),
            _ => None,
        }
    }
}

/// The dimension table: every field of every section, with its kind when it holds a quantity.
pub fn fields(section: Section) -> &'static [(&'static str, Option<FieldKind>)] {
    use FieldKind::*;
    match section {
        Section::Top => &[
            ("name", None),
            ("doc", None),
            ("params", None),
            ("bodies", None),
            ("linings", None),
            ("springs", None),
            ("damping", None),
        ],
        // A parameter's dimension comes from its own unit or from where it is used.
        Section::Param => &[("name", None), ("value", None)],
        Section::Disc => &[
            ("name", None),
            ("kind", None),
            ("length", Some(Length)),
            ("ei", Some(BendingStiffness)),
            ("mass", Some(MassPerLength)),
            ("thickness", Some(Thickness)),
            ("foundation", Some(Foundation)),
            ("functions", None),
            ("damping_ratio", Some(DampingRatio)),
            ("loss_factor", Some(LossFactor)),
        ],
        Section::Pad => &[
            ("name", None),
            ("kind", None),
            ("side", None),
            ("length", Some(Length)),
            ("centre", Some(Length)),
            ("ei", Some(BendingStiffness)),
            ("mass", Some(MassPerLength)),
            ("offset", Some(Offset)),
            ("functions", None),
            ("damping_ratio", Some(DampingRatio)),
            ("loss_factor", Some(LossFactor)),
        ],
        Section::Rigid => &[
            ("name", None),
            ("kind", None),
            ("mass", Some(Mass)),
            ("pitch", None),
            ("centre", Some(Length)),
        ],
        Section::Pitch => &[("length", Some(Length)), ("inertia", Some(PitchInertia))],
        Section::Lining => &[
            ("disc", None),
            ("pad", None),
            ("stiffness", Some(LiningStiffness)),
            ("friction", Some(Friction)),
            ("preload", Some(Preload)),
            ("span", Some(Length)),
            ("form", None),
            ("rotation", None),
            ("lining_deformation", None),
            ("follower_force", None),
            ("damping", Some(LiningDashpot)),
        ],
        Section::Spring => &[
            ("a", None),
            ("b", None),
            ("at", Some(Length)),
            ("at_b", Some(Length)),
            ("stiffness", Some(SpringStiffness)),
            ("damping", Some(Dashpot)),
        ],
        Section::Damping => &[("alpha", Some(DampingAlpha)), ("beta", Some(DampingBeta))],
    }
}

/// The kind of quantity `field` holds in `section`; `None` for non-quantity or unknown fields.
pub fn field_kind(section: Section, field: &str) -> Option<FieldKind> {
    fields(section)
        .iter()
        .find(|(f, _)| *f == field)
        .and_then(|(_, k)| *k)
}

/// A unit problem found while normalising a spec document, with its field path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnitProblem {
    /// Field path, e.g. `bodies.outer.length` or `springs[3].stiffness[2]`.
    pub path: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for UnitProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path, self.message)
    }
}

/// Where a parameter's dimension was fixed: by its own unit or by a first use.
struct ParamDim {
    dimension: Dimension,
    /// `its value at params.k_l is in N/m^2` or `as a lining stiffness per length (N/m^2) at ...`.
    origin: String,
}

/// The dimension of each named parameter, from its own unit or its first use: one record
/// shared by the TOML pass and `brake_model!`.
#[derive(Default)]
pub struct ParamDimensions(std::collections::HashMap<String, ParamDim>);

impl ParamDimensions {
    /// A parameter whose value was written with a unit (at `path`, e.g. `params.k_l`).
    pub fn declare(&mut self, name: &str, dimension: Dimension, path: &str) {
        let origin = format!("its value at {path} is in {dimension}");
        self.0
            .insert(name.to_string(), ParamDim { dimension, origin });
    }

    /// A use of parameter `name` at `path`, where `kind` is expected: an error naming both
    /// dimensions when an earlier use or the parameter's own unit says otherwise.
    pub fn use_at(&mut self, name: &str, kind: FieldKind, path: &str) -> Result<(), String> {
        let d = kind.dimension();
        match self.0.get(name) {
            Some(p) if p.dimension != d => Err(format!(
                "parameter `{name}` is used here as {}, but {}",
                kind.describe(),
                p.origin
            )),
            Some(_) => Ok(()),
            None => {
                let origin = format!("as {} at {path}", kind.describe());
                self.0.insert(
                    name.to_string(),
                    ParamDim {
                        dimension: d,
                        origin,
                    },
                );
                Ok(())
            }
        }
    }

    /// The dimension known for `name`, if any.
    pub fn get(&self, name: &str) -> Option<Dimension> {
        self.0.get(name).map(|p| p.dimension)
    }
}

/// The state of one pass over a spec document.
#[derive(Default)]
struct Normalizer {
    params: ParamDimensions,
    problems: Vec<UnitProblem>,
    /// The reverse pass ([`with_units`]): numbers become strings with their SI unit.
    annotate: bool,
}

impl Normalizer {
    fn problem(&mut self, path: &str, message: String) {
        self.problems.push(UnitProblem {
            path: path.to_string(),
            message,
        });
    }

    /// Converts a unit string to its SI number (checked against `kind`), or records a
    /// parameter use; numbers and other values are left alone.
    fn value(&mut self, path: &str, kind: FieldKind, v: &mut toml::Value) {
        match v {
            toml::Value::Array(items) => {
                for (i, item) in items.iter_mut().enumerate() {
                    self.value(&format!("{path}[{i}]"), kind, item);
                }
            }
            toml::Value::String(s) if is_quantity(s) => match parse_as(s, kind.dimension()) {
                Ok(q) => {
                    if let Some(d) = q.dimension {
                        if let Err(m) = kind.check(d) {
                            self.problem(path, m);
                            return;
                        }
                    }
                    *v = toml::Value::Float(q.value);
                }
                Err(e) => self.problem(path, e.to_string()),
            },
            toml::Value::String(name) => self.use_param(path, kind, name.clone()),
            toml::Value::Float(_) | toml::Value::Integer(_) if self.annotate => {
                if let Some(text) = number(v).and_then(|x| annotated(x, kind.dimension())) {
                    *v = toml::Value::String(text);
                }
            }
            _ => {}
        }
    }

    /// A parameter used where `kind` is expected: its dimension must agree with earlier uses.
    fn use_param(&mut self, path: &str, kind: FieldKind, name: String) {
        if let Err(m) = self.params.use_at(&name, kind, path) {
            self.problem(path, m);
        }
    }

    /// Normalises the quantity fields of one table of `section`.
    fn table(&mut self, path: &str, section: Section, t: &mut toml::Table) {
        for (field, kind) in fields(section) {
            let Some(v) = t.get_mut(*field) else { continue };
            let p = format!("{path}.{field}");
            match (kind, v) {
                (Some(k), v) => self.value(&p, *k, v),
                (None, toml::Value::Table(sub)) if *field == "pitch" => {
                    self.table(&p, Section::Pitch, sub)
                }
                _ => {}
            }
        }
    }

    /// Converts parameter values with units and records their dimensions.
    fn params(&mut self, params: &mut [toml::Value]) {
        for (i, p) in params.iter_mut().enumerate() {
            let Some(t) = p.as_table_mut() else { continue };
            let name = t.get("name").and_then(|n| n.as_str()).map(str::to_string);
            let path = name
                .as_ref()
                .map_or_else(|| format!("params[{i}]"), |n| format!("params.{n}"));
            let Some(toml::Value::String(s)) = t.get("value") else {
                continue;
            };
            if !is_quantity(s) {
                continue;
            }
            match parse(s) {
                Ok(q) => {
                    if let (Some(d), Some(n)) = (q.dimension, &name) {
                        self.params.declare(n, d, &path);
                    }
                    t.insert("value".into(), toml::Value::Float(q.value));
                }
                Err(e) => self.problem(&path, e.to_string()),
            }
        }
    }
}

impl Normalizer {
    /// Walks every quantity field outside `[[params]]`: bodies, linings, springs, damping.
    fn uses(&mut self, doc: &mut toml::Table) {
        let n = self;
        if let Some(toml::Value::Array(bodies)) = doc.get_mut("bodies") {
            for (i, b) in bodies.iter_mut().enumerate() {
                let Some(t) = b.as_table_mut() else { continue };
                let path = match t.get("name").and_then(|n| n.as_str()) {
                    Some(name) => format!("bodies.{name}"),
                    None => format!("bodies[{i}]"),
                };
                // An unknown or missing kind is reported when the spec is read.
                let kind = t.get("kind").and_then(|k| k.as_str()).unwrap_or("");
                if let Some(section) = Section::of_body(kind) {
                    n.table(&path, section, t);
                }
            }
        }
        for (key, section) in [("linings", Section::Lining), ("springs", Section::Spring)] {
            if let Some(toml::Value::Array(items)) = doc.get_mut(key) {
                for (i, item) in items.iter_mut().enumerate() {
                    if let Some(t) = item.as_table_mut() {
                        n.table(&format!("{key}[{i}]"), section, t);
                    }
                }
            }
        }
        if let Some(toml::Value::Table(t)) = doc.get_mut("damping") {
            n.table("damping", Section::Damping, t);
        }
    }
}

/// A number as an SI quantity string (`"0.25 m"`, `"4.09e9 N/m"`); `None` when dimensionless.
fn annotated(x: f64, d: Dimension) -> Option<String> {
    if d == Dimension::NONE {
        return None;
    }
    // Both forms are shortest round-trip, so the string reads back to the same f64.
    let a = x.abs();
    let num = if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    };
    Some(format!("{num} {d}"))
}

/// A number bare in TOML, as `f64`.
fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// The reverse of [`normalize_units`]: every number of a quantity field becomes a string with
/// its SI unit (`length = "0.25 m"`), parameters by the dimension of their first use;
/// dimensionless values stay bare. For `squeal spec --units`; reads back to the same spec.
pub fn with_units(value: &mut toml::Value) -> Result<(), Vec<UnitProblem>> {
    let Some(doc) = value.as_table_mut() else {
        return Err(vec![UnitProblem {
            path: String::new(),
            message: "a spec is a table of fields".into(),
        }]);
    };
    let mut n = Normalizer {
        annotate: true,
        ..Normalizer::default()
    };
    n.uses(doc);
    if let Some(toml::Value::Array(params)) = doc.get_mut("params") {
        for p in params.iter_mut().filter_map(toml::Value::as_table_mut) {
            let name = p.get("name").and_then(|n| n.as_str()).unwrap_or("");
            let dim = n.params.get(name);
            let text = p
                .get("value")
                .and_then(number)
                .zip(dim)
                .and_then(|(x, d)| annotated(x, d));
            if let Some(text) = text {
                p.insert("value".into(), toml::Value::String(text));
            }
        }
    }
    if n.problems.is_empty() {
        Ok(())
    } else {
        Err(n.problems)
    }
}

/// Converts every unit string of a spec document to its SI number, once, at load time.
///
/// Walks the known quantity fields (the table of [`fields`]); a string that starts with a
/// number is a quantity (`length = "250 mm"`), checked against the field's dimension; any other
/// string is a parameter name and is left alone, its dimension taken from its own unit or its
/// first use. Bare numbers are SI and unchecked. Every problem is reported, each with its path.
pub fn normalize_units(value: &mut toml::Value) -> Result<(), Vec<UnitProblem>> {
    let Some(doc) = value.as_table_mut() else {
        return Err(vec![UnitProblem {
            path: String::new(),
            message: "a spec is a table of fields".into(),
        }]);
    };
    let mut n = Normalizer::default();
    if let Some(toml::Value::Array(params)) = doc.get_mut("params") {
        n.params(params);
    }
    n.uses(doc);
    if n.problems.is_empty() {
        Ok(())
    } else {
        Err(n.problems)
    }
}

#[cfg(test)]
mod tests;
