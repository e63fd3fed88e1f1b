//! `squeal coefficients`: every runtime coefficient of a brake (what `--param`, `--vs` and
//! `--vary` take), grouped by what owns it, with its unit, current value and rule.

use super::brake::{unit_of, BrakeArgs};
use super::error::CliError;
use super::format;
use super::table::{Align, Table};
use clap::Args;
use model_core::__private::coefficient::{value_fields, Coefficient, Owner};
use model_core::spec::{BodyKind, Spec, Value};
use model_core::{CoefficientId, Model};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Options of `squeal coefficients`.
#[derive(Args, Clone, Debug)]
pub struct CoefficientsArgs {
    #[command(flatten)]
    /// Which brake, and overrides.
    pub brake: BrakeArgs,
}

/// Runs `squeal coefficients` and returns what goes to stdout.
pub fn run(args: &CoefficientsArgs) -> Result<String, CliError> {
    let loaded = args.brake.model()?;
    let model = &loaded.model;
    let coefficients = model.coefficients();
    let mut out = format!(
        "{}: {} runtime coefficients (the names `--param`, `--vs` and `--vary` take)\n",
        loaded.brake.title(),
        coefficients.len()
    );
    let mut groups: BTreeMap<(u8, usize), (String, Vec<&Coefficient>)> = BTreeMap::new();
    for c in &coefficients {
        let (key, title) = group(loaded.brake.spec.as_ref(), c.id);
        groups
            .entry(key)
            .or_insert_with(|| (title, Vec::new()))
            .1
            .push(c);
    }
    for (title, members) in groups.values() {
        let _ = writeln!(out, "\n{title}:");
        let mut t = Table::new(&[
            ("name", "", Align::Left),
            ("value", "", Align::Right),
            ("unit", "", Align::Left),
            ("rule", "", Align::Left),
            ("", "", Align::Left),
        ]);
        for c in members {
            let unit = unit_of(&loaded.brake, model, &c.name).unwrap_or_else(|| "?".into());
            let users = users(loaded.brake.spec.as_ref(), c);
            t.row(vec![
                c.name.clone(),
                format::value(c.value),
                unit,
                c.rule.to_string(),
                users,
            ]);
        }
        out.push_str(&t.render(2));
        if !out.ends_with('\n') {
            out.push('\n');
        }
    }
    Ok(out)
}

/// The group of a coefficient (sort key and title): parameters first, then bodies, linings,
/// springs and the global damping, each in spec order.
fn group(spec: Option<&Spec>, id: CoefficientId) -> ((u8, usize), String) {
    let Some(spec) = spec else {
        return ((0, 0), "Coefficients of the matrix parts".into());
    };
    let CoefficientId::Field { owner, .. } = id else {
        return ((0, 0), "Parameters".into());
    };
    match owner {
        Owner::Body(i) => {
            let kind = match spec.bodies.get(i).map(|b| &b.kind) {
                Some(BodyKind::Disc(_)) => "disc",
                Some(BodyKind::Pad(_)) => "pad",
                _ => "rigid body",
            };
            let name = spec.bodies.get(i).map_or("?", |b| b.name.as_str());
            ((1, i), format!("Body `{name}` ({kind})"))
        }
        Owner::Lining(i) => {
            let l = spec.linings.get(i);
            let (disc, pad) = l.map_or(("?", "?"), |l| (l.disc.as_str(), l.pad.as_str()));
            ((2, i), format!("Lining {i}: `{pad}` on `{disc}`"))
        }
        Owner::Spring { spring, .. } => {
            let s = spec.springs.get(spring);
            let (a, b) = s.map_or(("?", "?"), |s| (s.a.as_str(), s.b.as_str()));
            let n = s.map_or(0, |s| s.at.len());
            let at = if n == 1 { "1 position" } else { "positions" };
            let count = if n == 1 {
                String::new()
            } else {
                format!("{n} ")
            };
            (
                (3, spring),
                format!("Spring {spring}: `{a}` to `{b}`, {count}{at}"),
            )
        }
        Owner::Global => ((4, 0), "Global Rayleigh damping".into()),
    }
}

/// For a parameter, the fields that use it (`used by linings[0].friction, ...`); empty for a
/// field or a parameter no field uses.
fn users(spec: Option<&Spec>, c: &Coefficient) -> String {
    let (Some(spec), CoefficientId::Param(i)) = (spec, c.id) else {
        return String::new();
    };
    let Some(param) = spec.params.get(i) else {
        return String::new();
    };
    let paths: Vec<String> = value_fields(spec)
        .into_iter()
        .filter(|(_, _, v)| matches!(v, Value::Param(p) if *p == param.name))
        .map(|(owner, field, _)| CoefficientId::Field { owner, field }.render(spec))
        .collect();
    match paths.len() {
        0 => "used by no field".into(),
        1..=3 => format!("used by {}", paths.join(", ")),
        n => format!("used by {}, {} and {} more", paths[0], paths[1], n - 2),
    }
}
