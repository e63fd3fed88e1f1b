//! Series colours and point markers of the plots: twelve distinct colours, and five marker
//! shapes cycled with another period, so no two of the first 60 series look alike and no two of
//! the first 12 share a colour.

use plotters::coord::Shift;
use plotters::prelude::*;

/// Twelve colours distinct on white and from the grey of stable modes ([`super::plot::STABLE`]).
const COLOURS: [RGBColor; 12] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
    RGBColor(0, 0, 0),
    RGBColor(0, 0, 140),
    RGBColor(150, 0, 60),
];

/// The colour of the `k`-th series.
pub fn colour(k: usize) -> RGBColor {
    COLOURS[k % COLOURS.len()]
}

/// A marker shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Marker {
    /// Filled circle.
    Circle,
    /// Filled square.
    Square,
    /// Filled triangle, point up.
    Triangle,
    /// Filled diamond.
    Diamond,
    /// Diagonal cross.
    Cross,
}

/// The marker of the `k`-th series (period 5: series 0 and 12 differ in shape).
pub fn marker(k: usize) -> Marker {
    [
        Marker::Circle,
        Marker::Square,
        Marker::Triangle,
        Marker::Diamond,
        Marker::Cross,
    ][k % 5]
}

/// The outline of `m` of half-size `r` around the origin, in pixels (the cross is two strokes).
fn outline(m: Marker, r: i32) -> Vec<(i32, i32)> {
    match m {
        Marker::Circle => (0..16)
            .map(|i| {
                let a = f64::from(i) * std::f64::consts::TAU / 16.0;
                let r = f64::from(r);
                ((r * a.cos()).round() as i32, (r * a.sin()).round() as i32)
            })
            .collect(),
        Marker::Square => vec![(-r, -r), (r, -r), (r, r), (-r, r)],
        Marker::Triangle => vec![(0, -r - 1), (r + 1, r), (-r - 1, r)],
        Marker::Diamond => vec![(0, -r - 1), (r + 1, 0), (0, r + 1), (-r - 1, 0)],
        Marker::Cross => vec![(-r, -r), (r, r), (0, 0), (r, -r), (-r, r)],
    }
}

/// Draws marker `m` in `c` at each of `points` (in the chart's coordinates).
pub fn draw_markers<DB, CT>(
    chart: &mut ChartContext<'_, DB, CT>,
    m: Marker,
    c: RGBColor,
    points: &[(f64, f64)],
) -> Result<(), String>
where
    DB: DrawingBackend,
    CT: CoordTranslate<From = (f64, f64)>,
{
    let shape = outline(m, 4);
    let result = if m == Marker::Cross {
        chart.draw_series(
            points
                .iter()
                .map(|&p| EmptyElement::at(p) + PathElement::new(shape.clone(), c.stroke_width(2))),
        )
    } else {
        chart.draw_series(
            points
                .iter()
                .map(|&p| EmptyElement::at(p) + Polygon::new(shape.clone(), c.filled())),
        )
    };
    result.map(|_| ()).map_err(|e| e.to_string())
}

/// Draws marker `m` in `c` at pixel `at` of a plain drawing area (a legend).
pub fn draw_marker_at<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    m: Marker,
    c: RGBColor,
    at: (i32, i32),
) -> Result<(), String> {
    let pts: Vec<(i32, i32)> = outline(m, 4)
        .into_iter()
        .map(|(x, y)| (at.0 + x, at.1 + y))
        .collect();
    let result = if m == Marker::Cross {
        area.draw(&PathElement::new(pts, c.stroke_width(2)))
    } else {
        area.draw(&Polygon::new(pts, c.filled()))
    };
    result.map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twelve_series_have_twelve_colours_and_sixty_are_unique() {
        let colours: std::collections::HashSet<_> =
            (0..COLOURS.len()).map(|k| colour(k).rgb()).collect();
        assert_eq!(colours.len(), COLOURS.len());
        let looks: std::collections::HashSet<_> = (0..60)
            .map(|k| (colour(k).rgb(), format!("{:?}", marker(k))))
            .collect();
        assert_eq!(looks.len(), 60);
    }
}
