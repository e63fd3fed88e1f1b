//! Compile-fail suites of `brake_model!`: each `tests/ui/*.rs` is a wrong brake and each
//! `tests/ui_units/*.rs` a unit mistake (a wrong dimension, an unknown unit, a parameter used with
//! two dimensions, ...); each `.stderr` holds the errors it must produce, on the offending token,
//! naming the field and the value.
//!
//! The suites live in the macro crate so that trybuild's own build (in `target/tests/trybuild`)
//! compiles only this crate's dependencies (model-core without linear algebra, syn, quote), not the
//! CLI's: that build used to cost about six minutes of a fresh `cargo test --workspace`. Both globs
//! run in one `TestCases`, hence one trybuild project: two at once would share its directory.

#[test]
fn wrong_brakes_do_not_compile() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
    t.compile_fail("tests/ui_units/*.rs");
}
