//! Whether a tally is one a run can give: the check a shard passes before it is merged, and the
//! share of untrusted samples a run may have.
//!
//! A shard file is input like any other: a count edited by hand, a key renamed, or a sum near
//! `2^64` must be refused with the field named, not turn into a probability above 1 or a band
//! at 8e102 Hz. Every rule below is an invariant of [`Tally::add`] and [`Tally::merge`], so a
//! tally a run wrote always passes.

use super::tally::{
    band_label, growth_bin, split_key, Tally, BAND_MAX, BAND_MIN, INPUT_BINS, MAX_BIN,
    MAX_UNTRUSTED_PERCENT,
};
use crate::modes::eigen::TRUSTED_RESIDUAL;
use std::collections::BTreeMap;

/// The waves a family key names (see `wave_label` in the parent module).
const WAVES: [&str; 3] = ["forward", "backward", "standing"];

/// `field = value exceeds limit_name = limit`.
fn exceeds(field: &str, value: impl std::fmt::Display, limit: &str, limit_value: u64) -> String {
    format!("{field} = {value} exceeds {limit} = {limit_value}")
}

/// The sum of `values`, or an error naming `field` when it passes `u64`.
fn sum<'a>(values: impl IntoIterator<Item = &'a u64>, field: &str) -> Result<u64, String> {
    values.into_iter().try_fold(0u64, |a, &b| {
        a.checked_add(b)
            .ok_or_else(|| format!("{field}: the counts add up past 2^64 - 1"))
    })
}

/// Nodal diameters of a family key (`8 forward`), `None` for `-` (no disc wave); an error for
/// anything else.
fn family_nd(key: &str) -> Result<Option<u32>, String> {
    if key == "-" {
        return Ok(None);
    }
    let bad = || format!("tally.families has key `{key}`, not a mode family (`8 forward` or `-`)");
    let (k, wave) = key.split_once(' ').ok_or_else(bad)?;
    let k: u32 = k.parse().map_err(|_| bad())?;
    if !WAVES.contains(&wave) {
        return Err(bad());
    }
    Ok(Some(k))
}

impl Tally {
    /// Checks that this tally is one a run of these inputs can give over samples inside
    /// `within` (`[start, end)`, the shard's slice) with Sobol base samples `0..sobol_samples`:
    /// the ranges cover exactly the samples counted, every count is within the samples that can
    /// hold it, every key is one the design gives, and the marginals agree. The error names the
    /// field and the value.
    pub fn check(&self, within: [u64; 2], sobol_samples: u64) -> Result<(), String> {
        let d = self.inputs.len();
        if self.joint.len() != d || self.sobol.first.len() != d || self.sobol.total.len() != d {
            return Err(format!(
                "tally.joint, tally.sobol.first and tally.sobol.total need one entry per input \
                 ({d}); they have {}, {} and {}",
                self.joint.len(),
                self.sobol.first.len(),
                self.sobol.total.len()
            ));
        }
        self.check_ranges(within)?;
        self.check_squeal_counts()?;
        self.check_growth()?;
        self.check_sobol(sobol_samples)
    }

    /// The ranges: sorted, disjoint, inside `within`, and as many samples as counted.
    fn check_ranges(&self, within: [u64; 2]) -> Result<(), String> {
        let mut covered = 0u64;
        for (i, r) in self.ranges.iter().enumerate() {
            let [a, b] = *r;
            if a >= b {
                return Err(format!("tally.ranges[{i}] = {a}..{b} is empty"));
            }
            if a < within[0] || b > within[1] {
                return Err(format!(
                    "tally.ranges[{i}] = {a}..{b} lies outside the shard's samples {}..{} \
                     (run.options.range)",
                    within[0], within[1]
                ));
            }
            if i > 0 && a < self.ranges[i - 1][1] {
                return Err(format!(
                    "tally.ranges[{i}] = {a}..{b} overlaps or precedes tally.ranges[{}]",
                    i - 1
                ));
            }
            // Disjoint and inside `within`: the sum cannot pass `u64`.
            covered += b - a;
        }
        if self.samples.checked_add(self.untrusted) != Some(covered) {
            return Err(format!(
                "tally.samples = {} plus tally.untrusted = {} is not the {covered} samples of \
                 tally.ranges",
                self.samples, self.untrusted
            ));
        }
        Ok(())
    }

    /// Squealing samples, families, nodal diameters and bands: each at most `squeal`, keys
    /// that the design gives, and every squealing sample in some family and some band.
    fn check_squeal_counts(&self) -> Result<(), String> {
        if self.squeal > self.samples {
            return Err(exceeds(
                "tally.squeal",
                self.squeal,
                "tally.samples",
                self.samples,
            ));
        }
        let within_squeal = |field: String, c: u64| -> Result<(), String> {
            if c == 0 {
                return Err(format!("{field} = 0: only squealing entries are listed"));
            }
            if c > self.squeal {
                return Err(exceeds(&field, c, "tally.squeal", self.squeal));
            }
            Ok(())
        };
        // Largest family count per nodal-diameter count, and their sum.
        let mut by_nd: BTreeMap<u32, (u64, u64)> = BTreeMap::new();
        for (key, &c) in &self.families {
            let nd = family_nd(key)?;
            within_squeal(format!("tally.families[\"{key}\"]"), c)?;
            if let Some(k) = nd {
                let e = by_nd.entry(k).or_default();
                e.0 = e.0.max(c);
                e.1 = e.1.saturating_add(c);
            }
        }
        if sum(self.families.values(), "tally.families")? < self.squeal {
            return Err(format!(
                "tally.families count fewer squealing samples than tally.squeal = {}",
                self.squeal
            ));
        }
        for (&k, &c) in &self.nodal_diameters {
            let field = format!("tally.nodal_diameters[\"{k}\"]");
            within_squeal(field.clone(), c)?;
            let (largest, total) = by_nd.get(&k).copied().unwrap_or_default();
            // A sample squealing with k diameters has some family of k diameters, and each
            // family of k diameters squeals in a sample counted here.
            if c < largest || c > total {
                return Err(format!(
                    "{field} = {c} disagrees with the families of {k} nodal diameters in \
                     tally.families ({largest} to {total} samples)"
                ));
            }
        }
        if let Some(k) = by_nd.keys().find(|k| !self.nodal_diameters.contains_key(k)) {
            return Err(format!(
                "tally.families has a family of {k} nodal diameters that tally.nodal_diameters lacks"
            ));
        }
        for (&b, &c) in &self.bands {
            if !(BAND_MIN..=BAND_MAX).contains(&b) {
                return Err(format!(
                    "tally.bands has key \"{b}\", not a third-octave band ({BAND_MIN} to \
                     {BAND_MAX})"
                ));
            }
            within_squeal(format!("tally.bands[\"{b}\"] ({} Hz)", band_label(b)), c)?;
        }
        if sum(self.bands.values(), "tally.bands")? < self.squeal {
            return Err(format!(
                "tally.bands count fewer squealing samples than tally.squeal = {}",
                self.squeal
            ));
        }
        Ok(())
    }

    /// The growth histogram sums to the samples, its extremes fall in its end bins, and each
    /// input's joint counts have it as their growth marginal.
    fn check_growth(&self) -> Result<(), String> {
        for (&k, &c) in &self.growth {
            if !(-MAX_BIN..=MAX_BIN).contains(&k) {
                return Err(format!(
                    "tally.growth has bin \"{k}\", outside -{MAX_BIN} to {MAX_BIN}"
                ));
            }
            if c == 0 {
                return Err(format!(
                    "tally.growth[\"{k}\"] = 0: only filled bins are listed"
                ));
            }
        }
        let total = sum(self.growth.values(), "tally.growth")?;
        if total != self.samples {
            return Err(format!(
                "tally.growth counts {total} samples, not tally.samples = {}",
                self.samples
            ));
        }
        match (self.growth_min, self.growth_max) {
            (None, None) if self.samples == 0 => {}
            (Some(lo), Some(hi)) if self.samples > 0 => {
                let first = self.growth.keys().next().copied();
                let last = self.growth.keys().next_back().copied();
                if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                    return Err(format!(
                        "tally.growth_min = {lo:.3e} and tally.growth_max = {hi:.3e} are not \
                         finite numbers in order"
                    ));
                }
                if Some(growth_bin(lo)) != first || Some(growth_bin(hi)) != last {
                    return Err(format!(
                        "tally.growth_min = {lo:.3e} or tally.growth_max = {hi:.3e} is not in \
                         the first or last bin of tally.growth"
                    ));
                }
            }
            _ => {
                return Err(format!(
                    "tally.growth_min and tally.growth_max must be given exactly when \
                     tally.samples = {} > 0",
                    self.samples
                ))
            }
        }
        self.check_joint()
    }

    /// Each input's joint counts: keys in range, filled cells only, and the growth histogram as
    /// their growth marginal.
    fn check_joint(&self) -> Result<(), String> {
        for (j, cells) in self.joint.iter().enumerate() {
            let mut marginal: BTreeMap<i32, u64> = BTreeMap::new();
            for (&key, &c) in cells {
                let (stratum, bin) = split_key(key);
                if key < 0 || stratum >= INPUT_BINS || !(-MAX_BIN..=MAX_BIN).contains(&bin) {
                    return Err(format!(
                        "tally.joint[{j}] has key \"{key}\", not stratum * 10000 + bin + 5000 \
                         with a stratum below {INPUT_BINS} and a bin within +-{MAX_BIN}"
                    ));
                }
                if c == 0 {
                    return Err(format!(
                        "tally.joint[{j}][\"{key}\"] = 0: only filled cells are listed"
                    ));
                }
                let m = marginal.entry(bin).or_default();
                *m = m
                    .checked_add(c)
                    .ok_or_else(|| format!("tally.joint[{j}]: the counts add up past 2^64 - 1"))?;
            }
            if let Some((&bin, &c)) = marginal
                .iter()
                .find(|(bin, c)| self.growth.get(bin) != Some(c))
            {
                return Err(format!(
                    "tally.joint[{j}] counts {c} samples in growth bin {bin}, tally.growth {}",
                    self.growth.get(&bin).copied().unwrap_or(0)
                ));
            }
            if let Some(bin) = self.growth.keys().find(|b| !marginal.contains_key(b)) {
                return Err(format!(
                    "tally.joint[{j}] has no sample in growth bin {bin}, which tally.growth has"
                ));
            }
        }
        Ok(())
    }

    /// The Sobol sums: base samples within the Sobol range counted, each sum within them.
    fn check_sobol(&self, sobol_samples: u64) -> Result<(), String> {
        let s = &self.sobol;
        // Sample indices below `sobol_samples` in the ranges: the base samples, trusted or not.
        let base: u64 = self
            .ranges
            .iter()
            .map(|r| r[1].min(sobol_samples).saturating_sub(r[0]))
            .sum();
        if s.n > base || s.n.saturating_add(self.untrusted) < base {
            return Err(format!(
                "tally.sobol.n = {} does not match the {base} Sobol base samples of tally.ranges \
                 (run.options.sobol_samples = {sobol_samples}, {} untrusted)",
                s.n, self.untrusted
            ));
        }
        if s.n > self.samples {
            return Err(exceeds("tally.sobol.n", s.n, "tally.samples", self.samples));
        }
        if s.sum_a > s.n.min(self.squeal) {
            return Err(exceeds(
                "tally.sobol.sum_a",
                s.sum_a,
                "its limit",
                s.n.min(self.squeal),
            ));
        }
        if s.sum_b > s.n {
            return Err(exceeds("tally.sobol.sum_b", s.sum_b, "tally.sobol.n", s.n));
        }
        for (j, (&f, &t)) in s.first.iter().zip(&s.total).enumerate() {
            // Each term of `first` is f(B) (f(A_B^j) - f(A)): -1, 0 or 1, and 0 when f(B) = 0.
            if f.unsigned_abs() > s.sum_b {
                return Err(exceeds(
                    &format!("|tally.sobol.first[{j}]|"),
                    f.unsigned_abs(),
                    "tally.sobol.sum_b",
                    s.sum_b,
                ));
            }
            if t > s.n {
                return Err(exceeds(
                    &format!("tally.sobol.total[{j}]"),
                    t,
                    "tally.sobol.n",
                    s.n,
                ));
            }
        }
        Ok(())
    }

    /// Whether the untrusted samples exceed [`MAX_UNTRUSTED_PERCENT`] % of `of` samples.
    pub fn untrusted_exceed(&self, of: u64) -> bool {
        self.untrusted as u128 * 100 > of as u128 * MAX_UNTRUSTED_PERCENT as u128
    }

    /// `Err` (how many of how many) when more than [`MAX_UNTRUSTED_PERCENT`] % of the samples
    /// counted cannot be trusted: the figures of the others would describe a biased subset.
    pub fn check_trust(&self) -> Result<(), String> {
        let all = self.samples as u128 + self.untrusted as u128;
        if self.untrusted_exceed(all.min(u64::MAX as u128) as u64) {
            return Err(format!(
                "{} of {all} samples cannot be trusted (a failed solve or a residual above \
                 {TRUSTED_RESIDUAL:e}),\nmore than the {MAX_UNTRUSTED_PERCENT} % allowed",
                self.untrusted
            ));
        }
        Ok(())
    }
}
