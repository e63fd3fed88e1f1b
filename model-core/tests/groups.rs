//! The grouped engine (`K(p) = sum_g c_g(p) T_g`) against the term-by-term sum it replaces,
//! against central differences, and against what the plan implies for its groups and patterns.

use model_core::__private::assembly::{GroupedTables, Groups, Method, Reassembly};
use model_core::__private::check::{self, CheckOptions, CheckedSpec};
use model_core::__private::{bake, Baked, Block, Integrand, Part, Plan};
use model_core::spec::Spec;
use model_core::{brakes, Model, RuntimeModel};
use std::collections::{BTreeSet, HashMap};

mod common;
use common::set_named;

const PARTS: [Part; 6] = [
    Part::Mass,
    Part::K0,
    Part::Kff,
    Part::Kld,
    Part::Damping,
    Part::KImag,
];

/// The brakes the tests run on: the paper's two sets, and the damped variant of the specs
/// crate (Rayleigh, modal ratios, loss factors, dashpots) as a difference from the first.
fn brakes() -> Vec<Spec> {
    let damped_text = include_str!("../../specs/brakes/heavy_vehicle_damped.toml");
    let base = include_str!("../../examples/heavy_vehicle.toml");
    let damped = model_core::__private::variant::spec_from_texts(
        damped_text,
        &[("../../examples/heavy_vehicle.toml", base)],
    )
    .expect("the damped variant resolves");
    vec![brakes::calibrated(), brakes::appendix_b(), damped]
}

fn checked(spec: &Spec) -> CheckedSpec {
    check::check_with(spec, CheckOptions::default()).expect("a valid brake")
}

/// `||a - b||_max / ||b||_max` (absolute when `b` is zero).
fn rel_max(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let d = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let s = b.iter().map(|x| x.abs()).fold(0.0, f64::max);
    if s == 0.0 {
        d
    } else {
        d / s
    }
}

/// One part summed term by term on the old road (the engine's term loop over `baked`).
fn term_sum(baked: &Baked, part: Part, values: &[f64], n: usize) -> Vec<f64> {
    let mut out = vec![0.0; n * n];
    baked.tables().add_part(part, values, &mut out, n);
    out
}

/// One part written by the groups.
fn grouped_sum(groups: Groups<'_>, part: Part, values: &[f64], n: usize) -> Vec<f64> {
    let mut out = vec![0.0; n * n];
    groups.write_part(part, values, &mut out, n);
    out
}

#[test]
fn grouped_assembly_equals_the_term_by_term_sum() {
    for spec in brakes() {
        let c = checked(&spec);
        let n = c.ndof();
        let values: Vec<f64> = c.coefficients().iter().map(|k| k.value).collect();
        for method in [Method::Exact, Method::Quadrature] {
            let baked = bake(&c, &Plan::new(&c), method);
            let grouped = GroupedTables::new(&baked, n);
            let g = grouped.groups();
            for part in PARTS {
                let old = term_sum(&baked, part, &values, n);
                let new = grouped_sum(g, part, &values, n);
                let e = rel_max(&new, &old);
                assert!(e <= 1e-14, "{} {method:?} {part:?}: {e:e}", spec.name);
                // The additive road and entries() give the same matrix.
                let mut added = vec![0.0; n * n];
                g.add_part(part, &values, &mut added, n);
                assert!(rel_max(&added, &old) <= 1e-14, "{part:?} add_part");
                let mut from_entries = vec![0.0; n * n];
                for k in (0..g.len()).filter(|&k| g.part(k) == part) {
                    let coef = g.coefficient(k, &values);
                    for (r, col, v) in g.entries(k) {
                        from_entries[col * n + r] += coef * v;
                    }
                }
                assert!(rel_max(&from_entries, &old) <= 1e-14, "{part:?} entries");
            }
        }
    }
}

#[test]
fn the_same_baked_tables_give_the_same_groups_bit_for_bit() {
    let spec = brakes::calibrated();
    let c = checked(&spec);
    let baked = bake(&c, &Plan::new(&c), Method::Exact);
    let a = GroupedTables::new(&baked, c.ndof());
    let b = GroupedTables::new(&baked.clone(), c.ndof());
    assert_eq!(a, b);
    let bits = |g: &GroupedTables| g.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b));
    // The runtime road on exact integrals runs exactly these groups.
    let runtime = RuntimeModel::with(&spec, CheckOptions::default(), Method::Exact).unwrap();
    let (g, values) = runtime.groups().expect("a runtime model has groups");
    assert_eq!(g, a.groups());
    assert_eq!(
        values,
        c.coefficients().iter().map(|k| k.value).collect::<Vec<_>>()
    );
}

/// The entries a term's block covers, `(col, row)`, from the plan and the body layout alone.
fn footprint(c: &CheckedSpec, plan: &Plan, t: usize) -> Vec<(usize, usize)> {
    let term = &plan.terms[t];
    let (rb, cb) = (&c.bodies()[term.row], &c.bodies()[term.col]);
    match plan.tables[term.table].integrand {
        Integrand::Entry { i, j } => vec![(cb.offset + j, rb.offset + i)],
        Integrand::Product { .. } | Integrand::Point { .. } => (0..cb.basis.len())
            .flat_map(|j| (0..rb.basis.len()).map(move |i| (cb.offset + j, rb.offset + i)))
            .collect(),
    }
}

/// A group's key: its part and sorted coefficient slots.
type Key = (Part, Vec<usize>);

#[test]
fn groups_and_patterns_are_what_the_plan_implies() {
    for spec in brakes() {
        let c = checked(&spec);
        let plan = Plan::new(&c);
        let baked = bake(&c, &plan, Method::Quadrature);
        let grouped = GroupedTables::new(&baked, c.ndof());
        let g = grouped.groups();
        // One group per distinct (part, product), in plan order of first appearance, each
        // keeping the union of its terms' blocks.
        let mut order: Vec<Key> = Vec::new();
        let mut cover: HashMap<Key, BTreeSet<(usize, usize)>> = HashMap::new();
        for (t, term) in plan.terms.iter().enumerate() {
            let mut slots = term.slots.clone();
            slots.sort_unstable();
            let key = (term.part, slots);
            if !cover.contains_key(&key) {
                order.push(key.clone());
            }
            cover
                .entry(key)
                .or_default()
                .extend(footprint(&c, &plan, t));
        }
        assert_eq!(g.len(), order.len(), "{}", spec.name);
        for (k, key) in order.iter().enumerate() {
            assert_eq!((g.part(k), g.slots(k).to_vec()), key.clone());
            let entries: BTreeSet<(usize, usize)> =
                g.entries(k).map(|(r, col, _)| (col, r)).collect();
            assert_eq!(g.nnz(k), entries.len(), "an entry stored twice");
            assert_eq!(&entries, &cover[key], "{}: group {k} {key:?}", spec.name);
        }
        // Within a part, each entry is assigned by exactly one group (the first that touches it).
        for part in PARTS {
            let mut assigned: BTreeSet<(usize, usize)> = BTreeSet::new();
            let mut all: BTreeSet<(usize, usize)> = BTreeSet::new();
            for k in (0..g.len()).filter(|&k| g.part(k) == part) {
                for r in g.runs(k) {
                    for i in 0..r.len {
                        let e = (r.col, r.row + i);
                        if r.assign {
                            assert!(assigned.insert(e), "{e:?} assigned twice");
                            assert!(!all.contains(&e), "{e:?} assigned after an add");
                        } else {
                            assert!(all.contains(&e), "{e:?} added before it was assigned");
                        }
                        all.insert(e);
                    }
                }
            }
            assert_eq!(assigned, all);
        }
    }
}

#[test]
fn the_paper_brakes_friction_parts_are_three_groups() {
    // K_FF = mu N0 F summed over both linings: one group; K_LD = mu k_l h (disc rows) and
    // mu k_l t (pad rows): two groups. Of the 4,800 friction entries the plan holds (two linings,
    // 20 x 20 blocks), the two linings' disc-disc blocks coincide: 1,200 + 1,200 + 1,600 remain.
    let c = checked(&brakes::calibrated());
    let name = |s: usize| c.coefficients()[s].name.clone();
    let baked = bake(&c, &Plan::new(&c), Method::Quadrature);
    let grouped = GroupedTables::new(&baked, c.ndof());
    let g = grouped.groups();
    let friction: Vec<(Part, Vec<String>, usize)> = (0..g.len())
        .filter(|&k| matches!(g.part(k), Part::Kff | Part::Kld))
        .map(|k| {
            (
                g.part(k),
                g.slots(k).iter().map(|&s| name(s)).collect(),
                g.nnz(k),
            )
        })
        .collect();
    let mut friction_terms = 0;
    for t in &baked.terms {
        if let (Part::Kff | Part::Kld, Block::Dense { table, cols }) = (t.part, t.block) {
            friction_terms += baked.dense[table].len();
            assert_eq!(cols, 20);
        }
    }
    assert_eq!(friction_terms, 4800);
    assert_eq!(friction.len(), 3, "{friction:?}");
    let find = |part: Part, has: &str| {
        friction
            .iter()
            .find(|(p, s, _)| *p == part && s.iter().any(|x| x == has))
            .map(|f| f.2)
    };
    assert_eq!(find(Part::Kff, "n0"), Some(1200));
    assert_eq!(find(Part::Kld, "t"), Some(1600));
    let disc_rows = friction
        .iter()
        .find(|(p, s, _)| *p == Part::Kld && !s.iter().any(|x| x == "t"));
    assert_eq!(disc_rows.map(|f| f.2), Some(1200));
}

#[test]
fn derivatives_equal_central_differences_for_every_coefficient() {
    for spec in brakes() {
        let c = checked(&spec);
        let n = c.ndof();
        let baked = bake(&c, &Plan::new(&c), Method::Quadrature);
        let grouped = GroupedTables::new(&baked, n);
        let g = grouped.groups();
        let values: Vec<f64> = c.coefficients().iter().map(|k| k.value).collect();
        for (slot, coefficient) in c.coefficients().iter().enumerate() {
            // Every product is linear in each distinct slot: the central difference is exact but
            // for rounding (scaled by 1/h).
            let h = 1e-3 * values[slot].abs().max(1e-300);
            let at = |x: f64, part| {
                let mut v = values.clone();
                v[slot] = x;
                term_sum(&baked, part, &v, n)
            };
            for part in PARTS {
                let mut d = vec![0.0; n * n];
                g.add_part_derivative(part, &values, slot, &mut d, n);
                let (plus, minus) = (at(values[slot] + h, part), at(values[slot] - h, part));
                let fd: Vec<f64> = plus
                    .iter()
                    .zip(&minus)
                    .map(|(p, m)| (p - m) / (2.0 * h))
                    .collect();
                let scale = plus.iter().map(|x| x.abs()).fold(0.0, f64::max) / h;
                let err = d
                    .iter()
                    .zip(&fd)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(
                    err <= 1e-9 * scale.max(1e-300),
                    "{}: d{part:?}/d{} off by {err:e} (scale {scale:e})",
                    spec.name,
                    coefficient.name
                );
                // A coefficient a part does not use has a zero derivative there.
                let used = (0..g.len()).any(|k| g.part(k) == part && g.slots(k).contains(&slot));
                if !used {
                    assert!(d.iter().all(|&x| x == 0.0));
                }
            }
        }
    }
}

#[test]
fn coefficient_derivative_counts_a_repeated_slot_per_occurrence() {
    let parts = [Part::K0];
    let groups = Groups {
        build: 0,
        n: 1,
        parts: &parts,
        slot_starts: &[0, 3],
        slots: &[0, 0, 1],
        run_starts: &[0, 0],
        runs: &[],
        values: &[],
    };
    let v = [3.0, 5.0];
    assert_eq!(groups.coefficient(0, &v), 45.0);
    assert_eq!(groups.coefficient_derivative(0, &v, 0), 30.0); // d(x^2 y)/dx = 2 x y
    assert_eq!(groups.coefficient_derivative(0, &v, 1), 9.0);
    assert_eq!(groups.coefficient_derivative(0, &v, 2), 0.0);
}

#[test]
fn reassembly_equals_stiffness_parts_bit_for_bit_after_each_change() {
    let bits = |m: &nalgebra::DMatrix<f64>| m.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for spec in brakes() {
        let mut model = RuntimeModel::new(&spec).unwrap();
        let mut r = model.reassembly();
        let mut dynamic = Reassembly::new(model.ndof());
        for (name, value) in [
            ("mu", 0.6),
            ("mu", 0.6),
            ("k_p6", 1e9),
            ("n0", 2e5),
            ("mu", 0.1),
        ] {
            if model.coefficients().iter().all(|c| c.name != name) {
                continue;
            }
            set_named(&mut model, name, value).unwrap();
            let expected = model.stiffness_parts();
            let got = model.reassemble(&mut r);
            for (a, b) in [
                (&got.k0, &expected.k0),
                (&got.kff, &expected.kff),
                (&got.kld, &expected.kld),
            ] {
                assert_eq!(bits(a), bits(b), "{}: after {name} = {value}", spec.name);
            }
            assert_eq!(Model::reassemble(&model, &mut dynamic), &expected);
        }
        // Buffers of another size, or written by another model, are rebuilt.
        let mut small = Reassembly::new(3);
        assert_eq!(model.reassemble(&mut small), &model.stiffness_parts());
        let other = RuntimeModel::new(&brakes::appendix_b()).unwrap();
        let mut shared = other.reassembly();
        other.reassemble(&mut shared);
        assert_eq!(model.reassemble(&mut shared), &model.stiffness_parts());
        // New tables with the same coefficient values (another geometry) are rewritten too.
        let mut longer = spec.clone();
        for b in &mut longer.bodies {
            if let model_core::spec::BodyKind::Pad(p) = &mut b.kind {
                p.length *= 1.1;
            }
        }
        let mut moved = RuntimeModel::new(&longer).unwrap();
        for c in model.coefficients() {
            set_named(&mut moved, &c.name, c.value).unwrap();
        }
        let got = moved.reassemble(&mut shared).clone();
        assert_eq!(got, moved.stiffness_parts());
        assert_ne!(got.k0, model.stiffness_parts().k0);
    }
}
