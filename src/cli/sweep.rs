//! `squeal sweep`: one runtime coefficient swept with mode tracking (root locus, paper Fig. 6).

use super::brake::{suspects, unit_of, BrakeArgs};
use super::error::CliError;
use super::format;
use super::grid::{slot_of, study_error, RangeArgs};
use super::json::{Complex, Lazy};
use super::output::{self, Mode, OutputArgs, Supports};
use super::plot::{self, colour, err, padded, STABLE};
use super::progress::{bar, control};
use super::table::{Align, Table};
use clap::Args;
use model_core::modes::frequency_hz;
use model_core::modes::wave_name;
use model_core::studies::{sweep, Sweep, SweepOptions, Track};
use model_core::Model;
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;

/// Options of `squeal sweep`.
#[derive(Args, Clone, Debug)]
#[command(mut_arg("steps", |a| a.help(
    "Number of values from FROM to TO, both included (ambiguous steps add refinement points)"
)))]
pub struct SweepArgs {
    #[command(flatten)]
    /// Which brake, and overrides.
    pub brake: BrakeArgs,

    #[command(flatten)]
    /// JSON, CSV, plot.
    pub output: OutputArgs,

    #[command(flatten)]
    /// The swept coefficient and its range.
    pub range: RangeArgs,

    /// Frequency band of the plot, Hz, as LO:HI [default: up to 15 % above the highest unstable mode].
    #[arg(long, value_name = "LO:HI", value_parser = parse_band)]
    pub band: Option<(f64, f64)>,
}

/// Parses `LO:HI` (Hz) with `0 <= LO < HI`.
fn parse_band(s: &str) -> Result<(f64, f64), String> {
    let (lo, hi) = s
        .split_once(':')
        .ok_or_else(|| format!("`{s}`: expected LO:HI in Hz, e.g. 10000:12500"))?;
    let num = |t: &str| {
        t.trim()
            .parse::<f64>()
            .map_err(|e| format!("`{t}` is not a number: {e}"))
    };
    let (lo, hi) = (num(lo)?, num(hi)?);
    if lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo < hi {
        Ok((lo, hi))
    } else {
        Err(format!("`{s}`: expected 0 <= LO < HI"))
    }
}

/// Runs `squeal sweep` and returns what goes to stdout.
pub fn run(args: &SweepArgs) -> Result<String, CliError> {
    let values = args.range.values("nothing to sweep")?;
    if args.band.is_some() && args.output.plot.is_none() {
        return Err(CliError::usage("--band only applies to --plot FILE"));
    }
    let out = args.output.check(
        "sweep",
        Supports {
            csv: true,
            plot: true,
        },
        &args.brake.inputs(),
    )?;
    let loaded = args.brake.model()?;
    // The sweep checks every value by the model's own rules once, before the first solve.
    let slot = slot_of(&loaded.model, &args.range.param, "--param")?;
    let progress = bar(
        values.len() as u64,
        &format!("sweeping {}", args.range.param),
    );
    // Tables report waves only at onsets and peaks: vectors only where tracking is ambiguous
    // and where a wave is reported. CSV and JSON rows carry the wave at every value, so they
    // take vectors everywhere. Memory stays bounded whatever --steps is on both roads (the
    // study keeps one chunk of vectors at a time).
    let options = SweepOptions {
        vectors_everywhere: out.mode != Mode::Text,
        control: control(&progress),
        ..SweepOptions::default()
    };
    let result = sweep(&loaded.model, slot, &values, &options);
    progress.finish_and_clear();
    let title = loaded.brake.title();
    let param = args.range.param.as_str();
    let locus =
        result.map_err(|e| study_error(e, &[("--param", param)], &format!("sweep of {param}")))?;
    finite_tracks(&locus, &loaded.model)?;
    if let Some((path, _)) = &out.plot {
        let band = args.band.unwrap_or_else(|| default_band(&locus));
        let unit = unit_of(&loaded.brake, &loaded.model, &args.range.param);
        plot::render(
            path,
            (1500, 600),
            |root| draw_locus(root, &locus, band, &title, unit.as_deref()),
            |root| draw_locus(root, &locus, band, &title, unit.as_deref()),
        )?;
    }
    match out.mode {
        Mode::Csv => csv(&locus),
        Mode::Json => output::json(&SweepJson::new(&locus, &title)),
        Mode::Text => {
            let mut text = text(&locus, &title, loaded.model.ndof());
            if let Some((path, _)) = &out.plot {
                let _ = writeln!(text, "\nRoot locus written to {}", path.display());
            }
            Ok(text)
        }
    }
}

/// Fails (exit 1) when a tracked eigenvalue is not finite: nothing untrusted is printed.
fn finite_tracks(s: &Sweep, model: &dyn Model) -> Result<(), CliError> {
    for (k, t) in s.tracks.iter().enumerate() {
        if let Some(i) =
            t.s.iter()
                .position(|z| !(z.re.is_finite() && z.im.is_finite()))
        {
            return Err(CliError::failure(format!(
                "sweep of {}: track {} is not finite at {} = {}: the result cannot be trusted.\n{}",
                s.coefficient,
                k + 1,
                s.coefficient,
                format::value(s.values[i]),
                suspects(model)
            )));
        }
    }
    Ok(())
}

/// Tracks that are unstable somewhere in the sweep.
fn unstable_tracks(s: &Sweep) -> Vec<usize> {
    (0..s.tracks.len())
        .filter(|&t| (0..s.values.len()).any(|i| s.tracks[t].unstable_at(i)))
        .collect()
}

/// Up to 15 % above the highest frequency any unstable track reaches (20 kHz when none is).
fn default_band(s: &Sweep) -> (f64, f64) {
    let top = unstable_tracks(s)
        .iter()
        .flat_map(|&t| s.tracks[t].frequencies_hz())
        .fold(0.0, f64::max);
    (0.0, if top > 0.0 { 1.15 * top } else { 20_000.0 })
}

/// Index of the largest growth rate of track `t`.
fn peak(s: &Sweep, t: usize) -> usize {
    let g = s.tracks[t].growth_rates();
    (0..g.len())
        .max_by(|&a, &b| g[a].total_cmp(&g[b]))
        .unwrap_or(0)
}

/// The summary tables.
fn text(s: &Sweep, title: &str, dofs: usize) -> String {
    let (first, last) = (s.values[0], s.values[s.values.len() - 1]);
    let grid_points = s.on_grid.iter().filter(|&&g| g).count();
    let mut out = format!(
        "{title}: {} swept from {} to {}, {grid_points} values (+{} refinement), {dofs} tracks\n\n",
        s.coefficient,
        format::value(first),
        format::value(last),
        s.refinements
    );
    let unstable = unstable_tracks(s);
    if unstable.is_empty() {
        let _ = writeln!(out, "No mode turns unstable in this range.");
    } else {
        let _ = writeln!(
            out,
            "Modes that turn unstable (frequency at the refined onset; at the largest growth: \
             its value,\nfrequency, nodal diameters and wave; `squeal onset` gives the wave at \
             the onset):"
        );
        let mut t = Table::new(&[
            ("track", "", Align::Right),
            ("onset", &*s.coefficient, Align::Right),
            ("frequency", "Hz", Align::Right),
            ("largest growth", "1/s", Align::Right),
            ("at", &*s.coefficient, Align::Right),
            ("frequency", "Hz", Align::Right),
            ("nodal", "diameters", Align::Right),
            ("wave", "", Align::Left),
        ]);
        for &k in &unstable {
            let track = &s.tracks[k];
            let onset_i = (0..s.values.len())
                .find(|&i| track.unstable_at(i))
                .unwrap_or(0);
            let p = peak(s, k);
            let wave = track.wave_at(p);
            t.row(vec![
                (k + 1).to_string(),
                track
                    .onset()
                    .map(|v| format::fixed(v, 4))
                    .unwrap_or_else(|| format!("<= {}", format::value(first))),
                format::hz(
                    track
                        .onset_crossings()
                        .next()
                        .map_or_else(|| frequency_hz(track.s[onset_i]), |c| c.frequency_hz),
                ),
                format::signed(track.s[p].re, 3),
                format::fixed(s.values[p], 4),
                format::hz(frequency_hz(track.s[p])),
                wave.map(|w| w.nodal_diameters.to_string())
                    .unwrap_or_else(|| "-".into()),
                wave.map(|w| wave_name(w.direction).to_string())
                    .unwrap_or_else(|| "-".into()),
            ]);
        }
        out.push_str(&t.render(2));
    }
    if !s.coalescences.is_empty() {
        let _ = writeln!(out, "\nCoalescences (two modes meet at one frequency):");
        let mut t = Table::new(&[
            (&*s.coefficient, "", Align::Right),
            ("kind", "", Align::Left),
            ("frequency", "Hz", Align::Right),
            ("tracks", "", Align::Left),
        ]);
        for c in &s.coalescences {
            t.row(vec![
                format::fixed(c.value, 4),
                c.kind.name().into(),
                format::hz(c.frequency_hz),
                format!("{} + {}", c.tracks[0] + 1, c.tracks[1] + 1),
            ]);
        }
        out.push_str(&t.render(2));
    }
    if !s.unresolved.is_empty() {
        let _ = writeln!(
            out,
            "\nTracking was ambiguous after refinement at {} step(s) (exceptional points).",
            s.unresolved.len()
        );
    }
    out
}

/// One CSV row of `squeal sweep --csv`: a track at a value (the `value` column is named after
/// the coefficient; empty wave cells where the mode does not move the disc).
#[derive(Debug, Default, Serialize)]
pub struct SweepRow {
    /// The coefficient's value.
    pub value: f64,
    /// Whether the value is on the requested grid (false: a refinement point).
    pub on_grid: bool,
    /// 1-based track number.
    pub track: usize,
    /// `Re s`, 1/s.
    pub s_re: f64,
    /// `Im s`, 1/s.
    pub s_im: f64,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Growth rate, 1/s.
    pub growth_rate: f64,
    /// Whether unstable.
    pub unstable: bool,
    /// Dominant nodal diameters.
    pub nodal_diameters: Option<usize>,
    /// Travelling direction `D`.
    pub direction: Option<f64>,
}

/// One row per value and track.
fn csv(s: &Sweep) -> Result<String, CliError> {
    let rows = s.values.iter().enumerate().flat_map(|(i, &v)| {
        s.tracks.iter().enumerate().map(move |(k, track)| {
            let z = track.s[i];
            let wave = track.wave_at(i);
            SweepRow {
                value: v,
                on_grid: s.on_grid[i],
                track: k + 1,
                s_re: z.re,
                s_im: z.im,
                frequency_hz: frequency_hz(z),
                growth_rate: z.re,
                unstable: track.unstable_at(i),
                nodal_diameters: wave.map(|w| w.nodal_diameters),
                direction: wave.map(|w| w.direction),
            }
        })
    });
    output::csv(rows, &[("value", &s.coefficient)])
}

/// The JSON document of `squeal sweep --json`: a view of the sweep that serialises its arrays
/// as they are written, so the document costs no memory beside the sweep itself.
#[derive(Serialize)]
pub struct SweepJson<'a> {
    /// The brake, as `name (source)`.
    pub model: &'a str,
    /// Swept coefficient.
    pub coefficient: &'a str,
    /// Every value solved, in sweep order.
    pub values: &'a [f64],
    /// Whether each value is on the requested grid (false: refinement point).
    pub on_grid: &'a [bool],
    /// Every track, each written as a [`TrackJson`].
    pub tracks: Tracks<'a>,
    /// Merges and splits.
    pub coalescences: Vec<CoalescenceJson>,
    /// Start values of steps whose tracking stayed ambiguous.
    pub unresolved: &'a [f64],
}

/// The tracks of a sweep, serialised one [`TrackJson`] at a time.
pub struct Tracks<'a>(&'a [Track]);

impl Serialize for Tracks<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq(
            self.0
                .iter()
                .enumerate()
                .map(|(k, t)| TrackJson { track: k + 1, t }),
        )
    }
}

/// One tracked mode, with these fields (each array has one entry per value):
/// - `track`: 1-based track number (frequency order at the first value);
/// - `s`: `s` at each value, 1/s, as `{re, im}`;
/// - `frequency_hz`: frequency at each value, Hz;
/// - `growth_rate`: growth rate at each value, 1/s;
/// - `unstable`: whether unstable at each value;
/// - `nodal_diameters`: dominant nodal diameters at each value (null: the mode does not move
///   the disc);
/// - `onsets`: values where the mode turns unstable;
/// - `restabilizations`: values where it turns stable again.
pub struct TrackJson<'a> {
    /// 1-based track number.
    track: usize,
    /// The track.
    t: &'a Track,
}

impl Serialize for TrackJson<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let t = self.t;
        let mut out = serializer.serialize_struct("TrackJson", 8)?;
        out.serialize_field("track", &self.track)?;
        out.serialize_field(
            "s",
            &Lazy(|| t.s.iter().map(|z| Complex { re: z.re, im: z.im })),
        )?;
        out.serialize_field(
            "frequency_hz",
            &Lazy(|| t.s.iter().map(|&z| frequency_hz(z))),
        )?;
        out.serialize_field("growth_rate", &Lazy(|| t.s.iter().map(|z| z.re)))?;
        out.serialize_field(
            "unstable",
            &Lazy(|| (0..t.s.len()).map(|i| t.unstable_at(i))),
        )?;
        out.serialize_field(
            "nodal_diameters",
            &Lazy(|| (0..t.s.len()).map(|i| t.wave_at(i).map(|w| w.nodal_diameters))),
        )?;
        out.serialize_field("onsets", &t.onsets)?;
        out.serialize_field("restabilizations", &t.restabilizations)?;
        out.end()
    }
}

/// A coalescence.
#[derive(Serialize)]
pub struct CoalescenceJson {
    /// Interpolated coefficient value.
    pub value: f64,
    /// `merge` or `split`.
    pub kind: &'static str,
    /// Frequency where the modes meet, Hz.
    pub frequency_hz: f64,
    /// Both tracks (1-based), the growing one first.
    pub tracks: [usize; 2],
}

impl<'a> SweepJson<'a> {
    /// The JSON view of a sweep.
    pub fn new(s: &'a Sweep, model: &'a str) -> SweepJson<'a> {
        SweepJson {
            model,
            coefficient: &s.coefficient,
            values: &s.values,
            on_grid: &s.on_grid,
            tracks: Tracks(&s.tracks),
            coalescences: s
                .coalescences
                .iter()
                .map(|c| CoalescenceJson {
                    value: c.value,
                    kind: c.kind.name(),
                    frequency_hz: c.frequency_hz,
                    tracks: [c.tracks[0] + 1, c.tracks[1] + 1],
                })
                .collect(),
            unresolved: &s.unresolved,
        }
    }
}

/// Three panels: frequency and growth rate against the coefficient, and the `s` plane.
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

/// The root locus: three panels and, beside them, the legend of the unstable tracks.
fn draw_locus<DB: DrawingBackend>(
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
