//! The stability map: the largest growth rate over two coefficients (`--map`, or by default the
//! two of largest effect on growth in the sensitivity ranking, each from half to 1.5 times its
//! value).

use super::html::{self, Section, Table};
use super::Context;
use crate::cli::brake::unit_of;
use crate::cli::error::CliError;
use crate::cli::format;
use crate::cli::grid::{grid, slot_of, study_error, Axis};
use crate::cli::map_plot::{at, draw};
use crate::cli::plot;
use model_core::studies::{stability_map, StabilityMap};
use std::collections::BTreeMap;

/// Values per axis of the default map.
const DEFAULT_N: (usize, usize) = (13, 9);

/// The two coefficients of largest summed `|p d(Re s)/dp|` over the ranked modes, each from
/// 0.5 to 1.5 times its value (coefficients at zero are left out: no relative range).
fn default_axes(cx: &Context) -> Option<(Axis, Axis)> {
    let mut effect: BTreeMap<&str, (f64, f64)> = BTreeMap::new();
    for m in &cx.ranking {
        for e in &m.effects {
            if e.value != 0.0 && e.value.is_finite() && e.growth_per_relative.is_finite() {
                let entry = effect.entry(&e.coefficient).or_insert((0.0, e.value));
                entry.0 += e.growth_per_relative.abs();
            }
        }
    }
    let mut ranked: Vec<(&str, (f64, f64))> = effect.into_iter().collect();
    ranked.sort_by(|a, b| b.1 .0.total_cmp(&a.1 .0));
    let axis = |(name, (_, v)): (&str, (f64, f64)), n: usize| Axis {
        name: name.to_string(),
        values: grid(0.5 * v, 1.5 * v, n),
    };
    let mut it = ranked.into_iter();
    Some((axis(it.next()?, DEFAULT_N.0), axis(it.next()?, DEFAULT_N.1)))
}

/// The stability-map section.
pub fn section(cx: &Context) -> Result<Section, CliError> {
    let s = cx.solved;
    let (chosen, (x, y)) = match &cx.args.map {
        Some(axes) => (true, axes.clone()),
        None => match default_axes(cx) {
            Some(axes) => (false, axes),
            None => {
                return Ok(Section {
                    id: "map",
                    title: "Stability map",
                    body: html::p("The model has fewer than two non-zero coefficients: no map."),
                })
            }
        },
    };
    let xs = slot_of(&s.model, &x.name, "--map")?;
    let ys = slot_of(&s.model, &y.name, "--map")?;
    let flags = [("--map", x.name.as_str()), ("--map", y.name.as_str())];
    let map = stability_map(&s.model, xs, &x.values, ys, &y.values)
        .map_err(|e| study_error(e, &flags, "stability map"))?;
    if map.max_growth.iter().any(|g| !g.is_finite()) {
        return Err(CliError::failure(
            "stability map: a growth rate is not finite: the result cannot be trusted",
        ));
    }
    let unit = |name: &str| unit_of(&s.brake, &s.model, name);
    let labels = (
        plot::axis_label(&map.a, unit(&map.a).as_deref()),
        plot::axis_label(&map.b, unit(&map.b).as_deref()),
    );
    let svg = plot::svg_string((1000, 720), |root| {
        draw(root, &map, &cx.title, (&labels.0, &labels.1))
    })
    .map_err(|e| CliError::failure(format!("drawing the stability map: {e}")))?;
    let mut body = html::p(&if chosen {
        format!("{} against {}, as asked (--map).", map.a, map.b)
    } else {
        format!(
            "{} against {}: the two coefficients of largest effect on the growth rate of the \
             unstable modes (sensitivity ranking), each from 0.5 to 1.5 times its value. \
             Choose others with --map X:FROM:TO:N,Y:FROM:TO:N.",
            map.a, map.b
        )
    });
    body.push_str(&html::figure(
        &svg,
        "Largest growth rate of any mode, 1/s: grey where no mode is unstable (nothing squeals), \
         pale to dark where the brake squeals, darker growing faster.",
    ));
    body.push_str(&summary(&map));
    Ok(Section {
        id: "map",
        title: "Stability map",
        body,
    })
}

/// The share of the grid that squeals and the loudest cell.
fn summary(m: &StabilityMap) -> String {
    let cells = m.max_growth.len();
    let squealing = m.unstable.iter().filter(|&&u| u > 0).count();
    let mut t = Table::new(&[("<quantity", ""), ("value", "")]);
    t.row(
        "",
        vec![
            "cells with an unstable mode".into(),
            format!("{squealing} of {cells}"),
        ],
    );
    let worst = (0..cells).max_by(|&a, &b| m.max_growth[a].total_cmp(&m.max_growth[b]));
    if let Some(k) = worst.filter(|&k| m.unstable[k] > 0) {
        let (i, j) = (k / m.b_values.len(), k % m.b_values.len());
        debug_assert_eq!(at(m, i, j), k);
        t.row(
            "",
            vec![
                "loudest cell".into(),
                format!(
                    "{} = {}, {} = {}: {} 1/s at {} Hz",
                    m.a,
                    format::value(m.a_values[i]),
                    m.b,
                    format::value(m.b_values[j]),
                    format::signed(m.max_growth[k], 1),
                    format::hz(m.frequency_hz[k])
                ),
            ],
        );
    }
    t.html()
}
