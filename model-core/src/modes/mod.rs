//! Complex modes of a model (MODEL.md 5): eigenvalues `s`, frequencies, growth, disc waves.

pub mod classify;
pub mod eigen;
pub mod fast;

pub use classify::{disc_wave, is_unstable, s_from_nu, DiscWave};
pub use eigen::{solve, EigenSolution, SolveError, Want};

use crate::model::{Layout, Model};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::fmt;

/// One complex mode `s = sigma + i omega` with its shape.
#[derive(Clone, Debug)]
pub struct ComplexMode {
    /// Eigenvalue `s`, 1/s.
    pub s: Complex64,
    /// `Im s / 2 pi`, Hz.
    pub frequency_hz: f64,
    /// `Re s`, 1/s: positive means a growing vibration.
    pub growth_rate: f64,
    /// `-Re s / |s|` (negative for a growing mode).
    pub damping_ratio: f64,
    /// Whether the mode squeals (MODEL.md 5 thresholds).
    pub unstable: bool,
    /// The disc wave, when the model has a disc.
    pub wave: Option<DiscWave>,
    /// `||K q + s^2 M q|| / (||K||_F ||q||)`.
    pub residual: f64,
    /// Mode shape `q` (unit 2-norm, largest entry real and positive).
    pub vector: DVector<Complex64>,
}

impl ComplexMode {
    /// Dominant nodal-diameter count of the disc wave.
    pub fn nodal_diameters(&self) -> Option<usize> {
        self.wave.map(|w| w.nodal_diameters)
    }

    /// Travelling direction `D` of the disc wave.
    pub fn direction(&self) -> Option<f64> {
        self.wave.map(|w| w.direction)
    }
}

impl fmt::Display for ComplexMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{:.1} Hz, growth {:+.3} 1/s",
            self.frequency_hz, self.growth_rate
        )?;
        if let Some(w) = self.wave {
            let dir = if w.direction > 0.5 {
                "forward wave"
            } else if w.direction < -0.5 {
                "backward wave"
            } else {
                "standing"
            };
            write!(
                f,
                ", {} nodal diameters, {dir} (D = {:+.2})",
                w.nodal_diameters, w.direction
            )?;
        }
        if self.unstable {
            write!(f, ", UNSTABLE")?;
        }
        Ok(())
    }
}

/// Every mode of a model, sorted by frequency.
#[derive(Clone, Debug)]
pub struct Modes {
    /// Modes by increasing frequency.
    pub modes: Vec<ComplexMode>,
}

impl Modes {
    /// The unstable (squealing) modes, by frequency.
    pub fn unstable(&self) -> impl Iterator<Item = &ComplexMode> {
        self.modes.iter().filter(|m| m.unstable)
    }

    /// Largest residual of any mode.
    pub fn max_residual(&self) -> f64 {
        self.modes.iter().map(|m| m.residual).fold(0.0, f64::max)
    }
}

/// Complex modes of a model, with vectors.
pub fn complex_modes(model: &dyn Model) -> Result<Modes, SolveError> {
    modes_of(&model.mass(), &model.stiffness(), &model.layout())
}

/// Complex modes of `s^2 M q + K q = 0`, with vectors, classified on `layout`.
pub fn modes_of(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    layout: &Layout,
) -> Result<Modes, SolveError> {
    let sol = solve(
        mass,
        stiffness,
        Want {
            right: true,
            left: false,
        },
    )?;
    let right = sol.right.expect("asked for");
    let residuals = eigen::residuals(mass, stiffness, &sol.nu, &right);
    let mut modes: Vec<ComplexMode> = sol
        .nu
        .iter()
        .enumerate()
        .map(|(j, &nu)| {
            let q = right.column(j).into_owned();
            let s = s_from_nu(nu);
            ComplexMode {
                s,
                frequency_hz: classify::frequency_hz(s),
                growth_rate: s.re,
                damping_ratio: if s.norm() > 0.0 {
                    -s.re / s.norm()
                } else {
                    0.0
                },
                unstable: is_unstable(s),
                wave: disc_wave(layout, &q),
                residual: residuals[j],
                vector: q,
            }
        })
        .collect();
    modes.sort_by(|a, b| {
        a.frequency_hz
            .total_cmp(&b.frequency_hz)
            .then(b.growth_rate.total_cmp(&a.growth_rate))
    });
    Ok(Modes { modes })
}

/// Eigenvalues `s` only (no vectors: cheaper), sorted by frequency.
pub fn eigenvalues(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
) -> Result<Vec<Complex64>, SolveError> {
    let sol = solve(mass, stiffness, Want::default())?;
    let mut s: Vec<Complex64> = sol.nu.into_iter().map(s_from_nu).collect();
    s.sort_by(|a, b| a.im.total_cmp(&b.im).then(b.re.total_cmp(&a.re)));
    Ok(s)
}
