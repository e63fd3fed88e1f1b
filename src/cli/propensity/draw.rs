//! The summary as a figure: P(squeal) by family and by band, with their intervals.

use super::*;

/// Occurrence by band (bars with Wilson whiskers) beside the growth-rate distribution.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    s: &Summary,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .titled(
            &format!(
                "Squeal propensity, {}: P = {:.3} ({} samples)",
                s.run.model, s.squeal.p, s.samples
            ),
            (plot::FAMILY, 20),
        )
        .map_err(err)?;
    let (left, right) = root.split_horizontally(620);
    let (w, _) = right.dim_in_pixel();
    // The histogram's key in its own column, never over a bar.
    let (right, key) = right.split_horizontally(w.saturating_sub(200));
    draw_bands(&left, s)?;
    draw_growth(&right, &key, s)
}

/// Label and axis text styles of both panels.
const LABEL: (&str, u32) = (plot::FAMILY, 16);
/// Tick labels.
const AXIS: (&str, u32) = (plot::FAMILY, 13);

/// Left panel: the share of samples squealing per third-octave band, with Wilson whiskers.
fn draw_bands<DB: DrawingBackend>(
    left: &DrawingArea<DB, Shift>,
    s: &Summary,
) -> Result<(), String> {
    let (label, axis) = (LABEL, AXIS);
    // Left: share of samples squealing per third-octave band.
    let n = s.bands.len().max(1);
    let top = s
        .bands
        .iter()
        .map(|b| b.estimate.hi)
        .fold(0.05f64, f64::max)
        .min(1.0)
        * 1.1;
    let mut chart = ChartBuilder::on(left)
        .margin(16)
        .caption(
            "share of samples squealing, by third-octave band (lines: Wilson 95 %)",
            label,
        )
        .x_label_area_size(48)
        .y_label_area_size(60)
        .build_cartesian_2d(-0.5..n as f64 - 0.5, plot::linear(0.0..top))
        .map_err(err)?;
    let names: Vec<String> = s.bands.iter().map(|b| b.band_hz.clone()).collect();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(n)
        .x_label_formatter(&|v| {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 {
                names.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .x_desc("band centre, Hz")
        .y_desc("P(squeal in band)")
        .label_style(axis)
        .axis_desc_style(label)
        .draw()
        .map_err(err)?;
    let blue = plot::colour(0);
    chart
        .draw_series(s.bands.iter().enumerate().map(|(i, b)| {
            Rectangle::new(
                [(i as f64 - 0.35, 0.0), (i as f64 + 0.35, b.estimate.p)],
                blue.filled(),
            )
        }))
        .map_err(err)?;
    chart
        .draw_series(s.bands.iter().enumerate().map(|(i, b)| {
            PathElement::new(
                vec![(i as f64, b.estimate.lo), (i as f64, b.estimate.hi)],
                BLACK.stroke_width(2),
            )
        }))
        .map_err(err)?;
    // Each bar's share printed over its whisker: a band with a bar too thin to see still reads.
    let value_style = TextStyle::from((plot::FAMILY, 13).into_font()).pos(
        plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Bottom,
        ),
    );
    chart
        .draw_series(s.bands.iter().enumerate().map(|(i, b)| {
            Text::new(
                format::fixed(b.estimate.p, 3),
                (i as f64, b.estimate.hi + 0.01 * top),
                value_style.clone(),
            )
        }))
        .map_err(err)?;
    Ok(())
}

/// Right panel and its key: the distribution of each sample's largest growth rate.
fn draw_growth<DB: DrawingBackend>(
    right: &DrawingArea<DB, Shift>,
    key: &DrawingArea<DB, Shift>,
    s: &Summary,
) -> Result<(), String> {
    let (label, axis) = (LABEL, AXIS);
    // Right: distribution of the largest growth rate.
    let h = &s.histogram;
    let (lo, hi) = match (h.first(), h.last()) {
        (Some(a), Some(b)) => (a.0, b.1),
        _ => (0.0, 1.0),
    };
    let cmax = h.iter().map(|b| b.2).fold(1.0, f64::max);
    let total = s.samples.max(1) as f64;
    let mut chart = ChartBuilder::on(right)
        .margin(16)
        .caption("largest growth rate of each sample", label)
        .x_label_area_size(48)
        .y_label_area_size(60)
        .build_cartesian_2d(
            plot::linear(plot::padded(lo, hi)),
            plot::linear(0.0..1.1 * cmax / total),
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_desc("growth rate Re s, 1/s (> 0 grows)")
        .y_desc("share of samples")
        .label_style(axis)
        .axis_desc_style(label)
        .draw()
        .map_err(err)?;
    let red = plot::colour(1);
    // Bins above the criterion's growth threshold in red (the default's is 1e-3 1/s, about 0);
    // a damping-ratio criterion has no growth threshold: every bin in one colour.
    let threshold = match s.run.options.criterion {
        Criterion::MinGrowth(g) => Some(g),
        Criterion::Default => Some(UNSTABLE_GROWTH),
        Criterion::MaxDampingRatio(_) => None,
    };
    let side = |a: f64, b: f64| threshold.is_none_or(|t| 0.5 * (a + b) > t);
    let above = match threshold {
        Some(t) => format!("growth above {} 1/s", format::value(t)),
        None => "every sample".to_string(),
    };
    chart
        .draw_series(
            h.iter()
                .filter(|b| side(b.0, b.1))
                .map(|&(a, b, c)| Rectangle::new([(a, 0.0), (b, c / total)], red.filled())),
        )
        .map_err(err)?;
    let mut entries = vec![(above, red, plot::Key::Swatch)];
    // The grey bins, and their key entry, only when some sample lies below the threshold.
    let below: Vec<_> = h.iter().filter(|b| !side(b.0, b.1) && b.2 > 0.0).collect();
    if let (Some(t), false) = (threshold, below.is_empty()) {
        chart
            .draw_series(below.iter().map(|&&(a, b, c)| {
                Rectangle::new([(a, 0.0), (b, c / total)], plot::STABLE.filled())
            }))
            .map_err(err)?;
        entries.push((
            format!("growth up to {} 1/s", format::value(t)),
            plot::STABLE,
            plot::Key::Swatch,
        ));
    }
    if threshold.is_none() {
        for line in ["(squeal is judged on", "the damping ratio)"] {
            entries.push((line.into(), BLACK, plot::Key::Note));
        }
    }
    plot::legend(key, "largest growth", &entries)?;
    Ok(())
}
