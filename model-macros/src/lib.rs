#![doc = include_str!("../GRAMMAR.md")]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod ast;
mod diagnose;
mod emit;
mod errors;
mod fields;
mod lower;
mod quantity;
mod units;
mod variant;

use model_core::__private::{bake, Method, Plan};
use proc_macro2::TokenStream;

/// Declares a brake model; see the crate docs for the grammar.
#[proc_macro]
pub fn brake_model(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    expand(input.into()).into()
}

/// The whole pipeline on `proc_macro2` tokens: parse, lower, check, name the fields, integrate,
/// emit. Every problem becomes a `compile_error!` on its token; all of a model's problems come
/// out together.
fn expand(input: TokenStream) -> TokenStream {
    match try_expand(input) {
        Ok(t) => t,
        Err(e) => e.to_compile_error(),
    }
}

fn try_expand(input: TokenStream) -> syn::Result<TokenStream> {
    let decl: ast::ModelDecl = syn::parse2(input)?;
    let mut errors = errors::Errors::default();
    // Unit mistakes first: a quantity of the wrong dimension would bring follow-on problems.
    if !units::check(&decl, &mut errors) {
        return Err(errors.into_error(syn::Error::new_spanned(&decl.name, "unit errors")));
    }
    let (lowered, files) = match &decl.base {
        None => (lower::lower(&decl, &mut errors), Vec::new()),
        Some(base) => match variant::lower(&decl, base, &mut errors) {
            Some(b) => (b.lowered, b.files),
            None => return Err(errors.into_error(syn::Error::new(base.span(), "invalid base"))),
        },
    };
    // A stage that returns nothing has said why; the fallback only guards that promise.
    let failed = || syn::Error::new_spanned(&decl.name, "brake_model!: the model is invalid");
    if !lowered.complete {
        return Err(errors.into_error(failed()));
    }
    let checked = diagnose::check(&lowered, &mut errors);
    let fields = checked
        .as_ref()
        .and_then(|c| fields::name_fields(c, &lowered, &mut errors));
    let (Some(checked), Some(fields)) = (checked, fields) else {
        return Err(errors.into_error(failed()));
    };
    errors.into_result()?;
    // Exact integrals on the shared plan: the same engine data the runtime road builds by
    // quadrature.
    let baked = bake(&checked, &Plan::new(&checked), Method::Exact);
    let mut out = emit::emit(&lowered, &checked, &fields, &baked);
    out.extend(variant::tracking(&files));
    Ok(out)
}

#[cfg(test)]
mod tests;
