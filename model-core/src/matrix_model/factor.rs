//! A part's factor: a constant times a product of integer powers of named coefficients, as FE
//! exports depend on their parameters (`omega^2 KGeo`, `-1 DR`, `D4 / (2 pi 1600)`), and the
//! small expression a manifest writes it in.
//!
//! The grammar: an optional sign, then items joined by `*` or `/`; an item is a number, `pi`
//! or a coefficient name, optionally raised to a whole power (`^2`, `^-1`). `/` inverts the
//! item after it only, so `1 / 2 / pi / 1600` is `1 / (2 pi 1600)`; there are no parentheses
//! and no sums (a sum of factors is two parts, as `(omega^-1 - 1) DR` is `omega^-1 DR` and
//! `-1 DR`).

use std::fmt;

/// Largest exponent magnitude a factor takes (`omega^2` is the common case; a larger power is
/// almost surely a typo, and `powi` of a large power overflows quickly).
pub const MAX_EXPONENT: i32 = 16;

/// Longest factor text read, in characters.
pub const MAX_FACTOR_CHARS: usize = 200;

/// `constant * prod_k p_k^e_k`: `powers` holds `(coefficient index, e_k)`, sorted by index,
/// each index once, no zero exponent.
#[derive(Clone, Debug, PartialEq)]
pub struct Factor {
    /// The constant (numbers and `pi` of the expression, signs included).
    pub constant: f64,
    /// `(coefficient index, exponent)`, sorted by index.
    pub powers: Vec<(usize, i32)>,
}

impl Factor {
    /// The factor `1` (a part that depends on no coefficient).
    pub fn one() -> Factor {
        Factor {
            constant: 1.0,
            powers: Vec::new(),
        }
    }

    /// The factor `p` of coefficient `index`.
    pub fn coefficient(index: usize) -> Factor {
        Factor {
            constant: 1.0,
            powers: vec![(index, 1)],
        }
    }

    /// Whether the factor depends on no coefficient.
    pub fn is_constant(&self) -> bool {
        self.powers.is_empty()
    }

    /// Whether the factor uses coefficient `index`.
    pub fn uses(&self, index: usize) -> bool {
        self.powers.iter().any(|&(k, _)| k == index)
    }

    /// The product of the powers at coefficient `values` (without the constant).
    pub fn monomial(&self, values: &[f64]) -> f64 {
        self.powers
            .iter()
            .map(|&(k, e)| values.get(k).copied().unwrap_or(f64::NAN).powi(e))
            .product()
    }

    /// The factor's value at coefficient `values`: the constant times the product of the
    /// powers, in that order.
    pub fn value(&self, values: &[f64]) -> f64 {
        self.constant * self.monomial(values)
    }

    /// The exact derivative of the factor with respect to coefficient `index`.
    pub fn derivative(&self, values: &[f64], index: usize) -> f64 {
        let Some(&(_, e)) = self.powers.iter().find(|&&(k, _)| k == index) else {
            return 0.0;
        };
        let others: f64 = self
            .powers
            .iter()
            .filter(|&&(k, _)| k != index)
            .map(|&(k, e)| values.get(k).copied().unwrap_or(f64::NAN).powi(e))
            .product();
        let v = values.get(index).copied().unwrap_or(f64::NAN);
        self.constant * f64::from(e) * v.powi(e - 1) * others
    }

    /// The factor written back as an expression, with coefficient names from `names`.
    pub fn render(&self, names: &[&str]) -> String {
        let mut s = format!("{}", self.constant);
        for &(k, e) in &self.powers {
            let name = names.get(k).copied().unwrap_or("?");
            if e == 1 {
                s.push_str(&format!(" * {name}"));
            } else {
                s.push_str(&format!(" * {name}^{e}"));
            }
        }
        s
    }
}

/// Why a factor text cannot be read, naming the token (the caller adds file and part).
#[derive(Clone, Debug, PartialEq)]
pub struct FactorError(pub String);

impl fmt::Display for FactorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

/// One token of a factor text.
#[derive(Clone, Debug, PartialEq)]
enum Token {
    Number(f64),
    Name(String),
    Times,
    Divide,
    Power,
    Minus,
    Plus,
}

/// At most 40 characters of `s`, for messages.
fn clip(s: &str) -> String {
    match s.char_indices().nth(40) {
        Some((i, _)) => format!("{}...", &s[..i]),
        None => s.to_string(),
    }
}

/// The tokens of `text`, or the error naming the first character that is none.
fn tokens(text: &str) -> Result<Vec<Token>, FactorError> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let start = i;
        i += 1;
        match c {
            c if c.is_whitespace() => {}
            '*' => out.push(Token::Times),
            '/' => out.push(Token::Divide),
            '^' => out.push(Token::Power),
            '-' => out.push(Token::Minus),
            '+' => out.push(Token::Plus),
            '(' | ')' => {
                return Err(FactorError(
                    "parentheses are not read: write `a / b / c` for a / (b c), and a sum as \
                     two parts"
                        .into(),
                ))
            }
            c if c.is_ascii_digit() || c == '.' => {
                // Digits, a point and an exponent with its sign: `1.5e-3`.
                while i < chars.len()
                    && (chars[i].is_ascii_alphanumeric()
                        || chars[i] == '.'
                        || (matches!(chars[i], '+' | '-') && matches!(chars[i - 1], 'e' | 'E')))
                {
                    i += 1;
                }
                let word: String = chars[start..i].iter().collect();
                let x: f64 = word
                    .parse()
                    .map_err(|_| FactorError(format!("`{}` is not a number", clip(&word))))?;
                if !x.is_finite() {
                    return Err(FactorError(format!("`{}` is not finite", clip(&word))));
                }
                out.push(Token::Number(x));
            }
            c if c.is_alphabetic() || c == '_' => {
                while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                    i += 1;
                }
                out.push(Token::Name(chars[start..i].iter().collect()));
            }
            c => return Err(FactorError(format!("`{c}` is not part of a factor"))),
        }
    }
    Ok(out)
}

/// A whole-number exponent after `^`: an optional sign and a number without a fraction.
fn exponent(tokens: &[Token], at: &mut usize) -> Result<i32, FactorError> {
    let mut sign = 1;
    match tokens.get(*at) {
        Some(Token::Minus) => {
            sign = -1;
            *at += 1;
        }
        Some(Token::Plus) => *at += 1,
        _ => {}
    }
    match tokens.get(*at) {
        Some(&Token::Number(x)) if x.fract() == 0.0 && x <= f64::from(MAX_EXPONENT) => {
            *at += 1;
            Ok(sign * x as i32)
        }
        Some(Token::Number(x)) => Err(FactorError(format!(
            "exponent `{x}` is not a whole number from -{MAX_EXPONENT} to {MAX_EXPONENT}"
        ))),
        _ => Err(FactorError("`^` must be followed by a whole number".into())),
    }
}

/// Reads `text` as a factor (module docs); `index` gives a coefficient name's index, or the message for an
/// unknown name (with a did-you-mean).
pub fn parse(
    text: &str,
    index: &dyn Fn(&str) -> Result<usize, String>,
) -> Result<Factor, FactorError> {
    if text.chars().count() > MAX_FACTOR_CHARS {
        return Err(FactorError(format!(
            "longer than {MAX_FACTOR_CHARS} characters"
        )));
    }
    let tokens = tokens(text)?;
    let mut at = 0;
    let mut constant = 1.0;
    match tokens.first() {
        Some(Token::Minus) => {
            constant = -1.0;
            at = 1;
        }
        Some(Token::Plus) => at = 1,
        None => return Err(FactorError("the factor is empty".into())),
        _ => {}
    }
    let mut powers: Vec<(usize, i32)> = Vec::new();
    let mut invert = false;
    loop {
        let item = match tokens.get(at) {
            Some(Token::Number(x)) => Item::Constant(*x),
            Some(Token::Name(n)) if n == "pi" => Item::Constant(std::f64::consts::PI),
            Some(Token::Name(n)) => Item::Coefficient(index(n).map_err(FactorError)?),
            Some(t) => {
                return Err(FactorError(format!(
                    "{} where a number or a name belongs",
                    shown(t)
                )))
            }
            None => {
                return Err(FactorError(
                    "the factor ends where a number or a name belongs".into(),
                ))
            }
        };
        at += 1;
        let mut e = 1;
        if tokens.get(at) == Some(&Token::Power) {
            at += 1;
            e = exponent(&tokens, &mut at)?;
        }
        if invert {
            e = -e;
        }
        match item {
            Item::Constant(x) => constant *= x.powi(e),
            Item::Coefficient(k) => match powers.iter_mut().find(|(j, _)| *j == k) {
                Some((_, total)) => *total += e,
                None => powers.push((k, e)),
            },
        }
        match tokens.get(at) {
            None => break,
            Some(Token::Times) => invert = false,
            Some(Token::Divide) => invert = true,
            Some(t) => {
                return Err(FactorError(format!(
                    "{} where `*`, `/` or the end belongs",
                    shown(t)
                )))
            }
        }
        at += 1;
    }
    finished(constant, powers)
}

/// The factor read: its constant finite, cancelled powers dropped, each power within
/// [`MAX_EXPONENT`], sorted by coefficient.
fn finished(constant: f64, mut powers: Vec<(usize, i32)>) -> Result<Factor, FactorError> {
    if !constant.is_finite() {
        return Err(FactorError(format!(
            "the constant is {constant}, not finite"
        )));
    }
    powers.retain(|&(_, e)| e != 0);
    if let Some(&(_, e)) = powers.iter().find(|(_, e)| e.abs() > MAX_EXPONENT) {
        return Err(FactorError(format!(
            "the power {e} is outside -{MAX_EXPONENT} to {MAX_EXPONENT}"
        )));
    }
    powers.sort_unstable();
    Ok(Factor { constant, powers })
}

/// One item of a product: a number (or `pi`) or a coefficient's index.
enum Item {
    Constant(f64),
    Coefficient(usize),
}

/// A token as a message shows it.
fn shown(t: &Token) -> String {
    match t {
        Token::Number(x) => format!("`{x}`"),
        Token::Name(n) => format!("`{}`", clip(n)),
        Token::Times => "`*`".into(),
        Token::Divide => "`/`".into(),
        Token::Power => "`^`".into(),
        Token::Minus => "`-`".into(),
        Token::Plus => "`+`".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(n: &str) -> Result<usize, String> {
        match n {
            "omega" => Ok(0),
            "friction" => Ok(1),
            _ => Err(format!("unknown coefficient `{n}`")),
        }
    }

    #[test]
    fn the_devx6_factors_read_as_written() {
        let f = parse("omega^2", &names).unwrap();
        assert_eq!(
            f,
            Factor {
                constant: 1.0,
                powers: vec![(0, 2)]
            }
        );
        let f = parse("-friction", &names).unwrap();
        assert_eq!(
            f,
            Factor {
                constant: -1.0,
                powers: vec![(1, 1)]
            }
        );
        let f = parse("friction * omega^-1", &names).unwrap();
        assert_eq!(f.powers, vec![(0, -1), (1, 1)]);
        let f = parse("1 / 2 / pi / 1600", &names).unwrap();
        let expected = 1.0 / (2.0 * std::f64::consts::PI * 1600.0);
        // Three divisions, each rounded: a few ulps of the one-division value.
        let tol = 4.0 * f64::EPSILON * expected;
        assert!((f.constant - expected).abs() <= tol, "{}", f.constant);
        assert!(f.is_constant());
        // A power that cancels leaves no coefficient.
        assert!(parse("omega / omega * 3", &names).unwrap().is_constant());
        assert_eq!(parse("2.5e-1", &names).unwrap().constant, 0.25);
    }

    #[test]
    fn value_and_derivative_are_exact_for_whole_powers() {
        let f = parse("-3 * omega^-2 * friction", &names).unwrap();
        let v = [2.0, 5.0];
        assert_eq!(f.value(&v), -3.0 * 0.25 * 5.0);
        // d/domega (-3 w^-2 f) = 6 w^-3 f; d/dfriction = -3 w^-2.
        assert_eq!(f.derivative(&v, 0), 6.0 / 8.0 * 5.0);
        assert_eq!(f.derivative(&v, 1), -0.75);
        assert_eq!(Factor::one().derivative(&v, 0), 0.0);
    }

    #[test]
    fn errors_name_the_token() {
        let e = |t: &str| parse(t, &names).unwrap_err().0;
        assert_eq!(e("omgea^2"), "unknown coefficient `omgea`");
        assert!(e("omega^2.5").contains("`2.5`"), "{}", e("omega^2.5"));
        assert!(e("omega ^").contains("`^`"));
        assert!(
            e("omega * * 2").contains("`*` where a number"),
            "{}",
            e("omega * * 2")
        );
        assert!(e("omega 2").contains("`2` where `*`"), "{}", e("omega 2"));
        assert!(e("(omega)").contains("parentheses"));
        assert!(e("omega % 2").contains("`%`"));
        assert!(e("").contains("empty"));
        assert!(e("1e999").contains("not finite"));
        assert!(e("omega^99").contains("99"));
        assert!(e("1e300 * 1e300").contains("not finite"));
    }
}
