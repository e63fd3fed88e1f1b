//! `squeal shapes`: the deflection of every body over one cycle of a mode (paper Fig. 7).

use super::brake::{non_negative, BrakeArgs, Solved};
use super::error::CliError;
use super::format;
use super::output::{self, Mode, OutputArgs, Supports};
use super::plot::{self, colour, err, padded};
use clap::Args;
use model_core::modes::{wave_name, ModeClass};
use model_core::studies::{deflection_shapes, trust, BodyShape, DeflectionShape};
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
            (1400, 1100),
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

/// Largest |w| of a body over the cycle.
fn peak(b: &BodyShape) -> f64 {
    b.w.iter().flatten().fold(0.0f64, |m, w| m.max(w.abs()))
}

/// Two parts: the whole disc over the cycle, then under the pads one strip per body, each on
/// its own deflection scale (its axis says how large), named in the margin beside it.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    shape: &DeflectionShape,
    title: &str,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, (plot::FAMILY, 20)).map_err(err)?;
    let (w, _) = root.dim_in_pixel();
    // The phase legend sits beside both parts, never over a curve.
    let (root, key) = root.split_horizontally(w.saturating_sub(170));
    let (top, bottom) = root.split_vertically(420);
    let Some(disc) = shape.bodies.first() else {
        return Ok(());
    };
    let mut chart = ChartBuilder::on(&top)
        .caption("disc over one cycle", (plot::FAMILY, 18))
        .margin(14)
        .x_label_area_size(40)
        .y_label_area_size(90)
        .build_cartesian_2d(
            plot::linear(disc.x[0]..disc.x[disc.x.len() - 1]),
            plot::linear(padded(-peak(disc), peak(disc))),
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("x / m (pad centre at 0)")
        .y_desc("w (unit-norm shape)")
        .label_style((plot::FAMILY, 14))
        .axis_desc_style((plot::FAMILY, 16))
        .light_line_style(RGBColor(238, 238, 238))
        .draw()
        .map_err(err)?;
    let mut entries = Vec::new();
    for (k, row) in disc.w.iter().enumerate() {
        let c = colour(k);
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
    under_the_pads(&bottom, shape)
}

/// One strip per body under the pads (the disc first, then each body in dof order), sharing the
/// x axis; a body of one point (a rigid body without pitch) is a marker per instant.
fn under_the_pads<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    shape: &DeflectionShape,
) -> Result<(), String> {
    let bodies: Vec<&BodyShape> = shape.bodies.iter().filter(|b| !b.x.is_empty()).collect();
    let pads = &bodies[1.min(bodies.len())..];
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
    if !(lo.is_finite() && hi.is_finite()) || bodies.is_empty() {
        return Ok(());
    }
    let caption = "under the pads: each body on its own scale (its axis), dots: one-point bodies";
    let area = area.titled(caption, (plot::FAMILY, 18)).map_err(err)?;
    let (_, h) = area.dim_in_pixel();
    // Every strip the same height; the last one also carries the x axis.
    let axis_h = 44u32;
    let strip = (h.saturating_sub(axis_h) / bodies.len() as u32).max(20);
    let mut rest = area;
    for (i, b) in bodies.iter().enumerate() {
        let last = i + 1 == bodies.len();
        let (this, next) = if last {
            (rest.clone(), rest.clone())
        } else {
            rest.split_vertically(strip)
        };
        rest = next;
        let amp = peak(b).max(1e-300);
        let mut chart = ChartBuilder::on(&this)
            .margin_left(14)
            .margin_right(14)
            .margin_top(4)
            .x_label_area_size(if last { axis_h } else { 0 })
            .y_label_area_size(90)
            .build_cartesian_2d(
                plot::linear(padded(lo, hi)),
                plot::linear_with(-1.15 * amp..1.15 * amp, 5),
            )
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(if last { "x / m" } else { "" })
            .y_desc(b.body.as_str())
            .label_style((plot::FAMILY, 12))
            .axis_desc_style((plot::FAMILY, 15))
            .light_line_style(RGBColor(245, 245, 245))
            .x_labels(if last { 10 } else { 0 })
            .draw()
            .map_err(err)?;
        for (k, row) in b.w.iter().enumerate() {
            if b.x.len() == 1 {
                chart
                    .draw_series(std::iter::once(Circle::new(
                        (b.x[0], row[0]),
                        4,
                        colour(k).filled(),
                    )))
                    .map_err(err)?;
                continue;
            }
            let pts =
                b.x.iter()
                    .zip(row)
                    .filter(|(x, _)| **x >= lo && **x <= hi)
                    .map(|(&x, &w)| (x, w));
            chart
                .draw_series(LineSeries::new(pts, colour(k).stroke_width(2)))
                .map_err(err)?;
        }
    }
    Ok(())
}
