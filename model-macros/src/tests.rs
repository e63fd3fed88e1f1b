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
        "expansion: {} bytes, {tokens} tokens, {} group values, {} dense tables, {} spring vectors, {} terms (modal ratios)",
        text.len(),
        text.split("static __BM_G_VALUES : [f64 ;").nth(1).and_then(|t| t.split(']').next()).unwrap_or("?").trim(),
        text.matches("static __BM_D").count(),
        text.matches("static __BM_V").count(),
        text.matches("BakedTerm { part").count()
    );
    // The groups pre-sum each spring's outer products into entries (about 23,400 f64 in all).
    assert!(text.len() < 1_000_000, "{} bytes", text.len());
}

fn count(t: proc_macro2::TokenTree) -> usize {
    match t {
        proc_macro2::TokenTree::Group(g) => 1 + g.stream().into_iter().map(count).sum::<usize>(),
        _ => 1,
    }
}

fn errors_of(src: &str) -> Vec<String> {
    let out = expand(src.parse().expect("tokens")).to_string();
    out.split("compile_error !")
        .skip(1)
        .map(|e| e.split('"').nth(1).unwrap_or_default().to_string())
        .collect()
}

const RIG: &str = r#"
    pub struct Rig;
    params { mu = 0.35 }
    disc disc { length: 1.301, ei: 6.5706e4, mass: 30.32, thickness: 0.045, functions: 4 }
    pad outer { side: +z, length: 0.25, ei: 1.179e3, mass: 7.873, offset: 0.02, functions: 4 }
    lining disc ~ outer { stiffness: 1.215e10, friction: mu, preload: 1.0e5 }
"#;

#[test]
fn a_valid_rig_has_no_errors() {
    assert!(errors_of(RIG).is_empty());
}

#[test]
fn every_validation_problem_is_reported() {
    let src = RIG
        .replace("functions: 4 }\n    pad", "functions: 3 }\n    pad")
        .replace("mass: 7.873", "mass: -7.873")
        .replace("mu = 0.35", "mu = -1.0");
    let errors = errors_of(&src);
    assert_eq!(errors.len(), 4, "{errors:?}");
    assert!(errors[0].starts_with("bodies.disc.functions: must be even"));
    assert!(errors[1].starts_with("bodies.outer.mass: must be > 0, got -7.873"));
    assert!(errors[2].starts_with("linings[0].friction: friction coefficient must be >= 0"));
    assert!(errors[3].starts_with("params.mu: declared here"));
}

#[test]
fn grammar_problems_are_reported_together() {
    let src = RIG.replace("offset: 0.02,", "ofset: 0.02, sidee: +z,");
    let errors = errors_of(&src);
    assert_eq!(errors.len(), 3, "{errors:?}");
    assert!(errors
        .iter()
        .any(|e| e.contains("missing the required field `offset`")));
    assert!(errors
        .iter()
        .any(|e| e.contains("unknown field `ofset` (did you mean `offset`?)")));
    assert!(errors
        .iter()
        .any(|e| e.contains("unknown field `sidee` (did you mean `side`?)")));
}

#[test]
fn a_parameter_colliding_with_a_generated_field_is_an_error() {
    let src = RIG.replace(
        "params { mu = 0.35 }",
        "params { mu = 0.35, disc_ei = 1.0 }",
    );
    let errors = errors_of(&src);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(errors[0].contains("`disc_ei`"));
}

/// The generated code has no summing loop of its own: every matrix comes from model-core's
/// engine. The only `for` tokens are the two trait impls' `impl ... for`.
#[test]
fn the_expansion_has_no_loop_of_its_own() {
    let text = expand(paper_brake()).to_string();
    let fors = text.matches(" for ").count();
    let impls = text.matches("Default for ").count() + text.matches("Model for ").count();
    assert_eq!(fors, impls, "a loop in the expansion");
    for word in [
        " while ",
        " loop ",
        ". product",
        ". sum",
        ". fold",
        "chunks_exact",
    ] {
        assert!(!text.contains(word), "`{word}` in the expansion");
    }
    assert!(text.contains("__BM_GROUPS . write_part"));
}

#[test]
fn damping_declarations_expand() {
    let src = RIG
        .replace("preload: 1.0e5 }", "preload: 1.0e5, damping: 1.0e3 }")
        .replace(
            "functions: 4 }\n    pad",
            "functions: 4, damping_ratio: 0.001 }\n    pad",
        )
        + "damping { alpha: 1.0, beta: 1.0e-6 }";
    assert!(errors_of(&src).is_empty(), "{:?}", errors_of(&src));
    let text = expand(src.parse().expect("tokens")).to_string();
    assert!(text.contains("DAMPED : bool = true"));
    assert!(text.contains("pub damping_alpha : f64"));
    assert!(text.contains("pub outer_lining_damping : f64"));
    assert!(text.contains("pub disc_damping_ratio : f64"));
}

#[test]
fn a_negative_damping_is_an_error_on_its_token() {
    let src = RIG.to_string() + "damping { alpha: -1.0 }";
    let errors = errors_of(&src);
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(errors[0].starts_with("damping.alpha: must be >= 0, got -1"));
}

/// The lowered declaration of `src` and the problems validation finds in it.
fn lowered_problems(
    src: &str,
) -> (
    crate::lower::Lowered,
    Vec<model_core::__private::check::Problem>,
) {
    let decl: crate::ast::ModelDecl = syn::parse_str(src).expect("parses");
    let mut errors = crate::errors::Errors::default();
    let lowered = match &decl.base {
        None => crate::lower::lower(&decl, &mut errors),
        Some(base) => {
            let based = crate::variant::lower(&decl, base, &mut errors);
            based.expect("the variant merges").lowered
        }
    };
    let problems = model_core::__private::check::check(&lowered.spec)
        .expect_err("invalid")
        .0;
    (lowered, problems)
}

/// Spans are keyed by the typed site, so that a problem lands on its own entry's tokens even
/// where two entries render the same path (two bodies of one name), and on one element of a
/// spring array.
#[test]
fn each_problem_lands_on_the_tokens_of_its_own_site() {
    let src = RIG.to_string()
        + "rigid finger { mass: 12.0 }\n rigid finger { mass: -10.0 }\n"
        + "spring outer -- finger at [-0.05, 0.05] stiffness [4.0e9, -1.0];";
    let (lowered, problems) = lowered_problems(&src);
    let located: Vec<(String, String)> = problems
        .iter()
        .map(|p| (p.path.clone(), lowered.spans.locate(p.site).to_string()))
        .collect();
    let expected = [
        ("bodies[3].name", "finger"),
        ("bodies.finger.mass", "- 10.0"),
        ("springs[0].stiffness[1]", "- 1.0"),
    ];
    let expected: Vec<(String, String)> = expected
        .iter()
        .map(|(p, t)| (p.to_string(), t.to_string()))
        .collect();
    assert_eq!(located, expected);
}

/// On the variant road an overridden parameter's value is its own site too: the note on a bad
/// value that came through it points at the override.
#[test]
fn a_variant_parameter_override_is_located() {
    use model_core::__private::check::Site;
    use model_core::CoefficientId;
    let src = "pub struct V: from \"../examples/heavy_vehicle.toml\";\nparams { mu = -0.5 }";
    let (lowered, problems) = lowered_problems(src);
    assert!(
        problems
            .iter()
            .any(|p| p.message.contains("(parameter `mu`)")),
        "{problems:?}"
    );
    let mu = lowered.spec.params.iter().position(|p| p.name == "mu");
    let site = Site::Coefficient(CoefficientId::Param(mu.expect("the base declares mu")));
    assert_eq!(lowered.spans.locate(site).to_string(), "- 0.5");
    let errors = errors_of(src);
    assert!(
        errors
            .iter()
            .any(|e| e.starts_with("params.mu: declared here")),
        "{errors:?}"
    );
}
