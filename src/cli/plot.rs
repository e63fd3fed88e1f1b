//! Plot output shared by the study commands: the embedded font, SVG or PNG by file extension.
//!
//! plotters runs without its default features (they need the system's fontconfig and freetype);
//! text is measured and, in PNGs, drawn with DejaVu Sans, embedded from `assets/fonts/` (Bitstream
//! Vera license, see `assets/fonts/DejaVuSans-LICENSE.txt`). SVGs name the family `sans-serif`.

use super::error::CliError;
use super::palette::{self, Marker};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

/// DejaVu Sans, the font of every plot.
static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Font family name plots use.
pub const FAMILY: &str = "sans-serif";

/// Registers the embedded font with plotters (once).
fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is a fixed, valid TTF; failure here is a build defect.
        if plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_err() {
            panic!("the embedded font assets/fonts/DejaVuSans.ttf is not a valid TTF");
        }
    });
}

/// Image format of a plot file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics.
    Svg,
    /// Portable network graphics.
    Png,
}

/// The format a plot path asks for, from its extension.
pub fn format_of(path: &Path) -> Result<Format, CliError> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("svg") => Ok(Format::Svg),
        Some("png") => Ok(Format::Png),
        _ => Err(CliError::usage(format!(
            "--plot {}: the file name must end in .svg or .png",
            model_core::__private::brake::shown(path)
        ))),
    }
}

/// A drawing error as text.
pub fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// Draws `draw` into `path` at `size` pixels, SVG or PNG by the extension.
pub fn render(
    path: &Path,
    size: (u32, u32),
    draw: impl Fn(&DrawingArea<SVGBackend, Shift>) -> Result<(), String>,
    draw_png: impl Fn(&DrawingArea<BitMapBackend, Shift>) -> Result<(), String>,
) -> Result<(), CliError> {
    register_font();
    let format = format_of(path)?;
    let shown = model_core::__private::brake::shown(path);
    let fail = |e: String| CliError::failure(format!("writing plot {shown}: {e}"));
    // Through a file beside it, renamed into place, never over an input (output::write_file).
    super::output::write_file(path, |tmp| match format {
        Format::Svg => {
            let root = SVGBackend::new(tmp, size).into_drawing_area();
            draw(&root).map_err(fail)?;
            root.present().map_err(|e| fail(err(e)))
        }
        Format::Png => {
            let root = BitMapBackend::new(tmp, size).into_drawing_area();
            draw_png(&root).map_err(fail)?;
            root.present().map_err(|e| fail(err(e)))
        }
    })
}

pub use super::ticks::{linear, linear_with, log, Linear};

/// A range padded by 5 % on each side (a flat range gets a unit width).
pub fn padded(lo: f64, hi: f64) -> std::ops::Range<f64> {
    if !(lo.is_finite() && hi.is_finite()) {
        return 0.0..1.0;
    }
    let span = hi - lo;
    if span <= 0.0 {
        let w = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        return lo - w..hi + w;
    }
    lo - 0.05 * span..hi + 0.05 * span
}

/// Light grey for modes that stay stable.
pub const STABLE: RGBColor = RGBColor(185, 185, 185);

/// A distinct, readable colour for the `k`-th highlighted series ([`palette`]).
pub fn colour(k: usize) -> RGBColor {
    palette::colour(k)
}

/// How a legend entry is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Key {
    /// A line in the series colour.
    Line,
    /// A line with the series marker on it.
    LineMarker(Marker),
    /// A filled square (a heat-map colour).
    Swatch,
    /// No mark: a note line.
    Note,
}

/// A legend in its own area beside the charts (never over the data): a title, then one entry a
/// line, each with its mark.
pub fn legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    entries: &[(String, RGBColor, Key)],
) -> Result<(), String> {
    let font = (FAMILY, 14).into_font();
    let (x, mut y) = (8, 40);
    if !title.is_empty() {
        area.draw(&Text::new(title.to_string(), (x, y - 22), font.clone()))
            .map_err(err)?;
    }
    for (label, colour, key) in entries {
        let line = |area: &DrawingArea<DB, Shift>| {
            area.draw(&PathElement::new(
                [(x, y + 8), (x + 22, y + 8)],
                colour.stroke_width(3),
            ))
            .map_err(err)
        };
        match key {
            Key::Line => line(area)?,
            Key::LineMarker(m) => {
                line(area)?;
                palette::draw_marker_at(area, *m, *colour, (x + 11, y + 8))?;
            }
            Key::Swatch => area
                .draw(&Rectangle::new(
                    [(x + 4, y + 1), (x + 18, y + 15)],
                    colour.filled(),
                ))
                .map_err(err)?,
            Key::Note => {}
        }
        let at = if *key == Key::Note { x } else { x + 30 };
        area.draw(&Text::new(label.clone(), (at, y), font.clone()))
            .map_err(err)?;
        y += 20;
    }
    Ok(())
}

/// An axis label with its unit: `k_p6 / (N/m)`, `mu (dimensionless)`, or the bare name when the
/// unit is unknown.
pub fn axis_label(name: &str, unit: Option<&str>) -> String {
    match unit {
        None => name.to_string(),
        Some("-") | Some("") => format!("{name} (dimensionless)"),
        Some(u) if u.contains([' ', '/']) => format!("{name} / ({u})"),
        Some(u) => format!("{name} / {u}"),
    }
}
