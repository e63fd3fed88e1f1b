//! Which eigen-solver a command runs on a brake given as matrices (`--solver`, `--modes`,
//! `--modal-cutoff`, `--band`), and the sparse roads themselves: the modal and POD reductions and
//! the exact shift-and-invert road of `model_core::__private::reduction`, each mode certified in
//! the full model and returned as the ordinary mode record.

use super::brake::{finite, BrakeArgs, Loaded};
use super::error::CliError;
use super::format;
use clap::Args;
use model_core::__private::matrix_model::{MatrixModel, Which};
use model_core::__private::reduction::certify::{Certificate, Class};
use model_core::__private::reduction::exact::{exact, Band, ExactOptions};
use model_core::__private::reduction::lanczos::{real_modes, ModeWant, DEFAULT_SHIFT};
use model_core::__private::reduction::pod::{pod_basis, DEFAULT_DROP};
use model_core::__private::reduction::project::{certified_modes, reduce, SparseModel};
use model_core::__private::reduction::sparse::{combine, entries, symmetric_part};
use model_core::__private::reduction::{Qep, ReductionError, Sparse};
use model_core::modes::{frequency_hz, ComplexMode, ModeClass, Modes};
use model_core::Model;
use nalgebra::Complex;
use nalgebra::DVector;
use serde::Serialize;
use std::f64::consts::PI;

/// Lowest growth rate the sparse roads look for, as a fraction of `2 pi FMAX` (more strongly
/// damped modes cannot squeal and are left out): -50 1/s at 3.2 kHz, the paper's floor.
pub const GROWTH_FLOOR: f64 = -0.0025;
/// Highest growth rate the sparse roads look for, as a fraction of `2 pi FMAX`: 1000 1/s at
/// 3.2 kHz (a damping ratio of -5 % at the band's top), the paper's window.
pub const GROWTH_CEILING: f64 = 0.05;
/// Real modes the modal road takes without `--modes` or `--modal-cutoff` (at most `n`): the
/// paper's `d = 300` for DEVX6 (a cut-off at twice a 3.2 kHz band's top takes minutes there).
pub const DEFAULT_MODES: usize = 300;
/// Most POD snapshots.
pub const MAX_SNAPSHOTS: usize = 16;

/// A solver named by `--solver`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Solver {
    /// The dense solve of the whole model.
    Dense,
    /// Modal projection onto real modes of the symmetric stiffness.
    Modal,
    /// POD over `K` exact snapshots.
    Pod(usize),
    /// Shift-and-invert Arnoldi on the full model.
    Exact,
}

/// Parses `dense`, `modal`, `pod:K` or `exact` (clap value parser).
pub fn parse_solver(s: &str) -> Result<Solver, String> {
    match s.trim() {
        "dense" => Ok(Solver::Dense),
        "modal" => Ok(Solver::Modal),
        "exact" => Ok(Solver::Exact),
        other => {
            let k = other.strip_prefix("pod:").ok_or_else(|| {
                format!("`{s}` is not a solver; expected dense, modal, pod:K or exact")
            })?;
            match k.parse::<usize>() {
                Ok(k) if (1..=MAX_SNAPSHOTS).contains(&k) => Ok(Solver::Pod(k)),
                _ => Err(format!(
                    "`{s}`: K in pod:K is the snapshot count, a whole number 1..={MAX_SNAPSHOTS}"
                )),
            }
        }
    }
}

/// Parses `FMIN:FMAX` in Hz with `0 <= FMIN < FMAX` (clap value parser).
pub fn parse_band(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(':')
        .ok_or_else(|| format!("`{s}` is not FMIN:FMAX (Hz), e.g. 0:3200"))?;
    let (lo, hi) = (finite(a)?, finite(b)?);
    if lo < 0.0 || lo >= hi {
        return Err(format!("`{s}`: need 0 <= FMIN < FMAX (Hz)"));
    }
    Ok((lo, hi))
}

/// The solver options, flattened into `squeal analyze`.
#[derive(Args, Clone, Debug)]
pub struct SolverArgs {
    /// Eigen-solver for a brake given as matrices: `dense` (every mode, O(n^3) time: the default,
    /// and the reference up to a few thousand dofs), `exact` (the full sparse model in --band,
    /// each eigenvalue verified by its backward error: the answer to quote for a large FE model),
    /// `modal` (projection onto the real modes of the symmetric stiffness parts: fast,
    /// approximate, every mode certified) or
    /// `pod:K` (projection onto the eigenvectors of K exact solves, the first coefficient from half
    /// to twice its value).
    #[arg(long, value_name = "SOLVER", default_value = "dense", value_parser = parse_solver)]
    pub solver: Solver,

    /// Real modes the modal road projects onto, the lowest N [default: 300, or all of a smaller
    /// model].
    #[arg(long, value_name = "N", conflicts_with = "modal_cutoff")]
    pub modes: Option<usize>,

    /// Cut-off frequency of the modal road's real modes, Hz: every mode below it (vendors advise
    /// two to three times the band's top).
    #[arg(long, value_name = "HZ", value_parser = super::brake::non_negative)]
    pub modal_cutoff: Option<f64>,

    /// Frequency band FMIN:FMAX, Hz, of the exact and POD roads (required there), and the modes
    /// the modal road reports; growth rates -0.25 % to 5 % of 2 pi FMAX (-50 to 1000 1/s at
    /// 3.2 kHz, the paper's window).
    #[arg(long, value_name = "FMIN:FMAX", allow_hyphen_values = true, value_parser = parse_band)]
    pub band: Option<(f64, f64)>,
}

/// What a sparse road reports besides the modes: its name, settings and coverage.
#[derive(Clone, Debug, Serialize)]
pub struct SolverSummary {
    /// `modal`, `pod` or `exact`.
    pub name: String,
    /// The band, Hz, if one was given.
    pub band_hz: Option<(f64, f64)>,
    /// Growth window searched, 1/s (with a band).
    pub growth_window: Option<(f64, f64)>,
    /// Size of the reduced model (modal, POD).
    pub reduced_dofs: Option<usize>,
    /// Shifts used by the exact road (`re`, `im` in 1/s).
    pub shifts: Vec<(f64, f64)>,
    /// Stretches of the band, Hz, the exact road did not cover.
    pub gaps_hz: Vec<(f64, f64)>,
    /// Per mode (same order as `modes`): componentwise backward error in the full model and the
    /// four-state class (`unstable`, `neutral`, `stable`, `unresolved`).
    pub certificates: Vec<ModeCertificate>,
    /// Number of modes whose growth rate is zero to the certified accuracy.
    pub neutral_count: usize,
}

/// One mode's certificate in the full model.
#[derive(Clone, Debug, Serialize)]
pub struct ModeCertificate {
    /// The mode's index.
    pub index: usize,
    /// Componentwise backward error.
    pub backward_error: f64,
    /// `unstable`, `neutral`, `stable` or `unresolved`.
    pub class: &'static str,
}

impl SolverArgs {
    /// A usage error when a sparse solver is asked of a beam brake, or its flags do not fit.
    pub fn check(&self, brake: &BrakeArgs) -> Result<(), CliError> {
        if self.solver != Solver::Dense && brake.matrices.is_none() {
            return Err(CliError::usage(
                "--solver modal, pod:K and exact need a brake given as matrices (--matrices \
                 FILE); a beam brake (--brake, --spec) is solved dense",
            ));
        }
        let modal_flags = self.modes.is_some() || self.modal_cutoff.is_some();
        if modal_flags && self.solver != Solver::Modal {
            return Err(CliError::usage(
                "--modes and --modal-cutoff apply to --solver modal only",
            ));
        }
        if matches!(self.solver, Solver::Exact | Solver::Pod(_)) && self.band.is_none() {
            return Err(needs_band());
        }
        if self.band.is_some() && self.solver == Solver::Dense {
            return Err(CliError::usage(
                "--band applies to --solver modal, pod:K and exact (dense finds every mode)",
            ));
        }
        Ok(())
    }

    /// The band as the sparse roads take it, with its growth window.
    fn band(&self) -> Option<Band> {
        self.band.map(|(lo, hi)| {
            let w = 2.0 * PI * hi;
            Band {
                fmin_hz: lo,
                fmax_hz: hi,
                growth_min: GROWTH_FLOOR * w,
                growth_max: GROWTH_CEILING * w,
            }
        })
    }

    /// Runs the sparse road on `loaded` (a matrix model); `None` for the dense solver.
    pub fn solve(&self, loaded: &Loaded) -> Option<Result<(Modes, SolverSummary), CliError>> {
        if self.solver == Solver::Dense {
            return None;
        }
        let within = |e: CliError| e.within(&loaded.brake.source);
        let Some(model) = loaded.model.matrices() else {
            return Some(Err(CliError::usage("--solver needs --matrices")));
        };
        Some(self.run(model).map_err(within))
    }

    fn run(&self, model: &MatrixModel) -> Result<(Modes, SolverSummary), CliError> {
        let full = qep_of(model);
        let band = self.band();
        let mut summary = SolverSummary {
            name: String::new(),
            band_hz: self.band,
            growth_window: band.map(|b| (b.growth_min, b.growth_max)),
            reduced_dofs: None,
            shifts: vec![],
            gaps_hz: vec![],
            certificates: vec![],
            neutral_count: 0,
        };
        let found: Vec<(Complex<f64>, Certificate)> = match self.solver {
            Solver::Dense => return Err(CliError::usage("--solver dense is not a sparse road")),
            Solver::Exact => {
                let b = band.ok_or_else(needs_band)?;
                let r = exact(&full, b, ExactOptions::default()).map_err(failure)?;
                summary.name = "exact".into();
                summary.shifts = r.shifts.iter().map(|t| (t.re, t.im)).collect();
                summary.gaps_hz = r.gaps.clone();
                r.modes.iter().map(|m| (c(m.s), m.certificate)).collect()
            }
            Solver::Modal => {
                let n = full.n();
                let want = match (self.modes, self.modal_cutoff) {
                    (Some(d), _) => ModeWant::Count(d),
                    (None, Some(hz)) => ModeWant::Cutoff { hz, max_count: n },
                    (None, None) => ModeWant::Count(DEFAULT_MODES.min(n)),
                };
                let k_ref = reference_stiffness(model);
                let rm = real_modes(&k_ref, &full.mass, want, DEFAULT_SHIFT).map_err(failure)?;
                summary.name = "modal".into();
                summary.reduced_dofs = Some(rm.basis.ncols());
                project_and_certify(model, &full, &rm.basis, band)?
            }
            Solver::Pod(k) => {
                let b = band.ok_or_else(needs_band)?;
                let q = pod_of(model, b, k)?;
                summary.name = format!("pod:{k}");
                summary.reduced_dofs = Some(q.ncols());
                project_and_certify(model, &full, &q, band)?
            }
        };
        Ok(records(found, summary))
    }
}

fn needs_band() -> CliError {
    CliError::usage("--solver exact and pod:K need --band FMIN:FMAX (Hz), e.g. --band 0:3200")
}

fn c(s: faer::c64) -> Complex<f64> {
    Complex::new(s.re, s.im)
}

fn failure(e: ReductionError) -> CliError {
    match e {
        ReductionError::Input(m) => CliError::usage(m),
        other => CliError::failure(other.to_string()),
    }
}

/// `M`, `C`, `K` of a matrix model at its current coefficients, sparse.
pub fn qep_of(model: &MatrixModel) -> Qep {
    let n = model.ndof();
    let parts: Vec<_> = model.sparse_parts().collect();
    let sum = |which: Which| -> Option<Sparse> {
        let terms: Vec<(f64, &Sparse)> = parts
            .iter()
            .filter(|p| p.which == which)
            .map(|p| (p.value, p.matrix))
            .collect();
        (!terms.is_empty()).then(|| combine(n, &terms))
    };
    let zero = || combine(n, &[]);
    Qep {
        mass: sum(Which::Mass).unwrap_or_else(zero),
        damping: sum(Which::Damping),
        stiffness: sum(Which::Stiffness).unwrap_or_else(zero),
    }
}

/// The modal road's `K_ref`: the sum of the symmetric stiffness parts at the current
/// coefficients (the paper's `K_E + omega^2 K_g`); the non-symmetric parts are the friction
/// coupling, whose symmetric part need not be definite.
fn reference_stiffness(model: &MatrixModel) -> Sparse {
    let n = model.ndof();
    let parts: Vec<_> = model
        .sparse_parts()
        .filter(|p| p.which == Which::Stiffness && is_symmetric(p.matrix))
        .collect();
    let terms: Vec<(f64, &Sparse)> = parts.iter().map(|p| (p.value, p.matrix)).collect();
    combine(n, &terms)
}

/// Whether `a` equals its transpose to `1e-10` of its largest entry.
fn is_symmetric(a: &Sparse) -> bool {
    let top = entries(a).map(|e| e.2.abs()).fold(0.0, f64::max);
    let sym = symmetric_part(a);
    let diff = combine(a.nrows(), &[(1.0, a), (-1.0, &sym)]);
    let symmetric = entries(&diff).all(|e| e.2.abs() <= 1e-10 * top);
    symmetric
}

/// The reduced model on basis `q` at the current coefficients, solved dense, each mode in the
/// band and its growth window (all without a band) lifted and certified in `full`.
fn project_and_certify(
    model: &MatrixModel,
    full: &Qep,
    q: &faer::Mat<f64>,
    band: Option<Band>,
) -> Result<Vec<(Complex<f64>, Certificate)>, CliError> {
    let sm = SparseModel {
        mass: full.mass.clone(),
        stiffness: full.stiffness.clone(),
        damping: full.damping.clone(),
        parts: vec![],
    };
    let reduced = reduce(model.name(), &sm, q).map_err(|e| CliError::failure(e.to_string()))?;
    let wanted = |s: faer::c64| match band {
        None => true,
        Some(b) => {
            let f = s.im / (2.0 * PI);
            f >= b.fmin_hz && f <= b.fmax_hz && s.re >= b.growth_min && s.re <= b.growth_max
        }
    };
    let cm = certified_modes(&reduced, q, full, wanted)?;
    Ok(cm.iter().map(|m| (c(m.s), m.certificate)).collect())
}

/// The POD basis of `k` exact solves in `band` at the first coefficient scaled from half to
/// twice its value (geometric steps; the current value alone when `k = 1`).
fn pod_of(model: &MatrixModel, band: Band, k: usize) -> Result<faer::Mat<f64>, CliError> {
    let coefs = model.coefficients();
    let first = coefs.first().ok_or_else(|| {
        CliError::usage("--solver pod:K needs a model with a coefficient to take snapshots over")
    })?;
    let slot = model.slot(&first.name)?;
    let mut snaps = Vec::new();
    let opts = ExactOptions {
        left: false,
        ..Default::default()
    };
    for i in 0..k {
        let t = if k == 1 {
            0.0
        } else {
            i as f64 / (k - 1) as f64
        };
        let scale = if k == 1 { 1.0 } else { 0.5 * 4f64.powf(t) };
        let mut at = model.clone();
        at.set(slot, first.value * scale)?;
        let r = exact(&qep_of(&at), band, opts).map_err(failure)?;
        snaps.extend(r.modes.into_iter().map(|m| m.vector));
    }
    let (q, _) = pod_basis(&snaps, 2 * snaps.len(), DEFAULT_DROP).map_err(failure)?;
    Ok(q)
}

/// The mode records (by frequency) and the summary's certificates.
fn records(
    mut found: Vec<(Complex<f64>, Certificate)>,
    mut summary: SolverSummary,
) -> (Modes, SolverSummary) {
    found.sort_by(|a, b| a.0.im.total_cmp(&b.0.im));
    let mut modes = Vec::with_capacity(found.len());
    for (j, (s, cert)) in found.into_iter().enumerate() {
        let class = match cert.class {
            Class::Unstable => ModeClass::Unstable,
            Class::Unresolved => ModeClass::Unresolved,
            // Zero growth to the certified accuracy: it does not squeal.
            Class::Stable | Class::Neutral => ModeClass::Stable,
        };
        summary.neutral_count += usize::from(cert.class == Class::Neutral);
        summary.certificates.push(ModeCertificate {
            index: j + 1,
            backward_error: cert.backward_error,
            class: cert.class.name(),
        });
        modes.push(ComplexMode {
            index: j + 1,
            s,
            frequency_hz: frequency_hz(s),
            growth_rate: s.re,
            damping_ratio: if s.norm() > 0.0 {
                -s.re / s.norm() + 0.0
            } else {
                0.0
            },
            unstable: class == ModeClass::Unstable,
            class,
            error_bound: cert.bound,
            wave: None,
            residual: cert.backward_error,
            vector: DVector::zeros(0),
        });
    }
    (Modes { modes }, summary)
}

/// The summary line of a sparse road: which solver ran, its settings and coverage.
pub fn summary_line(s: &SolverSummary) -> String {
    let mut out = format!("solver {}", s.name);
    if let Some(d) = s.reduced_dofs {
        out.push_str(&format!(", d = {d}"));
    }
    if let (Some((lo, hi)), Some((glo, ghi))) = (s.band_hz, s.growth_window) {
        out.push_str(&format!(
            ", band {} to {} Hz, growth {} to {} 1/s",
            format::value(lo),
            format::value(hi),
            format::sci(glo, 2, true),
            format::sci(ghi, 2, true)
        ));
    }
    if !s.shifts.is_empty() {
        let n = s.shifts.len();
        out.push_str(&format!(", {n} shift{}", if n == 1 { "" } else { "s" }));
    }
    if s.name == "exact" {
        if s.gaps_hz.is_empty() {
            out.push_str(", band covered");
        } else {
            let gaps: Vec<String> = s
                .gaps_hz
                .iter()
                .map(|(a, b)| format!("{}..{} Hz", format::hz(*a), format::hz(*b)))
                .collect();
            out.push_str(&format!(", NOT covered: {}", gaps.join(", ")));
        }
    }
    out.push_str(&format!(
        "; {} neutral; residual = componentwise backward error in the full model",
        s.neutral_count
    ));
    out
}
