//! Compile-fail suite of quantities with units in `brake_model!`: each `tests/ui_units/*.rs` is a
//! unit mistake (a wrong dimension, an unknown unit, a parameter used with two dimensions, ...),
//! each `.stderr` the error it must produce, on the quantity's tokens and naming the field.

#[test]
fn unit_mistakes_do_not_compile() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui_units/*.rs");
}
