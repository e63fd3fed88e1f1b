//! `squeal report`: one self-contained HTML file (inline CSS and SVG, no URL, no script) with
//! the verdict, the unstable modes, the root locus, the stability map, the mode shapes, the
//! sensitivity ranking, the propensity (with scatter), the damping paradox (with damping) and
//! the provenance of every number. Each section is a file of this module; [`html`] is the page.

mod brake;
mod html;
mod locus;
mod map;
mod paradox;
mod pdf;
mod propensity;
mod provenance;
mod sensitivity;
mod shapes;
mod verdict;

use super::brake::{BrakeArgs, Solved};
use super::error::CliError;
use super::grid::{parse_axis, Axis};
use super::output;
use super::ranking::ModeSensitivity;
use clap::Args;
use html::Section;
use model_core::__private::studies::propensity::{check_scatter, Scatter};
use std::path::PathBuf;
use std::time::Instant;

/// Options of `squeal report`.
#[derive(Args, Clone, Debug)]
pub struct ReportArgs {
    #[command(flatten)]
    /// Which brake, and overrides.
    pub brake: BrakeArgs,

    /// The HTML file to write; refuses an existing file unless --force, and never one of the inputs.
    #[arg(
        short = 'o',
        long = "output",
        value_name = "FILE",
        default_value = "report.html"
    )]
    pub output: PathBuf,

    /// Let -o replace an existing file (never one of the command's inputs).
    #[arg(long)]
    pub force: bool,

    /// Also print the page to FILE as PDF (A4) through headless Chromium, when it is installed.
    #[arg(long, value_name = "FILE")]
    pub pdf: Option<PathBuf>,

    /// The root locus: NAME:FROM:TO:N, N values of a runtime coefficient.
    #[arg(long, value_name = "NAME:FROM:TO:N", default_value = "mu:0:0.7:71",
          value_parser = parse_axis, allow_hyphen_values = true)]
    pub sweep: Axis,

    /// The stability map: X:FROM:TO:N,Y:FROM:TO:N [default: the two coefficients of largest
    /// effect on growth, from the sensitivity ranking].
    #[arg(long, value_name = "X:FROM:TO:N,Y:FROM:TO:N", value_parser = parse_map,
          allow_hyphen_values = true)]
    pub map: Option<(Axis, Axis)>,

    /// Scatter of a coefficient for the propensity section, `NAME=DIST(ARGS)[LO,HI]` as in
    /// `squeal propensity --vary`. Repeatable.
    #[arg(
        long = "vary",
        value_name = "NAME=DIST(ARGS)",
        allow_hyphen_values = true
    )]
    pub vary: Vec<String>,

    /// Read the scatter for the propensity section from a TOML file of `[[scatter]]` entries.
    #[arg(long, value_name = "FILE")]
    pub scatter: Option<PathBuf>,

    /// Samples of the propensity section.
    #[arg(long, default_value_t = 10_000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    pub samples: u64,

    /// Seed of the propensity samples (the same seed gives the same result).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// Parses `X:FROM:TO:N,Y:FROM:TO:N` (two different coefficients).
fn parse_map(s: &str) -> Result<(Axis, Axis), String> {
    let (x, y) = s.split_once(',').ok_or_else(|| {
        format!("`{s}`: expected X:FROM:TO:N,Y:FROM:TO:N, e.g. mu:0:0.7:15,k_p6:1e9:5e9:9")
    })?;
    let (x, y) = (parse_axis(x)?, parse_axis(y)?);
    if x.name == y.name {
        return Err(format!("`{s}`: both axes vary `{}`", x.name));
    }
    Ok((x, y))
}

/// What every section reads: the options, the solved brake and the ranking of coefficients.
pub struct Context<'a> {
    /// The options.
    pub args: &'a ReportArgs,
    /// The brake and its modes at the nominal values.
    pub solved: &'a Solved,
    /// `name (source)`.
    pub title: String,
    /// Each unstable mode's coefficients ranked by effect on its growth rate.
    pub ranking: Vec<ModeSensitivity>,
}

/// A section's result and how long it took, s.
type Timed = (Section, f64);

/// Runs `f` and times it.
fn timed(f: impl FnOnce() -> Result<Section, CliError>) -> Result<Timed, CliError> {
    let start = Instant::now();
    let s = f()?;
    Ok((s, start.elapsed().as_secs_f64()))
}

/// What is checked before anything is computed: the output paths (and the browser for
/// `--pdf`), and the scatter of the propensity section.
struct Checked {
    /// The browser that prints `--pdf`.
    browser: Option<PathBuf>,
    /// The scatter, when `--vary` or `--scatter` is given.
    scatter: Option<Vec<Scatter>>,
}

/// Checks `-o`, `--pdf` and the scatter before anything is computed.
fn check(args: &ReportArgs) -> Result<Checked, CliError> {
    let mut inputs = args.brake.inputs();
    inputs.extend(args.scatter.as_deref());
    output::check_output(&args.output, "-o", args.force, &inputs)?;
    let browser = match &args.pdf {
        Some(pdf) => {
            output::check_output(pdf, "--pdf", args.force, &inputs)?;
            if super::files::same_target(pdf, &args.output) {
                return Err(CliError::usage("--pdf and -o name the same file"));
            }
            Some(pdf::browser()?)
        }
        None => None,
    };
    let scatter = if args.vary.is_empty() && args.scatter.is_none() {
        None
    } else {
        Some(super::scatter::read_scatter(
            &args.vary,
            args.scatter.as_deref(),
        )?)
    };
    Ok(Checked { browser, scatter })
}

/// Every section in order, each with its time, s.
fn sections(cx: &Context, scatter: Option<&[Scatter]>) -> Result<Vec<Timed>, CliError> {
    let mut sections: Vec<Timed> = vec![
        timed(|| verdict::section(cx))?,
        timed(|| brake::section(cx))?,
        timed(|| locus::section(cx))?,
        timed(|| map::section(cx))?,
        timed(|| shapes::section(cx))?,
        timed(|| sensitivity::section(cx))?,
    ];
    if let Some(scatter) = scatter {
        sections.push(timed(|| propensity::section(cx, scatter))?);
    }
    let start = Instant::now();
    if let Some(s) = paradox::section(cx)? {
        sections.push((s, start.elapsed().as_secs_f64()));
    }
    Ok(sections)
}

/// Runs `squeal report`: checks the output paths, computes every section, writes the file
/// (and the PDF).
pub fn run(args: &ReportArgs) -> Result<String, CliError> {
    let started = Instant::now();
    let checked = check(args)?;
    let solve_start = Instant::now();
    let solved = args.brake.solve()?;
    if let Some(scatter) = &checked.scatter {
        // Refused before any study runs, as `squeal propensity` refuses it.
        check_scatter(&solved.model, scatter).map_err(|e| CliError::usage(e.to_string()))?;
    }
    let ranking = sensitivity::ranking(&solved)?;
    let solve_time = solve_start.elapsed().as_secs_f64();
    let cx = Context {
        args,
        title: solved.brake.title(),
        solved: &solved,
        ranking,
    };
    let sections = sections(&cx, checked.scatter.as_deref())?;
    let times: Vec<(&str, f64)> = std::iter::once(("solve and sensitivities", solve_time))
        .chain(sections.iter().map(|(s, t)| (s.title, *t)))
        .collect();
    let prov = provenance::section(&cx, &times, started.elapsed().as_secs_f64());
    let mut all: Vec<Section> = sections.into_iter().map(|(s, _)| s).collect();
    all.push(prov);
    let subtitle = verdict::headline(&solved);
    let page = html::page(&format!("Squeal report: {}", cx.title), &subtitle, &all);
    super::files::write_file(&args.output, "-o", |tmp| {
        std::fs::write(tmp, page.as_bytes()).map_err(|e| {
            CliError::failure(format!(
                "writing {}: {e}",
                model_core::__private::brake::shown(&args.output)
            ))
        })
    })?;
    let mut said = format!(
        "{}\nReport written to {} ({} kB, {:.2} s)\n",
        subtitle,
        args.output.display(),
        page.len().div_ceil(1024),
        started.elapsed().as_secs_f64()
    );
    if let (Some(pdf), Some(browser)) = (&args.pdf, &checked.browser) {
        pdf::print(browser, &args.output, pdf)?;
        said.push_str(&format!("PDF written to {}\n", pdf.display()));
    }
    Ok(said)
}
