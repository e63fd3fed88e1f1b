//! What to change: the coefficients ranked by their effect on the growth rate of each unstable
//! mode (first-order, `p d(Re s)/dp`, from left and right eigenvectors).

use super::html::{self, Section, Table};
use super::Context;
use crate::cli::brake::Solved;
use crate::cli::error::CliError;
use crate::cli::format;
use crate::cli::ranking::{rank, ModeSensitivity};
use model_core::studies::sensitivities;

/// Coefficients shown per mode.
const TOP: usize = 6;

/// Every unstable mode's ranking; with none unstable, the ranking of the least stable mode (so
/// the default map still has its two axes).
pub fn ranking(s: &Solved) -> Result<Vec<ModeSensitivity>, CliError> {
    let sens = sensitivities(&s.model).map_err(|e| CliError::from(e).within("sensitivities"))?;
    let mut chosen: Vec<usize> = (0..s.modes.modes.len())
        .filter(|&i| s.modes.modes[i].unstable)
        .collect();
    if chosen.is_empty() {
        chosen.extend((0..s.modes.modes.len()).max_by(|&a, &b| {
            s.modes.modes[a]
                .growth_rate
                .total_cmp(&s.modes.modes[b].growth_rate)
        }));
    }
    Ok(chosen
        .iter()
        .map(|&i| rank(&sens, i, &s.modes.modes[i]))
        .collect())
}

/// What the linear estimate says about stabilising by one coefficient.
fn to_stabilize(x: Option<f64>) -> String {
    match x {
        Some(x) if x <= -1.0 => "< -100 %".into(),
        Some(x) if x.abs() <= 10.0 => format!("{} %", format::signed(100.0 * x, 1)),
        Some(x) if x > 0.0 => "raise > 10x".into(),
        Some(_) => "lower > 10x".into(),
        None => "-".into(),
    }
}

/// The sensitivity section.
pub fn section(cx: &Context) -> Result<Section, CliError> {
    let mut body = html::p(
        "Growth-rate and frequency change per +100 % of each coefficient (p ds/dp, first order), \
         largest effect on growth first; `to stabilise` is the linear estimate of the relative \
         change that brings the growth rate to zero (a first-order estimate: check it with the \
         root locus or `squeal onset`).",
    );
    if !cx.ranking.iter().any(|m| m.unstable) {
        body.push_str(&html::p(
            "No mode is unstable; shown: the least stable mode.",
        ));
    }
    for m in &cx.ranking {
        body.push_str(&format!(
            "<h3>Mode {} at {} Hz, growth rate {} 1/s{}</h3>\n",
            m.index,
            html::esc(&format::hz(m.frequency_hz)),
            html::esc(&format::signed(m.growth_rate, 3)),
            html::esc(
                &m.nodal_diameters
                    .map(|k| format!(", {k} nodal diameters"))
                    .unwrap_or_default()
            )
        ));
        let mut t = Table::new(&[
            ("<coefficient", ""),
            ("value", "SI"),
            ("p d(growth)/dp", "1/s"),
            ("p d(frequency)/dp", "Hz"),
            ("frequency rank", ""),
            ("to stabilise", "linear"),
        ]);
        for e in m.effects.iter().take(TOP) {
            t.row(
                "",
                vec![
                    e.coefficient.clone(),
                    format::value(e.value),
                    format::signed(e.growth_per_relative, 3),
                    format::signed(e.frequency_per_relative, 2),
                    e.frequency_rank.to_string(),
                    to_stabilize(e.to_stabilize),
                ],
            );
        }
        body.push_str(&t.html());
        if m.effects.len() > TOP {
            body.push_str(&html::note(&format!(
                "{} more coefficients: `squeal sensitivity --mode {}` lists them all.",
                m.effects.len() - TOP,
                format::hz(m.frequency_hz)
            )));
        }
    }
    Ok(Section {
        id: "sensitivity",
        title: "What to change",
        body,
    })
}
