//! `squeal mechanisms`: which friction mechanism drives the squeal (paper section 3.3, eq. 15).

use super::brake::{mu_text, trusted, BrakeArgs};
use super::error::CliError;
use super::format;
use super::json::SCHEMA_VERSION;
use super::output::{self, Mode, OutputArgs, Supports};
use super::table::{Align, Table};
use clap::Args;
use model_core::__private::studies::mechanism::EntryRatios;
use model_core::modes::{ComplexMode, Modes};
use model_core::studies::{mechanism_split, MechanismSplit};
use model_core::Model;
use serde::Serialize;
use std::fmt::Write as _;

/// Options of `squeal mechanisms`.
#[derive(Args, Clone, Debug)]
pub struct MechanismsArgs {
    #[command(flatten)]
    /// Which brake, and overrides.
    pub brake: BrakeArgs,

    #[command(flatten)]
    /// JSON instead of tables (the three unstable sets, the norms, the entry statistics).
    pub output: OutputArgs,
}

/// Runs `squeal mechanisms` and returns what goes to stdout.
pub fn run(args: &MechanismsArgs) -> Result<String, CliError> {
    let out = args
        .output
        .check("mechanisms", Supports::default(), &args.brake.inputs())?;
    let loaded = args.brake.model()?;
    let split = mechanism_split(&loaded.model).map_err(|e| {
        CliError::from(e).within(format!("{}: mechanism split", loaded.brake.source))
    })?;
    for modes in [
        &split.full,
        &split.without_follower_force,
        &split.without_lining_deformation,
    ] {
        trusted(modes, &loaded.model).map_err(|e| e.within(&loaded.brake.source))?;
    }
    let title = loaded.brake.title();
    if out.mode == Mode::Json {
        return output::json(&MechanismsJson::new(&split, &title));
    }
    let labels = loaded.model.dof_labels();
    Ok(text(
        &split,
        &title,
        loaded.model.ndof(),
        &mu_text(&loaded.brake, &loaded.model),
        &labels,
    ))
}

/// The mode of `modes` nearest `m` in `s`.
fn nearest<'a>(m: &ComplexMode, modes: &'a Modes) -> Option<&'a ComplexMode> {
    modes
        .modes
        .iter()
        .min_by(|a, b| (a.s - m.s).norm().total_cmp(&(b.s - m.s).norm()))
}

/// The mode of `modes` nearest `m` among the unstable ones, else among all.
fn counterpart<'a>(m: &ComplexMode, modes: &'a Modes) -> Option<&'a ComplexMode> {
    modes
        .unstable()
        .min_by(|a, b| {
            (a.frequency_hz - m.frequency_hz)
                .abs()
                .total_cmp(&(b.frequency_hz - m.frequency_hz).abs())
        })
        .filter(|c| (c.frequency_hz - m.frequency_hz).abs() < 0.02 * m.frequency_hz)
        .or_else(|| nearest(m, modes))
}

/// The side-by-side table, the norms and the conclusion.
fn text(s: &MechanismSplit, title: &str, dofs: usize, mu: &str, labels: &[String]) -> String {
    let counts = [
        s.full.unstable().count(),
        s.without_follower_force.unstable().count(),
        s.without_lining_deformation.unstable().count(),
    ];
    let mut out =
        format!("{title}: {dofs} dofs, mu = {mu}; friction mechanisms (paper section 3.3)\n\n");
    let _ = writeln!(
        out,
        "Unstable modes: {} with all terms, {} with K_FF (follower forces) removed, {} with K_LD (lining-deformation moments) removed",
        counts[0], counts[1], counts[2]
    );
    if counts[0] > 0 {
        let _ = writeln!(
            out,
            "\nEach unstable mode of the full model and its counterpart (* unstable):"
        );
        let mut t = Table::new(&[
            ("all terms", "Hz", Align::Right),
            ("growth", "1/s", Align::Right),
            ("nodal", "diameters", Align::Right),
            ("", "", Align::Left),
            ("no K_FF", "Hz", Align::Right),
            ("growth", "1/s", Align::Right),
            ("shift", "Hz", Align::Right),
            ("", "", Align::Left),
            ("no K_LD", "Hz", Align::Right),
            ("growth", "1/s", Align::Right),
        ]);
        for m in s.full.unstable() {
            let mut row = vec![
                format::hz(m.frequency_hz),
                format::mode_growth(m),
                m.nodal_diameters()
                    .map(|k| k.to_string())
                    .unwrap_or_else(|| "-".into()),
            ];
            for (other, shift) in [
                (&s.without_follower_force, true),
                (&s.without_lining_deformation, false),
            ] {
                match counterpart(m, other) {
                    Some(c) => {
                        row.push(if c.unstable { "*" } else { "" }.into());
                        row.push(format::hz(c.frequency_hz));
                        row.push(format::mode_growth(c));
                        if shift {
                            row.push(format::signed(c.frequency_hz - m.frequency_hz, 3));
                        }
                    }
                    None => {
                        row.extend(["".into(), "-".into(), "-".into()]);
                        if shift {
                            row.push("-".into());
                        }
                    }
                }
            }
            t.row(row);
        }
        out.push_str(&t.render(2));
    }
    let _ = writeln!(out, "\nFrobenius norms of the stiffness parts:");
    let mut t = Table::new(&[("part", "", Align::Left), ("norm", "N/m", Align::Right)]);
    t.row(vec!["K0 (structure)".into(), format!("{:.4e}", s.norm_k0)]);
    t.row(vec![
        "K_FF (follower forces)".into(),
        format::sci(s.norm_ff, 4, false),
    ]);
    t.row(vec![
        "K_LD (lining deformation)".into(),
        format::sci(s.norm_ld, 4, false),
    ]);
    out.push_str(&t.render(2));
    match ratio(s) {
        Some(r) => {
            let _ = writeln!(out, "  ||K_FF|| / ||K_LD|| = {r:.5e}  (eq. 15)");
        }
        None => {
            let _ = writeln!(
                out,
                "  ||K_FF|| / ||K_LD||: undefined, K_LD is zero (eq. 15)"
            );
        }
    }
    out.push_str(&entries_text(&s.entries, labels));
    out.push('\n');
    out.push_str(&conclusion(counts, s.norm_ratio));
    out
}

/// The entrywise statistics.
fn entries_text(e: &EntryRatios, labels: &[String]) -> String {
    let mut out = format!(
        "\nEntrywise |K_FF[i,j]| / |K_LD[i,j]| over the {} entries where both are non-zero:\n",
        e.count
    );
    if e.count == 0 {
        let _ = writeln!(out, "  (none)");
    } else {
        let label = |i: usize| labels.get(i).cloned().unwrap_or_else(|| i.to_string());
        let _ = writeln!(out, "  mean    {:.3e}", e.mean);
        let _ = writeln!(out, "  median  {:.3e}", e.median);
        let _ = writeln!(
            out,
            "  max     {:.3e}  at ({}, {}); that K_FF entry is {:.3e} of the largest |K_LD| entry",
            e.max,
            label(e.max_at.0),
            label(e.max_at.1),
            e.max_entry_vs_largest_ld
        );
    }
    let _ = writeln!(
        out,
        "  {} entries with K_FF non-zero and K_LD zero",
        e.ff_only
    );
    out
}

/// One sentence on what the split shows.
fn conclusion(counts: [usize; 3], ratio: f64) -> String {
    match counts {
        [0, _, _] => "No mode is unstable with all terms: nothing to explain.\n".into(),
        [n, f, 0] if f == n => format!(
            "Conclusion: the lining-deformation moments K_LD cause the squeal (none without them); \
             the follower forces K_FF ({ratio:.2e} of K_LD in norm) do not change the unstable set.\n"
        ),
        [n, f, l] => format!(
            "Both mechanisms matter here: {n} unstable with all terms, {f} without K_FF, {l} without K_LD.\n"
        ),
    }
}

/// `||K_FF|| / ||K_LD||`, `None` where it is undefined (`K_LD` zero: 0/0).
fn ratio(s: &MechanismSplit) -> Option<f64> {
    Some(s.norm_ratio).filter(|r| r.is_finite())
}

/// The JSON document of `squeal mechanisms --json`.
#[derive(Serialize)]
pub struct MechanismsJson {
    /// Layout version.
    pub schema_version: u32,
    /// The brake, as `name (source)`.
    pub model: String,
    /// Unstable modes with all terms.
    pub full: Vec<ComplexMode>,
    /// Unstable modes with `K_FF` removed.
    pub without_follower_force: Vec<ComplexMode>,
    /// Unstable modes with `K_LD` removed.
    pub without_lining_deformation: Vec<ComplexMode>,
    /// Frobenius norm of `K0`.
    pub norm_k0: f64,
    /// Frobenius norm of `K_FF`.
    pub norm_ff: f64,
    /// Frobenius norm of `K_LD`.
    pub norm_ld: f64,
    /// `||K_FF|| / ||K_LD||` (eq. 15); null when `K_LD` is zero (no friction, or no lining).
    pub norm_ratio: Option<f64>,
    /// Entrywise ratio statistics (`max_at`: row and column, 0-based).
    pub entries: EntryRatios,
}

/// Unstable modes with their 1-based index in their own model.
fn unstable_json(modes: &Modes) -> Vec<ComplexMode> {
    modes.modes.iter().filter(|m| m.unstable).cloned().collect()
}

impl MechanismsJson {
    /// The JSON view of a split.
    pub fn new(s: &MechanismSplit, model: &str) -> MechanismsJson {
        MechanismsJson {
            schema_version: SCHEMA_VERSION,
            model: model.to_string(),
            full: unstable_json(&s.full),
            without_follower_force: unstable_json(&s.without_follower_force),
            without_lining_deformation: unstable_json(&s.without_lining_deformation),
            norm_k0: s.norm_k0,
            norm_ff: s.norm_ff,
            norm_ld: s.norm_ld,
            norm_ratio: ratio(s),
            entries: s.entries.clone(),
        }
    }
}
