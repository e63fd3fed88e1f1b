//! The brake: its name, where it came from (with the SHA-256 of the file read), its size, its
//! parameters with units and the damping it declares.

use super::html::{self, Section, Table};
use super::Context;
use crate::cli::brake::{form_text, mu_text, params, params_units};
use crate::cli::error::CliError;
use crate::cli::format;
use model_core::spec::{BodyKind, Spec, Value};
use model_core::Model;
use sha2::{Digest, Sha256};
use std::path::Path;

/// The SHA-256 of a file, as lowercase hex; the error names the file.
pub fn sha256_of(path: &Path) -> Result<String, CliError> {
    let bytes = std::fs::read(path).map_err(|e| {
        CliError::usage(format!(
            "{}: {e}",
            model_core::__private::brake::shown(path)
        ))
    })?;
    Ok(Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect())
}

/// A spec value as written: a number or the parameter it names.
fn value_text(v: &Value) -> String {
    match v {
        Value::Num(x) => format::value(*x),
        Value::Param(name) => name.clone(),
    }
}

/// Every damping declaration of a spec, one line each.
fn damping_lines(spec: &Spec) -> Vec<String> {
    let mut out = Vec::new();
    if let Some(d) = &spec.damping {
        out.push(format!(
            "Rayleigh damping: alpha {} 1/s, beta {} s",
            value_text(&d.alpha),
            value_text(&d.beta)
        ));
    }
    for b in &spec.bodies {
        let (zeta, eta) = match &b.kind {
            BodyKind::Disc(d) => (&d.damping_ratio, &d.loss_factor),
            BodyKind::Pad(p) => (&p.damping_ratio, &p.loss_factor),
            BodyKind::Rigid(_) => continue,
        };
        if let Some(z) = zeta {
            out.push(format!("{}: modal damping ratio {}", b.name, value_text(z)));
        }
        if let Some(e) = eta {
            out.push(format!("{}: loss factor {}", b.name, value_text(e)));
        }
    }
    for (i, l) in spec.linings.iter().enumerate() {
        if let Some(c) = &l.damping {
            out.push(format!(
                "lining {}: dashpot {} N s/m^2",
                i + 1,
                value_text(c)
            ));
        }
    }
    for (i, s) in spec.springs.iter().enumerate() {
        if let Some(c) = &s.damping {
            let v: Vec<String> = c.iter().map(value_text).collect();
            out.push(format!("spring {}: dashpot {} N s/m", i + 1, v.join(", ")));
        }
    }
    out
}

/// Non-zero entries of a dense matrix.
fn nnz(m: &nalgebra::DMatrix<f64>) -> usize {
    m.iter().filter(|x| **x != 0.0).count()
}

/// The brake section.
pub fn section(cx: &Context) -> Result<Section, CliError> {
    let s = cx.solved;
    let args = &cx.args.brake;
    let (kind, file) = match (&args.matrices, &args.spec) {
        (Some(p), _) => ("matrices (TOML manifest of Matrix Market files)", Some(p)),
        (None, Some(p)) => ("spec file", Some(p)),
        (None, None) => ("built-in parameter set", None),
    };
    let mut facts = vec![
        ("name", s.brake.name.clone()),
        ("source", format!("{} ({kind})", s.brake.source)),
    ];
    if let Some(p) = file {
        facts.push(("SHA-256", sha256_of(p)?));
    }
    facts.push(("degrees of freedom", s.model.ndof().to_string()));
    facts.push(("friction coefficient", mu_text(&s.brake, &s.model)));
    facts.push(("moment form", form_text(&s.brake).to_string()));
    match &s.brake.spec {
        Some(spec) => {
            let lines = damping_lines(spec);
            facts.push((
                "damping declared",
                if lines.is_empty() {
                    "none (undamped)".into()
                } else {
                    lines.join("; ")
                },
            ));
        }
        None => {
            let (m, k) = (s.model.mass(), s.model.stiffness());
            facts.push((
                "matrices",
                format!(
                    "{} x {}; non-zeros: mass {}, stiffness {}; damping {}",
                    m.nrows(),
                    m.ncols(),
                    nnz(&m),
                    nnz(&k),
                    if s.model.damping_parts().is_some() {
                        "given"
                    } else {
                        "none"
                    }
                ),
            ));
        }
    }
    facts.push((
        "solver",
        "dense complex eigen-solution of s^2 M + s C + K (every eigenpair with its residual and error bound)".into(),
    ));
    let mut body = html::facts(&facts);
    let values = params(&s.brake, &s.model);
    let units = params_units(&s.brake, &s.model);
    if !values.is_empty() {
        body.push_str("<h3>Parameters</h3>\n");
        let mut t = Table::new(&[("<parameter", ""), ("value", "SI"), ("<unit", "")]);
        for (name, v) in values {
            let unit = match units.get(&name).and_then(Option::as_deref) {
                Some("-") => "dimensionless".to_string(),
                Some(u) => u.to_string(),
                None => "unknown".into(),
            };
            t.row("", vec![name, format::value(v), unit]);
        }
        body.push_str(&t.html());
    }
    Ok(Section {
        id: "brake",
        title: "The brake",
        body,
    })
}
