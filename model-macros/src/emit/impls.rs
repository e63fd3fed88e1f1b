//! The generated inherent API and `model_core::Model` impl: thin calls into
//! `model_core::__private` over the baked `static`s (no loop of their own): the groups for
//! every sum, derivative and re-assembly, the term tables for the modal damping ratios.

use super::tables::private;
use crate::fields::Fields;
use model_core::__private::check::CheckedSpec;
use proc_macro2::{Ident, TokenStream};
use quote::quote;

/// The impls (inside the `const _` block, beside the tables).
/// The values every part of the generated code interpolates.
struct Parts {
    bm: TokenStream,
    na: TokenStream,
    mat: TokenStream,
    n: usize,
    nc: usize,
    np: usize,
    coef_names: Vec<String>,
    reads: Vec<TokenStream>,
    writes: Vec<TokenStream>,
    labels: Vec<String>,
    layout: Vec<TokenStream>,
    declared_spec: TokenStream,
    damped: bool,
    modal: bool,
}

/// The impls (inside the `const _` block, beside the tables).
pub fn emit(c: &CheckedSpec, fields: &Fields, name: &Ident) -> TokenStream {
    let p = parts(c, fields);
    let (helpers, inherent, model) = (helpers(&p), inherent(&p, name), model_impl(&p, name));
    quote! {
        #helpers

        #inherent

        #model
    }
}

/// The interpolated values, from the checked spec and the struct's fields.
fn parts(c: &CheckedSpec, fields: &Fields) -> Parts {
    let bm = private();
    let n = c.ndof();
    let nc = c.coefficients().len();
    let np = c.coefficients().iter().filter(|k| k.is_param()).count();
    let na = quote!(#bm::nalgebra);
    let mat = quote!(#na::SMatrix<f64, #n, #n>);
    let coef_names: Vec<String> = c.coefficients().iter().map(|k| k.name.clone()).collect();
    let reads: Vec<TokenStream> = fields
        .access
        .iter()
        .map(|a| {
            let f = &fields.fields[a.field].ident;
            match a.index {
                Some(i) => quote!(self.#f[#i]),
                None => quote!(self.#f),
            }
        })
        .collect();
    let writes: Vec<TokenStream> = reads
        .iter()
        .enumerate()
        .map(|(i, r)| quote!(#i => #r = value,))
        .collect();
    let labels = c.dof_labels();
    let layout: Vec<TokenStream> = c.bodies().iter().map(|b| {
        let (bname, offset, len) = (&b.name, b.offset, b.basis.len());
        let tag = match b.basis {
            model_core::__private::basis::Basis::Cyclic(_) => quote!(Disc),
            model_core::__private::basis::Basis::FreeFree(_) => quote!(Pad),
            model_core::__private::basis::Basis::Rigid(_) => quote!(Rigid),
        };
        quote!(::model_core::__private::model::BodyDofs { name: ::std::string::String::from(#bname), tag: ::model_core::__private::model::BodyTag::#tag, offset: #offset, len: #len })
    }).collect();
    let declared_spec = super::spec::tokens(c.spec());
    let damped = c.spec().declares_damping();
    let modal = c.spec().bodies.iter().enumerate().any(|(i, _)| {
        c.slot(
            model_core::__private::coefficient::Owner::Body(i),
            model_core::__private::coefficient::Field::DampingRatio,
        )
        .is_some()
    });
    Parts {
        bm,
        na,
        mat,
        n,
        nc,
        np,
        coef_names,
        reads,
        writes,
        labels,
        layout,
        declared_spec,
        damped,
        modal,
    }
}

/// The free helper functions: a part through the grouped engine, its derivative, a dense copy.
fn helpers(p: &Parts) -> TokenStream {
    let Parts { bm, na, mat, n, .. } = p;
    quote! {
        /// Writes one part through model-core's grouped engine (the runtime assembler's road).
        fn __bm_sum(values: &[f64], part: #bm::Part) -> #mat {
            let mut m = <#mat>::zeros();
            __BM_GROUPS.write_part(part, values, m.as_mut_slice(), #n);
            if part == #bm::Part::Damping {
                __BM_TABLES.add_modal(values, m.as_mut_slice(), #n);
            }
            m
        }

        /// The exact derivative of one part with respect to coefficient `slot` (engine's).
        fn __bm_derivative(values: &[f64], part: #bm::Part, slot: usize) -> #na::DMatrix<f64> {
            let mut m = #na::DMatrix::zeros(#n, #n);
            __BM_GROUPS.add_part_derivative(part, values, slot, m.as_mut_slice(), #n);
            if part == #bm::Part::Damping {
                __BM_TABLES.add_modal_derivative(values, slot, m.as_mut_slice(), #n);
            }
            m
        }

        fn __bm_dense(m: &#mat) -> #na::DMatrix<f64> {
            #na::DMatrix::from_column_slice(#n, #n, m.as_slice())
        }
    }
}

/// The inherent API on the struct: constants, coefficient access, matrices, re-assembly, spec.
fn inherent(p: &Parts, name: &Ident) -> TokenStream {
    let (access, matrices) = (inherent_access(p), inherent_matrices(p));
    quote! {
        impl #name {
            #access

            #matrices
        }
    }
}

/// The inherent constants (sizes, labels, names) and the coefficient reads and writes.
fn inherent_access(p: &Parts) -> TokenStream {
    let Parts {
        n,
        nc,
        np,
        coef_names,
        reads,
        writes,
        labels,
        damped,
        ..
    } = p;
    quote! {
        /// Number of degrees of freedom.
        pub const NDOF: usize = #n;
        /// Label of every degree of freedom, `body: function`.
        pub const DOF_LABELS: [&'static str; #n] = [#(#labels),*];
        /// Runtime coefficient names, as the runtime road names them: parameters, then
        /// literal fields by path.
        pub const COEFFICIENT_NAMES: [&'static str; #nc] = [#(#coef_names),*];
        /// How many of [`Self::COEFFICIENT_NAMES`] are named parameters (they come first).
        pub const PARAMS: usize = #np;
        /// Whether the declaration has any damping (then `damping_parts` is `Some`).
        pub const DAMPED: bool = #damped;

        /// Current coefficient values, in [`Self::COEFFICIENT_NAMES`] order.
        pub fn coefficient_values(&self) -> [f64; #nc] {
            [#(#reads),*]
        }

        /// Sets coefficient `i` of [`Self::COEFFICIENT_NAMES`] as a field assignment would
        /// (no rule applied; no-op out of range). `Model::set` validates.
        pub fn set_coefficient_at(&mut self, i: usize, value: f64) {
            match i {
                #(#writes)*
                _ => {}
            }
        }
    }
}

/// The inherent matrices, re-assembly and spec, each a call into the grouped engine.
fn inherent_matrices(p: &Parts) -> TokenStream {
    let Parts {
        bm,
        mat,
        n,
        declared_spec,
        modal,
        ..
    } = p;
    quote! {
        /// Mass matrix `M`.
        pub fn mass(&self) -> #mat {
            __bm_sum(&self.coefficient_values(), #bm::Part::Mass)
        }

        /// Stiffness parts `(K0, K_FF, K_LD)` (paper eq. 14).
        pub fn stiffness_parts(&self) -> (#mat, #mat, #mat) {
            let c = self.coefficient_values();
            (
                __bm_sum(&c, #bm::Part::K0),
                __bm_sum(&c, #bm::Part::Kff),
                __bm_sum(&c, #bm::Part::Kld),
            )
        }

        /// Total stiffness `K = K0 + K_FF + K_LD`.
        pub fn stiffness(&self) -> #mat {
            let (k0, kff, kld) = self.stiffness_parts();
            k0 + kff + kld
        }

        /// Viscous damping `C` and imaginary stiffness `K_imag` (zero without damping).
        pub fn damping(&self) -> (#mat, #mat) {
            let c = self.coefficient_values();
            (__bm_sum(&c, #bm::Part::Damping), __bm_sum(&c, #bm::Part::KImag))
        }

        /// Whether a body declares a modal damping ratio (that part of `C` is not in the groups).
        pub const MODAL_DAMPING: bool = #modal;

        /// Fresh re-assembly buffers of this model's size (written by the first `reassemble`).
        pub fn reassembly(&self) -> ::model_core::__private::assembly::Reassembly {
            ::model_core::__private::assembly::Reassembly::new(#n)
        }

        /// `K0`, `K_FF`, `K_LD` into the buffers of `r`, rewriting only the parts whose
        /// groups use a field changed since `r` last saw this model, each over its own
        /// pattern; the same bits as `stiffness_parts()`.
        pub fn reassemble<'r>(&self, r: &'r mut ::model_core::__private::assembly::Reassembly) -> &'r ::model_core::StiffnessParts {
            r.update(__BM_GROUPS, &self.coefficient_values())
        }

        /// The model as a runtime spec, with the current field values.
        pub fn spec(&self) -> ::model_core::spec::Spec {
            #bm::rebuild_spec(#declared_spec, &__BM_IDS, &self.coefficient_values())
        }
    }
}

/// The `model_core::Model` impl, calling the inherent API.
fn model_impl(p: &Parts, name: &Ident) -> TokenStream {
    let Parts {
        bm,
        na,
        n,
        nc,
        layout,
        ..
    } = p;
    quote! {
        impl ::model_core::Model for #name {
            fn ndof(&self) -> usize {
                #n
            }
            fn dof_labels(&self) -> ::std::vec::Vec<::std::string::String> {
                Self::DOF_LABELS.iter().map(|s| ::std::string::String::from(*s)).collect()
            }
            fn layout(&self) -> ::model_core::__private::model::Layout {
                ::model_core::__private::model::Layout { bodies: ::std::vec![#(#layout),*] }
            }
            fn mass(&self) -> #na::DMatrix<f64> {
                __bm_dense(&#name::mass(self))
            }
            fn stiffness_parts(&self) -> ::model_core::StiffnessParts {
                let (k0, kff, kld) = #name::stiffness_parts(self);
                ::model_core::StiffnessParts { k0: __bm_dense(&k0), kff: __bm_dense(&kff), kld: __bm_dense(&kld) }
            }
            fn damping_parts(&self) -> ::core::option::Option<::model_core::DampingParts> {
                if !Self::DAMPED {
                    return ::core::option::Option::None;
                }
                let (c, k_imag) = #name::damping(self);
                ::core::option::Option::Some(::model_core::DampingParts { c: __bm_dense(&c), k_imag: __bm_dense(&k_imag) })
            }
            fn derivatives(&self, index: usize) -> ::core::option::Option<::model_core::Derivatives> {
                if index >= #nc {
                    return ::core::option::Option::None;
                }
                let v = self.coefficient_values();
                let d = |part| __bm_derivative(&v, part, index);
                ::core::option::Option::Some(::model_core::Derivatives {
                    mass: d(#bm::Part::Mass),
                    stiffness: ::model_core::StiffnessParts { k0: d(#bm::Part::K0), kff: d(#bm::Part::Kff), kld: d(#bm::Part::Kld) },
                    damping: if Self::DAMPED {
                        ::core::option::Option::Some(::model_core::DampingParts { c: d(#bm::Part::Damping), k_imag: d(#bm::Part::KImag) })
                    } else {
                        ::core::option::Option::None
                    },
                })
            }
            fn spec(&self) -> ::core::option::Option<::model_core::spec::Spec> {
                ::core::option::Option::Some(#name::spec(self))
            }
            fn coefficients(&self) -> ::std::vec::Vec<::model_core::Coefficient> {
                #bm::coefficient_list(&Self::COEFFICIENT_NAMES, &__BM_IDS, &__BM_RULES, &self.coefficient_values())
            }
            fn groups(&self) -> ::core::option::Option<(#bm::Groups<'_>, ::std::vec::Vec<f64>)> {
                ::core::option::Option::Some((__BM_GROUPS, self.coefficient_values().to_vec()))
            }
            fn has_modal_damping(&self) -> bool {
                Self::MODAL_DAMPING
            }
            fn reassemble<'r>(&self, r: &'r mut ::model_core::__private::assembly::Reassembly) -> &'r ::model_core::StiffnessParts {
                #name::reassemble(self, r)
            }
            fn slot(&self, name: &str) -> ::core::result::Result<::model_core::Slot, ::model_core::CoefficientError> {
                #bm::find_slot(Self::COEFFICIENT_NAMES.iter().copied(), name)
            }
            fn rule(&self, slot: ::model_core::Slot) -> ::core::option::Option<#bm::Rule> {
                __BM_RULES.get(slot.index()).copied()
            }
            fn value(&self, slot: ::model_core::Slot) -> ::core::option::Option<f64> {
                self.coefficient_values().get(slot.index()).copied()
            }
            fn apply(&mut self, value: ::model_core::Checked) {
                self.set_coefficient_at(value.slot().index(), value.value());
            }
        }
    }
}
