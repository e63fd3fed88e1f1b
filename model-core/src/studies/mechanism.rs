//! Mechanism split (paper section 3.3, eq. 15): the modes with the follower forces `K_FF` or
//! the lining-deformation moments `K_LD` removed, and how large the two parts are.

use super::StudyError;
use crate::model::Model;
use crate::modes::{modes_of_damped, Modes};
use nalgebra::DMatrix;

/// Entrywise comparison of `K_FF` with `K_LD` over the entries where both are non-zero.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct EntryRatios {
    /// Entries compared (both parts non-zero).
    pub count: usize,
    /// Mean of `|K_FF[i,j]| / |K_LD[i,j]|` (the paper quotes 0.45 %).
    pub mean: f64,
    /// Median of the same ratio.
    pub median: f64,
    /// Largest ratio (the paper quotes 6.1 %).
    pub max: f64,
    /// `|K_FF|` at the largest-ratio entry over `max |K_LD|` (the paper quotes 1.01e-7).
    pub max_entry_vs_largest_ld: f64,
    /// Where the largest ratio sits (row, column).
    pub max_at: (usize, usize),
    /// Entries where `K_FF` is non-zero and `K_LD` is zero.
    pub ff_only: usize,
}

/// The result of [`mechanism_split`].
#[derive(Clone, Debug)]
pub struct MechanismSplit {
    /// Modes of the full model `K0 + K_FF + K_LD`.
    pub full: Modes,
    /// Modes with `K_FF` removed (`K0 + K_LD`).
    pub without_follower_force: Modes,
    /// Modes with `K_LD` removed (`K0 + K_FF`).
    pub without_lining_deformation: Modes,
    /// Frobenius norm of `K0`.
    pub norm_k0: f64,
    /// Frobenius norm of `K_FF`.
    pub norm_ff: f64,
    /// Frobenius norm of `K_LD`.
    pub norm_ld: f64,
    /// `||K_FF||_F / ||K_LD||_F` (paper eq. 15).
    pub norm_ratio: f64,
    /// Entrywise ratio statistics the paper quotes in section 3.3.
    pub entries: EntryRatios,
}

/// Solves the model with each friction mechanism removed and compares the two parts.
///
/// ```
/// use model_core::{brakes, RuntimeModel};
/// use model_core::studies::mechanism_split;
/// let split = mechanism_split(&RuntimeModel::new(&brakes::calibrated()).unwrap()).unwrap();
/// assert!((split.norm_ratio / 1.18625e-4 - 1.0).abs() < 1e-3); // docs/model.md section 7, eq. 15
/// assert_eq!(split.without_lining_deformation.unstable().count(), 0);
/// ```
pub fn mechanism_split<M: Model + ?Sized>(model: &M) -> Result<MechanismSplit, StudyError> {
    let mass = model.mass();
    let p = model.stiffness_parts();
    let layout = model.layout();
    // The damping stays in all three solves: it is the model's, not a friction mechanism, and
    // "all terms" must be the modes `analyze` finds (the solve of `complex_modes`).
    let damping = model.damping_parts();
    let solve = |k: &DMatrix<f64>| modes_of_damped(&mass, k, damping.as_ref(), &layout);
    let full = solve(&p.total())?;
    let without_follower_force = solve(&(&p.k0 + &p.kld))?;
    let without_lining_deformation = solve(&(&p.k0 + &p.kff))?;
    let (norm_ff, norm_ld) = (frobenius(&p.kff), frobenius(&p.kld));
    Ok(MechanismSplit {
        full,
        without_follower_force,
        without_lining_deformation,
        norm_k0: frobenius(&p.k0),
        norm_ff,
        norm_ld,
        norm_ratio: if norm_ld > 0.0 {
            norm_ff / norm_ld
        } else {
            f64::INFINITY
        },
        entries: entry_ratios(&p.kff, &p.kld),
    })
}

/// The Frobenius norm, summed over entries scaled by the largest one so that entries near
/// `1e154` (whose squares overflow) still give a finite norm (up to `sqrt(n^2)` times `f64::MAX`).
pub fn frobenius(m: &DMatrix<f64>) -> f64 {
    let scale = m.amax();
    if scale == 0.0 || !scale.is_finite() {
        return m.norm();
    }
    scale * m.iter().map(|x| (x / scale).powi(2)).sum::<f64>().sqrt()
}

/// Entrywise `|ff| / |ld|` statistics over the entries where both are non-zero.
pub fn entry_ratios(ff: &DMatrix<f64>, ld: &DMatrix<f64>) -> EntryRatios {
    let largest_ld = ld.amax();
    let mut ratios = Vec::new();
    let mut best = (0.0f64, (0, 0), 0.0f64);
    let mut ff_only = 0;
    for j in 0..ff.ncols() {
        for i in 0..ff.nrows() {
            let (a, b) = (ff[(i, j)].abs(), ld[(i, j)].abs());
            if a == 0.0 {
                continue;
            }
            if b == 0.0 {
                ff_only += 1;
                continue;
            }
            let r = a / b;
            ratios.push(r);
            if r > best.0 {
                best = (r, (i, j), a);
            }
        }
    }
    let count = ratios.len();
    let mean = if count > 0 {
        ratios.iter().sum::<f64>() / count as f64
    } else {
        0.0
    };
    ratios.sort_by(f64::total_cmp);
    let median = match count {
        0 => 0.0,
        n if n % 2 == 1 => ratios[n / 2],
        n => 0.5 * (ratios[n / 2 - 1] + ratios[n / 2]),
    };
    EntryRatios {
        count,
        mean,
        median,
        max: best.0,
        max_entry_vs_largest_ld: if largest_ld > 0.0 {
            best.2 / largest_ld
        } else {
            0.0
        },
        max_at: best.1,
        ff_only,
    }
}
