//! Stage 3, check: model-core's validation, each problem turned into a compile error on the
//! token it came from.

use crate::errors::Errors;
use crate::lower::Lowered;
use model_core::__private::value_fields;
use model_core::check::{self, CheckedSpec};
use model_core::spec::Value;
use model_core::CoefficientId;
use std::collections::HashMap;

/// Validates the lowered spec; each problem becomes an error on its field's tokens, message
/// `path: what is wrong, got value`.
pub fn check(lowered: &Lowered, errors: &mut Errors) -> Option<CheckedSpec> {
    match check::check(&lowered.spec) {
        Ok(c) => Some(c),
        Err(problems) => {
            let spec = &lowered.spec;
            // The parameter behind each field path that names one.
            let via: HashMap<String, String> = value_fields(spec)
                .into_iter()
                .filter_map(|(owner, field, v)| match v {
                    Value::Param(name) => {
                        Some((CoefficientId::Field { owner, field }.render(spec), name))
                    }
                    Value::Num(_) => None,
                })
                .collect();
            let reported: std::collections::HashSet<&str> =
                problems.0.iter().map(|q| q.path.as_str()).collect();
            let mut noted: Vec<&str> = Vec::new();
            for p in &problems.0 {
                errors.push(syn::Error::new_spanned(
                    lowered.spans.locate(&p.path),
                    format!("{}: {}", p.path, p.message),
                ));
                // A bad value that came through a parameter: point at its declaration too.
                if let Some(name) = via.get(&p.path) {
                    let declared = format!("params.{name}");
                    let known = spec.params.iter().any(|q| &q.name == name);
                    if known
                        && !reported.contains(declared.as_str())
                        && !noted.contains(&name.as_str())
                    {
                        noted.push(name);
                        errors.push(syn::Error::new_spanned(
                            lowered.spans.locate(&declared),
                            format!(
                                "{declared}: declared here, used by {} ({})",
                                p.path, p.message
                            ),
                        ));
                    }
                }
            }
            None
        }
    }
}
