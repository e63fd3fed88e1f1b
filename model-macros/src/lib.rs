#![doc = include_str!("../GRAMMAR.md")]

mod ast;
mod diagnose;
mod emit;
mod integrate;
mod lower;

use proc_macro2::TokenStream;

/// Declares a brake model; see the crate docs for the grammar.
#[proc_macro]
pub fn brake_model(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    expand(input.into()).into()
}

/// The whole pipeline on `proc_macro2` tokens: parse, lower, check, integrate, emit. Every
/// problem becomes a `compile_error!` on its token; all of a model's problems come out together.
fn expand(input: TokenStream) -> TokenStream {
    match try_expand(input) {
        Ok(t) => t,
        Err(e) => e.to_compile_error(),
    }
}

fn try_expand(input: TokenStream) -> syn::Result<TokenStream> {
    let decl: ast::ModelDecl = syn::parse2(input)?;
    let mut errors = diagnose::Errors::default();
    let lowered = lower::lower(&decl, &mut errors);
    if !lowered.complete {
        errors.into_result()?;
        unreachable!("an incomplete model always has an error");
    }
    let checked = diagnose::check(&lowered, &mut errors);
    let Some(checked) = checked else {
        errors.into_result()?;
        unreachable!("a failed check always has an error");
    };
    errors.into_result()?;
    let baked = integrate::bake(&checked);
    let mut errors = diagnose::Errors::default();
    let out = emit::emit(&lowered, &checked, &baked, &mut errors);
    errors.into_result()?;
    Ok(out)
}

#[cfg(test)]
mod tests;
