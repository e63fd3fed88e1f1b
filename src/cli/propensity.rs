//! `squeal propensity`: how likely the brake squeals when coefficients scatter, by mode family and
//! third-octave band, and which scatter matters; shards for clusters and their exact merge.

use super::brake::BrakeArgs;
use super::error::CliError;
use super::format;
use super::output::{OutputArgs, Supports};
use super::plot::{self, err};
use super::table::{Align, Table};
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use model_core::__private::modes::classify::{UNSTABLE_GROWTH, UNSTABLE_RELATIVE};
use model_core::__private::studies::propensity::tally::{band_edges, band_label};
use model_core::__private::studies::propensity::{
    parse_vary, propensity, Criterion, Estimate, Method, PropensityOptions, SampleRecord, Scatter,
    ScatterFile, Tally,
};
use model_core::studies::{Control, StudyError};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, LazyLock};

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

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Method {
        match m {
            MethodArg::MonteCarlo => Method::MonteCarlo,
            MethodArg::LatinHypercube => Method::LatinHypercube,
            MethodArg::Sobol => Method::Sobol,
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

/// Parses `K/N` with `0 <= K < N`.
pub fn parse_shard(s: &str) -> Result<(u64, u64), String> {
    let (k, n) = s
        .split_once('/')
        .ok_or_else(|| format!("`{s}`: expected K/N, e.g. 0/8"))?;
    let k: u64 = k
        .trim()
        .parse()
        .map_err(|_| format!("`{s}`: K = `{k}` is not a whole number"))?;
    let n: u64 = n
        .trim()
        .parse()
        .map_err(|_| format!("`{s}`: N = `{n}` is not a whole number"))?;
    if n == 0 || k >= n {
        return Err(format!(
            "`{s}`: need 0 <= K < N (shards are numbered from 0)"
        ));
    }
    Ok((k, n))
}

/// What identifies a run: shards merge only when all of it agrees.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunHeader {
    /// The brake, `name (source)`.
    pub model: String,
    /// The scatter, in declaration order.
    pub scatter: Vec<Scatter>,
    /// Design, sample count, seed, Sobol samples, criterion (the range is the shard's own).
    pub options: PropensityOptions,
}

/// The document `--shard K/N` writes.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ShardFile {
    /// Always `squeal-propensity-shard`.
    pub kind: String,
    /// [`SHARD_SCHEMA`].
    pub schema_version: u32,
    /// The run.
    pub run: RunHeader,
    /// This shard's counts.
    pub tally: Tally,
    /// Whether the shard was stopped before its end.
    pub stopped: bool,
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
    let scatter = read_scatter(args)?;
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
    let mut csv = if args.output.csv {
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
        Some(super::output::CsvRows::stdout(&head)?)
    } else {
        None
    };
    let mut on_sample = |r: &SampleRecord| -> Result<(), String> {
        if let Some(w) = csv.as_mut() {
            let mut row = vec![r.index.to_string()];
            row.extend(r.inputs.iter().map(|v| v.to_string()));
            if r.untrusted.is_some() {
                // No result to print: the cells of the outcome stay empty.
                row.extend(std::iter::repeat_n(String::new(), 6));
                return w.record(&row).map_err(|e| {
                    STOP.store(true, Ordering::Relaxed);
                    format!("writing CSV: {e}")
                });
            }
            row.push(r.squeals.to_string());
            row.push(r.unstable_modes.to_string());
            row.push(r.max_growth.to_string());
            row.push(r.frequency_hz.to_string());
            row.push(r.nodal_diameters.map(|k| k.to_string()).unwrap_or_default());
            row.push(r.wave.unwrap_or_default().to_string());
            w.record(&row).map_err(|e| {
                STOP.store(true, Ordering::Relaxed);
                format!("writing CSV: {e}")
            })?;
        }
        Ok(())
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

/// The scatter of `--scatter FILE` then `--vary`, each entry validated (exit 2 naming it).
fn read_scatter(args: &PropensityArgs) -> Result<Vec<Scatter>, CliError> {
    let mut out = Vec::new();
    if let Some(path) = &args.scatter {
        let text = super::brake::read_limited(path, "scatter file", 10 << 20)?;
        let file: ScatterFile = toml::from_str(&text).map_err(|e| {
            CliError::usage(format!(
                "{} is not a valid scatter file:\n{}",
                model_core::__private::brake::shown(path),
                model_core::__private::brake::reader::toml_message(&text, &e)
            ))
        })?;
        if file.scatter.is_empty() {
            return Err(CliError::usage(format!(
                "{}: no [[scatter]] entries",
                path.display()
            )));
        }
        for (i, entry) in file.scatter.iter().enumerate() {
            out.push(
                entry
                    .to_scatter(i)
                    .map_err(|e| CliError::usage(format!("{}: {e}", path.display())))?,
            );
        }
    }
    for v in &args.vary {
        out.push(parse_vary(v).map_err(|e| CliError::usage(e.to_string()))?);
    }
    if out.is_empty() {
        return Err(CliError::usage(
            "nothing varies: give --vary NAME=DIST(ARGS), e.g. --vary 'mu=uniform(0.1,0.5)', or --scatter FILE",
        ));
    }
    Ok(out)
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

/// `--merge FILES...`: adds the shards' tallies in file order (integer counts: any order gives
/// the same) and reports the whole run.
fn merge(args: &PropensityArgs, output: &super::output::Output) -> Result<String, CliError> {
    if args.output.csv {
        return Err(CliError::usage(
            "--merge reports the summary; per-sample CSV rows come from the sampling runs",
        ));
    }
    let mut header: Option<RunHeader> = None;
    let mut tally: Option<Tally> = None;
    let mut stopped = false;
    for path in &args.merge {
        let text = super::brake::read_limited(path, "shard file", 256 << 20)?;
        let shard: ShardFile = serde_json::from_str(&text).map_err(|e| {
            CliError::usage(format!(
                "{}: not a propensity shard file: {e}",
                path.display()
            ))
        })?;
        if shard.kind != "squeal-propensity-shard" || shard.schema_version != SHARD_SCHEMA {
            return Err(CliError::usage(format!(
                "{}: not a propensity shard file of schema {SHARD_SCHEMA}",
                path.display()
            )));
        }
        check_shard(&shard).map_err(|e| CliError::usage(format!("{}: {e}", path.display())))?;
        stopped |= shard.stopped;
        let mut same = shard.run.clone();
        match &header {
            None => header = Some(same),
            Some(h) => {
                same.options.range = h.options.range;
                if &same != h {
                    return Err(CliError::usage(format!(
                        "{}: a shard of another run (brake, scatter, design, samples, seed or criterion differ)",
                        path.display()
                    )));
                }
            }
        }
        match &mut tally {
            None => tally = Some(shard.tally),
            Some(t) => t
                .merge(&shard.tally)
                .map_err(|e| CliError::usage(format!("{}: {e}", path.display())))?,
        }
    }
    let (Some(mut header), Some(tally)) = (header, tally) else {
        return Err(CliError::usage("--merge: no shard files"));
    };
    header.options.range = [0, header.options.samples];
    // Each shard passed its check and the ranges are disjoint, so this holds; it is cheap, and
    // what is reported must be a tally a run can give.
    tally
        .check(header.options.range, header.options.sobol_samples)
        .map_err(|e| CliError::usage(format!("the merged shards: {e}")))?;
    tally
        .check_trust()
        .map_err(|e| CliError::failure(format!("{}: the merged shards: {e}.", header.model)))?;
    let complete = tally.ranges == vec![[0, header.options.samples]];
    if !complete {
        eprintln!(
            "warning: the shards cover {} of the run's {} samples (ranges {}); the summary is of those",
            tally.samples,
            header.options.samples,
            tally
                .ranges
                .iter()
                .map(|r| format!("{}..{}", r[0], r[1]))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    report(args, output, &header, &tally, stopped || !complete)
}

/// Whether a shard is one a run can write: its options a slice of its run, its inputs the run's
/// scatter, its counts consistent ([`Tally::check`]), and all of its slice counted unless it
/// says it stopped. The error names the field.
fn check_shard(shard: &ShardFile) -> Result<(), String> {
    let o = &shard.run.options;
    if !(1..=MAX_SAMPLES).contains(&o.samples) {
        return Err(format!(
            "run.options.samples = {}: must be from 1 to {MAX_SAMPLES}",
            o.samples
        ));
    }
    let [a, b] = o.range;
    if a > b || b > o.samples {
        return Err(format!(
            "run.options.range = {a}..{b} is not a slice of run.options.samples = {}",
            o.samples
        ));
    }
    if o.sobol_samples > o.samples {
        return Err(format!(
            "run.options.sobol_samples = {} exceeds run.options.samples = {}",
            o.sobol_samples, o.samples
        ));
    }
    match o.criterion {
        Criterion::MinGrowth(g) if !g.is_finite() => {
            return Err("run.options.criterion: min-growth is not a finite number".into())
        }
        Criterion::MaxDampingRatio(z) if !(z.is_finite() && (-1.0..=1.0).contains(&z)) => {
            return Err("run.options.criterion: max-damping-ratio is not in [-1, 1]".into())
        }
        _ => {}
    }
    let names: Vec<&str> = shard
        .run
        .scatter
        .iter()
        .map(|s| s.coefficient.as_str())
        .collect();
    if names.is_empty() || shard.tally.inputs != names {
        return Err(format!(
            "tally.inputs ({}) are not the coefficients of run.scatter ({})",
            shard.tally.inputs.join(", "),
            names.join(", ")
        ));
    }
    shard.tally.check(o.range, o.sobol_samples)?;
    let counted = shard.tally.samples + shard.tally.untrusted;
    if !shard.stopped && counted != b - a {
        return Err(format!(
            "tally.samples + tally.untrusted = {counted}, not the {} samples of run.options.range \
             {a}..{b}, and stopped = false",
            b - a
        ));
    }
    Ok(())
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

/// One row of a probability table.
#[derive(Clone, Debug, Serialize)]
pub struct Share {
    /// What squeals: a family (`8 forward`), a nodal-diameter count, or a band's nominal centre.
    pub label: String,
    /// The estimate with its Wilson 95 % interval.
    #[serde(flatten)]
    pub estimate: Estimate,
}

/// A third-octave band's row.
#[derive(Clone, Debug, Serialize)]
pub struct BandShare {
    /// Nominal centre, Hz (`6300`).
    pub band_hz: String,
    /// Lower edge, Hz.
    pub from_hz: f64,
    /// Upper edge, Hz.
    pub to_hz: f64,
    /// The estimate with its Wilson 95 % interval.
    #[serde(flatten)]
    pub estimate: Estimate,
}

/// One input's influence.
#[derive(Clone, Debug, Serialize)]
pub struct Influence {
    /// Coefficient.
    pub coefficient: String,
    /// Spearman's rank correlation with the largest growth rate (null: one of them never varies).
    pub rank_correlation: Option<f64>,
    /// First-order Sobol index of the squeal indicator (Saltelli 2010); null without Sobol samples
    /// or when every sample gives the same indicator.
    pub sobol_first: Option<f64>,
    /// Total Sobol index (Jansen 1999); null as above.
    pub sobol_total: Option<f64>,
}

/// A quantile of the largest growth rate.
#[derive(Clone, Debug, Serialize)]
pub struct Quantile {
    /// Probability, 0 ..= 1.
    pub q: f64,
    /// Largest growth rate, 1/s.
    pub growth_rate: f64,
}

/// The whole report (`--json`).
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// The run.
    pub run: RunHeader,
    /// Samples summarised.
    pub samples: u64,
    /// Samples left out of the summary because their solve failed or a mode's residual exceeds
    /// the trust limit (at most 1 % of all, or the command fails).
    pub untrusted: u64,
    /// Whether sampling stopped early (Ctrl-C, or merged shards that miss samples).
    pub stopped: bool,
    /// The criterion in words.
    pub criterion: String,
    /// Probability that any mode squeals.
    pub squeal: Estimate,
    /// By mode family (nodal diameters and wave), most frequent first.
    pub families: Vec<Share>,
    /// By nodal-diameter count, any wave.
    pub nodal_diameters: Vec<Share>,
    /// By third-octave band of the squealing modes' frequencies.
    pub bands: Vec<BandShare>,
    /// Quantiles of the largest growth rate (bounded histogram, see the README).
    pub growth_quantiles: Vec<Quantile>,
    /// Exact smallest and largest of the largest growth rate, 1/s.
    pub growth_range: Option<[f64; 2]>,
    /// Which input matters.
    pub influence: Vec<Influence>,
    /// Base samples of the Sobol indices.
    pub sobol_samples: u64,
    /// The growth histogram, coarse (for plots): `[lo, hi, count]` rows.
    #[serde(skip)]
    pub histogram: Vec<(f64, f64, f64)>,
}

impl Summary {
    /// The report of `tally`.
    pub fn new(header: &RunHeader, tally: &Tally, stopped: bool) -> Summary {
        let sobol = tally.sobol_indices();
        let rho = tally.rank_correlations();
        let influence = tally
            .inputs
            .iter()
            .enumerate()
            .map(|(j, name)| Influence {
                coefficient: name.clone(),
                rank_correlation: rho.get(j).copied().flatten(),
                sobol_first: sobol.as_ref().map(|s| s[j].first),
                sobol_total: sobol.as_ref().map(|s| s[j].total),
            })
            .collect();
        Summary {
            run: header.clone(),
            samples: tally.samples,
            untrusted: tally.untrusted,
            stopped,
            criterion: criterion_text(header.options.criterion),
            squeal: tally.probability(),
            families: tally
                .family_estimates()
                .into_iter()
                .map(|(label, estimate)| Share { label, estimate })
                .collect(),
            nodal_diameters: tally
                .nodal_diameters
                .keys()
                .map(|&k| Share {
                    label: k.to_string(),
                    estimate: tally.nodal_diameter_estimate(k),
                })
                .collect(),
            bands: tally
                .band_estimates()
                .into_iter()
                .map(|(b, estimate)| {
                    let (from_hz, to_hz) = band_edges(b);
                    BandShare {
                        band_hz: band_label(b),
                        from_hz,
                        to_hz,
                        estimate,
                    }
                })
                .collect(),
            growth_quantiles: [0.05, 0.25, 0.5, 0.75, 0.95, 0.99]
                .iter()
                .filter_map(|&q| {
                    tally
                        .growth_quantile(q)
                        .map(|g| Quantile { q, growth_rate: g })
                })
                .collect(),
            growth_range: tally.growth_min.zip(tally.growth_max).map(|(a, b)| [a, b]),
            influence,
            sobol_samples: tally.sobol.n,
            histogram: coarse(tally, 40),
        }
    }

    /// The one-line result.
    pub fn headline(&self) -> String {
        let untrusted = match self.untrusted {
            0 => String::new(),
            1 => "; 1 more sample left out (its solve cannot be trusted)".to_string(),
            n => format!("; {n} more samples left out (their solve cannot be trusted)"),
        };
        format!(
            "{}: squeals in {} of {} samples: P = {:.4} (95 % Wilson interval {:.4} .. {:.4}){untrusted}{}",
            self.run.model,
            self.squeal.count,
            self.samples,
            self.squeal.p,
            self.squeal.lo,
            self.squeal.hi,
            if self.stopped {
                format!(
                    "; stopped after {} of {} samples",
                    self.samples + self.untrusted,
                    self.run.options.range[1] - self.run.options.range[0]
                )
            } else {
                String::new()
            }
        )
    }
}

/// The criterion in words.
fn criterion_text(c: Criterion) -> String {
    match c {
        Criterion::Default => format!(
            "growth rate > {UNSTABLE_GROWTH:e} 1/s and > {UNSTABLE_RELATIVE:e} |s| (the default)"
        ),
        Criterion::MinGrowth(g) => format!("growth rate > {} 1/s (--min-growth)", format::value(g)),
        Criterion::MaxDampingRatio(z) => format!(
            "damping ratio -Re s/|s| < {} (--max-damping-ratio)",
            format::value(z)
        ),
    }
}

/// The growth histogram re-binned into `n` equal bins between the exact extremes; each fine bin's
/// count is spread over the coarse bins it overlaps (uniform inside the fine bin), so the
/// 2.3 % log bins do not alias into spikes.
fn coarse(t: &Tally, n: usize) -> Vec<(f64, f64, f64)> {
    let (Some(lo), Some(hi)) = (t.growth_min, t.growth_max) else {
        return Vec::new();
    };
    let width = if hi > lo { (hi - lo) / n as f64 } else { 1.0 };
    let mut out: Vec<(f64, f64, f64)> = (0..n)
        .map(|i| (lo + i as f64 * width, lo + (i + 1) as f64 * width, 0.0))
        .collect();
    for (&k, &c) in &t.growth {
        let (a, b) = model_core::__private::studies::propensity::tally::bin_range(k);
        let (a, b) = (a.clamp(lo, hi), b.clamp(lo, hi));
        if b <= a {
            let i = (((a - lo) / width) as usize).min(n - 1);
            out[i].2 += c as f64;
            continue;
        }
        let first = (((a - lo) / width) as usize).min(n - 1);
        let last = (((b - lo) / width) as usize).min(n - 1);
        for bin in out.iter_mut().take(last + 1).skip(first) {
            let overlap = (b.min(bin.1) - a.max(bin.0)).max(0.0);
            bin.2 += c as f64 * overlap / (b - a);
        }
    }
    out
}

/// An estimate as `p  lo .. hi`.
fn cells(e: &Estimate) -> [String; 3] {
    [
        e.count.to_string(),
        format!("{:.4}", e.p),
        format!("{:.4} .. {:.4}", e.lo, e.hi),
    ]
}

/// The text report.
fn text(s: &Summary) -> String {
    let o = &s.run.options;
    let mut out = format!(
        "{}: squeal propensity, {} samples ({}, seed {})\n",
        s.run.model,
        s.samples,
        o.method.name(),
        o.seed
    );
    for sc in &s.run.scatter {
        let _ = writeln!(out, "  scatter: {sc}");
    }
    let _ = writeln!(out, "  a mode squeals when: {}", s.criterion);
    if s.stopped {
        let _ = writeln!(
            out,
            "\nSTOPPED: the summary covers the {} samples done of {}.",
            s.samples + s.untrusted,
            o.range[1] - o.range[0]
        );
    }
    let _ = writeln!(out, "\n{}", s.headline());
    let share_table = |title: &str, first: &str, rows: &[Share]| {
        let mut t = Table::new(&[
            (first, "", Align::Left),
            ("samples", "", Align::Right),
            ("P", "", Align::Right),
            ("95 % interval", "Wilson", Align::Right),
        ]);
        for r in rows {
            let [c, p, i] = cells(&r.estimate);
            t.row(vec![r.label.clone(), c, p, i]);
        }
        format!("\n{title}\n{}", t.render(2))
    };
    // A model without a disc (e.g. one given as matrices) has no waves: no family tables.
    if !s.nodal_diameters.is_empty() {
        out.push_str(&share_table(
            "By mode family (share of samples in which a mode of the family squeals):",
            "nodal diameters, wave",
            &s.families,
        ));
        out.push_str(&share_table(
            "By nodal diameters (any wave):",
            "nodal diameters",
            &s.nodal_diameters,
        ));
    }
    if !s.bands.is_empty() {
        let mut t = Table::new(&[
            ("band", "Hz", Align::Right),
            ("from .. to", "Hz", Align::Right),
            ("samples", "", Align::Right),
            ("P", "", Align::Right),
            ("95 % interval", "Wilson", Align::Right),
        ]);
        for b in &s.bands {
            let [c, p, i] = cells(&b.estimate);
            t.row(vec![
                b.band_hz.clone(),
                format!("{:.0} .. {:.0}", b.from_hz, b.to_hz),
                c,
                p,
                i,
            ]);
        }
        let _ = write!(
            out,
            "\nBy third-octave band (share of samples squealing in the band, the dynamometer view):\n{}",
            t.render(2)
        );
    }
    if let Some([lo, hi]) = s.growth_range {
        let mut t = Table::new(&[("", "", Align::Left), ("growth rate", "1/s", Align::Right)]);
        t.row(vec!["min".into(), format!("{lo:+.3}")]);
        for q in &s.growth_quantiles {
            t.row(vec![
                format!("{:.0} %", 100.0 * q.q),
                format!("{:+.3}", q.growth_rate),
            ]);
        }
        t.row(vec!["max".into(), format!("{hi:+.3}")]);
        let _ = write!(
            out,
            "\nLargest growth rate of each sample (quantiles from a histogram of 2.3 % bins; min and max exact):\n{}",
            t.render(2)
        );
    }
    let mut t = Table::new(&[
        ("coefficient", "", Align::Left),
        ("rank corr.", "Spearman", Align::Right),
        ("Sobol S1", "squeal", Align::Right),
        ("Sobol ST", "squeal", Align::Right),
    ]);
    let opt = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:+.3}"));
    for i in &s.influence {
        t.row(vec![
            i.coefficient.clone(),
            opt(i.rank_correlation),
            opt(i.sobol_first),
            opt(i.sobol_total),
        ]);
    }
    if s.sobol_samples > 0 && s.influence.iter().all(|i| i.sobol_first.is_none()) {
        let _ = writeln!(
            out,
            "\n(The squeal indicator is the same in every Sobol sample: no Sobol indices. \
             --min-growth G asks a question whose answer varies.)"
        );
    }
    let _ = write!(
        out,
        "\nWhich input matters (rank correlation with the largest growth rate; Sobol indices of the \
         squeal indicator from {} base samples, Saltelli 2010 first order, Jansen total):\n{}",
        s.sobol_samples,
        t.render(2)
    );
    out
}

/// Occurrence by band (bars with Wilson whiskers) beside the growth-rate distribution.
fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, s: &Summary) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .titled(
            &format!(
                "Squeal propensity, {}: P = {:.3} ({} samples)",
                s.run.model, s.squeal.p, s.samples
            ),
            (plot::FAMILY, 20),
        )
        .map_err(err)?;
    let (left, right) = root.split_horizontally(620);
    let (w, _) = right.dim_in_pixel();
    // The histogram's key in its own column, never over a bar.
    let (right, key) = right.split_horizontally(w.saturating_sub(200));
    let label = (plot::FAMILY, 16);
    let axis = (plot::FAMILY, 13);
    // Left: share of samples squealing per third-octave band.
    let n = s.bands.len().max(1);
    let top = s
        .bands
        .iter()
        .map(|b| b.estimate.hi)
        .fold(0.05f64, f64::max)
        .min(1.0)
        * 1.1;
    let mut chart = ChartBuilder::on(&left)
        .margin(16)
        .caption(
            "share of samples squealing, by third-octave band (lines: Wilson 95 %)",
            label,
        )
        .x_label_area_size(48)
        .y_label_area_size(60)
        .build_cartesian_2d(-0.5..n as f64 - 0.5, plot::linear(0.0..top))
        .map_err(err)?;
    let names: Vec<String> = s.bands.iter().map(|b| b.band_hz.clone()).collect();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(n)
        .x_label_formatter(&|v| {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 {
                names.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .x_desc("band centre, Hz")
        .y_desc("P(squeal in band)")
        .label_style(axis)
        .axis_desc_style(label)
        .draw()
        .map_err(err)?;
    let blue = plot::colour(0);
    chart
        .draw_series(s.bands.iter().enumerate().map(|(i, b)| {
            Rectangle::new(
                [(i as f64 - 0.35, 0.0), (i as f64 + 0.35, b.estimate.p)],
                blue.filled(),
            )
        }))
        .map_err(err)?;
    chart
        .draw_series(s.bands.iter().enumerate().map(|(i, b)| {
            PathElement::new(
                vec![(i as f64, b.estimate.lo), (i as f64, b.estimate.hi)],
                BLACK.stroke_width(2),
            )
        }))
        .map_err(err)?;
    // Each bar's share printed over its whisker: a band with a bar too thin to see still reads.
    let value_style = TextStyle::from((plot::FAMILY, 13).into_font()).pos(
        plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Bottom,
        ),
    );
    chart
        .draw_series(s.bands.iter().enumerate().map(|(i, b)| {
            Text::new(
                format::fixed(b.estimate.p, 3),
                (i as f64, b.estimate.hi + 0.01 * top),
                value_style.clone(),
            )
        }))
        .map_err(err)?;
    // Right: distribution of the largest growth rate.
    let h = &s.histogram;
    let (lo, hi) = match (h.first(), h.last()) {
        (Some(a), Some(b)) => (a.0, b.1),
        _ => (0.0, 1.0),
    };
    let cmax = h.iter().map(|b| b.2).fold(1.0, f64::max);
    let total = s.samples.max(1) as f64;
    let mut chart = ChartBuilder::on(&right)
        .margin(16)
        .caption("largest growth rate of each sample", label)
        .x_label_area_size(48)
        .y_label_area_size(60)
        .build_cartesian_2d(
            plot::linear(plot::padded(lo, hi)),
            plot::linear(0.0..1.1 * cmax / total),
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_desc("growth rate Re s, 1/s (> 0 grows)")
        .y_desc("share of samples")
        .label_style(axis)
        .axis_desc_style(label)
        .draw()
        .map_err(err)?;
    let red = plot::colour(1);
    // Bins above the criterion's growth threshold in red (the default's is 1e-3 1/s, about 0);
    // a damping-ratio criterion has no growth threshold: every bin in one colour.
    let threshold = match s.run.options.criterion {
        Criterion::MinGrowth(g) => Some(g),
        Criterion::Default => Some(UNSTABLE_GROWTH),
        Criterion::MaxDampingRatio(_) => None,
    };
    let side = |a: f64, b: f64| threshold.is_none_or(|t| 0.5 * (a + b) > t);
    let above = match threshold {
        Some(t) => format!("growth above {} 1/s", format::value(t)),
        None => "every sample".to_string(),
    };
    chart
        .draw_series(
            h.iter()
                .filter(|b| side(b.0, b.1))
                .map(|&(a, b, c)| Rectangle::new([(a, 0.0), (b, c / total)], red.filled())),
        )
        .map_err(err)?;
    let mut entries = vec![(above, red, plot::Key::Swatch)];
    // The grey bins, and their key entry, only when some sample lies below the threshold.
    let below: Vec<_> = h.iter().filter(|b| !side(b.0, b.1) && b.2 > 0.0).collect();
    if let (Some(t), false) = (threshold, below.is_empty()) {
        chart
            .draw_series(below.iter().map(|&&(a, b, c)| {
                Rectangle::new([(a, 0.0), (b, c / total)], plot::STABLE.filled())
            }))
            .map_err(err)?;
        entries.push((
            format!("growth up to {} 1/s", format::value(t)),
            plot::STABLE,
            plot::Key::Swatch,
        ));
    }
    if threshold.is_none() {
        for line in ["(squeal is judged on", "the damping ratio)"] {
            entries.push((line.into(), BLACK, plot::Key::Note));
        }
    }
    plot::legend(&key, "largest growth", &entries)?;
    Ok(())
}
