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

mod dimension;
mod fields;
mod normalize;
mod parse;
mod symbols;

pub use dimension::{Dimension, Quantity, Unit, UnitError, MAX_TEXT};
pub use fields::{field_kind, fields, FieldKind, Section};
pub use normalize::{normalize_units, unsigned_zeros, with_units, ParamDimensions, UnitProblem};
pub use parse::{is_quantity, parse, parse_as, parse_quantity, parse_unit};

#[cfg(test)]
mod spec_tests;
#[cfg(test)]
mod tests;
