//! The check behind the suites' `every_test_file_is_built`: with `autotests = false` a test file
//! that no harness includes would silently never run.

use std::path::Path;

/// The `*.rs` files directly in `dir` that are neither included by the harness (a
/// `#[path = "file.rs"]` line of `harness`) nor the `path` of a `[[test]]` in `manifest`;
/// panics if the harness `name` itself is not such a path (the manifest was not read right).
pub fn unbuilt(dir: &str, name: &str, harness: &str, manifest: &str) -> Vec<String> {
    let included: Vec<&str> = harness
        .lines()
        .filter_map(|l| l.trim().strip_prefix("#[path = \""))
        .filter_map(|l| l.strip_suffix("\"]"))
        .collect();
    let targets: Vec<&str> = manifest
        .lines()
        .filter_map(|l| l.trim().strip_prefix("path = \"tests/"))
        .filter_map(|l| l.strip_suffix('"'))
        .collect();
    assert!(
        targets.contains(&name),
        "{name} is not a [[test]] path of the manifest: {targets:?}"
    );
    let entries = std::fs::read_dir(Path::new(dir)).expect("the tests directory is readable");
    let mut missing: Vec<String> = entries
        .map(|e| {
            e.expect("a readable entry")
                .file_name()
                .to_string_lossy()
                .to_string()
        })
        .filter(|n| n.ends_with(".rs"))
        .filter(|n| !included.contains(&n.as_str()) && !targets.contains(&n.as_str()))
        .collect();
    missing.sort();
    missing
}
