//! Mode shapes of the unstable modes as small multiples: the disc's deflection at eight
//! instants over one cycle, one small figure per mode, with each body's largest deflection.

use super::html::{self, Section, Table};
use super::Context;
use crate::cli::error::CliError;
use crate::cli::format;
use crate::cli::plot::{self, colour, err, padded};
use model_core::modes::{wave_name, ComplexMode};
use model_core::studies::{deflection_shapes, BodyShape, DeflectionShape};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Most modes drawn (the fastest-growing ones).
const MOST: usize = 8;
/// Instants over one cycle.
const PHASES: usize = 8;
/// Positions per distributed body.
const POINTS: usize = 161;

/// Largest |w| of a body over the cycle.
fn peak(b: &BodyShape) -> f64 {
    b.w.iter().flatten().fold(0.0f64, |m, w| m.max(w.abs()))
}

/// One small multiple: the disc over the cycle.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    shape: &DeflectionShape,
    title: &str,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let Some(disc) = shape.bodies.iter().find(|b| b.x.len() > 1) else {
        return Ok(());
    };
    let amp = peak(disc).max(1e-300);
    let mut chart = ChartBuilder::on(root)
        .caption(title, (plot::FAMILY, 16))
        .margin(8)
        .x_label_area_size(34)
        .y_label_area_size(64)
        .build_cartesian_2d(
            plot::linear(disc.x[0]..disc.x[disc.x.len() - 1]),
            plot::linear(padded(-amp, amp)),
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(format!("{}: x / m (pad centre at 0)", disc.body))
        .y_desc("w (unit-norm shape)")
        .label_style((plot::FAMILY, 12))
        .axis_desc_style((plot::FAMILY, 13))
        .light_line_style(RGBColor(238, 238, 238))
        .draw()
        .map_err(err)?;
    for (k, row) in disc.w.iter().enumerate() {
        chart
            .draw_series(LineSeries::new(
                disc.x.iter().copied().zip(row.iter().copied()),
                colour(k).stroke_width(2),
            ))
            .map_err(err)?;
    }
    Ok(())
}

/// The figure and body table of one mode.
fn multiple(cx: &Context, m: &ComplexMode) -> Result<String, CliError> {
    let shape = deflection_shapes(&cx.solved.model, m, POINTS, PHASES)
        .map_err(|e| CliError::from(e).within("deflection shapes"))?;
    let title = format!(
        "mode {}: {} Hz, {} 1/s{}",
        m.index,
        format::hz(m.frequency_hz),
        format::mode_growth(m),
        m.wave
            .map(|w| format!(", {} ND {}", w.nodal_diameters, wave_name(w.direction)))
            .unwrap_or_default()
    );
    let svg = plot::svg_string((620, 330), |root| draw(root, &shape, &title))
        .map_err(|e| CliError::failure(format!("drawing the mode shapes: {e}")))?;
    let phases: Vec<String> = shape
        .phases
        .iter()
        .map(|p| format::fixed(p.to_degrees(), 0))
        .collect();
    let mut out = html::figure(
        &svg,
        &format!(
            "{title} ({}): the disc at omega t = {} deg, one colour per instant.",
            super::verdict::class_name(m.class),
            phases.join(", ")
        ),
    );
    let mut t = Table::new(&[("<body", ""), ("largest deflection", "unit-norm shape")]);
    for b in &shape.bodies {
        t.row("", vec![b.body.clone(), format::sig(peak(b), 4)]);
    }
    out.push_str(&t.html());
    Ok(format!("<div>{out}</div>\n"))
}

/// The mode-shapes section.
pub fn section(cx: &Context) -> Result<Section, CliError> {
    let s = cx.solved;
    let done = |body: String| {
        Ok(Section {
            id: "shapes",
            title: "Mode shapes",
            body,
        })
    };
    if s.brake.spec.is_none() {
        return done(html::p(
            "The brake is given as matrices: it has no bodies to draw (mode shapes need a beam model).",
        ));
    }
    let mut unstable: Vec<&ComplexMode> = s.modes.unstable().collect();
    if unstable.is_empty() {
        return done(html::p("No mode is unstable: no shape to draw."));
    }
    unstable.sort_by(|a, b| b.growth_rate.total_cmp(&a.growth_rate));
    let shown = unstable.len().min(MOST);
    let mut body = html::p(&format!(
        "The disc's deflection over one cycle of each unstable mode{} (the full deflection of \
         every body: `squeal shapes --mode HZ --plot FILE`).",
        if unstable.len() > MOST {
            format!(", the {MOST} fastest-growing of {}", unstable.len())
        } else {
            String::new()
        }
    ));
    let mut chosen = unstable[..shown].to_vec();
    chosen.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    body.push_str("<div class=\"multiples\">\n");
    for m in chosen {
        body.push_str(&multiple(cx, m)?);
    }
    body.push_str("</div>\n");
    done(body)
}
