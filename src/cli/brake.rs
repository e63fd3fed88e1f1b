//! Which brake a command works on, and loading it: a built-in parameter set or a TOML spec file,
//! with overrides; checked, assembled and (for most commands) solved, with the trust check.
//!
//! A spec file is read only if it is a regular file under [`MAX_SPEC_BYTES`]. A TOML file that
//! does not describe a brake gets every problem the reader can find, each with its field path
//! (`bodies.outer.functions: expected an integer, got 20.5`) and a did-you-mean for unknown keys.

use super::error::did_you_mean;
use super::error::CliError;
use super::format;
use clap::{Args, ValueEnum};
use model_core::brakes;
use model_core::check::resolve;
use model_core::matrix_model::MatrixModel;
use model_core::modes::{complex_modes, Modes};
use model_core::spec::{MomentForm, Spec, Value};
use model_core::{Coefficient, CoefficientError, Model, RuntimeModel};
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};

/// Largest spec file read, bytes (the example spec is about 2 kB).
pub const MAX_SPEC_BYTES: u64 = 10 * 1024 * 1024;

/// Largest relative residual of a mode the CLI prints as a result: the solver's own bound (the
/// check here also covers results a study assembles from several solves).
pub const MAX_RESIDUAL: f64 = model_core::modes::eigen::TRUSTED_RESIDUAL;

/// A built-in brake (docs/model.md, parameter sets).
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

    /// Friction coefficient of every lining [default: the brake's own, 0.35 built in].
    #[arg(long, value_name = "MU", allow_negative_numbers = true, value_parser = finite)]
    pub mu: Option<f64>,

    /// Moment form of every lining [default: the brake's own, paper built in].
    #[arg(long, value_enum)]
    pub form: Option<Form>,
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
        self.spec.as_ref().ok_or_else(|| {
            CliError::usage(format!(
                "squeal {command} needs a beam model (--brake or --spec): {} is given as matrices, \
                 which have no bodies or test functions",
                self.source
            ))
        })
    }
}

/// The friction coefficients of a model, for its header: the linings' values of a spec, the
/// coefficient `mu` of a matrix model.
pub fn mu_text(brake: &Brake, model: &dyn Model) -> String {
    match &brake.spec {
        Some(spec) => mu_summary(spec),
        None => matrix_mu(model).map_or_else(|| "none".into(), format::value),
    }
}

/// The friction coefficient when every lining has the same one (a matrix model's `mu`).
pub fn mu_value(brake: &Brake, model: &dyn Model) -> Option<f64> {
    match &brake.spec {
        Some(spec) => single_mu(spec),
        None => matrix_mu(model),
    }
}

/// The value of coefficient `mu` of a model, if it has one.
fn matrix_mu(model: &dyn Model) -> Option<f64> {
    model
        .coefficients()
        .into_iter()
        .find(|c| c.name == "mu")
        .map(|c| c.value)
}

/// The SI unit of a runtime coefficient, for axis labels and headers: that of the fields it
/// sets, from model-core's dimension table ([`model_core::units::fields`]), `-` for a
/// dimensionless one; `None` when unknown (a matrix model's part other than `mu`) or when the
/// fields a parameter sets differ.
pub fn unit_of(brake: &Brake, model: &dyn Model, name: &str) -> Option<String> {
    use model_core::coefficient::value_fields;
    let Some(spec) = &brake.spec else {
        return (name == "mu").then(|| "-".to_string());
    };
    let coef = model.coefficients().into_iter().find(|c| c.name == name)?;
    match coef.id {
        model_core::CoefficientId::Field { owner, field } => field_unit(spec, owner, field),
        model_core::CoefficientId::Param(i) => {
            let param = &spec.params.get(i)?.name;
            let mut units = value_fields(spec)
                .into_iter()
                .filter(|(_, _, v)| matches!(v, Value::Param(p) if p == param))
                .map(|(o, f, _)| field_unit(spec, o, f));
            let first = units.next()??;
            units.all(|u| u.as_ref() == Some(&first)).then_some(first)
        }
    }
}

/// The SI unit of field `field` of `owner`, by the section of the spec it stands in.
fn field_unit(
    spec: &Spec,
    owner: model_core::coefficient::Owner,
    field: model_core::coefficient::Field,
) -> Option<String> {
    use model_core::coefficient::{Field, Owner};
    use model_core::spec::BodyKind;
    use model_core::units::{field_kind, Dimension, Section};
    let section = match owner {
        Owner::Global => Section::Damping,
        Owner::Lining(_) => Section::Lining,
        Owner::Spring { .. } => Section::Spring,
        Owner::Body(_) if field == Field::PitchInertia => Section::Pitch,
        Owner::Body(i) => match spec.bodies.get(i)?.kind {
            BodyKind::Disc(_) => Section::Disc,
            BodyKind::Pad(_) => Section::Pad,
            BodyKind::Rigid(_) => Section::Rigid,
        },
    };
    // The path name of a field is `pitch.inertia`; the pitch table's own is its last part.
    let key = field.as_str().rsplit('.').next()?;
    let dimension = field_kind(section, key)?.dimension();
    Some(if dimension == Dimension::NONE {
        "-".into()
    } else {
        dimension.unit()
    })
}

/// The moment form of a brake (`none` for matrices).
pub fn form_text(brake: &Brake) -> &'static str {
    brake.spec.as_ref().map_or("none", form_name)
}

/// The named parameters with their values (a matrix model's part coefficients).
pub fn params(brake: &Brake, model: &dyn Model) -> BTreeMap<String, f64> {
    match &brake.spec {
        Some(spec) => spec
            .params
            .iter()
            .map(|p| (p.name.clone(), p.value))
            .collect(),
        None => model
            .coefficients()
            .into_iter()
            .map(|c| (c.name, c.value))
            .collect(),
    }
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

/// The model a command runs on. Every study takes it: it is a [`Model`] by delegation.
#[derive(Clone, Debug)]
pub enum BrakeModel {
    /// A brake given as a spec (built in or a TOML file), assembled at run time (boxed: it is
    /// much larger than a matrix model, and one is made per command).
    Spec(Box<RuntimeModel>),
    /// A brake given as matrices (`--matrices FILE`).
    Matrices(MatrixModel),
}

impl BrakeModel {
    /// The inner model as a trait object.
    fn inner(&self) -> &dyn Model {
        match self {
            BrakeModel::Spec(m) => m.as_ref(),
            BrakeModel::Matrices(m) => m,
        }
    }
}

impl Model for BrakeModel {
    fn ndof(&self) -> usize {
        self.inner().ndof()
    }
    fn dof_labels(&self) -> Vec<String> {
        self.inner().dof_labels()
    }
    fn layout(&self) -> model_core::model::Layout {
        self.inner().layout()
    }
    fn mass(&self) -> nalgebra::DMatrix<f64> {
        self.inner().mass()
    }
    fn stiffness_parts(&self) -> model_core::StiffnessParts {
        self.inner().stiffness_parts()
    }
    fn stiffness(&self) -> nalgebra::DMatrix<f64> {
        self.inner().stiffness()
    }
    fn damping_parts(&self) -> Option<model_core::model::DampingParts> {
        self.inner().damping_parts()
    }
    fn spec(&self) -> Option<Spec> {
        self.inner().spec()
    }
    fn coefficients(&self) -> Vec<Coefficient> {
        self.inner().coefficients()
    }
    // Every method the inner models may override is delegated (a default here would hide
    // their exact derivatives from the sensitivities).
    fn derivatives(&self, index: usize) -> Option<model_core::model::Derivatives> {
        self.inner().derivatives(index)
    }
    fn groups(&self) -> Option<(model_core::assembly::Groups<'_>, Vec<f64>)> {
        self.inner().groups()
    }
    fn has_modal_damping(&self) -> bool {
        self.inner().has_modal_damping()
    }
    fn reassemble<'r>(
        &self,
        r: &'r mut model_core::assembly::Reassembly,
    ) -> &'r model_core::StiffnessParts {
        self.inner().reassemble(r)
    }
    fn set_coefficient(&mut self, name: &str, value: f64) -> Result<(), CoefficientError> {
        match self {
            BrakeModel::Spec(m) => m.set_coefficient(name, value),
            BrakeModel::Matrices(m) => m.set_coefficient(name, value),
        }
    }
}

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

impl BrakeArgs {
    /// Loads the spec of a beam brake and applies `--mu` and `--form` (not for `--matrices`).
    pub fn load(&self) -> Result<Brake, CliError> {
        if let Some(path) = &self.matrices {
            return Err(CliError::usage(format!(
                "{}: a brake given as matrices has no spec",
                path.display()
            )));
        }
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
        Ok(Brake {
            name: spec.name.clone(),
            spec: Some(spec),
            source,
        })
    }

    /// A usage error when the brake is given as matrices and `command` needs a beam model
    /// (checked before anything is read or solved).
    pub fn needs_beam(&self, command: &str) -> Result<(), CliError> {
        match &self.matrices {
            Some(path) => Err(CliError::usage(format!(
                "squeal {command} needs a beam model (--brake or --spec): {} is given as matrices, \
                 which have no bodies or test functions",
                path.display()
            ))),
            None => Ok(()),
        }
    }

    /// The files the command reads (an output must never replace one).
    pub fn inputs(&self) -> Vec<&Path> {
        self.spec
            .iter()
            .chain(self.matrices.iter())
            .map(PathBuf::as_path)
            .collect()
    }

    /// Loads, checks and assembles the brake (or reads its matrices).
    pub fn model(&self) -> Result<Loaded, CliError> {
        if let Some(path) = &self.matrices {
            return self.matrices(path);
        }
        let brake = self.load()?;
        let spec = brake
            .spec
            .as_ref()
            .ok_or_else(|| CliError::usage("no spec"))?;
        let model = RuntimeModel::new(spec).map_err(|p| CliError::from(p).within(&brake.source))?;
        Ok(Loaded {
            brake,
            model: BrakeModel::Spec(Box::new(model)),
        })
    }

    /// Reads a brake given as matrices; `--mu` sets its coefficient `mu`, `--form` is refused.
    fn matrices(&self, path: &Path) -> Result<Loaded, CliError> {
        let source = path.display().to_string();
        if self.form.is_some() {
            return Err(CliError::usage(format!(
                "--form: {source} is given as matrices; the moment form is part of a beam model"
            )));
        }
        let mut model = MatrixModel::load(path).map_err(|e| CliError::usage(e.to_string()))?;
        if let Some(mu) = self.mu {
            model
                .set_coefficient("mu", mu)
                .map_err(|e| CliError::from(e).within(format!("--mu {}", format::value(mu))))?;
        }
        Ok(Loaded {
            brake: Brake {
                name: model.name().to_string(),
                spec: None,
                source,
            },
            model: BrakeModel::Matrices(model),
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

/// Reads at most `limit` bytes of a regular file; anything else (a device, a directory, a FIFO,
/// a larger file) is refused before reading.
pub fn read_limited(path: &Path, what: &str, limit: u64) -> Result<String, CliError> {
    let shown = path.display();
    let cannot = |e: std::io::Error| CliError::usage(format!("cannot read {what} {shown}: {e}"));
    let meta = std::fs::metadata(path).map_err(cannot)?;
    if !meta.is_file() {
        return Err(CliError::usage(format!(
            "cannot read {what} {shown}: not a regular file"
        )));
    }
    if meta.len() > limit {
        return Err(CliError::usage(format!(
            "{what} {shown} is {} bytes; the limit is {limit}",
            meta.len()
        )));
    }
    let file = std::fs::File::open(path).map_err(cannot)?;
    let mut text = String::new();
    // The size may change between the check and the read: never read past the limit.
    file.take(limit + 1)
        .read_to_string(&mut text)
        .map_err(cannot)?;
    if text.len() as u64 > limit {
        return Err(CliError::usage(format!(
            "{what} {shown} is larger than the limit of {limit} bytes"
        )));
    }
    Ok(text)
}

/// Reads and parses a TOML spec file, reporting every problem with its field path.
pub fn read_spec(path: &Path) -> Result<Spec, CliError> {
    let text = read_limited(path, "spec file", MAX_SPEC_BYTES)?;
    // `base = "file.toml"` merged and unit strings (`"250 mm"`) converted to SI first.
    let text = model_core::variant::prepare_text(path, &text)
        .map_err(|e| CliError::usage(e.to_string()))?;
    parse_spec(&text).map_err(|problems| {
        // A machine-made file can hold thousands of problems: the first ones show the pattern.
        let shown = problems.len().min(MAX_PROBLEMS);
        let mut text = problems[..shown].join("\n  ");
        if problems.len() > shown {
            text.push_str(&format!("\n  ... and {} more", problems.len() - shown));
        }
        CliError::usage(format!(
            "{} is not a valid brake spec:\n  {text}",
            path.display()
        ))
    })
}

/// Most problems of a spec file listed in one message.
pub const MAX_PROBLEMS: usize = 100;

/// Parses a spec: the TOML syntax first, then each body, lining, spring and parameter on its
/// own, so that every one with a problem is reported, each under its path.
pub fn parse_spec(text: &str) -> Result<Spec, Vec<String>> {
    let table: toml::Table = toml::from_str(text).map_err(|e| vec![e.to_string()])?;
    let mut problems = Vec::new();
    let mut top = table.clone();
    for key in ["bodies", "linings", "springs", "params"] {
        let Some(value) = top.get_mut(key) else {
            continue;
        };
        let toml::Value::Array(items) = value else {
            problems.push(format!(
                "{key}: expected an array of tables ([[{key}]]), got {}",
                got(value)
            ));
            *value = toml::Value::Array(vec![]);
            continue;
        };
        for (i, item) in items.iter().enumerate() {
            let name = item
                .get("name")
                .and_then(toml::Value::as_str)
                .map(str::to_string);
            let at = match (&name, key) {
                (Some(n), "bodies") => format!("bodies.{n}"),
                (Some(n), "params") => format!("params.{n}"),
                _ => format!("{key}[{i}]"),
            };
            let result = match key {
                "bodies" => check_body(item),
                "linings" => every_problem(item, &templates::lining()),
                "springs" => every_problem(item, &templates::spring()),
                _ => every_problem(item, &templates::param()),
            };
            problems.extend(result.iter().map(|p| join(&at, p)));
        }
        *value = toml::Value::Array(vec![]);
    }
    // The `[damping]` table field by field, then the top level without its lists and that
    // table: unknown keys, `name`, `doc`.
    if let Some(damping) = top.get_mut("damping") {
        let found = every_problem(damping, &templates::damping());
        problems.extend(found.iter().map(|p| join("damping", p)));
        *damping = toml::Value::try_from(templates::damping())
            .map_err(|e| vec![format!("damping: {e}")])?;
    }
    problems.extend(every_problem(&toml::Value::Table(top), &templates::spec()));
    if !problems.is_empty() {
        return Err(problems);
    }
    // Every part read on its own; the whole reads too (with a message if it somehow does not).
    typed::<Spec>(&toml::Value::Table(table))
}

/// `at.field` from a path prefix and a problem that may start with its own path.
fn join(at: &str, problem: &str) -> String {
    if problem.starts_with(": ") {
        format!("{at}{problem}")
    } else {
        format!("{at}.{problem}")
    }
}

/// A body: its `kind` chosen first, then the kind's fields read with their paths.
fn check_body(item: &toml::Value) -> Vec<String> {
    let Some(t) = item.as_table() else {
        return vec![format!(": expected a table, got {}", got(item))];
    };
    let mut problems = Vec::new();
    match t.get("name") {
        Some(toml::Value::String(_)) => {}
        Some(v) => problems.push(format!("name: expected a string, got {}", got(v))),
        None => problems.push(": missing field `name`".into()),
    }
    let kinds = ["disc", "pad", "rigid"];
    let mut rest = t.clone();
    rest.remove("name");
    let kind = rest.remove("kind");
    let rest = toml::Value::Table(rest);
    let found = match kind.as_ref().map(|k| (k, k.as_str())) {
        None => {
            problems.push(": missing field `kind` (disc, pad or rigid)".into());
            return problems;
        }
        Some((_, Some(k))) => k.to_string(),
        Some((v, None)) => {
            problems.push(format!("kind: expected a string, got {}", got(v)));
            return problems;
        }
    };
    let fields = match found.as_str() {
        "disc" => every_problem(&rest, &templates::disc()),
        "pad" => every_problem(&rest, &templates::pad()),
        "rigid" => every_problem(&rest, &templates::rigid()),
        other => vec![format!(
            "kind: unknown kind `{other}`{}; expected disc, pad or rigid",
            did_you_mean(other, &kinds)
        )],
    };
    problems.extend(fields);
    problems
}

/// The problems of a read, none when it succeeded.
fn problems_of<T>(r: Result<T, Vec<String>>) -> Vec<String> {
    r.err().unwrap_or_default()
}

/// Every problem of reading a `T` from `item`, each with its path inside it.
///
/// serde stops at a struct's first bad field, so when the whole does not read, each of the
/// user's fields is read again on its own: put into `template` (a valid `T` whose other fields
/// stand in for the user's), so that only that field can fail. A field the template has and the
/// user left out is missing when the template without it does not read. A valid item costs one
/// read; a bad one a read per field (a fixed, small number).
fn every_problem<T: Serialize + DeserializeOwned>(item: &toml::Value, template: &T) -> Vec<String> {
    let Err(first) = typed::<T>(item) else {
        return Vec::new();
    };
    let (Some(user), Ok(toml::Value::Table(base))) =
        (item.as_table(), toml::Value::try_from(template))
    else {
        return first;
    };
    let probe = |table: toml::Table| problems_of(typed::<T>(&toml::Value::Table(table)));
    let mut problems = Vec::new();
    for (key, value) in user {
        let mut one = base.clone();
        one.insert(key.clone(), value.clone());
        problems.extend(probe(one));
    }
    for key in base.keys().filter(|k| !user.contains_key(*k)) {
        let mut without = base.clone();
        without.remove(key);
        problems.extend(probe(without));
    }
    // A problem only the whole shows (none is known) is still reported.
    if problems.is_empty() {
        first
    } else {
        problems
    }
}

/// Valid parts of a spec, into which [`every_problem`] puts one field of the user's at a time.
/// Struct literals, so that a field added to the spec types must be added here too.
mod templates {
    use model_core::spec::{
        Damping, Disc, Lining, MomentForm, Pad, Param, Rigid, Rotation, Side, Spec, Spring, Value,
    };

    /// A number field's stand-in.
    fn one() -> Value {
        Value::Num(1.0)
    }

    /// The top level, without lists.
    pub fn spec() -> Spec {
        Spec {
            name: "template".into(),
            doc: String::new(),
            params: vec![],
            bodies: vec![],
            linings: vec![],
            springs: vec![],
            damping: None,
        }
    }

    /// A `[damping]` table.
    pub fn damping() -> Damping {
        Damping {
            alpha: one(),
            beta: one(),
        }
    }

    /// A `[[params]]` entry.
    pub fn param() -> Param {
        Param {
            name: "p".into(),
            value: 1.0,
        }
    }

    /// A disc's fields besides `name` and `kind`.
    pub fn disc() -> Disc {
        Disc {
            length: 1.0,
            ei: one(),
            mass: one(),
            thickness: one(),
            foundation: one(),
            functions: 2,
            damping_ratio: None,
            loss_factor: None,
        }
    }

    /// A pad's fields besides `name` and `kind`.
    pub fn pad() -> Pad {
        Pad {
            side: Side::Plus,
            length: 1.0,
            centre: 0.0,
            ei: one(),
            mass: one(),
            offset: one(),
            functions: 2,
            damping_ratio: None,
            loss_factor: None,
        }
    }

    /// A rigid body's fields besides `name` and `kind`.
    pub fn rigid() -> Rigid {
        Rigid {
            mass: one(),
            pitch: None,
            centre: 0.0,
        }
    }

    /// A `[[linings]]` entry.
    pub fn lining() -> Lining {
        Lining {
            disc: "disc".into(),
            pad: "pad".into(),
            stiffness: one(),
            friction: one(),
            preload: one(),
            span: None,
            form: MomentForm::Paper,
            rotation: Rotation::Forward,
            lining_deformation: true,
            follower_force: true,
            damping: None,
        }
    }

    /// A `[[springs]]` entry.
    pub fn spring() -> Spring {
        Spring {
            a: "a".into(),
            b: "b".into(),
            at: vec![0.0],
            at_b: None,
            stiffness: vec![one()],
            damping: None,
        }
    }
}

/// Reads `T` from a TOML value; on failure the problem with its path inside the value.
fn typed<T: DeserializeOwned>(value: &toml::Value) -> Result<T, Vec<String>> {
    serde_path_to_error::deserialize::<_, T>(value.clone()).map_err(|e| {
        let path = e.path().to_string();
        let message = plain(&e.inner().to_string());
        if path == "." || path.is_empty() {
            vec![format!(": {message}")]
        } else {
            vec![format!("{path}: {message}")]
        }
    })
}

/// How a TOML value is named in a message: its text for scalars, its kind otherwise.
fn got(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => format!("the string {s:?}"),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => f.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::Datetime(d) => format!("the date {d}"),
        toml::Value::Array(_) => "an array".into(),
        toml::Value::Table(_) => "a table".into(),
    }
}

/// serde's messages in the words of a spec file: `invalid type: floating point `20.5`, expected
/// usize` becomes `expected an integer, got 20.5`; unknown fields get a did-you-mean.
fn plain(message: &str) -> String {
    // toml appends `in `key`` lines; the path already says where.
    let first: Vec<&str> = message
        .lines()
        .filter(|l| !l.trim_start().starts_with("in `"))
        .collect();
    let message = first.join(" ");
    let message = message.trim().trim_end_matches('.');
    let expected = |e: &str| -> String {
        match e.trim() {
            "usize" | "u32" | "u64" | "u8" | "u16" => "an integer >= 0".into(),
            "i64" | "i32" => "an integer".into(),
            "f64" | "f32" => "a number".into(),
            "a boolean" | "bool" => "true or false".into(),
            "a string" => "a string".into(),
            other => other.to_string(),
        }
    };
    let got_text = |g: &str| -> String {
        let g = g.trim();
        for (kind, shown) in [
            ("floating point ", ""),
            ("integer ", ""),
            ("boolean ", ""),
            ("string ", "the string "),
        ] {
            if let Some(v) = g.strip_prefix(kind) {
                return format!("{shown}{}", v.trim_matches('`'));
            }
        }
        match g {
            "sequence" => "an array".into(),
            "map" => "a table".into(),
            other => other.to_string(),
        }
    };
    for prefix in ["invalid type: ", "invalid value: "] {
        if let Some(rest) = message.strip_prefix(prefix) {
            if let Some((g, e)) = rest.split_once(", expected ") {
                return format!("expected {}, got {}", expected(e), got_text(g));
            }
        }
    }
    if let Some(rest) = message.strip_prefix("unknown field `") {
        if let Some((name, tail)) = rest.split_once('`') {
            let known: Vec<&str> = tail
                .split('`')
                .skip(1)
                .step_by(2)
                .filter(|s| !s.is_empty())
                .collect();
            let hint = did_you_mean(name, &known);
            return format!(
                "unknown field `{name}`{hint}; expected {}",
                if known.is_empty() {
                    "no fields".to_string()
                } else {
                    known.join(", ")
                }
            );
        }
    }
    if let Some(rest) = message.strip_prefix("unknown variant `") {
        if let Some((name, tail)) = rest.split_once('`') {
            let known: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
            return format!(
                "unknown value `{name}`{}; expected {}",
                did_you_mean(name, &known),
                known.join(" or ")
            );
        }
    }
    if message.starts_with("data did not match any variant of untagged enum Value") {
        return "expected a number or the name of a [[params]] entry".into();
    }
    message.to_string()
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
        .map(|&v| format::value(v))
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

#[cfg(test)]
mod tests {
    use super::*;

    fn example() -> String {
        crate::cli::spec::to_toml(&brakes::calibrated()).unwrap()
    }

    #[test]
    fn the_example_reads_back() {
        assert_eq!(parse_spec(&example()).unwrap(), brakes::calibrated());
    }

    #[test]
    fn every_problem_is_named_by_its_path() {
        // The second `functions = 20` is the outer pad's; `thickness` is the disc's.
        let text = example();
        let at = text.match_indices("functions = 20").nth(1).unwrap().0;
        let text = format!("{}functions = 20.5{}", &text[..at], &text[at + 14..]).replacen(
            "thickness =",
            "thicknes =",
            1,
        );
        let problems = parse_spec(&text).unwrap_err();
        let all = problems.join("\n");
        assert!(
            all.contains("bodies.outer.functions: expected an integer >= 0, got 20.5"),
            "{all}"
        );
        assert!(
            all.contains(
                "bodies.disc.thicknes: unknown field `thicknes` (did you mean `thickness`?)"
            ),
            "{all}"
        );
        assert!(problems.len() >= 2, "{all}");
    }

    #[test]
    fn every_field_of_every_item_is_checked_in_one_read() {
        // Three type errors in two bodies, an unknown and a missing field in a lining, a bad
        // Rayleigh factor and a bad parameter: each one named, none hiding another.
        let text = example()
            .replacen("functions = 20", "functions = 20.5", 2)
            .replacen("length = 0.25", "length = \"abc\"", 1)
            .replacen("mass = 30.32", "mass = true", 1)
            .replacen("preload = \"n0\"", "preloda = \"n0\"", 1)
            .replacen("value = 1e5", "value = \"x\"", 1)
            .replacen(
                "[[params]]\nname = \"mu\"",
                "[damping]\nalpha = \"q\"\nbeta = [1]\n\n[[params]]\nname = \"mu\"",
                1,
            );
        let problems = parse_spec(&text).unwrap_err();
        let all = problems.join("\n");
        for expected in [
            "bodies.disc.functions: expected an integer >= 0, got 20.5",
            "bodies.disc.mass: expected a number or the name of a [[params]] entry",
            "bodies.outer.functions: expected an integer >= 0, got 20.5",
            "bodies.outer.length: expected a number, got the string \"abc\"",
            "linings[0].preloda: unknown field `preloda` (did you mean `preload`?)",
            "linings[0]: missing field `preload`",
            "params.n0.value: expected a number, got the string \"x\"",
            "damping.beta: expected a number or the name",
        ] {
            assert!(all.contains(expected), "`{expected}` not in\n{all}");
        }
        // `alpha = "q"` is a parameter name: valid TOML, left for the checking stage.
        assert_eq!(problems.len(), 8, "{all}");
    }

    #[test]
    fn bad_kinds_and_values_are_named() {
        let text = example().replacen("kind = \"pad\"", "kind = \"pda\"", 1);
        let all = parse_spec(&text).unwrap_err().join("\n");
        assert!(
            all.contains("unknown kind `pda` (did you mean `pad`?)"),
            "{all}"
        );
        let text = example().replacen("friction = \"mu\"", "friction = true", 1);
        let all = parse_spec(&text).unwrap_err().join("\n");
        assert!(
            all.contains("linings[0].friction: expected a number or the name"),
            "{all}"
        );
    }

    /// A 2-dof matrix model: `M = I`, `K = diag(1, 4) + mu [[0, -1], [0, 0]]`.
    fn two_dof() -> BrakeModel {
        use model_core::matrix_model::MatrixPart;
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
        BrakeModel::Matrices(
            MatrixModel::new(
                "two",
                nalgebra::DMatrix::identity(2, 2),
                k,
                None,
                vec![part],
            )
            .unwrap(),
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
        }
    }

    #[test]
    fn the_model_enum_delegates_what_the_inner_model_overrides() {
        let Loaded { model, .. } = calibrated().model().unwrap();
        let BrakeModel::Spec(inner) = &model else {
            panic!("a spec brake")
        };
        assert!(inner.derivatives(0).is_some());
        assert!(model.derivatives(0).is_some());
        assert_eq!(model.stiffness(), inner.stiffness());
        assert_eq!(model.coefficients(), inner.coefficients());
    }

    #[test]
    fn units_come_from_the_fields_a_coefficient_sets() {
        let Loaded { brake, model } = calibrated().model().unwrap();
        let unit = |name: &str| unit_of(&brake, &model, name);
        assert_eq!(unit("mu").as_deref(), Some("-"));
        assert_eq!(unit("k_p6").as_deref(), Some("N/m"));
        assert_eq!(unit("k_l").as_deref(), Some("N/m^2"));
        assert_eq!(unit("t").as_deref(), Some("m"));
        assert_eq!(unit("bodies.disc.ei").as_deref(), Some("N m^2"));
        assert_eq!(unit("bodies.disc.mass").as_deref(), Some("kg/m"));
        assert_eq!(unit("bodies.housing.mass").as_deref(), Some("kg"));
        assert_eq!(unit("bodies.disc.foundation").as_deref(), Some("N/m^2"));
        assert_eq!(unit("nope"), None);
    }

    #[test]
    fn syntax_errors_keep_their_line() {
        let all = parse_spec("name = \n").unwrap_err().join("\n");
        assert!(all.contains("line 1"), "{all}");
    }
}
