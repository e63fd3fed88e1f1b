//! The passes over a TOML spec document: unit strings to SI numbers at load time
//! ([`normalize_units`]) and back ([`with_units`]), with the dimension of each parameter.

use super::dimension::Dimension;
use super::fields::{fields, FieldKind, Section};
use super::parse::{is_quantity, parse, parse_as};
use std::fmt;

/// A unit problem found while normalising a spec document, with its field path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnitProblem {
    /// Field path, e.g. `bodies.outer.length` or `springs[3].stiffness[2]`.
    pub path: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for UnitProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.path, self.message)
    }
}

/// Where a parameter's dimension was fixed: by its own unit or by a first use.
struct ParamDim {
    dimension: Dimension,
    /// `its value at params.k_l is in N/m^2` or `as a lining stiffness per length (N/m^2) at ...`.
    origin: String,
}

/// The dimension of each named parameter, from its own unit or its first use: one record
/// shared by the TOML pass and `brake_model!`.
#[derive(Default)]
pub struct ParamDimensions(std::collections::HashMap<String, ParamDim>);

impl ParamDimensions {
    /// A parameter whose value was written with a unit (at `path`, e.g. `params.k_l`).
    pub fn declare(&mut self, name: &str, dimension: Dimension, path: &str) {
        let origin = format!("its value at {path} is in {dimension}");
        self.0
            .insert(name.to_string(), ParamDim { dimension, origin });
    }

    /// A use of parameter `name` at `path`, where `kind` is expected: an error naming both
    /// dimensions when an earlier use or the parameter's own unit says otherwise.
    pub fn use_at(&mut self, name: &str, kind: FieldKind, path: &str) -> Result<(), String> {
        let d = kind.dimension();
        match self.0.get(name) {
            Some(p) if p.dimension != d => Err(format!(
                "parameter `{name}` is used here as {}, but {}",
                kind.describe(),
                p.origin
            )),
            Some(_) => Ok(()),
            None => {
                let origin = format!("as {} at {path}", kind.describe());
                self.0.insert(
                    name.to_string(),
                    ParamDim {
                        dimension: d,
                        origin,
                    },
                );
                Ok(())
            }
        }
    }

    /// The dimension known for `name`, if any.
    pub fn get(&self, name: &str) -> Option<Dimension> {
        self.0.get(name).map(|p| p.dimension)
    }
}

/// The state of one pass over a spec document.
#[derive(Default)]
struct Normalizer {
    params: ParamDimensions,
    problems: Vec<UnitProblem>,
    /// The reverse pass ([`with_units`]): numbers become strings with their SI unit.
    annotate: bool,
}

impl Normalizer {
    fn problem(&mut self, path: &str, message: String) {
        self.problems.push(UnitProblem {
            path: path.to_string(),
            message,
        });
    }

    /// Converts a unit string to its SI number (checked against `kind`), or records a
    /// parameter use; numbers and other values are left alone.
    fn value(&mut self, path: &str, kind: FieldKind, v: &mut toml::Value) {
        match v {
            toml::Value::Array(items) => {
                for (i, item) in items.iter_mut().enumerate() {
                    self.value(&format!("{path}[{i}]"), kind, item);
                }
            }
            toml::Value::String(s) if is_quantity(s) => match parse_as(s, kind.dimension()) {
                Ok(q) => {
                    if let Some(d) = q.dimension {
                        if let Err(m) = kind.check(d) {
                            self.problem(path, m);
                            return;
                        }
                    }
                    *v = toml::Value::Float(q.value);
                }
                Err(e) => self.problem(path, e.to_string()),
            },
            toml::Value::String(name) => self.use_param(path, kind, name.clone()),
            toml::Value::Float(_) | toml::Value::Integer(_) if self.annotate => {
                if let Some(text) = number(v).and_then(|x| annotated(x, kind.dimension())) {
                    *v = toml::Value::String(text);
                }
            }
            _ => {}
        }
    }

    /// A parameter used where `kind` is expected: its dimension must agree with earlier uses.
    fn use_param(&mut self, path: &str, kind: FieldKind, name: String) {
        if let Err(m) = self.params.use_at(&name, kind, path) {
            self.problem(path, m);
        }
    }

    /// Normalises the quantity fields of one table of `section`.
    fn table(&mut self, path: &str, section: Section, t: &mut toml::Table) {
        for (field, kind) in fields(section) {
            let Some(v) = t.get_mut(*field) else { continue };
            let p = format!("{path}.{field}");
            match (kind, v) {
                (Some(k), v) => self.value(&p, *k, v),
                (None, toml::Value::Table(sub)) if *field == "pitch" => {
                    self.table(&p, Section::Pitch, sub)
                }
                _ => {}
            }
        }
    }

    /// Converts parameter values with units and records their dimensions.
    fn params(&mut self, params: &mut [toml::Value]) {
        for (i, p) in params.iter_mut().enumerate() {
            let Some(t) = p.as_table_mut() else { continue };
            let name = t.get("name").and_then(|n| n.as_str()).map(str::to_string);
            let path = name
                .as_ref()
                .map_or_else(|| format!("params[{i}]"), |n| format!("params.{n}"));
            let Some(toml::Value::String(s)) = t.get("value") else {
                continue;
            };
            if !is_quantity(s) {
                continue;
            }
            match parse(s) {
                Ok(q) => {
                    if let (Some(d), Some(n)) = (q.dimension, &name) {
                        self.params.declare(n, d, &path);
                    }
                    t.insert("value".into(), toml::Value::Float(q.value));
                }
                Err(e) => self.problem(&path, e.to_string()),
            }
        }
    }
}

impl Normalizer {
    /// Walks every quantity field outside `[[params]]`: bodies, linings, springs, damping.
    fn uses(&mut self, doc: &mut toml::Table) {
        let n = self;
        if let Some(toml::Value::Array(bodies)) = doc.get_mut("bodies") {
            for (i, b) in bodies.iter_mut().enumerate() {
                let Some(t) = b.as_table_mut() else { continue };
                let path = match t.get("name").and_then(|n| n.as_str()) {
                    Some(name) => format!("bodies.{name}"),
                    None => format!("bodies[{i}]"),
                };
                // An unknown or missing kind is reported when the spec is read.
                let kind = t.get("kind").and_then(|k| k.as_str()).unwrap_or("");
                if let Some(section) = Section::of_body(kind) {
                    n.table(&path, section, t);
                }
            }
        }
        for (key, section) in [("linings", Section::Lining), ("springs", Section::Spring)] {
            if let Some(toml::Value::Array(items)) = doc.get_mut(key) {
                for (i, item) in items.iter_mut().enumerate() {
                    if let Some(t) = item.as_table_mut() {
                        n.table(&format!("{key}[{i}]"), section, t);
                    }
                }
            }
        }
        if let Some(toml::Value::Table(t)) = doc.get_mut("damping") {
            n.table("damping", Section::Damping, t);
        }
    }
}

/// A number as an SI quantity string (`"0.25 m"`, `"4.09e9 N/m"`); `None` when dimensionless.
fn annotated(x: f64, d: Dimension) -> Option<String> {
    if d == Dimension::NONE {
        return None;
    }
    // Both forms are shortest round-trip, so the string reads back to the same f64.
    let a = x.abs();
    let num = if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    };
    Some(format!("{num} {d}"))
}

/// A number bare in TOML, as `f64`.
fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// The reverse of [`normalize_units`]: every number of a quantity field becomes a string with
/// its SI unit (`length = "0.25 m"`), parameters by the dimension of their first use;
/// dimensionless values stay bare. For `squeal spec --units`; reads back to the same spec.
pub fn with_units(value: &mut toml::Value) -> Result<(), Vec<UnitProblem>> {
    let Some(doc) = value.as_table_mut() else {
        return Err(vec![UnitProblem {
            path: String::new(),
            message: "a spec is a table of fields".into(),
        }]);
    };
    let mut n = Normalizer {
        annotate: true,
        ..Normalizer::default()
    };
    n.uses(doc);
    if let Some(toml::Value::Array(params)) = doc.get_mut("params") {
        for p in params.iter_mut().filter_map(toml::Value::as_table_mut) {
            let name = p.get("name").and_then(|n| n.as_str()).unwrap_or("");
            let dim = n.params.get(name);
            let text = p
                .get("value")
                .and_then(number)
                .zip(dim)
                .and_then(|(x, d)| annotated(x, d));
            if let Some(text) = text {
                p.insert("value".into(), toml::Value::String(text));
            }
        }
    }
    if n.problems.is_empty() {
        Ok(())
    } else {
        Err(n.problems)
    }
}

/// Converts every unit string of a spec document to its SI number, once, at load time.
///
/// Walks the known quantity fields (the table of [`fields`]); a string that starts with a
/// number is a quantity (`length = "250 mm"`), checked against the field's dimension; any other
/// string is a parameter name and is left alone, its dimension taken from its own unit or its
/// first use. Bare numbers are SI and unchecked. Every problem is reported, each with its path.
pub fn normalize_units(value: &mut toml::Value) -> Result<(), Vec<UnitProblem>> {
    let Some(doc) = value.as_table_mut() else {
        return Err(vec![UnitProblem {
            path: String::new(),
            message: "a spec is a table of fields".into(),
        }]);
    };
    let mut n = Normalizer::default();
    if let Some(toml::Value::Array(params)) = doc.get_mut("params") {
        n.params(params);
    }
    n.uses(doc);
    if n.problems.is_empty() {
        Ok(())
    } else {
        Err(n.problems)
    }
}
