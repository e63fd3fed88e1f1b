//! The text tables of `squeal onset`: the onsets along one coefficient, the stability boundary
//! (`--vs`) and the paradox paths (`--paradox`), each fitted to a 100-column terminal.
//!
//! A cell whose onset the study could not refine inside its step ([`Onset::refined`] false)
//! prints as `~0.28`: the grid value where the mode is first seen unstable, marked, never as if
//! it were a refined onset.

use super::format;
use super::table::{Align, Table};
use model_core::modes::wave_name;
use model_core::studies::{BoundaryBranch, Onset, Onsets, Paradox, StabilityBoundary};
use std::fmt::Write as _;

/// Widest line of a table.
pub const WIDTH: usize = 100;

/// The mark of an onset that is a grid value, not refined.
pub const UNREFINED: char = '~';

/// An onset value: refined to nine digits, or `~` and the grid value.
pub fn onset_value(o: &Onset) -> String {
    if o.refined {
        format::value(o.value)
    } else {
        format!("{UNREFINED}{}", format::value(o.value))
    }
}

/// `8` or `-` (no disc wave).
fn diameters(o: &Onset) -> String {
    o.nodal_diameters()
        .map_or_else(|| "-".into(), |k| k.to_string())
}

/// `forward`, `backward`, `standing` or `-`.
fn wave(o: &Onset) -> &'static str {
    o.wave.map_or("-", |w| wave_name(w.direction))
}

/// `merge with 26`, `Re s crossing 0` or `not refined` (1-based track numbers).
fn kind(o: &Onset) -> String {
    match o.partner {
        _ if !o.refined => "not refined (see ~)".into(),
        Some(p) => format!("merge with {}", p + 1),
        None => "Re s crossing 0".into(),
    }
}

/// The footnote of the `~` mark.
fn unrefined_note() -> String {
    format!(
        "{UNREFINED} : not refined: the grid value where the sweep first sees the mode unstable. No \
         other mode\n    near its frequency turns unstable in the step before it (the tracks of \
         a pair swap there),\n    or the onset could not be bracketed.\n"
    )
}

/// The table of one onset search.
pub fn text(found: &Onsets, title: &str, steps: u32) -> String {
    let name = found.coefficient.as_str();
    let mut out = format!(
        "{title}: onsets of instability as {name} goes from {} to {} \
         ({steps} values, each onset refined to 1e-9 relative)\n\n",
        format::value(found.from),
        format::value(found.to),
    );
    if found.onsets.is_empty() {
        let _ = writeln!(out, "No mode turns unstable in this range.");
    } else {
        let _ = writeln!(
            out,
            "Frequency, nodal diameters and wave at the onset (where a pair merges its wave \
             stands; it travels\nas it grows: `squeal sweep` gives the wave at the largest growth):"
        );
        let mut t = Table::new(&[
            ("track", "", Align::Right),
            ("onset", name, Align::Right),
            ("frequency", "Hz", Align::Right),
            ("nodal", "diameters", Align::Right),
            ("wave", "", Align::Left),
            ("how", "", Align::Left),
        ]);
        for o in &found.onsets {
            t.row(vec![
                (o.track + 1).to_string(),
                onset_value(o),
                format::hz(o.frequency_hz),
                diameters(o),
                wave(o).into(),
                kind(o),
            ]);
        }
        out.push_str(&t.render(2));
        if found.onsets.iter().any(|o| !o.refined) {
            out.push('\n');
            out.push_str(&unrefined_note());
        }
    }
    if !found.unstable_at_start.is_empty() {
        let _ = writeln!(
            out,
            "\nAlready unstable at {name} = {} (no onset in range; frequency there):",
            format::value(found.from)
        );
        let mut t = Table::new(&[
            ("track", "", Align::Right),
            ("frequency", "Hz", Align::Right),
            ("nodal", "diameters", Align::Right),
            ("wave", "", Align::Left),
        ]);
        for o in &found.unstable_at_start {
            t.row(vec![
                (o.track + 1).to_string(),
                format::hz(o.frequency_hz),
                diameters(o),
                wave(o).into(),
            ]);
        }
        out.push_str(&t.render(2));
    }
    out
}

/// A pair's first onset (at the first value of the second coefficient where it has one).
fn first_onset(b: &BoundaryBranch) -> Option<&Onset> {
    b.onsets.iter().flatten().next()
}

/// A branch's label: `8 nd, 11243.2 Hz`, the frequency at its first onset.
pub fn branch_label(b: &BoundaryBranch) -> String {
    let f = first_onset(b).map_or(0.0, |o| o.frequency_hz);
    match b.nodal_diameters {
        Some(k) => format!("{k} nd, {} Hz", format::hz(f)),
        None => format!("{} Hz", format::hz(f)),
    }
}

/// The sentence that says what a column header is.
fn header_note(b: &StabilityBoundary, second: &str) -> String {
    format!(
        "Columns: each pair, by its nodal diameters and its frequency at its first onset (at the\n\
         first {second} where it has one). Cells: its onset {}.\n",
        b.coefficient
    )
}

/// The stability boundary: one row per value of the second coefficient, one column per pair.
pub fn boundary_text(b: &StabilityBoundary, title: &str) -> String {
    let mut out = format!(
        "{title}: onset of {} for each pair against {}\n\n",
        b.coefficient, b.second
    );
    if b.branches.is_empty() {
        let _ = writeln!(
            out,
            "No mode turns unstable in this range at any value of {}.",
            b.second
        );
        return out;
    }
    out.push_str(&header_note(b, &b.second));
    out.push_str(&boundary_table(b, &b.second));
    let _ = writeln!(
        out,
        "\n- : no onset of that pair between {} and {}.",
        format::value(b.scans[0].from),
        format::value(b.scans[0].to)
    );
    if has_unrefined(b) {
        out.push_str(&unrefined_note());
    }
    out
}

/// Whether any cell of a boundary is a grid value, not refined.
fn has_unrefined(b: &StabilityBoundary) -> bool {
    b.branches
        .iter()
        .flat_map(|br| br.onsets.iter().flatten())
        .any(|o| !o.refined)
}

/// The paradox tables: per path, the onset of each pair against the damping ratio.
pub fn paradox_text(study: &Paradox, title: &str) -> String {
    let first = &study.paths[0].boundary;
    let mut out = format!(
        "{title}: onset of {} for each pair\nas the damping ratio zeta of the disc and pads \
         is scaled from 0\n\n",
        first.coefficient
    );
    out.push_str(&header_note(first, "zeta"));
    for p in &study.paths {
        let _ = writeln!(out, "\nDamping {}:", p.path.name());
        out.push_str(&boundary_table(&p.boundary, "zeta"));
    }
    let _ = writeln!(
        out,
        "\n- : no onset of that pair between {} and {}. Where the onset at the smallest zeta \
         differs from\n    zeta = 0, vanishing damping spread that way changes the onset \
         (the destabilisation paradox\n    when it is lower).",
        format::value(first.scans[0].from),
        format::value(first.scans[0].to)
    );
    if study.paths.iter().any(|p| has_unrefined(&p.boundary)) {
        out.push_str(&unrefined_note());
    }
    out
}

/// The table of a boundary, its first column headed `second`; the pairs' columns wrap into
/// blocks of at most [`WIDTH`] characters, each block repeating the first column.
pub fn boundary_table(b: &StabilityBoundary, second: &str) -> String {
    if b.branches.is_empty() {
        return "  No mode turns unstable in this range.\n".into();
    }
    let rows: Vec<String> = b.second_values.iter().map(|&v| format::value(v)).collect();
    // Two header lines per pair: `8 nd` over `11243.2 Hz`.
    let columns: Vec<(String, String, Vec<String>)> = b
        .branches
        .iter()
        .map(|branch| {
            let f = first_onset(branch).map_or(0.0, |o| o.frequency_hz);
            let name = branch
                .nodal_diameters
                .map_or_else(|| "pair".to_string(), |k| format!("{k} nd"));
            let cells = branch
                .onsets
                .iter()
                .map(|o| o.as_ref().map_or_else(|| "-".into(), onset_value))
                .collect();
            (name, format!("{} Hz", format::hz(f)), cells)
        })
        .collect();
    let width = |name: &str, unit: &str, cells: &[String]| {
        cells
            .iter()
            .map(|c| c.chars().count())
            .chain([name.chars().count(), unit.chars().count()])
            .max()
            .unwrap_or(0)
    };
    let first_w = width(second, "", &rows);
    let mut out = String::new();
    let mut start = 0;
    while start < columns.len() {
        // As many columns as fit beside the first (at least one).
        let mut used = 2 + first_w;
        let mut end = start;
        while end < columns.len() {
            let (n, u, c) = &columns[end];
            let w = 2 + width(n, u, c);
            if end > start && used + w > WIDTH {
                break;
            }
            used += w;
            end += 1;
        }
        let mut spec: Vec<(&str, &str, Align)> = vec![(second, "", Align::Right)];
        for (n, u, _) in &columns[start..end] {
            spec.push((n, u, Align::Right));
        }
        let mut t = Table::new(&spec);
        for (j, r) in rows.iter().enumerate() {
            let mut row = vec![r.clone()];
            row.extend(columns[start..end].iter().map(|c| c.2[j].clone()));
            t.row(row);
        }
        if start > 0 {
            out.push('\n');
        }
        out.push_str(&t.render(2));
        start = end;
    }
    out
}
