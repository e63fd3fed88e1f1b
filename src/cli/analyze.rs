//! `squeal analyze`: the complex modes of a brake, unstable (squealing) ones first.

use super::brake::{
    form_text, mu_text, mu_value, params, params_text, params_units, BrakeArgs, Solved,
};
use super::error::CliError;
use super::format;
use super::json::{csv_of, ModelSummary, Report, Thresholds, SCHEMA_VERSION};
use super::output::{self, Mode, OutputArgs, Supports};
use super::solver::{summary_line, SolverArgs, SolverSummary};
use super::table::{Align, Table};
use clap::Args;
use model_core::__private::modes::classify::{UNSTABLE_GROWTH, UNSTABLE_RELATIVE};
use model_core::modes::{wave_name, ComplexMode, ModeClass};
use model_core::Model;

/// Options of `squeal analyze`.
#[derive(Args, Clone, Debug)]
pub struct AnalyzeArgs {
    #[command(flatten)]
    /// Which brake, and overrides.
    pub brake: BrakeArgs,

    #[command(flatten)]
    /// Which eigen-solver (matrix models).
    pub solver: SolverArgs,

    #[command(flatten)]
    /// JSON or CSV instead of tables.
    pub output: OutputArgs,

    /// Print only the unstable modes (tables and CSV).
    #[arg(short = 'u', long, conflicts_with = "json")]
    pub unstable_only: bool,
}

/// Runs `squeal analyze` and returns what goes to stdout.
pub fn run(args: &AnalyzeArgs) -> Result<String, CliError> {
    let out = args.output.check(
        "analyze",
        Supports {
            csv: true,
            plot: false,
        },
        &args.brake.inputs(),
    )?;
    args.solver.check(&args.brake)?;
    let (solved, summary) = solve(args)?;
    match out.mode {
        Mode::Json => output::json(&Report {
            solver: summary.as_ref(),
            ..report(&solved)
        }),
        Mode::Csv => csv_of(
            solved
                .modes
                .modes
                .iter()
                .filter(|m| m.unstable || !args.unstable_only),
            &CSV_KEYS,
        ),
        Mode::Text => {
            let text = render(&solved, args.unstable_only);
            Ok(match &summary {
                // The solver's line goes after the title, before the counts.
                Some(s) => match text.split_once('\n') {
                    Some((title, rest)) => format!("{title}\n{}\n{rest}", summary_line(s)),
                    None => text,
                },
                None => text,
            })
        }
    }
}

/// The dense solve (with the trust check), or the sparse road `--solver` names.
fn solve(args: &AnalyzeArgs) -> Result<(Solved, Option<SolverSummary>), CliError> {
    let loaded = args.brake.model()?;
    match args.solver.solve(&loaded) {
        None => Ok((args.brake.solve()?, None)),
        Some(found) => {
            let (modes, summary) = found?;
            let solved = Solved {
                brake: loaded.brake,
                model: loaded.model,
                modes,
            };
            Ok((solved, Some(summary)))
        }
    }
}

/// The columns of `squeal analyze --csv`: keys of the mode record's serialised form (empty cells
/// where a mode does not move the disc, or its bound is infinite).
pub const CSV_KEYS: [&str; 11] = [
    "index",
    "frequency_hz",
    "growth_rate",
    "damping_ratio",
    "unstable",
    "nodal_diameters",
    "direction",
    "wave",
    "residual",
    "error_bound",
    "class",
];

/// The JSON document of an analysis.
pub fn report(a: &Solved) -> Report<'_> {
    Report {
        schema_version: SCHEMA_VERSION,
        model: ModelSummary {
            name: a.brake.name.clone(),
            source: a.brake.source.clone(),
            dofs: a.model.ndof(),
            mu: mu_value(&a.brake, &a.model),
            form: form_text(&a.brake).to_string(),
            params: params(&a.brake, &a.model),
            params_units: params_units(&a.brake, &a.model),
            unstable_count: a.modes.unstable().count(),
            unresolved_count: a.modes.unresolved().count(),
            max_residual: a.modes.max_residual(),
            unstable_threshold: Thresholds::default(),
        },
        modes: &a.modes,
        solver: None,
    }
}

/// The header line and the tables.
pub fn render(a: &Solved, unstable_only: bool) -> String {
    let unstable: Vec<&ComplexMode> = a.modes.unstable().collect();
    let unresolved: Vec<&ComplexMode> = a.modes.unresolved().collect();
    let mut out = format!(
        "{}: {} dofs, mu = {}",
        a.brake.title(),
        a.model.ndof(),
        mu_text(&a.brake, &a.model),
    );
    if a.brake.spec.is_some() {
        out.push_str(&format!(", {} moment form", form_text(&a.brake)));
    }
    out.push('\n');
    let coefficients = params_text(&a.brake, &a.model);
    if !coefficients.is_empty() {
        out.push_str(&format!("parameters (SI): {coefficients}\n"));
    }
    out.push_str(&format!(
        "{} modes, {} unstable, {} unresolved; largest residual {}, largest error bound {} 1/s\n\n",
        a.modes.modes.len(),
        unstable.len(),
        unresolved.len(),
        format::sci(a.modes.max_residual(), 1, false),
        format::sci(a.modes.max_error_bound(), 1, false)
    ));
    if unstable.is_empty() {
        out.push_str("No unstable modes: nothing squeals.\n");
    } else {
        out.push_str(&format!(
            "Unstable modes (growth rate > {UNSTABLE_GROWTH:e} 1/s, > {UNSTABLE_RELATIVE:e} |s| and > its error bound):\n"
        ));
        out.push_str(&table(unstable.into_iter()).render(2));
    }
    if !unresolved.is_empty() {
        out.push_str(
            "\nUnresolved modes (error bound >= |growth rate|: double precision cannot tell \
             whether they grow):\n",
        );
        out.push_str(&table(unresolved.into_iter()).render(2));
    }
    if !unstable_only {
        out.push_str("\nAll modes by frequency (* unstable, ? unresolved):\n");
        out.push_str(&table(a.modes.modes.iter()).render(2));
    }
    out
}

/// The marker of a mode's class in the tables.
fn marker(m: &ComplexMode) -> &'static str {
    match m.class {
        ModeClass::Unstable => "*",
        ModeClass::Unresolved => "?",
        ModeClass::Stable => "",
    }
}

/// The mode table.
fn table<'a>(modes: impl Iterator<Item = &'a ComplexMode>) -> Table {
    let mut t = Table::new(&[
        ("", "", Align::Left),
        ("#", "", Align::Right),
        ("frequency", "Hz", Align::Right),
        ("growth rate", "1/s", Align::Right),
        ("damping", "ratio", Align::Right),
        ("nodal", "diameters", Align::Right),
        ("D", "", Align::Right),
        ("wave", "", Align::Left),
        ("residual", "", Align::Right),
        ("error bound", "1/s", Align::Right),
    ]);
    for m in modes {
        let (nd, dir, wave) = match m.wave {
            Some(w) => (
                w.nodal_diameters.to_string(),
                format::signed(w.direction, 2),
                wave_name(w.direction).to_string(),
            ),
            None => ("-".into(), "-".into(), "-".into()),
        };
        t.row(vec![
            marker(m).into(),
            m.index.to_string(),
            format::hz(m.frequency_hz),
            format::mode_growth(m),
            format::mode_damping_ratio(m),
            nd,
            dir,
            wave,
            format::sci(m.residual, 1, false),
            format::sci(m.error_bound, 1, false),
        ]);
    }
    t
}
