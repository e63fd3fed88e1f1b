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
use model_core::__private::{Field, Owner};
use model_core::check::CheckedSpec;
use model_core::spec::Value;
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
    let mut pads = HashMap::new();
    for l in &spec.linings {
        *pads.entry(l.pad.as_str()).or_insert(0usize) += 1;
    }
    let lining_base = |i: usize| {
        let pad = &spec.linings[i].pad;
        if pads.get(pad.as_str()) == Some(&1) {
            format!("{pad}_lining")
        } else {
            format!("lining{i}")
        }
    };
    // Rank of each spring among those joining the same two bodies (1-based), and their count.
    let mut pairs: HashMap<(&str, &str), usize> = HashMap::new();
    let rank: Vec<usize> = spec
        .springs
        .iter()
        .map(|s| {
            let n = pairs.entry((s.a.as_str(), s.b.as_str())).or_insert(0);
            *n += 1;
            *n
        })
        .collect();
    let spring_base = |i: usize, what: &str| {
        let s = &spec.springs[i];
        if pairs.get(&(s.a.as_str(), s.b.as_str())) == Some(&1) {
            format!("{}_{}_{what}", s.a, s.b)
        } else {
            format!("{}_{}_{what}_{}", s.a, s.b, rank[i])
        }
    };
    let mut fields: Vec<StructField> = Vec::new();
    let mut access = Vec::new();
    // Array fields already made, by (spring, field kind).
    let mut arrays: HashMap<(usize, Field), usize> = HashMap::new();
    let mut ok = true;
    let mut ident = |name: &str, errors: &mut Errors| match syn::parse_str::<Ident>(name) {
        Ok(i) => Some(Ident::new(&i.to_string(), Span::call_site())),
        Err(_) => {
            ok = false;
            errors.push(syn::Error::new_spanned(
                lowered.spans.locate("bodies"),
                format!("the runtime coefficient field `{name}` is not a Rust identifier; rename the body or parameter"),
            ));
            None
        }
    };
    for coef in c.coefficients() {
        let doc = format!("`{}` (declared `{}`).", coef.name, coef.value);
        let plain = |ident: Ident, doc: String| StructField {
            ident,
            array: None,
            defaults: vec![coef.value],
            doc,
        };
        match coef.id {
            CoefficientId::Param(_) => {
                let Some(id) = ident(&coef.name, errors) else {
                    continue;
                };
                access.push(Access {
                    field: fields.len(),
                    index: None,
                });
                fields.push(plain(
                    id,
                    format!("Parameter `{}` (declared `{}`).", coef.name, coef.value),
                ));
            }
            CoefficientId::Field { owner, field } => {
                let name = match owner {
                    Owner::Global => format!("damping_{}", field.as_str()),
                    Owner::Body(b) => {
                        let f = match field {
                            Field::PitchInertia => "inertia",
                            f => f.as_str(),
                        };
                        format!("{}_{f}", spec.bodies[b].name)
                    }
                    Owner::Lining(i) => format!("{}_{}", lining_base(i), field.as_str()),
                    Owner::Spring { spring, position } => {
                        let s = &spec.springs[spring];
                        let list = match field {
                            Field::Damping => s.damping.as_deref().unwrap_or_default(),
                            _ => &s.stiffness,
                        };
                        let base = spring_base(spring, field.as_str());
                        let literals: Option<Vec<f64>> = list
                            .iter()
                            .map(|v| match v {
                                Value::Num(x) => Some(*x),
                                Value::Param(_) => None,
                            })
                            .collect();
                        match literals {
                            Some(defaults) if defaults.len() > 1 => {
                                let k = match arrays.get(&(spring, field)) {
                                    Some(&k) => k,
                                    None => {
                                        let Some(id) = ident(&base, errors) else {
                                            continue;
                                        };
                                        let shown: Vec<String> =
                                            defaults.iter().map(|x| format!("{x}")).collect();
                                        fields.push(StructField {
                                            ident: id,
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
                                        arrays.insert((spring, field), fields.len() - 1);
                                        fields.len() - 1
                                    }
                                };
                                access.push(Access {
                                    field: k,
                                    index: Some(position),
                                });
                                continue;
                            }
                            _ if list.len() == 1 => base,
                            _ => format!("{base}_{position}"),
                        }
                    }
                };
                let Some(id) = ident(&name, errors) else {
                    continue;
                };
                access.push(Access {
                    field: fields.len(),
                    index: None,
                });
                fields.push(plain(id, doc));
            }
        }
    }
    let mut seen: HashMap<String, usize> = HashMap::new();
    for (k, f) in fields.iter().enumerate() {
        if seen.insert(f.ident.to_string(), k).is_some() {
            ok = false;
            let at = spec
                .params
                .iter()
                .find(|p| f.ident == p.name)
                .map(|p| lowered.spans.locate(&format!("params.{}", p.name)))
                .unwrap_or_else(|| lowered.spans.locate("bodies"));
            errors.push(syn::Error::new_spanned(
                at,
                format!(
                    "two runtime coefficients would both be the field `{}` of the generated struct; rename the parameter or the body",
                    f.ident
                ),
            ));
        }
    }
    ok.then_some(Fields { fields, access })
}
