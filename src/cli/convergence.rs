//! `squeal convergence`: the unstable modes against test-function counts (paper section 2.4,
//! Figs. 4 and 5).

use super::brake::BrakeArgs;
use super::error::did_you_mean;
use super::error::CliError;
use super::format;
use super::output::{self, Mode, OutputArgs, Supports};
use super::table::{Align, Table};
use clap::Args;
use model_core::modes::ComplexMode;
use model_core::studies::{convergence, Convergence};
use serde::Serialize;
use std::fmt::Write as _;

/// Options of `squeal convergence`.
#[derive(Args, Clone, Debug)]
pub struct ConvergenceArgs {
    #[command(flatten)]
    /// Which brake, and overrides.
    pub brake: BrakeArgs,

    /// Bodies whose test-function count is varied, comma-separated (disc, outer, inner built in).
    #[arg(long, value_delimiter = ',', default_value = "disc")]
    pub body: Vec<String>,

    /// Test-function counts to solve, comma-separated (the disc needs even counts).
    #[arg(long, value_delimiter = ',', default_value = "10,14,20,30",
          value_parser = clap::value_parser!(u32).range(1..=400))]
    pub counts: Vec<u32>,

    #[command(flatten)]
    /// JSON instead of tables (the modes at every count).
    pub output: OutputArgs,
}

/// Runs `squeal convergence` and returns what goes to stdout.
pub fn run(args: &ConvergenceArgs) -> Result<String, CliError> {
    let out = args
        .output
        .check("convergence", Supports::default(), &args.brake.inputs())?;
    args.brake.needs_beam("convergence")?;
    let loaded = args.brake.model()?;
    let spec = loaded.brake.beam("convergence")?;
    for b in &args.body {
        if !spec.bodies.iter().any(|x| &x.name == b) {
            let known: Vec<&str> = spec.bodies.iter().map(|x| x.name.as_str()).collect();
            return Err(CliError::usage(format!(
                "--body {b}: no such body{}; the brake has {}",
                did_you_mean(b, &known),
                known.join(", ")
            )));
        }
    }
    let mut counts: Vec<usize> = args.counts.iter().map(|&c| c as usize).collect();
    counts.sort_unstable();
    counts.dedup();
    let bodies: Vec<&str> = args.body.iter().map(String::as_str).collect();
    let conv = convergence(&loaded.model, &bodies, &counts)
        .map_err(|e| CliError::from(e).within("--counts / --body"))?;
    for p in &conv.points {
        let modes = model_core::modes::Modes {
            modes: p.modes.clone(),
        };
        super::brake::trusted(&modes, &loaded.model)
            .map_err(|e| e.within(format!("at {} functions", p.count)))?;
    }
    let title = loaded.brake.title();
    if out.mode == Mode::Json {
        return output::json(&ConvergenceJson::new(&conv, &title));
    }
    Ok(text(&conv, &title))
}

/// The modes unstable at the reference (largest) count.
fn tracked(c: &Convergence) -> Vec<usize> {
    let modes = &c.points[c.reference].modes;
    (0..modes.len()).filter(|&i| modes[i].unstable).collect()
}

/// Change from the previous count relative to it, percent, or `-` for the first.
fn change(v: &[f64], i: usize) -> String {
    if i == 0 || v[i - 1] == 0.0 {
        "-".into()
    } else {
        format::signed(100.0 * (v[i] - v[i - 1]) / v[i - 1].abs(), 4)
    }
}

/// The summary and one table per unstable mode.
fn text(c: &Convergence, title: &str) -> String {
    let bodies = c.bodies.join(" + ");
    let mut out = format!("{title}: test functions of {bodies} varied (paper section 2.4)\n\n");
    let mut t = Table::new(&[
        ("functions", "", Align::Right),
        ("dofs", "", Align::Right),
        ("unstable", "modes", Align::Right),
    ]);
    for p in &c.points {
        t.row(vec![
            p.count.to_string(),
            p.ndof.to_string(),
            p.modes.iter().filter(|m| m.unstable).count().to_string(),
        ]);
    }
    out.push_str(&t.render(2));
    let modes = tracked(c);
    let reference = &c.points[c.reference];
    if modes.is_empty() {
        let _ = writeln!(
            out,
            "\nNo mode is unstable at {} functions: nothing to follow.",
            reference.count
        );
        return out;
    }
    let _ = writeln!(
        out,
        "\nUnstable modes at {} functions, followed to the other counts by disc wave and nearest s\n\
         (change: relative to the previous count):",
        reference.count
    );
    for &m in &modes {
        let r = &reference.modes[m];
        let _ = writeln!(
            out,
            "\nMode at {} Hz{}:",
            format::hz(r.frequency_hz),
            r.nodal_diameters()
                .map(|k| format!(", {k} nodal diameters"))
                .unwrap_or_default()
        );
        let f = c.frequencies_hz(m);
        let g = c.growth_rates(m);
        // At each count, the solved mode the path landed on: absent when its wave differs.
        let found: Vec<Option<&ComplexMode>> = c
            .points
            .iter()
            .zip(&c.paths[m])
            .map(|(p, s)| {
                p.modes
                    .iter()
                    .find(|x| x.s == *s)
                    .filter(|x| x.nodal_diameters() == r.nodal_diameters())
            })
            .collect();
        let mut t = Table::new(&[
            ("functions", "", Align::Right),
            ("frequency", "Hz", Align::Right),
            ("change", "%", Align::Right),
            ("growth rate", "1/s", Align::Right),
            ("change", "%", Align::Right),
        ]);
        let mut absent = false;
        for (i, p) in c.points.iter().enumerate() {
            let Some(x) = found[i] else {
                absent = true;
                t.row(vec![
                    p.count.to_string(),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                ]);
                continue;
            };
            let prev = i.checked_sub(1).and_then(|k| found[k]);
            t.row(vec![
                p.count.to_string(),
                format::fixed(f[i], 2),
                if prev.is_some() {
                    change(&f, i)
                } else {
                    "-".into()
                },
                if x.unstable {
                    format::signed(g[i], 3)
                } else {
                    "stable".into()
                },
                match prev {
                    Some(q) if q.unstable && x.unstable => change(&g, i),
                    _ => "-".into(),
                },
            ]);
        }
        out.push_str(&t.render(2));
        if absent {
            let _ = writeln!(
                out,
                "  (-: no mode with this disc wave at that count; the basis does not hold it)"
            );
        }
    }
    out
}

/// The JSON document of `squeal convergence --json`.
#[derive(Serialize)]
pub struct ConvergenceJson {
    /// The brake, as `name (source)`.
    pub model: String,
    /// The bodies varied.
    pub bodies: Vec<String>,
    /// Counts solved, increasing.
    pub counts: Vec<usize>,
    /// Degrees of freedom at each count.
    pub dofs: Vec<usize>,
    /// Number of unstable modes at each count.
    pub unstable_count: Vec<usize>,
    /// The modes unstable at the largest count, followed across the counts.
    pub modes: Vec<PathJson>,
}

/// One mode across the counts.
#[derive(Serialize)]
pub struct PathJson {
    /// 1-based index at the largest count.
    pub index: usize,
    /// Dominant nodal diameters at the largest count.
    pub nodal_diameters: Option<usize>,
    /// Frequency at each count, Hz.
    pub frequency_hz: Vec<f64>,
    /// Growth rate at each count, 1/s.
    pub growth_rate: Vec<f64>,
}

impl ConvergenceJson {
    /// The JSON view of a convergence study.
    pub fn new(c: &Convergence, model: &str) -> ConvergenceJson {
        let reference = &c.points[c.reference];
        ConvergenceJson {
            model: model.to_string(),
            bodies: c.bodies.clone(),
            counts: c.points.iter().map(|p| p.count).collect(),
            dofs: c.points.iter().map(|p| p.ndof).collect(),
            unstable_count: c
                .points
                .iter()
                .map(|p| p.modes.iter().filter(|m| m.unstable).count())
                .collect(),
            modes: tracked(c)
                .into_iter()
                .map(|m| PathJson {
                    index: m + 1,
                    nodal_diameters: reference.modes[m].nodal_diameters(),
                    frequency_hz: c.frequencies_hz(m),
                    growth_rate: c.growth_rates(m),
                })
                .collect(),
        }
    }
}
