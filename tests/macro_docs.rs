//! The grammar docs' complete example (model-macros/GRAMMAR.md, the macro crate's docs) and the
//! README's are the paper's brake written out in full: the text is kept equal to
//! `tests/fixtures/heavy_vehicle_air_disc.rs`, which `tests/macro_variants.rs` compiles and holds
//! equal, bit for bit, to `specs::HeavyVehicleAirDisc` (compiled from
//! `examples/heavy_vehicle.toml`), so the documented example always compiles and is that brake.

fn collapse(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The first code block opened by `fence` after `anchor` in `doc`.
fn block<'a>(doc: &'a str, anchor: &str, fence: &str) -> &'a str {
    let at = doc.find(anchor).expect("the section");
    let start = at + doc[at..].find(fence).expect("the example block") + fence.len();
    let len = doc[start..].find("```").expect("end of the example");
    &doc[start..start + len]
}

/// The compiled full declaration of the paper brake, without the fixture's file comment, as the
/// docs show it (with the macro's `use` line).
fn paper_brake() -> String {
    let file = include_str!("fixtures/heavy_vehicle_air_disc.rs");
    let code: Vec<&str> = file.lines().filter(|l| !l.starts_with("//")).collect();
    collapse(&format!(
        "use model_macros::brake_model;\n{}",
        code.join("\n")
    ))
}

#[test]
fn grammar_example_is_the_compiled_paper_brake() {
    let docs = include_str!("../model-macros/GRAMMAR.md");
    assert_eq!(collapse(block(docs, "", "```ignore\n")), paper_brake());
}

#[test]
fn readme_example_is_the_compiled_paper_brake() {
    let readme = include_str!("../README.md");
    let at = readme
        .find("## Declare a brake in Rust")
        .expect("the README section");
    let start = at + readme[at..].find("```rust\n").expect("the example block") + "```rust\n".len();
    let len = readme[start..].find("```").expect("end of the example");
    let example = &readme[start..start + len];
    assert_eq!(collapse(example), paper_brake());
}

/// The README's usage snippet, as written there (with the brake from `specs`).
#[test]
#[allow(clippy::field_reassign_with_default)] // the README shows a field set after construction
fn readme_usage_snippet_runs() -> Result<(), Box<dyn std::error::Error>> {
    use model_core::modes::complex_modes;
    use model_core::{Model, RuntimeModel};
    use specs::HeavyVehicleAirDisc;

    let mut brake = HeavyVehicleAirDisc::default(); // 66 dofs, declared values
    brake.mu = 0.5; // runtime coefficients are fields
    let (k0, k_ff, k_ld) = brake.stiffness_parts(); // nalgebra SMatrix<f64, 66, 66>
    let modes = complex_modes(&brake)?; // s, Hz, growth, nodal diameters, D
    for m in modes.unstable() {
        println!("{m}");
    }
    let same = RuntimeModel::new(&brake.spec())?; // the runtime road: same matrices by quadrature
    let parts = same.stiffness_parts();
    let rel = |a: &nalgebra::DMatrix<f64>, b: &[f64]| {
        let d: f64 = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt();
        d / a.norm()
    };
    assert!(rel(&parts.k0, k0.as_slice()) < 1e-10);
    assert!(rel(&parts.kff, k_ff.as_slice()) < 1e-10);
    assert!(rel(&parts.kld, k_ld.as_slice()) < 1e-10);
    assert!(modes.unstable().count() > 0);
    Ok(())
}
