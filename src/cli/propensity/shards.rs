//! Shards of a propensity run: `--shard K/N` parsing, the shard document, and `--merge`, which
//! checks every shard's own consistency before adding its counts.

use super::*;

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

/// `--merge FILES...`: adds the shards' tallies in file order (integer counts: any order gives
/// the same) and reports the whole run.
pub(super) fn merge(
    args: &PropensityArgs,
    output: &crate::cli::output::Output,
) -> Result<String, CliError> {
    if args.output.csv {
        return Err(CliError::usage(
            "--merge reports the summary; per-sample CSV rows come from the sampling runs",
        ));
    }
    let mut header: Option<RunHeader> = None;
    let mut tally: Option<Tally> = None;
    let mut stopped = false;
    for path in &args.merge {
        let text = crate::cli::brake::read_limited(path, "shard file", 256 << 20)?;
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
pub(super) fn check_shard(shard: &ShardFile) -> Result<(), String> {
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
