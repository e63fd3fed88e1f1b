//! Matrix models at FE size: DEVX6 (4,669 dofs, from the test data beside the repository when
//! present) read with its factors and checked against its files, and a sparse model beyond the
//! dense solve's memory limit, which loads and whose dense solve is refused before it starts.

use super::matrix_factors::{scratch, write};
use model_core::__private::matrix_model::{read_sparse, MatrixModel, Which};
use model_core::{modes, Model};
use std::path::{Path, PathBuf};

/// The DEVX6 test data: `../shared/fe/devx6` beside the repository, or under the folder
/// `SQUEAL_SHARED` names (a git worktree elsewhere).
fn devx6() -> Option<PathBuf> {
    let beside = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared");
    let root = std::env::var_os("SQUEAL_SHARED").map_or(beside, PathBuf::from);
    let dir = root.join("fe/devx6");
    if dir.join("K1.mtx").is_file() {
        Some(dir)
    } else {
        eprintln!("SKIP: DEVX6 test data not found at {}", dir.display());
        None
    }
}

/// `examples/devx6.toml` with its data folder replaced by `dir` (the same manifest wherever
/// the data is).
fn devx6_manifest(dir: &Path) -> PathBuf {
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/devx6.toml");
    let text = std::fs::read_to_string(example).expect("examples/devx6.toml");
    assert!(text.contains("\"../../shared/fe/devx6/"));
    let text = text.replace("../../shared/fe/devx6", &dir.display().to_string());
    write(&scratch("devx6"), "devx6.toml", &text)
}

/// `y = A x` for a sparse `A`.
fn matvec(a: &faer::sparse::SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.nrows()];
    for (j, &xj) in x.iter().enumerate() {
        let r = a.col_range(j);
        for (&i, &v) in a.row_idx()[r.clone()].iter().zip(&a.val()[r]) {
            y[i] += v * xj;
        }
    }
    y
}

/// DEVX6 reads sparse: 4,669 dofs, every file's entries as the data's table counts them (the
/// expanded pattern, explicit zeros included), the factors at `omega = 4 pi` as the paper
/// writes `C` and `K`, one entry of `K` and a product `K x`, `C x` checked against the files
/// summed by hand.
#[test]
fn devx6_reads_with_its_factors() {
    let Some(dir) = devx6() else { return };
    let model = MatrixModel::load(devx6_manifest(&dir)).expect("DEVX6 loads");
    assert_eq!(model.ndof(), 4669);
    let table = [
        ("M1", 93_207),
        ("D1", 5_683),
        ("DG", 66_643),
        ("DR", 5_683),
        ("D4", 23_885),
        ("K1", 280_845),
        ("KR", 21_646),
        ("KGeo", 280_871),
    ];
    let files: Vec<_> = table
        .iter()
        .map(|(f, nnz)| {
            let m = read_sparse(&dir.join(format!("{f}.mtx"))).unwrap();
            assert_eq!(m.val().len(), *nnz, "{f}");
            m
        })
        .collect();
    let omega = 4.0 * std::f64::consts::PI;
    let parts: Vec<_> = model.sparse_parts().collect();
    let value = |label: &str| {
        let p = parts.iter().find(|p| p.label == label).expect(label);
        (p.which, p.value)
    };
    assert_eq!(value("mass"), (Which::Mass, 1.0));
    assert_eq!(value("stiffness"), (Which::Stiffness, 1.0));
    assert_eq!(value("damping"), (Which::Damping, 1.0));
    assert_eq!(value("DG"), (Which::Damping, omega));
    assert_eq!(value("DR/omega"), (Which::Damping, 1.0 / omega));
    assert_eq!(value("-DR"), (Which::Damping, -1.0));
    let d4 = value("D4").1 * 2.0 * std::f64::consts::PI * 1600.0;
    assert!((d4 - 1.0).abs() < 1e-15, "{d4}");
    assert_eq!(value("KR"), (Which::Stiffness, 1.0));
    assert_eq!(value("KGeo omega^2"), (Which::Stiffness, omega * omega));
    assert_eq!(value("-KGeo"), (Which::Stiffness, -1.0));
    // One entry of K = K1 + KR + (omega^2 - 1) KGeo, where all three are non-zero.
    let get = |m: &faer::sparse::SparseColMat<usize, f64>, i: usize, j: usize| {
        let r = m.col_range(j);
        let rows = &m.row_idx()[r.clone()];
        rows.binary_search(&i).map_or(0.0, |k| m.val()[r][k])
    };
    let (k1, kr, kgeo) = (&files[5], &files[6], &files[7]);
    let (i, j) = (0..k1.ncols())
        .flat_map(|j| {
            let r = kr.col_range(j);
            kr.row_idx()[r]
                .iter()
                .map(move |&i| (i, j))
                .collect::<Vec<_>>()
        })
        .find(|&(i, j)| i != j && get(k1, i, j) != 0.0 && get(kgeo, i, j) != 0.0)
        .expect("an entry all three share");
    let by_hand = get(k1, i, j) + get(kr, i, j) + (omega * omega - 1.0) * get(kgeo, i, j);
    let assembled: f64 = parts
        .iter()
        .filter(|p| p.which == Which::Stiffness)
        .map(|p| p.value * get(p.matrix, i, j))
        .sum();
    assert!(
        (assembled - by_hand).abs() <= 1e-14 * by_hand.abs(),
        "K({i}, {j})"
    );
    // K x and C x of the model's parts against the README's combination of the files.
    let x: Vec<f64> = (0..model.ndof())
        .map(|i| ((i * 37 % 101) as f64 - 50.0) / 7.0)
        .collect();
    let product = |which: Which| {
        let mut y = vec![0.0; x.len()];
        for p in parts.iter().filter(|p| p.which == which) {
            for (yi, v) in y.iter_mut().zip(matvec(p.matrix, &x)) {
                *yi += p.value * v;
            }
        }
        y
    };
    let combine = |terms: &[(usize, f64)]| {
        let mut y = vec![0.0; x.len()];
        for &(f, c) in terms {
            for (yi, v) in y.iter_mut().zip(matvec(&files[f], &x)) {
                *yi += c * v;
            }
        }
        y
    };
    let two_pi_f = 2.0 * std::f64::consts::PI * 1600.0;
    let k_hand = combine(&[(5, 1.0), (6, 1.0), (7, omega * omega - 1.0)]);
    let c_hand = combine(&[
        (1, 1.0),
        (2, omega),
        (3, 1.0 / omega - 1.0),
        (4, 1.0 / two_pi_f),
    ]);
    for (which, hand) in [(Which::Stiffness, k_hand), (Which::Damping, c_hand)] {
        let got = product(which);
        let scale = hand.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let err = got
            .iter()
            .zip(&hand)
            .fold(0.0f64, |a, (g, h)| a.max((g - h).abs()));
        assert!(
            scale > 0.0 && err <= 1e-13 * scale,
            "{which:?}: {err:e} of {scale:e}"
        );
    }
    // The groups (one per part, O(nnz)) write K as the direct sum does, to round-off.
    let (groups, _) = model.groups().expect("groups at any size");
    assert_eq!(groups.len(), 10, "the mass and nine parts");
    let entries: usize = (0..groups.len()).map(|g| groups.entries(g).count()).sum();
    assert_eq!(
        entries,
        model.nnz(),
        "the groups hold each part's entries once"
    );
    // 4,669 dofs fit the dense solve's memory limit (2n = 9,338 states: about 8.4 GB).
    assert!(model_core::__private::modes::error::check_size(model.ndof()).is_ok());
}

/// The 3,000-dof cap of the beam models does not apply to matrices: a 4,000-dof model loads and
/// gives its groups; one whose dense solve would exceed the memory limit loads too, and its
/// solve is refused before any dense matrix is made, naming the size and the limit.
#[test]
fn a_large_sparse_model_loads_and_a_dense_solve_beyond_memory_is_refused() {
    let dir = scratch("large");
    let diagonal = |n: usize, x: f64| {
        let lines: Vec<String> = (1..=n).map(|i| format!("{i} {i} {x}")).collect();
        format!(
            "%%MatrixMarket matrix coordinate real symmetric\n{n} {n} {n}\n{}\n",
            lines.join("\n")
        )
    };
    for n in [4_000, 40_000] {
        write(&dir, "M.mtx", &diagonal(n, 2.0));
        write(&dir, "K.mtx", &diagonal(n, 8.0));
        let path = write(
            &dir,
            "model.toml",
            "mass = \"M.mtx\"\nstiffness = \"K.mtx\"\n",
        );
        let model = MatrixModel::load(&path).expect("a large sparse model loads");
        assert_eq!((model.ndof(), model.nnz()), (n, 2 * n));
        assert!(model.groups().is_some());
        let fits = model_core::__private::modes::error::check_size(n);
        if n == 4_000 {
            assert!(fits.is_ok(), "{fits:?}");
            continue;
        }
        let e = modes::eigenvalues_of(&model).unwrap_err().to_string();
        assert_eq!(
            e,
            "40000 dofs: the dense eigen-solve needs about 614.4 GB, above its limit of 8.6 GB; \
             reduce the model"
        );
    }
}
