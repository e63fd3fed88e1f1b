//! `squeal shapes`: the deflection of every body over one cycle of a mode (paper Fig. 7).

use super::brake::{non_negative, BrakeArgs, Solved};
use super::error::CliError;
use super::format;
use super::output::{self, Mode, OutputArgs, Supports};
use super::plot::{self, colour, err, padded};
use clap::Args;
use model_core::modes::{wave_name, ModeClass};
use model_core::studies::{deflection_shapes, trust, DeflectionShape};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;

/// Options of `squeal shapes`.
#[derive(Args, Clone, Debug)]
pub struct ShapesArgs {
    #[command(flatten)]
    /// Which brake, and overrides.
    pub brake: BrakeArgs,

    #[command(flatten)]
    /// CSV, plot.
    pub output: OutputArgs,

    /// Frequency of the mode, Hz: the mode nearest it (the growing one of a flutter pair).
    #[arg(long, value_name = "HZ", value_parser = non_negative)]
    pub mode: f64,

    /// Instants over one cycle.
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u32).range(1..=64))]
    pub phases: u32,

    /// Positions per distributed body.
    #[arg(long, default_value_t = 201, value_parser = clap::value_parser!(u32).range(2..=10_000))]
    pub points: u32,
}

/// One CSV row of `squeal shapes --csv`: a body's deflection at a position and instant.
#[derive(Debug, Default, Serialize)]
pub struct ShapeRow {
    /// Body name.
    pub body: String,
    /// Phase `omega t` over the cycle, rad.
    pub phase: f64,
    /// Position, m.
    pub x: f64,
    /// Deflection of the unit-norm mode shape.
    pub w: f64,
}

/// Runs `squeal shapes` and returns what goes to stdout.
pub fn run(args: &ShapesArgs) -> Result<String, CliError> {
    if args.output.json {
        return Err(CliError::usage(
            "squeal shapes has no JSON output (use --csv)",
        ));
    }
    args.brake.needs_beam("shapes")?;
    let out = args.output.check(
        "shapes",
        Supports {
            csv: true,
            plot: true,
        },
        &args.brake.inputs(),
    )?;
    let Solved {
        brake,
        model,
        modes,
    } = args.brake.solve()?;
    let index = modes
        .nearest(args.mode)
        .ok_or_else(|| CliError::usage("the model has no modes"))?;
    let mode = &modes.modes[index];
    let shape = deflection_shapes(&model, mode, args.points as usize, args.phases as usize)
        .map_err(|e| CliError::from(e).within("deflection shapes"))?;
    let flag = trust(&model, std::slice::from_ref(mode)).remove(0);
    let mut head = format!(
        "{}: mode {} at {} Hz, growth rate {} 1/s{}",
        brake.title(),
        index + 1,
        format::hz(mode.frequency_hz),
        format::mode_growth(mode),
        match mode.class {
            ModeClass::Unstable => ", UNSTABLE".to_string(),
            ModeClass::Unresolved => format!(
                ", UNRESOLVED (error bound {} 1/s)",
                format::sci(mode.error_bound, 1, false)
            ),
            ModeClass::Stable => String::new(),
        }
    );
    if let Some(w) = mode.wave {
        let _ = write!(
            head,
            ", {} nodal diameters, {} (D = {})",
            w.nodal_diameters,
            wave_name(w.direction),
            format::signed(w.direction, 2)
        );
    }
    head.push('\n');
    let _ = writeln!(
        head,
        "basis: {} (at {} of the {} Hz ceiling of `{}`{})",
        if flag.trusted {
            "trusted"
        } else {
            "NOT trusted"
        },
        format::fixed(flag.margin, 2),
        format::fixed(flag.ceiling_hz, 0),
        flag.body,
        if flag.top_wavenumber {
            "; the highest nodal-diameter count of the disc basis"
        } else {
            ""
        }
    );
    if let Some((path, _)) = &out.plot {
        let title = head.lines().next().unwrap_or_default().to_string();
        plot::render(
            path,
            (1400, 900),
            |root| draw(root, &shape, &title),
            |root| draw(root, &shape, &title),
        )?;
    }
    if out.mode == Mode::Csv {
        let phases = &shape.phases;
        let rows = shape.bodies.iter().flat_map(|b| {
            b.w.iter().enumerate().flat_map(move |(k, row)| {
                b.x.iter().zip(row).map(move |(&x, &w)| ShapeRow {
                    body: b.body.clone(),
                    phase: phases[k],
                    x,
                    w,
                })
            })
        });
        return output::csv(rows, &[]);
    }
    let mut text = head;
    let _ = writeln!(
        text,
        "\nlargest deflection over the cycle (unit-norm mode shape):"
    );
    for b in &shape.bodies {
        let peak = b.w.iter().flatten().fold(0.0f64, |m, w| m.max(w.abs()));
        let _ = writeln!(text, "  {:<10} {}", b.body, format::sig(peak, 4));
    }
    if let Some((path, _)) = &out.plot {
        let _ = writeln!(text, "\nShapes written to {}", path.display());
    }
    Ok(text)
}

/// Two panels: the whole disc, and the pads with the disc under them, stacked by side.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    shape: &DeflectionShape,
    title: &str,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, (plot::FAMILY, 20)).map_err(err)?;
    let (top, bottom) = root.split_vertically(440);
    let (w, _) = top.dim_in_pixel();
    // The phase legend sits beside both panels, never over a curve.
    let (top, key) = top.split_horizontally(w.saturating_sub(170));
    let (bottom, _) = bottom.split_horizontally(w.saturating_sub(170));
    let label = (plot::FAMILY, 16);
    let axis = (plot::FAMILY, 14);
    let peak = |b: &model_core::studies::BodyShape| {
        b.w.iter().flatten().fold(0.0f64, |m, w| m.max(w.abs()))
    };
    let phase_colour = |k: usize| colour(k % 8);
    let Some(disc) = shape.bodies.first() else {
        return Ok(());
    };
    let amp = shape
        .bodies
        .iter()
        .map(peak)
        .fold(0.0, f64::max)
        .max(1e-300);

    let (x0, x1) = (disc.x[0], disc.x[disc.x.len() - 1]);
    let mut chart = ChartBuilder::on(&top)
        .caption("disc over one cycle", (plot::FAMILY, 18))
        .margin(14)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, padded(-peak(disc), peak(disc)))
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("x / m (pad centre at 0)")
        .y_desc("w (unit-norm shape, dimensionless)")
        .label_style(axis)
        .axis_desc_style(label)
        .light_line_style(RGBColor(238, 238, 238))
        .x_label_formatter(&|v| format::value(*v))
        .y_label_formatter(&|v| format::value(*v))
        .draw()
        .map_err(err)?;
    let mut entries = Vec::new();
    for (k, row) in disc.w.iter().enumerate() {
        let c = phase_colour(k);
        chart
            .draw_series(LineSeries::new(
                disc.x.iter().copied().zip(row.iter().copied()),
                c.stroke_width(2),
            ))
            .map_err(err)?;
        entries.push((
            format!("{} deg", format::fixed(shape.phases[k].to_degrees(), 0)),
            c,
            plot::Key::Line,
        ));
    }
    plot::legend(&key, "omega t", &entries)?;

    // Under the pads: every other body stacked in dof order below the disc; a body of one
    // point (a rigid body without pitch) is a dot per instant at its reference position.
    let pads: Vec<_> = shape
        .bodies
        .iter()
        .skip(1)
        .filter(|b| !b.x.is_empty())
        .collect();
    let (lo, hi) = pads
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.x[0]), b.max(p.x[p.x.len() - 1]))
        });
    // A brake of point bodies only still gets a band to draw in.
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.05, hi + 0.05)
    };
    if !(lo.is_finite() && hi.is_finite()) {
        return Ok(());
    }
    let gap = 2.5 * amp;
    let levels: Vec<f64> = (0..=pads.len())
        .map(|i| (pads.len() as f64 / 2.0 - i as f64) * gap)
        .collect();
    let mut chart = ChartBuilder::on(&bottom)
        .caption(
            "under the pads: bodies offset for clarity (disc, then each body in dof order; dots: one-point bodies)",
            (plot::FAMILY, 18),
        )
        .margin(14)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(
            padded(lo, hi),
            padded(levels[levels.len() - 1] - amp, levels[0] + amp),
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("x / m")
        .y_desc("w + offset (dimensionless)")
        .label_style(axis)
        .axis_desc_style(label)
        .light_line_style(RGBColor(238, 238, 238))
        .x_label_formatter(&|v| format::value(*v))
        .y_labels(0)
        .draw()
        .map_err(err)?;
    let bodies = std::iter::once(disc).chain(pads.iter().copied());
    for (level, b) in levels.iter().zip(bodies) {
        for (k, row) in b.w.iter().enumerate() {
            if b.x.len() == 1 {
                chart
                    .draw_series(std::iter::once(Circle::new(
                        (b.x[0], level + row[0]),
                        4,
                        phase_colour(k).filled(),
                    )))
                    .map_err(err)?;
                continue;
            }
            let pts: Vec<(f64, f64)> =
                b.x.iter()
                    .zip(row)
                    .filter(|(x, _)| **x >= lo && **x <= hi)
                    .map(|(&x, &w)| (x, level + w))
                    .collect();
            chart
                .draw_series(LineSeries::new(pts, phase_colour(k).stroke_width(2)))
                .map_err(err)?;
        }
        chart
            .draw_series(std::iter::once(Text::new(
                b.body.clone(),
                (lo, level + 0.6 * amp),
                (plot::FAMILY, 16),
            )))
            .map_err(err)?;
    }
    Ok(())
}
