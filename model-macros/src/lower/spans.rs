//! Where each part of a declaration came from: the tokens of every [`Site`] the lowering saw, so
//! that a problem keyed by a site becomes an error on the user's own tokens.

use model_core::__private::check::{BodyField, LiningField, Site, SpringField};
use model_core::__private::{Field, Owner};
use model_core::CoefficientId;
use proc_macro2::TokenStream;
use std::collections::HashMap;

/// Site -> tokens (the first tokens recorded for a site win).
pub struct Spans {
    map: HashMap<Site, TokenStream>,
    fallback: TokenStream,
}

impl Spans {
    /// An empty table whose sites without tokens fall back to `fallback` (the model's name).
    pub(crate) fn new(fallback: TokenStream) -> Self {
        Spans {
            map: HashMap::new(),
            fallback,
        }
    }

    pub(crate) fn insert(&mut self, site: Site, tokens: TokenStream) {
        self.map.entry(site).or_insert(tokens);
    }

    /// The tokens of `site`, or of its closest recorded enclosing site
    /// (`bodies.pad.pitch.length` -> `bodies.pad.pitch` -> `bodies.pad` -> `bodies`).
    pub fn locate(&self, site: Site) -> &TokenStream {
        let mut s = Some(site);
        // Each step goes one level out and sites are at most four deep.
        while let Some(here) = s {
            if let Some(t) = self.map.get(&here) {
                return t;
            }
            s = here.parent();
        }
        &self.fallback
    }
}

/// The statement a field is written in, for naming the field's site.
#[derive(Clone, Copy)]
pub enum Statement {
    /// Parameter `i`.
    Param(usize),
    /// Body `i`.
    Body(usize),
    /// Lining `i`.
    Lining(usize),
    /// Spring statement `i`.
    Spring(usize),
    /// The global damping.
    Damping,
}

/// The coefficient fields by the name they are written with.
const COEFFICIENT_FIELDS: [Field; 13] = [
    Field::Ei,
    Field::Mass,
    Field::Thickness,
    Field::Foundation,
    Field::Offset,
    Field::Stiffness,
    Field::Friction,
    Field::Preload,
    Field::DampingRatio,
    Field::LossFactor,
    Field::Damping,
    Field::Alpha,
    Field::Beta,
];

impl Statement {
    /// The site of the field written `name` in this statement (or, on the variant road, its
    /// TOML key); `None` for a field no problem can be about (`side`, `form`, `kind`, ...).
    pub fn site(self, name: &str) -> Option<Site> {
        let field = |owner| {
            let field = match name {
                "inertia" => Field::PitchInertia,
                _ => *COEFFICIENT_FIELDS.iter().find(|f| f.as_str() == name)?,
            };
            Some(Site::Coefficient(CoefficientId::Field { owner, field }))
        };
        match self {
            Statement::Param(i) => {
                (name == "value").then_some(Site::Coefficient(CoefficientId::Param(i)))
            }
            Statement::Body(i) => {
                let fixed = match name {
                    "length" => BodyField::Length,
                    "centre" => BodyField::Centre,
                    "functions" => BodyField::Functions,
                    "pitch" => BodyField::Pitch,
                    _ => return field(Owner::Body(i)),
                };
                Some(Site::BodyField(i, fixed))
            }
            Statement::Lining(i) => match name {
                "span" => Some(Site::LiningField(i, LiningField::Span)),
                _ => field(Owner::Lining(i)),
            },
            Statement::Spring(i) => {
                let list = match name {
                    "at" => SpringField::At,
                    "at_b" => SpringField::AtB,
                    "stiffness" => SpringField::Stiffness,
                    "damping" => SpringField::Damping,
                    _ => return None,
                };
                Some(Site::SpringField(i, list))
            }
            Statement::Damping => field(Owner::Global),
        }
    }
}
