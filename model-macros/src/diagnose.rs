//! Stage 3, check: model-core's validation, each problem turned into a compile error on the
//! token its site came from.

use crate::errors::Errors;
use crate::lower::Lowered;
use model_core::__private::check::{self, CheckedSpec, Site};
use model_core::__private::value_fields;
use model_core::spec::Value;
use model_core::CoefficientId;
use std::collections::{HashMap, HashSet};

/// Validates the lowered spec; each problem becomes an error on its site's tokens, message
/// `path: what is wrong, got value`.
pub fn check(lowered: &Lowered, errors: &mut Errors) -> Option<CheckedSpec> {
    let problems = match check::check(&lowered.spec) {
        Ok(c) => return Some(c),
        Err(problems) => problems.0,
    };
    let spec = &lowered.spec;
    // The parameter (its index) behind each coefficient field that names one.
    let via: HashMap<CoefficientId, usize> = value_fields(spec)
        .into_iter()
        .filter_map(|(owner, field, v)| match v {
            Value::Param(name) => spec
                .params
                .iter()
                .position(|q| q.name == name)
                .map(|i| (CoefficientId::Field { owner, field }, i)),
            Value::Num(_) => None,
        })
        .collect();
    let reported: HashSet<Site> = problems.iter().map(|q| q.site).collect();
    let mut noted: Vec<usize> = Vec::new();
    for p in &problems {
        errors.push(syn::Error::new_spanned(
            lowered.spans.locate(p.site),
            format!("{}: {}", p.path, p.message),
        ));
        // A bad value that came through a parameter: point at its declaration too.
        let Site::Coefficient(id) = p.site else {
            continue;
        };
        let Some(&i) = via.get(&id) else {
            continue;
        };
        let declared = Site::Coefficient(CoefficientId::Param(i));
        if !reported.contains(&declared) && !noted.contains(&i) {
            noted.push(i);
            errors.push(syn::Error::new_spanned(
                lowered.spans.locate(declared),
                format!(
                    "{}: declared here, used by {} ({})",
                    declared.render(spec),
                    p.path,
                    p.message
                ),
            ));
        }
    }
    None
}
