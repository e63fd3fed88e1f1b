//! Seeded mutation test of brakes given as matrices (issue 18: manifests and .mtx files).
//!
//! Each case copies the shipped minimal 2-dof example (examples/minimal_2dof/: a manifest and
//! its Matrix Market files) into a folder of its own, edits the manifest (keys, values, file
//! names, coefficient values, lines and blocks) or one .mtx file (header words, sizes, entry
//! counts, indices 0, out of range or huge, values NaN, inf or 1e308, truncated, dropped and
//! extra lines), and opens it as the CLI does, `Brake::open(Source::Matrices(..))`, then solves
//! it. Every case must end within the watchdog in modes or an error, never a panic; an error is
//! a short message (at most 4 lines of at most 160 characters); modes hold only finite numbers,
//! one per dof, frequencies and residuals not negative; a coefficient `mu` that opens is >= 0.
//! 400 cases by default; `FUZZ_MATRICES_CASES=N` changes the count.

mod fuzz;

use fuzz::{guarded, scratch, short_message, Rng, Tally};
use model_core::__private::brake::{Brake, Source};
use model_core::modes::complex_modes;
use model_core::Model;
use std::path::Path;

/// The example's files: name and text.
const FILES: [(&str, &str); 6] = [
    (
        "model.toml",
        include_str!("../../examples/minimal_2dof/model.toml"),
    ),
    (
        "damped.toml",
        include_str!("../../examples/minimal_2dof/model_damped_first.toml"),
    ),
    ("M.mtx", include_str!("../../examples/minimal_2dof/M.mtx")),
    ("K0.mtx", include_str!("../../examples/minimal_2dof/K0.mtx")),
    (
        "K_mu.mtx",
        include_str!("../../examples/minimal_2dof/K_mu.mtx"),
    ),
    (
        "C_first.mtx",
        include_str!("../../examples/minimal_2dof/C_first.mtx"),
    ),
];

/// Words a header word is replaced with.
const HEADER_WORDS: &[&str] = &[
    "%%MatrixMarket",
    "%%matrixmarket",
    "%MatrixMarket",
    "matrix",
    "vector",
    "coordinate",
    "array",
    "real",
    "integer",
    "complex",
    "pattern",
    "double",
    "general",
    "symmetric",
    "skew-symmetric",
    "hermitian",
    "",
    "ｍatrix",
];

/// Numbers a size-line token is replaced with.
const SIZES: &[&str] = &[
    "0",
    "1",
    "2",
    "3",
    "4",
    "-1",
    "2.5",
    "1e3",
    "99999",
    "4294967297",
    "18446744073709551615",
    "18446744073709551616",
    "999999999999999999999999",
    "x",
];

/// Numbers an entry's row or column is replaced with.
const INDICES: &[&str] = &[
    "0",
    "1",
    "2",
    "3",
    "-1",
    "1.5",
    "4294967296",
    "1000000000",
    "18446744073709551616",
    "0000000001",
    "a",
];

/// Values an entry's value is replaced with.
const VALUES: &[&str] = &[
    "0", "-0", "1", "-1", "NaN", "nan", "inf", "-inf", "Infinity", "1e308", "-1e308", "1.8e308",
    "1e999", "5e-324", "1e-300", "1e154", "1e-154", "0x10", "1,5", "abc", "",
];

/// Lines added to a .mtx file.
const EXTRA_MTX: &[&str] = &[
    "1 1 1.0",
    "2 2 1e308",
    "3 3 1.0",
    "1 2",
    "1",
    "",
    "% a comment",
    "%%MatrixMarket matrix coordinate real general",
    "2 2 4",
    "1 1 1.0 2.0",
];

/// Keys a manifest key is renamed to.
const KEYS: &[&str] = &[
    "name",
    "mass",
    "stiffness",
    "damping",
    "parts",
    "coefficient",
    "value",
    "nmae",
    "mas",
    "stifness",
    "factor",
    "scale",
    "Mass",
];

/// Values a manifest value is replaced with: file names, numbers, other types.
const MANIFEST_VALUES: &[&str] = &[
    "\"missing.mtx\"",
    "\"\"",
    "\".\"",
    "\"..\"",
    "\"sub\"",
    "\"/dev/null\"",
    "\"M.mtx\"",
    "\"K0.mtx\"",
    "\"K_mu.mtx\"",
    "\"C_first.mtx\"",
    "\"model.toml\"",
    "\"mu\"",
    "\"a b\"",
    "\"k:1\"",
    "\"k_p6\"",
    "nan",
    "inf",
    "-inf",
    "-0.3",
    "0",
    "1e308",
    "-1e308",
    "5e-324",
    "1e30",
    "1e-30",
    "\"0.3\"",
    "true",
    "[]",
    "{ a = 1 }",
    "3",
];

/// Lines added to a manifest.
const EXTRA_MANIFEST: &[&str] = &[
    "factor = 2.0",
    "[[parts]]",
    "[[parts]]\ncoefficient = \"k\"\nvalue = 1e308\nstiffness = \"K0.mtx\"",
    "[[parts]]\ncoefficient = \"c\"\nvalue = 1.0\ndamping = \"C_first.mtx\"",
    "[[parts]]\ncoefficient = \"mu\"\nvalue = 0.1\nstiffness = \"K_mu.mtx\"",
    "[[parts]]\ncoefficient = \"z\"\nvalue = 1.0",
    "damping = \"C_first.mtx\"",
    "[parts]",
    "name = 3",
    "= 1",
    "[[",
];

/// Edits `lines` of a Matrix Market file once.
fn edit_mtx(rng: &mut Rng, lines: &mut Vec<String>) {
    let data: Vec<usize> = (1..lines.len())
        .filter(|&i| !lines[i].trim_start().starts_with('%') && !lines[i].trim().is_empty())
        .collect();
    let size = data.first().copied();
    let entries: Vec<usize> = data.iter().skip(1).copied().collect();
    match rng.below(9) {
        0 if !lines.is_empty() => {
            let mut words: Vec<String> = lines[0].split_whitespace().map(String::from).collect();
            let w = rng.below(words.len().max(1));
            if rng.chance(20) && !words.is_empty() {
                words.remove(w);
            } else if w < words.len() {
                words[w] = rng.pick(HEADER_WORDS).to_string();
            }
            lines[0] = words.join(" ");
        }
        1 | 2 if size.is_some() => {
            let i = size.unwrap_or(0);
            replace_token(rng, &mut lines[i], None, SIZES);
        }
        3 if !entries.is_empty() => {
            let i = *rng.pick(&entries);
            let t = rng.below(2);
            replace_token(rng, &mut lines[i], Some(t), INDICES);
        }
        4 if !entries.is_empty() => {
            let i = *rng.pick(&entries);
            replace_token(rng, &mut lines[i], Some(2), VALUES);
        }
        5 if !lines.is_empty() => {
            let i = rng.below(lines.len());
            let chars: Vec<char> = lines[i].chars().collect();
            lines[i] = chars[..rng.below(chars.len() + 1)].iter().collect();
        }
        6 if !lines.is_empty() => {
            lines.remove(rng.below(lines.len()));
        }
        7 if !lines.is_empty() => {
            let i = rng.below(lines.len());
            let l = lines[i].clone();
            lines.insert(i, l);
        }
        _ => {
            let at = rng.below(lines.len() + 1);
            lines.insert(at, rng.pick(EXTRA_MTX).to_string());
        }
    }
}

/// Replaces token `which` (or a random one) of a whitespace-separated line with one of `pool`.
fn replace_token(rng: &mut Rng, line: &mut String, which: Option<usize>, pool: &[&str]) {
    let mut toks: Vec<String> = line.split_whitespace().map(String::from).collect();
    if toks.is_empty() {
        return;
    }
    let t = which
        .unwrap_or_else(|| rng.below(toks.len()))
        .min(toks.len() - 1);
    toks[t] = rng.pick(pool).to_string();
    *line = toks.join(" ");
}

/// Edits `lines` of a manifest once.
fn edit_manifest(rng: &mut Rng, lines: &mut Vec<String>) {
    let with_eq: Vec<usize> = (0..lines.len())
        .filter(|&i| lines[i].contains('=') && !lines[i].trim_start().starts_with('#'))
        .collect();
    match rng.below(6) {
        0 if !with_eq.is_empty() => {
            let i = *rng.pick(&with_eq);
            let eq = lines[i].find('=').unwrap_or(0);
            lines[i].replace_range(..eq, &format!("{} ", rng.pick(KEYS)));
        }
        1 | 2 if !with_eq.is_empty() => {
            let i = *rng.pick(&with_eq);
            let eq = lines[i].find('=').unwrap_or(0);
            lines[i].replace_range(eq + 1.., &format!(" {}", rng.pick(MANIFEST_VALUES)));
        }
        3 if !lines.is_empty() => {
            lines.remove(rng.below(lines.len()));
        }
        4 if !lines.is_empty() => {
            let i = rng.below(lines.len());
            let l = lines[i].clone();
            lines.insert(i, l);
        }
        _ => {
            let at = rng.below(lines.len() + 1);
            lines.insert(at, rng.pick(EXTRA_MANIFEST).to_string());
        }
    }
}

/// How a case ended.
const OPENED: &str = "opened and solved";
const REFUSED: &str = "refused as input";
const UNSOLVED: &str = "refused by the solver";

/// Opens and solves the manifest at `path`; `Err` when the contract is broken.
fn run(path: &Path, dir: &Path) -> Result<&'static str, String> {
    let brake = match Brake::open(Source::Matrices(path.to_path_buf())) {
        Ok(b) => b,
        Err(e) => {
            short_message(&e.to_string(), Some(dir))?;
            return Ok(REFUSED);
        }
    };
    if let Some(c) = brake.coefficients().iter().find(|c| c.name == "mu") {
        if c.value.is_nan() || c.value < 0.0 {
            return Err(format!(
                "a manifest with mu = {} opened (the README says mu >= 0)",
                c.value
            ));
        }
    }
    let n = brake.ndof();
    let modes = match complex_modes(&brake) {
        Ok(m) => m,
        Err(e) => {
            short_message(&e.to_string(), Some(dir))?;
            return Ok(UNSOLVED);
        }
    };
    if modes.modes.len() != n {
        return Err(format!("{} modes for {n} dofs", modes.modes.len()));
    }
    for (i, m) in modes.modes.iter().enumerate() {
        let fields = [
            ("s.re", m.s.re),
            ("s.im", m.s.im),
            ("frequency_hz", m.frequency_hz),
            ("growth_rate", m.growth_rate),
            ("damping_ratio", m.damping_ratio),
            ("residual", m.residual),
        ];
        if let Some((name, v)) = fields.iter().find(|(_, v)| !v.is_finite()) {
            return Err(format!("mode {} has {name} = {v} without an error", i + 1));
        }
        if m.frequency_hz < 0.0 || m.residual < 0.0 {
            return Err(format!(
                "mode {} has frequency {} Hz, residual {}",
                i + 1,
                m.frequency_hz,
                m.residual
            ));
        }
    }
    Ok(OPENED)
}

/// Writes the example into `dir` with 1 to 3 edits of one of its files; returns the manifest's
/// path and a description of the edited file.
fn mutated(rng: &mut Rng, dir: &Path) -> (std::path::PathBuf, String) {
    std::fs::create_dir_all(dir.join("sub")).expect("a folder");
    let manifest = if rng.chance(50) {
        "model.toml"
    } else {
        "damped.toml"
    };
    let target = match rng.below(3) {
        0 => manifest,
        _ => rng.pick(&FILES[2..]).0,
    };
    let mut described = String::new();
    for (name, text) in FILES {
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        if name == target {
            for _ in 0..=rng.below(3) {
                if name.ends_with(".toml") {
                    edit_manifest(rng, &mut lines);
                } else {
                    edit_mtx(rng, &mut lines);
                }
            }
            described = format!("{name} (manifest {manifest}):\n{}", lines.join("\n"));
        }
        std::fs::write(dir.join(name), lines.join("\n") + "\n").expect("write a case file");
    }
    (dir.join(manifest), described)
}

/// The unedited example opens and solves: otherwise every case would test only errors.
#[test]
fn the_example_manifests_open_and_solve() {
    let dir = scratch("matrices", usize::MAX);
    for (name, text) in FILES {
        std::fs::write(dir.join(name), text).expect("write");
    }
    for manifest in ["model.toml", "damped.toml"] {
        assert_eq!(run(&dir.join(manifest), &dir), Ok(OPENED), "{manifest}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Mutated manifests and .mtx files end in modes or a short error: no panic, no hang, no
/// non-finite number.
#[test]
fn mutated_matrices_end_in_modes_or_a_short_error() {
    let cases = fuzz::cases("FUZZ_MATRICES_CASES", 400);
    let mut rng = Rng::new(0x6d74_7832);
    let mut tally = Tally::default();
    for case in 0..cases {
        let dir = scratch("matrices", case);
        let (manifest, described) = mutated(&mut rng, &dir);
        let d = dir.clone();
        match guarded(move || run(&manifest, &d)) {
            Ok(Ok(end)) => tally.ended(end),
            Ok(Err(why)) | Err(why) => tally.failed(why, described),
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
    assert!(
        cases < 100 || tally.count(OPENED) > 0,
        "no mutated case opened"
    );
    tally.finish("manifests and .mtx files");
}
