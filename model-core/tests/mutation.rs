//! Mutation test of the spec reader, validation and solver (issue 8, item 4).
//!
//! Takes the example spec (`examples/heavy_vehicle.toml`, what `squeal spec` prints), applies
//! one to three random edits of the kinds a user makes by hand (a number set to 0, negative, NaN,
//! infinite, 1e308 or tiny; a line dropped or duplicated; a key renamed; a value of another type)
//! and runs the library road the CLI takes: `toml::from_str` -> `Spec` -> `check` ->
//! `RuntimeModel::new` -> `modes::complex_modes`. Every case must end in modes or a clear error
//! (a non-empty message), never a panic or a hang; modes that come back must hold only finite
//! numbers wherever the JSON report has one (eigenvalue, frequency, growth, damping ratio,
//! residual, wave direction). Each case runs on its own thread under a watchdog, so a hang fails
//! the test with the mutated input instead of stalling CI.
//!
//! 10,000 cases of the example and 2,000 of the example with every kind of damping declared, by
//! default, each split into four `#[test]` shards so that they run on every core;
//! `MUTATION_CASES=N` and `MUTATION_DAMPED_CASES=N` change the counts (e.g. 200 for a quick look).

mod mutation_edits;

use model_core::__private::check::check;
use model_core::modes::complex_modes;
use model_core::{Model, RuntimeModel, Spec};
use mutation_edits::{cases, damped_example, drive, EXAMPLE};
use std::sync::mpsc;
use std::time::Duration;

/// A case that takes longer than this is a hang (a healthy case takes milliseconds).
const WATCHDOG: Duration = Duration::from_secs(30);

/// Cases with more degrees of freedom than this are checked and assembled but not solved,
/// which caps the work of one case (the example has 66).
const MAX_SOLVED_DOFS: usize = 200;

/// How one case ended (anything else is a failure).
#[derive(Debug)]
enum End {
    /// The TOML did not read as a spec.
    Parse,
    /// Validation reported problems.
    Invalid,
    /// Valid, but too large to solve here.
    Large,
    /// The solver refused with an error.
    Refused,
    /// Modes, all finite.
    Modes,
}

/// Runs one mutated spec through the library; `Err` describes a broken contract.
fn run(text: &str) -> Result<End, String> {
    let spec: Spec = match toml::from_str(text) {
        Ok(s) => s,
        Err(e) => {
            return if e.to_string().trim().is_empty() {
                Err("empty TOML error message".into())
            } else {
                Ok(End::Parse)
            }
        }
    };
    if let Err(problems) = check(&spec) {
        if problems.0.is_empty() {
            return Err("check failed with no problem listed".into());
        }
        if let Some(p) = problems.0.iter().find(|p| p.message.trim().is_empty()) {
            return Err(format!("problem with an empty message at {}", p.path));
        }
        return Ok(End::Invalid);
    }
    let model = match RuntimeModel::new(&spec) {
        Ok(m) => m,
        Err(p) => return Err(format!("check passed but RuntimeModel::new refused: {p}")),
    };
    let n = model.ndof();
    if n > MAX_SOLVED_DOFS {
        return Ok(End::Large);
    }
    let modes = match complex_modes(&model) {
        Ok(m) => m,
        Err(e) => {
            return if e.to_string().trim().is_empty() {
                Err("empty solver error message".into())
            } else {
                Ok(End::Refused)
            }
        }
    };
    if modes.modes.len() != n {
        return Err(format!("{} modes for {n} dofs", modes.modes.len()));
    }
    for (i, m) in modes.modes.iter().enumerate() {
        let fields = [
            ("s.re", m.s.re),
            ("s.im", m.s.im),
            ("frequency_hz", m.frequency_hz),
            ("growth_rate", m.growth_rate),
            ("damping_ratio", m.damping_ratio),
            ("residual", m.residual),
            ("direction", m.direction().unwrap_or(0.0)),
        ];
        if let Some((name, v)) = fields.iter().find(|(_, v)| !v.is_finite()) {
            return Err(format!(
                "mode {} has {name} = {v} without a solver error (it would print as null)",
                i + 1
            ));
        }
    }
    Ok(End::Modes)
}

/// `run` on its own thread under the watchdog: a panic or a hang becomes an `Err`; `Ok` is the
/// [`End`] as an index into [`ENDS`].
fn guarded(text: String) -> Result<usize, String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let r = std::panic::catch_unwind(|| run(&text));
        // The receiver may have given up (hang); nothing to do then.
        let _ = tx.send(r);
    });
    match rx.recv_timeout(WATCHDOG) {
        Ok(Ok(r)) => r.map(|e| e as usize),
        Ok(Err(panic)) => {
            let msg = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            Err(format!("panicked: {msg}"))
        }
        Err(_) => Err(format!("no answer within {WATCHDOG:?} (hang)")),
    }
}

/// The unmutated example must solve: otherwise every case below would test only errors.
#[test]
fn example_spec_solves() {
    match run(EXAMPLE) {
        Ok(End::Modes) => {}
        other => panic!("the example spec gave {other:?}"),
    }
}

/// The damped example must solve (through the damped road) and differ from the undamped one.
#[test]
fn damped_example_solves() {
    let text = damped_example();
    assert_ne!(text, EXAMPLE, "the damping edits found nothing to edit");
    let spec: Spec = toml::from_str(&text).expect("the damped example reads");
    assert!(spec.declares_damping());
    match run(&text) {
        Ok(End::Modes) => {}
        other => panic!("the damped example gave {other:?}"),
    }
}

/// Names of the [`End`]s, in order.
const ENDS: [&str; 5] = [
    "parse errors",
    "invalid",
    "too large",
    "refused by the solver",
    "solved",
];

/// Shards of each mutation test: one `#[test]` per shard, so that the harness runs them on
/// every core (one test of 10,000 cases kept one core busy for a minute while the other idled).
/// Each shard draws its own random cases; together they run the full count.
const SHARDS: u32 = 4;

/// The number of cases of shard `i` (0-based) of `SHARDS`: the counts add up to `total`.
fn shard_cases(total: u32, i: u32) -> u32 {
    total / SHARDS + u32::from(i < total % SHARDS)
}

/// Shard `i` of the mutation test of the example spec: 10,000 cases in all by default.
fn undamped_shard(i: u32) {
    let n = shard_cases(cases("MUTATION_CASES", 10_000), i);
    let c = drive(EXAMPLE, n, &ENDS, guarded, rerun);
    // Most cases are single-number edits that still validate: make sure the solver ran.
    assert!(
        n == 0 || c[End::Modes as usize] > 0,
        "no mutated spec reached the solver"
    );
}

/// Shard `i` of the same on the damped example (the first-order road is about 8 times the work
/// per solve): 2,000 cases in all by default.
fn damped_shard(i: u32) {
    let base = damped_example();
    let n = shard_cases(cases("MUTATION_DAMPED_CASES", 2_000), i);
    let c = drive(&base, n, &ENDS, guarded, rerun);
    assert!(
        n == 0 || c[End::Modes as usize] > 0,
        "no mutated spec reached the solver"
    );
}

/// The shards add up to the full count, whatever it is.
#[test]
fn shards_cover_every_case() {
    for total in [0, 1, 3, 4, 5, 2_000, 10_000, 10_003] {
        let counts: Vec<u32> = (0..SHARDS).map(|i| shard_cases(total, i)).collect();
        assert_eq!(counts.iter().sum::<u32>(), total, "{total}: {counts:?}");
        assert!(counts.iter().max().unwrap() - counts.iter().min().unwrap() <= 1);
    }
}

/// The mutation test of the example spec, shard 1 of 4.
#[test]
fn mutated_specs_end_in_modes_or_a_clear_error_1() {
    undamped_shard(0);
}

/// Shard 2 of 4.
#[test]
fn mutated_specs_end_in_modes_or_a_clear_error_2() {
    undamped_shard(1);
}

/// Shard 3 of 4.
#[test]
fn mutated_specs_end_in_modes_or_a_clear_error_3() {
    undamped_shard(2);
}

/// Shard 4 of 4.
#[test]
fn mutated_specs_end_in_modes_or_a_clear_error_4() {
    undamped_shard(3);
}

/// The mutation test of the damped example, shard 1 of 4.
#[test]
fn mutated_damped_specs_end_in_modes_or_a_clear_error_1() {
    damped_shard(0);
}

/// Shard 2 of 4.
#[test]
fn mutated_damped_specs_end_in_modes_or_a_clear_error_2() {
    damped_shard(1);
}

/// Shard 3 of 4.
#[test]
fn mutated_damped_specs_end_in_modes_or_a_clear_error_3() {
    damped_shard(2);
}

/// Shard 4 of 4.
#[test]
fn mutated_damped_specs_end_in_modes_or_a_clear_error_4() {
    damped_shard(3);
}

/// Re-runs a panicking case outside the test runner, so that the default panic hook prints
/// where it panicked.
fn rerun(why: &str, text: &str) {
    if why.starts_with("panicked") {
        let _ = std::panic::catch_unwind(|| run(text));
    }
}
