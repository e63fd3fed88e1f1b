//! The engine's data as `static`s: what `model_core::__private::bake` computed at compile time
//! with exact integrals, grouped by `GroupedTables::new` (the runtime road's own grouping), in
//! model-core's own types: the groups, and the term tables of the modal damping ratios only.

use super::lit;
use model_core::__private::assembly::GroupedTables;
use model_core::__private::check::CheckedSpec;
use model_core::__private::{Baked, Block, Field, Owner, Part, Rule};
use model_core::CoefficientId;
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// `model_core::__private`, as generated code names it.
pub fn private() -> TokenStream {
    quote!(::model_core::__private)
}

fn part(p: Part) -> TokenStream {
    let bm = private();
    match p {
        Part::Mass => quote!(#bm::Part::Mass),
        Part::K0 => quote!(#bm::Part::K0),
        Part::Kff => quote!(#bm::Part::Kff),
        Part::Kld => quote!(#bm::Part::Kld),
        Part::Damping => quote!(#bm::Part::Damping),
        Part::KImag => quote!(#bm::Part::KImag),
    }
}

fn field(f: Field) -> TokenStream {
    let bm = private();
    let v = format_ident!("{}", format!("{f:?}"));
    quote!(#bm::Field::#v)
}

fn rule(r: Rule) -> TokenStream {
    let bm = private();
    let v = format_ident!("{}", format!("{r:?}"));
    quote!(#bm::Rule::#v)
}

fn owner(o: Owner) -> TokenStream {
    let bm = private();
    match o {
        Owner::Global => quote!(#bm::Owner::Global),
        Owner::Body(i) => quote!(#bm::Owner::Body(#i)),
        Owner::Lining(i) => quote!(#bm::Owner::Lining(#i)),
        Owner::Spring { spring, position } => {
            quote!(#bm::Owner::Spring { spring: #spring, position: #position })
        }
    }
}

/// The tokens of a coefficient id.
fn id(c: CoefficientId) -> TokenStream {
    match c {
        CoefficientId::Param(i) => quote!(::model_core::CoefficientId::Param(#i)),
        CoefficientId::Field { owner: o, field: f } => {
            let (o, f) = (owner(o), field(f));
            quote!(::model_core::CoefficientId::Field { owner: #o, field: #f })
        }
    }
}

/// An `f64` as tokens, bit for bit: [`lit`], and `-0.0` kept negative (a `-1` factor on a zero
/// table entry), so that the generated groups equal the runtime road's in every bit.
fn exact(x: f64) -> TokenStream {
    if x == 0.0 && x.is_sign_negative() {
        quote!(-0.0)
    } else {
        lit(x)
    }
}

fn floats(id: &syn::Ident, xs: &[f64]) -> TokenStream {
    let len = xs.len();
    let xs = xs.iter().map(|&x| exact(x));
    quote!(static #id: [f64; #len] = [#(#xs),*];)
}

/// Every `static` of the engine: `__BM_GROUPS` (a `Groups<'static>` of the whole model),
/// `__BM_TABLES` (a `Tables<'static, &'static [f64]>` of the modal ratios' terms, empty without
/// them), `__BM_IDS` and `__BM_RULES` (one per coefficient).
pub fn emit(c: &CheckedSpec, baked: &Baked) -> TokenStream {
    let groups = emit_groups(&GroupedTables::new(baked, c.ndof()));
    let terms = emit_terms(c, &baked.modal_only());
    quote! {
        #groups
        #terms
    }
}

/// `__BM_GROUPS` and its slices.
fn emit_groups(g: &GroupedTables) -> TokenStream {
    let bm = private();
    let n = g.n;
    let parts = g.parts.iter().map(|&p| part(p));
    let runs = g.runs.iter().map(|r| {
        let (col, row, len, offset, assign) = (r.col, r.row, r.len, r.offset, r.assign);
        quote!(#bm::Run { col: #col, row: #row, len: #len, offset: #offset, assign: #assign },)
    });
    let values = g.values.iter().map(|&x| exact(x));
    let (ng, nss, ns, nrs, nr, nv) = (
        g.parts.len(),
        g.slot_starts.len(),
        g.slots.len(),
        g.run_starts.len(),
        g.runs.len(),
        g.values.len(),
    );
    let (slot_starts, slots, run_starts) = (&g.slot_starts, &g.slots, &g.run_starts);
    quote! {
        static __BM_G_PARTS: [#bm::Part; #ng] = [#(#parts),*];
        static __BM_G_SLOT_STARTS: [usize; #nss] = [#(#slot_starts),*];
        static __BM_G_SLOTS: [usize; #ns] = [#(#slots),*];
        static __BM_G_RUN_STARTS: [usize; #nrs] = [#(#run_starts),*];
        static __BM_G_RUNS: [#bm::Run; #nr] = [#(#runs)*];
        static __BM_G_VALUES: [f64; #nv] = [#(#values),*];
        static __BM_GROUPS: #bm::Groups<'static> = #bm::Groups {
            build: 0,
            n: #n,
            parts: &__BM_G_PARTS,
            slot_starts: &__BM_G_SLOT_STARTS,
            slots: &__BM_G_SLOTS,
            run_starts: &__BM_G_RUN_STARTS,
            runs: &__BM_G_RUNS,
            values: &__BM_G_VALUES,
        };
    }
}

/// `__BM_TABLES` (the term tables of `baked`), `__BM_IDS` and `__BM_RULES`.
fn emit_terms(c: &CheckedSpec, baked: &Baked) -> TokenStream {
    let bm = private();
    let dense_ids: Vec<_> = (0..baked.dense.len())
        .map(|i| format_ident!("__BM_D{}", i))
        .collect();
    let vec_ids: Vec<_> = (0..baked.vectors.len())
        .map(|i| format_ident!("__BM_V{}", i))
        .collect();
    let dense = baked
        .dense
        .iter()
        .zip(&dense_ids)
        .map(|(t, id)| floats(id, t));
    let vectors = baked
        .vectors
        .iter()
        .zip(&vec_ids)
        .map(|(t, id)| floats(id, t));
    let terms = baked.terms.iter().map(|t| {
        let (p, r0, c0, factor) = (part(t.part), t.r0, t.c0, lit(t.factor));
        let (start, len) = (t.slot_start, t.slot_len);
        let block = match t.block {
            Block::Dense { table, cols } => quote!(#bm::Block::Dense { table: #table, cols: #cols }),
            Block::Outer { row, col } => quote!(#bm::Block::Outer { row: #row, col: #col }),
            Block::Entry { i, j } => quote!(#bm::Block::Entry { i: #i, j: #j }),
        };
        quote!(#bm::BakedTerm { part: #p, r0: #r0, c0: #c0, factor: #factor, slot_start: #start, slot_len: #len, block: #block },)
    });
    let modal = baked.modal.iter().map(|m| {
        let (z, o, l) = (m.zeta, m.offset, m.len);
        let (ms, ml, ks, kl) = (m.mass_start, m.mass_len, m.stiffness_start, m.stiffness_len);
        quote!(#bm::BakedModal { zeta: #z, offset: #o, len: #l, mass_start: #ms, mass_len: #ml, stiffness_start: #ks, stiffness_len: #kl },)
    });
    let (nd, nv, nt, ns) = (
        dense_ids.len(),
        vec_ids.len(),
        baked.terms.len(),
        baked.slots.len(),
    );
    let (nm, nmt) = (baked.modal.len(), baked.modal_terms.len());
    let slots = &baked.slots;
    let modal_terms = &baked.modal_terms;
    let nc = c.coefficients().len();
    let ids = c.coefficients().iter().map(|k| id(k.id));
    let rules = c.coefficients().iter().map(|k| rule(k.rule));
    quote! {
        #(#dense)*
        #(#vectors)*
        static __BM_DENSE: [&[f64]; #nd] = [#(&#dense_ids),*];
        static __BM_VECTORS: [&[f64]; #nv] = [#(&#vec_ids),*];
        static __BM_TERMS: [#bm::BakedTerm; #nt] = [#(#terms)*];
        static __BM_SLOTS: [usize; #ns] = [#(#slots),*];
        static __BM_MODAL: [#bm::BakedModal; #nm] = [#(#modal)*];
        static __BM_MODAL_TERMS: [usize; #nmt] = [#(#modal_terms),*];
        static __BM_TABLES: #bm::Tables<'static, &'static [f64]> = #bm::Tables {
            terms: &__BM_TERMS,
            slots: &__BM_SLOTS,
            dense: &__BM_DENSE,
            vectors: &__BM_VECTORS,
            modal: &__BM_MODAL,
            modal_terms: &__BM_MODAL_TERMS,
        };
        static __BM_IDS: [::model_core::CoefficientId; #nc] = [#(#ids),*];
        static __BM_RULES: [#bm::Rule; #nc] = [#(#rules),*];
    }
}
