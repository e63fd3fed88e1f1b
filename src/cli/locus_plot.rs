//! The root-locus figure of a sweep (paper Fig. 6), shared by `squeal sweep --plot` and
//! `squeal report`: frequency and growth rate against the coefficient, and the `s` plane.

use super::format;
use super::plot::{self, colour, err, padded, STABLE};
use model_core::modes::frequency_hz;
use model_core::studies::Sweep;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Tracks that are unstable somewhere in the sweep.
pub fn unstable_tracks(s: &Sweep) -> Vec<usize> {
    (0..s.tracks.len())
        .filter(|&t| (0..s.values.len()).any(|i| s.tracks[t].unstable_at(i)))
        .collect()
}

/// Up to 15 % above the highest frequency any unstable track reaches (20 kHz when none is).
pub fn default_band(s: &Sweep) -> (f64, f64) {
    let top = unstable_tracks(s)
        .iter()
        .flat_map(|&t| s.tracks[t].frequencies_hz())
        .fold(0.0, f64::max);
    (0.0, if top > 0.0 { 1.15 * top } else { 20_000.0 })
}

/// Index of the largest growth rate of track `t`.
pub fn peak(s: &Sweep, t: usize) -> usize {
    let g = s.tracks[t].growth_rates();
    (0..g.len())
        .max_by(|&a, &b| g[a].total_cmp(&g[b]))
        .unwrap_or(0)
}

/// One panel of the root locus: a captioned chart with the shared axis styling.
fn panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: String,
    (x, y): (std::ops::Range<f64>, std::ops::Range<f64>),
    (x_desc, y_desc): (&str, &str),
) -> Result<ChartContext<'a, DB, Cartesian2d<plot::Linear, plot::Linear>>, String> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (plot::FAMILY, 18))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(78)
        .build_cartesian_2d(plot::linear(x), plot::linear(y))
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((plot::FAMILY, 14))
        .axis_desc_style((plot::FAMILY, 16))
        .light_line_style(RGBColor(238, 238, 238))
        .draw()
        .map_err(err)?;
    Ok(chart)
}

/// The root locus: three panels (frequency and growth rate against the coefficient, the `s`
/// plane) and, beside them, the legend of the unstable tracks.
pub fn draw_locus<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    s: &Sweep,
    band: (f64, f64),
    title: &str,
    unit: Option<&str>,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .titled(
            &format!("Root locus: {} swept, {title}", s.coefficient),
            (plot::FAMILY, 24),
        )
        .map_err(err)?;
    let (w, _) = root.dim_in_pixel();
    let (charts, key) = root.split_horizontally(w.saturating_sub(250));
    let panels = charts.split_evenly((1, 3));
    let unstable = unstable_tracks(s);
    let in_band = |t: usize| {
        s.tracks[t]
            .frequencies_hz()
            .iter()
            .any(|&f| f >= band.0 && f <= band.1)
    };
    let shown: Vec<usize> = (0..s.tracks.len()).filter(|&t| in_band(t)).collect();
    let colour_of = |t: usize| unstable.iter().position(|&u| u == t).map(colour);
    let (vmin, vmax) = s
        .values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let growth: Vec<f64> = shown
        .iter()
        .flat_map(|&t| s.tracks[t].growth_rates())
        .collect();
    let (gmin, gmax) = growth
        .iter()
        .fold((0.0f64, 0.0f64), |(a, b), &g| (a.min(g), b.max(g)));
    let label = plot::axis_label(&s.coefficient, unit);
    let name = label.as_str();

    // Frequency against the coefficient.
    let mut chart = panel(
        &panels[0],
        "frequency".into(),
        (vmin..vmax, band.0..band.1),
        (name, "frequency / Hz"),
    )?;
    for &t in shown.iter().filter(|&&t| colour_of(t).is_none()) {
        let pts = s.values.iter().copied().zip(s.tracks[t].frequencies_hz());
        chart
            .draw_series(LineSeries::new(pts, STABLE.stroke_width(1)))
            .map_err(err)?;
    }
    let mut entries = Vec::new();
    for &t in &shown {
        if let Some(c) = colour_of(t) {
            let pts = s.values.iter().copied().zip(s.tracks[t].frequencies_hz());
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                .map_err(err)?;
            let text = match s.tracks[t].wave_at(peak(s, t)) {
                Some(w) => format!("track {}: {} nodal diam.", t + 1, w.nodal_diameters),
                None => format!("track {}", t + 1),
            };
            entries.push((text, c, plot::Key::Line));
        }
    }
    entries.push(("stays stable".into(), STABLE, plot::Key::Line));
    plot::legend(&key, "modes that turn unstable", &entries)?;

    // Growth rate against the coefficient.
    let mut chart = panel(
        &panels[1],
        "growth rate (> 0 squeals)".into(),
        (vmin..vmax, padded(gmin, gmax)),
        (name, "growth rate / (1/s)"),
    )?;
    for &t in shown.iter().filter(|&&t| colour_of(t).is_none()) {
        let pts = s.values.iter().copied().zip(s.tracks[t].growth_rates());
        chart
            .draw_series(LineSeries::new(pts, STABLE.stroke_width(1)))
            .map_err(err)?;
    }
    for &t in &shown {
        if let Some(c) = colour_of(t) {
            let pts = s.values.iter().copied().zip(s.tracks[t].growth_rates());
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                .map_err(err)?;
        }
    }

    // The s plane: growth rate against frequency, a dot at the first value.
    let mut chart = panel(
        &panels[2],
        format!(
            "s plane (dot: {} = {})",
            s.coefficient,
            format::value(s.values[0])
        ),
        (padded(gmin, gmax), band.0..band.1),
        ("growth rate Re s / (1/s)", "frequency Im s / 2 pi / Hz"),
    )?;
    for pass in [false, true] {
        for &t in &shown {
            let c = colour_of(t);
            if c.is_some() != pass {
                continue;
            }
            let style = c.unwrap_or(STABLE);
            let pts: Vec<(f64, f64)> = s.tracks[t]
                .s
                .iter()
                .map(|z| (z.re, frequency_hz(*z)))
                .collect();
            chart
                .draw_series(LineSeries::new(
                    pts.iter().copied(),
                    style.stroke_width(if pass { 2 } else { 1 }),
                ))
                .map_err(err)?;
            if pass {
                chart
                    .draw_series(std::iter::once(Circle::new(pts[0], 4, style.filled())))
                    .map_err(err)?;
            }
        }
    }
    Ok(())
}
