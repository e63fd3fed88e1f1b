//! One test per validation rule: each problem names the field path and the offending value.

use model_core::__private::check::{check, Problems, MAX_FUNCTIONS};
use model_core::brakes;
use model_core::spec::*;

mod common;
use common::set_named;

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

/// `Model::set` applies the spec's own rules (one rule table) on the runtime road.
#[test]
fn set_validates_with_the_spec_rules() {
    use model_core::__private::coefficient::Rule;
    use model_core::{CoefficientError, Model, RuntimeModel};
    let mut m = RuntimeModel::new(&brakes::calibrated()).unwrap();
    // `mu` is used only as a friction coefficient: its rule is friction's.
    match set_named(&mut m, "mu", -0.2) {
        Err(CoefficientError::Invalid { name, value, rule }) => {
            assert_eq!((name.as_str(), value, rule), ("mu", -0.2, Rule::Friction));
        }
        other => panic!("{other:?}"),
    }
    let text = set_named(&mut m, "mu", -0.2).unwrap_err().to_string();
    assert!(text.contains("mu") && text.contains("-0.2"), "{text}");
    assert!(text.contains("`rotation`"), "{text}");
    assert_eq!(set_named(&mut m, "mu", 0.0), Ok(()));
    // Zero bending stiffness is refused (it made sweeps run for minutes).
    let e = set_named(&mut m, "bodies.disc.ei", 0.0).unwrap_err();
    assert!(
        matches!(
            &e,
            CoefficientError::Invalid {
                rule: Rule::Positive,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("must be > 0, got 0"), "{e}");
    for bad in [f64::NAN, f64::INFINITY] {
        let e = set_named(&mut m, "k_l", bad).unwrap_err();
        assert!(e.to_string().contains("must be finite"), "{e}");
    }
    // Literal fields by path; preload may be zero, stiffness may not.
    assert_eq!(set_named(&mut m, "n0", 0.0), Ok(()));
    assert!(set_named(&mut m, "springs[6].stiffness[0]", -1.0).is_err());
    assert_eq!(set_named(&mut m, "springs[6].stiffness[0]", 6.0e8), Ok(()));
    // A refused value leaves the model as it was.
    let before = m.coefficients();
    assert!(set_named(&mut m, "k_p6", -3.0).is_err());
    assert_eq!(m.coefficients(), before);
    match set_named(&mut m, "muu", 0.3) {
        Err(CoefficientError::Unknown {
            name,
            suggestion,
            known,
        }) => {
            assert_eq!(name, "muu");
            assert!(suggestion.contains("`mu`"), "{suggestion}");
            assert!(known.contains("bodies.disc.ei"), "{known}");
        }
        other => panic!("{other:?}"),
    }
}

/// Every coefficient has a typed id whose text form parses back to it.
#[test]
fn coefficient_ids_render_and_parse_back() {
    use model_core::{CoefficientId, Model, RuntimeModel};
    let spec = brakes::calibrated();
    let m = RuntimeModel::new(&spec).unwrap();
    let coefs = m.coefficients();
    assert!(coefs.len() > 40);
    for c in &coefs {
        assert_eq!(c.id.render(&spec), c.name);
        assert_eq!(
            CoefficientId::parse(&spec, &c.name),
            Some(c.id),
            "{}",
            c.name
        );
    }
    assert_eq!(CoefficientId::parse(&spec, "bodies.disc.eii"), None);
    assert_eq!(
        CoefficientId::parse(&spec, "springs[99].stiffness[0]"),
        None
    );
    assert_eq!(CoefficientId::parse(&spec, "linings[0].friction]"), None);
}

/// Duplicate checks are hashed, not quadratic: a quarter of a million parameters (50 s before)
/// check, and the one duplicate among them is found.
#[test]
fn many_parameters_are_checked_and_a_duplicate_found() {
    let mut s = brakes::calibrated();
    for i in 0..245_000 {
        s.params.push(Param {
            name: format!("p{i}"),
            value: 1.0,
        });
    }
    assert!(check(&s).is_ok());
    s.params.push(Param {
        name: "p7".into(),
        value: 2.0,
    });
    let all = problems(&s);
    assert_eq!(all.len(), 1, "{all:?}");
    assert!(all[0].contains("duplicate parameter `p7`"), "{}", all[0]);
}

/// Damping in TOML: every field validated with its path, unknown fields named.
#[test]
fn damping_fields_are_validated() {
    let base = toml::to_string(&brakes::calibrated()).unwrap();
    let with = |extra: &str| -> Spec { toml::from_str(&format!("{base}\n{extra}")).unwrap() };
    let s = with("[damping]\nalpha = -1.0\nbeta = nan");
    assert_problem(&s, "damping.alpha", &["must be >= 0", "-1"]);
    assert_problem(&s, "damping.beta", &["must be finite", "NaN"]);
    let err = toml::from_str::<Spec>(&format!("{base}\n[damping]\ngamma = 1.0\n"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("gamma"), "{err}");
    let mut s = brakes::calibrated();
    pad_mut(&mut s, "outer").damping_ratio = Some((-0.01).into());
    disc_mut(&mut s).loss_factor = Some(f64::INFINITY.into());
    s.linings[1].damping = Some((-5.0).into());
    s.springs[0].damping = Some(vec![1.0.into(), 2.0.into()]);
    s.springs[4].damping = Some(vec!["mu".into()]);
    s.params[0].value = -0.1; // `mu`, now also a damping: both rules named
    let all = problems(&s);
    for path in [
        "bodies.outer.damping_ratio",
        "bodies.disc.loss_factor",
        "linings[1].damping",
        "springs[0].damping",
        "springs[4].damping[0]",
    ] {
        assert!(all.iter().any(|p| p.starts_with(path)), "{path}: {all:#?}");
    }
    // Declared zero damping is valid and declares damping.
    let mut s = brakes::calibrated();
    assert!(!s.declares_damping());
    s.damping = Some(Damping {
        alpha: 0.0.into(),
        beta: 0.0.into(),
    });
    assert!(check(&s).is_ok() && s.declares_damping());
    let back: Spec = toml::from_str(&toml::to_string(&s).unwrap()).unwrap();
    assert_eq!(back, s);
}
