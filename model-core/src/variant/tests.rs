use super::*;
use crate::spec::{BodyKind, Value};

const SI: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../examples/heavy_vehicle.toml"
));

/// A fresh directory with the given files (the paper's brake as `base.toml`).
fn dir(test: &str, files: &[(&str, &str)]) -> PathBuf {
    let d = std::env::temp_dir().join(format!("variant-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("base.toml"), SI).unwrap();
    for (name, text) in files {
        let path = d.join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    d
}

fn paper() -> Spec {
    toml::from_str(SI).unwrap()
}

fn load(test: &str, variant: &str) -> Result<Spec, LoadError> {
    let d = dir(test, &[("variant.toml", variant)]);
    load_spec(&d.join("variant.toml"))
}

fn override_problems(test: &str, variant: &str) -> Vec<String> {
    match load(test, variant) {
        Err(LoadError::Variant(VariantError::Override { problems, .. })) => problems,
        other => panic!("expected override problems, got {other:?}"),
    }
}

fn set_pad_length(spec: &mut Spec, name: &str, length: f64) {
    let b = spec.bodies.iter_mut().find(|b| b.name == name).unwrap();
    let BodyKind::Pad(p) = &mut b.kind else {
        panic!("{name} is no pad")
    };
    p.length = length;
}

#[test]
fn short_pads_as_a_difference_equal_the_full_declaration() {
    let got = load(
        "short",
        r#"
base = "base.toml"
name = "ShortPads"

[[bodies]]
name = "outer"
length = "200 mm"

[[bodies]]
name = "inner"
length = 0.20
"#,
    )
    .unwrap();
    // The full declaration, edited on the Spec itself: an independent road.
    let mut want = paper();
    want.name = "ShortPads".into();
    set_pad_length(&mut want, "outer", 0.2);
    set_pad_length(&mut want, "inner", 0.2);
    assert_eq!(format!("{got:?}"), format!("{want:?}"));
}

#[test]
fn a_file_without_base_loads_as_before() {
    let d = dir("plain", &[]);
    assert_eq!(load_spec(&d.join("base.toml")).unwrap(), paper());
    let r = resolve(&d.join("base.toml")).unwrap();
    assert_eq!(r.files, [d.join("base.toml")]);
}

#[test]
fn linings_springs_params_and_pitch() {
    let got = load(
        "lists",
        r#"
base = "base.toml"

[[params]]
name = "mu"
value = 0.5

[[linings]]
pad = "inner"
friction = 0.4
damping = "1 kN s/m^2"

[[springs]]
a = "housing"
b = "ground"
stiffness = ["600 MN/m"]

[[springs]]
a = "outer"
b = "finger"
at = ["32.5 mm", "41.7 mm", "50.8 mm", "60 mm", "69.2 mm", "78.3 mm", "87.5 mm"]
remove = true

[[springs]]
a = "outer"
b = "ground"
at = [-0.125]
stiffness = [4e8]
add = true

[[bodies]]
name = "housing"
[bodies.pitch]
inertia = "0.2 kg m^2"

[[bodies]]
name = "piston_a"
pitch = { length = 0.03 }

[damping]
alpha = "3 Hz"
"#,
    )
    .unwrap();
    let mut want = paper();
    want.set_param("mu", 0.5);
    want.linings[1].friction = Value::Num(0.4);
    want.linings[1].damping = Some(Value::Num(1e3));
    want.springs[6].stiffness = vec![Value::Num(6e8)];
    let mut added = want.springs[4].clone();
    added.at = vec![-0.125];
    want.springs.remove(1);
    want.springs.push(added);
    for (name, pitch) in [("housing", (0.36, Some(0.2))), ("piston_a", (0.03, None))] {
        let b = want.bodies.iter_mut().find(|b| b.name == name).unwrap();
        let BodyKind::Rigid(r) = &mut b.kind else {
            panic!()
        };
        r.pitch = Some(crate::spec::Pitch {
            length: pitch.0,
            inertia: pitch.1.map(Value::Num),
        });
    }
    want.damping = Some(crate::spec::Damping {
        alpha: Value::Num(3.0),
        beta: Value::Num(0.0),
    });
    assert_eq!(format!("{got:?}"), format!("{want:?}"));
}

#[test]
fn bases_chain_and_remove_and_add_bodies() {
    let d = dir(
        "chain",
        &[
            (
                "mid.toml",
                "base = \"base.toml\"\n[[params]]\nname = \"mu\"\nvalue = 0.6\n",
            ),
            (
                "sub/top.toml",
                "base = \"../mid.toml\"\n[[params]]\nname = \"n0\"\nvalue = \"50 kN/m\"\n\
                 [[bodies]]\nname = \"piston_b\"\nremove = true\n\
                 [[bodies]]\nname = \"shim\"\nadd = true\nkind = \"rigid\"\nmass = \"200 g\"\n",
            ),
        ],
    );
    let r = resolve(&d.join("sub/top.toml")).unwrap();
    assert_eq!(
        r.files,
        [
            d.join("sub/top.toml"),
            d.join("sub/../mid.toml"),
            d.join("sub/../base.toml")
        ]
    );
    let got: Spec = {
        let mut v = r.value;
        crate::units::normalize_units(&mut v).unwrap();
        v.try_into().unwrap()
    };
    let mut want = paper();
    want.set_param("mu", 0.6);
    want.set_param("n0", 5e4);
    let at = want
        .bodies
        .iter()
        .position(|b| b.name == "piston_b")
        .unwrap();
    want.bodies.remove(at);
    want.bodies.push(crate::spec::Body {
        name: "shim".into(),
        kind: BodyKind::Rigid(crate::spec::Rigid {
            mass: Value::Num(0.2),
            pitch: None,
            centre: 0.0,
        }),
    });
    assert_eq!(got, want);
}

#[test]
fn missing_bodies_and_fields_suggest() {
    let p = override_problems(
        "missing",
        r#"
base = "base.toml"
[[bodies]]
name = "outr"
length = 0.2
[[bodies]]
name = "inner"
lenght = 0.2
[[linings]]
pad = "iner"
friction = 0.3
[[params]]
name = "muu"
value = 0.3
[[springs]]
a = "housing"
b = "ground"
stifness = [1e8]
"#,
    );
    assert_eq!(
        p,
        [
            "bodies[0] of the variant: no body named \"outr\" in the base (did you mean `outer`?)",
            "bodies.inner.lenght: unknown field (did you mean `length`?)",
            "linings[0] of the variant: no lining with pad = \"iner\" in the base (did you mean `inner`?)",
            "params[0] of the variant: no parameter named \"muu\" in the base (did you mean `mu`?)",
            "springs[6].stifness: unknown field (did you mean `stiffness`?)",
        ]
    );
}

#[test]
fn bad_variants() {
    let one = |test: &str, text: &str| {
        let p = override_problems(test, &format!("base = \"base.toml\"\n{text}"));
        assert_eq!(p.len(), 1, "{p:?}");
        p[0].clone()
    };
    let p = one(
        "ambiguous",
        "[[springs]]\na = \"outer\"\nb = \"finger\"\nstiffness = [1.0]\n",
    );
    assert_eq!(
        p,
        "springs[0] of the variant: 2 springs match a = \"outer\", b = \"finger\"; give `at` to choose one"
    );
    let p = one(
        "at",
        "[[springs]]\na = \"outer\"\nb = \"finger\"\nat = [0.1]\nremove = true\n",
    );
    assert!(
        p.contains("no spring with a = \"outer\", b = \"finger\", at = [0.1]"),
        "{p}"
    );
    assert!(p.contains("the at of those are [-0.0325"), "{p}");
    let p = one("kind", "[[bodies]]\nname = \"outer\"\nkind = \"rigid\"\n");
    assert!(
        p.contains("bodies.outer.kind: a body's kind cannot change"),
        "{p}"
    );
    let p = one("noname", "[[bodies]]\nlength = 0.2\n");
    assert!(
        p.contains("give `name` to say which body it changes"),
        "{p}"
    );
    let p = one(
        "dup",
        "[[bodies]]\nname = \"outer\"\nadd = true\nkind = \"pad\"\n",
    );
    assert!(
        p.contains("already has a body with name = \"outer\""),
        "{p}"
    );
    let p = one(
        "rmextra",
        "[[bodies]]\nname = \"outer\"\nremove = true\nlength = 1.0\n",
    );
    assert!(
        p.contains("a removal gives only the matching fields, not length"),
        "{p}"
    );
    let p = one("flag", "[[bodies]]\nname = \"outer\"\nremove = \"yes\"\n");
    assert!(p.contains("`remove` must be true or false"), "{p}");
    let p = one("top", "bodys = []\n");
    assert_eq!(p, "bodys: unknown top-level field (did you mean `bodies`?)");
    let p = one(
        "pitch",
        "[[bodies]]\nname = \"housing\"\npitch = { lenght = 0.3 }\n",
    );
    assert_eq!(
        p,
        "bodies.housing.pitch.lenght: unknown field (did you mean `length`?)"
    );
    let p = one("damp", "[damping]\nalfa = 1.0\n");
    assert_eq!(p, "damping.alfa: unknown field (did you mean `alpha`?)");
}

#[test]
fn cycles_depth_and_missing_files() {
    let d = dir(
        "cycle",
        &[
            ("a.toml", "base = \"b.toml\"\n"),
            ("b.toml", "base = \"a.toml\"\n"),
            ("self.toml", "base = \"self.toml\"\n"),
            ("gone.toml", "base = \"nowhere.toml\"\n"),
            ("num.toml", "base = 3\n"),
            ("bad.toml", "base = \"base.toml\"\n[[bodies]\n"),
        ],
    );
    let e = resolve(&d.join("a.toml")).unwrap_err().to_string();
    let (a, b) = (d.join("a.toml"), d.join("b.toml"));
    assert_eq!(
        e,
        format!(
            "the bases form a cycle: {} -> {} -> {}",
            a.display(),
            b.display(),
            a.display()
        )
    );
    let e = resolve(&d.join("self.toml")).unwrap_err().to_string();
    assert!(e.starts_with("the bases form a cycle"), "{e}");
    let e = resolve(&d.join("gone.toml")).unwrap_err().to_string();
    assert!(
        e.starts_with(&format!("cannot read {}", d.join("nowhere.toml").display())),
        "{e}"
    );
    let e = resolve(&d.join("num.toml")).unwrap_err().to_string();
    assert!(e.contains("`base` must be the name of a TOML file"), "{e}");
    let e = resolve(&d.join("bad.toml")).unwrap_err().to_string();
    assert!(e.contains("bad.toml is not valid TOML"), "{e}");

    // A chain of MAX_BASE_DEPTH bases resolves; one more is refused.
    let mut files = Vec::new();
    for i in 1..=MAX_BASE_DEPTH + 1 {
        let base = if i == 1 {
            "base.toml".to_string()
        } else {
            format!("v{}.toml", i - 1)
        };
        files.push((format!("v{i}.toml"), format!("base = \"{base}\"\n")));
    }
    let refs: Vec<(&str, &str)> = files
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    let d = dir("depth", &refs);
    let deepest_ok = d.join(format!("v{MAX_BASE_DEPTH}.toml"));
    assert_eq!(load_spec(&deepest_ok).unwrap(), paper());
    let e = resolve(&d.join(format!("v{}.toml", MAX_BASE_DEPTH + 1)))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&format!("more than {MAX_BASE_DEPTH} bases")),
        "{e}"
    );
}

#[test]
fn unit_errors_after_merging_name_the_field() {
    match load(
        "units",
        "base = \"base.toml\"\n[[bodies]]\nname = \"outer\"\nlength = \"200 N\"\n",
    ) {
        Err(LoadError::Units { problems, .. }) => assert_eq!(
            problems.iter().map(ToString::to_string).collect::<Vec<_>>(),
            ["bodies.outer.length: expects a length (m), got N"]
        ),
        other => panic!("{other:?}"),
    }
}

#[test]
fn spec_errors_keep_their_line_without_a_base() {
    let d = dir(
        "line",
        &[("typo.toml", &SI.replacen("thickness", "thicknes", 1))],
    );
    let e = load_spec(&d.join("typo.toml")).unwrap_err().to_string();
    assert!(e.contains("thicknes") && e.contains("line"), "{e}");
    assert!(spec_from_str(SI).is_ok());
    assert!(spec_from_str("base = \"x.toml\"").is_err());
}

#[test]
fn prepared_text_reads_as_the_merged_spec() {
    let d = dir(
        "prepare",
        &[(
            "v.toml",
            "base = \"base.toml\"\n[[bodies]]\nname = \"outer\"\nlength = \"200 mm\"\n",
        )],
    );
    // No base, no units: the very text (its line numbers stay right).
    assert_eq!(prepare_text(&d.join("base.toml"), SI).unwrap(), SI);
    assert_eq!(
        prepare_text(&d.join("x.toml"), "not [toml").unwrap(),
        "not [toml"
    );
    let v = d.join("v.toml");
    let text = prepare_text(&v, &std::fs::read_to_string(&v).unwrap()).unwrap();
    let got: Spec = toml::from_str(&text).unwrap();
    let mut want = paper();
    set_pad_length(&mut want, "outer", 0.2);
    assert_eq!(got, want);
    let units = SI.replacen("length = 0.25", "length = \"25 cm\"", 1);
    let text = prepare_text(&d.join("u.toml"), &units).unwrap();
    assert_eq!(toml::from_str::<Spec>(&text).unwrap(), paper());
}

#[test]
fn the_only_spring_between_two_bodies_can_move() {
    let got = load(
        "move",
        "base = \"base.toml\"\n[[springs]]\na = \"outer\"\nb = \"ground\"\nat = [\"100 mm\"]\n",
    )
    .unwrap();
    let mut want = paper();
    want.springs[4].at = vec![0.1];
    assert_eq!(got, want);
    // Among several, `at` only chooses: one that matches none is an error, not a move.
    let p = override_problems(
        "nomove",
        "base = \"base.toml\"\n[[springs]]\na = \"outer\"\nb = \"finger\"\nat = [0.1]\nstiffness = [1.0]\n",
    );
    assert_eq!(p.len(), 1, "{p:?}");
    assert!(
        p[0].contains("no spring with a = \"outer\", b = \"finger\", at = [0.1]"),
        "{p:?}"
    );
}
