//! Deflection shapes of every body over one cycle (paper Fig. 7), reconstructed from the test
//! functions, and a trust flag for modes near the top of what the basis can represent.
//!
//! **Shapes**: `w_b(x, t) = Re[sum_j q_j phi_j(x) e^{i omega t}]` on each body's own span (disc
//! `[-L/2, L/2]`, pad `[c - l/2, c + l/2]`, pitching rigid body `[c - Lp/2, c + Lp/2]`, a
//! translating one at `c`), at `phases` instants `omega t = 2 pi k / phases`; the growth
//! factor `e^{sigma t}` is left out and `q` keeps its unit 2-norm, so shapes of one mode are
//! comparable across bodies.
//!
//! **Trust**: each distributed body's *ceiling* is the frequency of its highest test function
//! on its own, `sqrt(K0[j,j] / M[j,j]) / 2 pi` for its last dof `j` (the disc's highest
//! nodal-diameter pair, the pad's highest free-free function, both with their lining and
//! springs). A mode is *not trusted* when it is within [`TRUST_MARGIN`] of the ceiling (at or
//! above `TRUST_MARGIN x ceiling`) of any body holding at least [`TRUST_SHARE`] of its kinetic
//! energy norm `sum M[j,j] |q_j|^2`, or when its disc wave's dominant nodal-diameter count is
//! the highest in the disc basis (its neighbour `k + 1`, which friction couples it to, is
//! missing).

use super::StudyError;
use crate::basis::Basis;
use crate::check::check_with;
use crate::check::CheckOptions;
use crate::model::{BodyTag, Model};
use crate::modes::ComplexMode;
use std::f64::consts::PI;

/// A mode above this fraction of a body's ceiling is not trusted.
pub const TRUST_MARGIN: f64 = 0.8;
/// Bodies holding at least this share of a mode's kinetic energy norm set its trust.
pub const TRUST_SHARE: f64 = 0.1;

/// One body's deflection over a cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyShape {
    /// Body name.
    pub body: String,
    /// Positions, m.
    pub x: Vec<f64>,
    /// `w[k][i]`: deflection at phase `k` and position `x[i]`.
    pub w: Vec<Vec<f64>>,
}

/// Every body's deflection over one cycle of a mode.
#[derive(Clone, Debug, PartialEq)]
pub struct DeflectionShape {
    /// Frequency of the mode, Hz.
    pub frequency_hz: f64,
    /// Phases `omega t`, rad.
    pub phases: Vec<f64>,
    /// One entry per body, in dof order.
    pub bodies: Vec<BodyShape>,
}

/// The deflection of every body of `model` in `mode` at `points` positions per distributed
/// body and `phases` instants over one cycle.
///
/// ```
/// use model_core::{brakes, RuntimeModel};
/// use model_core::modes::complex_modes;
/// use model_core::studies::deflection_shapes;
/// let brake = RuntimeModel::new(&brakes::calibrated()).unwrap();
/// let modes = complex_modes(&brake).unwrap();
/// let squeal = modes.unstable().next().unwrap();
/// let shape = deflection_shapes(&brake, squeal, 101, 8).unwrap();
/// assert_eq!(shape.bodies[0].body, "disc");
/// assert_eq!(shape.bodies[0].w.len(), 8);
/// ```
pub fn deflection_shapes<M: Model>(
    model: &M,
    mode: &ComplexMode,
    points: usize,
    phases: usize,
) -> Result<DeflectionShape, StudyError> {
    let spec = model.spec().ok_or_else(|| {
        StudyError::Invalid(
            "deflection shapes need the bodies' test functions; this model is given as matrices and has none".into(),
        )
    })?;
    let checked = check_with(
        &spec,
        CheckOptions {
            require_held: false,
        },
    )?;
    if mode.vector.len() != checked.ndof() {
        return Err(StudyError::Invalid(format!(
            "mode has {} entries, the model {} dofs",
            mode.vector.len(),
            checked.ndof()
        )));
    }
    let points = points.max(2);
    let phase: Vec<f64> = (0..phases)
        .map(|k| 2.0 * PI * k as f64 / phases as f64)
        .collect();
    let bodies = checked
        .bodies()
        .iter()
        .map(|b| {
            let (lo, hi) = match &b.basis {
                Basis::Cyclic(c) => (-c.length / 2.0, c.length / 2.0),
                Basis::FreeFree(f) => (f.centre - f.length / 2.0, f.centre + f.length / 2.0),
                Basis::Rigid(r) => match r.pitch_length {
                    Some(lp) => (r.centre - lp / 2.0, r.centre + lp / 2.0),
                    None => (r.centre, r.centre),
                },
            };
            let n = if lo == hi { 1 } else { points };
            let x: Vec<f64> = (0..n)
                .map(|i| {
                    if n == 1 {
                        lo
                    } else {
                        lo + (hi - lo) * i as f64 / (n - 1) as f64
                    }
                })
                .collect();
            // Complex amplitude at each x, then its real part at each phase.
            let amp: Vec<num_complex::Complex64> = x
                .iter()
                .map(|&xi| {
                    (0..b.basis.len())
                        .map(|j| mode.vector[b.offset + j] * b.basis.eval(j, 0, xi))
                        .sum()
                })
                .collect();
            let w = phase
                .iter()
                .map(|&p| {
                    let e = num_complex::Complex64::from_polar(1.0, p);
                    amp.iter().map(|a| (a * e).re).collect()
                })
                .collect();
            BodyShape {
                body: b.name.clone(),
                x,
                w,
            }
        })
        .collect();
    Ok(DeflectionShape {
        frequency_hz: mode.frequency_hz,
        phases: phase,
        bodies,
    })
}

/// How far a mode is from the top of the basis.
#[derive(Clone, Debug, PartialEq)]
pub struct Trust {
    /// Whether the basis represents the mode well (see the module docs).
    pub trusted: bool,
    /// Mode frequency over the lowest ceiling among the bodies it moves.
    pub margin: f64,
    /// The body that sets `margin`.
    pub body: String,
    /// That body's ceiling, Hz.
    pub ceiling_hz: f64,
    /// Whether the disc wave sits at the highest nodal-diameter count of the basis.
    pub top_wavenumber: bool,
}

/// Each distributed body's ceiling frequency, Hz (module docs), in layout order.
pub fn ceilings<M: Model>(model: &M) -> Vec<(String, f64)> {
    let mass = model.mass();
    let k0 = model.stiffness_parts().k0;
    model
        .layout()
        .bodies
        .iter()
        .filter(|b| b.tag != BodyTag::Rigid && b.len > 0)
        .map(|b| {
            let j = b.offset + b.len - 1;
            let f = (k0[(j, j)] / mass[(j, j)]).max(0.0).sqrt() / (2.0 * PI);
            (b.name.clone(), f)
        })
        .collect()
}

/// The trust flag of every mode of `modes`, in order.
///
/// ```
/// use model_core::{brakes, RuntimeModel};
/// use model_core::modes::complex_modes;
/// use model_core::studies::trust;
/// let brake = RuntimeModel::new(&brakes::calibrated()).unwrap();
/// let modes = complex_modes(&brake).unwrap();
/// let flags = trust(&brake, &modes.modes);
/// let near = |hz: f64| modes.modes.iter().position(|m| m.unstable && (m.frequency_hz - hz).abs() < 100.0).unwrap();
/// assert!(flags[near(11_250.0)].trusted);
/// assert!(!flags[near(17_430.0)].trusted); // 10 nodal diameters: the top of a 20-function disc
/// ```
pub fn trust<M: Model>(model: &M, modes: &[ComplexMode]) -> Vec<Trust> {
    let mass = model.mass();
    let layout = model.layout();
    let ceil = ceilings(model);
    let top_nd = layout.disc().map(|d| d.len / 2);
    modes
        .iter()
        .map(|m| {
            let total: f64 = (0..m.vector.len())
                .map(|j| mass[(j, j)] * m.vector[j].norm_sqr())
                .sum();
            let mut worst = (0.0f64, String::new(), f64::INFINITY);
            for (name, c) in &ceil {
                let b = layout
                    .bodies
                    .iter()
                    .find(|b| &b.name == name)
                    .expect("ceil");
                let share: f64 = (b.offset..b.offset + b.len)
                    .map(|j| mass[(j, j)] * m.vector[j].norm_sqr())
                    .sum::<f64>()
                    / total;
                let r = m.frequency_hz / c;
                if share >= TRUST_SHARE && r > worst.0 {
                    worst = (r, name.clone(), *c);
                }
            }
            let top_wavenumber =
                matches!((m.nodal_diameters(), top_nd), (Some(k), Some(t)) if k == t);
            Trust {
                trusted: worst.0 < TRUST_MARGIN && !top_wavenumber,
                margin: worst.0,
                body: worst.1,
                ceiling_hz: worst.2,
                top_wavenumber,
            }
        })
        .collect()
}
