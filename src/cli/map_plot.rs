//! The heat map of a stability map (largest growth rate over two coefficients), shared by
//! `squeal map --plot` and `squeal report`.

use super::plot::{self, err};
use model_core::studies::StabilityMap;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Index of cell (x `i`, y `j`).
pub fn at(m: &StabilityMap, i: usize, j: usize) -> usize {
    i * m.b_values.len() + j
}

/// Light grey for cells where nothing squeals.
const QUIET: RGBColor = RGBColor(232, 232, 232);

/// Pale yellow (just unstable) to dark red (the largest growth), `t` in 0 ..= 1.
fn heat(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let lerp = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    RGBColor(lerp(255.0, 165.0), lerp(230.0, 0.0), lerp(140.0, 38.0))
}

/// Cell edges around sorted centre values (a single value gets a unit-relative width).
fn edges(v: &[f64]) -> Vec<f64> {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    if s.len() == 1 {
        let w = if s[0] == 0.0 { 0.5 } else { 0.1 * s[0].abs() };
        return vec![s[0] - w, s[0] + w];
    }
    let mut e = vec![s[0] - 0.5 * (s[1] - s[0])];
    e.extend(s.windows(2).map(|w| 0.5 * (w[0] + w[1])));
    e.push(s[s.len() - 1] + 0.5 * (s[s.len() - 1] - s[s.len() - 2]));
    e
}

/// The cell `[lo, hi]` of value `x` among `v`.
fn span(v: &[f64], x: f64) -> (f64, f64) {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let e = edges(v);
    let k = s.iter().position(|&y| y == x).unwrap_or(0);
    (e[k], e[k + 1])
}

/// The heat map, a colour bar and a key saying what grey means.
pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    m: &StabilityMap,
    title: &str,
    (x_label, y_label): (&str, &str),
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .titled(&format!("Largest growth rate, {title}"), (plot::FAMILY, 22))
        .map_err(err)?;
    let (w, _) = root.dim_in_pixel();
    let (main, side) = root.split_horizontally(w.saturating_sub(190));
    let (_, h) = side.dim_in_pixel();
    let (side, key) = side.split_vertically(h.saturating_sub(80));
    let gmax = m.max_growth.iter().copied().fold(0.0f64, f64::max);
    let (xe, ye) = (edges(&m.a_values), edges(&m.b_values));
    let label = (plot::FAMILY, 16);
    let axis = (plot::FAMILY, 14);
    let mut chart = ChartBuilder::on(&main)
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(84)
        .build_cartesian_2d(
            plot::linear(xe[0]..xe[xe.len() - 1]),
            plot::linear(ye[0]..ye[ye.len() - 1]),
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(axis)
        .axis_desc_style(label)
        .draw()
        .map_err(err)?;
    for (i, &x) in m.a_values.iter().enumerate() {
        for (j, &y) in m.b_values.iter().enumerate() {
            let k = at(m, i, j);
            let colour = if m.unstable[k] > 0 && gmax > 0.0 {
                heat(m.max_growth[k] / gmax)
            } else {
                QUIET
            };
            let (x0, x1) = span(&m.a_values, x);
            let (y0, y1) = span(&m.b_values, y);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x0, y0), (x1, y1)],
                    colour.filled(),
                )))
                .map_err(err)?;
        }
    }
    // Colour bar: growth rate from 0 to the largest.
    let top = if gmax > 0.0 { gmax } else { 1.0 };
    let mut bar = ChartBuilder::on(&side)
        .margin(14)
        .margin_top(30)
        .x_label_area_size(44)
        .y_label_area_size(60)
        .caption("growth / (1/s)", (plot::FAMILY, 16))
        .build_cartesian_2d(0.0..1.0, plot::linear(0.0..top))
        .map_err(err)?;
    bar.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style(axis)
        .draw()
        .map_err(err)?;
    let steps = 50;
    for s in 0..steps {
        let (a, b) = (s as f64 / steps as f64, (s + 1) as f64 / steps as f64);
        bar.draw_series(std::iter::once(Rectangle::new(
            [(0.0, a * top), (1.0, b * top)],
            if gmax > 0.0 { heat(a) } else { QUIET }.filled(),
        )))
        .map_err(err)?;
    }
    plot::legend(
        &key,
        "",
        &[
            ("no unstable mode".into(), QUIET, plot::Key::Swatch),
            ("(nothing squeals)".into(), WHITE, plot::Key::Swatch),
        ],
    )
}
