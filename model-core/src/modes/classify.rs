//! What a mode is: its `s`, frequency, growth, nodal diameters and travelling direction.

use crate::model::Layout;
use nalgebra::DVector;
use num_complex::Complex64;
use std::f64::consts::PI;

/// Growth rate (1/s) above which a mode counts as unstable.
pub const UNSTABLE_GROWTH: f64 = 1e-3;
/// Growth relative to `|s|` above which a mode counts as unstable (round-off is near 1e-16).
pub const UNSTABLE_RELATIVE: f64 = 1e-7;

/// `s` from `nu` (`K q = nu M q`, `s^2 = -nu`): `s = i sqrt(nu)` with the principal root, so
/// `Im s >= 0`; a real negative `nu` (divergence) gives `s = +sqrt(-nu)`.
pub fn s_from_nu(nu: Complex64) -> Complex64 {
    if nu.im == 0.0 && nu.re < 0.0 {
        Complex64::new((-nu.re).sqrt(), 0.0)
    } else {
        Complex64::i() * nu.sqrt()
    }
}

/// Whether `s` is a growing (squealing) vibration.
pub fn is_unstable(s: Complex64) -> bool {
    s.re > UNSTABLE_GROWTH && s.re > UNSTABLE_RELATIVE * s.norm()
}

/// The disc wave in a mode: dominant nodal-diameter count `k` and travelling direction `D`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DiscWave {
    /// `k` with the largest `|A_k|^2 + |B_k|^2`.
    pub nodal_diameters: usize,
    /// `-2 Im(A conj B) / (|A|^2 + |B|^2)`: `+1` forward (with the rotation), `-1` backward, 0 standing.
    pub direction: f64,
    /// Share of the mode's disc energy norm `sum |A|^2 + |B|^2` in that `k`.
    pub share: f64,
}

/// The disc wave of a mode shape `q`, if the model has a disc and the mode moves it.
pub fn disc_wave(layout: &Layout, q: &DVector<Complex64>) -> Option<DiscWave> {
    let disc = layout.disc()?;
    let mut best = (
        0usize,
        0.0f64,
        Complex64::new(0.0, 0.0),
        Complex64::new(0.0, 0.0),
    );
    let mut total = 0.0;
    for k in 0..disc.len / 2 {
        let a = q[disc.offset + 2 * k];
        let b = q[disc.offset + 2 * k + 1];
        let e = a.norm_sqr() + b.norm_sqr();
        total += e;
        if e > best.1 {
            best = (k + 1, e, a, b);
        }
    }
    let (k, e, a, b) = best;
    (e > 0.0).then(|| DiscWave {
        nodal_diameters: k,
        // `+ 0.0`: a standing wave's `-0.0` prints as `0`.
        direction: -2.0 * (a * b.conj()).im / e + 0.0,
        share: e / total,
    })
}

/// Frequency in Hz of `s`.
pub fn frequency_hz(s: Complex64) -> f64 {
    s.im / (2.0 * PI)
}

/// Sort order of every mode list: by frequency (`Im s`), then by decreasing growth (`Re s`), so
/// the growing member of a flutter pair comes first.
pub fn by_frequency(a: &Complex64, b: &Complex64) -> std::cmp::Ordering {
    a.im.total_cmp(&b.im).then(b.re.total_cmp(&a.re))
}

/// For each of `ours`, the index of a distinct entry of `theirs`, closest pairs first (lists of
/// modes are compared by nearest match, never by position: a flutter pair shares a frequency).
pub fn nearest_assignment(ours: &[Complex64], theirs: &[Complex64]) -> Vec<usize> {
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(ours.len() * theirs.len());
    for (i, a) in ours.iter().enumerate() {
        for (j, b) in theirs.iter().enumerate() {
            pairs.push(((a - b).norm(), i, j));
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
    let mut out = vec![usize::MAX; ours.len()];
    let mut taken = vec![false; theirs.len()];
    for (_, i, j) in pairs {
        if out[i] == usize::MAX && !taken[j] {
            out[i] = j;
            taken[j] = true;
        }
    }
    out
}
