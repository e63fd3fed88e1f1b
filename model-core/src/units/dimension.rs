//! The unit algebra: a [`Dimension`] over (kg, m, s), a [`Unit`] (dimension and power of ten),
//! a [`Quantity`] as read, and the [`UnitError`] every reader returns.

use crate::brake::reader::echo;
use std::fmt;
use thiserror::Error;

/// Longest quantity or unit text accepted (bounds the parser's work on bad input).
pub const MAX_TEXT: usize = 200;
/// Deepest parenthesis nesting accepted in a unit expression.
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
    pub(super) const ONE: Unit = Unit {
        dimension: Dimension::NONE,
        decade: 0,
    };

    pub(super) fn mul(self, o: Unit) -> Option<Unit> {
        Unit {
            dimension: self.dimension.checked_mul(o.dimension)?,
            decade: self.decade.checked_add(o.decade)?,
        }
        .bounded()
    }

    pub(super) fn pow(self, p: i32) -> Option<Unit> {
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
