//! The TOML manifest of a matrix model, as written (docs/model.md, section 9): files, the
//! declared coefficients, and the parts with their factors, turned into a build plan.
//!
//! ```toml
//! name = "devx6"
//! mass = "M1.mtx"                # a file, or a list of files summed
//! stiffness = "K1.mtx"           # the constant part(s) of K
//! damping = ["D1.mtx"]           # optional: the constant part(s) of C
//! [coefficients]                 # the coefficients factors use, with their values
//! omega = 12.566370614359172
//! friction = 1.0
//! [[parts]]                      # K += factor * (sum of the files)
//! name = "KGeo"
//! stiffness = "KGeo.mtx"
//! factor = "omega^2"
//! [[parts]]                      # the manifest of old: one coefficient per part
//! coefficient = "mu"
//! value = 0.3
//! stiffness = "K_mu.mtx"
//! ```

use super::build::{self, Plan, PlanPart, Source};
use super::factor::{self, Factor};
use super::{
    MatrixModel, MatrixModelError, Which, MAX_FILES_PER_PART, MAX_MANIFEST_BYTES, MAX_PARTS,
};
use crate::coefficient::Rule;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};

/// One file or a list of files, summed.
#[derive(Debug, Default)]
struct Files(Vec<PathBuf>);

impl<'de> Deserialize<'de> for Files {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Files, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Files;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a file name or a list of file names")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<Files, E> {
                Ok(Files(vec![PathBuf::from(s)]))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Files, A::Error> {
                let mut v = Vec::new();
                while let Some(p) = seq.next_element::<PathBuf>()? {
                    if v.len() == MAX_FILES_PER_PART {
                        return Err(de::Error::custom(format!(
                            "more than {MAX_FILES_PER_PART} files in one list"
                        )));
                    }
                    v.push(p);
                }
                if v.is_empty() {
                    return Err(de::Error::custom("an empty list of files"));
                }
                Ok(Files(v))
            }
        }
        d.deserialize_any(V)
    }
}

/// The manifest file, as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Manifest {
    /// Model name; the manifest's file stem when absent.
    name: Option<String>,
    mass: Files,
    stiffness: Files,
    damping: Option<Files>,
    /// Coefficient names and values, in slot order.
    #[serde(default)]
    coefficients: toml::Table,
    #[serde(default)]
    parts: Vec<ManifestPart>,
}

/// One `[[parts]]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ManifestPart {
    /// Names the part in messages.
    name: Option<String>,
    /// The manifest of old: the part's own coefficient (factor `coefficient`)...
    coefficient: Option<String>,
    /// ... and its value.
    value: Option<f64>,
    /// A number or an expression (module `factor`).
    factor: Option<toml::Value>,
    stiffness: Option<Files>,
    damping: Option<Files>,
}

/// Refuses more parts than [`MAX_PARTS`].
pub(super) fn check_part_count(file: &str, count: usize) -> Result<(), MatrixModelError> {
    if count > MAX_PARTS {
        return Err(MatrixModelError::TooManyParts {
            file: file.into(),
            count,
            limit: MAX_PARTS,
        });
    }
    Ok(())
}

/// Reads the manifest at `path` and builds its model.
pub(super) fn load(path: &Path) -> Result<MatrixModel, MatrixModelError> {
    let file = crate::brake::shown(path);
    let text = build::read_limited(path, MAX_MANIFEST_BYTES)?;
    let m: Manifest = toml::from_str(&text).map_err(|e| MatrixModelError::Manifest {
        file: file.clone(),
        message: crate::brake::reader::toml_message(&text, &e),
    })?;
    check_part_count(&file, m.parts.len())?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let sources =
        |f: Files| -> Vec<Source> { f.0.into_iter().map(|p| Source::File(dir.join(p))).collect() };
    let name = m.name.clone().unwrap_or_else(|| {
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "matrices".into())
    });
    let mut coefficients = declared(&file, &m.coefficients)?;
    let declared_count = coefficients.len();
    // Old-style parts declare their coefficient; they come after the table's, in part order.
    for p in &m.parts {
        if let (Some(c), Some(v)) = (&p.coefficient, p.value) {
            coefficients.push((c.clone(), v));
        }
    }
    let names: Vec<String> = coefficients.iter().map(|c| c.0.clone()).collect();
    let mut plan = Plan {
        manifest: file.clone(),
        name,
        coefficients: Vec::new(),
        mass: sources(m.mass),
        parts: vec![PlanPart {
            label: "stiffness".into(),
            which: Which::Stiffness,
            factor: Factor::one(),
            sources: sources(m.stiffness),
        }],
    };
    if let Some(d) = m.damping {
        plan.parts.push(PlanPart {
            label: "damping".into(),
            which: Which::Damping,
            factor: Factor::one(),
            sources: sources(d),
        });
    }
    let mut own = declared_count;
    for (k, p) in m.parts.into_iter().enumerate() {
        let label = p
            .name
            .clone()
            .or_else(|| p.coefficient.clone())
            .unwrap_or_else(|| (k + 1).to_string());
        let factor = part_factor(&file, &label, &p, &names, &mut own)?;
        if p.stiffness.is_none() && p.damping.is_none() {
            return Err(MatrixModelError::EmptyPart { file, name: label });
        }
        for (which, files) in [(Which::Stiffness, p.stiffness), (Which::Damping, p.damping)] {
            if let Some(f) = files {
                plan.parts.push(PlanPart {
                    label: label.clone(),
                    which,
                    factor: factor.clone(),
                    sources: sources(f),
                });
            }
        }
    }
    plan.coefficients = with_rules(&file, coefficients, &plan.parts)?;
    build::build(plan)
}

/// The `[coefficients]` table: names and numeric values, in the order written.
fn declared(file: &str, table: &toml::Table) -> Result<Vec<(String, f64)>, MatrixModelError> {
    table
        .iter()
        .map(|(name, v)| {
            let value = match v {
                toml::Value::Float(x) => *x,
                toml::Value::Integer(i) => *i as f64,
                other => {
                    return Err(MatrixModelError::Manifest {
                        file: file.into(),
                        message: format!(
                            "coefficients.{name}: expected a number, got {}",
                            other.type_str()
                        ),
                    })
                }
            };
            Ok((name.clone(), value))
        })
        .collect()
}

/// A part's factor: its own coefficient (the old way; `own` is its slot, counted up), its
/// `factor` read against the coefficient `names`, or 1.
fn part_factor(
    file: &str,
    label: &str,
    p: &ManifestPart,
    names: &[String],
    own: &mut usize,
) -> Result<Factor, MatrixModelError> {
    let bad = |message: &str| MatrixModelError::BadPart {
        file: file.into(),
        part: label.into(),
        message: message.into(),
    };
    match (&p.coefficient, p.value, &p.factor) {
        (Some(_), Some(_), None) => {
            *own += 1;
            Ok(Factor::coefficient(*own - 1))
        }
        (Some(_), _, Some(_)) => Err(bad(
            "give `coefficient` and `value`, or a `factor`, not both",
        )),
        (Some(c), None, None) => Err(bad(&format!("coefficient `{c}` needs a `value`"))),
        (None, Some(_), _) => Err(bad("`value` needs a `coefficient`")),
        (None, None, None) => Ok(Factor::one()),
        (None, None, Some(f)) => factor_of(file, label, f, names),
    }
}

/// A `factor` value: a number, or an expression read against the declared `names`.
fn factor_of(
    file: &str,
    label: &str,
    f: &toml::Value,
    names: &[String],
) -> Result<Factor, MatrixModelError> {
    let error = |factor: String, message: String| MatrixModelError::BadFactor {
        file: file.into(),
        part: label.into(),
        factor,
        message,
    };
    let constant = |x: f64| {
        if x.is_finite() {
            Ok(Factor {
                constant: x,
                powers: Vec::new(),
            })
        } else {
            Err(error(x.to_string(), "not finite".into()))
        }
    };
    match f {
        toml::Value::Float(x) => constant(*x),
        toml::Value::Integer(i) => constant(*i as f64),
        toml::Value::String(s) => {
            let index = |name: &str| {
                names.iter().position(|n| n == name).ok_or_else(|| {
                    let known: Vec<&str> = names.iter().map(String::as_str).collect();
                    format!(
                        "unknown coefficient `{name}`{}",
                        crate::suggest::did_you_mean(name, &known)
                    )
                })
            };
            factor::parse(s, &index).map_err(|e| error(s.chars().take(60).collect(), e.0))
        }
        other => Err(error(
            other.to_string(),
            "a factor is a number or a string such as \"-omega^2\"".into(),
        )),
    }
}

/// The coefficients with their rules (`mu` a friction coefficient, `friction` a scale >= 0,
/// one a factor raises to a negative power > 0, any other finite); a declared coefficient
/// no factor uses is refused (a misspelt name would otherwise do nothing).
fn with_rules(
    file: &str,
    coefficients: Vec<(String, f64)>,
    parts: &[PlanPart],
) -> Result<Vec<(String, f64, Rule)>, MatrixModelError> {
    coefficients
        .into_iter()
        .enumerate()
        .map(|(k, (name, value))| {
            let powers = parts
                .iter()
                .flat_map(|p| p.factor.powers.iter())
                .filter(|(s, _)| *s == k);
            let (mut used, mut negative) = (false, false);
            for &(_, e) in powers {
                used = true;
                negative |= e < 0;
            }
            if !used {
                return Err(MatrixModelError::UnusedCoefficient {
                    file: file.into(),
                    name,
                });
            }
            let rule = match name.as_str() {
                "mu" => Rule::Friction,
                _ if negative => Rule::Positive,
                "friction" => Rule::NonNegative,
                _ => Rule::Finite,
            };
            Ok((name, value, rule))
        })
        .collect()
}
