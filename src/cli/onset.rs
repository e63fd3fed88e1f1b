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
use super::grid::{parse_axis, slot_of, study_error, Axis, RangeArgs};
use super::onset_plot::{draw_boundary, draw_paradox};
use super::onset_table::{boundary_text, paradox_text, text};
use super::output::{self, Mode, OutputArgs, Supports};
use super::plot;
use super::progress::{bar, control};
use clap::Args;
use model_core::modes::wave_name;
use model_core::studies::{
    onsets, paradox, stability_boundary, Onset, OnsetOptions, Onsets, Paradox, ParadoxOptions,
    StabilityBoundary, SweepOptions,
};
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

/// Most `--ratios` of `--paradox` (each is three sweeps of the whole range).
pub const MAX_RATIOS: usize = 64;

/// Runs `squeal onset` and returns what goes to stdout.
pub fn run(args: &OnsetArgs) -> Result<String, CliError> {
    if args.ratios.len() > MAX_RATIOS {
        return Err(CliError::usage(format!(
            "--ratios: {} values, more than the limit of {MAX_RATIOS}",
            args.ratios.len()
        )));
    }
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
                    |root| {
                        draw_boundary(root, &b, &title, (units.0.as_deref(), units.1.as_deref()))
                    },
                    |root| {
                        draw_boundary(root, &b, &title, (units.0.as_deref(), units.1.as_deref()))
                    },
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
    /// Whether `value` is refined inside its step (false: the grid value where the mode is
    /// first seen unstable; the tables mark it `~`).
    pub refined: bool,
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
            refined: o.refined,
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
