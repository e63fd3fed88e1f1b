//! `squeal analyze`: the complex modes of a brake, unstable (squealing) ones first.

use super::brake::{
    form_text, mu_text, mu_value, params, params_text, params_units, BrakeArgs, Solved,
};
use super::error::CliError;
use super::format;
use super::json::{modes_json, ModelSummary, Report, Thresholds, SCHEMA_VERSION};
use super::output::{self, Mode, OutputArgs, Supports};
use super::table::{Align, Table};
use clap::Args;
use model_core::modes::classify::{UNSTABLE_GROWTH, UNSTABLE_RELATIVE};
use model_core::modes::{wave_name, ComplexMode, Modes};
use model_core::Model;
use serde::Serialize;

/// Options of `squeal analyze`.
#[derive(Args, Clone, Debug)]
pub struct AnalyzeArgs {
    #[command(flatten)]
    /// Which brake, and overrides.
    pub brake: BrakeArgs,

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
    let solved = args.brake.solve()?;
    match out.mode {
        Mode::Json => output::json(&report(&solved)),
        Mode::Csv => output::csv(
            numbered(&solved.modes)
                .filter(|(_, m)| m.unstable || !args.unstable_only)
                .map(|(i, m)| ModeRow::new(i, m)),
            &[],
        ),
        Mode::Text => Ok(render(&solved, args.unstable_only)),
    }
}

/// One CSV row of `squeal analyze --csv` (empty cells where the mode does not move the disc).
#[derive(Debug, Default, Serialize)]
pub struct ModeRow {
    /// 1-based index in frequency order.
    pub index: usize,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Growth rate `Re s`, 1/s.
    pub growth_rate: f64,
    /// `-Re s / |s|`.
    pub damping_ratio: f64,
    /// Whether the mode squeals.
    pub unstable: bool,
    /// Dominant nodal-diameter count of the disc wave.
    pub nodal_diameters: Option<usize>,
    /// Travelling direction `D` of that wave.
    pub direction: Option<f64>,
    /// `forward`, `backward` or `standing`.
    pub wave: Option<&'static str>,
    /// Relative residual.
    pub residual: f64,
}

impl ModeRow {
    /// The row of mode `index` (1-based).
    pub fn new(index: usize, m: &ComplexMode) -> ModeRow {
        ModeRow {
            index,
            frequency_hz: m.frequency_hz,
            growth_rate: m.growth_rate,
            damping_ratio: m.damping_ratio,
            unstable: m.unstable,
            nodal_diameters: m.nodal_diameters(),
            direction: m.direction(),
            wave: m.direction().map(wave_name),
            residual: m.residual,
        }
    }
}

/// The JSON document of an analysis.
pub fn report(a: &Solved) -> Report {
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
            max_residual: a.modes.max_residual(),
            unstable_threshold: Thresholds::default(),
        },
        modes: modes_json(&a.modes),
    }
}

/// The header line and the tables.
pub fn render(a: &Solved, unstable_only: bool) -> String {
    let unstable: Vec<(usize, &ComplexMode)> =
        numbered(&a.modes).filter(|m| m.1.unstable).collect();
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
        "{} modes, {} unstable; largest residual {}\n\n",
        a.modes.modes.len(),
        unstable.len(),
        format::sci(a.modes.max_residual(), 1, false)
    ));
    if unstable.is_empty() {
        out.push_str("No unstable modes: nothing squeals.\n");
    } else {
        out.push_str(&format!(
            "Unstable modes (growth rate > {UNSTABLE_GROWTH:e} 1/s and > {UNSTABLE_RELATIVE:e} |s|):\n"
        ));
        out.push_str(&table(unstable.into_iter()).render(2));
    }
    if !unstable_only {
        out.push_str("\nAll modes by frequency (* unstable):\n");
        out.push_str(&table(numbered(&a.modes)).render(2));
    }
    out
}

/// Modes with their 1-based index in frequency order.
fn numbered(modes: &Modes) -> impl Iterator<Item = (usize, &ComplexMode)> {
    modes.modes.iter().enumerate().map(|(i, m)| (i + 1, m))
}

/// The mode table.
fn table<'a>(modes: impl Iterator<Item = (usize, &'a ComplexMode)>) -> Table {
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
    ]);
    for (i, m) in modes {
        let neutral = format::is_round_off(m.growth_rate, m.s.norm());
        let (nd, dir, wave) = match m.wave {
            Some(w) => (
                w.nodal_diameters.to_string(),
                format::signed(w.direction, 2),
                wave_name(w.direction).to_string(),
            ),
            None => ("-".into(), "-".into(), "-".into()),
        };
        t.row(vec![
            if m.unstable { "*" } else { "" }.into(),
            i.to_string(),
            format::hz(m.frequency_hz),
            format::mode_growth(m),
            if neutral {
                "0".into()
            } else {
                format::sci(m.damping_ratio, 2, true)
            },
            nd,
            dir,
            wave,
            format::sci(m.residual, 1, false),
        ]);
    }
    t
}
