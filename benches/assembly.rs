//! Assembly of the 66-dof brake: what it costs to get `K0`, `K_FF`, `K_LD` for a new `mu`.
//!
//! Both roads sum `K(p) = sum_g c_g(p) T_g` (groups of terms by coefficient product, pre-summed,
//! sparse: `model_core::__private::assembly::Groups`).
//!
//! - `generated_reassemble`: `brake.mu = x; brake.reassemble(&mut buffers)` (rewrites only the
//!   groups' patterns of `K_FF` and `K_LD`, into caller-owned buffers);
//! - `runtime_reassemble`: `set(mu, x); reassemble(&mut buffers)` on the runtime
//!   road (same engine, tables by quadrature);
//! - `copy_floor_changed`: copying exactly the entries of the groups a new `mu` changes into the
//!   buffers, the least a re-assembly can cost;
//! - `terms_cached`: the term-by-term sum the engine ran before the groups (156 terms, 23,408
//!   table entries, every part zeroed and summed), for comparison;
//! - `generated`: `specs::HeavyVehicleAirDisc` (brake_model!, integrals baked at compile time),
//!   `brake.mu = x; brake.stiffness_parts()` into `SMatrix<f64, 66, 66>`;
//! - `generated_dyn`: the same through the `Model` trait (into `DMatrix`);
//! - `runtime_from_scratch`: `RuntimeModel::new(&spec)` (check, plan, quadrature) and assembly;
//! - `runtime_quadrature`: `recompute_tables()` (every integral by quadrature) and assembly;
//! - `runtime_cached`: `set(mu, x); stiffness_parts()` on cached tables;
//! - `copy_floor_*`: copying the three output matrices, the least any road can cost.
//!
//! Before timing, every road is asserted to give the same matrices.

mod common;

use common::MUS;
use criterion::{criterion_group, criterion_main, Criterion};
use model_core::__private::assembly::{GroupedTables, Reassembly};
use model_core::__private::check::{self, CheckOptions};
use model_core::__private::{bake, Block, Method, Part, Plan};
use model_core::{brakes, Model, RuntimeModel, StiffnessParts};
use nalgebra::DMatrix;
use std::hint::black_box;

fn assembly(c: &mut Criterion) {
    let spec = brakes::calibrated();
    let mut runtime = common::brake66();
    // Resolved once: every setting below is by slot, as a study sets it.
    let mu_key = runtime.slot("mu").unwrap();
    let mut generated = specs::HeavyVehicleAirDisc::default();

    // Same matrices on every road (outside the timed loops), at a mu other than the default.
    let mu = 0.41;
    runtime.set(mu_key, mu).unwrap();
    generated.mu = mu;
    let mut spec_mu = spec.clone();
    spec_mu.set_param("mu", mu);
    let scratch = RuntimeModel::new(&spec_mu).unwrap();
    common::assert_same_matrices("runtime cached vs from scratch", &runtime, &scratch, 0.0);
    common::assert_same_matrices(
        "generated vs runtime quadrature",
        &generated,
        &runtime,
        1e-9,
    );
    let (k0, kff, kld) = generated.stiffness_parts();
    let dynamic = Model::stiffness_parts(&generated);
    assert_eq!(k0.as_slice(), dynamic.k0.as_slice());
    assert_eq!(kff.as_slice(), dynamic.kff.as_slice());
    assert_eq!(kld.as_slice(), dynamic.kld.as_slice());
    let mut parts = runtime.reassembly();
    runtime.set(mu_key, 0.2).unwrap();
    runtime.reassemble(&mut parts);
    runtime.set(mu_key, mu).unwrap();
    let again = runtime.reassemble(&mut parts).clone();
    assert_eq!(again, runtime.stiffness_parts(), "reassemble");
    let mut gen_parts = generated.reassembly();
    generated.mu = 0.2;
    generated.reassemble(&mut gen_parts);
    generated.mu = mu;
    assert_eq!(
        generated.reassemble(&mut gen_parts),
        &Model::stiffness_parts(&generated)
    );

    // The old road: every term summed into zeroed parts, on the same quadrature tables.
    let checked = check::check_with(&spec, CheckOptions::default()).unwrap();
    let baked = bake(&checked, &Plan::new(&checked), Method::Quadrature);
    let n = checked.ndof();
    let mut values: Vec<f64> = runtime.coefficients().iter().map(|c| c.value).collect();
    let mu_slot = runtime
        .coefficients()
        .iter()
        .position(|c| c.name == "mu")
        .unwrap();
    let terms_cached = |values: &[f64]| {
        let t = baked.tables();
        let sum = |part| {
            let mut m = DMatrix::zeros(n, n);
            t.add_part(part, values, m.as_mut_slice(), n);
            m
        };
        StiffnessParts {
            k0: sum(Part::K0),
            kff: sum(Part::Kff),
            kld: sum(Part::Kld),
        }
    };
    let (old, new) = (terms_cached(&values), runtime.stiffness_parts());
    for (x, y) in [
        (&old.k0, &new.k0),
        (&old.kff, &new.kff),
        (&old.kld, &new.kld),
    ] {
        assert!(common::rel_diff(x, y) <= 1e-14, "terms vs groups");
    }

    // The entries a new mu changes: every group of the generated model that uses mu.
    let (view, gvalues) = Model::groups(&generated).unwrap();
    // An owned copy, so that the timed loops may change `generated`.
    let owned = GroupedTables {
        build: view.build,
        n: view.n,
        parts: view.parts.to_vec(),
        slot_starts: view.slot_starts.to_vec(),
        slots: view.slots.to_vec(),
        run_starts: view.run_starts.to_vec(),
        runs: view.runs.to_vec(),
        values: view.values.to_vec(),
    };
    let groups = owned.groups();
    let mu_gen = generated
        .coefficients()
        .iter()
        .position(|c| c.name == "mu")
        .unwrap();
    let changed: Vec<usize> = (0..groups.len())
        .filter(|&g| groups.slots(g).contains(&mu_gen))
        .collect();
    let changed_entries: usize = changed.iter().map(|&g| groups.nnz(g)).sum();
    let all_entries: usize = (0..groups.len()).map(|g| groups.nnz(g)).sum();
    assert_eq!(gvalues.len(), generated.coefficients().len());
    let term_entries: usize = baked
        .terms
        .iter()
        .map(|t| match t.block {
            Block::Dense { table, .. } => baked.dense[table].len(),
            Block::Outer { row, col } => baked.vectors[row].len() * baked.vectors[col].len(),
            Block::Entry { .. } => 1,
        })
        .sum();
    eprintln!(
        "assembly66: {} terms ({term_entries} table entries) in {} groups ({all_entries} entries); {} groups ({changed_entries} entries) depend on mu",
        baked.terms.len(),
        groups.len(),
        changed.len()
    );
    let mut floor = Reassembly::new(n).into_parts();

    let mut g = c.benchmark_group("assembly66");
    let mut i = 0usize;
    let mut next_mu = move || {
        i = (i + 1) % MUS.len();
        MUS[i]
    };

    g.bench_function("generated", |b| {
        b.iter(|| {
            generated.mu = next_mu();
            black_box(black_box(&generated).stiffness_parts())
        })
    });
    g.bench_function("generated_dyn", |b| {
        b.iter(|| {
            generated.mu = next_mu();
            black_box(Model::stiffness_parts(black_box(&generated)))
        })
    });
    g.bench_function("runtime_from_scratch", |b| {
        b.iter(|| {
            let mut s = spec.clone();
            s.set_param("mu", next_mu());
            let m = RuntimeModel::new(black_box(&s)).unwrap();
            black_box(m.stiffness_parts())
        })
    });
    g.bench_function("runtime_quadrature", |b| {
        b.iter(|| {
            runtime.set(mu_key, next_mu()).unwrap();
            runtime.recompute_tables();
            black_box(runtime.stiffness_parts())
        })
    });
    g.bench_function("runtime_cached", |b| {
        b.iter(|| {
            runtime.set(mu_key, next_mu()).unwrap();
            black_box(black_box(&runtime).stiffness_parts())
        })
    });
    g.bench_function("runtime_reassemble", |b| {
        b.iter(|| {
            runtime.set(mu_key, next_mu()).unwrap();
            black_box(runtime.reassemble(&mut parts));
        })
    });
    g.bench_function("generated_reassemble", |b| {
        b.iter(|| {
            generated.mu = next_mu();
            black_box(black_box(&generated).reassemble(&mut gen_parts));
        })
    });
    g.bench_function("terms_cached", |b| {
        b.iter(|| {
            values[mu_slot] = next_mu();
            black_box(terms_cached(black_box(&values)))
        })
    });
    g.bench_function("copy_floor_changed", |b| {
        b.iter(|| {
            for &k in &changed {
                let m = match groups.part(k) {
                    Part::Kff => &mut floor.kff,
                    _ => &mut floor.kld,
                };
                let out = m.as_mut_slice();
                for r in groups.runs(k) {
                    out[r.col * n + r.row..][..r.len]
                        .copy_from_slice(&groups.values[r.offset..][..r.len]);
                }
            }
            black_box(&mut floor);
        })
    });
    let out = generated.stiffness_parts();
    g.bench_function("copy_floor_smatrix", |b| {
        b.iter(|| black_box(*black_box(&out)))
    });
    let out_dyn: StiffnessParts = runtime.stiffness_parts();
    g.bench_function("copy_floor_dmatrix", |b| {
        b.iter(|| black_box(black_box(&out_dyn).clone()))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = common::criterion();
    targets = assembly
}
criterion_main!(benches);
