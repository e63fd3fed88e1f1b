//! `squeal` with spec files that carry units and variants written as differences: they read as
//! the SI spec they stand for (same modes), and unit or override mistakes are usage errors that
//! name the field.

mod support;
use support::*;

use std::path::PathBuf;

fn text(b: &[u8]) -> String {
    String::from_utf8(b.to_vec()).expect("utf-8")
}

/// A fresh directory holding the given files.
fn dir(test: &str, files: &[(&str, &str)]) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cli-units-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    for (name, body) in files {
        std::fs::write(d.join(name), body).unwrap();
    }
    d
}

/// The modes of `squeal analyze --json` on the given arguments.
fn modes(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["analyze", "--json"];
    all.extend_from_slice(args);
    let o = squeal(&all);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&text(&o.stdout)).unwrap();
    v["modes"].clone()
}

fn example() -> String {
    format!("{}/examples/heavy_vehicle.toml", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn spec_with_units_reads_back_as_the_si_spec() {
    let o = squeal(&["spec", "--units"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let with_units = text(&o.stdout);
    assert!(with_units.contains("length = \"0.25 m\""), "{with_units}");
    assert!(
        with_units.contains("value = \"1.215e10 N/m^2\""),
        "{with_units}"
    );
    let d = dir("spec", &[("u.toml", &with_units)]);
    let u = d.join("u.toml");
    assert_eq!(
        modes(&["--spec", u.to_str().unwrap()]),
        modes(&["--spec", &example()])
    );
}

#[test]
fn a_variant_file_equals_the_full_file_it_stands_for() {
    let variant = format!(
        "base = {:?}\nname = \"Slippery\"\n[[params]]\nname = \"mu\"\nvalue = 0.5\n\
         [[linings]]\npad = \"inner\"\npreload = \"80 kN/m\"\n",
        example()
    );
    let full = std::fs::read_to_string(example())
        .unwrap()
        .replacen("value = 0.35", "value = 0.5", 1)
        .replacen("preload = \"n0\"\nform = \"paper\"\nrotation = \"forward\"\nlining_deformation = true\nfollower_force = true\n\n[[springs]]", "preload = 8e4\nform = \"paper\"\nrotation = \"forward\"\nlining_deformation = true\nfollower_force = true\n\n[[springs]]", 1);
    assert!(full.contains("preload = 8e4"));
    let d = dir("variant", &[("v.toml", &variant), ("full.toml", &full)]);
    let (v, f) = (d.join("v.toml"), d.join("full.toml"));
    assert_eq!(
        modes(&["--spec", v.to_str().unwrap()]),
        modes(&["--spec", f.to_str().unwrap()])
    );
}

#[test]
fn unit_and_override_mistakes_are_usage_errors_naming_the_field() {
    let bad_unit = std::fs::read_to_string(example()).unwrap().replacen(
        "length = 0.25",
        "length = \"250 N/m\"",
        1,
    );
    let bad_override = format!(
        "base = {:?}\n[[bodies]]\nname = \"outr\"\nlength = \"200 mm\"\n",
        example()
    );
    let d = dir(
        "bad",
        &[("unit.toml", &bad_unit), ("over.toml", &bad_override)],
    );
    let o = squeal(&["analyze", "--spec", d.join("unit.toml").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("bodies.outer.length: expects a length (m), got N/m"),
        "{e}"
    );
    let o = squeal(&["analyze", "--spec", d.join("over.toml").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = text(&o.stderr);
    assert!(
        e.contains("no body named \"outr\" in the base (did you mean `outer`?)"),
        "{e}"
    );
}
