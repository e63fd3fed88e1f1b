//! Stage 5, emit: the generated struct, its tables and impls, with `quote`.
//!
//! Shape of the output (kept small for rustc):
//! - the struct, one `pub f64` field per runtime coefficient (`[f64; N]` for a spring array of
//!   literal stiffnesses), outside any block so that it is nameable;
//! - inside `const _: () = { ... };`: the dense tables as `static [f64; R*C]` arrays, the spring
//!   vectors `phi(x)` as small statics, one `static` list of terms, one short assembly loop over
//!   it, and the impls (inherent and `model_core::Model`). No function grows with the model.
//!
//! Everything is emitted in plan order from `Vec`s, so the expansion is deterministic.

use crate::integrate::{Baked, Tab};
use crate::lower::Lowered;
use model_core::check::CheckedSpec;
use model_core::spec::*;
use proc_macro2::{Ident, Span, TokenStream};
use quote::{format_ident, quote};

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

/// One field of the generated struct.
struct StructField {
    ident: Ident,
    ty: TokenStream,
    default: TokenStream,
    doc: String,
}

/// Where a coefficient lives in the struct: the field and, for arrays, the index.
struct Access {
    field: Ident,
    index: Option<usize>,
}

impl Access {
    fn tokens(&self) -> TokenStream {
        let f = &self.field;
        match self.index {
            Some(i) => quote!(self.#f[#i]),
            None => quote!(self.#f),
        }
    }
}

/// Struct fields for every coefficient of `c`, in coefficient order, and each one's access.
fn fields(
    c: &CheckedSpec,
    errors: &mut crate::diagnose::Errors,
    lowered: &Lowered,
) -> (Vec<StructField>, Vec<Access>) {
    let spec = &c.spec;
    let mut out: Vec<StructField> = Vec::new();
    let mut access = Vec::new();
    let lining_base = |i: usize| {
        let pad = &spec.linings[i].pad;
        if spec.linings.iter().filter(|l| &l.pad == pad).count() == 1 {
            format!("{pad}_lining")
        } else {
            format!("lining{i}")
        }
    };
    let spring_base = |i: usize| {
        let s = &spec.springs[i];
        let same: Vec<usize> = (0..spec.springs.len())
            .filter(|&k| spec.springs[k].a == s.a && spec.springs[k].b == s.b)
            .collect();
        if same.len() == 1 {
            format!("{}_{}_stiffness", s.a, s.b)
        } else {
            let k = same.iter().position(|&k| k == i).unwrap_or(0) + 1;
            format!("{}_{}_stiffness_{k}", s.a, s.b)
        }
    };
    for coef in &c.coefficients {
        if coef.is_param {
            let ident = format_ident!("{}", coef.name);
            out.push(StructField {
                ident: ident.clone(),
                ty: quote!(f64),
                default: lit(coef.value),
                doc: format!("Parameter `{}` (declared `{}`).", coef.name, coef.value),
            });
            access.push(Access {
                field: ident,
                index: None,
            });
            continue;
        }
        let path = coef.name.as_str();
        let doc = format!("`{path}` (declared `{}`).", coef.value);
        if let Some(rest) = path.strip_prefix("bodies.") {
            let name = rest.replace("pitch.", "").replace('.', "_");
            let ident = format_ident!("{}", name);
            out.push(StructField {
                ident: ident.clone(),
                ty: quote!(f64),
                default: lit(coef.value),
                doc,
            });
            access.push(Access {
                field: ident,
                index: None,
            });
        } else if let Some(rest) = path.strip_prefix("linings[") {
            let (i, field) = rest.split_once("].").expect("lining path");
            let i: usize = i.parse().expect("lining index");
            let ident = format_ident!("{}_{}", lining_base(i), field);
            out.push(StructField {
                ident: ident.clone(),
                ty: quote!(f64),
                default: lit(coef.value),
                doc,
            });
            access.push(Access {
                field: ident,
                index: None,
            });
        } else if let Some(rest) = path.strip_prefix("springs[") {
            let (i, rest) = rest.split_once("].stiffness[").expect("spring path");
            let i: usize = i.parse().expect("spring index");
            let j: usize = rest.trim_end_matches(']').parse().expect("stiffness index");
            let s = &spec.springs[i];
            let all_literal = s.stiffness.iter().all(|v| matches!(v, Value::Num(_)));
            let base = spring_base(i);
            if all_literal && s.stiffness.len() > 1 {
                let ident = format_ident!("{}", base);
                if j == 0 {
                    let values: Vec<String> = s
                        .stiffness
                        .iter()
                        .map(|v| match v {
                            Value::Num(x) => format!("{x}"),
                            Value::Param(p) => p.clone(),
                        })
                        .collect();
                    let defaults = s.stiffness.iter().map(|v| match v {
                        Value::Num(x) => lit(*x),
                        Value::Param(_) => unreachable!(),
                    });
                    let n = s.stiffness.len();
                    out.push(StructField {
                        ident: ident.clone(),
                        ty: quote!([f64; #n]),
                        default: quote!([#(#defaults),*]),
                        doc: format!(
                            "`springs[{i}].stiffness` ({} -- {}, one per position; declared `[{}]`).",
                            s.a,
                            s.b,
                            values.join(", ")
                        ),
                    });
                }
                access.push(Access {
                    field: ident,
                    index: Some(j),
                });
            } else {
                let ident = if s.stiffness.len() == 1 {
                    format_ident!("{}", base)
                } else {
                    format_ident!("{}_{}", base, j)
                };
                out.push(StructField {
                    ident: ident.clone(),
                    ty: quote!(f64),
                    default: lit(coef.value),
                    doc,
                });
                access.push(Access {
                    field: ident,
                    index: None,
                });
            }
        } else {
            unreachable!("unknown coefficient path {path}");
        }
    }
    for (k, f) in out.iter().enumerate() {
        if out[..k].iter().any(|g| g.ident == f.ident) {
            let at = c
                .spec
                .params
                .iter()
                .find(|p| f.ident == p.name)
                .map(|p| lowered.spans.locate(&format!("params.{}", p.name)).clone())
                .unwrap_or_else(|| lowered.spans.locate("bodies").clone());
            errors.push(syn::Error::new_spanned(
                at,
                format!(
                    "two runtime coefficients would both be the field `{}` of the generated struct; rename the parameter or the body",
                    f.ident
                ),
            ));
        }
    }
    (out, access)
}

/// The tokens of `Value`.
fn value_tokens(v: &Value) -> TokenStream {
    match v {
        Value::Num(x) => {
            let x = lit(*x);
            quote!(::model_core::spec::Value::Num(#x))
        }
        Value::Param(p) => {
            quote!(::model_core::spec::Value::Param(::std::string::String::from(#p)))
        }
    }
}

fn floats(xs: &[f64]) -> TokenStream {
    let xs = xs.iter().map(|&x| lit(x));
    quote!(::std::vec![#(#xs),*])
}

/// Rust code building `spec` (the declared values; `spec()` then writes the current ones in).
fn spec_tokens(spec: &Spec) -> TokenStream {
    let s = quote!(::model_core::spec);
    let name = &spec.name;
    let doc = &spec.doc;
    let params = spec.params.iter().map(|p| {
        let n = &p.name;
        let v = lit(p.value);
        quote!(#s::Param { name: ::std::string::String::from(#n), value: #v })
    });
    let bodies = spec.bodies.iter().map(|b| {
        let n = &b.name;
        let kind = match &b.kind {
            BodyKind::Disc(d) => {
                let (length, ei, mass, thickness, foundation, functions) = (
                    lit(d.length),
                    value_tokens(&d.ei),
                    value_tokens(&d.mass),
                    value_tokens(&d.thickness),
                    value_tokens(&d.foundation),
                    d.functions,
                );
                quote!(#s::BodyKind::Disc(#s::Disc { length: #length, ei: #ei, mass: #mass, thickness: #thickness, foundation: #foundation, functions: #functions }))
            }
            BodyKind::Pad(p) => {
                let side = match p.side {
                    Side::Plus => quote!(#s::Side::Plus),
                    Side::Minus => quote!(#s::Side::Minus),
                };
                let (length, centre, ei, mass, offset, functions) = (
                    lit(p.length),
                    lit(p.centre),
                    value_tokens(&p.ei),
                    value_tokens(&p.mass),
                    value_tokens(&p.offset),
                    p.functions,
                );
                quote!(#s::BodyKind::Pad(#s::Pad { side: #side, length: #length, centre: #centre, ei: #ei, mass: #mass, offset: #offset, functions: #functions }))
            }
            BodyKind::Rigid(r) => {
                let mass = value_tokens(&r.mass);
                let centre = lit(r.centre);
                let pitch = match &r.pitch {
                    None => quote!(::core::option::Option::None),
                    Some(p) => {
                        let length = lit(p.length);
                        let inertia = match &p.inertia {
                            None => quote!(::core::option::Option::None),
                            Some(j) => {
                                let j = value_tokens(j);
                                quote!(::core::option::Option::Some(#j))
                            }
                        };
                        quote!(::core::option::Option::Some(#s::Pitch { length: #length, inertia: #inertia }))
                    }
                };
                quote!(#s::BodyKind::Rigid(#s::Rigid { mass: #mass, pitch: #pitch, centre: #centre }))
            }
        };
        quote!(#s::Body { name: ::std::string::String::from(#n), kind: #kind })
    });
    let linings = spec.linings.iter().map(|l| {
        let (disc, pad) = (&l.disc, &l.pad);
        let (k, mu, n0) = (value_tokens(&l.stiffness), value_tokens(&l.friction), value_tokens(&l.preload));
        let span = match l.span {
            None => quote!(::core::option::Option::None),
            Some([a, b]) => {
                let (a, b) = (lit(a), lit(b));
                quote!(::core::option::Option::Some([#a, #b]))
            }
        };
        let form = match l.form {
            MomentForm::Paper => quote!(#s::MomentForm::Paper),
            MomentForm::Consistent => quote!(#s::MomentForm::Consistent),
        };
        let rotation = match l.rotation {
            Rotation::Forward => quote!(#s::Rotation::Forward),
            Rotation::Backward => quote!(#s::Rotation::Backward),
        };
        let (ld, ff) = (l.lining_deformation, l.follower_force);
        quote!(#s::Lining {
            disc: ::std::string::String::from(#disc), pad: ::std::string::String::from(#pad),
            stiffness: #k, friction: #mu, preload: #n0, span: #span, form: #form, rotation: #rotation,
            lining_deformation: #ld, follower_force: #ff,
        })
    });
    let springs = spec.springs.iter().map(|sp| {
        let (a, b) = (&sp.a, &sp.b);
        let at = floats(&sp.at);
        let at_b = match &sp.at_b {
            None => quote!(::core::option::Option::None),
            Some(x) => {
                let x = floats(x);
                quote!(::core::option::Option::Some(#x))
            }
        };
        let k = sp.stiffness.iter().map(value_tokens);
        quote!(#s::Spring {
            a: ::std::string::String::from(#a), b: ::std::string::String::from(#b),
            at: #at, at_b: #at_b, stiffness: ::std::vec![#(#k),*],
        })
    });
    quote!(#s::Spec {
        name: ::std::string::String::from(#name),
        doc: ::std::string::String::from(#doc),
        params: ::std::vec![#(#params),*],
        bodies: ::std::vec![#(#bodies),*],
        linings: ::std::vec![#(#linings),*],
        springs: ::std::vec![#(#springs),*],
    })
}

/// The whole expansion.
pub fn emit(
    lowered: &Lowered,
    c: &CheckedSpec,
    baked: &Baked,
    errors: &mut crate::diagnose::Errors,
) -> TokenStream {
    let (fields, access) = fields(c, errors, lowered);
    let name = format_ident!(
        "{}",
        c.spec.name,
        span = crate::ast::first_span(lowered.spans.locate("bodies"))
    );
    let vis = &lowered.vis;
    let attrs = &lowered.attrs;
    let n = c.ndof();
    let nc = c.coefficients.len();
    let np = c.coefficients.iter().filter(|k| k.is_param).count();
    let na = quote!(::model_core::__private::nalgebra);
    let mat = quote!(#na::SMatrix<f64, #n, #n>);

    // Docs: the user's, then what was generated.
    let user_docs = lowered.doc_lines.iter().map(|l| quote!(#[doc = #l]));
    let sizes: Vec<String> = c
        .bodies
        .iter()
        .map(|b| format!("{} {}", b.name, b.basis.len()))
        .collect();
    let gen_doc = format!(
        " Generated by `brake_model!`: {n} degrees of freedom ({}), {} runtime coefficients as public fields (declared values are the `Default`). Matrices come from Galerkin integrals evaluated in closed form at compile time.",
        sizes.join(", "),
        nc
    );
    let field_defs = fields.iter().map(|f| {
        let (ident, ty, doc) = (&f.ident, &f.ty, &f.doc);
        quote!(#[doc = #doc] pub #ident: #ty,)
    });
    let field_defaults = fields.iter().map(|f| {
        let (ident, d) = (&f.ident, &f.default);
        quote!(#ident: #d,)
    });
    let coef_names = c.coefficients.iter().map(|k| k.name.as_str());
    let reads: Vec<TokenStream> = access.iter().map(Access::tokens).collect();
    let writes = reads
        .iter()
        .enumerate()
        .map(|(i, r)| quote!(#i => #r = value,));
    let labels = c.dof_labels();

    // Tables.
    let dense_ids: Vec<Ident> = (0..baked.dense.len())
        .map(|i| format_ident!("__BM_D{}", i))
        .collect();
    let dense = baked.dense.iter().zip(&dense_ids).map(|(t, id)| {
        let len = t.len();
        let xs = t.iter().map(|&x| lit(x));
        quote!(static #id: [f64; #len] = [#(#xs),*];)
    });
    let vec_ids: Vec<Ident> = (0..baked.vectors.len())
        .map(|i| format_ident!("__BM_V{}", i))
        .collect();
    let vectors = baked.vectors.iter().zip(&vec_ids).map(|(t, id)| {
        let len = t.len();
        let xs = t.iter().map(|&x| lit(x));
        quote!(static #id: [f64; #len] = [#(#xs),*];)
    });
    let nterms = baked.terms.len();
    let terms = baked.terms.iter().map(|t| {
        let (part, r0, c0, factor) = (t.part, t.r0, t.c0, lit(t.factor));
        let slots = &t.slots;
        let tab = match t.tab {
            Tab::Dense(i) => {
                let (id, cols) = (&dense_ids[i], t.cols);
                quote!(__BmTab::Dense(&#id, #cols))
            }
            Tab::Outer(u, w) => {
                let (u, w) = (&vec_ids[u], &vec_ids[w]);
                quote!(__BmTab::Outer(&#u, &#w))
            }
            Tab::Entry(i, j) => quote!(__BmTab::Entry(#i, #j)),
        };
        quote!(__BmTerm { part: #part, r0: #r0, c0: #c0, factor: #factor, slots: &[#(#slots),*], tab: #tab },)
    });
    let layout = c.bodies.iter().map(|b| {
        let (bname, offset, len) = (&b.name, b.offset, b.basis.len());
        let tag = match b.basis {
            model_core::basis::Basis::Cyclic(_) => quote!(Disc),
            model_core::basis::Basis::FreeFree(_) => quote!(Pad),
            model_core::basis::Basis::Rigid(_) => quote!(Rigid),
        };
        quote!(::model_core::model::BodyDofs { name: ::std::string::String::from(#bname), tag: ::model_core::model::BodyTag::#tag, offset: #offset, len: #len })
    });
    let declared_spec = spec_tokens(&c.spec);

    quote! {
        #(#user_docs)*
        #[doc = ""]
        #[doc = #gen_doc]
        #(#attrs)*
        #[derive(Clone, Debug, PartialEq)]
        #vis struct #name {
            #(#field_defs)*
        }

        // Baked integrals are numbers, not approximations of named constants.
        #[allow(clippy::approx_constant, clippy::excessive_precision)]
        const _: () = {
            enum __BmTab {
                Dense(&'static [f64], usize),
                Outer(&'static [f64], &'static [f64]),
                Entry(usize, usize),
            }
            struct __BmTerm {
                part: u8,
                r0: usize,
                c0: usize,
                factor: f64,
                slots: &'static [usize],
                tab: __BmTab,
            }
            #(#dense)*
            #(#vectors)*
            static __BM_TERMS: [__BmTerm; #nterms] = [#(#terms)*];

            /// Sums every term of one part: `factor * prod(c[slots]) * table`.
            fn __bm_assemble(c: &[f64], part: u8) -> #mat {
                let mut m = <#mat>::zeros();
                for t in __BM_TERMS.iter().filter(|t| t.part == part) {
                    let coef = t.factor * t.slots.iter().map(|&s| c[s]).product::<f64>();
                    if coef == 0.0 {
                        continue;
                    }
                    match t.tab {
                        __BmTab::Dense(v, cols) => {
                            for (i, row) in v.chunks_exact(cols).enumerate() {
                                for (j, x) in row.iter().enumerate() {
                                    m[(t.r0 + i, t.c0 + j)] += coef * x;
                                }
                            }
                        }
                        __BmTab::Outer(u, w) => {
                            for (i, ui) in u.iter().enumerate() {
                                for (j, wj) in w.iter().enumerate() {
                                    m[(t.r0 + i, t.c0 + j)] += coef * (ui * wj);
                                }
                            }
                        }
                        __BmTab::Entry(i, j) => m[(t.r0 + i, t.c0 + j)] += coef,
                    }
                }
                m
            }

            fn __bm_dense(m: &#mat) -> #na::DMatrix<f64> {
                #na::DMatrix::from_column_slice(#n, #n, m.as_slice())
            }

            impl ::core::default::Default for #name {
                fn default() -> Self {
                    Self { #(#field_defaults)* }
                }
            }

            impl #name {
                /// Number of degrees of freedom.
                pub const NDOF: usize = #n;
                /// Label of every degree of freedom, `body: function`.
                pub const DOF_LABELS: [&'static str; #n] = [#(#labels),*];
                /// Runtime coefficient names, as the runtime road names them: parameters, then
                /// literal fields by path.
                pub const COEFFICIENT_NAMES: [&'static str; #nc] = [#(#coef_names),*];
                /// How many of [`Self::COEFFICIENT_NAMES`] are named parameters (they come first).
                pub const PARAMS: usize = #np;

                /// Current coefficient values, in [`Self::COEFFICIENT_NAMES`] order.
                pub fn coefficient_values(&self) -> [f64; #nc] {
                    [#(#reads),*]
                }

                /// Sets coefficient `i` of [`Self::COEFFICIENT_NAMES`] (no-op out of range).
                pub fn set_coefficient_at(&mut self, i: usize, value: f64) {
                    match i {
                        #(#writes)*
                        _ => {}
                    }
                }

                /// Mass matrix `M`.
                pub fn mass(&self) -> #mat {
                    __bm_assemble(&self.coefficient_values(), 0)
                }

                /// Stiffness parts `(K0, K_FF, K_LD)` (paper eq. 14).
                pub fn stiffness_parts(&self) -> (#mat, #mat, #mat) {
                    let c = self.coefficient_values();
                    (__bm_assemble(&c, 1), __bm_assemble(&c, 2), __bm_assemble(&c, 3))
                }

                /// Total stiffness `K = K0 + K_FF + K_LD`.
                pub fn stiffness(&self) -> #mat {
                    let (k0, kff, kld) = self.stiffness_parts();
                    k0 + kff + kld
                }

                /// The model as a runtime spec, with the current field values.
                pub fn spec(&self) -> ::model_core::spec::Spec {
                    let mut spec = #declared_spec;
                    let values = self.coefficient_values();
                    let names = Self::COEFFICIENT_NAMES;
                    for (name, &v) in names[..#np].iter().zip(&values[..#np]) {
                        spec.set_param(name, v);
                    }
                    ::model_core::check::for_each_value_mut(&mut spec, |path, v| {
                        if let ::model_core::spec::Value::Num(x) = v {
                            if let ::core::option::Option::Some(i) =
                                names[#np..].iter().position(|n| *n == path)
                            {
                                *x = values[#np + i];
                            }
                        }
                    });
                    spec
                }
            }

            impl ::model_core::Model for #name {
                fn ndof(&self) -> usize {
                    #n
                }
                fn dof_labels(&self) -> ::std::vec::Vec<::std::string::String> {
                    Self::DOF_LABELS.iter().map(|s| ::std::string::String::from(*s)).collect()
                }
                fn layout(&self) -> ::model_core::model::Layout {
                    ::model_core::model::Layout { bodies: ::std::vec![#(#layout),*] }
                }
                fn mass(&self) -> #na::DMatrix<f64> {
                    __bm_dense(&#name::mass(self))
                }
                fn stiffness_parts(&self) -> ::model_core::StiffnessParts {
                    let (k0, kff, kld) = #name::stiffness_parts(self);
                    ::model_core::StiffnessParts { k0: __bm_dense(&k0), kff: __bm_dense(&kff), kld: __bm_dense(&kld) }
                }
                fn spec(&self) -> ::core::option::Option<::model_core::spec::Spec> {
                    ::core::option::Option::Some(#name::spec(self))
                }
                fn coefficients(&self) -> ::std::vec::Vec<::model_core::check::Coefficient> {
                    Self::COEFFICIENT_NAMES
                        .iter()
                        .zip(self.coefficient_values())
                        .enumerate()
                        .map(|(i, (name, value))| ::model_core::check::Coefficient {
                            name: ::std::string::String::from(*name),
                            value,
                            is_param: i < #np,
                        })
                        .collect()
                }
                fn set_coefficient(
                    &mut self,
                    name: &str,
                    value: f64,
                ) -> ::core::result::Result<(), ::model_core::model::UnknownCoefficient> {
                    match Self::COEFFICIENT_NAMES.iter().position(|n| *n == name) {
                        ::core::option::Option::Some(i) => {
                            self.set_coefficient_at(i, value);
                            ::core::result::Result::Ok(())
                        }
                        ::core::option::Option::None => ::core::result::Result::Err(
                            ::model_core::model::unknown_coefficient(name, &::model_core::Model::coefficients(self)),
                        ),
                    }
                }
            }
        };
    }
}
