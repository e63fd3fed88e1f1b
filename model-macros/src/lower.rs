//! Stage 2, lower: the syntax tree into a [`model_core::Spec`], remembering for every field path
//! (the paths [`model_core::check::Problem`] uses) the tokens it came from.
//!
//! Grammar-level mistakes (unknown, duplicate or missing fields, a value of the wrong kind) are
//! reported here; everything about the physics is left to model-core's validation.

use crate::ast::{BodyDecl, DampingDecl, Field, Item, LiningDecl, ModelDecl, Num, SpringDecl, Val};
use crate::errors::Errors;
use model_core::__private::did_you_mean;
use model_core::spec::*;
use proc_macro2::TokenStream;
use quote::ToTokens;
use std::collections::HashMap;

/// Field path -> tokens (the first tokens recorded for a path win).
pub struct Spans {
    map: HashMap<String, TokenStream>,
    fallback: TokenStream,
}

impl Spans {
    pub(crate) fn insert(&mut self, path: impl Into<String>, tokens: TokenStream) {
        self.map.entry(path.into()).or_insert(tokens);
    }

    /// The tokens of `path`, or of its closest recorded ancestor (`a.b[2]` -> `a.b` -> `a`).
    pub fn locate(&self, path: &str) -> &TokenStream {
        let mut p = path;
        loop {
            if let Some(t) = self.map.get(p) {
                return t;
            }
            match p.rfind(['.', '[']) {
                Some(i) => p = &p[..i],
                None => return &self.fallback,
            }
        }
    }
}

/// The lowered declaration.
pub struct Lowered {
    /// The spec the tokens describe.
    pub spec: Spec,
    /// Where each field path came from.
    pub spans: Spans,
    /// Visibility of the generated struct.
    pub vis: syn::Visibility,
    /// Non-doc attributes to put on the generated struct.
    pub attrs: Vec<syn::Attribute>,
    /// Doc comment lines, as written.
    pub doc_lines: Vec<String>,
    /// Whether every required field was present (otherwise the spec holds placeholders and must
    /// not be validated: it would report problems the user did not write).
    pub complete: bool,
}

/// Lowers a declaration, adding grammar-level errors to `errors`.
pub fn lower(decl: &ModelDecl, errors: &mut Errors) -> Lowered {
    let mut doc_lines = Vec::new();
    let mut attrs = Vec::new();
    for a in &decl.attrs {
        match doc_of(a) {
            Some(line) => doc_lines.push(line),
            None => attrs.push(a.clone()),
        }
    }
    let doc = doc_lines
        .iter()
        .map(|l| l.strip_prefix(' ').unwrap_or(l))
        .collect::<Vec<_>>()
        .join("\n")
        .trim()
        .to_string();
    let mut cx = Cx {
        spans: Spans {
            map: HashMap::new(),
            fallback: decl.name.to_token_stream(),
        },
        errors,
        complete: true,
    };
    cx.spans.insert("bodies", decl.name.to_token_stream());
    let mut spec = Spec {
        name: decl.name.to_string(),
        doc,
        params: Vec::new(),
        bodies: Vec::new(),
        linings: Vec::new(),
        springs: Vec::new(),
        damping: None,
    };
    for item in &decl.items {
        match item {
            Item::Params(ps) => {
                for p in ps {
                    let i = spec.params.len();
                    cx.spans
                        .insert(format!("params[{i}].name"), p.name.to_token_stream());
                    cx.spans
                        .insert(format!("params.{}", p.name), p.value.tokens.clone());
                    spec.params.push(Param {
                        name: p.name.to_string(),
                        value: p.value.value,
                    });
                }
            }
            Item::Body(b) => {
                let body = cx.body(b, spec.bodies.len());
                spec.bodies.push(body);
            }
            Item::Lining(l) => {
                let lining = cx.lining(l, spec.linings.len());
                spec.linings.push(lining);
            }
            Item::Spring(s) => {
                let spring = cx.spring(s, spec.springs.len());
                spec.springs.push(spring);
            }
            Item::Damping(d) => {
                if spec.damping.is_some() {
                    cx.errors.push(syn::Error::new_spanned(
                        &d.keyword,
                        "`damping` given twice; give one `damping { alpha: ..., beta: ... }`",
                    ));
                } else {
                    spec.damping = Some(cx.damping(d));
                }
            }
        }
    }
    let complete = cx.complete;
    Lowered {
        spec,
        spans: cx.spans,
        vis: decl.vis.clone(),
        attrs,
        doc_lines,
        complete,
    }
}

fn doc_of(a: &syn::Attribute) -> Option<String> {
    if !a.path().is_ident("doc") {
        return None;
    }
    let syn::Meta::NameValue(nv) = &a.meta else {
        return None;
    };
    match &nv.value {
        syn::Expr::Lit(syn::ExprLit {
            lit: syn::Lit::Str(s),
            ..
        }) => Some(s.value()),
        _ => None,
    }
}

struct Cx<'e> {
    spans: Spans,
    errors: &'e mut Errors,
    complete: bool,
}

/// The fields of one statement, consumed by name.
struct Fields<'f> {
    what: String,
    owner: TokenStream,
    path: String,
    fields: &'f [Field],
    used: Vec<bool>,
}

impl<'f> Fields<'f> {
    fn new(what: String, owner: TokenStream, path: String, fields: &'f [Field]) -> Self {
        Fields {
            what,
            owner,
            path,
            used: vec![false; fields.len()],
            fields,
        }
    }

    fn take(&mut self, cx: &mut Cx, name: &str) -> Option<&'f Val> {
        let mut found = None;
        for (i, f) in self.fields.iter().enumerate() {
            if f.name == name {
                self.used[i] = true;
                if found.is_some() {
                    cx.errors.push(syn::Error::new_spanned(
                        &f.name,
                        format!("{}: field `{name}` given twice", self.what),
                    ));
                } else {
                    found = Some(&f.value);
                    cx.spans
                        .insert(format!("{}.{name}", self.path), f.value.tokens());
                }
            }
        }
        found
    }

    fn missing(&self, cx: &mut Cx, name: &str, hint: &str) {
        cx.complete = false;
        cx.errors.push(syn::Error::new_spanned(
            &self.owner,
            format!(
                "{} is missing the required field `{name}` ({hint})",
                self.what
            ),
        ));
    }

    fn wrong(&self, cx: &mut Cx, name: &str, v: &Val, expected: &str) {
        cx.complete = false;
        cx.errors.push(syn::Error::new_spanned(
            v.tokens(),
            format!("{}.{name}: expected {expected}", self.path),
        ));
    }

    /// A geometric number (compile-time: it sits inside the integrals).
    fn number(&mut self, cx: &mut Cx, name: &str, default: Option<f64>, hint: &str) -> f64 {
        match self.take(cx, name) {
            Some(Val::Num(n)) => n.value,
            Some(v) => {
                self.wrong(cx, name, v, &format!("a number ({hint}); geometry is fixed at compile time, so it cannot be a parameter"));
                1.0
            }
            None => default.unwrap_or_else(|| {
                self.missing(cx, name, hint);
                1.0
            }),
        }
    }

    /// A runtime coefficient: a number or a parameter name.
    fn value(&mut self, cx: &mut Cx, name: &str, default: Option<f64>, hint: &str) -> Value {
        match self.take(cx, name) {
            Some(v) => value_of(self, cx, name, v, hint),
            None => Value::Num(default.unwrap_or_else(|| {
                self.missing(cx, name, hint);
                1.0
            })),
        }
    }

    /// An optional runtime coefficient (damping): absent means not declared.
    fn optional(&mut self, cx: &mut Cx, name: &str, hint: &str) -> Option<Value> {
        self.take(cx, name)
            .map(|v| value_of(self, cx, name, v, hint))
    }

    fn count(&mut self, cx: &mut Cx, name: &str) -> usize {
        match self.take(cx, name) {
            Some(Val::Num(Num {
                value,
                integer: true,
                ..
            })) if *value <= usize::MAX as f64 => *value as usize,
            Some(v) => {
                self.wrong(cx, name, v, "a whole number of test functions");
                2
            }
            None => {
                self.missing(cx, name, "number of test functions");
                2
            }
        }
    }

    fn keyword(&mut self, cx: &mut Cx, name: &str, choices: &[&str]) -> Option<(usize, &'f Val)> {
        let v = self.take(cx, name)?;
        if let Val::Ident(i) = v {
            let s = i.to_string();
            if let Some(k) = choices.iter().position(|c| *c == s) {
                return Some((k, v));
            }
            cx.errors.push(syn::Error::new_spanned(
                i,
                format!(
                    "{}.{name}: expected one of {}, got `{s}`{}",
                    self.path,
                    choices
                        .iter()
                        .map(|c| format!("`{c}`"))
                        .collect::<Vec<_>>()
                        .join(", "),
                    did_you_mean(&s, choices)
                ),
            ));
            return None;
        }
        self.wrong(cx, name, v, &format!("one of {}", choices.join(", ")));
        None
    }

    fn boolean(&mut self, cx: &mut Cx, name: &str, default: bool) -> bool {
        match self.take(cx, name) {
            Some(Val::Bool(b, _)) => *b,
            Some(v) => {
                self.wrong(cx, name, v, "`true` or `false`");
                default
            }
            None => default,
        }
    }

    /// Reports every field not consumed, with a did-you-mean among `known`.
    fn finish(self, cx: &mut Cx, known: &[&str]) {
        for (f, used) in self.fields.iter().zip(&self.used) {
            if !used {
                let s = f.name.to_string();
                cx.errors.push(syn::Error::new_spanned(
                    &f.name,
                    format!(
                        "{}: unknown field `{s}`{}; known fields: {}",
                        self.what,
                        did_you_mean(&s, known),
                        known.join(", ")
                    ),
                ));
            }
        }
    }
}

fn value_of(fs: &Fields, cx: &mut Cx, name: &str, v: &Val, hint: &str) -> Value {
    match v {
        Val::Num(n) => Value::Num(n.value),
        Val::Ident(i) => Value::Param(i.to_string()),
        _ => {
            fs.wrong(
                cx,
                name,
                v,
                &format!("a number or a parameter name ({hint})"),
            );
            Value::Num(1.0)
        }
    }
}

const DISC_FIELDS: [&str; 8] = [
    "length",
    "ei",
    "mass",
    "thickness",
    "foundation",
    "functions",
    "damping_ratio",
    "loss_factor",
];
const PAD_FIELDS: [&str; 9] = [
    "side",
    "length",
    "centre",
    "ei",
    "mass",
    "offset",
    "functions",
    "damping_ratio",
    "loss_factor",
];
const RIGID_FIELDS: [&str; 4] = ["mass", "centre", "pitch", "inertia"];
const LINING_FIELDS: [&str; 9] = [
    "stiffness",
    "friction",
    "preload",
    "span",
    "form",
    "rotation",
    "lining_deformation",
    "follower_force",
    "damping",
];
const DAMPING_FIELDS: [&str; 2] = ["alpha", "beta"];
const ZETA: &str = "modal damping ratio zeta";
const ETA: &str = "structural loss factor eta";

impl Cx<'_> {
    fn body(&mut self, b: &BodyDecl, index: usize) -> Body {
        let name = b.name.to_string();
        let mut whole = b.kind.to_token_stream();
        b.name.to_tokens(&mut whole);
        self.spans
            .insert(format!("bodies[{index}].name"), b.name.to_token_stream());
        self.spans.insert(format!("bodies[{index}]"), whole);
        self.spans
            .insert(format!("bodies.{name}"), b.name.to_token_stream());
        let kind = b.kind.to_string();
        let mut f = Fields::new(
            format!("{kind} `{name}`"),
            b.name.to_token_stream(),
            format!("bodies.{name}"),
            &b.fields,
        );
        let kind = match kind.as_str() {
            "disc" => {
                let d = Disc {
                    length: f.number(self, "length", None, "circumferential length L, m"),
                    ei: f.value(self, "ei", None, "bending stiffness EI, N m^2"),
                    mass: f.value(self, "mass", None, "mass per length, kg/m"),
                    thickness: f.value(self, "thickness", None, "thickness h, m"),
                    foundation: f.value(
                        self,
                        "foundation",
                        Some(0.0),
                        "foundation stiffness, N/m/m",
                    ),
                    functions: f.count(self, "functions"),
                    damping_ratio: f.optional(self, "damping_ratio", ZETA),
                    loss_factor: f.optional(self, "loss_factor", ETA),
                };
                f.finish(self, &DISC_FIELDS);
                BodyKind::Disc(d)
            }
            "pad" => {
                let side = match f.take(self, "side") {
                    Some(Val::Side(plus, _)) => {
                        if *plus {
                            Side::Plus
                        } else {
                            Side::Minus
                        }
                    }
                    Some(v) => {
                        f.wrong(
                            self,
                            "side",
                            v,
                            "`+z` (outboard, finger side) or `-z` (inboard, piston side)",
                        );
                        Side::Plus
                    }
                    None => {
                        f.missing(self, "side", "`+z` or `-z`");
                        Side::Plus
                    }
                };
                let p = Pad {
                    side,
                    length: f.number(self, "length", None, "pad length l, m"),
                    centre: f.number(
                        self,
                        "centre",
                        Some(0.0),
                        "circumferential position of the centre, m",
                    ),
                    ei: f.value(self, "ei", None, "bending stiffness EI, N m^2"),
                    mass: f.value(self, "mass", None, "mass per length, kg/m"),
                    offset: f.value(self, "offset", None, "friction-surface offset t, m"),
                    functions: f.count(self, "functions"),
                    damping_ratio: f.optional(self, "damping_ratio", ZETA),
                    loss_factor: f.optional(self, "loss_factor", ETA),
                };
                f.finish(self, &PAD_FIELDS);
                BodyKind::Pad(p)
            }
            _ => {
                let mass = f.value(self, "mass", None, "mass, kg");
                let centre = f.number(self, "centre", Some(0.0), "reference point, m");
                let pitch_len = match f.take(self, "pitch") {
                    Some(Val::Num(n)) => {
                        self.spans
                            .insert(format!("bodies.{name}.pitch.length"), n.tokens.clone());
                        Some(n.value)
                    }
                    Some(v) => {
                        f.wrong(self, "pitch", v, "the pitch reference length Lp, m");
                        None
                    }
                    None => None,
                };
                let inertia = match f.take(self, "inertia") {
                    Some(v) => {
                        self.spans
                            .insert(format!("bodies.{name}.pitch.inertia"), v.tokens());
                        let val = value_of(&f, self, "inertia", v, "pitch inertia J, kg m^2");
                        if pitch_len.is_none() {
                            self.errors.push(syn::Error::new_spanned(
                                v.tokens(),
                                format!("rigid `{name}`: `inertia` is the pitch inertia; give `pitch: Lp` too"),
                            ));
                        }
                        Some(val)
                    }
                    None => None,
                };
                f.finish(self, &RIGID_FIELDS);
                BodyKind::Rigid(Rigid {
                    mass,
                    pitch: pitch_len.map(|length| Pitch { length, inertia }),
                    centre,
                })
            }
        };
        Body { name, kind }
    }

    fn lining(&mut self, l: &LiningDecl, i: usize) -> Lining {
        let mut whole = l.keyword.to_token_stream();
        l.disc.to_tokens(&mut whole);
        l.pad.to_tokens(&mut whole);
        self.spans
            .insert(format!("linings[{i}].disc"), l.disc.to_token_stream());
        self.spans
            .insert(format!("linings[{i}].pad"), l.pad.to_token_stream());
        self.spans.insert(format!("linings[{i}]"), whole.clone());
        let mut f = Fields::new(
            format!("lining {} ~ {}", l.disc, l.pad),
            whole,
            format!("linings[{i}]"),
            &l.fields,
        );
        let stiffness = f.value(self, "stiffness", None, "lining stiffness k_l, N/m/m");
        let friction = f.value(self, "friction", None, "friction coefficient mu");
        let preload = f.value(self, "preload", None, "preload per length N0, N/m");
        let span = match f.take(self, "span") {
            Some(Val::List(items, _)) if items.len() == 2 => {
                let mut out = [0.0; 2];
                for (k, it) in items.iter().enumerate() {
                    match it {
                        Val::Num(n) => {
                            self.spans
                                .insert(format!("linings[{i}].span[{k}]"), n.tokens.clone());
                            out[k] = n.value;
                        }
                        v => f.wrong(self, "span", v, "a number, m"),
                    }
                }
                Some(out)
            }
            Some(v) => {
                f.wrong(self, "span", v, "`[x0, x1]`, m");
                None
            }
            None => None,
        };
        let form = match f.keyword(self, "form", &["paper", "consistent"]) {
            Some((1, _)) => MomentForm::Consistent,
            _ => MomentForm::Paper,
        };
        let rotation = match f.keyword(self, "rotation", &["forward", "backward"]) {
            Some((1, _)) => Rotation::Backward,
            _ => Rotation::Forward,
        };
        let lining_deformation = f.boolean(self, "lining_deformation", true);
        let follower_force = f.boolean(self, "follower_force", true);
        let damping = f.optional(self, "damping", "lining dashpot c_l, N s/m/m");
        f.finish(self, &LINING_FIELDS);
        Lining {
            disc: l.disc.to_string(),
            pad: l.pad.to_string(),
            stiffness,
            friction,
            preload,
            span,
            form,
            rotation,
            lining_deformation,
            follower_force,
            damping,
        }
    }

    fn damping(&mut self, d: &DampingDecl) -> Damping {
        self.spans.insert("damping", d.keyword.to_token_stream());
        let mut f = Fields::new(
            "damping".to_string(),
            d.keyword.to_token_stream(),
            "damping".to_string(),
            &d.fields,
        );
        let alpha = f.value(self, "alpha", Some(0.0), "Rayleigh mass factor alpha, 1/s");
        let beta = f.value(self, "beta", Some(0.0), "Rayleigh stiffness factor beta, s");
        f.finish(self, &DAMPING_FIELDS);
        Damping { alpha, beta }
    }

    fn spring(&mut self, s: &SpringDecl, i: usize) -> Spring {
        let mut whole = s.keyword.to_token_stream();
        s.a.to_tokens(&mut whole);
        s.b.to_tokens(&mut whole);
        self.spans
            .insert(format!("springs[{i}].a"), s.a.to_token_stream());
        self.spans
            .insert(format!("springs[{i}].b"), s.b.to_token_stream());
        self.spans.insert(format!("springs[{i}]"), whole);
        let (at, at_b) = match (&s.at_a, &s.at_b) {
            (Some(a), Some(b)) => (
                self.positions(a, &format!("springs[{i}].at")),
                Some(self.positions(b, &format!("springs[{i}].at_b"))),
            ),
            (Some(a), None) | (None, Some(a)) => {
                (self.positions(a, &format!("springs[{i}].at")), None)
            }
            (None, None) => {
                // The parser requires positions; say so rather than assume it.
                self.complete = false;
                self.errors.push(syn::Error::new_spanned(
                    &s.keyword,
                    format!("springs[{i}]: expected `at x` or `at [x1, x2, ...]`"),
                ));
                (Vec::new(), None)
            }
        };
        let stiffness = self.values(
            &s.stiffness,
            &format!("springs[{i}].stiffness"),
            "a stiffness, N/m",
        );
        let damping = s
            .damping
            .as_ref()
            .map(|d| self.values(d, &format!("springs[{i}].damping"), "a dashpot, N s/m"));
        Spring {
            a: s.a.to_string(),
            b: s.b.to_string(),
            at,
            at_b,
            stiffness,
            damping,
        }
    }

    /// One runtime value or a list of them (a spring array's stiffness or damping).
    fn values(&mut self, v: &Val, path: &str, what: &str) -> Vec<Value> {
        self.spans.insert(path, v.tokens());
        let items = match v {
            Val::List(items, _) => items.clone(),
            v => vec![v.clone()],
        };
        let mut out = Vec::new();
        for (j, v) in items.iter().enumerate() {
            self.spans.insert(format!("{path}[{j}]"), v.tokens());
            match v {
                Val::Num(n) => out.push(Value::Num(n.value)),
                Val::Ident(p) => out.push(Value::Param(p.to_string())),
                v => {
                    self.complete = false;
                    self.errors.push(syn::Error::new_spanned(
                        v.tokens(),
                        format!("{path}[{j}]: expected {what} (a number or a parameter name)"),
                    ));
                }
            }
        }
        out
    }

    fn positions(&mut self, v: &Val, path: &str) -> Vec<f64> {
        self.spans.insert(path, v.tokens());
        let items = match v {
            Val::List(items, _) => items.clone(),
            v => vec![v.clone()],
        };
        let mut out = Vec::new();
        for (j, it) in items.iter().enumerate() {
            self.spans.insert(format!("{path}[{j}]"), it.tokens());
            match it {
                Val::Num(n) => out.push(n.value),
                v => {
                    self.complete = false;
                    self.errors.push(syn::Error::new_spanned(
                        v.tokens(),
                        format!("{path}[{j}]: expected a position, m (positions are geometry, fixed at compile time)"),
                    ));
                }
            }
        }
        out
    }
}
