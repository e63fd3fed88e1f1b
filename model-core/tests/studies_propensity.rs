//! Squeal propensity (issue 11): the probability of the 8-nodal-diameter family against its exact
//! onset, the Wilson interval's 1/sqrt(N) shrinkage, Sobol indices where one input decides,
//! thread-count independence and the exact merge of shards.

use model_core::__private::matrix_model::{MatrixModel, MatrixPart};
use model_core::__private::studies::propensity::{
    parse_vary, propensity, Criterion, Method, Propensity, PropensityOptions, SampleRecord,
    Scatter, Tally,
};
use model_core::modes::complex_modes;
use model_core::studies::Control;
use model_core::{brakes, Model, RuntimeModel};
use nalgebra::DMatrix;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

mod common;
use common::set_named;

fn brake() -> RuntimeModel {
    RuntimeModel::new(&brakes::calibrated()).unwrap()
}

fn run_with(
    model: &RuntimeModel,
    scatter: &[Scatter],
    options: &PropensityOptions,
) -> (Propensity, Vec<SampleRecord>) {
    let stop = Arc::new(AtomicBool::new(false));
    let mut records = Vec::new();
    let mut keep = |r: &SampleRecord| {
        records.push(r.clone());
        Ok(())
    };
    let run = propensity(
        model,
        scatter,
        options,
        &Control::new().with_stop(stop.clone()),
        &mut keep,
    )
    .unwrap();
    (run, records)
}

/// Whether a mode of 8 nodal diameters squeals at this `mu`, from the full vector solve and the
/// classifier of `complex_modes` (not the propensity study's values-only road).
fn eight_squeals(model: &mut RuntimeModel, mu: f64) -> bool {
    set_named(model, "mu", mu).unwrap();
    complex_modes(model)
        .unwrap()
        .unstable()
        .any(|m| m.nodal_diameters() == Some(8))
}

/// The onset of the 8-diameter family in [0.1, 0.5] by bisection, after checking on a grid that
/// the family squeals exactly above one value there (so the probability is the fraction above).
fn eight_onset() -> f64 {
    let mut m = brake();
    let grid: Vec<bool> = (0..=40)
        .map(|i| eight_squeals(&mut m, 0.1 + 0.01 * i as f64))
        .collect();
    let first = grid.iter().position(|&b| b).expect("squeals somewhere");
    assert!(first > 0, "already squeals at 0.1");
    assert!(grid[first..].iter().all(|&b| b), "not one onset: {grid:?}");
    let (mut lo, mut hi) = (0.1 + 0.01 * (first - 1) as f64, 0.1 + 0.01 * first as f64);
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if eight_squeals(&mut m, mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn eight_diameter_probability_is_the_share_above_its_onset() {
    let onset = eight_onset();
    let exact = (0.5 - onset) / 0.4;
    assert!((0.3..0.9).contains(&exact), "onset {onset}");
    let model = brake();
    let scatter = [parse_vary("mu=uniform(0.1,0.5)").unwrap()];
    let mut options = PropensityOptions::new(Method::MonteCarlo, 20_000, 1);
    options.sobol_samples = 0;
    let (big, records) = run_with(&model, &scatter, &options);
    let e = big.tally.nodal_diameter_estimate(8);
    // Sample by sample, the count is exactly the samples drawn above the onset: the study's
    // values-only road and its vectors classify as the full solve does.
    let above = records.iter().filter(|r| r.inputs[0] > onset).count() as u64;
    assert_eq!(e.count, above);
    // The uniform draws themselves: their mean is 0.3 within 4 standard errors.
    let mean = records.iter().map(|r| r.inputs[0]).sum::<f64>() / records.len() as f64;
    assert!(
        (mean - 0.3).abs() < 4.0 * 0.4 / 12f64.sqrt() / (20_000f64).sqrt(),
        "{mean}"
    );
    assert!(
        e.lo <= exact && exact <= e.hi,
        "N = 20000: {exact} outside [{}, {}]",
        e.lo,
        e.hi
    );
    // 20 fixed seeds at N = 2000: the 95 % interval holds the exact value at least 17 times.
    let mut inside = 0;
    let mut widths = Vec::new();
    for seed in 1..=20u64 {
        let mut o = PropensityOptions::new(Method::MonteCarlo, 2_000, seed);
        o.sobol_samples = 0;
        let (run, _) = run_with(&model, &scatter, &o);
        let e = run.tally.nodal_diameter_estimate(8);
        inside += (e.lo <= exact && exact <= e.hi) as usize;
        widths.push(e.hi - e.lo);
    }
    assert!(inside >= 17, "{inside} of 20 intervals hold {exact}");
    // The width shrinks as 1/sqrt(N): ten times the samples, sqrt(10) = 3.16 times narrower
    // (the mean width over the seeds, against the one at N = 20000).
    let mean = widths.iter().sum::<f64>() / widths.len() as f64;
    let ratio = mean / (e.hi - e.lo);
    assert!(
        (3.16 * 0.9..3.16 * 1.1).contains(&ratio),
        "width ratio {ratio}"
    );
}

#[test]
fn sobol_indices_find_the_one_input_that_decides() {
    // mu in [0, 0.2] crosses the first onset (no friction, no squeal); k_p6 moves by 1e-6
    // relative, far too little to move any onset across a sample.
    let model = brake();
    let k = model
        .coefficients()
        .iter()
        .find(|c| c.name == "k_p6")
        .unwrap()
        .value;
    let scatter = [
        parse_vary("mu=uniform(0,0.2)").unwrap(),
        parse_vary(&format!(
            "k_p6=uniform({},{})",
            k * (1.0 - 1e-6),
            k * (1.0 + 1e-6)
        ))
        .unwrap(),
    ];
    let mut options = PropensityOptions::new(Method::Sobol, 1024, 5);
    options.sobol_samples = 1024;
    let (run, _) = run_with(&model, &scatter, &options);
    let p = run.tally.probability().p;
    assert!(
        (0.05..0.95).contains(&p),
        "the indicator must vary: P = {p}"
    );
    let s = run.tally.sobol_indices().unwrap();
    assert!((s[0].first - 1.0).abs() < 0.1, "S_mu = {}", s[0].first);
    assert!((s[0].total - 1.0).abs() < 0.1, "ST_mu = {}", s[0].total);
    assert!(s[1].first.abs() < 0.02, "S_k = {}", s[1].first);
    assert!(s[1].total.abs() < 0.02, "ST_k = {}", s[1].total);
    // The growth rate rises with mu: a strong positive rank correlation, none for k_p6.
    let rho = run.tally.rank_correlations();
    assert!(rho[0].unwrap() > 0.5, "{rho:?}");
}

fn small_case() -> (RuntimeModel, Vec<Scatter>) {
    (
        brake(),
        vec![
            parse_vary("mu=triangular(0.1,0.3,0.5)").unwrap(),
            parse_vary("k_l=normal(1.215e10,1e9)[1e10,1.4e10]").unwrap(),
        ],
    )
}

#[test]
fn one_thread_and_two_threads_give_the_same_result() {
    let (model, scatter) = small_case();
    for method in [Method::MonteCarlo, Method::LatinHypercube, Method::Sobol] {
        let mut options = PropensityOptions::new(method, 200, 3);
        options.sobol_samples = 40;
        let pool = |n| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .unwrap()
        };
        let (a, ra) = pool(1).install(|| run_with(&model, &scatter, &options));
        let (b, rb) = pool(2).install(|| run_with(&model, &scatter, &options));
        assert_eq!(a, b, "{method:?}");
        assert_eq!(ra, rb, "{method:?}");
        assert_eq!(ra.len(), 200);
        assert!(ra.windows(2).all(|w| w[0].index + 1 == w[1].index));
    }
}

#[test]
fn merged_shards_equal_one_run() {
    let (model, scatter) = small_case();
    let mut options = PropensityOptions::new(Method::LatinHypercube, 240, 9);
    options.sobol_samples = 50;
    options.criterion = Criterion::MinGrowth(50.0);
    let (whole, _) = run_with(&model, &scatter, &options);
    let shards: Vec<Tally> = (0..3)
        .map(|k| {
            run_with(&model, &scatter, &options.clone().shard(k, 3))
                .0
                .tally
        })
        .collect();
    // Any order, and through JSON as the CLI writes the shard files.
    // Every shard a run writes passes the check a merge makes (issue 18).
    for (k, t) in shards.iter().enumerate() {
        let range = options.clone().shard(k as u64, 3).range;
        t.check(range, options.sobol_samples).unwrap();
        assert_eq!(t.untrusted, 0);
    }
    let mut merged: Tally =
        serde_json::from_str(&serde_json::to_string(&shards[2]).unwrap()).unwrap();
    merged.merge(&shards[0]).unwrap();
    merged.merge(&shards[1]).unwrap();
    assert_eq!(merged, whole.tally);
    assert_eq!(merged.ranges, vec![[0, 240]]);
    merged.check([0, 240], options.sobol_samples).unwrap();
    // The same shard twice is refused.
    assert!(merged.merge(&shards[1]).is_err());
}

#[test]
fn latin_hypercube_strata_hold_one_sample_each() {
    let model = brake();
    let scatter = [parse_vary("mu=uniform(0.2,0.4)").unwrap()];
    let mut options = PropensityOptions::new(Method::LatinHypercube, 50, 2);
    options.sobol_samples = 0;
    let (_, records) = run_with(&model, &scatter, &options);
    let mut strata: Vec<usize> = records
        .iter()
        .map(|r| ((r.inputs[0] - 0.2) / 0.2 * 50.0) as usize)
        .collect();
    strata.sort_unstable();
    assert_eq!(strata, (0..50).collect::<Vec<_>>());
}

#[test]
fn bad_declarations_against_the_model_are_errors() {
    let model = brake();
    let run = |s: &str| {
        let stop = Arc::new(AtomicBool::new(false));
        propensity(
            &model,
            &[parse_vary(s).unwrap()],
            &PropensityOptions::new(Method::MonteCarlo, 4, 1),
            &Control::new().with_stop(stop.clone()),
            &mut |_| Ok(()),
        )
        .map(|_| ())
        .unwrap_err()
        .to_string()
    };
    assert!(run("nope=uniform(0,1)").contains("nope"));
    // Friction must be >= 0: a normal reaches negative values unless truncated.
    let e = run("mu=normal(0.35,0.05)");
    assert!(
        e.contains("scatter[0] (mu)") && e.contains("truncate"),
        "{e}"
    );
    // The bound crossed and a truncation that fixes it, in the --vary syntax (issue 18).
    assert!(
        e.contains("normal(0.35, 0.05) reaches below 0, which mu does not allow")
            && e.contains("`mu=normal(0.35,0.05)[0,0.55]`"),
        "{e}"
    );
    let e = run("mu=uniform(-0.1,0.3)");
    assert!(
        e.contains("reaches below 0") && e.contains("[0,0.3]`"),
        "{e}"
    );
    // An untruncated tail never prints the largest double (-1.797e308, or its 309 digits).
    for s in [
        "mu=normal(0.35,0.05)",
        "mu=normal(-1e300,1e300)",
        "mu=uniform(-1e300,0.3)",
        "k_l=normal(1.2e10,1e10)",
        "k_l=uniform(-1e300,1e10)",
    ] {
        let e = run(s);
        let digits = e
            .split(|c: char| !c.is_ascii_digit())
            .map(str::len)
            .max()
            .unwrap_or(0);
        assert!(digits < 20 && !e.contains("e308"), "{s}: {e}");
        assert!(e.lines().all(|l| l.len() <= 120), "{s}: {e}");
    }
    let e = run("k_l=normal(1.2e10,1e10)");
    assert!(e.contains("reaches 0 and below"), "{e}");
    // Truncated, the same normal is fine.
    let stop = Arc::new(AtomicBool::new(false));
    let ok = propensity(
        &model,
        &[parse_vary("mu=normal(0.35,0.05)[0,1]").unwrap()],
        &PropensityOptions::new(Method::MonteCarlo, 4, 1),
        &Control::new().with_stop(stop.clone()),
        &mut |_| Ok(()),
    );
    assert!(ok.is_ok());
}

#[test]
fn a_stop_request_ends_the_run_with_what_was_done() {
    let model = brake();
    let scatter = [parse_vary("mu=uniform(0.2,0.4)").unwrap()];
    let mut options = PropensityOptions::new(Method::MonteCarlo, 100_000, 1);
    options.sobol_samples = 0;
    let stop = Arc::new(AtomicBool::new(false));
    let mut seen = 0u64;
    let mut count = |_: &SampleRecord| {
        seen += 1;
        if seen == 10 {
            stop.store(true, std::sync::atomic::Ordering::Relaxed);
        }
        Ok(())
    };
    let run = propensity(
        &model,
        &scatter,
        &options,
        &Control::new().with_stop(stop.clone()),
        &mut count,
    )
    .unwrap();
    assert!(run.stopped);
    assert!(run.tally.samples >= 10 && run.tally.samples < 100_000);
    assert_eq!(run.tally.ranges, vec![[0, run.tally.samples]]);
}

/// The minimal 2-dof model of Hoffmann et al. with mass `m` (kg) on both dofs.
fn minimal(m: f64, k: f64) -> MatrixModel {
    let k0 = DMatrix::from_row_slice(2, 2, &[k, 0.3 * k, 0.3 * k, 1.5 * k]);
    let k_mu = DMatrix::from_row_slice(2, 2, &[0.0, -k, 0.0, 0.0]);
    MatrixModel::new(
        "minimal",
        DMatrix::identity(2, 2) * m,
        k0,
        None,
        vec![MatrixPart {
            coefficient: "mu".into(),
            value: 0.3,
            stiffness: Some(k_mu),
            damping: None,
        }],
    )
    .unwrap()
}

#[test]
fn samples_that_cannot_be_trusted_are_counted_not_tallied() {
    // Issue 18: with M = 1e300 I every other command stops ("residual 1.6e-1 ... cannot be
    // trusted"); propensity reported "squeals in 0 of 40". Every sample is untrusted now, the
    // run stops once the share is past its limit whatever the rest gives, and has no result.
    let scatter = [parse_vary("mu=uniform(0.1,0.9)").unwrap()];
    let mut options = PropensityOptions::new(Method::MonteCarlo, 100_000, 1);
    options.sobol_samples = 0;
    let run = |model: &MatrixModel, options: &PropensityOptions| {
        propensity(model, &scatter, options, &Control::new(), &mut |_| Ok(())).unwrap()
    };
    let bad = run(&minimal(1e300, 1.0), &options);
    let t = &bad.tally;
    assert_eq!(t.samples, 0);
    assert!(
        t.untrusted > 1000 && t.untrusted < 100_000,
        "{}",
        t.untrusted
    );
    assert!(bad.stopped);
    assert!(t.check_trust().is_err());
    t.check([0, 100_000], 0).unwrap();
    let first = bad.first_untrusted.expect("the first untrusted sample");
    assert_eq!(first.index, 0);
    let why = first.untrusted.unwrap();
    assert!(
        why.contains("residual") && why.contains("cannot be trusted"),
        "{why}"
    );
    // A solver failure (the scaled stiffness overflows) is untrusted too, not a usage error.
    options.samples = 40;
    options.range = [0, 40];
    let overflow = run(&minimal(1e-300, 1e300), &options);
    assert_eq!(overflow.tally.untrusted, 40);
    assert!(overflow
        .first_untrusted
        .unwrap()
        .untrusted
        .unwrap()
        .contains("overflow"));
    // The same model in SI units: every sample trusted, squealing above mu0 = 0.508333.
    let good = run(&minimal(1.0, 1.0), &options);
    assert_eq!((good.tally.samples, good.tally.untrusted), (40, 0));
    assert!(good.first_untrusted.is_none());
    assert!(good.tally.check_trust().is_ok());
    assert!(
        good.tally.squeal > 10 && good.tally.squeal < 30,
        "{}",
        good.tally.squeal
    );
}
