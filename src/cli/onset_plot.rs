//! The plots of `squeal onset`: the stability boundary (`--vs`) and the paradox (`--paradox`).
//!
//! Each pair has its own colour and marker. Its onsets at neighbouring values of the second
//! coefficient are joined by a line only where its identity is established: the same tracked
//! pair (track and partner) within [`SAME_PAIR`] in frequency. Elsewhere the points stand alone,
//! and the legend says so: a pair label joins onsets whose tracks may differ.

use super::onset_table::branch_label;
use super::palette::{colour, draw_markers, marker};
use super::plot::{self, axis_label, err, legend, padded, Key};
use model_core::studies::{BoundaryBranch, Onset, Paradox, StabilityBoundary};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Largest relative change of the onset frequency between neighbouring values for which the
/// two onsets count as one pair.
pub const SAME_PAIR: f64 = 0.02;

/// Whether two onsets at neighbouring values are the same tracked pair.
pub fn same_pair(a: &Onset, b: &Onset) -> bool {
    a.track == b.track
        && a.partner == b.partner
        && (a.frequency_hz - b.frequency_hz).abs() <= SAME_PAIR * a.frequency_hz.abs()
}

/// Draws one branch: its marker at every onset, lines between neighbouring onsets of the same
/// pair. `xs[j]` is the abscissa of `branch.onsets[j]` (None: not drawn).
fn draw_branch<DB, CT>(
    chart: &mut ChartContext<'_, DB, CT>,
    k: usize,
    branch: &BoundaryBranch,
    xs: &[Option<f64>],
) -> Result<(), String>
where
    DB: DrawingBackend,
    CT: CoordTranslate<From = (f64, f64)>,
{
    let c = colour(k);
    let pts: Vec<(usize, (f64, f64))> = branch
        .onsets
        .iter()
        .zip(xs)
        .enumerate()
        .filter_map(|(j, (o, x))| Some((j, (((*x)?), o.as_ref()?.value))))
        .collect();
    for w in pts.windows(2) {
        let ((i, p), (j, q)) = (w[0], w[1]);
        let (Some(a), Some(b)) = (&branch.onsets[i], &branch.onsets[j]) else {
            continue;
        };
        if j == i + 1 && same_pair(a, b) {
            chart
                .draw_series(LineSeries::new([p, q], c.stroke_width(2)))
                .map_err(err)?;
        }
    }
    let points: Vec<(f64, f64)> = pts.iter().map(|&(_, p)| p).collect();
    draw_markers(chart, marker(k), c, &points)
}

/// The legend notes on joined and lone points, and on `~` values.
fn notes(entries: &mut Vec<(String, RGBColor, Key)>) {
    entries.push((String::new(), WHITE, Key::Note));
    for line in [
        "line: the same tracked pair at",
        "  neighbouring values;",
        "lone point: the pair's identity",
        "  is not established there",
    ] {
        entries.push((line.into(), BLACK, Key::Note));
    }
}

/// The boundary plot: onset value of each pair against the second coefficient, the legend in
/// its own column.
pub fn draw_boundary<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    b: &StabilityBoundary,
    title: &str,
    (x_unit, y_unit): (Option<&str>, Option<&str>),
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .titled(
            &format!(
                "Stability boundary: onset of {} against {}, {title}",
                b.coefficient, b.second
            ),
            (plot::FAMILY, 20),
        )
        .map_err(err)?;
    let (w, _) = root.dim_in_pixel();
    let (chart_area, key_area) = root.split_horizontally(w.saturating_sub(260));
    let xs = &b.second_values;
    let (xmin, xmax) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, c), &v| {
            (a.min(v), c.max(v))
        });
    let (lo, hi) = (
        b.scans[0].from.min(b.scans[0].to),
        b.scans[0].from.max(b.scans[0].to),
    );
    let mut chart = ChartBuilder::on(&chart_area)
        .margin(14)
        .x_label_area_size(46)
        .y_label_area_size(80)
        .build_cartesian_2d(plot::linear(padded(xmin, xmax)), plot::linear(lo..hi))
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(axis_label(&b.second, x_unit))
        .y_desc(format!("onset {}", axis_label(&b.coefficient, y_unit)))
        .label_style((plot::FAMILY, 14))
        .axis_desc_style((plot::FAMILY, 16))
        .light_line_style(RGBColor(238, 238, 238))
        .draw()
        .map_err(err)?;
    let mut entries = Vec::new();
    let at: Vec<Option<f64>> = xs.iter().map(|&x| Some(x)).collect();
    for (k, branch) in b.branches.iter().enumerate() {
        draw_branch(&mut chart, k, branch, &at)?;
        entries.push((branch_label(branch), colour(k), Key::LineMarker(marker(k))));
    }
    notes(&mut entries);
    legend(&key_area, "pair (frequency at its first onset)", &entries)?;
    if b.branches.is_empty() {
        chart_area
            .draw(&Text::new(
                "no onset in range",
                (300, 300),
                (plot::FAMILY, 18).into_font(),
            ))
            .map_err(err)?;
    }
    Ok(())
}

/// The paradox plot: one panel per path, the onset of each pair against the damping ratio on a
/// log axis, the onset at zero damping as a thin line of the pair's colour.
pub fn draw_paradox<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    study: &Paradox,
    title: &str,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let first = &study.paths[0].boundary;
    let root = root
        .titled(
            &format!(
                "Onset of {} as disc and pad damping vanish, {title}",
                first.coefficient
            ),
            (plot::FAMILY, 20),
        )
        .map_err(err)?;
    let (w, _) = root.dim_in_pixel();
    let (charts, key_area) = root.split_horizontally(w.saturating_sub(270));
    let panels = charts.split_evenly((1, 3));
    let (rmin, rmax) = study
        .ratios
        .iter()
        .filter(|&&r| r > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &r| {
            (a.min(r), b.max(r))
        });
    let (rmin, rmax) = if rmin.is_finite() && rmax > rmin {
        (rmin / 2.0, rmax * 2.0)
    } else {
        (1e-6, 1e-2)
    };
    let (lo, hi) = (
        first.scans[0].from.min(first.scans[0].to),
        first.scans[0].from.max(first.scans[0].to),
    );
    // The pairs unstable without damping (all pairs when zeta = 0 is not among the ratios):
    // the ones whose onset the damping moves.
    let zero = study.ratios.iter().position(|&r| r == 0.0);
    let shown = |b: &BoundaryBranch| zero.is_none_or(|j| b.onsets[j].is_some());
    // One colour and marker per pair across the panels, by its label (nodal diameters and
    // frequency at its first onset, the undamped one).
    let mut keys: Vec<String> = Vec::new();
    for p in &study.paths {
        for b in p.boundary.branches.iter().filter(|b| shown(b)) {
            let k = branch_label(b);
            if !keys.contains(&k) {
                keys.push(k);
            }
        }
    }
    for (p, area) in study.paths.iter().zip(panels.iter()) {
        let mut chart = ChartBuilder::on(area)
            .caption(format!("damping {}", p.path.name()), (plot::FAMILY, 18))
            .margin(12)
            .x_label_area_size(46)
            .y_label_area_size(70)
            .build_cartesian_2d(plot::log(rmin..rmax), plot::linear(lo..hi))
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("damping ratio zeta (dimensionless)")
            .y_desc(format!("onset {} (dimensionless)", first.coefficient))
            .label_style((plot::FAMILY, 13))
            .axis_desc_style((plot::FAMILY, 15))
            .light_line_style(RGBColor(238, 238, 238))
            .draw()
            .map_err(err)?;
        let b = &p.boundary;
        let at: Vec<Option<f64>> = b
            .second_values
            .iter()
            .map(|&r| (r > 0.0).then_some(r))
            .collect();
        for branch in b.branches.iter().filter(|b| shown(b)) {
            let label = branch_label(branch);
            let k = keys.iter().position(|l| *l == label).unwrap_or(0);
            if let Some(zero) = zero.and_then(|j| branch.onsets[j]) {
                chart
                    .draw_series(LineSeries::new(
                        [(rmin, zero.value), (rmax, zero.value)],
                        colour(k).mix(0.5).stroke_width(1),
                    ))
                    .map_err(err)?;
            }
            draw_branch(&mut chart, k, branch, &at)?;
        }
    }
    let mut entries: Vec<(String, RGBColor, Key)> = keys
        .iter()
        .enumerate()
        .map(|(k, l)| (l.clone(), colour(k), Key::LineMarker(marker(k))))
        .collect();
    entries.push((String::new(), WHITE, Key::Note));
    entries.push(("thin line: its onset at zeta = 0".into(), BLACK, Key::Note));
    notes(&mut entries);
    legend(&key_area, "pair unstable undamped", &entries)
}
