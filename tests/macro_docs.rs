//! The grammar docs' complete example (model-macros/GRAMMAR.md, the macro crate's docs) is the
//! paper's brake that `specs` compiles: the text is kept equal to
//! `specs/src/heavy_vehicle_air_disc.rs`, so the documented example always compiles.

fn collapse(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[test]
fn grammar_example_is_the_compiled_paper_brake() {
    let docs = include_str!("../model-macros/GRAMMAR.md");
    let start = docs.find("```ignore\n").expect("the example block") + "```ignore\n".len();
    let len = docs[start..].find("```").expect("end of the example");
    let example = &docs[start..start + len];
    let file = include_str!("../specs/src/heavy_vehicle_air_disc.rs");
    let code: String = file
        .lines()
        .filter(|l| !l.starts_with("//!"))
        .collect::<Vec<_>>()
        .join("\n");
    assert_eq!(collapse(example), collapse(&code));
}
