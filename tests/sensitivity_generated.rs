//! Sensitivities of generated models (`brake_model!`, the `specs` crate): the groups road the
//! generator bakes into `static`s equals the dense `derivatives()` road, undamped and with every
//! kind of damping, and the runtime brake of the same spec (exact integrals) agrees.

use model_core::__private::assembly::Method;
use model_core::__private::check::CheckOptions;
use model_core::__private::studies::sensitivity::{sensitivities_of, Road, Sensitivity};
use model_core::modes::{solve_model, Want};
use model_core::{Model, RuntimeModel};

/// Worst entry difference, each against the largest `|ds/dp|` of its coefficient's column.
fn column_relative(a: &Sensitivity, b: &Sensitivity) -> f64 {
    assert_eq!(a.ds.shape(), b.ds.shape());
    let mut worst = 0.0f64;
    for p in 0..b.ds.ncols() {
        let scale = b.ds.column(p).iter().map(|z| z.norm()).fold(0.0, f64::max);
        for j in 0..b.ds.nrows() {
            let d = (a.ds[(j, p)] - b.ds[(j, p)]).norm();
            worst = worst.max(if scale > 0.0 { d / scale } else { d });
        }
    }
    worst
}

fn check<M: Model + Clone>(what: &str, generated: &M) {
    assert!(generated.groups().is_some(), "{what}: generated groups");
    let sol = solve_model(generated, Want::BOTH).unwrap();
    let fast = sensitivities_of(generated, &sol, Road::Groups).unwrap();
    let dense = sensitivities_of(generated, &sol, Road::Derivatives).unwrap();
    let err = column_relative(&fast, &dense);
    println!("{what}: groups vs derivatives {err:.2e}");
    assert!(err < 1e-10, "{what}: {err:e}");
    // The runtime brake of the same spec, from its own solve (vectors agree to round-off).
    let spec = generated.spec().unwrap();
    let runtime = RuntimeModel::with(&spec, CheckOptions::default(), Method::Exact).unwrap();
    let sol = solve_model(&runtime, Want::BOTH).unwrap();
    let other = sensitivities_of(&runtime, &sol, Road::Groups).unwrap();
    let err = column_relative(&fast, &other);
    println!("{what}: generated vs runtime {err:.2e}");
    assert!(err < 1e-8, "{what}: {err:e}");
}

#[test]
fn generated_groups_road_equals_the_derivatives_road_and_the_runtime_brake() {
    check("undamped", &specs::HeavyVehicleAirDisc::default());
    check(
        "every kind of damping",
        &specs::HeavyVehicleAirDiscDamped::default(),
    );
}
