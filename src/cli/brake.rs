//! Which brake a command works on: a built-in parameter set or a TOML spec file, with overrides.

use super::CliError;
use clap::{Args, ValueEnum};
use model_core::brakes;
use model_core::check::resolve;
use model_core::spec::{MomentForm, Spec, Value};
use std::path::PathBuf;

/// A built-in brake (MODEL.md section 6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BuiltIn {
    /// The paper's brake with EI1 fitted to the paper's Table 1 (reproduces its squeal).
    Calibrated,
    /// The paper's brake with Appendix B's values as printed.
    AppendixB,
}

impl BuiltIn {
    /// The name users type (`calibrated`, `appendix-b`).
    pub fn name(self) -> &'static str {
        match self {
            BuiltIn::Calibrated => "calibrated",
            BuiltIn::AppendixB => "appendix-b",
        }
    }

    /// The spec of this brake.
    pub fn spec(self) -> Spec {
        match self {
            BuiltIn::Calibrated => brakes::calibrated(),
            BuiltIn::AppendixB => brakes::appendix_b(),
        }
    }
}

/// How the lining's friction moment enters the equations (MODEL.md section 3).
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

/// The options that choose and adjust the brake.
#[derive(Args, Clone, Debug)]
pub struct BrakeArgs {
    /// Built-in brake to use.
    #[arg(long, value_enum, default_value_t = BuiltIn::Calibrated, conflicts_with = "spec")]
    pub brake: BuiltIn,

    /// Read the brake from a TOML spec file instead (template: `squeal spec`).
    #[arg(long, value_name = "FILE")]
    pub spec: Option<PathBuf>,

    /// Friction coefficient of every lining [default: the brake's own, 0.35 built in].
    #[arg(long, value_name = "MU", allow_negative_numbers = true)]
    pub mu: Option<f64>,

    /// Moment form of every lining [default: the brake's own, paper built in].
    #[arg(long, value_enum)]
    pub form: Option<Form>,
}

/// A brake ready to check: its spec and where it came from.
#[derive(Clone, Debug)]
pub struct Brake {
    /// The spec, overrides applied.
    pub spec: Spec,
    /// `calibrated`, `appendix-b` or the spec file's path.
    pub source: String,
}

impl BrakeArgs {
    /// Loads the brake and applies `--mu` and `--form`.
    pub fn load(&self) -> Result<Brake, CliError> {
        let (mut spec, source) = match &self.spec {
            None => (self.brake.spec(), self.brake.name().to_string()),
            Some(path) => (read_spec(path)?, path.display().to_string()),
        };
        if let Some(mu) = self.mu {
            set_mu(&mut spec, mu).map_err(|e| CliError::usage(format!("{source}: {e}")))?;
        }
        if let Some(form) = self.form {
            spec = brakes::with_form(spec, form.into());
        }
        Ok(Brake { spec, source })
    }
}

/// Reads and parses a TOML spec file.
pub fn read_spec(path: &std::path::Path) -> Result<Spec, CliError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::usage(format!("cannot read spec file {}: {e}", path.display())))?;
    toml::from_str(&text).map_err(|e| {
        CliError::usage(format!(
            "{} is not a valid brake spec:\n{}",
            path.display(),
            e.to_string().trim_end()
        ))
    })
}

/// Sets the friction coefficient of every lining: the named parameter it refers to, or the number.
fn set_mu(spec: &mut Spec, mu: f64) -> Result<(), String> {
    if spec.linings.is_empty() {
        return Err("--mu: the brake has no lining to set the friction of".into());
    }
    let mut names = Vec::new();
    for lining in &mut spec.linings {
        match &lining.friction {
            Value::Param(name) => names.push(name.clone()),
            Value::Num(_) => lining.friction = Value::Num(mu),
        }
    }
    for name in names {
        // An unknown name is left for validation, which reports it with its path.
        spec.set_param(&name, mu);
    }
    Ok(())
}

/// The friction coefficients of the linings, distinct values joined by `, `.
pub fn mu_summary(spec: &Spec) -> String {
    let mut values: Vec<f64> = spec
        .linings
        .iter()
        .filter_map(|l| resolve(spec, &l.friction))
        .collect();
    values.dedup();
    if values.is_empty() {
        return "none".into();
    }
    values
        .iter()
        .map(|v| v.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The friction coefficient when every lining has the same one.
pub fn single_mu(spec: &Spec) -> Option<f64> {
    let mut values = spec.linings.iter().map(|l| resolve(spec, &l.friction));
    let first = values.next()??;
    values.all(|v| v == Some(first)).then_some(first)
}

/// The moment form of the linings: `paper`, `consistent`, `mixed` or `none`.
pub fn form_name(spec: &Spec) -> &'static str {
    let name = |f: MomentForm| match f {
        MomentForm::Paper => "paper",
        MomentForm::Consistent => "consistent",
    };
    match spec.linings.first() {
        None => "none",
        Some(first) if spec.linings.iter().all(|l| l.form == first.form) => name(first.form),
        Some(_) => "mixed",
    }
}
