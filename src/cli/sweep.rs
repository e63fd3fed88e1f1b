//! `squeal sweep`: one runtime coefficient swept with mode tracking (root locus, paper Fig. 6).

use super::analyze::solve_brake;
use super::brake::BrakeArgs;
use super::json::{wave_name, Complex};
use super::plot::{self, colour, err, padded, STABLE};
use super::progress::{bar, Counted};
use super::table::{Align, Table};
use super::CliError;
use clap::Args;
use model_core::modes::classify::frequency_hz;
use model_core::studies::{sweep, CoalescenceKind, StudyError, Sweep, SweepOptions};
use model_core::Model;
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Options of `squeal sweep`.
#[derive(Args, Clone, Debug)]
pub struct SweepArgs {
    #[command(flatten)]
    /// Which brake, and overrides.
    pub brake: BrakeArgs,

    /// Runtime coefficient to sweep: a parameter name (mu, n0, k_l, t, k_p6 built in) or a field path.
    #[arg(long, default_value = "mu")]
    pub param: String,

    /// First value.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub from: f64,

    /// Last value.
    #[arg(long, default_value_t = 0.7, allow_negative_numbers = true)]
    pub to: f64,

    /// Number of values from FROM to TO, both included (ambiguous steps add refinement points).
    #[arg(long, default_value_t = 71, value_parser = clap::value_parser!(u32).range(2..=100_000))]
    pub steps: u32,

    /// Write every track at every value as CSV (one row per value and track) instead of tables.
    #[arg(long, conflicts_with = "json")]
    pub csv: bool,

    /// Write the sweep as one JSON document instead of tables.
    #[arg(long)]
    pub json: bool,

    /// Also draw the root locus into FILE (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,

    /// Frequency band of the plot, Hz, as LO:HI [default: up to 15 % above the highest unstable mode].
    #[arg(long, value_name = "LO:HI", value_parser = parse_band)]
    pub band: Option<(f64, f64)>,
}

/// Parses `LO:HI` (Hz) with `LO < HI`.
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
    if lo.is_finite() && hi.is_finite() && lo < hi {
        Ok((lo, hi))
    } else {
        Err(format!("`{s}`: LO must be below HI"))
    }
}

/// The values of the sweep grid.
pub fn grid(from: f64, to: f64, steps: u32) -> Vec<f64> {
    let n = steps.max(2) as usize;
    (0..n)
        .map(|i| from + (to - from) * i as f64 / (n - 1) as f64)
        .collect()
}

/// Runs `squeal sweep` and returns what goes to stdout.
pub fn run(args: &SweepArgs) -> Result<String, CliError> {
    if args.from == args.to || !args.from.is_finite() || !args.to.is_finite() {
        return Err(CliError::usage(
            "--from and --to must be finite and different",
        ));
    }
    let loaded = solve_brake(&args.brake)?;
    let values = grid(args.from, args.to, args.steps);
    let progress = bar(values.len() as u64, &format!("sweeping {}", args.param));
    let counted = Counted {
        inner: loaded.model.clone(),
        bar: progress.clone(),
    };
    let options = SweepOptions {
        vectors_everywhere: true,
        ..SweepOptions::default()
    };
    let result = sweep(&counted, &args.param, &values, &options);
    progress.finish_and_clear();
    let locus = result.map_err(|e| match e {
        StudyError::Coefficient(u) => CliError::usage(format!("--param: {u}")),
        other => CliError::failure(format!("sweep of {}: {other}", args.param)),
    })?;
    let title = format!("{} ({})", loaded.brake.spec.name, loaded.brake.source);
    if let Some(path) = &args.plot {
        let band = args.band.unwrap_or_else(|| default_band(&locus));
        plot::render(
            path,
            (1500, 560),
            |root| draw_locus(root, &locus, band, &title),
            |root| draw_locus(root, &locus, band, &title),
        )?;
    }
    if args.csv {
        Ok(csv(&locus))
    } else if args.json {
        let mut text = serde_json::to_string_pretty(&SweepJson::new(&locus, &title))
            .map_err(|e| CliError::failure(format!("writing JSON: {e}")))?;
        text.push('\n');
        Ok(text)
    } else {
        let mut out = text(&locus, &title, loaded.model.ndof());
        if let Some(path) = &args.plot {
            let _ = writeln!(out, "\nRoot locus written to {}", path.display());
        }
        Ok(out)
    }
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
        "{title}: {} swept from {first} to {last}, {grid_points} values (+{} refinement), {dofs} tracks\n\n",
        s.coefficient, s.refinements
    );
    let unstable = unstable_tracks(s);
    if unstable.is_empty() {
        let _ = writeln!(out, "No mode turns unstable in this range.");
    } else {
        let _ = writeln!(out, "Modes that turn unstable:");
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
            let wave = track.waves.get(p).copied().flatten();
            t.row(vec![
                (k + 1).to_string(),
                track
                    .onset()
                    .map(|v| format!("{v:.4}"))
                    .unwrap_or_else(|| format!("<= {first}")),
                format!("{:.1}", frequency_hz(track.s[onset_i])),
                format!("{:+.3}", track.s[p].re),
                format!("{:.4}", s.values[p]),
                format!("{:.1}", frequency_hz(track.s[p])),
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
                format!("{:.4}", c.value),
                match c.kind {
                    CoalescenceKind::Merge => "merge",
                    CoalescenceKind::Split => "split",
                }
                .into(),
                format!("{:.1}", c.frequency_hz),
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

/// One row per value and track.
fn csv(s: &Sweep) -> String {
    let mut out = format!(
        "{},on_grid,track,s_re,s_im,frequency_hz,growth_rate,unstable,nodal_diameters,direction\n",
        s.coefficient
    );
    for (i, &v) in s.values.iter().enumerate() {
        for (k, track) in s.tracks.iter().enumerate() {
            let z = track.s[i];
            let wave = track.waves.get(i).copied().flatten();
            let _ = writeln!(
                out,
                "{v},{},{},{},{},{},{},{},{},{}",
                s.on_grid[i],
                k + 1,
                z.re,
                z.im,
                frequency_hz(z),
                z.re,
                track.unstable_at(i),
                wave.map(|w| w.nodal_diameters.to_string())
                    .unwrap_or_default(),
                wave.map(|w| w.direction.to_string()).unwrap_or_default(),
            );
        }
    }
    out
}

/// The JSON document of `squeal sweep --json`.
#[derive(Serialize)]
pub struct SweepJson {
    /// The brake, as `name (source)`.
    pub model: String,
    /// Swept coefficient.
    pub coefficient: String,
    /// Every value solved, in sweep order.
    pub values: Vec<f64>,
    /// Whether each value is on the requested grid (false: refinement point).
    pub on_grid: Vec<bool>,
    /// Every track.
    pub tracks: Vec<TrackJson>,
    /// Merges and splits.
    pub coalescences: Vec<CoalescenceJson>,
    /// Start values of steps whose tracking stayed ambiguous.
    pub unresolved: Vec<f64>,
}

/// One tracked mode.
#[derive(Serialize)]
pub struct TrackJson {
    /// 1-based track number (frequency order at the first value).
    pub track: usize,
    /// `s` at each value, 1/s.
    pub s: Vec<Complex>,
    /// Frequency at each value, Hz.
    pub frequency_hz: Vec<f64>,
    /// Growth rate at each value, 1/s.
    pub growth_rate: Vec<f64>,
    /// Whether unstable at each value.
    pub unstable: Vec<bool>,
    /// Dominant nodal diameters at each value (null: the mode does not move the disc).
    pub nodal_diameters: Vec<Option<usize>>,
    /// Values where the mode turns unstable.
    pub onsets: Vec<f64>,
    /// Values where it turns stable again.
    pub restabilizations: Vec<f64>,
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

impl SweepJson {
    /// The JSON view of a sweep.
    pub fn new(s: &Sweep, model: &str) -> SweepJson {
        SweepJson {
            model: model.to_string(),
            coefficient: s.coefficient.clone(),
            values: s.values.clone(),
            on_grid: s.on_grid.clone(),
            tracks: s
                .tracks
                .iter()
                .enumerate()
                .map(|(k, t)| TrackJson {
                    track: k + 1,
                    s: t.s.iter().map(|z| Complex { re: z.re, im: z.im }).collect(),
                    frequency_hz: t.frequencies_hz(),
                    growth_rate: t.growth_rates(),
                    unstable: (0..t.s.len()).map(|i| t.unstable_at(i)).collect(),
                    nodal_diameters: t
                        .waves
                        .iter()
                        .map(|w| w.map(|w| w.nodal_diameters))
                        .collect(),
                    onsets: t.onsets.clone(),
                    restabilizations: t.restabilizations.clone(),
                })
                .collect(),
            coalescences: s
                .coalescences
                .iter()
                .map(|c| CoalescenceJson {
                    value: c.value,
                    kind: match c.kind {
                        CoalescenceKind::Merge => "merge",
                        CoalescenceKind::Split => "split",
                    },
                    frequency_hz: c.frequency_hz,
                    tracks: [c.tracks[0] + 1, c.tracks[1] + 1],
                })
                .collect(),
            unresolved: s.unresolved.clone(),
        }
    }
}

/// A tick label without needless decimals.
fn tick(v: f64) -> String {
    if v == 0.0 || v.abs() >= 10.0 {
        format!("{v:.0}")
    } else {
        format!("{}", (v * 1e6).round() / 1e6)
    }
}

/// Three panels: frequency and growth rate against the coefficient, and the `s` plane.
/// One panel of the root locus: a captioned chart with the shared axis styling.
fn panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: String,
    (x, y): (std::ops::Range<f64>, std::ops::Range<f64>),
    (x_desc, y_desc): (&str, &str),
) -> Result<
    ChartContext<
        'a,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    String,
> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (plot::FAMILY, 18))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(78)
        .build_cartesian_2d(x, y)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((plot::FAMILY, 14))
        .axis_desc_style((plot::FAMILY, 16))
        .light_line_style(RGBColor(238, 238, 238))
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .draw()
        .map_err(err)?;
    Ok(chart)
}

fn draw_locus<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    s: &Sweep,
    band: (f64, f64),
    title: &str,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .titled(
            &format!("Root locus: {} swept, {title}", s.coefficient),
            (plot::FAMILY, 24),
        )
        .map_err(err)?;
    let panels = root.split_evenly((1, 3));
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
    let axis = (plot::FAMILY, 14);
    let name = s.coefficient.as_str();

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
    for &t in &shown {
        if let Some(c) = colour_of(t) {
            let pts = s.values.iter().copied().zip(s.tracks[t].frequencies_hz());
            chart
                .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                .map_err(err)?
                .label(match s.tracks[t].waves.get(peak(s, t)).copied().flatten() {
                    Some(w) => format!("track {}: {} nodal diameters", t + 1, w.nodal_diameters),
                    None => format!("track {}", t + 1),
                })
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], c.stroke_width(3)));
        }
    }
    if unstable.iter().any(|&t| in_band(t)) {
        chart
            .configure_series_labels()
            .label_font(axis)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.3))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(err)?;
    }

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
        format!("s plane (dot: {name} = {})", s.values[0]),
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
