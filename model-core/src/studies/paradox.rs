//! The destabilisation paradox on a beam brake: the onset of each unstable pair as the modal
//! damping of the disc and of the pads is scaled up from zero along three paths, *evenly* (one
//! damping ratio on the disc and every pad), *disc only* and *pads only*.
//!
//! In a mode-coupling (flutter) instability, damping that is small but unevenly spread over the
//! two coupled modes lowers the onset: as the damping goes to zero along such a path the onset
//! tends to a limit below the undamped coalescence value, and the undamped value is recovered
//! only at exactly zero damping (Hoffmann & Gaul 2003; Kirillov: the Ziegler-Bottema paradox).
//! This study measures it with [`stability_boundary`]: each path is the brake with the damping
//! ratio `zeta` (docs/model.md section 8: `c_ii = 2 zeta sqrt(k_ii m_ii)` on a body's own
//! blocks) of the bodies on the path tied to one parameter, and that parameter stepped over `ratios`.

use super::onset::{stability_boundary, BoundaryBranch, OnsetOptions, StabilityBoundary};
use super::StudyError;
use crate::assembly::RuntimeModel;
use crate::model::Model;
use crate::spec::{BodyKind, Param, Spec, Value};

/// Which bodies' damping is scaled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DampingPath {
    /// One damping ratio on the disc and on every pad.
    Even,
    /// The disc only (pads undamped).
    DiscOnly,
    /// Every pad only (disc undamped).
    PadsOnly,
}

impl DampingPath {
    /// The three paths.
    pub const ALL: [DampingPath; 3] = [
        DampingPath::Even,
        DampingPath::DiscOnly,
        DampingPath::PadsOnly,
    ];

    /// `even`, `disc only`, `pads only`.
    pub fn name(self) -> &'static str {
        match self {
            DampingPath::Even => "even",
            DampingPath::DiscOnly => "disc only",
            DampingPath::PadsOnly => "pads only",
        }
    }
}

/// What the paradox study varies.
#[derive(Clone, Debug, PartialEq)]
pub struct ParadoxOptions {
    /// The coefficient searched for onsets (the friction coefficient `mu` of the paper's brake),
    /// by name: every path is a model of its own, with its own slots.
    pub coefficient: String,
    /// First value searched.
    pub from: f64,
    /// Last value searched.
    pub to: f64,
    /// Damping ratios `zeta` of the bodies on a path (start with 0 for the undamped onsets).
    pub ratios: Vec<f64>,
    /// Grid and refinement of each onset search.
    pub onset: OnsetOptions,
}

impl Default for ParadoxOptions {
    fn default() -> Self {
        ParadoxOptions {
            coefficient: "mu".into(),
            from: 0.0,
            to: 0.7,
            ratios: vec![0.0, 1e-6, 1e-5, 1e-4, 1e-3, 3e-3, 1e-2],
            onset: OnsetOptions::default(),
        }
    }
}

/// The onsets along one path.
#[derive(Clone, Debug, PartialEq)]
pub struct ParadoxPath {
    /// The path.
    pub path: DampingPath,
    /// Onset of each pair against the damping ratio (the second coefficient is [`ZETA`]).
    pub boundary: StabilityBoundary,
}

impl ParadoxPath {
    /// The branch of the pair with `nodal_diameters` whose first onset frequency is nearest `hz`.
    pub fn pair(&self, nodal_diameters: usize, hz: f64) -> Option<&BoundaryBranch> {
        self.boundary
            .branches
            .iter()
            .filter(|b| b.nodal_diameters == Some(nodal_diameters))
            .min_by(|a, b| first_hz(a, hz).total_cmp(&first_hz(b, hz)))
    }
}

/// Distance of a branch's first onset frequency from `hz`.
fn first_hz(b: &BoundaryBranch, hz: f64) -> f64 {
    b.onsets
        .iter()
        .flatten()
        .next()
        .map_or(f64::INFINITY, |o| (o.frequency_hz - hz).abs())
}

/// The result of [`paradox`].
#[derive(Clone, Debug, PartialEq)]
pub struct Paradox {
    /// The damping ratios stepped.
    pub ratios: Vec<f64>,
    /// One entry per path, in the order of [`DampingPath::ALL`].
    pub paths: Vec<ParadoxPath>,
}

/// Name of the parameter the study ties the damping ratios of a path to.
pub const ZETA: &str = "paradox_zeta";

/// `spec` with the damping ratio of the bodies on `path` set to the parameter [`ZETA`] (and
/// every other flexible body's damping ratio removed).
pub fn with_damping_path(spec: &Spec, path: DampingPath) -> Result<Spec, StudyError> {
    if spec.params.iter().any(|p| p.name == ZETA) {
        return Err(StudyError::Invalid(format!(
            "the brake already has a parameter `{ZETA}`, which the paradox study needs"
        )));
    }
    let mut s = spec.clone();
    s.params.push(Param {
        name: ZETA.into(),
        value: 0.0,
    });
    let zeta = || Some(Value::Param(ZETA.into()));
    let (mut discs, mut pads) = (0, 0);
    for b in &mut s.bodies {
        match &mut b.kind {
            BodyKind::Disc(d) => {
                discs += 1;
                d.damping_ratio = if path == DampingPath::PadsOnly {
                    None
                } else {
                    zeta()
                };
            }
            BodyKind::Pad(p) => {
                pads += 1;
                p.damping_ratio = if path == DampingPath::DiscOnly {
                    None
                } else {
                    zeta()
                };
            }
            BodyKind::Rigid(_) => {}
        }
    }
    if discs == 0 || pads == 0 {
        return Err(StudyError::Invalid(format!(
            "the paradox study needs a disc and pads ({} has {discs} discs, {pads} pads)",
            spec.name
        )));
    }
    Ok(s)
}

/// The onsets of every pair along each damping path (see the module docs).
pub fn paradox(spec: &Spec, options: &ParadoxOptions) -> Result<Paradox, StudyError> {
    if let Some(r) = options
        .ratios
        .iter()
        .find(|r| !(r.is_finite() && **r >= 0.0))
    {
        return Err(StudyError::Invalid(format!(
            "paradox study: damping ratio {r} must be finite and >= 0"
        )));
    }
    let mut paths = Vec::with_capacity(3);
    for path in DampingPath::ALL {
        let damped = with_damping_path(spec, path)?;
        let model = RuntimeModel::new(&damped)?;
        // Each path is its own model (its coefficient list gains the ratio): names are
        // resolved once per model.
        let (slot, zeta) = (model.slot(&options.coefficient)?, model.slot(ZETA)?);
        let boundary = stability_boundary(
            &model,
            slot,
            options.from,
            options.to,
            zeta,
            &options.ratios,
            &options.onset,
        )?;
        paths.push(ParadoxPath { path, boundary });
    }
    Ok(Paradox {
        ratios: options.ratios.clone(),
        paths,
    })
}
