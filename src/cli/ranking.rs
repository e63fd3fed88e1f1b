//! The ranking of the runtime coefficients by their effect on a mode's growth rate
//! (`p d(Re s)/dp`), shared by `squeal sensitivity` and `squeal report`.

use model_core::modes::ComplexMode;
use model_core::studies::Sensitivity;
use serde::Serialize;
use std::f64::consts::TAU;

/// One coefficient's effect on one mode.
#[derive(Clone, Debug, Serialize)]
pub struct Effect {
    /// Coefficient name.
    pub coefficient: String,
    /// Its value.
    pub value: f64,
    /// `p d(Re s)/dp`: growth-rate change per unit relative change of `p`, 1/s.
    pub growth_per_relative: f64,
    /// `p d(f)/dp`: frequency change per unit relative change of `p`, Hz.
    pub frequency_per_relative: f64,
    /// `|p ds/dp| / |s|` (null for a mode with `s = 0`).
    pub relative: Option<f64>,
    /// Rank by `|p d(f)/dp|`, 1 = largest.
    pub frequency_rank: usize,
    /// First-order relative change of `p` that brings the growth rate to zero (null: no effect).
    pub to_stabilize: Option<f64>,
}

/// A mode and its effects ranked by `|p d(Re s)/dp|`.
#[derive(Clone, Debug, Serialize)]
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
pub fn rank(sens: &Sensitivity, i: usize, m: &ComplexMode) -> ModeSensitivity {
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
