//! The unit after a number literal in `brake_model!` (`250 mm`, `1.215e10 N/m^2`): the tokens
//! that form it, read into text and converted to SI with model-core's one unit parser. The parse
//! stage ([`crate::ast`]) calls it while it reads a value; checking dimensions against fields is
//! [`crate::units`]'s job, on the finished AST.
//!
//! The unit is the literal's suffix (`250mm`) and the tokens after it: identifiers, `*`, `/`,
//! `^` with an optionally signed integer, `1` before `/`, and parentheses. It ends at `,`, `]`,
//! `}`, `;`, `--` and at the spring statement's words `at`, `stiffness` and `damping`.

use model_core::__private::units::{self, Dimension};
use proc_macro2::TokenStream;
use quote::ToTokens;
use syn::ext::IdentExt;
use syn::parse::ParseStream;
use syn::{parenthesized, Ident, Lit, LitInt, Token};

/// Identifiers that end a unit: the words that follow a value in a spring statement.
const STOP: [&str; 3] = ["at", "stiffness", "damping"];

/// Rust's numeric literal suffixes other than `f64`.
const RUST_SUFFIXES: [&str; 13] = [
    "f32", "i8", "i16", "i32", "i64", "i128", "isize", "u8", "u16", "u32", "u64", "u128", "usize",
];

/// Deepest parentheses read in a unit.
const MAX_NESTING: usize = 8;

/// Reads the unit tokens after a number literal, if there are any, and converts the number to
/// SI: `Some(Ok((value, dimension)))`, or `Some(Err(why))` for a unit that does not read (the
/// error goes on the quantity with its field path in [`check`]). The unit tokens are appended
/// to `tokens` (the quantity's span).
pub fn unit_after(
    input: ParseStream,
    lit: &Lit,
    tokens: &mut TokenStream,
) -> syn::Result<Option<Result<(f64, Dimension), String>>> {
    let (digits, suffix) = match lit {
        Lit::Float(f) => (f.base10_digits().to_string(), f.suffix().to_string()),
        Lit::Int(i) => (i.base10_digits().to_string(), i.suffix().to_string()),
        _ => return Ok(None),
    };
    // A Rust type suffix is not a unit: the parser says to drop it (`f64` is allowed).
    if RUST_SUFFIXES.contains(&suffix.as_str()) {
        return Ok(None);
    }
    let mut text = if suffix == "f64" {
        String::new()
    } else {
        suffix
    };
    unit_tokens(input, &mut text, tokens, 0)?;
    if text.is_empty() {
        return Ok(None);
    }
    Ok(Some(
        units::parse(&format!("{digits} {text}"))
            .map(|q| (q.value, q.dimension.unwrap_or(Dimension::NONE)))
            .map_err(|e| e.to_string()),
    ))
}

/// Appends the unit tokens at the front of `input` to `text` (as the unit parser reads them)
/// and to `tokens`.
fn unit_tokens(
    input: ParseStream,
    text: &mut String,
    tokens: &mut TokenStream,
    depth: usize,
) -> syn::Result<()> {
    // Whether the text ends in a unit factor, so that a next symbol is a product (`N m`).
    let mut after_atom = !text.is_empty();
    loop {
        if input.peek(Ident::peek_any) {
            let id = input.fork().call(Ident::parse_any)?;
            if STOP.contains(&id.to_string().as_str()) {
                return Ok(());
            }
            input.call(Ident::parse_any)?.to_tokens(tokens);
            if after_atom {
                text.push(' ');
            }
            text.push_str(&id.to_string());
            after_atom = true;
        } else if input.peek(Token![*]) {
            input.parse::<Token![*]>()?.to_tokens(tokens);
            text.push('*');
            after_atom = false;
        } else if input.peek(Token![/]) {
            input.parse::<Token![/]>()?.to_tokens(tokens);
            text.push('/');
            after_atom = false;
        } else if input.peek(Token![^]) {
            input.parse::<Token![^]>()?.to_tokens(tokens);
            text.push('^');
            if input.peek(Token![-]) {
                input.parse::<Token![-]>()?.to_tokens(tokens);
                text.push('-');
            } else if input.peek(Token![+]) {
                input.parse::<Token![+]>()?.to_tokens(tokens);
            }
            // The parser says what is wrong when no integer follows (`m^x`).
            if input.peek(LitInt) {
                let p: LitInt = input.parse()?;
                text.push_str(p.base10_digits());
                p.to_tokens(tokens);
            }
            after_atom = true;
        } else if input.peek(LitInt) && input.peek2(Token![/]) {
            // `1/s`.
            let one: LitInt = input.parse()?;
            if after_atom {
                text.push(' ');
            }
            text.push_str(one.base10_digits());
            one.to_tokens(tokens);
            after_atom = true;
        } else if input.peek(syn::token::Paren) && !text.is_empty() {
            if depth >= MAX_NESTING {
                return Err(input.error("parentheses nested too deep in a unit"));
            }
            let content;
            let paren = parenthesized!(content in input);
            let mut inner = String::new();
            let mut inner_tokens = TokenStream::new();
            unit_tokens(&content, &mut inner, &mut inner_tokens, depth + 1)?;
            if !content.is_empty() {
                return Err(content.error("unexpected token in a unit"));
            }
            paren.surround(tokens, |t| t.extend(inner_tokens));
            if after_atom {
                text.push(' ');
            }
            text.push('(');
            text.push_str(&inner);
            text.push(')');
            after_atom = true;
        } else {
            return Ok(());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use syn::parse::Parser;

    /// Reads `number unit...` and returns the SI value, the dimension, the tokens taken and
    /// what is left.
    type Read = (Option<Result<(f64, Dimension), String>>, String, String);

    fn read(src: &str) -> syn::Result<Read> {
        let parser = |input: ParseStream| {
            let lit: Lit = input.parse()?;
            let mut tokens = lit.to_token_stream();
            let q = unit_after(input, &lit, &mut tokens)?;
            let rest: TokenStream = input.parse()?;
            Ok((q, tokens.to_string(), rest.to_string()))
        };
        parser.parse_str(src)
    }

    fn si(src: &str) -> (f64, Dimension) {
        read(src).unwrap().0.unwrap().unwrap()
    }

    #[test]
    fn quantities_as_tokens_read_as_the_strings_do() {
        for text in [
            "250 mm",
            "1.179e3 N m^2",
            "4.09e9 N/m",
            "1.215e10 N/m^2",
            "7.873 kg/m",
            "100 kN/m",
            "2e3 N s/m",
            "3 N*m",
            "1 s^-1",
            "5 1/s",
            "2 N/(m s)",
            "12 kg m^2",
        ] {
            assert_eq!(si(text), units::parse_quantity(text).unwrap(), "{text}");
        }
        assert_eq!(si("250mm"), (0.25, Dimension::LENGTH));
        assert_eq!(si("100kN/m").0, 1e5);
        assert_eq!(si("32.5 mm").0.to_bits(), 0.0325f64.to_bits());
    }

    #[test]
    fn the_unit_ends_where_the_grammar_goes_on() {
        let (q, taken, rest) = read("0.125 m stiffness 4e8 N/m;").unwrap();
        assert_eq!(q, Some(Ok((0.125, Dimension::LENGTH))));
        assert_eq!(
            (taken.as_str(), rest.as_str()),
            ("0.125 m", "stiffness 4e8 N / m ;")
        );
        let (_, _, rest) = read("0.1 m -- b at 0.2 m").unwrap();
        assert_eq!(rest, "-- b at 0.2 m");
        let (_, _, rest) = read("250 mm, ei: 1.0").unwrap();
        assert_eq!(rest, ", ei : 1.0");
        let (q, _, rest) = read("0.35, n0 = 1").unwrap();
        assert_eq!((q, rest.as_str()), (None, ", n0 = 1"));
        assert_eq!(read("1.0f64").unwrap().0, None);
        // Type suffixes are left for the parser's own message.
        let (q, taken, _) = read("1.0f32 m").unwrap();
        assert_eq!((q, taken.as_str()), (None, "1.0f32"));
    }

    #[test]
    fn bad_units_are_errors_on_the_quantity() {
        let e = |src: &str| read(src).unwrap().0.unwrap().unwrap_err();
        assert_eq!(e("3 Nm"), "unknown unit `Nm` (did you mean `N m`?)");
        assert!(e("3 ^2").contains("a power needs a unit"));
        assert!(e("3 mmm").contains("did you mean `mm`"));
        assert!(e("1 N/m s").contains("ambiguous"));
        assert!(e("1 m^x").contains("integer power"));
        assert!(e("2 min").contains("minutes"));
    }
}
