//! The JSON documents of the studies, key for key and number for number those of the CLI's
//! `--json` (src/cli/sweep.rs, onset.rs, map.rs, sensitivity.rs, propensity.rs): the Python
//! layer reads them with `json.loads` and builds its arrays from them. The CLI's views live in
//! its binary crate, so they are declared again here; tests/test_cli_parity.py holds the two to
//! the same documents.

use model_core::modes::{frequency_hz, wave_name, ComplexMode, Modes};
use model_core::studies::{
    Estimate, Onset, Onsets, Propensity, PropensityOptions, Scatter, Sensitivity, StabilityMap,
    Sweep, SweepOptions,
};
use serde::Serialize;
use std::f64::consts::TAU;

/// A complex number.
#[derive(Serialize)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

/// `squeal sweep --json`.
#[derive(Serialize)]
pub struct SweepJson<'a> {
    /// `name (source)`.
    pub model: &'a str,
    /// Swept coefficient.
    pub coefficient: &'a str,
    /// Every value solved.
    pub values: &'a [f64],
    /// Whether each value is on the requested grid.
    pub on_grid: &'a [bool],
    /// Every track.
    pub tracks: Vec<TrackJson>,
    /// Merges and splits.
    pub coalescences: Vec<CoalescenceJson>,
    /// Start values of steps whose tracking stayed ambiguous.
    pub unresolved: &'a [f64],
}

/// One tracked mode (every array has one entry per value).
#[derive(Serialize)]
pub struct TrackJson {
    /// 1-based track number.
    pub track: usize,
    /// `s` at each value.
    pub s: Vec<Complex>,
    /// Frequency at each value, Hz.
    pub frequency_hz: Vec<f64>,
    /// Growth rate at each value, 1/s.
    pub growth_rate: Vec<f64>,
    /// Whether unstable at each value.
    pub unstable: Vec<bool>,
    /// Nodal diameters at each value (null: the mode does not move the disc).
    pub nodal_diameters: Vec<Option<usize>>,
    /// Values where the mode turns unstable.
    pub onsets: Vec<f64>,
    /// Values where it turns stable again.
    pub restabilizations: Vec<f64>,
}

/// A coalescence.
#[derive(Serialize)]
pub struct CoalescenceJson {
    /// Coefficient value.
    pub value: f64,
    /// `merge` or `split`.
    pub kind: &'static str,
    /// Frequency where the modes meet, Hz.
    pub frequency_hz: f64,
    /// Both tracks (1-based), the growing one first.
    pub tracks: [usize; 2],
}

impl<'a> SweepJson<'a> {
    /// The view of a sweep.
    pub fn new(s: &'a Sweep, model: &'a str) -> SweepJson<'a> {
        let tracks = s
            .tracks
            .iter()
            .enumerate()
            .map(|(k, t)| TrackJson {
                track: k + 1,
                s: t.s.iter().map(|z| Complex { re: z.re, im: z.im }).collect(),
                frequency_hz: t.s.iter().map(|&z| frequency_hz(z)).collect(),
                growth_rate: t.s.iter().map(|z| z.re).collect(),
                unstable: (0..t.s.len()).map(|i| t.unstable_at(i)).collect(),
                nodal_diameters: (0..t.s.len())
                    .map(|i| t.wave_at(i).map(|w| w.nodal_diameters))
                    .collect(),
                onsets: t.onsets.clone(),
                restabilizations: t.restabilizations.clone(),
            })
            .collect();
        SweepJson {
            model,
            coefficient: &s.coefficient,
            values: &s.values,
            on_grid: &s.on_grid,
            tracks,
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

/// One onset (`nodal_diameters`, `direction`, `wave`, `merges_with` absent when they do not
/// apply).
#[derive(Serialize)]
pub struct OnsetJson {
    /// 1-based track number.
    pub track: usize,
    /// Coefficient value of the onset.
    pub value: f64,
    /// Frequency there, Hz.
    pub frequency_hz: f64,
    /// Growth rate there, 1/s.
    pub growth_rate: f64,
    /// Dominant nodal diameters.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nodal_diameters: Option<usize>,
    /// Travelling direction `D`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direction: Option<f64>,
    /// `forward`, `backward` or `standing`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wave: Option<&'static str>,
    /// 1-based partner track of a merge.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub merges_with: Option<usize>,
    /// Whether `value` is refined inside its step.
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

/// `squeal onset --json`.
#[derive(Serialize)]
pub struct OnsetsJson {
    /// `name (source)`.
    pub model: String,
    /// Coefficient searched.
    pub coefficient: String,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Grid values that separate the onsets.
    pub steps: usize,
    /// Relative tolerance of every onset value.
    pub tolerance: f64,
    /// Onsets by increasing distance from `from`.
    pub onsets: Vec<OnsetJson>,
    /// Modes already unstable at `from`.
    pub unstable_at_start: Vec<OnsetJson>,
}

impl OnsetsJson {
    /// The view of an onset search on `steps` grid values.
    pub fn new(found: &Onsets, model: &str, steps: usize) -> OnsetsJson {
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

/// One cell of a map.
#[derive(Serialize)]
pub struct CellJson {
    /// x value.
    pub x: f64,
    /// y value.
    pub y: f64,
    /// Largest `Re s` of any mode, 1/s.
    pub max_growth: f64,
    /// Frequency of the most unstable mode, Hz; null where no mode is unstable.
    pub frequency_hz: Option<f64>,
    /// Number of unstable modes.
    pub unstable: usize,
}

/// `squeal map --json`.
#[derive(Serialize)]
pub struct MapJson<'a> {
    /// `name (source)`.
    pub model: &'a str,
    /// Coefficient along x.
    pub x: &'a str,
    /// Coefficient along y.
    pub y: &'a str,
    /// Its values.
    pub x_values: &'a [f64],
    /// Its values.
    pub y_values: &'a [f64],
    /// Every cell, x-major.
    pub cells: Vec<CellJson>,
}

impl<'a> MapJson<'a> {
    /// The view of a map.
    pub fn new(m: &'a StabilityMap, model: &'a str) -> MapJson<'a> {
        let nb = m.b_values.len();
        let cells = (0..m.a_values.len())
            .flat_map(|i| (0..nb).map(move |j| (i, j)))
            .map(|(i, j)| {
                let k = i * nb + j;
                CellJson {
                    x: m.a_values[i],
                    y: m.b_values[j],
                    max_growth: m.max_growth[k],
                    frequency_hz: (m.unstable[k] > 0).then_some(m.frequency_hz[k]),
                    unstable: m.unstable[k],
                }
            })
            .collect();
        MapJson {
            model,
            x: &m.a,
            y: &m.b,
            x_values: &m.a_values,
            y_values: &m.b_values,
            cells,
        }
    }
}

/// One coefficient's effect on one mode.
#[derive(Serialize)]
pub struct Effect {
    /// Coefficient name.
    pub coefficient: String,
    /// Its value.
    pub value: f64,
    /// `p d(Re s)/dp`, 1/s.
    pub growth_per_relative: f64,
    /// `p d(f)/dp`, Hz.
    pub frequency_per_relative: f64,
    /// `|p ds/dp| / |s|` (null for `s = 0`).
    pub relative: Option<f64>,
    /// Rank by `|p d(f)/dp|`, 1 = largest.
    pub frequency_rank: usize,
    /// Relative change of `p` that brings the growth rate to zero (null: no effect).
    pub to_stabilize: Option<f64>,
}

/// A mode and its effects ranked by `|p d(Re s)/dp|`.
#[derive(Serialize)]
pub struct ModeSensitivity {
    /// 1-based index in frequency order.
    pub index: usize,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Growth rate, 1/s.
    pub growth_rate: f64,
    /// Whether the mode squeals.
    pub unstable: bool,
    /// Dominant nodal diameters.
    pub nodal_diameters: Option<usize>,
    /// Every coefficient, largest `|p d(Re s)/dp|` first.
    pub effects: Vec<Effect>,
}

/// `squeal sensitivity --json`.
#[derive(Serialize)]
pub struct SensitivityJson {
    /// `name (source)`.
    pub model: String,
    /// The chosen modes.
    pub modes: Vec<ModeSensitivity>,
}

impl SensitivityJson {
    /// The view of the modes `chosen` (indices into `modes`).
    pub fn new(sens: &Sensitivity, modes: &Modes, chosen: &[usize], model: &str) -> Self {
        SensitivityJson {
            model: model.to_string(),
            modes: chosen
                .iter()
                .map(|&i| rank(sens, i, &modes.modes[i]))
                .collect(),
        }
    }
}

/// The row of `sens` for mode `i` (same frequency order as the analysis; checked by `s`).
fn row_of(sens: &Sensitivity, i: usize, m: &ComplexMode) -> usize {
    if sens
        .s
        .get(i)
        .is_some_and(|s| (s - m.s).norm() <= 1e-6 * m.s.norm())
    {
        return i;
    }
    (0..sens.s.len())
        .min_by(|&a, &b| {
            (sens.s[a] - m.s)
                .norm()
                .total_cmp(&(sens.s[b] - m.s).norm())
        })
        .unwrap_or(i)
}

/// Every coefficient's effect on mode `i`, ranked.
fn rank(sens: &Sensitivity, i: usize, m: &ComplexMode) -> ModeSensitivity {
    let r = row_of(sens, i, m);
    let mut effects: Vec<Effect> = sens
        .coefficients
        .iter()
        .enumerate()
        .map(|(c, coef)| {
            let d = sens.ds[(r, c)] * coef.value;
            let g = d.re;
            Effect {
                coefficient: coef.name.clone(),
                value: coef.value,
                growth_per_relative: g,
                frequency_per_relative: d.im / TAU,
                relative: Some(sens.relative(r, c).norm()).filter(|v| v.is_finite()),
                frequency_rank: 0,
                to_stabilize: (g != 0.0 && g.is_finite() && m.growth_rate > 0.0)
                    .then(|| -m.growth_rate / g),
            }
        })
        .collect();
    let mut by_freq: Vec<usize> = (0..effects.len()).collect();
    by_freq.sort_by(|&a, &b| {
        effects[b]
            .frequency_per_relative
            .abs()
            .total_cmp(&effects[a].frequency_per_relative.abs())
    });
    for (k, &e) in by_freq.iter().enumerate() {
        effects[e].frequency_rank = k + 1;
    }
    effects.sort_by(|a, b| {
        b.growth_per_relative
            .abs()
            .total_cmp(&a.growth_per_relative.abs())
    });
    ModeSensitivity {
        index: i + 1,
        frequency_hz: m.frequency_hz,
        growth_rate: m.growth_rate,
        unstable: m.unstable,
        nodal_diameters: m.nodal_diameters(),
        effects,
    }
}

/// What identifies a propensity run (the CLI's `run` header; shards merge when it agrees).
#[derive(Serialize)]
pub struct RunHeader<'a> {
    /// `name (source)`.
    pub model: &'a str,
    /// The scatter, in declaration order.
    pub scatter: &'a [Scatter],
    /// Design, sample count, seed, Sobol samples, criterion, range.
    pub options: &'a PropensityOptions,
}

/// One row of a probability table.
#[derive(Serialize)]
pub struct Share {
    /// A family (`8 forward`) or a nodal-diameter count.
    pub label: String,
    /// The estimate with its Wilson 95 % interval.
    #[serde(flatten)]
    pub estimate: Estimate,
}

/// A third-octave band's row.
#[derive(Serialize)]
pub struct BandShare {
    /// Nominal centre, Hz (`6300`).
    pub band_hz: String,
    /// Lower edge, Hz.
    pub from_hz: f64,
    /// Upper edge, Hz.
    pub to_hz: f64,
    /// The estimate.
    #[serde(flatten)]
    pub estimate: Estimate,
}

/// One input's influence.
#[derive(Serialize)]
pub struct Influence {
    /// Coefficient.
    pub coefficient: String,
    /// Spearman's rank correlation with the largest growth rate.
    pub rank_correlation: Option<f64>,
    /// First-order Sobol index of the squeal indicator.
    pub sobol_first: Option<f64>,
    /// Total Sobol index.
    pub sobol_total: Option<f64>,
}

/// A quantile of the largest growth rate.
#[derive(Serialize)]
pub struct Quantile {
    /// Probability.
    pub q: f64,
    /// Largest growth rate, 1/s.
    pub growth_rate: f64,
}

/// `squeal propensity --json` (without the criterion's text), plus the mergeable `tally`.
#[derive(Serialize)]
pub struct PropensityJson<'a, T: Serialize> {
    /// The run.
    pub run: RunHeader<'a>,
    /// Samples summarised.
    pub samples: u64,
    /// Samples left out because their solve cannot be trusted.
    pub untrusted: u64,
    /// Whether sampling stopped early.
    pub stopped: bool,
    /// Probability that any mode squeals.
    pub squeal: Estimate,
    /// By mode family, most frequent first.
    pub families: Vec<Share>,
    /// By nodal-diameter count.
    pub nodal_diameters: Vec<Share>,
    /// By third-octave band.
    pub bands: Vec<BandShare>,
    /// Quantiles of the largest growth rate.
    pub growth_quantiles: Vec<Quantile>,
    /// Exact smallest and largest of the largest growth rate, 1/s.
    pub growth_range: Option<[f64; 2]>,
    /// Which input matters.
    pub influence: Vec<Influence>,
    /// Base samples of the Sobol indices.
    pub sobol_samples: u64,
    /// The mergeable counts (what a CLI shard file holds).
    pub tally: &'a T,
}

/// The nominal centre frequency of third-octave band `n` (as the CLI labels it).
fn band_label(n: i32) -> String {
    const MANTISSA: [f64; 10] = [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0];
    let m = MANTISSA[n.rem_euclid(10) as usize];
    let v = m * 10f64.powi(n.div_euclid(10) + 3);
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The exact edges of band `n`, Hz.
fn band_edges(n: i32) -> (f64, f64) {
    let c = |x: f64| 1000.0 * 10f64.powf(x / 10.0);
    (c(n as f64 - 0.5), c(n as f64 + 0.5))
}

/// The summary of a run (generic over the tally: its type is not in the library's facade).
pub fn propensity_json<'a>(p: &'a Propensity, run: RunHeader<'a>) -> impl Serialize + 'a {
    {
        let tally = &p.tally;
        let sobol = tally.sobol_indices();
        let rho = tally.rank_correlations();
        PropensityJson {
            run,
            samples: tally.samples,
            untrusted: tally.untrusted,
            stopped: p.stopped,
            squeal: tally.probability(),
            families: tally
                .family_estimates()
                .into_iter()
                .map(|(label, estimate)| Share { label, estimate })
                .collect(),
            nodal_diameters: tally
                .nodal_diameters
                .keys()
                .map(|&k| Share {
                    label: k.to_string(),
                    estimate: tally.nodal_diameter_estimate(k),
                })
                .collect(),
            bands: tally
                .band_estimates()
                .into_iter()
                .map(|(b, estimate)| {
                    let (from_hz, to_hz) = band_edges(b);
                    BandShare {
                        band_hz: band_label(b),
                        from_hz,
                        to_hz,
                        estimate,
                    }
                })
                .collect(),
            growth_quantiles: [0.05, 0.25, 0.5, 0.75, 0.95, 0.99]
                .iter()
                .filter_map(|&q| {
                    tally
                        .growth_quantile(q)
                        .map(|g| Quantile { q, growth_rate: g })
                })
                .collect(),
            growth_range: tally.growth_min.zip(tally.growth_max).map(|(a, b)| [a, b]),
            influence: tally
                .inputs
                .iter()
                .enumerate()
                .map(|(j, name)| Influence {
                    coefficient: name.clone(),
                    rank_correlation: rho.get(j).copied().flatten(),
                    sobol_first: sobol.as_ref().map(|s| s[j].first),
                    sobol_total: sobol.as_ref().map(|s| s[j].total),
                })
                .collect(),
            sobol_samples: tally.sobol.n,
            tally,
        }
    }
}
