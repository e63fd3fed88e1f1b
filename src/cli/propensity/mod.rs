//! `squeal propensity`: how likely the brake squeals when coefficients scatter, by mode family and
//! third-octave band, and which scatter matters; shards for clusters and their exact merge.

use super::brake::BrakeArgs;
use super::error::CliError;
use super::format;
use super::output::{OutputArgs, Supports};
use super::plot::{self, err};
use super::scatter::read_scatter;
use super::table::{Align, Table};
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use model_core::__private::modes::classify::{UNSTABLE_GROWTH, UNSTABLE_RELATIVE};
use model_core::__private::studies::propensity::tally::{band_edges, band_label};
use model_core::__private::studies::propensity::{
    propensity, Criterion, Estimate, PropensityOptions, SampleRecord, Sampling, Scatter, Tally,
};
use model_core::studies::{Control, StudyError};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, LazyLock};

mod draw;
mod shards;
mod summary;
mod text;

use draw::draw;
pub use shards::*;
pub use summary::*;
use text::text;

/// Layout version of the shard document; bumped when a field changes meaning.
pub const SHARD_SCHEMA: u32 = 1;

/// Largest number of samples one run takes (about 10^6 s of solving on one core at 66 dofs).
pub const MAX_SAMPLES: u64 = 1 << 32;

/// Sampling design, as typed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// Independent random draws.
    MonteCarlo,
    /// Latin hypercube (one sample per equiprobable stratum of each input).
    LatinHypercube,
    /// Owen-scrambled Sobol sequence.
    Sobol,
}

impl From<MethodArg> for Sampling {
    fn from(m: MethodArg) -> Sampling {
        match m {
            MethodArg::MonteCarlo => Sampling::MonteCarlo,
            MethodArg::LatinHypercube => Sampling::LatinHypercube,
            MethodArg::Sobol => Sampling::Sobol,
        }
    }
}

/// Options of `squeal propensity`.
#[derive(Args, Clone, Debug)]
pub struct PropensityArgs {
    #[command(flatten)]
    /// Which brake, and overrides.
    pub brake: BrakeArgs,

    /// Scatter of a coefficient, `NAME=DIST(ARGS)` with an optional truncation (the help text
    /// says how).
    #[arg(
        help = "Scatter of a coefficient: NAME=DIST(ARGS)[LO,HI], DIST one of normal(mean,sd), \
                lognormal(median,sd_log), uniform(lo,hi), triangular(lo,mode,hi); the optional \
                [LO,HI] truncates. Repeat for several coefficients",
        long = "vary",
        value_name = "NAME=DIST(ARGS)",
        allow_hyphen_values = true
    )]
    pub vary: Vec<String>,

    /// Read the scatter from a TOML file of `[[scatter]]` entries (with or besides --vary).
    #[arg(long, value_name = "FILE")]
    pub scatter: Option<PathBuf>,

    /// Number of samples; the run fails (exit 1) when more than 1 % of them cannot be trusted
    /// (a failed solve, or a mode's residual above 1e-8).
    #[arg(long, default_value_t = 10_000)]
    pub samples: u64,

    /// Seed: the same seed gives the same samples and result on any number of threads.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,

    /// Sampling design.
    #[arg(long, value_enum, default_value_t = MethodArg::MonteCarlo)]
    pub method: MethodArg,

    /// Samples (the first ones) that also run the Sobol-index solves, d + 1 more each for d
    /// inputs; 0 skips the indices [default: min(samples, 4096)].
    #[arg(long, value_name = "N")]
    pub sobol_samples: Option<u64>,

    /// Worker threads [default: every core].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Option<u32>,

    /// Count a mode as squealing when its growth rate exceeds G (1/s), instead of the default
    /// thresholds.
    #[arg(
        long,
        value_name = "G",
        allow_negative_numbers = true,
        conflicts_with = "max_damping_ratio"
    )]
    pub min_growth: Option<f64>,

    /// Count a mode as squealing when its damping ratio -Re s/|s| is below Z (e.g. -0.001).
    #[arg(long, value_name = "Z", allow_negative_numbers = true)]
    pub max_damping_ratio: Option<f64>,

    /// Run only shard K of N (0-based, K from 0 to N-1) and write its mergeable summary as JSON.
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub shard: Option<(u64, u64)>,

    /// Merge shard files (from --shard) into the summary of the whole run; nothing is sampled.
    #[arg(long, value_name = "FILES", num_args = 1.., conflicts_with_all = ["vary", "scatter", "shard"])]
    pub merge: Vec<PathBuf>,

    #[command(flatten)]
    /// --json, --csv (one row per sample), --plot FILE, --force.
    pub output: OutputArgs,
}

/// Set by Ctrl-C (the study's stop flag).
static STOP: LazyLock<Arc<AtomicBool>> = LazyLock::new(Arc::default);

/// Runs `squeal propensity` and returns what goes to stdout (CSV rows are streamed instead).
pub fn run(args: &PropensityArgs) -> Result<String, CliError> {
    let output = args.output.check(
        "propensity",
        Supports {
            csv: true,
            plot: true,
        },
        &args.brake.inputs(),
    )?;
    if !args.merge.is_empty() {
        return merge(args, &output);
    }
    if args.shard.is_some() && (args.output.json || args.output.csv || output.plot.is_some()) {
        return Err(CliError::usage(
            "--shard writes the shard's mergeable summary as JSON; report with --merge FILES (which takes --json, --plot)",
        ));
    }
    let scatter = read_scatter(&args.vary, args.scatter.as_deref())?;
    let options = options_of(args)?;
    let loaded = args.brake.model()?;
    let title = loaded.brake.title();
    let header = RunHeader {
        model: title.clone(),
        scatter: scatter.clone(),
        options: options.clone(),
    };
    // A second handler cannot be installed (tests run the command once per process); then
    // Ctrl-C keeps its default meaning.
    let _ = ctrlc::set_handler(|| STOP.store(true, Ordering::Relaxed));
    let total = options.range[1] - options.range[0];
    let bar = progress_bar(total);
    let mut csv = csv_writer(args, &scatter)?;
    let mut on_sample = |r: &SampleRecord| -> Result<(), String> {
        match csv.as_mut() {
            Some(w) => w.record(&csv_row(r)).map_err(|e| {
                STOP.store(true, Ordering::Relaxed);
                format!("writing CSV: {e}")
            }),
            None => Ok(()),
        }
    };
    let bar_tick = bar.clone();
    let mut control = Control::new()
        .with_progress(move |n| bar_tick.inc(n as u64))
        .with_stop(STOP.clone());
    if let Some(t) = args.threads {
        control = control.with_threads(t as usize);
    }
    let result = propensity(&loaded.model, &scatter, &options, &control, &mut on_sample);
    bar.finish_and_clear();
    if let Some(mut w) = csv.take() {
        let _ = w.flush();
    }
    let run = match result {
        Ok(run) => run,
        // A closed pipe under --csv (`| head`) is the reader's choice, not a failure.
        Err(StudyError::Invalid(m)) if m.contains("Broken pipe") => return Ok(String::new()),
        Err(e) => return Err(CliError::from(e).within(&title)),
    };
    if let Err(e) = run.tally.check_trust() {
        return Err(untrusted_failure(&e, run.first_untrusted.as_ref(), &scatter).within(&title));
    }
    if args.shard.is_some() {
        return super::output::json(&ShardFile {
            kind: "squeal-propensity-shard".into(),
            schema_version: SHARD_SCHEMA,
            run: header,
            tally: run.tally,
            stopped: run.stopped,
        });
    }
    report(args, &output, &header, &run.tally, run.stopped)
}

/// The study's options from the flags, each checked with its flag named.
fn options_of(args: &PropensityArgs) -> Result<PropensityOptions, CliError> {
    if !(1..=MAX_SAMPLES).contains(&args.samples) {
        return Err(CliError::usage(format!(
            "--samples {}: must be from 1 to {MAX_SAMPLES}",
            args.samples
        )));
    }
    let criterion = criterion(args)?;
    let mut options = PropensityOptions::new(args.method.into(), args.samples, args.seed);
    options.criterion = criterion;
    if let Some(m) = args.sobol_samples {
        if m > args.samples {
            return Err(CliError::usage(format!(
                "--sobol-samples {m}: at most --samples ({})",
                args.samples
            )));
        }
        options.sobol_samples = m;
    }
    if let Some((k, n)) = args.shard {
        options = options.shard(k, n);
    }
    Ok(options)
}

/// The CSV writer of `--csv` (one row per sample, its header written), or `None`.
fn csv_writer(
    args: &PropensityArgs,
    scatter: &[Scatter],
) -> Result<Option<super::output::CsvRows<std::io::BufWriter<std::io::Stdout>>>, CliError> {
    if !args.output.csv {
        return Ok(None);
    }
    let mut head = vec!["index".to_string()];
    head.extend(scatter.iter().map(|s| s.coefficient.clone()));
    head.extend(
        [
            "squeals",
            "unstable_modes",
            "max_growth",
            "frequency_hz",
            "nodal_diameters",
            "wave",
        ]
        .map(String::from),
    );
    Ok(Some(super::output::CsvRows::stdout(&head)?))
}

/// One sample's CSV row; an untrusted sample has no result, so its outcome cells stay empty.
fn csv_row(r: &SampleRecord) -> Vec<String> {
    let mut row = vec![r.index.to_string()];
    row.extend(r.inputs.iter().map(|v| v.to_string()));
    if r.untrusted.is_some() {
        row.extend(std::iter::repeat_n(String::new(), 6));
        return row;
    }
    row.push(r.squeals.to_string());
    row.push(r.unstable_modes.to_string());
    row.push(r.max_growth.to_string());
    row.push(r.frequency_hz.to_string());
    row.push(r.nodal_diameters.map(|k| k.to_string()).unwrap_or_default());
    row.push(r.wave.unwrap_or_default().to_string());
    row
}

/// The failure (exit 1) of a run with too many untrusted samples: how many, and the first one
/// with its inputs and the solver's reason (which names the matrices' magnitudes).
fn untrusted_failure(share: &str, first: Option<&SampleRecord>, scatter: &[Scatter]) -> CliError {
    let mut message = format!("{share}.");
    if let Some(r) = first {
        let inputs: Vec<String> = scatter
            .iter()
            .zip(&r.inputs)
            .map(|(s, &v)| format!("{} = {}", s.coefficient, format::value(v)))
            .collect();
        let why = r.untrusted.as_deref().unwrap_or_default();
        // The solver's magnitudes go on a line of their own (messages stay under 160 columns).
        let why = why.replacen(
            "; non-zero entry magnitudes",
            "\n  non-zero entry magnitudes",
            1,
        );
        let _ = write!(
            message,
            "\nFirst: sample {} ({}): {why}",
            r.index,
            inputs.join(", ")
        );
    }
    CliError::failure(message)
}

/// The criterion flags.
fn criterion(args: &PropensityArgs) -> Result<Criterion, CliError> {
    match (args.min_growth, args.max_damping_ratio) {
        (Some(g), _) if !g.is_finite() => Err(CliError::usage(format!(
            "--min-growth {g}: not a finite number"
        ))),
        (Some(g), _) => Ok(Criterion::MinGrowth(g)),
        (None, Some(z)) if !(z.is_finite() && (-1.0..=1.0).contains(&z)) => Err(CliError::usage(
            format!("--max-damping-ratio {z}: must be a number in [-1, 1]"),
        )),
        (None, Some(z)) => Ok(Criterion::MaxDampingRatio(z)),
        (None, None) => Ok(Criterion::Default),
    }
}

/// A bar on stderr (nothing when stderr is not a terminal).
fn progress_bar(len: u64) -> ProgressBar {
    let bar = ProgressBar::new(len);
    if let Ok(style) = ProgressStyle::with_template(
        "propensity [{bar:30}] {pos}/{len} samples, {elapsed} (ETA {eta}; Ctrl-C stops and reports)",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// The report: text, JSON, and the plot.
fn report(
    args: &PropensityArgs,
    output: &super::output::Output,
    header: &RunHeader,
    tally: &Tally,
    stopped: bool,
) -> Result<String, CliError> {
    let summary = Summary::new(header, tally, stopped);
    if let Some((path, _)) = &output.plot {
        plot::render(
            path,
            (1400, 560),
            |root| draw(root, &summary),
            |root| draw(root, &summary),
        )?;
    }
    if args.output.csv {
        eprintln!("{}", summary.headline());
        return Ok(String::new());
    }
    if args.output.json {
        return super::output::json(&summary);
    }
    let mut out = text(&summary);
    if let Some((path, _)) = &output.plot {
        let _ = writeln!(out, "\nPlot written to {}", path.display());
    }
    Ok(out)
}
