//! One test per validation rule: each problem names the field path and the offending value.

use model_core::brakes;
use model_core::check::{check, Problems, MAX_FUNCTIONS};
use model_core::spec::*;

fn problems(spec: &Spec) -> Vec<String> {
    match check(spec) {
        Ok(_) => panic!("spec should be rejected"),
        Err(Problems(p)) => p.iter().map(|p| p.to_string()).collect(),
    }
}

/// Asserts that some problem mentions the path and every fragment.
fn assert_problem(spec: &Spec, path: &str, fragments: &[&str]) {
    let all = problems(spec);
    assert!(
        all.iter()
            .any(|p| p.starts_with(&format!("{path}:")) && fragments.iter().all(|f| p.contains(f))),
        "no problem at `{path}` containing {fragments:?}; got {all:#?}"
    );
}

fn body_mut<'a>(spec: &'a mut Spec, name: &str) -> &'a mut BodyKind {
    &mut spec
        .bodies
        .iter_mut()
        .find(|b| b.name == name)
        .unwrap()
        .kind
}

fn pad_mut<'a>(spec: &'a mut Spec, name: &str) -> &'a mut Pad {
    match body_mut(spec, name) {
        BodyKind::Pad(p) => p,
        _ => unreachable!(),
    }
}

fn disc_mut(spec: &mut Spec) -> &mut Disc {
    match body_mut(spec, "disc") {
        BodyKind::Disc(d) => d,
        _ => unreachable!(),
    }
}

#[test]
fn the_built_in_brakes_are_valid() {
    check(&brakes::calibrated()).unwrap();
    check(&brakes::appendix_b()).unwrap();
}

#[test]
fn non_finite_numbers_are_rejected() {
    let mut s = brakes::calibrated();
    pad_mut(&mut s, "outer").length = f64::NAN;
    disc_mut(&mut s).ei = f64::INFINITY.into();
    s.params[0].value = f64::NEG_INFINITY;
    assert_problem(&s, "bodies.outer.length", &["finite", "NaN"]);
    assert_problem(&s, "bodies.disc.ei", &["finite", "inf"]);
    assert_problem(&s, "params.mu", &["finite", "-inf"]);
}

#[test]
fn zero_or_negative_where_positive_is_required() {
    let mut s = brakes::calibrated();
    pad_mut(&mut s, "outer").length = -0.25;
    disc_mut(&mut s).ei = 0.0.into();
    pad_mut(&mut s, "inner").mass = (-7.873).into();
    s.springs[4].stiffness[0] = 0.0.into();
    assert_problem(&s, "bodies.outer.length", &["> 0", "-0.25"]);
    assert_problem(&s, "bodies.disc.ei", &["> 0", "got 0"]);
    assert_problem(&s, "bodies.inner.mass", &["> 0", "-7.873"]);
    assert_problem(&s, "springs[4].stiffness[0]", &["> 0", "got 0"]);
}

#[test]
fn a_negative_parameter_is_reported_where_it_is_used() {
    let mut s = brakes::calibrated();
    s.set_param("k_l", -1.0);
    assert_problem(
        &s,
        "linings[0].stiffness",
        &["> 0", "-1", "parameter `k_l`"],
    );
}

#[test]
fn negative_friction_is_rejected() {
    let mut s = brakes::calibrated();
    s.linings[1].friction = (-0.1).into();
    assert_problem(
        &s,
        "linings[1].friction",
        &["friction coefficient", ">= 0", "-0.1"],
    );
}

#[test]
fn a_spring_outside_its_body_is_rejected() {
    let mut s = brakes::calibrated();
    s.springs[4].at[0] = 0.2;
    assert_problem(
        &s,
        "springs[4].at[0]",
        &["0.2", "outside `outer`", "[-0.125, 0.125]"],
    );
}

#[test]
fn a_lining_outside_the_disc_is_rejected() {
    let mut s = brakes::calibrated();
    pad_mut(&mut s, "outer").centre = 0.6;
    assert_problem(&s, "linings[0].pad", &["outside the disc", "0.725"]);
}

#[test]
fn a_ground_lining_needs_a_span_inside_the_disc() {
    let mut s = brakes::calibrated();
    s.linings[0].pad = GROUND.into();
    assert_problem(&s, "linings[0].span", &["needs a span"]);
    s.linings[0].span = Some([-0.7, 0.1]);
    assert_problem(&s, "linings[0].span", &["outside the disc", "-0.7"]);
    s.linings[0].span = Some([0.1, -0.1]);
    assert_problem(&s, "linings[0].span", &["x0 < x1", "[0.1, -0.1]"]);
}

#[test]
fn unknown_bodies_are_named_with_a_suggestion() {
    let mut s = brakes::calibrated();
    s.springs[0].b = "fingr".into();
    s.linings[0].pad = "outr".into();
    assert_problem(
        &s,
        "springs[0].b",
        &["unknown body `fingr`", "did you mean `finger`"],
    );
    assert_problem(
        &s,
        "linings[0].pad",
        &["unknown body `outr`", "did you mean `outer`"],
    );
}

#[test]
fn unknown_parameters_are_named_with_a_suggestion() {
    let mut s = brakes::calibrated();
    s.linings[0].friction = "mu2".into();
    assert_problem(
        &s,
        "linings[0].friction",
        &["unknown parameter `mu2`", "did you mean `mu`"],
    );
}

#[test]
fn duplicate_body_names_are_rejected() {
    let mut s = brakes::calibrated();
    s.bodies[2].name = "outer".into();
    assert_problem(&s, "bodies[2].name", &["duplicate body name `outer`"]);
}

#[test]
fn an_odd_disc_count_is_rejected() {
    let mut s = brakes::calibrated();
    disc_mut(&mut s).functions = 21;
    assert_problem(&s, "bodies.disc.functions", &["even", "got 21"]);
}

#[test]
fn a_pad_needs_two_functions() {
    let mut s = brakes::calibrated();
    pad_mut(&mut s, "inner").functions = 1;
    assert_problem(&s, "bodies.inner.functions", &[">= 2", "got 1"]);
}

#[test]
fn spring_arrays_of_unequal_length_are_rejected() {
    let mut s = brakes::calibrated();
    s.springs[0].stiffness.pop();
    assert_problem(&s, "springs[0].stiffness", &["has 6 values", "7 positions"]);
    let mut s = brakes::calibrated();
    s.springs[1].at_b = Some(vec![0.0; 3]);
    assert_problem(&s, "springs[1].at_b", &["has 3 positions", "`at` has 7"]);
}

#[test]
fn a_body_nothing_holds_is_rejected() {
    let mut s = brakes::calibrated();
    // The finger side caliper keeps its springs to the pad but loses those to the housing;
    // the housing then still holds, the finger through the pad. Drop the pad springs too.
    s.springs.retain(|sp| sp.b != "finger");
    assert_problem(
        &s,
        "bodies.finger",
        &["nothing holds", "translation and rotation", "singular"],
    );
    let mut s = brakes::calibrated();
    s.springs
        .retain(|sp| !(sp.a == "piston_a" || sp.b == "piston_a"));
    assert_problem(&s, "bodies.piston_a", &["nothing holds its translation"]);
}

#[test]
fn a_pitching_body_needs_two_distinct_points() {
    let mut s = brakes::calibrated();
    // The housing's ground springs at one point only, and nothing else pins its pitch.
    s.springs
        .retain(|sp| !(sp.a == "housing" && sp.b == "finger"));
    s.springs.retain(|sp| sp.b != "housing");
    s.springs
        .iter_mut()
        .find(|sp| sp.a == "housing")
        .unwrap()
        .at = vec![0.15];
    let all = problems(&s);
    assert!(
        all.iter().any(|p| p.starts_with("bodies.housing:")),
        "{all:#?}"
    );
}

#[test]
fn huge_counts_are_refused_before_anything_is_allocated() {
    let mut s = brakes::calibrated();
    disc_mut(&mut s).functions = usize::MAX - 1;
    pad_mut(&mut s, "outer").functions = 5_000_000;
    assert_problem(
        &s,
        "bodies.disc.functions",
        &[&format!("<= {MAX_FUNCTIONS}")],
    );
    assert_problem(&s, "bodies.outer.functions", &["5000000"]);
    assert_problem(&s, "bodies", &["exceed the limit"]);
}

#[test]
fn every_problem_is_reported_at_once() {
    let mut s = brakes::calibrated();
    disc_mut(&mut s).functions = 7;
    pad_mut(&mut s, "outer").ei = (-1.0).into();
    s.springs[2].a = "nowhere".into();
    let all = problems(&s);
    assert!(all.len() >= 3, "{all:#?}");
    let text = check(&s).unwrap_err().to_string();
    assert!(
        text.contains("bodies.disc.functions")
            && text.contains("bodies.outer.ei")
            && text.contains("springs[2].a")
    );
}

#[test]
fn a_second_disc_and_self_springs_are_rejected() {
    let mut s = brakes::calibrated();
    let mut d = s.bodies[0].clone();
    d.name = "disc2".into();
    s.bodies.push(d);
    s.springs[9].b = "piston_b".into();
    assert_problem(&s, "bodies[7]", &["one disc", "disc2"]);
    assert_problem(&s, "springs[9].b", &["to itself"]);
}

#[test]
fn toml_specs_round_trip_and_unknown_fields_are_named() {
    let s = brakes::calibrated();
    let text = toml::to_string(&s).unwrap();
    let back: Spec = toml::from_str(&text).unwrap();
    assert_eq!(back, s);
    let bad = text.replacen("thickness", "thicknes", 1);
    let err = toml::from_str::<Spec>(&bad).unwrap_err().to_string();
    assert!(err.contains("thicknes"), "{err}");
}

#[test]
fn one_bad_length_is_one_problem() {
    let mut s = brakes::calibrated();
    pad_mut(&mut s, "outer").length = -0.25;
    let all = problems(&s);
    assert_eq!(all.len(), 1, "{all:#?}");
    assert!(all[0].starts_with("bodies.outer.length:"));
}
