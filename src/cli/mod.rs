//! The `squeal` command line: argument parsing, dispatch, output and exit codes.
//!
//! The shared layer: [`error`] (one error type, one exit-code policy), [`output`] (the output
//! flags, one JSON and one CSV writer), [`mod@format`] (one round-off rule), [`brake`] (loading,
//! solving, the trust check), [`grid`] (coefficient grids), [`plot`] (with [`ticks`] and
//! [`palette`]), [`table`], [`progress`].
//! Each subcommand module uses only these, never another subcommand.
//!
//! Exit codes ([`error`]): 0 success, 1 a computation failed, 2 bad usage or bad input (clap uses
//! 2 for its own errors too). Results go to stdout, errors and warnings to stderr.

pub mod analyze;
pub mod brake;
pub mod check;
pub mod coefficients;
pub mod convergence;
pub mod error;
pub mod files;
pub mod format;
pub mod grid;
pub mod json;
pub mod locus_plot;
pub mod map;
pub mod map_plot;
pub mod mechanisms;
pub mod onset;
pub mod onset_plot;
pub mod onset_table;
pub mod output;
pub mod palette;
pub mod plot;
pub mod progress;
pub mod propensity;
pub mod ranking;
pub mod report;
pub mod scatter;
pub mod sensitivity;
pub mod shapes;
pub mod solver;
pub mod spec;
pub mod sweep;
pub mod table;
pub mod ticks;

use clap::{Parser, Subcommand};
use std::io::Write;
use std::process::ExitCode;

/// Predicts disc-brake squeal: the complex modes of a distributed-parameter brake model.
#[derive(Parser, Debug)]
#[command(name = "squeal", version)]
#[command(after_help = "Examples:\n  \
    squeal analyze                      modes of the paper's brake, unstable first\n  \
    squeal analyze --mu 0.5 -u          only the unstable modes at mu = 0.5\n  \
    squeal analyze --json > modes.json  every mode as JSON\n  \
    squeal sweep --plot locus.svg       mu from 0 to 0.7: onsets, coalescences, root locus\n  \
    squeal shapes --mode 6452 --plot shapes.png   the squealing 6-diameter mode over a cycle\n  \
    squeal mechanisms                   K_LD drives the squeal, K_FF does not (section 3.3)\n  \
    squeal convergence --counts 14,20,30   the unstable modes against disc functions\n  \
    squeal sensitivity --mode 6487      which coefficient to change to quieten that mode\n  \
    squeal coefficients                 the names --param takes, with units, values and rules\n  \
    squeal map --plot map.svg           largest growth over mu x k_p6 as a heat map\n  \
    squeal report -o report.html        one HTML file: verdict, modes, locus, map, shapes, provenance\n  \
    squeal spec > my_brake.toml         a spec file to edit, then: squeal analyze --spec my_brake.toml")]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Complex modes of a brake: which ones squeal, at what frequency, in which disc wave.
    Analyze(analyze::AnalyzeArgs),
    /// Print a brake as a TOML spec (a template for `--spec FILE`).
    Spec(spec::SpecArgs),
    /// Sweep a coefficient (mu by default) and track every mode: onsets, coalescences, root locus.
    Sweep(sweep::SweepArgs),
    /// Deflection of every body over one cycle of a mode (paper Fig. 7), with a plot.
    Shapes(shapes::ShapesArgs),
    /// Which friction mechanism drives the squeal: modes without K_FF, without K_LD, and norms.
    Mechanisms(mechanisms::MechanismsArgs),
    /// Unstable modes against test-function counts of a body (paper section 2.4, Figs. 4-5).
    Convergence(convergence::ConvergenceArgs),
    /// Which coefficient to change: ds/dp of the unstable modes, ranked by effect on growth.
    Sensitivity(sensitivity::SensitivityArgs),
    /// Largest growth rate on a grid of two coefficients, as a table, CSV or heat map.
    Map(map::MapArgs),
    /// Exact onsets of instability along a coefficient; with --vs, each pair's stability boundary.
    Onset(onset::OnsetArgs),
    /// How likely the brake squeals when coefficients scatter: by mode family and band, which input matters.
    Propensity(propensity::PropensityArgs),
    /// Every runtime coefficient (what --param, --vs and --vary take), grouped, with units and rules.
    Coefficients(coefficients::CoefficientsArgs),
    /// Checks a brake and lists every problem it has (other commands show the first three).
    Check(check::CheckArgs),
    /// One self-contained HTML report: verdict, modes, root locus, map, shapes, what to change, provenance.
    Report(report::ReportArgs),
}

/// Parses the arguments, runs the command and writes its output.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    // Commands without a bar of their own show a spinner when they run past two seconds.
    let quiet = match &cli.command {
        Command::Analyze(_) => Some("squeal analyze: solving"),
        Command::Shapes(_) => Some("squeal shapes: solving"),
        Command::Mechanisms(_) => Some("squeal mechanisms: solving"),
        Command::Convergence(_) => Some("squeal convergence: solving each basis"),
        Command::Sensitivity(_) => Some("squeal sensitivity: solving"),
        _ => None,
    };
    let working = quiet.map(progress::Working::new);
    let result = match &cli.command {
        Command::Analyze(args) => analyze::run(args),
        Command::Spec(args) => spec::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Shapes(args) => shapes::run(args),
        Command::Mechanisms(args) => mechanisms::run(args),
        Command::Convergence(args) => convergence::run(args),
        Command::Sensitivity(args) => sensitivity::run(args),
        Command::Map(args) => map::run(args),
        Command::Onset(args) => onset::run(args),
        Command::Propensity(args) => propensity::run(args),
        Command::Coefficients(args) => coefficients::run(args),
        Command::Check(args) => check::run(args),
        Command::Report(args) => report::run(args),
    };
    drop(working);
    match result {
        Ok(text) => write_stdout(&text),
        // `squeal check` was asked for the whole list; every other error is kept short.
        Err(e) if matches!(cli.command, Command::Check(_)) => {
            error::eprint_line(&format!("error: {}", e.message));
            ExitCode::from(e.code)
        }
        Err(e) => {
            error::eprint_line(&error::shortened(&format!("error: {}", e.message)));
            ExitCode::from(e.code)
        }
    }
}

/// Writes to stdout; a closed pipe (`squeal analyze | head`) is not an error.
fn write_stdout(text: &str) -> ExitCode {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            error::eprint_line(&format!("error: writing output: {e}"));
            ExitCode::from(1)
        }
    }
}
