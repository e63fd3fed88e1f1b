//! The body statements: `disc`, `pad` and `rigid`, each field read by name.

use super::reader::Fields;
use super::spans::Statement;
use super::Cx;
use crate::ast::{BodyDecl, Val};
use model_core::__private::check::{BodyField, Site};
use model_core::spec::{Body, BodyKind, Disc, Pad, Pitch, Rigid, Side};
use quote::ToTokens;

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
const ZETA: &str = "modal damping ratio zeta";
const ETA: &str = "structural loss factor eta";
const EI: &str = "bending stiffness EI, N m^2";
const MASS_PER_LENGTH: &str = "mass per length, kg/m";

impl Cx<'_> {
    /// Body statement `index`: its name and whole statement recorded, then its kind's fields.
    pub(super) fn body(&mut self, b: &BodyDecl, index: usize) -> Body {
        let name = b.name.to_string();
        let mut whole = b.kind.to_token_stream();
        b.name.to_tokens(&mut whole);
        self.spans
            .insert(Site::BodyName(index), b.name.to_token_stream());
        self.spans.insert(Site::Body(index), whole);
        self.spans
            .insert(Site::BodyNamed(index), b.name.to_token_stream());
        let kind = b.kind.to_string();
        let mut f = Fields::new(
            format!("{kind} `{name}`"),
            b.name.to_token_stream(),
            format!("bodies.{name}"),
            Statement::Body(index),
            &b.fields,
        );
        let kind = match kind.as_str() {
            "disc" => BodyKind::Disc(self.disc(&mut f)),
            "pad" => BodyKind::Pad(self.pad(&mut f)),
            _ => BodyKind::Rigid(self.rigid(&mut f, index, &name)),
        };
        f.finish(
            self,
            match &kind {
                BodyKind::Disc(_) => &DISC_FIELDS,
                BodyKind::Pad(_) => &PAD_FIELDS,
                BodyKind::Rigid(_) => &RIGID_FIELDS,
            },
        );
        Body { name, kind }
    }

    fn disc(&mut self, f: &mut Fields) -> Disc {
        Disc {
            length: f.number(self, "length", None, "circumferential length L, m"),
            ei: f.value(self, "ei", None, EI),
            mass: f.value(self, "mass", None, MASS_PER_LENGTH),
            thickness: f.value(self, "thickness", None, "thickness h, m"),
            foundation: f.value(self, "foundation", Some(0.0), "foundation stiffness, N/m/m"),
            functions: f.count(self, "functions"),
            damping_ratio: f.optional(self, "damping_ratio", ZETA),
            loss_factor: f.optional(self, "loss_factor", ETA),
        }
    }

    fn pad(&mut self, f: &mut Fields) -> Pad {
        Pad {
            side: self.side(f),
            length: f.number(self, "length", None, "pad length l, m"),
            centre: f.number(
                self,
                "centre",
                Some(0.0),
                "circumferential position of the centre, m",
            ),
            ei: f.value(self, "ei", None, EI),
            mass: f.value(self, "mass", None, MASS_PER_LENGTH),
            offset: f.value(self, "offset", None, "friction-surface offset t, m"),
            functions: f.count(self, "functions"),
            damping_ratio: f.optional(self, "damping_ratio", ZETA),
            loss_factor: f.optional(self, "loss_factor", ETA),
        }
    }

    /// A pad's `side`: `+z` or `-z`.
    fn side(&mut self, f: &mut Fields) -> Side {
        match f.take(self, "side") {
            Some(Val::Side(true, _)) => Side::Plus,
            Some(Val::Side(false, _)) => Side::Minus,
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
        }
    }

    fn rigid(&mut self, f: &mut Fields, index: usize, name: &str) -> Rigid {
        let mass = f.value(self, "mass", None, "mass, kg");
        let centre = f.number(self, "centre", Some(0.0), "reference point, m");
        let pitch_len = match f.take(self, "pitch") {
            Some(Val::Num(n)) => {
                self.spans.insert(
                    Site::BodyField(index, BodyField::PitchLength),
                    n.tokens.clone(),
                );
                Some(n.value)
            }
            Some(v) => {
                f.wrong(self, "pitch", v, "the pitch reference length Lp, m");
                None
            }
            None => None,
        };
        // `take` records the inertia's tokens under its coefficient's site.
        let inertia = f.take(self, "inertia").map(|v| {
            let val = f.value_of(self, "inertia", v, "pitch inertia J, kg m^2");
            if pitch_len.is_none() {
                self.errors.push(syn::Error::new_spanned(
                    v.tokens(),
                    format!("rigid `{name}`: `inertia` is the pitch inertia; give `pitch: Lp` too"),
                ));
            }
            val
        });
        Rigid {
            mass,
            pitch: pitch_len.map(|length| Pitch { length, inertia }),
            centre,
        }
    }
}
