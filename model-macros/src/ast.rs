//! Stage 1, parse: the declaration's tokens into a spanned syntax tree.
//!
//! The parser knows the shape of each statement but not which fields a body has: fields are
//! `name: value` pairs with a generic [`Val`], interpreted (and checked for unknown or missing
//! names) by [`crate::lower`]. Every node keeps the tokens it came from, so any later stage can
//! put an error on them.

use proc_macro2::{Span, TokenStream};
use quote::ToTokens;
use syn::ext::IdentExt;
use syn::parse::{Parse, ParseStream};
use syn::{braced, bracketed, Attribute, Ident, Lit, Token, Visibility};

/// The whole declaration.
pub struct ModelDecl {
    /// Outer attributes of the struct (doc comments included).
    pub attrs: Vec<Attribute>,
    /// Visibility of the generated struct.
    pub vis: Visibility,
    /// Name of the generated struct.
    pub name: Ident,
    /// `: from "file.toml"`: the base file the statements change (crate::variant).
    pub base: Option<syn::LitStr>,
    /// The statements, in order.
    pub items: Vec<Item>,
}

/// One statement.
pub enum Item {
    /// `params { name = number, ... }`.
    Params(Vec<ParamDecl>),
    /// `disc|pad|rigid NAME { field: value, ... }`.
    Body(BodyDecl),
    /// `lining DISC ~ PAD { field: value, ... }`.
    Lining(LiningDecl),
    /// `spring A [at X] -- B [at Y] stiffness K [damping C];` (boxed: the largest statement).
    Spring(Box<SpringDecl>),
    /// `damping { alpha: A, beta: B }`: global Rayleigh damping.
    Damping(DampingDecl),
}

/// `damping { alpha: ..., beta: ... }`.
pub struct DampingDecl {
    /// The `damping` keyword.
    pub keyword: Ident,
    /// Fields.
    pub fields: Vec<Field>,
}

/// `name = number` in `params`.
pub struct ParamDecl {
    /// Parameter name.
    pub name: Ident,
    /// Default value.
    pub value: Num,
}

/// A number with the tokens it was written as (sign included).
#[derive(Clone)]
pub struct Num {
    /// Value.
    pub value: f64,
    /// Whether it was written as an integer literal (no sign, no point).
    pub integer: bool,
    /// The tokens, for error spans.
    pub tokens: TokenStream,
    /// The dimension of its unit, when one was written (`250 mm`; the value is SI), or why the
    /// unit does not read (reported with the field path by `crate::units::check`).
    pub unit: Option<Result<model_core::__private::units::Dimension, String>>,
}

/// A field value.
#[derive(Clone)]
pub enum Val {
    /// A number.
    Num(Num),
    /// A name: a parameter, or a keyword value like `paper`.
    Ident(Ident),
    /// `+z` or `-z`.
    Side(bool, TokenStream),
    /// `true` or `false`.
    Bool(bool, TokenStream),
    /// `[a, b, ...]`.
    List(Vec<Val>, TokenStream),
}

impl Val {
    /// The tokens of the value, for error spans.
    pub fn tokens(&self) -> TokenStream {
        match self {
            Val::Num(n) => n.tokens.clone(),
            Val::Ident(i) => i.to_token_stream(),
            Val::Side(_, t) | Val::Bool(_, t) | Val::List(_, t) => t.clone(),
        }
    }
}

/// `name: value`.
pub struct Field {
    /// Field name.
    pub name: Ident,
    /// Value.
    pub value: Val,
}

/// `disc|pad|rigid NAME { ... }`.
pub struct BodyDecl {
    /// `disc`, `pad` or `rigid`.
    pub kind: Ident,
    /// Body name.
    pub name: Ident,
    /// Fields.
    pub fields: Vec<Field>,
}

/// `lining DISC ~ PAD { ... }`.
pub struct LiningDecl {
    /// The `lining` keyword.
    pub keyword: Ident,
    /// Disc name.
    pub disc: Ident,
    /// Pad name or `ground`.
    pub pad: Ident,
    /// Fields.
    pub fields: Vec<Field>,
}

/// `spring A [at X] -- B [at Y] stiffness K;`.
pub struct SpringDecl {
    /// The `spring`/`springs` keyword.
    pub keyword: Ident,
    /// First body.
    pub a: Ident,
    /// Positions on `a`, when given on that side.
    pub at_a: Option<Val>,
    /// Second body or `ground`.
    pub b: Ident,
    /// Positions after the second body.
    pub at_b: Option<Val>,
    /// Stiffness: a value or a list.
    pub stiffness: Val,
    /// Dashpot beside each spring: a value or a list, when given.
    pub damping: Option<Val>,
}

impl Parse for ModelDecl {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = input.call(Attribute::parse_outer)?;
        let vis: Visibility = input.parse()?;
        input.parse::<Token![struct]>()?;
        let name: Ident = input.parse()?;
        let base = if input.peek(Token![:]) {
            input.parse::<Token![:]>()?;
            let from = input.call(Ident::parse_any)?;
            if from != "from" {
                return Err(syn::Error::new(
                    from.span(),
                    "expected `from \"base.toml\"`",
                ));
            }
            Some(input.parse::<syn::LitStr>()?)
        } else {
            None
        };
        input.parse::<Token![;]>()?;
        let mut items = Vec::new();
        while !input.is_empty() {
            items.push(input.parse()?);
        }
        Ok(ModelDecl {
            attrs,
            vis,
            name,
            base,
            items,
        })
    }
}

/// The statement keywords, for did-you-mean.
const STATEMENTS: [&str; 8] = [
    "params", "disc", "pad", "rigid", "lining", "spring", "springs", "damping",
];

impl Parse for Item {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let kw = input.call(Ident::parse_any)?;
        let item = match kw.to_string().as_str() {
            "params" => Item::Params(parse_params(input)?),
            "disc" | "pad" | "rigid" => {
                let name: Ident = input.parse()?;
                let fields = parse_fields(input)?;
                Item::Body(BodyDecl {
                    kind: kw,
                    name,
                    fields,
                })
            }
            "lining" => {
                let disc: Ident = input.parse()?;
                input.parse::<Token![~]>()?;
                let pad: Ident = input.parse()?;
                let fields = parse_fields(input)?;
                Item::Lining(LiningDecl {
                    keyword: kw,
                    disc,
                    pad,
                    fields,
                })
            }
            // A spring ends with its own `;`.
            "spring" | "springs" => return Ok(Item::Spring(Box::new(parse_spring(kw, input)?))),
            "damping" => {
                let fields = parse_fields(input)?;
                Item::Damping(DampingDecl {
                    keyword: kw,
                    fields,
                })
            }
            other => {
                return Err(syn::Error::new(
                    kw.span(),
                    format!(
                        "expected a statement (`params`, `disc`, `pad`, `rigid`, `lining`, `spring` or `damping`), got `{other}`{}",
                        model_core::__private::did_you_mean(other, &STATEMENTS)
                    ),
                ))
            }
        };
        if input.peek(Token![;]) {
            input.parse::<Token![;]>()?;
        }
        Ok(item)
    }
}

/// `{ name = number, ... }` after `params`.
fn parse_params(input: ParseStream) -> syn::Result<Vec<ParamDecl>> {
    let content;
    braced!(content in input);
    let mut params = Vec::new();
    while !content.is_empty() {
        let name: Ident = content.parse()?;
        content.parse::<Token![=]>()?;
        let value = parse_num(&content)?;
        params.push(ParamDecl { name, value });
        if content.is_empty() {
            break;
        }
        content.parse::<Token![,]>()?;
    }
    Ok(params)
}

/// `A [at X] -- B [at Y] stiffness K [damping C];` after the `spring` keyword `kw`.
fn parse_spring(kw: Ident, input: ParseStream) -> syn::Result<SpringDecl> {
    let a: Ident = input.parse()?;
    let at_a = parse_at(input)?;
    if !(input.peek(Token![-]) && input.peek2(Token![-])) {
        return Err(input.error("expected `--` between the two bodies of a spring"));
    }
    input.parse::<Token![-]>()?;
    input.parse::<Token![-]>()?;
    let b: Ident = input.parse()?;
    let at_b = parse_at(input)?;
    if at_a.is_none() && at_b.is_none() {
        return Err(input.error("expected `at x` or `at [x1, x2, ...]`: the spring positions, m"));
    }
    let kw2 = input.call(Ident::parse_any)?;
    if kw2 != "stiffness" {
        return Err(syn::Error::new(
            kw2.span(),
            format!("expected `stiffness`, got `{kw2}`"),
        ));
    }
    let stiffness = parse_val(input)?;
    let damping = if input.peek(Ident) {
        let kw3 = input.call(Ident::parse_any)?;
        if kw3 != "damping" {
            return Err(syn::Error::new(
                kw3.span(),
                format!("expected `damping` or `;`, got `{kw3}`"),
            ));
        }
        Some(parse_val(input)?)
    } else {
        None
    };
    input.parse::<Token![;]>()?;
    Ok(SpringDecl {
        keyword: kw,
        a,
        at_a,
        b,
        at_b,
        stiffness,
        damping,
    })
}

/// `at VALUE`, if present.
fn parse_at(input: ParseStream) -> syn::Result<Option<Val>> {
    if input.peek(Ident) && input.fork().call(Ident::parse_any)? == "at" {
        input.call(Ident::parse_any)?;
        Ok(Some(parse_val(input)?))
    } else {
        Ok(None)
    }
}

/// `{ name: value, ... }`.
fn parse_fields(input: ParseStream) -> syn::Result<Vec<Field>> {
    let content;
    braced!(content in input);
    let mut fields = Vec::new();
    while !content.is_empty() {
        let name = content.call(Ident::parse_any)?;
        content.parse::<Token![:]>()?;
        let value = parse_val(&content)?;
        fields.push(Field { name, value });
        if content.is_empty() {
            break;
        }
        content.parse::<Token![,]>()?;
    }
    Ok(fields)
}

/// A field value: number, name, `+z`/`-z`, `true`/`false` or a bracketed list.
fn parse_val(input: ParseStream) -> syn::Result<Val> {
    if input.peek(syn::token::Bracket) {
        let content;
        let bracket = bracketed!(content in input);
        let mut items = Vec::new();
        while !content.is_empty() {
            items.push(parse_val(&content)?);
            if content.is_empty() {
                break;
            }
            content.parse::<Token![,]>()?;
        }
        let mut tokens = TokenStream::new();
        bracket.surround(&mut tokens, |t| {
            for (i, v) in items.iter().enumerate() {
                if i > 0 {
                    <Token![,]>::default().to_tokens(t);
                }
                v.tokens().to_tokens(t);
            }
        });
        return Ok(Val::List(items, tokens));
    }
    if input.peek(Token![+]) || input.peek(Token![-]) {
        let fork = input.fork();
        let plus = fork.peek(Token![+]);
        let sign: proc_macro2::TokenTree = fork.parse()?;
        if fork.peek(Ident) {
            let z: Ident = fork.parse()?;
            if z == "z" {
                input.parse::<proc_macro2::TokenTree>()?;
                input.parse::<Ident>()?;
                let mut tokens = sign.to_token_stream();
                z.to_tokens(&mut tokens);
                return Ok(Val::Side(plus, tokens));
            }
        }
        return parse_num(input).map(Val::Num);
    }
    if input.peek(Lit) {
        if let Lit::Bool(b) = input.fork().parse::<Lit>()? {
            input.parse::<Lit>()?;
            return Ok(Val::Bool(b.value, b.to_token_stream()));
        }
        return parse_num(input).map(Val::Num);
    }
    if input.peek(Ident) && input.peek2(Token![::]) {
        return parse_num(input).map(Val::Num);
    }
    Ok(Val::Ident(input.call(Ident::parse_any)?))
}

/// `[+|-] literal`, or `f64::NAN`, `f64::INFINITY`, `f64::NEG_INFINITY` (so that validation can
/// name them rather than the parser).
fn parse_num(input: ParseStream) -> syn::Result<Num> {
    let mut tokens = TokenStream::new();
    let mut negative = false;
    let mut signed = false;
    if input.peek(Token![-]) {
        input.parse::<Token![-]>()?.to_tokens(&mut tokens);
        negative = true;
        signed = true;
    } else if input.peek(Token![+]) {
        input.parse::<Token![+]>()?.to_tokens(&mut tokens);
        signed = true;
    }
    let (value, integer) = if input.peek(Ident) {
        let ty: Ident = input.parse()?;
        let colons = input.parse::<Token![::]>()?;
        let c: Ident = input.parse()?;
        ty.to_tokens(&mut tokens);
        colons.to_tokens(&mut tokens);
        c.to_tokens(&mut tokens);
        let v = match (ty.to_string().as_str(), c.to_string().as_str()) {
            ("f64", "NAN") => f64::NAN,
            ("f64", "INFINITY") => f64::INFINITY,
            ("f64", "NEG_INFINITY") => f64::NEG_INFINITY,
            _ => {
                return Err(syn::Error::new_spanned(
                    &tokens,
                    "expected a number (or `f64::NAN`, `f64::INFINITY`)",
                ))
            }
        };
        (v, false)
    } else {
        let lit: Lit = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected a number (SI units, e.g. `0.25` or `4.0e8`)",
            )
        })?;
        lit.to_tokens(&mut tokens);
        if let Some(q) = crate::quantity::unit_after(input, &lit, &mut tokens)? {
            let (si, unit) = match q {
                Ok((v, d)) => (v, Ok(d)),
                Err(m) => (f64::NAN, Err(m)),
            };
            return Ok(Num {
                value: if negative { -si } else { si },
                integer: false,
                tokens,
                unit: Some(unit),
            });
        }
        match &lit {
            Lit::Float(f) => {
                check_suffix(f.suffix(), &lit)?;
                (f.base10_parse::<f64>()?, false)
            }
            Lit::Int(i) => {
                check_suffix(i.suffix(), &lit)?;
                (
                    i.base10_digits()
                        .parse::<f64>()
                        .map_err(|e| syn::Error::new(i.span(), e))?,
                    true,
                )
            }
            _ => {
                return Err(syn::Error::new_spanned(
                    &lit,
                    "expected a number (SI units, e.g. `0.25` or `4.0e8`)",
                ))
            }
        }
    };
    Ok(Num {
        value: if negative { -value } else { value },
        integer: integer && !signed,
        tokens,
        unit: None,
    })
}

/// Accepts no suffix or `f64`.
fn check_suffix(suffix: &str, lit: &Lit) -> syn::Result<()> {
    if suffix.is_empty() || suffix == "f64" {
        Ok(())
    } else {
        Err(syn::Error::new_spanned(
            lit,
            format!("numbers are plain f64 (SI units); drop the suffix `{suffix}`"),
        ))
    }
}

/// The span of the first token of a stream (call site when empty).
pub fn first_span(tokens: &TokenStream) -> Span {
    tokens
        .clone()
        .into_iter()
        .next()
        .map_or_else(Span::call_site, |t| t.span())
}
