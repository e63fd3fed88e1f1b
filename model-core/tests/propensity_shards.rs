//! Shards as hostile input (issue 18, reliability 2, 3 and 7): every tally a run writes passes
//! `Tally::check`; a mutated one (numbers set to extremes, counts bumped, keys removed, added or
//! renamed) is refused, or passes and merges into figures within their ranges; never a panic.
//! And the share of untrusted samples a run may hold.

use model_core::__private::studies::propensity::tally::{
    Contribution, Tally, MAX_UNTRUSTED_PERCENT,
};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRng, TestRunner};
use serde_json::{json, Value};

/// Sample `i` of a synthetic run of two inputs: every field of the tally gets entries (two
/// families in some samples, Sobol base samples below 10, one untrusted sample).
fn contribution(i: u64) -> Contribution {
    let squeals = i % 3 != 0;
    let (mut families, mut nds, mut bands) = (Vec::new(), Vec::new(), Vec::new());
    if squeals {
        let k = 5 + (i % 3) as u32;
        families.push(format!("{k} forward"));
        nds.push(k);
        bands.push(8 + (i % 2) as i32);
        if i % 5 == 0 {
            families.push("9 backward".to_string());
            nds.push(9);
            bands.push(11);
        }
    }
    Contribution {
        index: i,
        units: vec![
            ((i * 37) % 100) as f64 / 100.0 + 0.005,
            ((i * 61) % 100) as f64 / 100.0 + 0.005,
        ],
        max_growth: if squeals {
            10.0 * (1 + i % 7) as f64
        } else {
            -1.0 - (i % 5) as f64
        },
        squeals,
        families,
        nodal_diameters: nds,
        bands,
        sobol: (i < 10).then(|| (i % 2 == 0, vec![i % 4 == 0, squeals])),
        untrusted: i == 13,
    }
}

/// The tally of samples `range` of the synthetic run.
fn shard(range: std::ops::Range<u64>) -> Tally {
    let mut t = Tally::new(vec!["mu".into(), "k_l".into()]);
    for i in range {
        t.add(&contribution(i));
    }
    t
}

/// Sobol base samples of the synthetic run.
const SOBOL: u64 = 10;

#[test]
fn the_tallies_a_run_writes_pass_the_check() {
    let (a, b) = (shard(0..20), shard(20..40));
    a.check([0, 20], SOBOL).unwrap();
    b.check([20, 40], SOBOL).unwrap();
    assert_eq!(a.untrusted, 1);
    let mut m = b.clone();
    m.merge(&a).unwrap();
    m.check([0, 40], SOBOL).unwrap();
    assert_eq!(m.samples + m.untrusted, 40);
    // A shard outside its slice, or a slice it does not fill, is not one a run writes.
    assert!(a.check([20, 40], SOBOL).is_err());
}

/// `mutate(shard)` as JSON, then the check's verdict (`None`: not even a tally).
fn verdict(t: &Tally, mutate: impl FnOnce(&mut Value)) -> Option<Result<Tally, String>> {
    let mut v = serde_json::to_value(t).unwrap();
    mutate(&mut v);
    let t: Tally = serde_json::from_value(v).ok()?;
    Some(t.check([0, 20], SOBOL).map(|()| t))
}

fn refused(t: &Tally, field: &str, mutate: impl FnOnce(&mut Value)) {
    match verdict(t, mutate) {
        Some(Err(e)) => assert!(e.contains(field), "`{field}` not in {e}"),
        other => panic!("{field}: not refused: {other:?}"),
    }
}

#[test]
fn the_shard_mutations_of_the_issue_are_refused_naming_the_field() {
    let a = shard(0..20);
    // A joint cell in a growth bin the growth histogram lacks panicked in the rank correlation.
    refused(&a, "tally.joint[0]", |v| v["joint"][0]["995000"] = json!(1));
    refused(&a, "tally.squeal = 25", |v| v["squeal"] = json!(25));
    refused(&a, "tally.samples", |v| v["samples"] = json!(u64::MAX));
    refused(&a, "tally.families[\"5 forward\"] = 999", |v| {
        v["families"]["5 forward"] = json!(999)
    });
    refused(&a, "tally.bands", |v| v["bands"]["30530"] = json!(1));
    refused(&a, "tally.families", |v| {
        v["families"]["8 sideways"] = json!(1)
    });
    refused(&a, "tally.nodal_diameters", |v| {
        v["nodal_diameters"]["5"] = json!(1)
    });
    refused(&a, "tally.growth", |v| v["growth"]["-1201"] = json!(1));
    refused(&a, "tally.sobol.n", |v| v["sobol"]["n"] = json!(11));
    refused(&a, "tally.ranges", |v| v["ranges"] = json!([[0, 25]]));
    refused(&a, "tally.untrusted", |v| v["untrusted"] = json!(2));
    // A sum past 2^64 - 1 is an error, not a wrap: the check refuses such a shard, and the
    // merge itself sums with checks and leaves the tally unchanged.
    let mut big = a.clone();
    big.samples = u64::MAX - 1;
    let mut m = shard(20..40);
    let before = m.clone();
    assert!(m.merge(&big).unwrap_err().contains("2^64"));
    assert_eq!(m, before);
}

/// Numbers a mutation puts in: boundaries, off-by-ones, extremes of both integer types, and
/// numbers no count can be.
fn extreme(k: usize) -> Value {
    let list = [
        json!(0),
        json!(1),
        json!(2),
        json!(19),
        json!(20),
        json!(21),
        json!(25),
        json!(999),
        json!(5_000),
        json!(995_000),
        json!(1u64 << 32),
        json!(1u64 << 63),
        json!(u64::MAX - 1),
        json!(u64::MAX),
        json!(-1),
        json!(i64::MIN),
        json!(1e308),
        json!(-0.5),
        json!(7.25),
    ];
    list[k % list.len()].clone()
}

/// Keys a mutation adds or renames to: valid and invalid bins, bands, families, strata.
fn key(k: usize) -> String {
    const KEYS: [&str; 16] = [
        "999",
        "-999",
        "0",
        "-1",
        "1201",
        "-1201",
        "5000",
        "995000",
        "1000000",
        "x",
        "",
        "8 forward",
        "8 sideways",
        "-",
        "3054",
        "4294967296 standing",
    ];
    KEYS[k % KEYS.len()].to_string()
}

/// JSON pointers of every number and every object or array in `v`.
fn slots(v: &Value, at: String, numbers: &mut Vec<String>, containers: &mut Vec<String>) {
    let esc = |k: &str| k.replace('~', "~0").replace('/', "~1");
    match v {
        Value::Number(_) => numbers.push(at),
        Value::Object(m) => {
            containers.push(at.clone());
            for (k, x) in m {
                slots(x, format!("{at}/{}", esc(k)), numbers, containers);
            }
        }
        Value::Array(a) => {
            containers.push(at.clone());
            for (i, x) in a.iter().enumerate() {
                slots(x, format!("{at}/{i}"), numbers, containers);
            }
        }
        _ => {}
    }
}

/// One mutation `(op, target, arg)` of the shard document.
fn mutate(v: &mut Value, (op, target, arg): (u8, usize, usize)) {
    let (mut numbers, mut containers) = (Vec::new(), Vec::new());
    slots(v, String::new(), &mut numbers, &mut containers);
    match op {
        // A number set to an extreme.
        0 | 1 if !numbers.is_empty() => {
            let at = &numbers[target % numbers.len()];
            *v.pointer_mut(at).unwrap() = extreme(arg);
        }
        // A count bumped by a little or by a lot.
        2 if !numbers.is_empty() => {
            let at = &numbers[target % numbers.len()];
            let x = v.pointer_mut(at).unwrap();
            let by = [1i128, -1, 2, 20, -20][arg % 5];
            if let Some(n) = x.as_u64() {
                let n = n as i128 + by;
                *x = if n < 0 {
                    json!(n as i64)
                } else {
                    json!(n as u64)
                };
            }
        }
        // A key or element removed, added or renamed.
        _ if !containers.is_empty() => {
            let at = &containers[target % containers.len()];
            match v.pointer_mut(at).unwrap() {
                Value::Object(m) => {
                    let keys: Vec<String> = m.keys().cloned().collect();
                    match op {
                        3 if !keys.is_empty() => {
                            m.remove(&keys[arg % keys.len()]);
                        }
                        4 if !keys.is_empty() => {
                            let old = m.remove(&keys[arg % keys.len()]).unwrap();
                            m.insert(key(arg / 7), old);
                        }
                        _ => {
                            m.insert(key(arg), extreme(arg / 11));
                        }
                    }
                }
                Value::Array(a) => match op {
                    3 if !a.is_empty() => {
                        a.remove(arg % a.len());
                    }
                    _ => {
                        let copy = a.get(arg % a.len().max(1)).cloned();
                        a.push(copy.unwrap_or_else(|| extreme(arg)));
                    }
                },
                _ => {}
            }
        }
        _ => {}
    }
}

/// Every figure of a tally computed, none panicking; with `sane`, each within its range.
fn figures(t: &Tally, sane: bool) {
    let p = t.probability();
    let fam = t.family_estimates();
    let bands = t.band_estimates();
    let nd: Vec<_> = t
        .nodal_diameters
        .keys()
        .map(|&k| t.nodal_diameter_estimate(k))
        .collect();
    let q: Vec<_> = [0.0, 0.05, 0.5, 0.99, 1.0]
        .map(|q| t.growth_quantile(q))
        .to_vec();
    let rho = t.rank_correlations();
    let _ = t.sobol_indices();
    if !sane {
        return;
    }
    let estimates = std::iter::once(p)
        .chain(fam.iter().map(|f| f.1))
        .chain(bands.iter().map(|b| b.1))
        .chain(nd);
    for e in estimates {
        assert!(e.count <= t.samples, "count {} of {}", e.count, t.samples);
        assert!((0.0..=1.0).contains(&e.p), "P = {}", e.p);
        assert!(e.lo <= e.p && e.p <= e.hi && e.hi <= 1.0, "{e:?}");
    }
    for g in q.into_iter().flatten() {
        let (lo, hi) = (t.growth_min.unwrap(), t.growth_max.unwrap());
        assert!(lo <= g && g <= hi, "quantile {g} outside [{lo}, {hi}]");
    }
    for r in rho.into_iter().flatten() {
        assert!(r.abs() <= 1.0 + 1e-12, "rho = {r}");
    }
}

#[test]
fn mutated_shards_are_refused_or_merge_into_figures_within_their_ranges() {
    let (a, b) = (shard(0..20), shard(20..40));
    let base = serde_json::to_value(&a).unwrap();
    // Seeded: the same 400 cases on every run.
    let config = Config {
        cases: 400,
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner = TestRunner::new_with_rng(
        config.clone(),
        TestRng::deterministic_rng(config.rng_algorithm),
    );
    let ops = proptest::collection::vec((0u8..6, any::<usize>(), any::<usize>()), 1..4);
    let accepted = std::cell::Cell::new(0usize);
    runner
        .run(&ops, |ops| {
            let mut v = base.clone();
            for op in ops {
                mutate(&mut v, op);
            }
            let Ok(t) = serde_json::from_value::<Tally>(v) else {
                return Ok(());
            };
            // Unchecked, nothing panics (the CLI never reports such a tally).
            figures(&t, false);
            let mut m = b.clone();
            if m.merge(&t).is_ok() {
                figures(&m, false);
            }
            if t.check([0, 20], SOBOL).is_err() {
                return Ok(());
            }
            accepted.set(accepted.get() + 1);
            figures(&t, true);
            let mut m = b.clone();
            m.merge(&t).expect("two checked, disjoint shards merge");
            m.check([0, 40], SOBOL)
                .expect("their merge passes the check");
            figures(&m, true);
            Ok(())
        })
        .unwrap();
    // Some mutations leave a consistent tally (a sum-neutral edit, a removed empty entry): the
    // accepting side of the property is exercised too.
    assert!(accepted.get() > 0, "no mutated shard passed the check");
}

#[test]
fn more_than_one_percent_untrusted_has_no_result() {
    assert_eq!(MAX_UNTRUSTED_PERCENT, 1);
    let t = |samples, untrusted| Tally {
        samples,
        untrusted,
        ..Tally::default()
    };
    assert!(t(99, 1).check_trust().is_ok());
    assert!(t(0, 0).check_trust().is_ok());
    let e = t(98, 2).check_trust().unwrap_err();
    assert!(e.contains("2 of 100 samples cannot be trusted"), "{e}");
    assert!(t(0, 40).check_trust().is_err());
    // No overflow at the extremes.
    assert!(t(u64::MAX, u64::MAX).check_trust().is_err());
}
