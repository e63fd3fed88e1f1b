//! What a downstream crate does with brake-squeal's library, through the facade only: open each
//! kind of brake with one call, resolve a coefficient to a slot once, set it, and run every study.
//!
//! `cargo run -p downstream` prints one line per step; `cargo test -p downstream` runs the same
//! steps with small grids.

use model_core::modes::{complex_modes, ModeClass};
use model_core::studies::{
    convergence, deflection_shapes, mechanism_split, onsets, paradox, parse_vary, propensity,
    sensitivities, stability_boundary, stability_map, sweep, Control, OnsetOptions, ParadoxOptions,
    PropensityOptions, SweepOptions,
};
use model_core::{studies, Brake, BuiltIn, Model, Slot, Source};
use std::error::Error;
use std::path::PathBuf;

/// How large the studies are: the example's own run, or the test's quick one.
#[derive(Clone, Copy)]
struct Size {
    steps: usize,
    samples: u64,
}

fn main() -> Result<(), Box<dyn Error>> {
    for line in run(Size {
        steps: 71,
        samples: 200,
    })? {
        println!("{line}");
    }
    Ok(())
}

/// The example's steps, each reported as one line.
fn run(size: Size) -> Result<Vec<String>, Box<dyn Error>> {
    let mut out = Vec::new();
    open_each(&mut out)?;
    let (brake, mu, k_l) = slots(&mut out)?;
    grid_studies(&mut out, &brake, mu, k_l, size)?;
    mode_studies(&mut out, &brake)?;
    scatter_studies(&mut out, &brake, size)?;
    Ok(out)
}

/// Opens each kind of brake and reports its size and unstable modes.
fn open_each(out: &mut Vec<String>) -> Result<(), Box<dyn Error>> {
    // One call opens any brake: built-in, spec file, spec text or a manifest of matrices.
    let examples = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let sources = [
        Source::BuiltIn(BuiltIn::Calibrated),
        Source::SpecFile(examples.join("heavy_vehicle.toml")),
        Source::SpecText {
            text: model_core::brakes::HEAVY_VEHICLE_TOML.to_string(),
            label: "heavy_vehicle (text)".to_string(),
        },
        Source::Matrices(examples.join("minimal_2dof").join("model.toml")),
    ];
    for source in sources {
        let brake = model_core::Brake::open(source)?;
        let modes = complex_modes(&brake)?;
        let unstable = modes
            .modes
            .iter()
            .filter(|m| m.class == ModeClass::Unstable)
            .count();
        out.push(format!(
            "{}: {} dofs, {unstable} unstable",
            brake.title(),
            brake.ndof()
        ));
    }
    Ok(())
}

/// Resolves `mu` and `k_l` to slots on the calibrated brake; sets one and shows a refusal.
fn slots(out: &mut Vec<String>) -> Result<(Brake, Slot, Slot), Box<dyn Error>> {
    // Names are resolved once, at the edge; every later read or write is by slot.
    let mut brake = model_core::Brake::open(Source::BuiltIn(BuiltIn::Calibrated))?;
    let mu = brake.slot("mu")?;
    let k_l = brake.slot("k_l")?;
    brake.set(mu, 0.4)?;
    if brake.set(mu, -1.0).is_err() {
        out.push("set mu = -1: refused by its rule".to_string());
    }
    Ok((brake, mu, k_l))
}

/// The studies over a grid of values: sweep, map, onsets and stability boundary.
fn grid_studies(
    out: &mut Vec<String>,
    brake: &Brake,
    mu: Slot,
    k_l: Slot,
    size: Size,
) -> Result<(), Box<dyn Error>> {
    let steps = size.steps;
    let values: Vec<f64> = (0..steps)
        .map(|i| 0.7 * i as f64 / (steps - 1) as f64)
        .collect();
    let swept = sweep(brake, mu, &values, &SweepOptions::default())?;
    out.push(format!(
        "sweep mu: {} tracks, {} coalescences",
        swept.tracks.len(),
        swept.coalescences.len()
    ));

    let k_values: Vec<f64> = [0.5, 1.0, 2.0]
        .iter()
        .map(|f| f * brake.value(k_l).unwrap_or(1.0))
        .collect();
    let map = stability_map(brake, mu, &values[..values.len().min(9)], k_l, &k_values)?;
    out.push(format!(
        "map mu x k_l: {} x {}",
        map.a_values.len(),
        map.b_values.len()
    ));

    let found = onsets(brake, mu, 0.0, 0.7, &OnsetOptions::default())?;
    out.push(format!("onsets of mu: {}", found.onsets.len()));
    let boundary = stability_boundary(
        brake,
        mu,
        0.0,
        0.7,
        k_l,
        &k_values,
        &OnsetOptions::default(),
    )?;
    out.push(format!("boundary: {} branches", boundary.branches.len()));
    Ok(())
}

/// The studies of one model's modes: sensitivities, mechanisms, shapes and convergence.
fn mode_studies(out: &mut Vec<String>, brake: &Brake) -> Result<(), Box<dyn Error>> {
    let ranked = sensitivities(brake)?;
    out.push(format!(
        "sensitivities: {} coefficients",
        ranked.coefficients.len()
    ));
    let split = mechanism_split(brake)?;
    out.push(format!(
        "mechanisms: {} unstable without K_LD",
        split.without_lining_deformation.unstable().count()
    ));
    let modes = complex_modes(brake)?;
    if let Some(mode) = modes.unstable().next() {
        let shape = deflection_shapes(brake, mode, 41, 8)?;
        out.push(format!(
            "shape of {:.0} Hz: {} bodies",
            mode.frequency_hz,
            shape.bodies.len()
        ));
    }
    let conv = convergence(brake, &["disc"], &[8, 12])?;
    out.push(format!("convergence: {} points", conv.points.len()));
    Ok(())
}

/// The studies of declared scatter and of the declaration itself: propensity and paradox.
fn scatter_studies(out: &mut Vec<String>, brake: &Brake, size: Size) -> Result<(), Box<dyn Error>> {
    let scatter = [parse_vary("mu=uniform(0.3,0.5)")?];
    let options = PropensityOptions::new(studies::Sampling::MonteCarlo, size.samples, 7);
    let p = propensity(brake, &scatter, &options, &Control::default(), &mut |_| {
        Ok(())
    })?;
    out.push(format!(
        "propensity: {} of {} samples squeal",
        p.tally.squeal, p.tally.samples
    ));

    if let Some(spec) = brake.declared() {
        let options = ParadoxOptions {
            coefficient: "mu".to_string(),
            from: 0.0,
            to: 0.7,
            ratios: vec![1.0, 0.1],
            onset: OnsetOptions::default(),
        };
        let result = paradox(spec, &options)?;
        out.push(format!("paradox: {} paths", result.paths.len()));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every step runs through the facade and reports.
    #[test]
    fn every_study_runs_through_the_facade() {
        let lines = run(Size {
            steps: 15,
            samples: 16,
        })
        .expect("runs");
        assert!(lines.len() >= 14, "{lines:#?}");
        assert!(lines[0].contains("66 dofs"), "{}", lines[0]);
        assert!(lines.iter().any(|l| l.contains("refused")), "{lines:#?}");
    }

    /// The crate uses the facade only: no path behind the facade in its source.
    #[test]
    fn uses_the_facade_only() {
        let source = include_str!("main.rs");
        let private = ["__", "private"].concat();
        assert!(
            !source.contains(&private),
            "the example reaches behind the facade"
        );
    }
}
