//! Stage 2, lower: the syntax tree into a [`model_core::Spec`], remembering for every site (the
//! typed keys [`model_core::__private::check::Problem`] carries) the tokens it came from.
//!
//! Grammar-level mistakes (unknown, duplicate or missing fields, a value of the wrong kind) are
//! reported here; everything about the physics is left to model-core's validation.

mod bodies;
mod couplings;
mod reader;
mod spans;

pub use spans::{Spans, Statement};

use crate::ast::{Item, ModelDecl, ParamDecl};
use crate::errors::Errors;
use model_core::__private::check::Site;
use model_core::spec::{Param, Spec};
use model_core::CoefficientId;
use quote::ToTokens;

/// The lowered declaration.
pub struct Lowered {
    /// The spec the tokens describe.
    pub spec: Spec,
    /// Where each site came from.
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
    let mut cx = Cx {
        spans: Spans::new(decl.name.to_token_stream()),
        errors,
        complete: true,
    };
    cx.spans.insert(Site::Bodies, decl.name.to_token_stream());
    let mut spec = Spec {
        name: decl.name.to_string(),
        doc: doc_text(&doc_lines),
        params: Vec::new(),
        bodies: Vec::new(),
        linings: Vec::new(),
        springs: Vec::new(),
        damping: None,
    };
    for item in &decl.items {
        cx.item(item, &mut spec);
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

/// The doc comment as one text: lines joined, each without the space after `///`.
fn doc_text(lines: &[String]) -> String {
    lines
        .iter()
        .map(|l| l.strip_prefix(' ').unwrap_or(l))
        .collect::<Vec<_>>()
        .join("\n")
        .trim()
        .to_string()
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

/// What every statement's lowering adds to: the spans, the errors, and whether every required
/// field was there.
struct Cx<'e> {
    spans: Spans,
    errors: &'e mut Errors,
    complete: bool,
}

impl Cx<'_> {
    /// One statement, appended to `spec`.
    fn item(&mut self, item: &Item, spec: &mut Spec) {
        match item {
            Item::Params(ps) => self.params(ps, spec),
            Item::Body(b) => {
                let body = self.body(b, spec.bodies.len());
                spec.bodies.push(body);
            }
            Item::Lining(l) => {
                let lining = self.lining(l, spec.linings.len());
                spec.linings.push(lining);
            }
            Item::Spring(s) => {
                let spring = self.spring(s, spec.springs.len());
                spec.springs.push(spring);
            }
            Item::Damping(d) => {
                if spec.damping.is_some() {
                    self.errors.push(syn::Error::new_spanned(
                        &d.keyword,
                        "`damping` given twice; give one `damping { alpha: ..., beta: ... }`",
                    ));
                } else {
                    spec.damping = Some(self.damping(d));
                }
            }
        }
    }

    /// `params { ... }`: each name and value recorded.
    fn params(&mut self, ps: &[ParamDecl], spec: &mut Spec) {
        for p in ps {
            let i = spec.params.len();
            self.spans
                .insert(Site::ParamName(i), p.name.to_token_stream());
            self.spans.insert(
                Site::Coefficient(CoefficientId::Param(i)),
                p.value.tokens.clone(),
            );
            spec.params.push(Param {
                name: p.name.to_string(),
                value: p.value.value,
            });
        }
    }
}
