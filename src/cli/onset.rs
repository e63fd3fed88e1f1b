//! `squeal onset`: the exact onsets of instability along one coefficient (each track's onset
//! value, frequency, nodal diameters and wave) and, with `--vs`, the stability boundary of each
//! pair against a second coefficient.
//!
//! The onsets come from `model_core::studies::onsets`: a tracked sweep whose every onset is
//! refined inside its step to 1e-9 relative in the coefficient (a merge at the zero of
//! `Re (s_a - s_b)^2`, a damped mode where its `Re s` crosses 0). `--steps` only has to separate
//! the onsets; it does not limit their precision.

use super::brake::{non_negative, unit_of, BrakeArgs};
use super::error::CliError;
use super::format;
use super::grid::{parse_axis, slot_of, study_error, Axis, RangeArgs};
use super::output::{self, Mode, OutputArgs, Supports};
use super::plot::{self, axis_label, colour, err, legend, padded, Key};
use super::progress::{bar, control};
use super::table::{Align, Table};
use clap::Args;
use model_core::modes::wave_name;
use model_core::studies::{
    onsets, paradox, stability_boundary, BoundaryBranch, Onset, OnsetOptions, Onsets, Paradox,
    ParadoxOptions, StabilityBoundary, SweepOptions,
};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;

/// Options of `squeal onset`.
#[derive(Args, Clone, Debug)]
#[command(mut_arg("steps", |a| a.help(
    "Number of values from FROM to TO, both included: they separate the onsets (each is then refined to 1e-9)"
)))]
pub struct OnsetArgs {
    #[command(flatten)]
    /// Which brake, and overrides.
    pub brake: BrakeArgs,

    #[command(flatten)]
    /// JSON, plot.
    pub output: OutputArgs,

    #[command(flatten)]
    /// The coefficient along which onsets are searched, and its range.
    pub range: RangeArgs,

    /// Repeat for N values of a second coefficient, NAME:FROM:TO:N: the stability boundary.
    #[arg(long, value_name = "NAME:FROM:TO:N", value_parser = parse_axis, allow_hyphen_values = true)]
    pub vs: Option<Axis>,

    /// The destabilisation paradox: repeat for disc and pad damping ratios scaled from 0
    /// (evenly, disc only, pads only), the ratios given by --ratios.
    #[arg(long, conflicts_with = "vs")]
    pub paradox: bool,

    /// Damping ratios of --paradox, comma-separated (start with 0 for the undamped onsets).
    #[arg(long, value_delimiter = ',', requires = "paradox",
          default_value = "0,1e-6,1e-5,1e-4,1e-3,3e-3,1e-2", value_parser = non_negative)]
    pub ratios: Vec<f64>,
}

/// Runs `squeal onset` and returns what goes to stdout.
pub fn run(args: &OnsetArgs) -> Result<String, CliError> {
    let values = args.range.values("no range to search")?;
    if args.output.plot.is_some() && args.vs.is_none() && !args.paradox {
        return Err(CliError::usage(
            "--plot draws the stability boundary: it needs --vs NAME:FROM:TO:N or --paradox",
        ));
    }
    let out = args.output.check(
        "onset",
        Supports {
            csv: false,
            plot: args.vs.is_some() || args.paradox,
        },
        &args.brake.inputs(),
    )?;
    if args.paradox {
        return run_paradox(args, &out);
    }
    if let Some(vs) = &args.vs {
        if vs.name == args.range.param {
            return Err(CliError::usage(format!(
                "--vs varies `{}`, the coefficient searched with --param",
                vs.name
            )));
        }
    }
    let loaded = args.brake.model()?;
    // The study checks every value of both coefficients by the model's own rules once, before
    // any solve.
    let slot = slot_of(&loaded.model, &args.range.param, "--param")?;
    let second = match &args.vs {
        Some(vs) => Some((slot_of(&loaded.model, &vs.name, "--vs")?, vs)),
        None => None,
    };
    let mut flags = vec![("--param", args.range.param.as_str())];
    flags.extend(args.vs.as_ref().map(|vs| ("--vs", vs.name.as_str())));
    let searches = args.vs.as_ref().map_or(1, |vs| vs.values.len());
    let progress = bar(
        (values.len() * searches) as u64,
        &format!("onsets of {}", args.range.param),
    );
    let options = OnsetOptions {
        steps: args.range.steps as usize,
        sweep: SweepOptions {
            control: control(&progress),
            ..SweepOptions::default()
        },
    };
    let title = loaded.brake.title();
    let what = format!("onsets of {}", args.range.param);
    match second {
        None => {
            let result = onsets(
                &loaded.model,
                slot,
                args.range.from,
                args.range.to,
                &options,
            );
            progress.finish_and_clear();
            let found = result.map_err(|e| study_error(e, &flags, &what))?;
            match out.mode {
                Mode::Json => output::json(&OnsetsJson::new(&found, &title, args.range.steps)),
                _ => Ok(text(&found, &title, args.range.steps)),
            }
        }
        Some((second, vs)) => {
            let result = stability_boundary(
                &loaded.model,
                slot,
                args.range.from,
                args.range.to,
                second,
                &vs.values,
                &options,
            );
            progress.finish_and_clear();
            let b = result.map_err(|e| study_error(e, &flags, &what))?;
            if let Some((path, _)) = &out.plot {
                let units = (
                    unit_of(&loaded.brake, &loaded.model, &b.second),
                    unit_of(&loaded.brake, &loaded.model, &b.coefficient),
                );
                plot::render(
                    path,
                    (1100, 640),
                    |root| draw(root, &b, &title, (units.0.as_deref(), units.1.as_deref())),
                    |root| draw(root, &b, &title, (units.0.as_deref(), units.1.as_deref())),
                )?;
            }
            match out.mode {
                Mode::Json => output::json(&BoundaryJson::new(&b, &title, args.range.steps)),
                _ => {
                    let mut text = boundary_text(&b, &title);
                    if let Some((path, _)) = &out.plot {
                        let _ =
                            writeln!(text, "\nStability boundary written to {}", path.display());
                    }
                    Ok(text)
                }
            }
        }
    }
}

/// `squeal onset --paradox`: the onsets along each damping path.
fn run_paradox(args: &OnsetArgs, out: &output::Output) -> Result<String, CliError> {
    let brake = args.brake.load()?;
    let spec = brake.beam("onset --paradox")?.clone();
    let values = args.range.values("no range to search")?;
    let probe = model_core::RuntimeModel::new(&spec)
        .map_err(|p| CliError::from(p).within(&brake.source))?;
    // The name is resolved on the undamped brake; the study checks every value on each path.
    slot_of(&probe, &args.range.param, "--param")?;
    let progress = bar(
        (3 * values.len() * args.ratios.len()) as u64,
        "onsets along three damping paths",
    );
    let options = ParadoxOptions {
        coefficient: args.range.param.clone(),
        from: args.range.from,
        to: args.range.to,
        ratios: args.ratios.clone(),
        onset: OnsetOptions {
            steps: args.range.steps as usize,
            sweep: SweepOptions {
                control: control(&progress),
                ..SweepOptions::default()
            },
        },
    };
    let result = paradox(&spec, &options);
    progress.finish_and_clear();
    let flags = [("--param", args.range.param.as_str())];
    let study = result.map_err(|e| study_error(e, &flags, "paradox study"))?;
    let title = brake.title();
    if let Some((path, _)) = &out.plot {
        plot::render(
            path,
            (1500, 620),
            |root| draw_paradox(root, &study, &title),
            |root| draw_paradox(root, &study, &title),
        )?;
    }
    match out.mode {
        Mode::Json => output::json(&ParadoxJson::new(&study, &title, args.range.steps)),
        _ => {
            let mut text = paradox_text(&study, &title);
            if let Some((path, _)) = &out.plot {
                let _ = writeln!(text, "\nParadox plot written to {}", path.display());
            }
            Ok(text)
        }
    }
}

/// The paradox tables: per path, the onset of each pair against the damping ratio.
fn paradox_text(study: &Paradox, title: &str) -> String {
    let first = &study.paths[0].boundary;
    let mut out = format!(
        "{title}: onset of {} for each pair as the damping ratio zeta of the disc and pads \
         is scaled from 0\n",
        first.coefficient
    );
    for p in &study.paths {
        let _ = writeln!(out, "\nDamping {}:", p.path.name());
        out.push_str(&boundary_table(&p.boundary, "zeta"));
    }
    let _ = writeln!(
        out,
        "\n- : no onset of that pair between {} and {}. Where the onset at the smallest zeta \
         differs from zeta = 0, vanishing damping spread that way changes the onset \
         (the destabilisation paradox when it is lower).",
        format::value(first.scans[0].from),
        format::value(first.scans[0].to)
    );
    out
}

/// `8` or `-` (no disc wave).
fn diameters(o: &Onset) -> String {
    o.nodal_diameters()
        .map_or_else(|| "-".into(), |k| k.to_string())
}

/// `forward`, `backward`, `standing` or `-`.
fn wave(o: &Onset) -> &'static str {
    o.wave.map_or("-", |w| wave_name(w.direction))
}

/// `merge with 26` or `Re s crossing 0` (1-based track numbers).
fn kind(o: &Onset) -> String {
    match o.partner {
        Some(p) => format!("merge with {}", p + 1),
        None => "Re s crossing 0".into(),
    }
}

/// The table of one onset search.
fn text(found: &Onsets, title: &str, steps: u32) -> String {
    let name = found.coefficient.as_str();
    let mut out = format!(
        "{title}: onsets of instability as {name} goes from {} to {} \
         ({steps} values, each onset refined to 1e-9 relative)\n\n",
        format::value(found.from),
        format::value(found.to),
    );
    if found.onsets.is_empty() {
        let _ = writeln!(out, "No mode turns unstable in this range.");
    } else {
        let mut t = Table::new(&[
            ("track", "", Align::Right),
            ("onset", name, Align::Right),
            ("frequency", "Hz", Align::Right),
            ("nodal", "diameters", Align::Right),
            ("wave", "", Align::Left),
            ("how", "", Align::Left),
        ]);
        for o in &found.onsets {
            t.row(vec![
                (o.track + 1).to_string(),
                format::value(o.value),
                format::hz(o.frequency_hz),
                diameters(o),
                wave(o).into(),
                kind(o),
            ]);
        }
        out.push_str(&t.render(2));
    }
    if !found.unstable_at_start.is_empty() {
        let _ = writeln!(
            out,
            "\nAlready unstable at {name} = {} (no onset in range):",
            format::value(found.from)
        );
        let mut t = Table::new(&[
            ("track", "", Align::Right),
            ("frequency", "Hz", Align::Right),
            ("nodal", "diameters", Align::Right),
            ("wave", "", Align::Left),
        ]);
        for o in &found.unstable_at_start {
            t.row(vec![
                (o.track + 1).to_string(),
                format::hz(o.frequency_hz),
                diameters(o),
                wave(o).into(),
            ]);
        }
        out.push_str(&t.render(2));
    }
    out
}

/// A branch's label: `8 nd, 11.3 kHz` (frequency at its first onset).
fn branch_label(b: &BoundaryBranch) -> String {
    let f = b
        .onsets
        .iter()
        .flatten()
        .next()
        .map_or(0.0, |o| o.frequency_hz);
    match b.nodal_diameters {
        Some(k) => format!("{k} nd, {} Hz", format::hz(f)),
        None => format!("{} Hz", format::hz(f)),
    }
}

/// The stability boundary: one row per value of the second coefficient, one column per pair.
fn boundary_text(b: &StabilityBoundary, title: &str) -> String {
    let mut out = format!(
        "{title}: onset of {} for each pair against {}\n\n",
        b.coefficient, b.second
    );
    if b.branches.is_empty() {
        let _ = writeln!(
            out,
            "No mode turns unstable in this range at any value of {}.",
            b.second
        );
        return out;
    }
    out.push_str(&boundary_table(b, &b.second));
    let _ = writeln!(
        out,
        "\n- : no onset of that pair between {} and {}.",
        format::value(b.scans[0].from),
        format::value(b.scans[0].to)
    );
    out
}

/// The table of a boundary, its first column headed `second`.
fn boundary_table(b: &StabilityBoundary, second: &str) -> String {
    if b.branches.is_empty() {
        return "  No mode turns unstable in this range.\n".into();
    }
    let labels: Vec<String> = b.branches.iter().map(branch_label).collect();
    let mut columns: Vec<(&str, &str, Align)> = vec![(second, "", Align::Right)];
    for l in &labels {
        columns.push((l, &b.coefficient, Align::Right));
    }
    let mut t = Table::new(&columns);
    for (j, &v) in b.second_values.iter().enumerate() {
        let mut row = vec![format::value(v)];
        for branch in &b.branches {
            row.push(branch.onsets[j].map_or_else(|| "-".into(), |o| format::value(o.value)));
        }
        t.row(row);
    }
    t.render(2)
}

/// One onset in JSON (`nodal_diameters`, `wave` and `partner` absent when they do not apply).
#[derive(Serialize)]
pub struct OnsetJson {
    /// 1-based track number (frequency order at the first value).
    pub track: usize,
    /// Coefficient value of the onset.
    pub value: f64,
    /// Frequency there, Hz.
    pub frequency_hz: f64,
    /// Growth rate there, 1/s (0 up to round-off at a refined onset).
    pub growth_rate: f64,
    /// Dominant nodal diameters of the disc wave.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nodal_diameters: Option<usize>,
    /// Travelling direction `D` of the disc wave.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direction: Option<f64>,
    /// `forward`, `backward` or `standing`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wave: Option<&'static str>,
    /// 1-based partner track when the onset is a merge (coalescence).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub merges_with: Option<usize>,
}

impl OnsetJson {
    fn new(o: &Onset) -> OnsetJson {
        OnsetJson {
            track: o.track + 1,
            value: o.value,
            frequency_hz: o.frequency_hz,
            growth_rate: o.s.re,
            nodal_diameters: o.nodal_diameters(),
            direction: o.wave.map(|w| w.direction),
            wave: o.wave.map(|w| wave_name(w.direction)),
            merges_with: o.partner.map(|p| p + 1),
        }
    }
}

/// The JSON document of `squeal onset --json`.
#[derive(Serialize)]
pub struct OnsetsJson {
    /// The brake, as `name (source)`.
    pub model: String,
    /// Coefficient searched.
    pub coefficient: String,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Grid values that separate the onsets.
    pub steps: u32,
    /// Relative tolerance of every onset value.
    pub tolerance: f64,
    /// Onsets by increasing distance from `from`.
    pub onsets: Vec<OnsetJson>,
    /// Modes already unstable at `from` (their `value` is `from`).
    pub unstable_at_start: Vec<OnsetJson>,
}

impl OnsetsJson {
    fn new(found: &Onsets, model: &str, steps: u32) -> OnsetsJson {
        OnsetsJson {
            model: model.to_string(),
            coefficient: found.coefficient.clone(),
            from: found.from,
            to: found.to,
            steps,
            tolerance: SweepOptions::default().event_tolerance,
            onsets: found.onsets.iter().map(OnsetJson::new).collect(),
            unstable_at_start: found.unstable_at_start.iter().map(OnsetJson::new).collect(),
        }
    }
}

/// One pair's onset at one value of the second coefficient.
#[derive(Serialize)]
pub struct BoundaryPointJson {
    /// Value of the second coefficient.
    pub at: f64,
    /// The onset there.
    pub onset: OnsetJson,
}

/// One pair's stability boundary (only the values where it has an onset in range).
#[derive(Serialize)]
pub struct BranchJson {
    /// Dominant nodal diameters of the pair.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nodal_diameters: Option<usize>,
    /// Its onsets against the second coefficient.
    pub points: Vec<BoundaryPointJson>,
}

/// The JSON document of `squeal onset --vs ... --json`.
#[derive(Serialize)]
pub struct BoundaryJson {
    /// The brake, as `name (source)`.
    pub model: String,
    /// Coefficient searched for onsets.
    pub coefficient: String,
    /// First value searched.
    pub from: f64,
    /// Last value searched.
    pub to: f64,
    /// Grid values of each search.
    pub steps: u32,
    /// The coefficient stepped.
    pub vs: String,
    /// Its values.
    pub vs_values: Vec<f64>,
    /// One branch per pair.
    pub branches: Vec<BranchJson>,
}

impl BoundaryJson {
    fn new(b: &StabilityBoundary, model: &str, steps: u32) -> BoundaryJson {
        BoundaryJson {
            model: model.to_string(),
            coefficient: b.coefficient.clone(),
            from: b.scans[0].from,
            to: b.scans[0].to,
            steps,
            vs: b.second.clone(),
            vs_values: b.second_values.clone(),
            branches: branches_json(b),
        }
    }
}

/// The branches of a boundary in JSON.
fn branches_json(b: &StabilityBoundary) -> Vec<BranchJson> {
    b.branches
        .iter()
        .map(|branch| BranchJson {
            nodal_diameters: branch.nodal_diameters,
            points: branch
                .onsets
                .iter()
                .zip(&b.second_values)
                .filter_map(|(o, &at)| {
                    o.map(|o| BoundaryPointJson {
                        at,
                        onset: OnsetJson::new(&o),
                    })
                })
                .collect(),
        })
        .collect()
}

/// One damping path of `squeal onset --paradox --json`.
#[derive(Serialize)]
pub struct ParadoxPathJson {
    /// `even`, `disc only` or `pads only`.
    pub path: &'static str,
    /// One branch per pair; `at` is the damping ratio.
    pub branches: Vec<BranchJson>,
}

/// The JSON document of `squeal onset --paradox --json`.
#[derive(Serialize)]
pub struct ParadoxJson {
    /// The brake, as `name (source)`.
    pub model: String,
    /// Coefficient searched for onsets.
    pub coefficient: String,
    /// First value searched.
    pub from: f64,
    /// Last value searched.
    pub to: f64,
    /// Grid values of each search.
    pub steps: u32,
    /// Damping ratios zeta of the bodies on a path.
    pub ratios: Vec<f64>,
    /// The three paths.
    pub paths: Vec<ParadoxPathJson>,
}

impl ParadoxJson {
    fn new(study: &Paradox, model: &str, steps: u32) -> ParadoxJson {
        let first = &study.paths[0].boundary;
        ParadoxJson {
            model: model.to_string(),
            coefficient: first.coefficient.clone(),
            from: first.scans[0].from,
            to: first.scans[0].to,
            steps,
            ratios: study.ratios.clone(),
            paths: study
                .paths
                .iter()
                .map(|p| ParadoxPathJson {
                    path: p.path.name(),
                    branches: branches_json(&p.boundary),
                })
                .collect(),
        }
    }
}

/// The paradox plot: one panel per path, the onset of each pair against the damping ratio on a
/// log axis, the onset at zero damping as a thin line of the pair's colour.
fn draw_paradox<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    study: &Paradox,
    title: &str,
) -> Result<(), String> {
    use plotters::coord::combinators::IntoLogRange;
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
    let (charts, key_area) = root.split_horizontally(1180);
    let panels = charts.split_evenly((1, 3));
    let positive: Vec<f64> = study.ratios.iter().copied().filter(|&r| r > 0.0).collect();
    let (rmin, rmax) = positive
        .iter()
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
    // One colour per pair across the panels, by its label (nodal diameters and frequency at
    // its first onset, the undamped one).
    let key_of = |b: &BoundaryBranch| branch_label(b);
    let mut keys: Vec<String> = Vec::new();
    for p in &study.paths {
        for b in p.boundary.branches.iter().filter(|b| shown(b)) {
            let k = key_of(b);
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
            .build_cartesian_2d((rmin..rmax).log_scale(), lo..hi)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("damping ratio zeta (dimensionless)")
            .y_desc(format!("onset {} (dimensionless)", first.coefficient))
            .label_style((plot::FAMILY, 13))
            .axis_desc_style((plot::FAMILY, 15))
            .light_line_style(RGBColor(238, 238, 238))
            .x_label_formatter(&|v| format::value(*v))
            .y_label_formatter(&|v| format::value(*v))
            .draw()
            .map_err(err)?;
        let b = &p.boundary;
        for branch in b.branches.iter().filter(|b| shown(b)) {
            let c = colour(keys.iter().position(|k| *k == key_of(branch)).unwrap_or(0));
            if let Some(zero) = b
                .second_values
                .iter()
                .position(|&r| r == 0.0)
                .and_then(|j| branch.onsets[j])
            {
                chart
                    .draw_series(LineSeries::new(
                        [(rmin, zero.value), (rmax, zero.value)],
                        c.mix(0.5).stroke_width(1),
                    ))
                    .map_err(err)?;
            }
            let pts: Vec<(f64, f64)> = branch
                .onsets
                .iter()
                .zip(&b.second_values)
                .filter(|(_, &r)| r > 0.0)
                .filter_map(|(o, &r)| o.map(|o| (r, o.value)))
                .collect();
            chart
                .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                .map_err(err)?;
            chart
                .draw_series(pts.iter().map(|&q| Circle::new(q, 3, c.filled())))
                .map_err(err)?;
        }
    }
    let entries: Vec<(String, RGBColor, Key)> = keys
        .iter()
        .enumerate()
        .map(|(k, l)| (l.clone(), colour(k), Key::Line))
        .collect();
    legend(
        &key_area,
        "pair unstable undamped (thin: zeta = 0)",
        &entries,
    )
}

/// The boundary plot: onset value of each pair against the second coefficient, the legend in
/// its own column.
fn draw<DB: DrawingBackend>(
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
    let (chart_area, key_area) = root.split_horizontally(820);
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
        .build_cartesian_2d(padded(xmin, xmax), lo..hi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(axis_label(&b.second, x_unit))
        .y_desc(format!("onset {}", axis_label(&b.coefficient, y_unit)))
        .label_style((plot::FAMILY, 14))
        .axis_desc_style((plot::FAMILY, 16))
        .light_line_style(RGBColor(238, 238, 238))
        .x_label_formatter(&|v| format::value(*v))
        .y_label_formatter(&|v| format::value(*v))
        .draw()
        .map_err(err)?;
    let mut entries = Vec::new();
    for (k, branch) in b.branches.iter().enumerate() {
        let c = colour(k);
        let pts: Vec<(f64, f64)> = branch
            .onsets
            .iter()
            .zip(xs)
            .filter_map(|(o, &x)| o.map(|o| (x, o.value)))
            .collect();
        // A line through consecutive values only: a gap where the pair has no onset in range.
        let mut run: Vec<(f64, f64)> = Vec::new();
        for (j, o) in branch.onsets.iter().enumerate() {
            match o {
                Some(o) => run.push((xs[j], o.value)),
                None => {
                    if run.len() > 1 {
                        chart
                            .draw_series(LineSeries::new(run.clone(), c.stroke_width(2)))
                            .map_err(err)?;
                    }
                    run.clear();
                }
            }
        }
        if run.len() > 1 {
            chart
                .draw_series(LineSeries::new(run, c.stroke_width(2)))
                .map_err(err)?;
        }
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 4, c.filled())))
            .map_err(err)?;
        entries.push((branch_label(branch), c, Key::Line));
    }
    legend(&key_area, "pair (at its first onset)", &entries)?;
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
