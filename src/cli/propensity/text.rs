//! The summary as text tables.

use super::*;

/// An estimate as `p  lo .. hi`.
pub(super) fn cells(e: &Estimate) -> [String; 3] {
    [
        e.count.to_string(),
        format!("{:.4}", e.p),
        format!("{:.4} .. {:.4}", e.lo, e.hi),
    ]
}

/// The text report.
pub(super) fn text(s: &Summary) -> String {
    let o = &s.run.options;
    let mut out = format!(
        "{}: squeal propensity, {} samples ({}, seed {})\n",
        s.run.model,
        s.samples,
        o.method.name(),
        o.seed
    );
    for sc in &s.run.scatter {
        let _ = writeln!(out, "  scatter: {sc}");
    }
    let _ = writeln!(out, "  a mode squeals when: {}", s.criterion);
    if s.stopped {
        let _ = writeln!(
            out,
            "\nSTOPPED: the summary covers the {} samples done of {}.",
            s.samples + s.untrusted,
            o.range[1] - o.range[0]
        );
    }
    let _ = writeln!(out, "\n{}", s.headline());
    out.push_str(&shares_text(s));
    out.push_str(&growth_text(s));
    out.push_str(&influence_text(s));
    out
}

/// The probability tables: by mode family, by nodal diameters, by third-octave band.
fn shares_text(s: &Summary) -> String {
    let mut out = String::new();
    let share_table = |title: &str, first: &str, rows: &[Share]| {
        let mut t = Table::new(&[
            (first, "", Align::Left),
            ("samples", "", Align::Right),
            ("P", "", Align::Right),
            ("95 % interval", "Wilson", Align::Right),
        ]);
        for r in rows {
            let [c, p, i] = cells(&r.estimate);
            t.row(vec![r.label.clone(), c, p, i]);
        }
        format!("\n{title}\n{}", t.render(2))
    };
    // A model without a disc (e.g. one given as matrices) has no waves: no family tables.
    if !s.nodal_diameters.is_empty() {
        out.push_str(&share_table(
            "By mode family (share of samples in which a mode of the family squeals):",
            "nodal diameters, wave",
            &s.families,
        ));
        out.push_str(&share_table(
            "By nodal diameters (any wave):",
            "nodal diameters",
            &s.nodal_diameters,
        ));
    }
    if !s.bands.is_empty() {
        let mut t = Table::new(&[
            ("band", "Hz", Align::Right),
            ("from .. to", "Hz", Align::Right),
            ("samples", "", Align::Right),
            ("P", "", Align::Right),
            ("95 % interval", "Wilson", Align::Right),
        ]);
        for b in &s.bands {
            let [c, p, i] = cells(&b.estimate);
            t.row(vec![
                b.band_hz.clone(),
                format!("{:.0} .. {:.0}", b.from_hz, b.to_hz),
                c,
                p,
                i,
            ]);
        }
        let _ = write!(
            out,
            "\nBy third-octave band (share of samples squealing in the band, the dynamometer view):\n{}",
            t.render(2)
        );
    }
    out
}

/// The quantiles of the largest growth rate, when any sample was solved.
fn growth_text(s: &Summary) -> String {
    let mut out = String::new();
    if let Some([lo, hi]) = s.growth_range {
        let mut t = Table::new(&[("", "", Align::Left), ("growth rate", "1/s", Align::Right)]);
        t.row(vec!["min".into(), format!("{lo:+.3}")]);
        for q in &s.growth_quantiles {
            t.row(vec![
                format!("{:.0} %", 100.0 * q.q),
                format!("{:+.3}", q.growth_rate),
            ]);
        }
        t.row(vec!["max".into(), format!("{hi:+.3}")]);
        let _ = write!(
            out,
            "\nLargest growth rate of each sample (quantiles from a histogram of 2.3 % bins; min and max exact):\n{}",
            t.render(2)
        );
    }
    out
}

/// Which input matters: rank correlations and Sobol indices.
fn influence_text(s: &Summary) -> String {
    let mut out = String::new();
    let mut t = Table::new(&[
        ("coefficient", "", Align::Left),
        ("rank corr.", "Spearman", Align::Right),
        ("Sobol S1", "squeal", Align::Right),
        ("Sobol ST", "squeal", Align::Right),
    ]);
    let opt = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:+.3}"));
    for i in &s.influence {
        t.row(vec![
            i.coefficient.clone(),
            opt(i.rank_correlation),
            opt(i.sobol_first),
            opt(i.sobol_total),
        ]);
    }
    if s.sobol_samples > 0 && s.influence.iter().all(|i| i.sobol_first.is_none()) {
        let _ = writeln!(
            out,
            "\n(The squeal indicator is the same in every Sobol sample: no Sobol indices. \
             --min-growth G asks a question whose answer varies.)"
        );
    }
    let _ = write!(
        out,
        "\nWhich input matters (rank correlation with the largest growth rate; Sobol indices of the \
         squeal indicator from {} base samples, Saltelli 2010 first order, Jansen total):\n{}",
        s.sobol_samples,
        t.render(2)
    );
    out
}
