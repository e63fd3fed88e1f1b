//! The figures of every plotting command, rendered as SVG and read back: each axis' tick labels
//! are rounded to the axis' step, carry no float noise and keep one notation. And the onset
//! tables never print a grid value as if it were a refined onset.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::{Command, Output};

fn squeal(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_squeal"))
        .args(args)
        .output()
        .expect("run squeal")
}

fn run(args: &[&str]) -> String {
    let o = squeal(args);
    assert!(
        o.status.success(),
        "squeal {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).expect("utf-8 stdout")
}

/// A fresh path for a plot of this test.
fn out(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("squeal-plots-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    let _ = std::fs::remove_file(&p);
    p
}

fn example(file: &str) -> String {
    format!("{}/examples/{file}", env!("CARGO_MANIFEST_DIR"))
}

/// The text elements of an SVG: (x, y, anchor, text).
fn texts(svg: &str) -> Vec<(String, String, String, String)> {
    let attr = |tag: &str, name: &str| {
        let key = format!(" {name}=\"");
        tag.find(&key).map_or_else(String::new, |i| {
            let rest = &tag[i + key.len()..];
            rest[..rest.find('"').unwrap_or(0)].to_string()
        })
    };
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(i) = rest.find("<text") {
        rest = &rest[i..];
        let close = rest.find('>').expect("a closed tag");
        let tag = &rest[..close];
        let end = rest.find("</text>").expect("a text end");
        let body = rest[close + 1..end].trim().to_string();
        if !tag.contains("rotate") {
            out.push((
                attr(tag, "x"),
                attr(tag, "y"),
                attr(tag, "text-anchor"),
                body,
            ));
        }
        rest = &rest[end..];
    }
    out
}

/// Significant digits of a label's mantissa (`0.050` has 2, `1.5e9` has 2, `1200` has 2, `0`
/// has 0).
fn significant(label: &str) -> usize {
    let mantissa = label.split('e').next().unwrap_or("");
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    let digits = digits.trim_start_matches('0');
    // An integer's trailing zeros only place the point (`1200`: 2 digits).
    if mantissa.contains('.') {
        digits.len()
    } else {
        digits.trim_end_matches('0').len()
    }
}

/// A tick label: its position along the axis (pixels), its text and its value.
type Label = (f64, String, f64);

/// Checks every axis of an SVG plot and returns how many axes it checked.
///
/// An axis is a group of at least three numeric labels on one line: the same `y` (an x axis)
/// or the same `x` with right-aligned text (a y axis). On every axis: one notation (every label
/// but `0` in exponent form, or none), no label with float noise, and:
/// - equally spaced values (a linear axis): each a multiple of the step, with no more digits
///   than the step needs;
/// - values in a constant ratio (a log axis): powers of ten;
/// - otherwise (category labels such as band centres): integers.
fn check_axes(svg: &str, what: &str) -> usize {
    let mut axes: BTreeMap<String, Vec<Label>> = BTreeMap::new();
    for (x, y, anchor, text) in texts(svg) {
        let Ok(v) = text.parse::<f64>() else {
            continue;
        };
        let (Ok(px), Ok(py)) = (x.parse::<f64>(), y.parse::<f64>()) else {
            continue;
        };
        if anchor == "end" {
            axes.entry(format!("y axis at x = {x}"))
                .or_default()
                .push((py, text.clone(), v));
        } else {
            axes.entry(format!("x axis at y = {y}"))
                .or_default()
                .push((px, text.clone(), v));
        }
    }
    // Labels on one line are split into axes where their values stop running one way (x axes
    // grow to the right, y axes grow upwards): panels side by side, or strips stacked.
    let mut runs: Vec<(String, Vec<Label>)> = Vec::new();
    for (axis, mut labels) in axes {
        labels.sort_by(|a, b| a.0.total_cmp(&b.0));
        let up = axis.starts_with('x');
        let mut run: Vec<Label> = Vec::new();
        for l in labels {
            if let Some(last) = run.last() {
                if (up && l.2 <= last.2) || (!up && l.2 >= last.2) {
                    runs.push((axis.clone(), std::mem::take(&mut run)));
                }
            }
            run.push(l);
        }
        runs.push((axis, run));
    }
    let mut checked = 0;
    for (axis, labels) in runs {
        if labels.len() < 3 {
            continue;
        }
        checked += 1;
        let shown: Vec<&str> = labels.iter().map(|l| l.1.as_str()).collect();
        let ctx = format!("{what}, {axis}: {shown:?}");
        for l in &shown {
            assert!(significant(l) <= 6, "float noise in {l}: {ctx}");
            assert_ne!(*l, "-0", "{ctx}");
        }
        let exponent: Vec<bool> = shown
            .iter()
            .filter(|l| **l != "0")
            .map(|l| l.contains('e'))
            .collect();
        assert!(
            exponent.iter().all(|&e| e) || exponent.iter().all(|&e| !e),
            "mixed notation: {ctx}"
        );
        let mut v: Vec<f64> = labels.iter().map(|l| l.2).collect();
        v.sort_by(f64::total_cmp);
        let diffs: Vec<f64> = v.windows(2).map(|w| w[1] - w[0]).collect();
        let step = diffs[0];
        let top = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let linear = diffs
            .iter()
            .all(|d| (d - step).abs() <= 1e-9 * top.max(step));
        let ratio = v[1] / v[0];
        let geometric = v.iter().all(|&x| x > 0.0)
            && v.windows(2)
                .all(|w| (w[1] / w[0] - ratio).abs() <= 1e-9 * ratio);
        if linear {
            assert!(step > 0.0, "{ctx}");
            for (l, &x) in shown.iter().zip(&v) {
                let k = x / step;
                assert!(
                    (k - k.round()).abs() <= 1e-6,
                    "{l} not on the step {step}: {ctx}"
                );
            }
            // Digits down to the step: the largest tick over the step, plus one.
            let needed = (top / step).log10().floor() as usize + 2;
            for l in &shown {
                assert!(significant(l) <= needed, "{l} not rounded to {step}: {ctx}");
            }
        } else if geometric {
            for &x in &v {
                let e = x.log10().round();
                assert!((x / 10f64.powf(e) - 1.0).abs() <= 1e-9, "{x}: {ctx}");
            }
        } else {
            for &x in &v {
                assert_eq!(x, x.round(), "{ctx}");
            }
        }
    }
    checked
}

/// Renders `args` with `--plot NAME.svg` and checks its axes (at least `axes` of them).
fn plot(name: &str, args: &[&str], axes: usize) -> String {
    let path = out(&format!("{name}.svg"));
    let p = path.to_str().unwrap().to_string();
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["--plot", &p]);
    let text = run(&all);
    let svg = std::fs::read_to_string(&path).expect("the plot was written");
    let n = check_axes(&svg, name);
    assert!(n >= axes, "{name}: {n} axes checked, expected {axes}");
    text
}

#[test]
fn root_locus_ticks_are_rounded() {
    // The growth axis of this sweep used to print its zero as -2.77555756e-17.
    let m = example("minimal_2dof/model.toml");
    plot(
        "locus",
        &["sweep", "--matrices", &m, "--from", "0", "--to", "1"],
        6,
    );
}

#[test]
fn shapes_ticks_are_rounded() {
    // Its zero ticks used to print as -1.11022302e-16 and -2.77555756e-17.
    plot("shapes", &["shapes", "--mode", "6452"], 4);
}

#[test]
fn boundary_ticks_are_rounded() {
    plot(
        "boundary",
        &[
            "onset",
            "--vs",
            "k_p6:1e9:5e9:3",
            "--steps",
            "21",
            "--to",
            "0.4",
        ],
        2,
    );
}

#[test]
fn map_ticks_are_rounded() {
    plot(
        "map",
        &["map", "--x", "mu:0:0.7:5", "--y", "k_l:0.8e10:1.6e10:3"],
        3,
    );
}

#[test]
fn propensity_ticks_are_rounded() {
    plot(
        "propensity",
        &[
            "propensity",
            "--vary",
            "mu=uniform(0.1,0.5)",
            "--samples",
            "40",
        ],
        3,
    );
}

/// Whether a table cell is an onset value equal to one of `grid` (up to round-off).
fn on_grid(cell: &str, grid: &[f64]) -> bool {
    cell.parse::<f64>()
        .is_ok_and(|v| grid.iter().any(|g| (v - g).abs() <= 1e-12))
}

/// The values of a grid of `steps` from `from` to `to`.
fn grid(from: f64, to: f64, steps: usize) -> Vec<f64> {
    (0..steps)
        .map(|i| from + (to - from) * i as f64 / (steps - 1) as f64)
        .collect()
}

#[test]
fn paradox_ticks_are_rounded_and_no_cell_is_an_unmarked_grid_value() {
    // Pads-only damping of 1e-5: two pairs' tracks swap inside a step, where the onsets used
    // to print as the grid values 0.28 and 0.35 among refined ones.
    let text = plot(
        "paradox",
        &[
            "onset",
            "--paradox",
            "--ratios",
            "0,1e-5,1e-3",
            "--to",
            "0.4",
            "--steps",
            "41",
        ],
        4,
    );
    let g = grid(0.0, 0.4, 41);
    let zeta = ["0", "1e-5", "0.001"];
    let mut cells = 0;
    let mut marked = 0;
    for line in text.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.len() < 2 || !zeta.contains(&words[0]) {
            continue;
        }
        for cell in &words[1..] {
            cells += 1;
            if let Some(value) = cell.strip_prefix('~') {
                marked += 1;
                assert!(on_grid(value, &g), "a marked cell is a grid value: {line}");
            } else {
                assert!(!on_grid(cell, &g), "an unmarked grid value: {line}\n{text}");
            }
        }
    }
    assert!(cells > 20, "{text}");
    assert!(marked >= 1, "the swapped pairs are marked:\n{text}");
    for line in text.lines() {
        assert!(line.chars().count() <= 100, "wider than 100: {line}");
    }
}

#[test]
fn boundary_table_fits_100_columns_and_names_its_frequency() {
    let text = run(&["onset", "--vs", "k_p6:1e9:5e9:9", "--steps", "36"]);
    for line in text.lines() {
        assert!(line.chars().count() <= 100, "wider than 100: {line}");
    }
    assert!(text.contains("frequency at its first onset"), "{text}");
}
