//! Which brake a command works on: the clap options that choose and adjust it, turned into a
//! [`model_core::Source`] and [`Overrides`] and opened by model-core; then (for most
//! commands) solved, with the trust check.

use super::error::CliError;
use super::format;
use clap::{Args, ValueEnum};
use model_core::__private::brake::{
    self as core, fields, LoadError, Override, Overrides, Setting, Source,
};
use model_core::modes::{complex_modes, Modes};
use model_core::spec::{MomentForm, Spec};
use model_core::Model;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Largest relative residual of a mode the CLI prints as a result: the solver's own bound (the
/// check here also covers results a study assembles from several solves).
pub const MAX_RESIDUAL: f64 = model_core::__private::modes::eigen::TRUSTED_RESIDUAL;

/// A built-in brake (docs/model.md, parameter sets).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BuiltIn {
    /// The paper's brake with EI1 fitted to the paper's Table 1 (reproduces its squeal).
    Calibrated,
    /// The paper's brake with Appendix B's values as printed.
    AppendixB,
}

impl From<BuiltIn> for core::BuiltIn {
    fn from(b: BuiltIn) -> core::BuiltIn {
        match b {
            BuiltIn::Calibrated => core::BuiltIn::Calibrated,
            BuiltIn::AppendixB => core::BuiltIn::AppendixB,
        }
    }
}

/// How the lining's friction moment enters the equations (docs/model.md, the two moment forms).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Form {
    /// Moments integrated over the open pad interval, as the paper does.
    Paper,
    /// Virtual-work form: includes the point forces at the pad ends.
    Consistent,
}

impl From<Form> for MomentForm {
    fn from(f: Form) -> MomentForm {
        match f {
            Form::Paper => MomentForm::Paper,
            Form::Consistent => MomentForm::Consistent,
        }
    }
}

/// Parses a finite number (clap value parser: `nan` and `inf` are refused at once).
pub fn finite(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("`{s}` is not a finite number")),
        Err(e) => Err(format!("`{s}` is not a number: {e}")),
    }
}

/// Parses a finite number >= 0 (a frequency in Hz).
pub fn non_negative(s: &str) -> Result<f64, String> {
    let v = finite(s)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("`{s}` is negative; expected a value >= 0"))
    }
}

/// The options that choose and adjust the brake.
#[derive(Args, Clone, Debug)]
pub struct BrakeArgs {
    /// Built-in brake to use.
    #[arg(long, value_enum, default_value_t = BuiltIn::Calibrated, conflicts_with = "spec")]
    pub brake: BuiltIn,

    /// Read the brake from a TOML spec file instead (template: `squeal spec`).
    #[arg(long, value_name = "FILE", conflicts_with = "matrices")]
    pub spec: Option<PathBuf>,

    /// Read the brake as matrices instead: a TOML manifest of Matrix Market files (see the README).
    #[arg(long, value_name = "FILE", conflicts_with = "brake")]
    pub matrices: Option<PathBuf>,

    /// Friction coefficient of every lining: shorthand for setting the parameter each lining's
    /// `friction` names (`mu` in the built-in brakes), or the lining's own number; a matrix
    /// model's coefficient `mu` [default: the brake's own, 0.35 built in].
    #[arg(long, value_name = "MU", allow_negative_numbers = true, value_parser = finite)]
    pub mu: Option<f64>,

    /// Moment form of every lining [default: the brake's own, paper built in].
    #[arg(long, value_enum)]
    pub form: Option<Form>,

    /// Set a coefficient by name (a parameter such as k_l, or a field path such as
    /// bodies.housing.mass), after --mu and --form; VALUE may carry a unit (`3000 g`).
    /// Repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = Setting::parse)]
    pub set: Vec<Setting>,
}

/// A brake ready to check: its spec (none for a brake given as matrices) and where it came from.
#[derive(Clone, Debug)]
pub struct Brake {
    /// The model's name.
    pub name: String,
    /// The spec, overrides applied; `None` for a brake given as matrices.
    pub spec: Option<Spec>,
    /// `calibrated`, `appendix-b`, or the spec file's or manifest's path.
    pub source: String,
}

impl Brake {
    /// `name (source)`, the title of every report.
    pub fn title(&self) -> String {
        format!("{} ({})", self.name, self.source)
    }

    /// The spec, for commands that need a beam model (`shapes`, `convergence`, `spec`); a usage
    /// error for a brake given as matrices.
    pub fn beam(&self, command: &str) -> Result<&Spec, CliError> {
        self.spec
            .as_ref()
            .ok_or_else(|| needs_beam_error(command, &self.source))
    }
}

/// The usage error of `command` on a brake given as matrices.
fn needs_beam_error(command: &str, source: &str) -> CliError {
    CliError::usage(format!(
        "squeal {command} needs a beam model (--brake or --spec): {source} is given as matrices, \
         which have no bodies or test functions"
    ))
}

/// The friction coefficients of a model, for its header: the linings' values of a spec, the
/// coefficient `mu` of a matrix model.
pub fn mu_text(brake: &Brake, model: &dyn Model) -> String {
    match &brake.spec {
        Some(spec) => mu_summary(spec),
        None => fields::mu_value(None, model).map_or_else(|| "none".into(), format::value),
    }
}

/// The friction coefficient when every lining has the same one (a matrix model's `mu`).
pub fn mu_value(brake: &Brake, model: &dyn Model) -> Option<f64> {
    fields::mu_value(brake.spec.as_ref(), model)
}

/// The SI unit of a runtime coefficient, for axis labels and headers
/// ([`model_core::__private::brake::fields::unit_of`]): `-` for a dimensionless one, `None` when unknown.
pub fn unit_of(brake: &Brake, model: &dyn Model, name: &str) -> Option<String> {
    fields::unit_of(brake.spec.as_ref(), model, name)
}

/// The moment form of a brake (`none` for matrices).
pub fn form_text(brake: &Brake) -> &'static str {
    brake.spec.as_ref().map_or("none", fields::form_name)
}

/// The named parameters with their values (a matrix model's part coefficients).
pub fn params(brake: &Brake, model: &dyn Model) -> BTreeMap<String, f64> {
    fields::params(brake.spec.as_ref(), model)
}

/// The SI unit of each named parameter (as [`params`] lists them), by [`unit_of`].
pub fn params_units(brake: &Brake, model: &dyn Model) -> BTreeMap<String, Option<String>> {
    params(brake, model)
        .into_keys()
        .map(|name| {
            let unit = unit_of(brake, model, &name);
            (name, unit)
        })
        .collect()
}

/// The named parameters with their values and SI units, for a text header:
/// `k_l = 1.215e10 N/m^2, mu = 0.35, ...` (no unit written for a dimensionless one).
pub fn params_text(brake: &Brake, model: &dyn Model) -> String {
    let units = params_units(brake, model);
    params(brake, model)
        .into_iter()
        .map(
            |(name, v)| match units.get(&name).and_then(Option::as_deref) {
                Some("-") | None => format!("{name} = {}", format::value(v)),
                Some(u) => format!("{name} = {} {u}", format::value(v)),
            },
        )
        .collect::<Vec<_>>()
        .join(", ")
}

/// The model a command runs on: any brake, opened by model-core. Every study takes it.
pub type BrakeModel = core::Brake;

/// A brake, checked and assembled.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The brake.
    pub brake: Brake,
    /// Its model.
    pub model: BrakeModel,
}

/// A brake with its modes.
#[derive(Clone, Debug)]
pub struct Solved {
    /// The brake.
    pub brake: Brake,
    /// Its model.
    pub model: BrakeModel,
    /// Its complex modes by frequency, every one trusted ([`trusted`]).
    pub modes: Modes,
}

impl From<LoadError> for CliError {
    fn from(e: LoadError) -> CliError {
        // The overrides are named by the flags that gave them.
        let message = match e {
            LoadError::Override {
                source,
                what,
                message,
            } => {
                let flag = match what {
                    Override::Mu(mu) if source.is_none() => format!("--mu {}", format::value(mu)),
                    Override::Mu(_) => "--mu".into(),
                    Override::Form => "--form".into(),
                    Override::Set(text) => format!("--set {text}"),
                };
                match source {
                    Some(source) => format!("{source}: {flag}: {message}"),
                    None => format!("{flag}: {message}"),
                }
            }
            other => other.to_string(),
        };
        CliError::usage(message)
    }
}

impl BrakeArgs {
    /// Where the brake comes from.
    pub fn source(&self) -> Source {
        match (&self.matrices, &self.spec) {
            (Some(path), _) => Source::Matrices(path.clone()),
            (None, Some(path)) => Source::SpecFile(path.clone()),
            (None, None) => Source::BuiltIn(self.brake.into()),
        }
    }

    /// `--mu`, `--form` and `--set`.
    pub fn overrides(&self) -> Overrides {
        Overrides {
            mu: self.mu,
            form: self.form.map(Into::into),
            set: self.set.clone(),
        }
    }

    /// Loads the spec of a beam brake and applies `--mu`, `--form` and `--set` (not for
    /// `--matrices`).
    pub fn load(&self) -> Result<Brake, CliError> {
        let source = self.source();
        let spec = source.declare(&self.overrides())?;
        Ok(Brake {
            name: spec.name.clone(),
            spec: Some(spec),
            source: source.label(),
        })
    }

    /// A usage error when the brake is given as matrices and `command` needs a beam model
    /// (checked before anything is read or solved).
    pub fn needs_beam(&self, command: &str) -> Result<(), CliError> {
        match &self.matrices {
            Some(path) => Err(needs_beam_error(command, &core::shown(path))),
            None => Ok(()),
        }
    }

    /// The files the command reads (an output must never replace one); the files they name
    /// (bases, matrices) are in the input set once read ([`model_core::__private::brake::files_read`]).
    pub fn inputs(&self) -> Vec<&Path> {
        self.spec
            .iter()
            .chain(self.matrices.iter())
            .map(PathBuf::as_path)
            .collect()
    }

    /// Loads, checks and assembles the brake (or reads its matrices).
    pub fn model(&self) -> Result<Loaded, CliError> {
        let model = core::Brake::open_with(self.source(), &self.overrides())?;
        Ok(Loaded {
            brake: Brake {
                name: model.name().to_string(),
                spec: model.declared().cloned(),
                source: model.source().to_string(),
            },
            model,
        })
    }

    /// Loads, checks, assembles and solves the brake; fails (exit 1) on a mode that cannot be
    /// trusted.
    pub fn solve(&self) -> Result<Solved, CliError> {
        let Loaded { brake, model } = self.model()?;
        let modes = complex_modes(&model).map_err(|e| CliError::from(e).within(&brake.source))?;
        trusted(&modes, &model).map_err(|e| e.within(&brake.source))?;
        Ok(Solved {
            brake,
            model,
            modes,
        })
    }
}

/// Checks that every mode is finite with a residual at most [`MAX_RESIDUAL`]; otherwise a
/// failure (exit 1) naming the mode and the suspect inputs: the coefficients of smallest and
/// largest magnitude and the span of the matrix entries.
pub fn trusted(modes: &Modes, model: &dyn Model) -> Result<(), CliError> {
    let bad = modes.modes.iter().enumerate().find(|(_, m)| {
        !(m.s.re.is_finite() && m.s.im.is_finite() && m.residual.is_finite())
            || m.residual > MAX_RESIDUAL
    });
    let Some((i, m)) = bad else {
        return Ok(());
    };
    let what = if m.residual.is_finite() && m.s.re.is_finite() && m.s.im.is_finite() {
        format!(
            "mode {} at {} Hz has a relative residual of {} (more than {MAX_RESIDUAL:e})",
            i + 1,
            format::hz(m.frequency_hz),
            format::sci(m.residual, 1, false)
        )
    } else {
        format!("mode {} is not finite (s = {})", i + 1, m.s)
    };
    Err(CliError::failure(format!(
        "{what}: the result cannot be trusted.\n{}",
        suspects(model)
    )))
}

/// The inputs most likely behind an untrusted solve: the coefficients of extreme magnitude and
/// how far apart the matrix entries are.
pub fn suspects(model: &dyn Model) -> String {
    let mut out = String::from("Suspect inputs:");
    let mut coefs: Vec<(String, f64)> = model
        .coefficients()
        .into_iter()
        .filter(|c| c.value != 0.0)
        .map(|c| (c.name, c.value))
        .collect();
    coefs.sort_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
    if let (Some(lo), Some(hi)) = (coefs.first(), coefs.last()) {
        out.push_str(&format!(
            "\n  smallest coefficient {} = {}, largest {} = {}",
            lo.0,
            format::value(lo.1),
            hi.0,
            format::value(hi.1)
        ));
    }
    for (name, m) in [("stiffness", model.stiffness()), ("mass", model.mass())] {
        let (mut lo, mut hi, mut bad) = (f64::INFINITY, 0.0f64, 0usize);
        for &x in m.iter() {
            if !x.is_finite() {
                bad += 1;
            } else if x != 0.0 {
                lo = lo.min(x.abs());
                hi = hi.max(x.abs());
            }
        }
        if bad > 0 {
            out.push_str(&format!(
                "\n  the {name} matrix has {bad} non-finite entries"
            ));
        }
        if hi > 0.0 {
            out.push_str(&format!(
                "\n  non-zero {name} entries span {} .. {} (a ratio of {})",
                format::sci(lo, 1, false),
                format::sci(hi, 1, false),
                format::sci(hi / lo, 0, false)
            ));
        }
    }
    out
}

/// Reads at most `limit` bytes of a regular file by model-core's one reader (which records it
/// as an input); anything else (a device, a directory, a FIFO, a larger file) is refused before
/// reading.
pub fn read_limited(path: &Path, what: &'static str, limit: u64) -> Result<String, CliError> {
    core::reader::read_text(path, limit).map_err(|error| {
        CliError::from(LoadError::Read {
            what,
            path: path.to_path_buf(),
            error,
        })
    })
}

/// The friction coefficients of the linings, distinct values joined by `, `.
pub fn mu_summary(spec: &Spec) -> String {
    let values = fields::mu_values(spec);
    if values.is_empty() {
        return "none".into();
    }
    values
        .iter()
        .map(|&v| format::value(v))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use model_core::brakes;
    use model_core::parse_spec;
    use model_core::MatrixModel;

    fn example() -> String {
        crate::cli::spec::to_toml(&brakes::calibrated()).unwrap()
    }

    #[test]
    fn the_example_reads_back() {
        assert_eq!(parse_spec(&example()).unwrap(), brakes::calibrated());
    }

    /// A 2-dof matrix model: `M = I`, `K = diag(1, 4) + mu [[0, -1], [0, 0]]`.
    fn two_dof() -> BrakeModel {
        use model_core::__private::matrix_model::MatrixPart;
        let part = MatrixPart {
            coefficient: "mu".into(),
            value: 0.1,
            stiffness: Some(nalgebra::DMatrix::from_row_slice(
                2,
                2,
                &[0.0, -1.0, 0.0, 0.0],
            )),
            damping: None,
        };
        let k = nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 4.0]));
        BrakeModel::from_matrices(
            MatrixModel::new(
                "two",
                nalgebra::DMatrix::identity(2, 2),
                k,
                None,
                vec![part],
            )
            .unwrap(),
            "two",
        )
    }

    #[test]
    fn untrusted_modes_fail_naming_the_mode_and_the_inputs() {
        let model = two_dof();
        let mut modes = complex_modes(&model).unwrap();
        // Independent road: s^2 = -eigenvalue of the upper-triangular K, so |s| = 1 and 2.
        let hz: Vec<f64> = modes.modes.iter().map(|m| m.frequency_hz).collect();
        let tau = std::f64::consts::TAU;
        assert!((hz[0] - 1.0 / tau).abs() < 1e-12 && (hz[1] - 2.0 / tau).abs() < 1e-12);
        assert!(trusted(&modes, &model).is_ok());
        modes.modes[1].residual = 1e-5;
        let e = trusted(&modes, &model).unwrap_err();
        assert_eq!(e.code, crate::cli::error::FAILURE);
        assert!(e.message.contains("mode 2"), "{}", e.message);
        assert!(e.message.contains("mu = 0.1"), "{}", e.message);
        assert!(
            e.message.contains("stiffness entries span 1.0e-1 .. 4.0e0"),
            "{}",
            e.message
        );
        modes.modes[1].residual = 0.0;
        modes.modes[0].s.re = f64::NAN;
        let e = trusted(&modes, &model).unwrap_err();
        assert!(e.message.contains("mode 1 is not finite"), "{}", e.message);
    }

    /// The options of a plain `squeal analyze`.
    fn calibrated() -> BrakeArgs {
        BrakeArgs {
            brake: BuiltIn::Calibrated,
            spec: None,
            matrices: None,
            mu: None,
            form: None,
            set: vec![],
        }
    }

    #[test]
    fn the_model_enum_delegates_what_the_inner_model_overrides() {
        let Loaded { model, .. } = calibrated().model().unwrap();
        let inner = model.runtime().expect("a spec brake");
        assert!(inner.derivatives(0).is_some());
        assert!(model.derivatives(0).is_some());
        assert_eq!(model.stiffness(), inner.stiffness());
        assert_eq!(model.coefficients(), inner.coefficients());
    }
}
