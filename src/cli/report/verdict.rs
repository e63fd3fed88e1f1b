//! The verdict: squeals or not at the nominal values, and the table of the unstable and
//! unresolved modes with their error bounds and the friction mechanism that drives each.

use super::html::{self, Section, Table};
use super::Context;
use crate::cli::brake::{trusted, Solved};
use crate::cli::error::CliError;
use crate::cli::format;
use model_core::__private::modes::classify::{UNSTABLE_GROWTH, UNSTABLE_RELATIVE};
use model_core::modes::{wave_name, ComplexMode, ModeClass, Modes};
use model_core::studies::mechanism_split;
use model_core::Model;

/// One line: how many modes squeal, the loudest, and how many cannot be decided.
pub fn headline(s: &Solved) -> String {
    let unstable: Vec<&ComplexMode> = s.modes.unstable().collect();
    let unresolved = s.modes.unresolved().count();
    let undecided = if unresolved > 0 {
        format!("; {unresolved} unresolved (sign not decided by the error bound)")
    } else {
        String::new()
    };
    match unstable
        .iter()
        .max_by(|a, b| a.growth_rate.total_cmp(&b.growth_rate))
    {
        None => format!("Does not squeal at the nominal values: no unstable mode{undecided}."),
        Some(m) => format!(
            "Squeals: {} unstable mode{}, the fastest-growing at {} Hz ({} 1/s){undecided}.",
            unstable.len(),
            if unstable.len() == 1 { "" } else { "s" },
            format::hz(m.frequency_hz),
            format::mode_growth(m)
        ),
    }
}

/// The name of a mode's class.
pub fn class_name(c: ModeClass) -> &'static str {
    match c {
        ModeClass::Unstable => "unstable",
        ModeClass::Unresolved => "unresolved",
        ModeClass::Stable => "stable",
    }
}

/// The growth rate of the mode of `modes` that matches `m` (nearest in frequency within 2 %),
/// as printed, or `-` when there is none.
fn counterpart(m: &ComplexMode, modes: &Modes) -> String {
    modes
        .modes
        .iter()
        .filter(|c| (c.frequency_hz - m.frequency_hz).abs() < 0.02 * m.frequency_hz.max(1e-9))
        .min_by(|a, b| {
            let d = |c: &ComplexMode| (c.s - m.s).norm();
            d(a).total_cmp(&d(b))
        })
        .map_or_else(
            || "-".into(),
            |c| format!("{} ({})", format::mode_growth(c), class_name(c.class)),
        )
}

/// The verdict section.
pub fn section(cx: &Context) -> Result<Section, CliError> {
    let s = cx.solved;
    let split = mechanism_split(&s.model)
        .map_err(|e| CliError::from(e).within(format!("{}: mechanism split", s.brake.source)))?;
    for modes in [
        &split.without_follower_force,
        &split.without_lining_deformation,
    ] {
        trusted(modes, &s.model).map_err(|e| e.within(&s.brake.source))?;
    }
    let listed: Vec<&ComplexMode> = s
        .modes
        .modes
        .iter()
        .filter(|m| m.class != ModeClass::Stable)
        .collect();
    let unstable = s.modes.unstable().count();
    let unresolved = s.modes.unresolved().count();
    let box_class = if unstable > 0 {
        "verdict squeals"
    } else if unresolved > 0 {
        "verdict unresolved"
    } else {
        "verdict"
    };
    let mut body = format!(
        "<div class=\"{box_class}\">\n<p class=\"big\">{}</p>\n",
        html::esc(&headline(s))
    );
    body.push_str(&html::p(&format!(
        "{} modes of {} dofs; largest relative residual (backward error) {}, largest error bound {} 1/s. \
         A mode is unstable when its growth rate exceeds {UNSTABLE_GROWTH:e} 1/s, {UNSTABLE_RELATIVE:e} |s| \
         and its error bound; unresolved when the bound reaches the growth rate.",
        s.modes.modes.len(),
        s.model.ndof(),
        format::sci(s.modes.max_residual(), 1, false),
        format::sci(s.modes.max_error_bound(), 1, false)
    )));
    body.push_str("</div>\n");
    if listed.is_empty() {
        body.push_str(&html::p(
            "No mode is unstable or unresolved: nothing squeals.",
        ));
    } else {
        body.push_str("<h3>Unstable and unresolved modes</h3>\n");
        body.push_str(&table(&listed, &split).html());
        body.push_str(&html::note(
            "Mechanism: the growth rate of the same mode with the follower forces K_FF removed, \
             and with the lining-deformation moments K_LD removed (paper section 3.3). \
             Backward error: the relative residual of the eigenpair. Error bound: how far the \
             computed growth rate may be from the exact one. D: travelling direction of the disc \
             wave, +1 with the rotation.",
        ));
    }
    Ok(Section {
        id: "verdict",
        title: "Verdict",
        body,
    })
}

/// The table of the listed modes.
fn table(listed: &[&ComplexMode], split: &model_core::studies::MechanismSplit) -> Table {
    let mut t = Table::new(&[
        ("#", ""),
        ("frequency", "Hz"),
        ("growth rate", "1/s"),
        ("damping ratio", ""),
        ("nodal diameters", ""),
        ("D", ""),
        ("<wave", ""),
        ("growth without K_FF", "1/s"),
        ("growth without K_LD", "1/s"),
        ("backward error", ""),
        ("error bound", "1/s"),
        ("<class", ""),
    ]);
    for m in listed {
        let (nd, dir, wave) = match m.wave {
            Some(w) => (
                w.nodal_diameters.to_string(),
                format::signed(w.direction, 2),
                wave_name(w.direction).to_string(),
            ),
            None => ("-".into(), "-".into(), "-".into()),
        };
        t.row(
            class_name(m.class),
            vec![
                m.index.to_string(),
                format::hz(m.frequency_hz),
                format::mode_growth(m),
                format::mode_damping_ratio(m),
                nd,
                dir,
                wave,
                counterpart(m, &split.without_follower_force),
                counterpart(m, &split.without_lining_deformation),
                format::sci(m.residual, 1, false),
                format::sci(m.error_bound, 1, false),
                class_name(m.class).into(),
            ],
        );
    }
    t
}
