//! `squeal sensitivity`: which coefficient to change to quieten a mode, from `ds/dp`.

use super::brake::{non_negative, BrakeArgs, Solved};
use super::error::CliError;
use super::format;
use super::output::{self, Mode, OutputArgs, Supports};
use super::ranking::{rank, ModeSensitivity};
use super::table::{Align, Table};
use clap::Args;
use model_core::studies::sensitivities;
use serde::Serialize;
use std::fmt::Write as _;

/// Options of `squeal sensitivity`.
#[derive(Args, Clone, Debug)]
pub struct SensitivityArgs {
    #[command(flatten)]
    /// Which brake, and overrides.
    pub brake: BrakeArgs,

    #[command(flatten)]
    /// JSON or CSV instead of tables.
    pub output: OutputArgs,

    /// Frequency of one mode, Hz: the mode nearest it (the growing one of a flutter pair)
    /// [default: every unstable mode].
    #[arg(long, value_name = "HZ", value_parser = non_negative)]
    pub mode: Option<f64>,

    /// Coefficients listed per mode, most influential on growth rate first.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..))]
    pub top: u32,
}

/// Runs `squeal sensitivity` and returns what goes to stdout.
pub fn run(args: &SensitivityArgs) -> Result<String, CliError> {
    let out = args.output.check(
        "sensitivity",
        Supports {
            csv: true,
            plot: false,
        },
        &args.brake.inputs(),
    )?;
    let Solved {
        brake,
        model,
        modes,
    } = args.brake.solve()?;
    let sens = sensitivities(&model).map_err(|e| CliError::from(e).within("sensitivities"))?;
    let chosen: Vec<usize> = match args.mode {
        Some(hz) => vec![modes
            .nearest(hz)
            .ok_or_else(|| CliError::usage("the model has no modes"))?],
        None => (0..modes.modes.len())
            .filter(|&i| modes.modes[i].unstable)
            .collect(),
    };
    let result: Vec<ModeSensitivity> = chosen
        .iter()
        .map(|&i| rank(&sens, i, &modes.modes[i]))
        .collect();
    let title = brake.title();
    match out.mode {
        Mode::Json => output::json(&SensitivityJson {
            model: title,
            modes: result,
        }),
        Mode::Csv => output::csv(
            result.iter().flat_map(|m| {
                m.effects.iter().map(move |e| EffectRow {
                    mode: m.index,
                    mode_frequency_hz: m.frequency_hz,
                    mode_growth_rate: m.growth_rate,
                    coefficient: e.coefficient.clone(),
                    value: e.value,
                    growth_per_relative: e.growth_per_relative,
                    frequency_per_relative: e.frequency_per_relative,
                    relative: e.relative,
                    frequency_rank: e.frequency_rank,
                    to_stabilize: e.to_stabilize,
                })
            }),
            &[],
        ),
        Mode::Text => Ok(text(
            &result,
            &title,
            args.top as usize,
            sens.coefficients.len(),
        )),
    }
}

/// One CSV row of `squeal sensitivity --csv`: a coefficient's effect on a mode.
#[derive(Debug, Default, Serialize)]
pub struct EffectRow {
    /// 1-based index of the mode in frequency order.
    pub mode: usize,
    /// The mode's frequency, Hz.
    pub mode_frequency_hz: f64,
    /// The mode's growth rate, 1/s.
    pub mode_growth_rate: f64,
    /// Coefficient name.
    pub coefficient: String,
    /// Its value.
    pub value: f64,
    /// `p d(Re s)/dp`, 1/s.
    pub growth_per_relative: f64,
    /// `p d(f)/dp`, Hz.
    pub frequency_per_relative: f64,
    /// `|p ds/dp| / |s|` (empty for `s = 0`).
    pub relative: Option<f64>,
    /// Rank by `|p d(f)/dp|`.
    pub frequency_rank: usize,
    /// Relative change of `p` that brings the growth rate to zero (empty: no effect).
    pub to_stabilize: Option<f64>,
}

/// One table per mode.
fn text(modes: &[ModeSensitivity], title: &str, top: usize, total: usize) -> String {
    let mut out = format!(
        "{title}: first-order sensitivity of each mode to the {total} runtime coefficients\n\
         (growth and frequency change per +100 % of the coefficient, p ds/dp; ranked by growth)\n"
    );
    if modes.is_empty() {
        let _ = writeln!(
            out,
            "\nNo unstable modes: nothing squeals (pick one with --mode HZ)."
        );
        return out;
    }
    for m in modes {
        let _ = writeln!(
            out,
            "\nMode {} at {} Hz, growth rate {} 1/s{}{}:",
            m.index,
            format::hz(m.frequency_hz),
            format::signed(m.growth_rate, 3),
            m.nodal_diameters
                .map(|k| format!(", {k} nodal diameters"))
                .unwrap_or_default(),
            if m.unstable { ", UNSTABLE" } else { "" }
        );
        let mut t = Table::new(&[
            ("coefficient", "", Align::Left),
            ("value", "", Align::Right),
            ("p d growth/dp", "1/s", Align::Right),
            ("p d freq/dp", "Hz", Align::Right),
            ("freq", "rank", Align::Right),
            ("to stabilize", "(linear)", Align::Right),
        ]);
        for e in m.effects.iter().take(top) {
            t.row(vec![
                e.coefficient.clone(),
                format::value(e.value),
                format::signed(e.growth_per_relative, 3),
                format::signed(e.frequency_per_relative, 2),
                e.frequency_rank.to_string(),
                match e.to_stabilize {
                    Some(x) if x <= -1.0 => "< -100 %".into(),
                    Some(x) if x.abs() <= 10.0 => format!("{} %", format::signed(100.0 * x, 1)),
                    Some(x) if x > 0.0 => "raise > 10x".into(),
                    Some(_) => "lower > 10x".into(),
                    None => "-".into(),
                },
            ]);
        }
        out.push_str(&t.render(2));
        if m.effects.len() > top {
            let _ = writeln!(out, "  ... {} more (--top N)", m.effects.len() - top);
        }
    }
    out
}

/// The JSON document of `squeal sensitivity --json`.
#[derive(Serialize)]
pub struct SensitivityJson {
    /// The brake, as `name (source)`.
    pub model: String,
    /// The chosen modes with every coefficient's effect.
    pub modes: Vec<ModeSensitivity>,
}
