//! Quantities with units in `brake_model!`: a number followed by unit tokens (`length: 250 mm`,
//! `ei: 1.179e3 N m^2`, `stiffness: 1.215e10 N/m^2`, `preload: 100 kN/m`), read with
//! model-core's one unit parser ([`model_core::__private::units`]) and checked against its one dimension
//! table, so the macro and the TOML loader cannot disagree. Values are SI from here on: the
//! generated code never sees a unit.
//!
//! The unit tokens themselves are read during parsing ([`crate::quantity`]); this stage checks
//! the finished AST.

use crate::ast::{BodyDecl, Item, LiningDecl, ModelDecl, ParamDecl, SpringDecl, Val};
use crate::errors::Errors;
use model_core::__private::units::{self, field_kind, FieldKind, ParamDimensions, Section};
use quote::ToTokens;

/// Checks the dimension of every quantity written with a unit against its field, and that each
/// parameter is used with one dimension (its own unit's, or its first use's). Errors go on the
/// quantity or the parameter's use, with the field path the TOML road uses; `false` if any.
pub fn check(decl: &ModelDecl, errors: &mut Errors) -> bool {
    let mut params = ParamDimensions::default();
    let mut c = Checker {
        params: &mut params,
        errors,
        ok: true,
    };
    // Every parameter's own unit first: a use before the declaration still meets it.
    for item in &decl.items {
        if let Item::Params(ps) = item {
            c.params(ps);
        }
    }
    let (mut lining, mut spring) = (0, 0);
    for item in &decl.items {
        match item {
            Item::Params(_) => {}
            Item::Body(b) => c.body(b),
            Item::Lining(l) => {
                c.lining(l, lining);
                lining += 1;
            }
            Item::Spring(s) => {
                c.spring(s, spring);
                spring += 1;
            }
            Item::Damping(d) => {
                for f in &d.fields {
                    let name = f.name.to_string();
                    if let Some(kind) = field_kind(Section::Damping, &name) {
                        c.value(&format!("damping.{name}"), kind, &f.value);
                    }
                }
            }
        }
    }
    c.ok
}

struct Checker<'a> {
    params: &'a mut ParamDimensions,
    errors: &'a mut Errors,
    ok: bool,
}

impl Checker<'_> {
    /// The parameters' own units.
    fn params(&mut self, ps: &[ParamDecl]) {
        for p in ps {
            let path = format!("params.{}", p.name);
            match &p.value.unit {
                Some(Ok(d)) => self.params.declare(&p.name.to_string(), *d, &path),
                Some(Err(m)) => self.error(&p.value.tokens, format!("{path}: {m}")),
                None => {}
            }
        }
    }

    fn body(&mut self, b: &BodyDecl) {
        let Some(section) = Section::of_body(&b.kind.to_string()) else {
            return;
        };
        for f in &b.fields {
            let name = f.name.to_string();
            // A rigid body's `pitch` and `inertia` are the TOML `pitch` table's fields.
            let (kind, path) = match (section, name.as_str()) {
                (Section::Rigid, "pitch") => (
                    field_kind(Section::Pitch, "length"),
                    format!("bodies.{}.pitch.length", b.name),
                ),
                (Section::Rigid, "inertia") => (
                    field_kind(Section::Pitch, "inertia"),
                    format!("bodies.{}.pitch.inertia", b.name),
                ),
                _ => (
                    field_kind(section, &name),
                    format!("bodies.{}.{name}", b.name),
                ),
            };
            match kind {
                Some(kind) => self.value(&path, kind, &f.value),
                None => self.no_unit(&path, section, &name, &f.value),
            }
        }
    }

    /// Lining statement `i`.
    fn lining(&mut self, l: &LiningDecl, i: usize) {
        for f in &l.fields {
            let name = f.name.to_string();
            let path = format!("linings[{i}].{name}");
            match field_kind(Section::Lining, &name) {
                Some(kind) => self.value(&path, kind, &f.value),
                None => self.no_unit(&path, Section::Lining, &name, &f.value),
            }
        }
    }

    /// Spring statement `i`.
    fn spring(&mut self, s: &SpringDecl, i: usize) {
        let at = |field: &str| format!("springs[{i}].{field}");
        // Positions after `b` are `at_b` only when `a` has its own.
        let b_field = if s.at_a.is_some() { "at_b" } else { "at" };
        for (v, field, kind) in [
            (s.at_a.as_ref(), "at", FieldKind::Length),
            (s.at_b.as_ref(), b_field, FieldKind::Length),
            (Some(&s.stiffness), "stiffness", FieldKind::SpringStiffness),
            (s.damping.as_ref(), "damping", FieldKind::Dashpot),
        ] {
            if let Some(v) = v {
                self.value(&at(field), kind, v);
            }
        }
    }

    fn error(&mut self, tokens: &dyn ToTokens, message: String) {
        self.errors.push(syn::Error::new_spanned(tokens, message));
        self.ok = false;
    }

    /// One field value: a quantity checked, a parameter use recorded, a list element-wise.
    fn value(&mut self, path: &str, kind: FieldKind, v: &Val) {
        match v {
            Val::Num(n) => match &n.unit {
                Some(Ok(d)) => {
                    if let Err(m) = kind.check(*d) {
                        self.error(&n.tokens, format!("{path}: {m}"));
                    }
                }
                Some(Err(m)) => self.error(&n.tokens, format!("{path}: {m}")),
                None => {}
            },
            Val::Ident(name) => {
                if let Err(m) = self.params.use_at(&name.to_string(), kind, path) {
                    self.error(name, format!("{path}: {m}"));
                }
            }
            Val::List(items, _) => {
                for (i, item) in items.iter().enumerate() {
                    self.value(&format!("{path}[{i}]"), kind, item);
                }
            }
            Val::Side(..) | Val::Bool(..) => {}
        }
    }

    /// A known field that holds no quantity (`functions`, `side`, ...) given a unit.
    fn no_unit(&mut self, path: &str, section: Section, name: &str, v: &Val) {
        let known = units::fields(section).iter().any(|(f, _)| *f == name);
        match v {
            Val::Num(n) if known && n.unit.is_some() => {
                self.error(
                    &n.tokens,
                    format!("{path}: takes a plain number, not a unit"),
                );
            }
            Val::List(items, _) => {
                for item in items {
                    self.no_unit(path, section, name, item);
                }
            }
            _ => {}
        }
    }
}
