//! Complex modes of a model (docs/model.md, eigenproblem): eigenvalues `s`, frequencies, growth,
//! disc waves.
//!
//! One entry point per question, each dispatching on [`Model::damping_parts`]: `None` runs the
//! undamped `n`-size road ([`solve`], [`eigenvalues`]), `Some` the first-order `2n` road (the
//! private `damped` stage). Both start from one standard form (the finite checks and the mass
//! scaling, written once) and end in the bounded real Schur iteration (`schur`, a port of
//! LAPACK's `dlahqr`), so every solve terminates; a solve that cannot be trusted is a
//! [`SolveError`]. Every eigenvalue carries its error bound and [`ModeClass`].
//! - [`complex_modes`]: every mode with its shape, classified;
//! - [`eigenvalues_of`]: values only (what sweeps and maps solve at each point);
//! - [`solve_model`]: `s` with right and/or left vectors (sensitivities);
//! - [`aligned_vectors`]: right vectors lined up with a list of `s` from [`eigenvalues_of`];
//! - `vectors::Vectors::solve`: `s` with every residual checked, and the vector of any mode
//!   on request (what propensity solves per sample).

pub(crate) mod certify;
pub(crate) mod classify;
pub(crate) mod contrast;
pub(crate) mod damped;
pub(crate) mod eigen;
pub(crate) mod error;
mod labels;
#[cfg(feature = "serde")]
mod record;
pub(crate) mod schur;
pub(crate) mod standard;
pub(crate) mod vectors;

pub use certify::ModeClass;
pub use classify::{by_frequency, frequency_hz, is_unstable, DiscWave};
pub use eigen::{eigenvalues, solve, EigenSolution, Magnitudes, SolveError, Want};

pub(crate) use certify::Problem;
pub(crate) use classify::{disc_wave, nearest_assignment};
pub(crate) use damped::{damped_eigenvalues, solve_damped};
pub(crate) use standard::StandardForm;

use crate::model::{Layout, Model};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::fmt;

/// One complex mode `s = sigma + i omega` with its shape and its certificate: the one record of
/// a mode (tables, JSON and CSV are views of it).
#[derive(Clone, Debug)]
pub struct ComplexMode {
    /// 1-based position in frequency order among the modes of the solve that found it.
    pub index: usize,
    /// Eigenvalue `s`, 1/s.
    pub s: Complex64,
    /// `Im s / 2 pi`, Hz.
    pub frequency_hz: f64,
    /// `Re s`, 1/s: positive means a growing vibration.
    pub growth_rate: f64,
    /// `-Re s / |s|` (negative for a growing mode; `0`, never `-0`, for a neutral one).
    pub damping_ratio: f64,
    /// Whether the mode squeals: `class == ModeClass::Unstable`.
    pub unstable: bool,
    /// Unstable, stable, or unresolved by [`ComplexMode::error_bound`] ([`ModeClass::of`]).
    pub class: ModeClass,
    /// First-order bound on the error of `s`, 1/s (condition number times backward error); infinite when the eigenvalue is defective.
    pub error_bound: f64,
    /// The disc wave, when the model has a disc.
    pub wave: Option<DiscWave>,
    /// Undamped: `||K q + s^2 M q|| / (||K||_F ||q||)` ([`eigen::residual`]); damped: the
    /// backward error of [`damped::damped_residuals`]. At most [`eigen::TRUSTED_RESIDUAL`].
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
            let dir = match wave_name(w.direction) {
                "standing" => "standing",
                "forward" => "forward wave",
                _ => "backward wave",
            };
            write!(
                f,
                ", {} nodal diameters, {dir} (D = {:+.2})",
                w.nodal_diameters, w.direction
            )?;
        }
        match self.class {
            ModeClass::Unstable => write!(f, ", UNSTABLE")?,
            ModeClass::Unresolved => {
                write!(f, ", UNRESOLVED (error bound {:.1e} 1/s)", self.error_bound)?
            }
            ModeClass::Stable => {}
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

    /// The modes whose growth rate the error bound cannot sign ([`ModeClass::Unresolved`]).
    pub fn unresolved(&self) -> impl Iterator<Item = &ComplexMode> {
        self.modes
            .iter()
            .filter(|m| m.class == ModeClass::Unresolved)
    }

    /// Largest error bound of any mode, 1/s.
    pub fn max_error_bound(&self) -> f64 {
        self.modes.iter().map(|m| m.error_bound).fold(0.0, f64::max)
    }

    /// Largest residual of any mode.
    pub fn max_residual(&self) -> f64 {
        self.modes.iter().map(|m| m.residual).fold(0.0, f64::max)
    }

    /// Index of the mode nearest `hz` in frequency; of a flutter pair at that frequency (two modes
    /// within 1e-6 relative), the growing one, since that is the one a user asking for it means.
    /// `None` when there are no modes or `hz` is not finite.
    pub fn nearest(&self, hz: f64) -> Option<usize> {
        if !hz.is_finite() {
            return None;
        }
        let m = &self.modes;
        let best = (0..m.len()).min_by(|&a, &b| {
            (m[a].frequency_hz - hz)
                .abs()
                .total_cmp(&(m[b].frequency_hz - hz).abs())
        })?;
        let f = m[best].frequency_hz;
        (0..m.len())
            .filter(|&i| (m[i].frequency_hz - f).abs() <= 1e-6 * f.abs().max(1.0))
            .max_by(|&a, &b| m[a].growth_rate.total_cmp(&m[b].growth_rate))
    }
}

/// The name of a disc wave by its travelling direction `D`: `forward` (D > 0.5), `backward`
/// (D < -0.5) or `standing` (|D| <= 0.5).
pub fn wave_name(direction: f64) -> &'static str {
    if direction > 0.5 {
        "forward"
    } else if direction < -0.5 {
        "backward"
    } else {
        "standing"
    }
}

/// Complex modes of a model, with vectors and error bounds (damped when the model declares
/// damping); a model whose stiffness contrast double precision cannot resolve is refused
/// ([`contrast::check`]).
pub fn complex_modes(model: &dyn Model) -> Result<Modes, SolveError> {
    contrast::check(model)?;
    let (m, k, d) = (model.mass(), model.stiffness(), model.damping_parts());
    let sol = match &d {
        None => solve(&m, &k, Want::BOTH),
        Some(d) => solve_damped(&m, &k, d, Want::BOTH),
    }
    .map_err(|e| e.with_labels(&model.dof_labels()))?;
    Ok(classified(
        sol,
        &Problem::new(&m, &k, d.as_ref()),
        &model.layout(),
    ))
}

/// `s` of every mode of a model with the vectors asked for (damped when it declares damping).
pub fn solve_model<M: Model + ?Sized>(model: &M, want: Want) -> Result<EigenSolution, SolveError> {
    contrast::check(model)?;
    let (m, k) = (model.mass(), model.stiffness());
    match model.damping_parts() {
        None => solve(&m, &k, want),
        Some(d) => solve_damped(&m, &k, &d, want),
    }
    .map_err(|e| e.with_labels(&model.dof_labels()))
}

/// Eigenvalues `s` of a model (no vectors), sorted by [`by_frequency`]; damped when it declares
/// damping.
pub fn eigenvalues_of<M: Model + ?Sized>(model: &M) -> Result<Vec<Complex64>, SolveError> {
    contrast::check(model)?;
    let (m, k) = (model.mass(), model.stiffness());
    match model.damping_parts() {
        None => eigenvalues(&m, &k),
        Some(d) => damped_eigenvalues(&m, &k, &d),
    }
    .map_err(|e| e.with_labels(&model.dof_labels()))
}

/// Right vectors of a model (columns, unit 2-norm) in the order of `s` (a list from
/// [`eigenvalues_of`] on the same model): each of `s` takes the nearest eigenvalue of the vector
/// solve not yet taken (the two solves agree to round-off, not bit for bit).
pub fn aligned_vectors<M: Model + ?Sized>(
    model: &M,
    s: &[Complex64],
) -> Result<DMatrix<Complex64>, SolveError> {
    let sol = solve_model(model, Want::RIGHT)?;
    let right = sol.right.unwrap_or_else(|| DMatrix::zeros(model.ndof(), 0));
    let order = nearest_assignment(s, &sol.s);
    let mut out = DMatrix::zeros(right.nrows(), s.len());
    for (i, &j) in order.iter().enumerate() {
        if j < right.ncols() {
            out.set_column(i, &right.column(j));
        }
    }
    Ok(out)
}

/// Complex modes of `s^2 M q + K q = 0` (undamped), with vectors and error bounds, classified
/// on `layout`.
pub fn modes_of(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    layout: &Layout,
) -> Result<Modes, SolveError> {
    Ok(classified(
        solve(mass, stiffness, Want::BOTH)?,
        &Problem::new(mass, stiffness, None),
        layout,
    ))
}

/// Complex modes of `s^2 M q + s C q + (K + i K_imag) q = 0` with the damping of `damping`
/// (undamped, [`modes_of`], when `None`): the solve of [`complex_modes`] on matrices a study
/// changed (the mechanism split removes stiffness parts, never the damping).
pub fn modes_of_damped(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    damping: Option<&crate::model::DampingParts>,
    layout: &Layout,
) -> Result<Modes, SolveError> {
    match damping {
        None => modes_of(mass, stiffness, layout),
        Some(d) => Ok(classified(
            solve_damped(mass, stiffness, d, Want::BOTH)?,
            &Problem::new(mass, stiffness, Some(d)),
            layout,
        )),
    }
}

/// The modes of a solution with right and left vectors (already sorted by [`by_frequency`]),
/// certified against `problem`.
fn classified(sol: EigenSolution, problem: &Problem<'_>, layout: &Layout) -> Modes {
    let right = sol.right.unwrap_or_else(|| DMatrix::zeros(0, 0));
    let bounds = match &sol.left {
        Some(left) => problem.bounds(&sol.s, &right, left),
        None => vec![f64::INFINITY; sol.s.len()],
    };
    let modes = sol
        .s
        .iter()
        .enumerate()
        .map(|(j, &s)| {
            let q = right.column(j).into_owned();
            let class = ModeClass::of(s, bounds[j]);
            ComplexMode {
                index: j + 1,
                s,
                frequency_hz: classify::frequency_hz(s),
                growth_rate: s.re,
                // `+ 0.0` turns the `-0.0` of a neutral mode (`-(+0) / |s|`) into `0`.
                damping_ratio: if s.norm() > 0.0 {
                    -s.re / s.norm() + 0.0
                } else {
                    0.0
                },
                unstable: class == ModeClass::Unstable,
                class,
                error_bound: bounds[j],
                wave: disc_wave(layout, &q),
                residual: sol.residuals[j],
                vector: q,
            }
        })
        .collect();
    Modes { modes }
}
