//! The kernel against the plain entry-by-entry sum.

use super::*;

/// Deterministic values in `[-1, 1)` (a 64-bit linear congruential generator).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    fn vectors(&mut self, n: usize, modes: usize) -> DMatrix<Complex64> {
        DMatrix::from_fn(n, modes, |_, _| Complex64::new(self.next(), self.next()))
    }
}

/// `y_j^H T x_j` entry by entry, and the sum of the entries' magnitudes (for the tolerance).
fn entry_by_entry(
    t: &DMatrix<f64>,
    (x, y): (&DMatrix<Complex64>, &DMatrix<Complex64>),
    j: usize,
) -> (Complex64, f64) {
    let (mut b, mut scale) = (Complex64::new(0.0, 0.0), 0.0);
    for c in 0..t.ncols() {
        for r in 0..t.nrows() {
            let term = y[(r, j)].conj() * t[(r, c)] * x[(c, j)];
            b += term;
            scale += term.norm();
        }
    }
    (b, scale)
}

/// Every block width (the last block's one to four vectors, split in parts, and whole
/// blocks), both kinds of table and both instruction sets give the forms of the plain sum.
#[test]
fn forms_equal_the_entry_by_entry_sum_for_every_block_width_and_kind_of_table() {
    let n = 23;
    let mut rng = Lcg(7);
    // Columns of 0 to 23 rows in one or more runs of varied lengths; not a product.
    let general = DMatrix::from_fn(n, n, |r, c| {
        if r == c || (r * 7 + c * 3) % 5 < 2 {
            rng.next()
        } else {
            0.0
        }
    });
    // A point spring's `k g g^T`-like product over some rows and columns.
    let u: Vec<f64> = (0..n)
        .map(|r| if r % 4 == 1 { 0.0 } else { rng.next() })
        .collect();
    let w: Vec<f64> = (0..n)
        .map(|c| if c % 3 == 0 { 0.0 } else { rng.next() })
        .collect();
    let outer = DMatrix::from_fn(n, n, |r, c| u[r] * w[c]);
    for modes in [1, 2, 3, 4, 5, 7, 8, 9, 12, 13, 15, 16, 17, 20, 31, 33, 47] {
        let (x, y) = (rng.vectors(n, modes), rng.vectors(n, modes));
        let mut basis = Basis::new(&x, &y);
        for arch in [Arch::new(), Arch::Scalar] {
            basis.arch = arch;
            let (mut own, mut rank_one) = (OwnedTable::default(), RankOne::default());
            let mut forms = Forms::new(basis.stride);
            for (what, t, product) in [("general", &general, false), ("outer", &outer, true)] {
                own.dense(t);
                let table = own.table();
                let nnz = table.check(n, &|| what.into()).unwrap();
                let mut factors = Vec::new();
                let item = basis.item(table, nnz, &mut rank_one, &mut factors);
                assert_eq!(matches!(item, Item::Outer { .. }), product, "{what}");
                // Twice in one pass: the second table's forms are not the first's.
                basis.forms(&[item.clone(), item], &factors, &mut forms);
                for j in 0..modes {
                    let (want, scale) = entry_by_entry(t, (&x, &y), j);
                    for i in 0..2 {
                        let got = forms.at(i, j);
                        assert!(
                            (got - want).norm() <= 1e-14 * scale,
                            "{what}, {modes} modes, {arch:?}, table {i}, mode {j}: \
                             {got} vs {want}"
                        );
                    }
                }
            }
        }
    }
}
