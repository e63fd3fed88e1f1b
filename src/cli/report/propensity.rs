//! Squeal propensity under the declared scatter (`--vary`, `--scatter`): P(squeal) with its
//! Wilson 95 % interval, by mode family, and by third-octave band across the SAE J2521 range
//! (1.25 to 16 kHz) drawn like a dyno squeal matrix.

use super::html::{self, Section, Table};
use super::Context;
use crate::cli::error::CliError;
use crate::cli::format;
use model_core::__private::studies::propensity::tally::{band_edges, band_label, wilson};
use model_core::__private::studies::propensity::{
    propensity, Estimate, PropensityOptions, SampleRecord, Sampling, Scatter,
};
use model_core::studies::Control;
use std::fmt::Write as _;

/// Third-octave bands of the SAE J2521 squeal matrix: centres 1.25 kHz (band 1) to 16 kHz (12).
pub const J2521_BANDS: std::ops::RangeInclusive<i32> = 1..=12;

/// `p` and its interval in percent: `12.3 % (11.7 to 12.9)`.
fn percent(e: &Estimate) -> String {
    format!(
        "{} % ({} to {})",
        format::fixed(100.0 * e.p, 2),
        format::fixed(100.0 * e.lo, 2),
        format::fixed(100.0 * e.hi, 2)
    )
}

/// Background grey of a matrix cell: white at 0 %, darker with the share (readable in print;
/// the text turns white on dark cells).
fn shade(p: f64) -> (u8, &'static str) {
    let level = (255.0 - 200.0 * p.clamp(0.0, 1.0).sqrt()).round() as u8;
    (level, if level < 130 { "#fff" } else { "#000" })
}

/// The propensity section.
pub fn section(cx: &Context, scatter: &[Scatter]) -> Result<Section, CliError> {
    let s = cx.solved;
    let mut options = PropensityOptions::new(Sampling::MonteCarlo, cx.args.samples, cx.args.seed);
    // The report shows no Sobol indices: their d + 1 extra solves per sample are skipped.
    options.sobol_samples = 0;
    let (lo, hi) = (
        band_edges(*J2521_BANDS.start()).0,
        band_edges(*J2521_BANDS.end()).1,
    );
    let mut in_j2521 = 0u64;
    let mut on_sample = |r: &SampleRecord| -> Result<(), String> {
        if r.untrusted.is_none() && r.squeals && (lo..hi).contains(&r.frequency_hz) {
            in_j2521 += 1;
        }
        Ok(())
    };
    let run = propensity(&s.model, scatter, &options, &Control::new(), &mut on_sample)
        .map_err(|e| CliError::from(e).within(format!("{}: propensity", cx.title)))?;
    run.tally
        .check_trust()
        .map_err(|e| CliError::failure(format!("{}: propensity: {e}", cx.title)))?;
    let t = &run.tally;
    let mut body = String::new();
    let _ = writeln!(
        body,
        "<ul>{}</ul>",
        scatter
            .iter()
            .map(|sc| format!("<li>{}</li>", html::esc(&sc.to_string())))
            .collect::<String>()
    );
    let p = t.probability();
    body.push_str(&html::facts(&[
        (
            "samples",
            format!(
                "{} trusted of {} (Monte Carlo, seed {}; {} untrusted left out)",
                t.samples, cx.args.samples, cx.args.seed, t.untrusted
            ),
        ),
        ("P(squeal), 95 % interval", percent(&p)),
        (
            "P(loudest mode in 1.25-16 kHz), SAE J2521 range",
            percent(&wilson(in_j2521, t.samples)),
        ),
    ]));
    body.push_str("<h3>By mode family</h3>\n");
    let mut fam = Table::new(&[("<family", ""), ("samples", ""), ("P", "95 % interval")]);
    for (name, e) in t.family_estimates() {
        fam.row("", vec![name, e.count.to_string(), percent(&e)]);
    }
    body.push_str(&fam.html());
    body.push_str("<h3>Squeal matrix by third-octave band (SAE J2521 range)</h3>\n");
    body.push_str(&matrix(t));
    body.push_str(&html::note(
        "Each cell: the share of samples with a squealing mode in that band (a sample squealing \
         in two bands counts in both), with its Wilson 95 % interval below; darker is more \
         frequent. A dynamometer's J2521 matrix gives the share of stops that squeal by band.",
    ));
    let outside: Vec<(i32, Estimate)> = t
        .band_estimates()
        .into_iter()
        .filter(|(b, _)| !J2521_BANDS.contains(b))
        .collect();
    if !outside.is_empty() {
        let mut o = Table::new(&[("band centre", "Hz"), ("P", "95 % interval")]);
        for (b, e) in outside {
            o.row("", vec![band_label(b), percent(&e)]);
        }
        body.push_str("<h3>Bands outside the J2521 range</h3>\n");
        body.push_str(&o.html());
    }
    Ok(Section {
        id: "propensity",
        title: "Squeal propensity",
        body,
    })
}

/// The matrix: one column per J2521 band, the share and the interval.
fn matrix(t: &model_core::__private::studies::propensity::Tally) -> String {
    let mut out = String::from("<table>\n<thead><tr><th class=\"l\">band centre / Hz</th>");
    for b in J2521_BANDS {
        let _ = write!(out, "<th>{}</th>", html::esc(&band_label(b)));
    }
    out.push_str("</tr></thead>\n<tbody>\n<tr><td class=\"l\">P(squeal in band) / %</td>");
    let estimates: Vec<Estimate> = J2521_BANDS
        .map(|b| wilson(t.bands.get(&b).copied().unwrap_or(0), t.samples))
        .collect();
    for e in &estimates {
        let (g, ink) = shade(e.p);
        let _ = write!(
            out,
            "<td class=\"cell\" style=\"background: rgb({g},{g},{g}); color: {ink}\">{}</td>",
            format::fixed(100.0 * e.p, 1)
        );
    }
    out.push_str("</tr>\n<tr><td class=\"l\">95 % interval / %</td>");
    for e in &estimates {
        let _ = write!(
            out,
            "<td class=\"cell\">{}-{}</td>",
            format::fixed(100.0 * e.lo, 2),
            format::fixed(100.0 * e.hi, 2)
        );
    }
    out.push_str("</tr>\n</tbody>\n</table>\n");
    out
}
