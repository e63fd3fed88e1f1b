//! The statements that join bodies (`lining`, `spring`) and the global `damping`.

use super::reader::Fields;
use super::spans::Statement;
use super::Cx;
use crate::ast::{DampingDecl, LiningDecl, SpringDecl, Val};
use model_core::__private::check::{LiningField, Site, SpringField};
use model_core::__private::{Field, Owner};
use model_core::spec::{Damping, Lining, MomentForm, Rotation, Spring, Value};
use model_core::CoefficientId;
use quote::ToTokens;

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

impl Cx<'_> {
    pub(super) fn lining(&mut self, l: &LiningDecl, i: usize) -> Lining {
        let mut whole = l.keyword.to_token_stream();
        l.disc.to_tokens(&mut whole);
        l.pad.to_tokens(&mut whole);
        let at = |f| Site::LiningField(i, f);
        self.spans
            .insert(at(LiningField::Disc), l.disc.to_token_stream());
        self.spans
            .insert(at(LiningField::Pad), l.pad.to_token_stream());
        self.spans.insert(Site::Lining(i), whole.clone());
        let mut f = Fields::new(
            format!("lining {} ~ {}", l.disc, l.pad),
            whole,
            format!("linings[{i}]"),
            Statement::Lining(i),
            &l.fields,
        );
        let stiffness = f.value(self, "stiffness", None, "lining stiffness k_l, N/m/m");
        let friction = f.value(self, "friction", None, "friction coefficient mu");
        let preload = f.value(self, "preload", None, "preload per length N0, N/m");
        let span = self.span(&mut f, i);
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

    /// A lining's `span: [x0, x1]`, each end's tokens recorded.
    fn span(&mut self, f: &mut Fields, i: usize) -> Option<[f64; 2]> {
        match f.take(self, "span") {
            Some(Val::List(items, _)) if items.len() == 2 => {
                let mut out = [0.0; 2];
                for (k, it) in items.iter().enumerate() {
                    match it {
                        Val::Num(n) => {
                            self.spans.insert(
                                Site::LiningField(i, LiningField::SpanEnd(k)),
                                n.tokens.clone(),
                            );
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
        }
    }

    pub(super) fn damping(&mut self, d: &DampingDecl) -> Damping {
        self.spans
            .insert(Site::Damping, d.keyword.to_token_stream());
        let mut f = Fields::new(
            "damping".to_string(),
            d.keyword.to_token_stream(),
            "damping".to_string(),
            Statement::Damping,
            &d.fields,
        );
        let alpha = f.value(self, "alpha", Some(0.0), "Rayleigh mass factor alpha, 1/s");
        let beta = f.value(self, "beta", Some(0.0), "Rayleigh stiffness factor beta, s");
        f.finish(self, &DAMPING_FIELDS);
        Damping { alpha, beta }
    }

    pub(super) fn spring(&mut self, s: &SpringDecl, i: usize) -> Spring {
        let mut whole = s.keyword.to_token_stream();
        s.a.to_tokens(&mut whole);
        s.b.to_tokens(&mut whole);
        let at = |f| Site::SpringField(i, f);
        self.spans.insert(at(SpringField::A), s.a.to_token_stream());
        self.spans.insert(at(SpringField::B), s.b.to_token_stream());
        self.spans.insert(Site::Spring(i), whole);
        let on_a = |j| at(SpringField::AtIndex(j));
        let (at_a, at_b) = match (&s.at_a, &s.at_b) {
            (Some(a), Some(b)) => (
                self.positions(a, &format!("springs[{i}].at"), at(SpringField::At), &on_a),
                Some(self.positions(
                    b,
                    &format!("springs[{i}].at_b"),
                    at(SpringField::AtB),
                    &|j| at(SpringField::AtBIndex(j)),
                )),
            ),
            (Some(a), None) | (None, Some(a)) => (
                self.positions(a, &format!("springs[{i}].at"), at(SpringField::At), &on_a),
                None,
            ),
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
        let coefficient = |field| {
            move |position| {
                let owner = Owner::Spring {
                    spring: i,
                    position,
                };
                Site::Coefficient(CoefficientId::Field { owner, field })
            }
        };
        let stiffness = self.values(
            &s.stiffness,
            &format!("springs[{i}].stiffness"),
            at(SpringField::Stiffness),
            &coefficient(Field::Stiffness),
            "a stiffness, N/m",
        );
        let damping = s.damping.as_ref().map(|d| {
            self.values(
                d,
                &format!("springs[{i}].damping"),
                at(SpringField::Damping),
                &coefficient(Field::Damping),
                "a dashpot, N s/m",
            )
        });
        Spring {
            a: s.a.to_string(),
            b: s.b.to_string(),
            at: at_a,
            at_b,
            stiffness,
            damping,
        }
    }

    /// One runtime value or a list of them (a spring array's stiffness or damping), at `path`
    /// (its text and its site) with `item`'s site for each entry.
    fn values(
        &mut self,
        v: &Val,
        path: &str,
        site: Site,
        item: &dyn Fn(usize) -> Site,
        what: &str,
    ) -> Vec<Value> {
        self.spans.insert(site, v.tokens());
        let items = match v {
            Val::List(items, _) => items.clone(),
            v => vec![v.clone()],
        };
        let mut out = Vec::new();
        for (j, v) in items.iter().enumerate() {
            self.spans.insert(item(j), v.tokens());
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

    /// Spring positions, one or a list, at `path` (text and site) with `item`'s site for each.
    fn positions(
        &mut self,
        v: &Val,
        path: &str,
        site: Site,
        item: &dyn Fn(usize) -> Site,
    ) -> Vec<f64> {
        self.spans.insert(site, v.tokens());
        let items = match v {
            Val::List(items, _) => items.clone(),
            v => vec![v.clone()],
        };
        let mut out = Vec::new();
        for (j, it) in items.iter().enumerate() {
            self.spans.insert(item(j), it.tokens());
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
