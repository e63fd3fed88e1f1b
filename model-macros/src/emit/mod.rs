//! Stage 5, emit: the generated struct, its baked tables and its impls, with `quote`.
//!
//! Shape of the output (kept small for rustc):
//! - [`structure`]: the struct, one `pub f64` field per runtime coefficient (`[f64; N]` for a
//!   spring array of literal values), outside any block so that it is nameable, and `Default`;
//! - [`tables`]: inside `const _: () = { ... };`, the engine's data as `static`s: dense tables,
//!   spring vectors, the term list (model-core's own `BakedTerm` and `Part`), slots, coefficient
//!   ids and rules;
//! - [`impls`]: the inherent API and `model_core::Model`, thin calls into
//!   `model_core::__private` (the one summing loop, spec rebuild and coefficient lookup the
//!   runtime assembler runs too). No function grows with the model; no loop is generated.
//!
//! Everything is emitted in plan order from `Vec`s, so the expansion is deterministic.

mod impls;
mod spec;
mod structure;
mod tables;

use crate::fields::Fields;
use crate::lower::Lowered;
use model_core::__private::check::CheckedSpec;
use model_core::__private::Baked;
use proc_macro2::{Span, TokenStream};
use quote::quote;

/// An `f64` as tokens: shortest round-trip scientific literal, `-` in front when negative.
pub fn lit(v: f64) -> TokenStream {
    let s = format!("{:e}", v.abs());
    let l = syn::LitFloat::new(&s, Span::call_site());
    if v.is_sign_negative() && v != 0.0 {
        quote!(-#l)
    } else {
        quote!(#l)
    }
}

/// The whole expansion.
pub fn emit(lowered: &Lowered, c: &CheckedSpec, fields: &Fields, baked: &Baked) -> TokenStream {
    let name = syn::Ident::new(
        &c.spec().name,
        crate::ast::first_span(
            lowered
                .spans
                .locate(model_core::__private::check::Site::Bodies),
        ),
    );
    let structure = structure::emit(lowered, c, fields, &name);
    let tables = tables::emit(c, baked);
    let impls = impls::emit(c, fields, &name);
    quote! {
        #structure

        // Baked integrals are numbers, not approximations of named constants.
        #[allow(clippy::approx_constant, clippy::excessive_precision)]
        const _: () = {
            #tables
            #impls
        };
    }
}
