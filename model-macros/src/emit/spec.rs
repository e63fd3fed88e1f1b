//! Rust code that builds the declared [`Spec`] (the generated `spec()` writes the current
//! coefficient values into it through `model_core::__private::rebuild_spec`).

use super::lit;
use model_core::spec::*;
use proc_macro2::TokenStream;
use quote::quote;

/// `Option<Value>` as tokens.
fn optional(v: &Option<Value>) -> TokenStream {
    match v {
        None => quote!(::core::option::Option::None),
        Some(v) => {
            let v = value_tokens(v);
            quote!(::core::option::Option::Some(#v))
        }
    }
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
pub fn tokens(spec: &Spec) -> TokenStream {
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
        let kind = body_kind(&s, &b.kind);
        quote!(#s::Body { name: ::std::string::String::from(#n), kind: #kind })
    });
    let linings = spec.linings.iter().map(|l| lining(&s, l));
    let springs = spec.springs.iter().map(|sp| spring(&s, sp));
    let damping = match &spec.damping {
        None => quote!(::core::option::Option::None),
        Some(d) => {
            let (alpha, beta) = (value_tokens(&d.alpha), value_tokens(&d.beta));
            quote!(::core::option::Option::Some(#s::Damping { alpha: #alpha, beta: #beta }))
        }
    };
    quote!(#s::Spec {
        name: ::std::string::String::from(#name),
        doc: ::std::string::String::from(#doc),
        params: ::std::vec![#(#params),*],
        bodies: ::std::vec![#(#bodies),*],
        linings: ::std::vec![#(#linings),*],
        springs: ::std::vec![#(#springs),*],
        damping: #damping,
    })
}

/// A `BodyKind`; `s` is the path of `model_core::spec`.
fn body_kind(s: &TokenStream, kind: &BodyKind) -> TokenStream {
    match kind {
        BodyKind::Disc(d) => {
            let (length, ei, mass, thickness, foundation, functions) = (
                lit(d.length),
                value_tokens(&d.ei),
                value_tokens(&d.mass),
                value_tokens(&d.thickness),
                value_tokens(&d.foundation),
                d.functions,
            );
            let (zeta, eta) = (optional(&d.damping_ratio), optional(&d.loss_factor));
            quote!(#s::BodyKind::Disc(#s::Disc { length: #length, ei: #ei, mass: #mass, thickness: #thickness, foundation: #foundation, functions: #functions, damping_ratio: #zeta, loss_factor: #eta }))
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
            let (zeta, eta) = (optional(&p.damping_ratio), optional(&p.loss_factor));
            quote!(#s::BodyKind::Pad(#s::Pad { side: #side, length: #length, centre: #centre, ei: #ei, mass: #mass, offset: #offset, functions: #functions, damping_ratio: #zeta, loss_factor: #eta }))
        }
        BodyKind::Rigid(r) => {
            let mass = value_tokens(&r.mass);
            let centre = lit(r.centre);
            let pitch = match &r.pitch {
                None => quote!(::core::option::Option::None),
                Some(p) => {
                    let length = lit(p.length);
                    let inertia = optional(&p.inertia);
                    quote!(::core::option::Option::Some(#s::Pitch { length: #length, inertia: #inertia }))
                }
            };
            quote!(#s::BodyKind::Rigid(#s::Rigid { mass: #mass, pitch: #pitch, centre: #centre }))
        }
    }
}

fn lining(s: &TokenStream, l: &Lining) -> TokenStream {
    let (disc, pad) = (&l.disc, &l.pad);
    let (k, mu, n0) = (
        value_tokens(&l.stiffness),
        value_tokens(&l.friction),
        value_tokens(&l.preload),
    );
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
    let damping = optional(&l.damping);
    quote!(#s::Lining {
        disc: ::std::string::String::from(#disc), pad: ::std::string::String::from(#pad),
        stiffness: #k, friction: #mu, preload: #n0, span: #span, form: #form, rotation: #rotation,
        lining_deformation: #ld, follower_force: #ff, damping: #damping,
    })
}

fn spring(s: &TokenStream, sp: &Spring) -> TokenStream {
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
    let damping = match &sp.damping {
        None => quote!(::core::option::Option::None),
        Some(c) => {
            let c = c.iter().map(value_tokens);
            quote!(::core::option::Option::Some(::std::vec![#(#c),*]))
        }
    };
    let name = match &sp.name {
        None => quote!(::core::option::Option::None),
        Some(n) => quote!(::core::option::Option::Some(::std::string::String::from(#n))),
    };
    quote!(#s::Spring {
        name: #name,
        a: ::std::string::String::from(#a), b: ::std::string::String::from(#b),
        at: #at, at_b: #at_b, stiffness: ::std::vec![#(#k),*], damping: #damping,
    })
}
