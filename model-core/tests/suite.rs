//! model-core's integration tests in one test binary: each file of `tests/` is a module here
//! (`cargo test -p model-core --test suite validation::` runs one file's tests). One binary
//! instead of seventeen builds and links the library's generic code once (issue 8, item 9) and
//! lets the harness run every file's tests side by side on all cores. `sweep_memory.rs` stays a
//! binary of its own: it counts allocations with a global allocator.
//!
//! The files are unchanged and still compile on their own; `every_test_file_is_built` fails
//! when a new file in `tests/` is neither a module here nor a `[[test]]` of Cargo.toml.

// Each file declares its own `mod common;` so that it still compiles on its own; here the
// helpers are compiled once per file that uses them.
#![allow(clippy::duplicate_mod)]

#[path = "foundation_brake.rs"]
mod foundation_brake;
#[path = "foundation_closed_forms.rs"]
mod foundation_closed_forms;
#[path = "groups.rs"]
mod groups;
#[path = "input_bounds.rs"]
mod input_bounds;
#[path = "matrix_factors.rs"]
mod matrix_factors;
#[path = "matrix_large.rs"]
mod matrix_large;
#[path = "matrix_model.rs"]
mod matrix_model;
#[path = "modes_damped.rs"]
mod modes_damped;
#[path = "modes_degenerate.rs"]
mod modes_degenerate;
#[path = "mutation.rs"]
mod mutation;
#[path = "mutation_bases.rs"]
mod mutation_bases;
#[path = "mutation_matrices.rs"]
mod mutation_matrices;
#[path = "mutation_scatter.rs"]
mod mutation_scatter;
#[path = "mutation_units.rs"]
mod mutation_units;
#[path = "propensity_shards.rs"]
mod propensity_shards;
#[path = "roads_agree.rs"]
mod roads_agree;
#[path = "studies_convergence.rs"]
mod studies_convergence;
#[path = "studies_mechanism.rs"]
mod studies_mechanism;
#[path = "studies_mirror.rs"]
mod studies_mirror;
#[path = "studies_onset.rs"]
mod studies_onset;
#[path = "studies_propensity.rs"]
mod studies_propensity;
#[path = "studies_sensitivity.rs"]
mod studies_sensitivity;
#[path = "studies_shapes.rs"]
mod studies_shapes;
#[path = "studies_sweep.rs"]
mod studies_sweep;
#[path = "validation.rs"]
mod validation;

#[path = "support/test_files.rs"]
mod test_files;

/// Every `tests/*.rs` file is a module of this suite or a test target of its own, so that
/// `autotests = false` never leaves a new file unbuilt.
#[test]
fn every_test_file_is_built() {
    let missing = test_files::unbuilt(
        concat!(env!("CARGO_MANIFEST_DIR"), "/tests"),
        "suite.rs",
        include_str!("suite.rs"),
        include_str!("../Cargo.toml"),
    );
    assert!(
        missing.is_empty(),
        "{missing:?} in model-core/tests are not built: add each as a #[path] module of \
         tests/suite.rs or as a [[test]] of model-core/Cargo.toml"
    );
}
