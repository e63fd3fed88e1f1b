//! The quantity and unit parser: a bounded tokenizer and recursive-descent parser over the
//! unit grammar in the module doc, and the bit-exact decimal shift to SI.

use super::dimension::{Dimension, Quantity, Unit, UnitError, MAX_TEXT};
use super::symbols::{hint, lookup, unknown};

const MAX_NESTING: usize = 8;
/// Largest power accepted after `^`.
const MAX_POWER: i32 = 12;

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
