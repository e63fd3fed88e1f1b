//! Stage 4, integrate: every table of the shared assembly plan, evaluated at compile time.
//!
//! Products of test functions (`Integrand::Product`) are integrated in closed form by
//! model-core's exact integrator (`Method::Exact`); the runtime road uses quadrature on the same
//! plan, so the two check each other. A point spring's table is the outer product
//! `phi_row(x_row) phi_col(x_col)^T`: only the two vectors are kept (deduplicated per body and
//! position), and the rank-1 update is done at run time.

use model_core::assembly::plan::{Integrand, Part, Plan};
use model_core::assembly::tables::{self, Method};
use model_core::check::CheckedSpec;

/// How a term's table is stored in the generated code.
pub enum Tab {
    /// A dense row-major table, index into [`Baked::dense`].
    Dense(usize),
    /// Outer product of two vectors, indices into [`Baked::vectors`].
    Outer(usize, usize),
    /// A single 1 at `(i, j)`.
    Entry(usize, usize),
}

/// One term: `factor * prod(c[slots]) * table` added at `(r0, c0)` of one matrix part.
pub struct BakedTerm {
    /// 0 mass, 1 `K0`, 2 `K_FF`, 3 `K_LD`.
    pub part: u8,
    /// First row.
    pub r0: usize,
    /// First column.
    pub c0: usize,
    /// Columns of the block.
    pub cols: usize,
    /// Constant factor.
    pub factor: f64,
    /// Coefficient slots multiplied together.
    pub slots: Vec<usize>,
    /// The table.
    pub tab: Tab,
}

/// Everything the emitted code needs from the integrals.
pub struct Baked {
    /// Dense tables, row-major.
    pub dense: Vec<Vec<f64>>,
    /// Test-function values at spring positions.
    pub vectors: Vec<Vec<f64>>,
    /// Terms in plan order.
    pub terms: Vec<BakedTerm>,
}

/// The matrix-part code of the generated `assemble(part)`.
pub fn part_code(p: Part) -> u8 {
    match p {
        Part::Mass => 0,
        Part::K0 => 1,
        Part::Kff => 2,
        Part::Kld => 3,
    }
}

/// Evaluates every table of the plan of `c`.
pub fn bake(c: &CheckedSpec) -> Baked {
    let plan = Plan::new(c);
    let mut dense = Vec::new();
    let mut dense_of = vec![None; plan.tables.len()];
    let mut vectors: Vec<Vec<f64>> = Vec::new();
    let mut vector_keys: Vec<(usize, u64)> = Vec::new();
    let mut vector = |body: usize, x: f64| -> usize {
        let key = (body, x.to_bits());
        if let Some(i) = vector_keys.iter().position(|k| *k == key) {
            return i;
        }
        let basis = &c.bodies[body].basis;
        vectors.push((0..basis.len()).map(|j| basis.eval(j, 0, x)).collect());
        vector_keys.push(key);
        vectors.len() - 1
    };
    let mut terms = Vec::new();
    for t in &plan.terms {
        let key = &plan.tables[t.table];
        let tab = match key.integrand {
            Integrand::Product { .. } => {
                let i = *dense_of[t.table].get_or_insert_with(|| {
                    dense.push(tables::evaluate_one(c, key, Method::Exact).values);
                    dense.len() - 1
                });
                Tab::Dense(i)
            }
            Integrand::Point { x_row, x_col } => {
                Tab::Outer(vector(key.row, x_row), vector(key.col, x_col))
            }
            Integrand::Entry { i, j } => Tab::Entry(i, j),
        };
        terms.push(BakedTerm {
            part: part_code(t.part),
            r0: c.bodies[t.row].offset,
            c0: c.bodies[t.col].offset,
            cols: c.bodies[t.col].basis.len(),
            factor: t.factor,
            slots: t.slots.clone(),
            tab,
        });
    }
    Baked {
        dense,
        vectors,
        terms,
    }
}
