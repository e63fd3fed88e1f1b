//! `squeal analyze`: the complex modes of a brake, unstable (squealing) ones first.

use super::brake::{form_name, mu_summary, single_mu, Brake, BrakeArgs};
use super::json::{modes_json, wave_name, ModelSummary, Report, Thresholds, SCHEMA_VERSION};
use super::table::{Align, Table};
use super::CliError;
use clap::Args;
use model_core::modes::classify::{UNSTABLE_GROWTH, UNSTABLE_RELATIVE};
use model_core::modes::{complex_modes, ComplexMode, Modes};
use model_core::{Model, RuntimeModel};

/// Options of `squeal analyze`.
#[derive(Args, Clone, Debug)]
pub struct AnalyzeArgs {
    #[command(flatten)]
    /// Which brake, and overrides.
    pub brake: BrakeArgs,

    /// Write every mode and a model summary as one JSON document instead of tables.
    #[arg(long)]
    pub json: bool,

    /// Print only the unstable modes (tables only).
    #[arg(short = 'u', long, conflicts_with = "json")]
    pub unstable_only: bool,
}

/// A brake's modes, solved.
pub struct Analysis {
    /// The brake.
    pub brake: Brake,
    /// Its degrees of freedom.
    pub dofs: usize,
    /// Its complex modes by frequency.
    pub modes: Modes,
}

/// A brake, checked and assembled.
pub struct Loaded {
    /// The brake.
    pub brake: Brake,
    /// Its runtime model.
    pub model: RuntimeModel,
}

/// Loads a brake (built-in or spec file, overrides applied), checks and assembles it.
pub fn solve_brake(args: &BrakeArgs) -> Result<Loaded, CliError> {
    let brake = args.load()?;
    let model = RuntimeModel::new(&brake.spec).map_err(|problems| {
        CliError::usage(format!(
            "{}: {}",
            brake.source,
            problems.to_string().trim_end()
        ))
    })?;
    Ok(Loaded { brake, model })
}

/// An analysis with the model it came from.
pub struct AnalysisInput {
    /// The solved modes.
    pub analysis: Analysis,
    /// The assembled model.
    pub model: RuntimeModel,
}

/// Checks, assembles and solves a brake.
pub fn solve(args: &BrakeArgs) -> Result<AnalysisInput, CliError> {
    let Loaded { brake, model } = solve_brake(args)?;
    let modes = complex_modes(&model)
        .map_err(|e| CliError::failure(format!("{}: solving for the modes: {e}", brake.source)))?;
    Ok(AnalysisInput {
        analysis: Analysis {
            dofs: model.ndof(),
            brake,
            modes,
        },
        model,
    })
}

/// Runs `squeal analyze` and returns what goes to stdout.
pub fn run(args: &AnalyzeArgs) -> Result<String, CliError> {
    let analysis = solve(&args.brake)?.analysis;
    if args.json {
        let mut text = serde_json::to_string_pretty(&report(&analysis))
            .map_err(|e| CliError::failure(format!("writing JSON: {e}")))?;
        text.push('\n');
        Ok(text)
    } else {
        Ok(render(&analysis, args.unstable_only))
    }
}

/// The JSON document of an analysis.
pub fn report(a: &Analysis) -> Report {
    let spec = &a.brake.spec;
    Report {
        schema_version: SCHEMA_VERSION,
        model: ModelSummary {
            name: spec.name.clone(),
            source: a.brake.source.clone(),
            dofs: a.dofs,
            mu: single_mu(spec),
            form: form_name(spec).to_string(),
            params: spec
                .params
                .iter()
                .map(|p| (p.name.clone(), p.value))
                .collect(),
            unstable_count: a.modes.unstable().count(),
            max_residual: a.modes.max_residual(),
            unstable_threshold: Thresholds::default(),
        },
        modes: modes_json(&a.modes),
    }
}

/// The header line and the tables.
pub fn render(a: &Analysis, unstable_only: bool) -> String {
    let spec = &a.brake.spec;
    let unstable: Vec<(usize, &ComplexMode)> =
        numbered(&a.modes).filter(|m| m.1.unstable).collect();
    let mut out = format!(
        "{} ({}): {} dofs, mu = {}, {} moment form\n",
        spec.name,
        a.brake.source,
        a.dofs,
        mu_summary(spec),
        form_name(spec)
    );
    out.push_str(&format!(
        "{} modes, {} unstable; largest residual {:.1e}\n\n",
        a.modes.modes.len(),
        unstable.len(),
        a.modes.max_residual()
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

/// Whether a mode's growth rate is round-off (neither unstable nor decaying by the thresholds).
fn is_neutral(m: &ComplexMode) -> bool {
    let g = m.growth_rate.abs();
    g <= UNSTABLE_GROWTH || g <= UNSTABLE_RELATIVE * m.s.norm()
}

/// `D` with two decimals and a sign, `0.00` for round-off either side of zero.
fn signed(d: f64) -> String {
    let s = format!("{d:+.2}");
    if s == "+0.00" || s == "-0.00" {
        "0.00".into()
    } else {
        s
    }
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
        let neutral = is_neutral(m);
        let (nd, dir, wave) = match m.wave {
            Some(w) => (
                w.nodal_diameters.to_string(),
                signed(w.direction),
                wave_name(w.direction).to_string(),
            ),
            None => ("-".into(), "-".into(), "-".into()),
        };
        t.row(vec![
            if m.unstable { "*" } else { "" }.into(),
            i.to_string(),
            format!("{:.1}", m.frequency_hz),
            if neutral {
                "0".into()
            } else {
                format!("{:+.3}", m.growth_rate)
            },
            if neutral {
                "0".into()
            } else {
                format!("{:+.2e}", m.damping_ratio)
            },
            nd,
            dir,
            wave,
            format!("{:.1e}", m.residual),
        ]);
    }
    t
}
