//! The streamed, mergeable summary of a propensity run: integer counts only.
//!
//! Every field is a count (or an exact minimum/maximum), so adding samples in any order, on any
//! number of threads or shards, gives the same tally bit for bit; every reported figure
//! (probabilities, intervals, quantiles, rank correlations, Sobol indices) is computed from the
//! counts at the end. Memory is bounded by the bin counts, not by the number of samples.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// z of a two-sided 95 % normal interval.
const Z95: f64 = 1.959_963_984_540_054;

/// Growth-rate bins per decade of `|Re s|` (2.3 % wide).
pub const BINS_PER_DECADE: i32 = 100;
/// Smallest `|Re s|` (1/s) told apart from zero; below it a sample falls into the zero bin.
pub const GROWTH_FLOOR: f64 = 1e-6;
/// Decades of `|Re s|` the histogram spans above [`GROWTH_FLOOR`] (up to 1e6 1/s); larger
/// values land in the last bin (the exact extremes are kept beside it).
pub const DECADES: i32 = 12;
/// Equiprobable strata of each input for the rank correlation.
pub const INPUT_BINS: u32 = 100;
/// Largest growth bin (either sign): [`DECADES`] times [`BINS_PER_DECADE`].
pub const MAX_BIN: i32 = DECADES * BINS_PER_DECADE;
/// Smallest band index [`band_of`] gives (1e-3 Hz and below).
pub const BAND_MIN: i32 = -60;
/// Largest band index [`band_of`] gives (the largest finite frequency, 1.8e308 Hz).
pub const BAND_MAX: i32 = 3053;
/// Largest share, in percent, of a run's samples whose solve may fail or exceed the solver's
/// trust limit on the residual; past it the run has no result (see [`Tally::check_trust`]).
pub const MAX_UNTRUSTED_PERCENT: u64 = 1;

/// The growth-rate bin of `g`: 0 for `|g| < 1e-6`, else `sign(g) * (1 + floor(100 log10(|g| / 1e-6)))`,
/// capped at `+-1200`. Bins increase with `g`.
pub fn growth_bin(g: f64) -> i32 {
    if g.is_nan() {
        return 0;
    }
    let a = g.abs();
    if a < GROWTH_FLOOR {
        return 0;
    }
    let k = ((a / GROWTH_FLOOR).log10() * BINS_PER_DECADE as f64).floor() as i64 + 1;
    let k = k.clamp(1, MAX_BIN as i64) as i32;
    if g > 0.0 {
        k
    } else {
        -k
    }
}

/// The value range `[lo, hi)` of growth bin `k`.
pub fn bin_range(k: i32) -> (f64, f64) {
    if k == 0 {
        return (-GROWTH_FLOOR, GROWTH_FLOOR);
    }
    let edge = |j: i32| GROWTH_FLOOR * 10f64.powf(j as f64 / BINS_PER_DECADE as f64);
    let a = k.abs();
    let (lo, hi) = (edge(a - 1), edge(a));
    if k > 0 {
        (lo, hi)
    } else {
        (-hi, -lo)
    }
}

/// The third-octave band (base 10, IEC 61260) a frequency falls in: band `n` is centred on
/// `1000 * 10^(n/10)` Hz.
pub fn band_of(hz: f64) -> i32 {
    let n = (10.0 * (hz.max(1e-3) / 1000.0).log10()).round() as i32;
    n.clamp(BAND_MIN, BAND_MAX)
}

/// The nominal centre frequency of band `n` as engineers label it (6300, 8000, 10000, 12500 Hz).
pub fn band_label(n: i32) -> String {
    const MANTISSA: [f64; 10] = [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0];
    let m = MANTISSA[n.rem_euclid(10) as usize];
    let v = m * 10f64.powi(n.div_euclid(10) + 3);
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The exact edges of band `n`, Hz.
pub fn band_edges(n: i32) -> (f64, f64) {
    let c = |x: f64| 1000.0 * 10f64.powf(x / 10.0);
    (c(n as f64 - 0.5), c(n as f64 + 0.5))
}

/// A probability estimated from `k` of `n` with its Wilson 95 % interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Estimate {
    /// Samples in which it happened.
    pub count: u64,
    /// `count / samples`.
    pub p: f64,
    /// Lower end of the Wilson 95 % interval.
    pub lo: f64,
    /// Upper end of the Wilson 95 % interval.
    pub hi: f64,
}

/// The Wilson score interval (95 %) of `k` successes in `n` trials.
pub fn wilson(k: u64, n: u64) -> Estimate {
    if n == 0 {
        return Estimate {
            count: 0,
            p: 0.0,
            lo: 0.0,
            hi: 1.0,
        };
    }
    let nf = n as f64;
    let p = k as f64 / nf;
    let z2 = Z95 * Z95;
    let denom = 1.0 + z2 / nf;
    let centre = (p + z2 / (2.0 * nf)) / denom;
    let half = Z95 * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt() / denom;
    Estimate {
        count: k,
        p,
        lo: (centre - half).max(0.0),
        hi: (centre + half).min(1.0),
    }
}

/// The pick-freeze sums of the Sobol indices of the squeal indicator (0 or 1), over the
/// base samples `0..sobol_samples`: all integers, so shards add exactly.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SobolSums {
    /// Base samples counted.
    pub n: u64,
    /// `sum f(A)`.
    pub sum_a: u64,
    /// `sum f(B)`.
    pub sum_b: u64,
    /// Per input `j`: `sum f(B) (f(A_B^j) - f(A))` (Saltelli 2010 first order).
    pub first: Vec<i64>,
    /// Per input `j`: `sum (f(A) - f(A_B^j))^2` (Jansen 1999 total order).
    pub total: Vec<u64>,
}

/// First-order and total Sobol indices of one input.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SobolIndex {
    /// First-order index `S_j` (Saltelli 2010).
    pub first: f64,
    /// Total index `S_Tj` (Jansen 1999).
    pub total: f64,
}

/// The mergeable summary of a run (or of a shard).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Tally {
    /// Varied coefficients, in declaration order.
    pub inputs: Vec<String>,
    /// Sample index ranges `[start, end)` counted, sorted and coalesced.
    pub ranges: Vec<[u64; 2]>,
    /// Samples counted (trusted ones).
    pub samples: u64,
    /// Samples left out of every other count because their solve failed or a mode's residual
    /// exceeds the trust limit; the ranges cover them too.
    #[serde(default)]
    pub untrusted: u64,
    /// Samples with at least one squealing mode.
    pub squeal: u64,
    /// Samples with a squealing mode of each family (`"8 forward"`; `"-"` without a disc).
    pub families: BTreeMap<String, u64>,
    /// Samples with a squealing mode of each nodal-diameter count, any wave.
    pub nodal_diameters: BTreeMap<u32, u64>,
    /// Samples with a squealing mode in each third-octave band (see [`band_of`]).
    pub bands: BTreeMap<i32, u64>,
    /// Histogram of the largest growth rate by [`growth_bin`].
    pub growth: BTreeMap<i32, u64>,
    /// Smallest largest-growth rate seen, 1/s.
    pub growth_min: Option<f64>,
    /// Largest growth rate seen, 1/s.
    pub growth_max: Option<f64>,
    /// Per input: joint counts of (input stratum, growth bin), key `stratum * 10000 + bin + 5000`.
    pub joint: Vec<BTreeMap<i64, u64>>,
    /// Sums of the Sobol-index estimators.
    pub sobol: SobolSums,
}

/// What one base sample contributes to the tally.
#[derive(Clone, Debug, PartialEq)]
pub struct Contribution {
    /// Sample index.
    pub index: u64,
    /// Each input's rank in its distribution, in [0, 1].
    pub units: Vec<f64>,
    /// Largest growth rate of any mode, 1/s.
    pub max_growth: f64,
    /// Whether any mode squeals.
    pub squeals: bool,
    /// Families of the squealing modes (distinct).
    pub families: Vec<String>,
    /// Nodal diameters of the squealing modes (distinct).
    pub nodal_diameters: Vec<u32>,
    /// Third-octave bands of the squealing modes (distinct).
    pub bands: Vec<i32>,
    /// For a Sobol base sample: `f(B)` and `f(A_B^j)` per input.
    pub sobol: Option<(bool, Vec<bool>)>,
    /// Whether a solve of the sample failed or cannot be trusted (then only that is counted).
    pub untrusted: bool,
}

pub(crate) fn joint_key(stratum: u32, bin: i32) -> i64 {
    stratum as i64 * 10_000 + bin as i64 + 5_000
}

pub(crate) fn split_key(key: i64) -> (u32, i32) {
    ((key / 10_000) as u32, (key % 10_000 - 5_000) as i32)
}

impl Tally {
    /// An empty tally of these inputs.
    pub fn new(inputs: Vec<String>) -> Tally {
        let d = inputs.len();
        Tally {
            joint: vec![BTreeMap::new(); d],
            sobol: SobolSums {
                first: vec![0; d],
                total: vec![0; d],
                ..SobolSums::default()
            },
            inputs,
            ..Tally::default()
        }
    }

    /// Adds one sample.
    pub fn add(&mut self, c: &Contribution) {
        if c.untrusted {
            self.untrusted += 1;
            self.add_range(c.index, c.index + 1);
            return;
        }
        self.samples += 1;
        if c.squeals {
            self.squeal += 1;
        }
        for f in &c.families {
            *self.families.entry(f.clone()).or_default() += 1;
        }
        for &k in &c.nodal_diameters {
            *self.nodal_diameters.entry(k).or_default() += 1;
        }
        for &b in &c.bands {
            *self.bands.entry(b).or_default() += 1;
        }
        let bin = growth_bin(c.max_growth);
        *self.growth.entry(bin).or_default() += 1;
        if c.max_growth.is_finite() {
            self.growth_min = Some(
                self.growth_min
                    .map_or(c.max_growth, |m| m.min(c.max_growth)),
            );
            self.growth_max = Some(
                self.growth_max
                    .map_or(c.max_growth, |m| m.max(c.max_growth)),
            );
        }
        for (j, &u) in c.units.iter().enumerate() {
            let stratum = ((u * INPUT_BINS as f64) as u32).min(INPUT_BINS - 1);
            *self.joint[j].entry(joint_key(stratum, bin)).or_default() += 1;
        }
        if let Some((fb, fab)) = &c.sobol {
            let fa = c.squeals as i64;
            let fb = *fb as i64;
            self.sobol.n += 1;
            self.sobol.sum_a += fa as u64;
            self.sobol.sum_b += fb as u64;
            for (j, &x) in fab.iter().enumerate() {
                let x = x as i64;
                self.sobol.first[j] += fb * (x - fa);
                self.sobol.total[j] += ((fa - x) * (fa - x)) as u64;
            }
        }
        self.add_range(c.index, c.index + 1);
    }

    fn add_range(&mut self, start: u64, end: u64) {
        // Samples arrive in index order, so this is nearly always an extension of the last range.
        if let Some(last) = self.ranges.last_mut() {
            if last[1] == start {
                last[1] = end;
                return;
            }
        }
        self.ranges.push([start, end]);
        self.ranges.sort_unstable();
    }

    /// Adds another tally of the same inputs over disjoint samples (a shard). Every sum is
    /// checked: on an error (different inputs, overlapping samples, a count past `u64`) `self`
    /// is unchanged.
    pub fn merge(&mut self, other: &Tally) -> Result<(), String> {
        if self.inputs != other.inputs {
            return Err(format!(
                "the shards vary different inputs ({} against {})",
                self.inputs.join(", "),
                other.inputs.join(", ")
            ));
        }
        if self.joint.len() != other.joint.len()
            || self.sobol.first.len() != other.sobol.first.len()
            || self.sobol.total.len() != other.sobol.total.len()
        {
            return Err("the shards hold different numbers of joint or Sobol counts".into());
        }
        for r in &other.ranges {
            if let Some(o) = self.ranges.iter().find(|s| s[0] < r[1] && r[0] < s[1]) {
                return Err(format!(
                    "samples {}..{} are in two shards (overlap with {}..{})",
                    r[0], r[1], o[0], o[1]
                ));
            }
        }
        let mut out = self.clone();
        out.add_counts(other)?;
        out.ranges.extend_from_slice(&other.ranges);
        out.ranges.sort_unstable();
        let mut merged: Vec<[u64; 2]> = Vec::with_capacity(out.ranges.len());
        for r in out.ranges.drain(..) {
            match merged.last_mut() {
                Some(last) if last[1] == r[0] => last[1] = r[1],
                _ => merged.push(r),
            }
        }
        out.ranges = merged;
        *self = out;
        Ok(())
    }

    /// Adds every count of `other` (same shape), each sum checked.
    fn add_counts(&mut self, other: &Tally) -> Result<(), String> {
        fn add(a: &mut u64, b: u64, field: &str) -> Result<(), String> {
            *a = a
                .checked_add(b)
                .ok_or_else(|| format!("{field}: the sum of the shards exceeds 2^64 - 1"))?;
            Ok(())
        }
        fn add_map<K: Ord + Clone>(
            a: &mut BTreeMap<K, u64>,
            b: &BTreeMap<K, u64>,
            field: &str,
        ) -> Result<(), String> {
            for (k, &v) in b {
                add(a.entry(k.clone()).or_default(), v, field)?;
            }
            Ok(())
        }
        add(&mut self.samples, other.samples, "tally.samples")?;
        add(&mut self.untrusted, other.untrusted, "tally.untrusted")?;
        add(&mut self.squeal, other.squeal, "tally.squeal")?;
        add_map(&mut self.families, &other.families, "tally.families")?;
        add_map(
            &mut self.nodal_diameters,
            &other.nodal_diameters,
            "tally.nodal_diameters",
        )?;
        add_map(&mut self.bands, &other.bands, "tally.bands")?;
        add_map(&mut self.growth, &other.growth, "tally.growth")?;
        for (a, b) in self.joint.iter_mut().zip(&other.joint) {
            add_map(a, b, "tally.joint")?;
        }
        self.growth_min = match (self.growth_min, other.growth_min) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        self.growth_max = match (self.growth_max, other.growth_max) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        };
        let s = &mut self.sobol;
        add(&mut s.n, other.sobol.n, "tally.sobol.n")?;
        add(&mut s.sum_a, other.sobol.sum_a, "tally.sobol.sum_a")?;
        add(&mut s.sum_b, other.sobol.sum_b, "tally.sobol.sum_b")?;
        for (a, &b) in s.first.iter_mut().zip(&other.sobol.first) {
            *a = a
                .checked_add(b)
                .ok_or("tally.sobol.first: the sum of the shards overflows")?;
        }
        for (a, &b) in s.total.iter_mut().zip(&other.sobol.total) {
            add(a, b, "tally.sobol.total")?;
        }
        Ok(())
    }

    /// The probability that the brake squeals.
    pub fn probability(&self) -> Estimate {
        wilson(self.squeal, self.samples)
    }

    /// Probability per family, most frequent first (ties by name).
    pub fn family_estimates(&self) -> Vec<(String, Estimate)> {
        let mut v: Vec<(String, Estimate)> = self
            .families
            .iter()
            .map(|(k, &c)| (k.clone(), wilson(c, self.samples)))
            .collect();
        // Ties by nodal diameters (numerically), then by wave.
        let nd = |k: &str| {
            k.split(' ')
                .next()
                .and_then(|d| d.parse::<u32>().ok())
                .unwrap_or(u32::MAX)
        };
        v.sort_by(|a, b| {
            b.1.count
                .cmp(&a.1.count)
                .then(nd(&a.0).cmp(&nd(&b.0)))
                .then(a.0.cmp(&b.0))
        });
        v
    }

    /// Probability that a mode of `k` nodal diameters (any wave) squeals.
    pub fn nodal_diameter_estimate(&self, k: u32) -> Estimate {
        wilson(
            self.nodal_diameters.get(&k).copied().unwrap_or(0),
            self.samples,
        )
    }

    /// Probability per third-octave band, by frequency.
    pub fn band_estimates(&self) -> Vec<(i32, Estimate)> {
        self.bands
            .iter()
            .map(|(&b, &c)| (b, wilson(c, self.samples)))
            .collect()
    }

    /// Quantile `q` in [0, 1] of the largest growth rate, interpolated linearly inside its bin and
    /// clamped to the exact extremes (error at most one bin: 2.3 % of the value, or 1e-6 1/s).
    pub fn growth_quantile(&self, q: f64) -> Option<f64> {
        if self.samples == 0 {
            return None;
        }
        let (min, max) = (self.growth_min?, self.growth_max?);
        let target = q.clamp(0.0, 1.0) * self.samples as f64;
        let mut below = 0u64;
        for (&k, &c) in &self.growth {
            if below.saturating_add(c) as f64 >= target {
                let (lo, hi) = bin_range(k);
                let t = ((target - below as f64) / c as f64).clamp(0.0, 1.0);
                return Some((lo + t * (hi - lo)).clamp(min, max.max(min)));
            }
            below = below.saturating_add(c);
        }
        Some(max)
    }

    /// Spearman's rank correlation of each input with the largest growth rate, from the joint
    /// counts with mid-ranks (grouped-data Spearman: the strata and bins make ties; 100 strata
    /// and 2.3 % bins move rho by far less than its sampling error). `None` when a variable has
    /// a single value.
    pub fn rank_correlations(&self) -> Vec<Option<f64>> {
        let n = self.samples as f64;
        // Mid-rank of every growth bin from the marginal counts.
        let mut grank = BTreeMap::new();
        let mut below = 0u64;
        for (&k, &c) in &self.growth {
            grank.insert(k, below as f64 + (c as f64 + 1.0) / 2.0);
            below = below.saturating_add(c);
        }
        self.joint
            .iter()
            .map(|cells| {
                let mut xcount = BTreeMap::new();
                for (&key, &c) in cells {
                    let n = xcount.entry(split_key(key).0).or_insert(0u64);
                    *n = n.saturating_add(c);
                }
                let mut xrank = BTreeMap::new();
                let mut below = 0u64;
                for (&s, &c) in &xcount {
                    xrank.insert(s, below as f64 + (c as f64 + 1.0) / 2.0);
                    below = below.saturating_add(c);
                }
                let mean = (n + 1.0) / 2.0;
                let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
                for (&key, &c) in cells {
                    let (s, b) = split_key(key);
                    // A tally that passed `check` has every joint bin in the growth marginal;
                    // one that did not gives no correlation instead of a panic.
                    let (Some(x), Some(y)) = (xrank.get(&s), grank.get(&b)) else {
                        return None;
                    };
                    let dx = x - mean;
                    let dy = y - mean;
                    let w = c as f64;
                    sxy += w * dx * dy;
                    sxx += w * dx * dx;
                    syy += w * dy * dy;
                }
                (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
            })
            .collect()
    }

    /// First-order (Saltelli 2010) and total (Jansen 1999) Sobol indices of the squeal indicator,
    /// per input; `None` without Sobol samples or when the indicator never varies.
    pub fn sobol_indices(&self) -> Option<Vec<SobolIndex>> {
        let s = &self.sobol;
        if s.n == 0 {
            return None;
        }
        let n = s.n as f64;
        // Variance of the 0/1 indicator from both base matrices.
        let p = (s.sum_a as f64 + s.sum_b as f64) / (2.0 * n);
        let var = p * (1.0 - p);
        if var <= 0.0 {
            return None;
        }
        Some(
            s.first
                .iter()
                .zip(&s.total)
                .map(|(&f, &t)| SobolIndex {
                    first: f as f64 / n / var,
                    total: t as f64 / (2.0 * n) / var,
                })
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_the_closed_form() {
        // 50 of 100: centre 0.5, half-width z sqrt(0.25/100 + z^2/40000) / (1 + z^2/100).
        let e = wilson(50, 100);
        let z = Z95;
        let half = z * (0.0025 + z * z / 40000.0).sqrt() / (1.0 + z * z / 100.0);
        assert!((e.lo - (0.5 - half)).abs() < 1e-15);
        assert!((e.hi - (0.5 + half)).abs() < 1e-15);
        let e = wilson(0, 10);
        assert_eq!(e.lo, 0.0);
        assert!(e.hi > 0.2);
    }

    #[test]
    fn growth_bins_order_and_contain_their_values() {
        for g in [-3e3, -1.0, -2e-6, 0.0, 5e-7, 1e-5, 0.37, 299.26, 5e5] {
            let k = growth_bin(g);
            let (lo, hi) = bin_range(k);
            assert!(lo <= g && g <= hi, "{g} in bin {k} = [{lo}, {hi})");
        }
        assert!(growth_bin(-2.0) < growth_bin(-1.0));
        assert!(growth_bin(1.0) < growth_bin(2.0));
    }

    #[test]
    fn bands_are_the_nominal_third_octaves() {
        assert_eq!(band_label(band_of(6487.0)), "6300");
        // The 12.5 kHz band starts at 1000 * 10^1.05 = 11220 Hz.
        assert_eq!(band_label(band_of(11250.0)), "12500");
        assert_eq!(band_label(band_of(11200.0)), "10000");
        assert_eq!(band_label(band_of(1000.0)), "1000");
        assert_eq!(band_label(band_of(31.5)), "31.5");
        let (lo, hi) = band_edges(band_of(8000.0));
        assert!(lo < 8000.0 && 8000.0 < hi);
    }

    #[test]
    fn quantiles_follow_the_sorted_values() {
        let mut t = Tally::new(vec!["x".into()]);
        for i in 0..1000u64 {
            t.add(&Contribution {
                index: i,
                units: vec![(i as f64 + 0.5) / 1000.0],
                max_growth: 1.0 + i as f64,
                squeals: true,
                families: vec![],
                nodal_diameters: vec![],
                bands: vec![],
                sobol: None,
                untrusted: false,
            });
        }
        let median = t.growth_quantile(0.5).unwrap();
        assert!((median - 500.0).abs() / 500.0 < 0.03, "{median}");
        // Input rank equals output rank: rho = 1 up to the grouping.
        let rho = t.rank_correlations()[0].unwrap();
        assert!(rho > 0.99, "{rho}");
    }
}
