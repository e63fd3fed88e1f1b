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
    quiet_nested_cargo();
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
    t.compile_fail("tests/ui_units/*.rs");
}

/// trybuild has no setting of its own for this, so the environment it passes on does it:
/// - `CARGO_TERM_QUIET`: its nested cargo streams its stderr into the test run: a `Compiling`
///   line per dependency, and a warning for each `[profile.dev.package.X]` of the workspace
///   (trybuild copies the profiles) whose package the nested project does not build. Quiet
///   cargo prints neither, and still prints errors.
/// - `NO_COLOR` when stderr is not a terminal: trybuild colours its own lines whenever `TERM`
///   allows, so a log file got raw ANSI codes.
///
/// One test in this binary, so no other thread reads the environment meanwhile.
fn quiet_nested_cargo() {
    use std::io::IsTerminal as _;
    std::env::set_var("CARGO_TERM_QUIET", "true");
    if !std::io::stderr().is_terminal() {
        std::env::set_var("NO_COLOR", "1");
    }
}
