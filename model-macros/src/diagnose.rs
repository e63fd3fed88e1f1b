//! Stage 3, check: model-core's validation, each problem turned into a compile error on the
//! token it came from, all of them combined into one [`syn::Error`].

use crate::lower::Lowered;
use model_core::check::{self, CheckedSpec};
use model_core::spec::Value;

/// Compile errors collected across stages.
#[derive(Default)]
pub struct Errors(Option<syn::Error>);

impl Errors {
    /// Adds an error.
    pub fn push(&mut self, e: syn::Error) {
        match &mut self.0 {
            Some(all) => all.combine(e),
            None => self.0 = Some(e),
        }
    }

    /// `Err` with every error so far, if there is any.
    pub fn into_result(self) -> syn::Result<()> {
        match self.0 {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

/// Validates the lowered spec; each problem becomes an error on its field's tokens, message
/// `path: what is wrong, got value`.
pub fn check(lowered: &Lowered, errors: &mut Errors) -> Option<CheckedSpec> {
    match check::check(&lowered.spec) {
        Ok(c) => Some(c),
        Err(problems) => {
            let fields = check::value_fields(&lowered.spec);
            let mut noted: Vec<&str> = Vec::new();
            for p in &problems.0 {
                errors.push(syn::Error::new_spanned(
                    lowered.spans.locate(&p.path),
                    format!("{}: {}", p.path, p.message),
                ));
                // A bad value that came through a parameter: point at its declaration too.
                let via = fields.iter().find_map(|(path, v)| match v {
                    Value::Param(name) if *path == p.path => Some(name.as_str()),
                    _ => None,
                });
                if let Some(name) = via {
                    let declared = format!("params.{name}");
                    let known = lowered.spec.params.iter().any(|q| q.name == name);
                    let reported = problems.0.iter().any(|q| q.path == declared);
                    if known && !reported && !noted.contains(&name) {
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
