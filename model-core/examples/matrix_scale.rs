//! How long a large brake given as matrices takes to load and solve (eigenvalues only).
//!
//! Writes a random banded SPD mass and stiffness (non-diagonal `M`: the Cholesky road), a
//! friction part and a Rayleigh damping `C = 0.01 M + 1e-4 K0` into a scratch folder, then
//! times `MatrixModel::load`, the undamped values and the damped values once each:
//!
//! ```text
//! cargo run --release -p model-core --example matrix_scale -- 2000
//! cargo run --release -p model-core --example matrix_scale -- 2000 diagonal
//! ```
//!
//! `diagonal` makes `M` diagonal (the scaling road instead of the Cholesky road).

use model_core::__private::matrix_model::MatrixModel;
use model_core::{modes, Model};
use std::fmt::Write as _;
use std::time::Instant;

/// A reproducible uniform draw in `[-0.5, 0.5)` (xorshift: no dependency for a scratch tool).
struct Draw(u64);

impl Draw {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

/// Lower-triangle entries of a banded, diagonally dominant (so SPD) matrix.
fn banded(n: usize, band: usize, diag: f64, draw: &mut Draw) -> Vec<(usize, usize, f64)> {
    let mut e = Vec::new();
    for j in 0..n {
        e.push((j, j, diag * (1.0 + 0.5 * draw.next())));
        for i in (j + 1)..(j + 1 + band).min(n) {
            e.push((i, j, draw.next()));
        }
    }
    e
}

fn mtx(n: usize, storage: &str, entries: &[(usize, usize, f64)]) -> String {
    let mut s = format!(
        "%%MatrixMarket matrix coordinate real {storage}\n{n} {n} {}\n",
        entries.len()
    );
    for (i, j, x) in entries {
        let _ = writeln!(s, "{} {} {x:e}", i + 1, j + 1);
    }
    s
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: usize = std::env::args()
        .nth(1)
        .map(|a| a.parse())
        .transpose()?
        .unwrap_or(2000);
    let dir = std::env::temp_dir().join(format!("matrix_scale_{n}_{}", std::process::id()));
    std::fs::create_dir_all(&dir)?;
    let diagonal = std::env::args().nth(2).is_some_and(|a| a == "diagonal");
    let mut draw = Draw(0x9e37_79b9_7f4a_7c15);
    let m = banded(n, if diagonal { 0 } else { 3 }, 4.0, &mut draw);
    let k0 = banded(n, 6, 1e4, &mut draw);
    // Friction couples neighbouring dofs unsymmetrically, as a lining does.
    let kmu: Vec<_> = (1..n)
        .map(|i| (i - 1, i, -2e3 * (1.0 + draw.next())))
        .collect();
    // C = 0.01 M + 1e-4 K0, in the same symmetric storage (the reader sums duplicate entries).
    let c: Vec<_> = m
        .iter()
        .map(|&(i, j, x)| (i, j, 0.01 * x))
        .chain(k0.iter().map(|&(i, j, x)| (i, j, 1e-4 * x)))
        .collect();
    std::fs::write(dir.join("M.mtx"), mtx(n, "symmetric", &m))?;
    std::fs::write(dir.join("K0.mtx"), mtx(n, "symmetric", &k0))?;
    std::fs::write(dir.join("Kmu.mtx"), mtx(n, "general", &kmu))?;
    std::fs::write(dir.join("C.mtx"), mtx(n, "symmetric", &c))?;
    let parts = "[[parts]]\ncoefficient = \"mu\"\nvalue = 0.4\nstiffness = \"Kmu.mtx\"\n";
    let base = "mass = \"M.mtx\"\nstiffness = \"K0.mtx\"\n";
    std::fs::write(dir.join("undamped.toml"), format!("{base}{parts}"))?;
    std::fs::write(
        dir.join("damped.toml"),
        format!("{base}damping = \"C.mtx\"\n{parts}"),
    )?;

    let t = Instant::now();
    let undamped = MatrixModel::load(dir.join("undamped.toml"))?;
    let load = t.elapsed();
    let t = Instant::now();
    let s = modes::eigenvalues_of(&undamped)?;
    let values = t.elapsed();
    let damped = MatrixModel::load(dir.join("damped.toml"))?;
    let t = Instant::now();
    let sd = modes::eigenvalues_of(&damped)?;
    let damped_values = t.elapsed();
    // The squeal thresholds, not `Re s > 0`: undamped neutral modes carry round-off of either sign.
    let unstable =
        |s: &[num_complex::Complex64]| s.iter().filter(|s| modes::is_unstable(**s)).count();
    println!(
        "{n} dofs ({} mass): load {:.2} s, undamped values {:.2} s ({} modes, {} unstable), damped values {:.2} s ({} modes, {} unstable)",
        if diagonal { "diagonal" } else { "banded" },
        load.as_secs_f64(),
        values.as_secs_f64(),
        s.len(),
        unstable(&s),
        damped_values.as_secs_f64(),
        sd.len(),
        unstable(&sd),
    );
    assert_eq!(undamped.ndof(), n);
    std::fs::remove_dir_all(&dir)?;
    Ok(())
}
