//! The root locus over the friction coefficient (or `--sweep NAME:FROM:TO:N`): the figure, the
//! onsets and the coalescences.

use super::html::{self, Section, Table};
use super::Context;
use crate::cli::brake::unit_of;
use crate::cli::error::CliError;
use crate::cli::format;
use crate::cli::grid::{slot_of, study_error};
use crate::cli::locus_plot::{default_band, draw_locus, peak, unstable_tracks};
use crate::cli::plot;
use model_core::modes::{frequency_hz, wave_name};
use model_core::studies::{sweep, Sweep, SweepOptions};

/// The root-locus section.
pub fn section(cx: &Context) -> Result<Section, CliError> {
    let s = cx.solved;
    let axis = &cx.args.sweep;
    if axis.values.len() < 2 {
        return Err(CliError::usage(format!(
            "--sweep {}: a root locus needs N >= 2 values",
            axis.name
        )));
    }
    let slot = slot_of(&s.model, &axis.name, "--sweep")?;
    let locus = sweep(&s.model, slot, &axis.values, &SweepOptions::default()).map_err(|e| {
        study_error(
            e,
            &[("--sweep", &axis.name)],
            &format!("sweep of {}", axis.name),
        )
    })?;
    if locus
        .tracks
        .iter()
        .any(|t| t.s.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())))
    {
        return Err(CliError::failure(format!(
            "sweep of {}: a tracked eigenvalue is not finite: the result cannot be trusted",
            axis.name
        )));
    }
    let unit = unit_of(&s.brake, &s.model, &axis.name);
    let band = default_band(&locus);
    let svg = plot::svg_string((1500, 600), |root| {
        draw_locus(root, &locus, band, &cx.title, unit.as_deref())
    })
    .map_err(|e| CliError::failure(format!("drawing the root locus: {e}")))?;
    let first = locus.values[0];
    let mut body = html::p(&format!(
        "{} swept from {} to {} ({} values, {} refinement points added where tracking was ambiguous); \
         every mode tracked.",
        locus.coefficient,
        format::value(first),
        format::value(locus.values[locus.values.len() - 1]),
        locus.on_grid.iter().filter(|&&g| g).count(),
        locus.refinements
    ));
    body.push_str(&html::figure(
        &svg,
        &format!(
            "Root locus over {}: frequency and growth rate of every mode against {}, and the s plane. \
             Coloured: the modes that turn unstable in the range; grey: modes that stay stable.",
            locus.coefficient, locus.coefficient
        ),
    ));
    body.push_str(&onsets(&locus));
    body.push_str(&coalescences(&locus));
    if !locus.unresolved.is_empty() {
        body.push_str(&html::p(&format!(
            "Tracking stayed ambiguous after refinement at {} step(s) (exceptional points): \
             the tracks there are unresolved.",
            locus.unresolved.len()
        )));
    }
    Ok(Section {
        id: "locus",
        title: "Root locus",
        body,
    })
}

/// The onsets table: each track that turns unstable, its onset and its largest growth.
fn onsets(locus: &Sweep) -> String {
    let mut body = String::new();
    let first = locus.values[0];
    let unstable = unstable_tracks(locus);
    if unstable.is_empty() {
        body.push_str(&html::p("No mode turns unstable in this range."));
    } else {
        body.push_str("<h3>Onsets</h3>\n");
        let name = locus.coefficient.as_str();
        let mut t = Table::new(&[
            ("track", ""),
            ("onset", name),
            ("frequency at onset", "Hz"),
            ("largest growth", "1/s"),
            ("at", name),
            ("frequency", "Hz"),
            ("nodal diameters", ""),
            ("<wave", ""),
        ]);
        for &k in &unstable {
            let track = &locus.tracks[k];
            let onset_i = (0..locus.values.len())
                .find(|&i| track.unstable_at(i))
                .unwrap_or(0);
            let p = peak(locus, k);
            let wave = track.wave_at(p);
            t.row(
                "",
                vec![
                    (k + 1).to_string(),
                    track
                        .onset()
                        .map(|v| format::fixed(v, 4))
                        .unwrap_or_else(|| {
                            format!("<= {} (unstable from the start)", format::value(first))
                        }),
                    format::hz(
                        track
                            .onset_crossings()
                            .next()
                            .map_or_else(|| frequency_hz(track.s[onset_i]), |c| c.frequency_hz),
                    ),
                    format::signed(track.s[p].re, 3),
                    format::fixed(locus.values[p], 4),
                    format::hz(frequency_hz(track.s[p])),
                    wave.map_or_else(|| "-".into(), |w| w.nodal_diameters.to_string()),
                    wave.map_or_else(|| "-".into(), |w| wave_name(w.direction).to_string()),
                ],
            );
        }
        body.push_str(&t.html());
        body.push_str(&html::note(
            "Onsets are refined between grid values by bisection on the growth rate; \
             `squeal onset` gives them to 1e-9.",
        ));
    }
    body
}

/// The coalescences table (empty when none).
fn coalescences(locus: &Sweep) -> String {
    let mut body = String::new();
    if !locus.coalescences.is_empty() {
        body.push_str("<h3>Coalescences (two modes meet at one frequency)</h3>\n");
        let mut t = Table::new(&[
            (locus.coefficient.as_str(), ""),
            ("<kind", ""),
            ("frequency", "Hz"),
            ("<tracks", ""),
        ]);
        for c in &locus.coalescences {
            t.row(
                "",
                vec![
                    format::fixed(c.value, 4),
                    c.kind.name().into(),
                    format::hz(c.frequency_hz),
                    format!("{} + {}", c.tracks[0] + 1, c.tracks[1] + 1),
                ],
            );
        }
        body.push_str(&t.html());
    }
    body
}
