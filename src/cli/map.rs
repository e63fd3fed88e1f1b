//! `squeal map`: the largest growth rate on a grid of two runtime coefficients.

use super::brake::{suspects, unit_of, BrakeArgs};
use super::error::CliError;
use super::format;
use super::grid::{parse_axis, slot_of, study_error, Axis};
use super::json::Lazy;
use super::map_plot::{at, draw};
use super::output::{self, Mode, OutputArgs, Supports};
use super::plot;
use super::progress::{bar, control};
use super::table::{Align, Table};
use clap::Args;
use model_core::studies::{stability_map_with, MapOptions, StabilityMap};
use serde::Serialize;
use std::f64::consts::TAU;
use std::fmt::Write as _;

/// Options of `squeal map`.
#[derive(Args, Clone, Debug)]
pub struct MapArgs {
    #[command(flatten)]
    /// Which brake, and overrides.
    pub brake: BrakeArgs,

    #[command(flatten)]
    /// JSON, CSV, heat map.
    pub output: OutputArgs,

    /// Columns: NAME:FROM:TO:N, N values of a runtime coefficient.
    #[arg(long, value_name = "NAME:FROM:TO:N", default_value = "mu:0:0.7:15",
          value_parser = parse_axis, allow_hyphen_values = true)]
    pub x: Axis,

    /// Rows: NAME:FROM:TO:N, N values of a runtime coefficient.
    #[arg(long, value_name = "NAME:FROM:TO:N", default_value = "k_p6:1e9:5e9:9",
          value_parser = parse_axis, allow_hyphen_values = true)]
    pub y: Axis,
}

/// Runs `squeal map` and returns what goes to stdout.
pub fn run(args: &MapArgs) -> Result<String, CliError> {
    if args.x.name == args.y.name {
        return Err(CliError::usage(format!(
            "--x and --y both vary `{}`",
            args.x.name
        )));
    }
    let out = args.output.check(
        "map",
        Supports {
            csv: true,
            plot: true,
        },
        &args.brake.inputs(),
    )?;
    let loaded = args.brake.model()?;
    // The map checks every value of both axes once, before any solve.
    let x = slot_of(&loaded.model, &args.x.name, "--x")?;
    let y = slot_of(&loaded.model, &args.y.name, "--y")?;
    let count = (args.x.values.len() * args.y.values.len()) as u64;
    let progress = bar(count, "stability map");
    let options = MapOptions {
        control: control(&progress),
        ..MapOptions::default()
    };
    let result = stability_map_with(
        &loaded.model,
        x,
        &args.x.values,
        y,
        &args.y.values,
        &options,
    );
    progress.finish_and_clear();
    let flags = [("--x", args.x.name.as_str()), ("--y", args.y.name.as_str())];
    let map = result.map_err(|e| study_error(e, &flags, "stability map"))?;
    if let Some(k) = (0..map.max_growth.len()).find(|&k| !map.max_growth[k].is_finite()) {
        let (i, j) = (k / map.b_values.len(), k % map.b_values.len());
        return Err(CliError::failure(format!(
            "stability map: the growth rate at {} = {}, {} = {} is not finite: the result cannot be trusted.\n{}",
            map.a,
            format::value(map.a_values[i]),
            map.b,
            format::value(map.b_values[j]),
            suspects(&loaded.model)
        )));
    }
    let title = loaded.brake.title();
    if let Some((path, _)) = &out.plot {
        let unit = |name: &str| unit_of(&loaded.brake, &loaded.model, name);
        let x_label = plot::axis_label(&map.a, unit(&map.a).as_deref());
        let y_label = plot::axis_label(&map.b, unit(&map.b).as_deref());
        plot::render(
            path,
            (1000, 720),
            |root| draw(root, &map, &title, (&x_label, &y_label)),
            |root| draw(root, &map, &title, (&x_label, &y_label)),
        )?;
    }
    match out.mode {
        Mode::Csv => csv(&map),
        Mode::Json => output::json(&MapJson {
            model: &title,
            x: &map.a,
            y: &map.b,
            x_values: &map.a_values,
            y_values: &map.b_values,
            cells: Lazy(|| cells(&map)),
        }),
        Mode::Text => {
            let mut text = text(&map, &title);
            if let Some((path, _)) = &out.plot {
                let _ = writeln!(text, "\nHeat map written to {}", path.display());
            }
            Ok(text)
        }
    }
}

/// The frequency of the most unstable mode of cell `k`; `None` where no mode is unstable (the
/// largest `Re s` there is round-off of some stable mode, and its frequency means nothing).
fn unstable_frequency(m: &StabilityMap, k: usize) -> Option<f64> {
    (m.unstable[k] > 0).then_some(m.frequency_hz[k])
}

/// The largest growth rate of a cell, one decimal, `0` when it is round-off.
fn cell(m: &StabilityMap, k: usize) -> String {
    let g = m.max_growth[k];
    let s_norm = TAU * m.frequency_hz[k].abs();
    if m.unstable[k] == 0 && format::is_round_off(g, s_norm) {
        "0".into()
    } else {
        format::signed(g, 1)
    }
}

/// A grid table: rows of y (top: the largest), a column per x.
fn grid_table(m: &StabilityMap, f: impl Fn(usize) -> String) -> Table {
    let heads: Vec<String> = m.a_values.iter().map(|&v| format::value(v)).collect();
    let corner = format!("{} \\ {}", m.b, m.a);
    let mut cols: Vec<(&str, &str, Align)> = vec![(&corner, "", Align::Right)];
    cols.extend(heads.iter().map(|h| (h.as_str(), "", Align::Right)));
    let mut t = Table::new(&cols);
    let mut rows: Vec<usize> = (0..m.b_values.len()).collect();
    if m.b_values.first() < m.b_values.last() {
        rows.reverse();
    }
    for j in rows {
        let mut row = vec![format::value(m.b_values[j])];
        row.extend((0..m.a_values.len()).map(|i| f(at(m, i, j))));
        t.row(row);
    }
    t
}

/// The growth table, the unstable-count table and the frequency of the most unstable mode.
fn text(m: &StabilityMap, title: &str) -> String {
    let mut out = format!(
        "{title}: {} x {} grid of {} (columns) and {} (rows)\n\n",
        m.a_values.len(),
        m.b_values.len(),
        m.a,
        m.b
    );
    let _ = writeln!(out, "Largest growth rate of any mode, 1/s (> 0 squeals):");
    out.push_str(&grid_table(m, |k| cell(m, k)).render(2));
    let _ = writeln!(out, "\nNumber of unstable modes:");
    out.push_str(&grid_table(m, |k| m.unstable[k].to_string()).render(2));
    let _ = writeln!(
        out,
        "\nFrequency of the most unstable mode, Hz (- where none is):"
    );
    out.push_str(
        &grid_table(m, |k| {
            unstable_frequency(m, k).map_or_else(|| "-".into(), |f| format::fixed(f, 0))
        })
        .render(2),
    );
    let worst =
        (0..m.max_growth.len()).max_by(|&a, &b| m.max_growth[a].total_cmp(&m.max_growth[b]));
    if let Some(k) = worst.filter(|&k| m.unstable[k] > 0) {
        let (i, j) = (k / m.b_values.len(), k % m.b_values.len());
        let _ = writeln!(
            out,
            "\nLoudest: {} = {}, {} = {}: {} 1/s at {} Hz",
            m.a,
            format::value(m.a_values[i]),
            m.b,
            format::value(m.b_values[j]),
            format::signed(m.max_growth[k], 1),
            format::fixed(m.frequency_hz[k], 0)
        );
    } else {
        let _ = writeln!(
            out,
            "\nNo cell has an unstable mode: nothing squeals on this grid."
        );
    }
    out
}

/// One CSV row of `squeal map --csv` (the `x` and `y` columns are named after the coefficients).
#[derive(Debug, Default, Serialize)]
pub struct CellRow {
    /// x value.
    pub x: f64,
    /// y value.
    pub y: f64,
    /// Largest `Re s` of any mode, 1/s.
    pub max_growth: f64,
    /// Frequency of the most unstable mode, Hz; empty where no mode is unstable.
    pub frequency_hz: Option<f64>,
    /// Number of unstable modes.
    pub unstable: usize,
}

/// Every cell, x-major, made as it is written (a map's rows are never held in memory).
fn cells(m: &StabilityMap) -> impl Iterator<Item = CellRow> + '_ {
    m.a_values.iter().enumerate().flat_map(move |(i, &x)| {
        m.b_values.iter().enumerate().map(move |(j, &y)| {
            let k = at(m, i, j);
            CellRow {
                x,
                y,
                max_growth: m.max_growth[k],
                frequency_hz: unstable_frequency(m, k),
                unstable: m.unstable[k],
            }
        })
    })
}

/// One row per cell.
fn csv(m: &StabilityMap) -> Result<String, CliError> {
    output::csv(cells(m), &[("x", &m.a), ("y", &m.b)])
}

/// The JSON document of `squeal map --json`, a view of the map (its cells are serialised from
/// the map as they are written).
#[derive(Serialize)]
#[serde(bound = "Lazy<F>: Serialize")]
pub struct MapJson<'a, F> {
    /// The brake, as `name (source)`.
    pub model: &'a str,
    /// Coefficient along x.
    pub x: &'a str,
    /// Coefficient along y.
    pub y: &'a str,
    /// Its values.
    pub x_values: &'a [f64],
    /// Its values.
    pub y_values: &'a [f64],
    /// Every cell, x-major (`frequency_hz` is null where no mode is unstable).
    pub cells: Lazy<F>,
}
