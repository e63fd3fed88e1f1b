//! The fields of one statement, read by name: each field once, of the kind it must be, every
//! field it does not know reported with a did-you-mean.

use super::spans::Statement;
use super::Cx;
use crate::ast::{Field, Num, Val};
use model_core::__private::did_you_mean;
use model_core::spec::Value;
use proc_macro2::TokenStream;

/// The fields of one statement, consumed by name.
pub(super) struct Fields<'f> {
    what: String,
    owner: TokenStream,
    /// The statement's path, for messages (`bodies.outer`).
    path: String,
    /// The statement, for the sites of its fields.
    statement: Statement,
    fields: &'f [Field],
    used: Vec<bool>,
}

impl<'f> Fields<'f> {
    pub(super) fn new(
        what: String,
        owner: TokenStream,
        path: String,
        statement: Statement,
        fields: &'f [Field],
    ) -> Self {
        Fields {
            what,
            owner,
            path,
            statement,
            used: vec![false; fields.len()],
            fields,
        }
    }

    pub(super) fn take(&mut self, cx: &mut Cx, name: &str) -> Option<&'f Val> {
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
                    if let Some(site) = self.statement.site(name) {
                        cx.spans.insert(site, f.value.tokens());
                    }
                }
            }
        }
        found
    }

    pub(super) fn missing(&self, cx: &mut Cx, name: &str, hint: &str) {
        cx.complete = false;
        cx.errors.push(syn::Error::new_spanned(
            &self.owner,
            format!(
                "{} is missing the required field `{name}` ({hint})",
                self.what
            ),
        ));
    }

    pub(super) fn wrong(&self, cx: &mut Cx, name: &str, v: &Val, expected: &str) {
        cx.complete = false;
        cx.errors.push(syn::Error::new_spanned(
            v.tokens(),
            format!("{}.{name}: expected {expected}", self.path),
        ));
    }

    /// A geometric number (compile-time: it sits inside the integrals).
    pub(super) fn number(
        &mut self,
        cx: &mut Cx,
        name: &str,
        default: Option<f64>,
        hint: &str,
    ) -> f64 {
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
    pub(super) fn value(
        &mut self,
        cx: &mut Cx,
        name: &str,
        default: Option<f64>,
        hint: &str,
    ) -> Value {
        match self.take(cx, name) {
            Some(v) => self.value_of(cx, name, v, hint),
            None => Value::Num(default.unwrap_or_else(|| {
                self.missing(cx, name, hint);
                1.0
            })),
        }
    }

    /// An optional runtime coefficient (damping): absent means not declared.
    pub(super) fn optional(&mut self, cx: &mut Cx, name: &str, hint: &str) -> Option<Value> {
        self.take(cx, name)
            .map(|v| self.value_of(cx, name, v, hint))
    }

    /// A value already taken, as a runtime coefficient.
    pub(super) fn value_of(&self, cx: &mut Cx, name: &str, v: &Val, hint: &str) -> Value {
        match v {
            Val::Num(n) => Value::Num(n.value),
            Val::Ident(i) => Value::Param(i.to_string()),
            _ => {
                self.wrong(
                    cx,
                    name,
                    v,
                    &format!("a number or a parameter name ({hint})"),
                );
                Value::Num(1.0)
            }
        }
    }

    pub(super) fn count(&mut self, cx: &mut Cx, name: &str) -> usize {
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

    pub(super) fn keyword(
        &mut self,
        cx: &mut Cx,
        name: &str,
        choices: &[&str],
    ) -> Option<(usize, &'f Val)> {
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

    pub(super) fn boolean(&mut self, cx: &mut Cx, name: &str, default: bool) -> bool {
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
    pub(super) fn finish(self, cx: &mut Cx, known: &[&str]) {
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
