//! The damping paradox, when the brake declares damping: the onset of each unstable pair as the
//! damping of the disc and pads vanishes along three paths (evenly, disc only, pads only).

use super::html::{self, Section};
use super::Context;
use crate::cli::error::CliError;
use crate::cli::grid::study_error;
use crate::cli::onset_plot::draw_paradox;
use crate::cli::onset_table::paradox_text;
use crate::cli::plot;
use model_core::studies::{paradox, OnsetOptions, ParadoxOptions};

/// Damping ratios stepped on each path (0: the undamped onsets).
const RATIOS: [f64; 5] = [0.0, 1e-5, 1e-4, 1e-3, 1e-2];

/// Values of each onset search along the swept coefficient.
const ONSET_STEPS: usize = 36;

/// The paradox section; `None` when the brake declares no damping or is given as matrices.
pub fn section(cx: &Context) -> Result<Option<Section>, CliError> {
    let Some(spec) = &cx.solved.brake.spec else {
        return Ok(None);
    };
    if !spec.declares_damping() {
        return Ok(None);
    }
    let axis = &cx.args.sweep;
    let (from, to) = (axis.values[0], axis.values[axis.values.len() - 1]);
    // Five ratios over four decades and 36 values per onset search (refined to 1e-9 after):
    // the study is three paths of onset searches per ratio, the report's largest cost.
    let options = ParadoxOptions {
        coefficient: axis.name.clone(),
        from,
        to,
        ratios: RATIOS.to_vec(),
        onset: OnsetOptions {
            steps: ONSET_STEPS,
            ..OnsetOptions::default()
        },
    };
    let study = paradox(spec, &options)
        .map_err(|e| study_error(e, &[("--sweep", &axis.name)], "paradox study"))?;
    let svg = plot::svg_string((1500, 620), |root| draw_paradox(root, &study, &cx.title))
        .map_err(|e| CliError::failure(format!("drawing the paradox: {e}")))?;
    let mut body = html::p(&format!(
        "The brake declares damping. The onset of each unstable pair along {} as the damping \
         ratio zeta of the disc and pads is scaled from 0 (evenly, disc only, pads only): where \
         the onset at vanishing damping differs from the undamped one, damping spread that way \
         changes the onset (the destabilisation paradox when it is lower).",
        axis.name
    ));
    body.push_str(&html::figure(
        &svg,
        "Onset of each pair against the damping ratio (log axis); thin line: the undamped onset.",
    ));
    body.push_str(&html::pre(&paradox_text(&study, &cx.title)));
    Ok(Some(Section {
        id: "paradox",
        title: "Damping paradox",
        body,
    }))
}
