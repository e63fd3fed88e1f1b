//! Stage 3b, name the struct: one public field per runtime coefficient of the checked spec, and
//! the check that no two coefficients want the same field name (before integration, so that a
//! collision costs no integrals).
//!
//! Names come from the typed coefficient ids, never from parsing the rendered paths:
//! `Param(mu)` -> `mu`, `bodies.disc.ei` -> `disc_ei`, a pad's single lining -> `outer_lining_*`
//! (else `lining<i>_*`), springs -> `<a>_<b>_stiffness[_k]`, an all-literal spring array -> one
//! `[f64; N]` field, global damping -> `damping_alpha`, `damping_beta`.

use crate::errors::Errors;
use crate::lower::Lowered;
use model_core::__private::check::{CheckedSpec, Coefficient, Site};
use model_core::__private::{Field, Owner};
use model_core::spec::{Spec, Spring, Value};
use model_core::CoefficientId;
use proc_macro2::{Ident, Span};
use std::collections::HashMap;

/// One field of the generated struct.
pub struct StructField {
    /// Field name.
    pub ident: Ident,
    /// Array length for a spring array of literals, `None` for a plain `f64`.
    pub array: Option<usize>,
    /// Declared value(s).
    pub defaults: Vec<f64>,
    /// Doc comment.
    pub doc: String,
}

/// Where a coefficient lives in the struct: the field and, for arrays, the index.
pub struct Access {
    /// Index into the field list.
    pub field: usize,
    /// Array index.
    pub index: Option<usize>,
}

/// The struct's fields, and where each coefficient (in coefficient order) lives.
pub struct Fields {
    /// Fields in declaration order.
    pub fields: Vec<StructField>,
    /// One per coefficient.
    pub access: Vec<Access>,
}

/// Names every coefficient's field; a name that is not an identifier or that two coefficients
/// share is an error on the parameter (or the model name) that causes it.
pub fn name_fields(c: &CheckedSpec, lowered: &Lowered, errors: &mut Errors) -> Option<Fields> {
    let spec = c.spec();
    let bases = Bases::new(spec);
    let mut b = Builder {
        lowered,
        errors,
        fields: Vec::new(),
        access: Vec::new(),
        arrays: HashMap::new(),
        ok: true,
    };
    for coef in c.coefficients() {
        b.coefficient(spec, &bases, coef);
    }
    let unique = unique(&b.fields, spec, lowered, b.errors);
    (b.ok && unique).then_some(Fields {
        fields: b.fields,
        access: b.access,
    })
}

/// The name stems that depend on the rest of the spec: a lining's by its pad, a spring's by the
/// bodies it joins.
struct Bases<'s> {
    spec: &'s Spec,
    /// Linings per pad.
    pads: HashMap<&'s str, usize>,
    /// Springs per pair of bodies.
    pairs: HashMap<(&'s str, &'s str), usize>,
    /// Rank of each spring among those joining the same two bodies (1-based).
    rank: Vec<usize>,
}

impl<'s> Bases<'s> {
    fn new(spec: &'s Spec) -> Self {
        let mut pads = HashMap::new();
        for l in &spec.linings {
            *pads.entry(l.pad.as_str()).or_insert(0usize) += 1;
        }
        let mut pairs: HashMap<(&str, &str), usize> = HashMap::new();
        let rank = spec
            .springs
            .iter()
            .map(|s| {
                let n = pairs.entry((s.a.as_str(), s.b.as_str())).or_insert(0);
                *n += 1;
                *n
            })
            .collect();
        Bases {
            spec,
            pads,
            pairs,
            rank,
        }
    }

    /// `<pad>_lining` for a pad's only lining, else `lining<i>`.
    fn lining(&self, i: usize) -> String {
        let pad = &self.spec.linings[i].pad;
        if self.pads.get(pad.as_str()) == Some(&1) {
            format!("{pad}_lining")
        } else {
            format!("lining{i}")
        }
    }

    /// `<a>_<b>_<what>`, ranked `_<k>` when several springs join `a` and `b`.
    fn spring(&self, i: usize, what: &str) -> String {
        let s = &self.spec.springs[i];
        if self.pairs.get(&(s.a.as_str(), s.b.as_str())) == Some(&1) {
            format!("{}_{}_{what}", s.a, s.b)
        } else {
            format!("{}_{}_{what}_{}", s.a, s.b, self.rank[i])
        }
    }
}

/// The struct's fields as they are made, one coefficient at a time.
struct Builder<'a, 'e> {
    lowered: &'a Lowered,
    errors: &'e mut Errors,
    fields: Vec<StructField>,
    access: Vec<Access>,
    /// Array fields already made, by (spring, field kind).
    arrays: HashMap<(usize, Field), usize>,
    ok: bool,
}

impl Builder<'_, '_> {
    /// `name` as a field identifier, or an error on the model name.
    fn ident(&mut self, name: &str) -> Option<Ident> {
        match syn::parse_str::<Ident>(name) {
            Ok(i) => Some(Ident::new(&i.to_string(), Span::call_site())),
            Err(_) => {
                self.ok = false;
                self.errors.push(syn::Error::new_spanned(
                    self.lowered.spans.locate(Site::Bodies),
                    format!("the runtime coefficient field `{name}` is not a Rust identifier; rename the body or parameter"),
                ));
                None
            }
        }
    }

    /// A plain `f64` field of its own for the coefficient being named.
    fn plain(&mut self, name: &str, doc: String, value: f64) {
        let Some(ident) = self.ident(name) else {
            return;
        };
        self.access.push(Access {
            field: self.fields.len(),
            index: None,
        });
        self.fields.push(StructField {
            ident,
            array: None,
            defaults: vec![value],
            doc,
        });
    }

    fn coefficient(&mut self, spec: &Spec, bases: &Bases, coef: &Coefficient) {
        let doc = format!("`{}` (declared `{}`).", coef.name, coef.value);
        let (owner, field) = match coef.id {
            CoefficientId::Param(_) => {
                let doc = format!("Parameter `{}` (declared `{}`).", coef.name, coef.value);
                return self.plain(&coef.name, doc, coef.value);
            }
            CoefficientId::Field { owner, field } => (owner, field),
        };
        let name = match owner {
            Owner::Global => format!("damping_{}", field.as_str()),
            Owner::Body(b) => {
                let f = match field {
                    Field::PitchInertia => "inertia",
                    f => f.as_str(),
                };
                format!("{}_{f}", spec.bodies[b].name)
            }
            Owner::Lining(i) => format!("{}_{}", bases.lining(i), field.as_str()),
            Owner::Spring { spring, position } => {
                return self.spring(bases, (spring, position), field, doc, coef.value)
            }
        };
        self.plain(&name, doc, coef.value);
    }

    /// Entry `position` of spring statement `spring`'s `field` list: one array field for a
    /// list of literals, else a plain field (numbered when the list has several entries).
    fn spring(
        &mut self,
        bases: &Bases,
        (spring, position): (usize, usize),
        field: Field,
        doc: String,
        value: f64,
    ) {
        let s = &bases.spec.springs[spring];
        let list = match field {
            Field::Damping => s.damping.as_deref().unwrap_or_default(),
            _ => &s.stiffness,
        };
        let base = bases.spring(spring, field.as_str());
        let literals: Option<Vec<f64>> = list
            .iter()
            .map(|v| match v {
                Value::Num(x) => Some(*x),
                Value::Param(_) => None,
            })
            .collect();
        match literals {
            Some(defaults) if defaults.len() > 1 => {
                let k = match self.arrays.get(&(spring, field)) {
                    Some(&k) => k,
                    None => {
                        let Some(ident) = self.ident(&base) else {
                            return;
                        };
                        self.array(ident, s, (spring, field), defaults)
                    }
                };
                self.access.push(Access {
                    field: k,
                    index: Some(position),
                });
            }
            _ if list.len() == 1 => self.plain(&base, doc, value),
            _ => self.plain(&format!("{base}_{position}"), doc, value),
        }
    }

    /// The `[f64; N]` field of an all-literal spring list; its index among the fields.
    fn array(
        &mut self,
        ident: Ident,
        s: &Spring,
        (spring, field): (usize, Field),
        defaults: Vec<f64>,
    ) -> usize {
        let shown: Vec<String> = defaults.iter().map(|x| format!("{x}")).collect();
        self.fields.push(StructField {
            ident,
            array: Some(defaults.len()),
            doc: format!(
                "`springs[{spring}].{}` ({} -- {}, one per position; declared `[{}]`).",
                field.as_str(),
                s.a,
                s.b,
                shown.join(", ")
            ),
            defaults,
        });
        self.arrays.insert((spring, field), self.fields.len() - 1);
        self.fields.len() - 1
    }
}

/// Whether every field name is distinct; each repeat is an error on the parameter of that name
/// (or the model name).
fn unique(fields: &[StructField], spec: &Spec, lowered: &Lowered, errors: &mut Errors) -> bool {
    let mut ok = true;
    let mut seen: HashMap<String, usize> = HashMap::new();
    for (k, f) in fields.iter().enumerate() {
        if seen.insert(f.ident.to_string(), k).is_some() {
            ok = false;
            let site = spec
                .params
                .iter()
                .position(|p| f.ident == p.name)
                .map_or(Site::Bodies, |i| Site::Coefficient(CoefficientId::Param(i)));
            errors.push(syn::Error::new_spanned(
                lowered.spans.locate(site),
                format!(
                    "two runtime coefficients would both be the field `{}` of the generated struct; rename the parameter or the body",
                    f.ident
                ),
            ));
        }
    }
    ok
}
