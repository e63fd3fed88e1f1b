//! Unit tests of the pipeline through `expand`.

use super::expand;
use proc_macro2::TokenStream;

fn paper_brake() -> TokenStream {
    let file: syn::File =
        syn::parse_str(include_str!("../../specs/src/heavy_vehicle_air_disc.rs")).expect("parses");
    for item in file.items {
        if let syn::Item::Macro(m) = item {
            return m.mac.tokens;
        }
    }
    panic!("no brake_model! invocation")
}

#[test]
fn paper_brake_expands_deterministically() {
    let a = expand(paper_brake()).to_string();
    let b = expand(paper_brake()).to_string();
    assert!(!a.contains("compile_error"), "{}", &a[..a.len().min(2000)]);
    assert_eq!(a, b);
}

#[test]
fn expansion_size_of_the_paper_brake() {
    let out = expand(paper_brake());
    let text = out.to_string();
    let tokens = out.into_iter().map(count).sum::<usize>();
    // Printed for BENCHMARKS.md ("Compile time"); the bound only catches a blow-up.
    println!(
        "expansion: {} bytes, {tokens} tokens, {} dense tables, {} spring vectors, {} terms",
        text.len(),
        text.matches("static __BM_D").count(),
        text.matches("static __BM_V").count(),
        text.matches("__BmTerm { part").count()
    );
    assert!(text.len() < 400_000, "{} bytes", text.len());
}

fn count(t: proc_macro2::TokenTree) -> usize {
    match t {
        proc_macro2::TokenTree::Group(g) => 1 + g.stream().into_iter().map(count).sum::<usize>(),
        _ => 1,
    }
}
