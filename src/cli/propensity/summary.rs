//! The summary of a propensity run: the records its text, JSON and plot are views of.

use super::*;

/// One row of a probability table.
#[derive(Clone, Debug, Serialize)]
pub struct Share {
    /// What squeals: a family (`8 forward`), a nodal-diameter count, or a band's nominal centre.
    pub label: String,
    /// The estimate with its Wilson 95 % interval.
    #[serde(flatten)]
    pub estimate: Estimate,
}

/// A third-octave band's row.
#[derive(Clone, Debug, Serialize)]
pub struct BandShare {
    /// Nominal centre, Hz (`6300`).
    pub band_hz: String,
    /// Lower edge, Hz.
    pub from_hz: f64,
    /// Upper edge, Hz.
    pub to_hz: f64,
    /// The estimate with its Wilson 95 % interval.
    #[serde(flatten)]
    pub estimate: Estimate,
}

/// One input's influence.
#[derive(Clone, Debug, Serialize)]
pub struct Influence {
    /// Coefficient.
    pub coefficient: String,
    /// Spearman's rank correlation with the largest growth rate (null: one of them never varies).
    pub rank_correlation: Option<f64>,
    /// First-order Sobol index of the squeal indicator (Saltelli 2010); null without Sobol samples
    /// or when every sample gives the same indicator.
    pub sobol_first: Option<f64>,
    /// Total Sobol index (Jansen 1999); null as above.
    pub sobol_total: Option<f64>,
}

/// A quantile of the largest growth rate.
#[derive(Clone, Debug, Serialize)]
pub struct Quantile {
    /// Probability, 0 ..= 1.
    pub q: f64,
    /// Largest growth rate, 1/s.
    pub growth_rate: f64,
}

/// The whole report (`--json`).
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// The run.
    pub run: RunHeader,
    /// Samples summarised.
    pub samples: u64,
    /// Samples left out of the summary because their solve failed or a mode's residual exceeds
    /// the trust limit (at most 1 % of all, or the command fails).
    pub untrusted: u64,
    /// Whether sampling stopped early (Ctrl-C, or merged shards that miss samples).
    pub stopped: bool,
    /// The criterion in words.
    pub criterion: String,
    /// Probability that any mode squeals.
    pub squeal: Estimate,
    /// By mode family (nodal diameters and wave), most frequent first.
    pub families: Vec<Share>,
    /// By nodal-diameter count, any wave.
    pub nodal_diameters: Vec<Share>,
    /// By third-octave band of the squealing modes' frequencies.
    pub bands: Vec<BandShare>,
    /// Quantiles of the largest growth rate (bounded histogram, see the README).
    pub growth_quantiles: Vec<Quantile>,
    /// Exact smallest and largest of the largest growth rate, 1/s.
    pub growth_range: Option<[f64; 2]>,
    /// Which input matters.
    pub influence: Vec<Influence>,
    /// Base samples of the Sobol indices.
    pub sobol_samples: u64,
    /// The growth histogram, coarse (for plots): `[lo, hi, count]` rows.
    #[serde(skip)]
    pub histogram: Vec<(f64, f64, f64)>,
}

impl Summary {
    /// The report of `tally`.
    pub fn new(header: &RunHeader, tally: &Tally, stopped: bool) -> Summary {
        let sobol = tally.sobol_indices();
        let rho = tally.rank_correlations();
        let influence = tally
            .inputs
            .iter()
            .enumerate()
            .map(|(j, name)| Influence {
                coefficient: name.clone(),
                rank_correlation: rho.get(j).copied().flatten(),
                sobol_first: sobol.as_ref().map(|s| s[j].first),
                sobol_total: sobol.as_ref().map(|s| s[j].total),
            })
            .collect();
        Summary {
            run: header.clone(),
            samples: tally.samples,
            untrusted: tally.untrusted,
            stopped,
            criterion: criterion_text(header.options.criterion),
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
            influence,
            sobol_samples: tally.sobol.n,
            histogram: coarse(tally, 40),
        }
    }

    /// The one-line result.
    pub fn headline(&self) -> String {
        let untrusted = match self.untrusted {
            0 => String::new(),
            1 => "; 1 more sample left out (its solve cannot be trusted)".to_string(),
            n => format!("; {n} more samples left out (their solve cannot be trusted)"),
        };
        format!(
            "{}: squeals in {} of {} samples: P = {:.4} (95 % Wilson interval {:.4} .. {:.4}){untrusted}{}",
            self.run.model,
            self.squeal.count,
            self.samples,
            self.squeal.p,
            self.squeal.lo,
            self.squeal.hi,
            if self.stopped {
                format!(
                    "; stopped after {} of {} samples",
                    self.samples + self.untrusted,
                    self.run.options.range[1] - self.run.options.range[0]
                )
            } else {
                String::new()
            }
        )
    }
}

/// The criterion in words.
pub(super) fn criterion_text(c: Criterion) -> String {
    match c {
        Criterion::Default => format!(
            "growth rate > {UNSTABLE_GROWTH:e} 1/s and > {UNSTABLE_RELATIVE:e} |s| (the default)"
        ),
        Criterion::MinGrowth(g) => format!("growth rate > {} 1/s (--min-growth)", format::value(g)),
        Criterion::MaxDampingRatio(z) => format!(
            "damping ratio -Re s/|s| < {} (--max-damping-ratio)",
            format::value(z)
        ),
    }
}

/// The growth histogram re-binned into `n` equal bins between the exact extremes; each fine bin's
/// count is spread over the coarse bins it overlaps (uniform inside the fine bin), so the
/// 2.3 % log bins do not alias into spikes.
pub(super) fn coarse(t: &Tally, n: usize) -> Vec<(f64, f64, f64)> {
    let (Some(lo), Some(hi)) = (t.growth_min, t.growth_max) else {
        return Vec::new();
    };
    let width = if hi > lo { (hi - lo) / n as f64 } else { 1.0 };
    let mut out: Vec<(f64, f64, f64)> = (0..n)
        .map(|i| (lo + i as f64 * width, lo + (i + 1) as f64 * width, 0.0))
        .collect();
    for (&k, &c) in &t.growth {
        let (a, b) = model_core::__private::studies::propensity::tally::bin_range(k);
        let (a, b) = (a.clamp(lo, hi), b.clamp(lo, hi));
        if b <= a {
            let i = (((a - lo) / width) as usize).min(n - 1);
            out[i].2 += c as f64;
            continue;
        }
        let first = (((a - lo) / width) as usize).min(n - 1);
        let last = (((b - lo) / width) as usize).min(n - 1);
        for bin in out.iter_mut().take(last + 1).skip(first) {
            let overlap = (b.min(bin.1) - a.max(bin.0)).max(0.0);
            bin.2 += c as f64 * overlap / (b - a);
        }
    }
    out
}
