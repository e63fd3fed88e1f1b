//! Variants in `brake_model!`: `pub struct ShortPads: from "brakes/heavy_vehicle.toml";` then
//! only the statements that differ, each naming an existing item:
//!
//! ```text
//! brake_model! {
//!     pub struct ShortPads: from "../examples/heavy_vehicle.toml";
//!     pad outer { length: 200 mm }
//!     pad inner { length: 200 mm }
//!     lining disc ~ outer { friction: 0.4 }
//!     spring outer -- ground at 0.125 stiffness 6e8;
//! }
//! ```
//!
//! Why a base file rather than a `macro_rules!` callback from another declared brake: the file
//! is the one description the CLI, the specs and the docs share (a TOML spec, itself possibly
//! a variant), it needs no macro ordering or `#[macro_export]` across crates, and model-core's
//! one merge ([`model_core::__private::variant`]) applies to both roads, with the same matching rules
//! (bodies and params by name, linings by `disc ~ pad`, springs by `a -- b at positions`).
//!
//! The file is read at compile time relative to the crate's `CARGO_MANIFEST_DIR`; the expansion
//! `include_bytes!`s it (and its own bases) so that cargo rebuilds when one changes. A statement
//! naming a body, lining, spring or parameter the base does not have, or a field that its kind
//! does not have, is an error on its token with a did-you-mean; a statement only changes the
//! fields it gives.

use crate::ast::{BodyDecl, DampingDecl, Item, LiningDecl, ModelDecl, ParamDecl, SpringDecl, Val};
use crate::errors::Errors;
use crate::lower::{self, Lowered, Statement};
use model_core::__private::variant;
use proc_macro2::TokenStream;
use quote::{quote, ToTokens};
use std::path::PathBuf;
use syn::LitStr;

/// A declaration lowered onto its base file, and the files it was read from.
pub struct Based {
    /// The merged declaration, as the plain road lowers it.
    pub lowered: Lowered,
    /// The base file and its own bases, for rebuild tracking.
    pub files: Vec<PathBuf>,
}

/// One override: the entry's matching fields, then each field with its tokens.
struct Override {
    list: &'static str,
    identity: toml::Table,
    /// Where an error about the entry itself goes (the names in the statement).
    at: TokenStream,
    fields: Vec<(String, toml::Value, TokenStream)>,
}

/// A field value as TOML (numbers are SI already; integers stay integers for counts).
fn to_toml(v: &Val) -> toml::Value {
    match v {
        // Written as an integer literal, so below 2^64; counts are small.
        Val::Num(n) if n.integer && n.value < 9e15 => toml::Value::Integer(n.value as i64),
        Val::Num(n) => toml::Value::Float(n.value),
        Val::Ident(i) => toml::Value::String(i.to_string()),
        Val::Side(plus, _) => toml::Value::String(if *plus { "+z" } else { "-z" }.into()),
        Val::Bool(b, _) => toml::Value::Boolean(*b),
        Val::List(items, _) => toml::Value::Array(items.iter().map(to_toml).collect()),
    }
}

/// A value that the spec holds as a list (`at`, spring `stiffness`): one value becomes `[v]`.
fn as_list(v: &Val) -> toml::Value {
    match to_toml(v) {
        toml::Value::Array(a) => toml::Value::Array(a),
        one => toml::Value::Array(vec![one]),
    }
}

fn table(pairs: &[(&str, toml::Value)]) -> toml::Table {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), v.clone()))
        .collect()
}

/// The statements of a variant as overrides.
fn overrides(decl: &ModelDecl) -> Vec<Override> {
    let mut out = Vec::new();
    for item in &decl.items {
        match item {
            Item::Params(ps) => out.extend(ps.iter().map(param)),
            Item::Body(b) => out.push(body(b)),
            Item::Lining(l) => out.push(lining(l)),
            Item::Spring(s) => out.push(spring(s)),
            Item::Damping(d) => out.extend(damping(d)),
        }
    }
    out
}

fn param(p: &ParamDecl) -> Override {
    let name = toml::Value::String(p.name.to_string());
    Override {
        list: "params",
        identity: table(&[("name", name)]),
        at: p.name.to_token_stream(),
        fields: vec![(
            "value".into(),
            toml::Value::Float(p.value.value),
            p.value.tokens.clone(),
        )],
    }
}

fn body(b: &BodyDecl) -> Override {
    let rigid = b.kind == "rigid";
    let mut fields = vec![(
        "kind".to_string(),
        toml::Value::String(b.kind.to_string()),
        b.kind.to_token_stream(),
    )];
    for f in &b.fields {
        let name = f.name.to_string();
        let tokens = f.name.to_token_stream();
        // A rigid body's `pitch` and `inertia` live in the TOML `pitch` table.
        let (key, value) = match (rigid, name.as_str()) {
            (true, "pitch") => (
                "pitch".into(),
                table(&[("length", to_toml(&f.value))]).into(),
            ),
            (true, "inertia") => (
                "pitch".into(),
                table(&[("inertia", to_toml(&f.value))]).into(),
            ),
            _ => (name, to_toml(&f.value)),
        };
        fields.push((key, value, tokens));
    }
    Override {
        list: "bodies",
        identity: table(&[("name", toml::Value::String(b.name.to_string()))]),
        at: b.name.to_token_stream(),
        fields,
    }
}

fn lining(l: &LiningDecl) -> Override {
    let mut identity = table(&[
        ("disc", toml::Value::String(l.disc.to_string())),
        ("pad", toml::Value::String(l.pad.to_string())),
    ]);
    let mut fields = Vec::new();
    for f in &l.fields {
        if f.name == "span" {
            identity.insert("span".into(), to_toml(&f.value));
        } else {
            fields.push((
                f.name.to_string(),
                to_toml(&f.value),
                f.name.to_token_stream(),
            ));
        }
    }
    let (d, p) = (&l.disc, &l.pad);
    Override {
        list: "linings",
        identity,
        at: quote!(#d ~ #p),
        fields,
    }
}

fn spring(s: &SpringDecl) -> Override {
    let (a, b) = (&s.a, &s.b);
    let mut identity = table(&[
        ("a", toml::Value::String(a.to_string())),
        ("b", toml::Value::String(b.to_string())),
    ]);
    let mut fields = Vec::new();
    match (&s.at_a, &s.at_b) {
        (Some(x), Some(y)) => {
            identity.insert("at".into(), as_list(x));
            fields.push(("at_b".into(), as_list(y), y.tokens()));
        }
        (Some(x), None) | (None, Some(x)) => {
            identity.insert("at".into(), as_list(x));
        }
        (None, None) => {}
    }
    fields.push((
        "stiffness".into(),
        as_list(&s.stiffness),
        s.stiffness.tokens(),
    ));
    if let Some(c) = &s.damping {
        fields.push(("damping".into(), as_list(c), c.tokens()));
    }
    Override {
        list: "springs",
        identity,
        at: quote!(#a -- #b),
        fields,
    }
}

/// One override per damping field (the table has no identity to match).
fn damping(d: &DampingDecl) -> impl Iterator<Item = Override> + '_ {
    d.fields.iter().map(|f| Override {
        list: "damping",
        identity: toml::Table::new(),
        at: d.keyword.to_token_stream(),
        fields: vec![(
            f.name.to_string(),
            to_toml(&f.value),
            f.name.to_token_stream(),
        )],
    })
}

/// The overlay document of one entry (with the given fields).
fn overlay(o: &Override, fields: &[(String, toml::Value)]) -> toml::Table {
    let mut entry = o.identity.clone();
    for (k, v) in fields {
        entry.insert(k.clone(), v.clone());
    }
    let mut doc = toml::Table::new();
    let value = if o.list == "damping" {
        toml::Value::Table(entry)
    } else {
        toml::Value::Array(vec![toml::Value::Table(entry)])
    };
    doc.insert(o.list.to_string(), value);
    doc
}

/// The text of a merge problem without its location in the overlay (the token says where).
fn message(problem: &str) -> String {
    match problem.split_once(" of the variant: ") {
        Some((_, rest)) => rest.to_string(),
        None => problem.to_string(),
    }
}

/// Lowers `decl` onto the base file `base`: the base read and merged at compile time, each
/// statement an override checked on its tokens. `None` when an error was reported.
pub fn lower(decl: &ModelDecl, base: &LitStr, errors: &mut Errors) -> Option<Based> {
    let (mut doc, files) = read_base(base, errors)?;
    let origins = apply(decl, &mut doc, errors)?;
    let mut spec: model_core::Spec = match toml::Value::Table(doc.clone()).try_into() {
        Ok(s) => s,
        Err(e) => {
            let e: toml::de::Error = e;
            errors.push(syn::Error::new(
                base.span(),
                format!("the merged spec is not valid: {e}"),
            ));
            return None;
        }
    };
    // The plain road's lowering of the struct line (name, doc, attributes), then the merged
    // spec; sites of overridden fields point at their tokens, everything else at the name.
    let head = ModelDecl {
        attrs: decl.attrs.clone(),
        vis: decl.vis.clone(),
        name: decl.name.clone(),
        base: None,
        items: Vec::new(),
    };
    let mut lowered = lower::lower(&head, errors);
    spec.name = decl.name.to_string();
    if !lowered.spec.doc.is_empty() {
        spec.doc.clone_from(&lowered.spec.doc);
    }
    for (list, identity, field, tokens) in origins {
        if let Some(site) = statement_of(&doc, list, &identity).and_then(|s| s.site(&field)) {
            lowered.spans.insert(site, tokens);
        }
    }
    lowered.spec = spec;
    Some(Based { lowered, files })
}

/// The base file (relative to the crate's manifest directory) with its own bases resolved and
/// its units converted, and the files it was read from; `None` when an error was reported.
fn read_base(base: &LitStr, errors: &mut Errors) -> Option<(toml::Table, Vec<PathBuf>)> {
    let at_base = |m: String| syn::Error::new(base.span(), m);
    let Ok(dir) = std::env::var("CARGO_MANIFEST_DIR") else {
        errors.push(at_base(
            "CARGO_MANIFEST_DIR is not set: cannot find the base file".into(),
        ));
        return None;
    };
    let path = PathBuf::from(dir).join(base.value());
    let resolved = match variant::resolve(&path) {
        Ok(r) => r,
        Err(e) => {
            errors.push(at_base(e.to_string()));
            return None;
        }
    };
    let mut value = resolved.value;
    if let Err(p) = model_core::__private::units::normalize_units(&mut value) {
        let all: Vec<String> = p.iter().map(ToString::to_string).collect();
        errors.push(at_base(format!("{}: {}", path.display(), all.join("; "))));
        return None;
    }
    let toml::Value::Table(doc) = value else {
        return None;
    };
    Some((doc, resolved.files))
}

/// Where an overridden field's value came from: (list, identity, field, tokens).
type Origin = (&'static str, toml::Table, String, TokenStream);

/// Merges every statement of `decl` onto `doc`; the origin of each field merged, or `None` when
/// a statement named something the base lacks (each such problem an error on its tokens).
fn apply(decl: &ModelDecl, doc: &mut toml::Table, errors: &mut Errors) -> Option<Vec<Origin>> {
    let mut ok = true;
    let mut origins = Vec::new();
    for o in overrides(decl) {
        // The entry itself first (does the base have it?), then each field on its own token.
        if o.list != "damping" {
            if let Err(p) = variant::merge(doc, overlay(&o, &[])) {
                for m in p {
                    errors.push(syn::Error::new_spanned(&o.at, message(&m)));
                }
                ok = false;
                continue;
            }
        }
        for (k, v, tokens) in &o.fields {
            match variant::merge(doc, overlay(&o, &[(k.clone(), v.clone())])) {
                Ok(()) => origins.push((o.list, o.identity.clone(), k.clone(), tokens.clone())),
                Err(p) => {
                    for m in p {
                        errors.push(syn::Error::new_spanned(tokens, message(&m)));
                    }
                    ok = false;
                }
            }
        }
    }
    ok.then_some(origins)
}

/// The statement of the merged spec an override matched (`bodies.outer` -> body 2).
fn statement_of(doc: &toml::Table, list: &str, identity: &toml::Table) -> Option<Statement> {
    if list == "damping" {
        return Some(Statement::Damping);
    }
    let items = doc.get(list)?.as_array()?;
    // Bodies and params match by name (the first of a name, as validation reads them); linings
    // and springs by every identity field.
    let i = items.iter().position(|e| {
        identity.iter().all(|(k, v)| {
            e.get(k).is_some_and(|b| {
                b == v || b.as_float().zip(v.as_float()).is_some_and(|(x, y)| x == y)
            })
        })
    })?;
    Some(match list {
        "bodies" => Statement::Body(i),
        "params" => Statement::Param(i),
        "linings" => Statement::Lining(i),
        _ => Statement::Spring(i),
    })
}

/// `include_bytes!` of every file read, so that cargo rebuilds the crate when one changes.
pub fn tracking(files: &[PathBuf]) -> TokenStream {
    let paths = files.iter().filter_map(|f| {
        std::fs::canonicalize(f)
            .ok()
            .and_then(|p| p.to_str().map(str::to_string))
    });
    quote! {
        #( const _: &[u8] = include_bytes!(#paths); )*
    }
}

#[cfg(test)]
mod tests {
    /// The compile errors (or the expansion) of a variant of the example brake.
    fn expand(statements: &str) -> String {
        let src = format!("pub struct V: from \"../examples/heavy_vehicle.toml\";\n{statements}");
        crate::expand(src.parse().unwrap()).to_string()
    }

    #[test]
    fn overrides_name_existing_items_and_fields() {
        let out = expand("pad outr { length: 0.2 }");
        assert!(
            out.contains("no body named \\\"outr\\\" in the base (did you mean `outer`?)"),
            "{out}"
        );
        let out = expand("pad outer { lenght: 0.2 }");
        assert!(
            out.contains("bodies.outer.lenght: unknown field (did you mean `length`?)"),
            "{out}"
        );
        let out = expand("rigid outer { mass: 1.0 }");
        assert!(out.contains("a body's kind cannot change"), "{out}");
        let out = expand("lining disc ~ iner { friction: 0.3 }");
        assert!(out.contains("(did you mean `inner`?)"), "{out}");
        let out = expand("spring outer -- finger at 0.1 stiffness 1.0;");
        assert!(
            out.contains("no spring with a = \\\"outer\\\", b = \\\"finger\\\", at = [0.1]"),
            "{out}"
        );
    }

    #[test]
    fn the_base_file_is_tracked_and_validated() {
        let out = expand("pad outer { ei: 1.2 kN m^2 }");
        assert!(!out.contains("compile_error"), "{out}");
        assert!(out.contains("include_bytes"), "{out}");
        assert!(out.contains("heavy_vehicle.toml"), "{out}");
        // The merged brake goes through the one validation: a pad too short for its springs.
        let out = expand("pad outer { length: 50 mm }");
        assert!(out.contains("lies outside `outer`"), "{out}");
        let out =
            crate::expand("pub struct V: from \"nowhere.toml\";".parse().unwrap()).to_string();
        assert!(out.contains("cannot read"), "{out}");
    }
}
