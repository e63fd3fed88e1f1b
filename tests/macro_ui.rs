//! Compile-fail suite of `brake_model!`: each `tests/ui/*.rs` is a wrong brake, each `.stderr`
//! the errors it must produce (on the offending token, naming the field and the value).

#[test]
fn wrong_brakes_do_not_compile() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
