//! Evaluating a plan's tables: exactly (closed forms) or by Gauss-Legendre quadrature.

use super::engine::{Baked, BakedModal, BakedTerm, Block};
use super::plan::{Integrand, Plan, TableKey};
use crate::basis::Basis;
use crate::check::CheckedSpec;
use crate::integrals::{exact, gauss};
use std::collections::HashMap;

/// How to evaluate `Integrand::Product` tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Closed-form integrals of exponential terms (what the macro bakes in).
    Exact,
    /// Gauss-Legendre quadrature with the order set by the block's highest rate.
    Quadrature,
}

/// A dense row-major table: `values[i * cols + j]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Rows (functions of the row body).
    pub rows: usize,
    /// Columns (functions of the column body).
    pub cols: usize,
    /// Entries, row-major.
    pub values: Vec<f64>,
}

/// Evaluates one table.
pub fn evaluate_one(c: &CheckedSpec, key: &TableKey, method: Method) -> Table {
    let rb = &c.bodies()[key.row].basis;
    let cb = &c.bodies()[key.col].basis;
    let (rows, cols) = (rb.len(), cb.len());
    let mut values = vec![0.0; rows * cols];
    match key.integrand {
        Integrand::Entry { i, j } => values[i * cols + j] = 1.0,
        Integrand::Point { x_row, x_col } => {
            let fr: Vec<f64> = (0..rows).map(|i| rb.eval(i, 0, x_row)).collect();
            let fc: Vec<f64> = (0..cols).map(|j| cb.eval(j, 0, x_col)).collect();
            for i in 0..rows {
                for j in 0..cols {
                    values[i * cols + j] = fr[i] * fc[j];
                }
            }
        }
        Integrand::Product { a, b, dr, dc } => match method {
            Method::Exact => {
                let tr: Vec<_> = (0..rows).map(|i| rb.terms(i, dr)).collect();
                let tc: Vec<_> = (0..cols).map(|j| cb.terms(j, dc)).collect();
                for i in 0..rows {
                    for j in 0..cols {
                        values[i * cols + j] = exact::integrate_product(&tr[i], &tc[j], a, b);
                    }
                }
            }
            Method::Quadrature => {
                let rate = max_rate(rb) + max_rate(cb);
                let rule = gauss::GaussRule::new(gauss::order_for(rate, 0.5 * (b - a)));
                let (x, w) = rule.on(a, b);
                let fr: Vec<Vec<f64>> = (0..rows)
                    .map(|i| x.iter().map(|&x| rb.eval(i, dr, x)).collect())
                    .collect();
                let fc: Vec<Vec<f64>> = (0..cols)
                    .map(|j| x.iter().map(|&x| cb.eval(j, dc, x)).collect())
                    .collect();
                for i in 0..rows {
                    for j in 0..cols {
                        values[i * cols + j] = fr[i]
                            .iter()
                            .zip(&fc[j])
                            .zip(&w)
                            .map(|((p, q), w)| p * q * w)
                            .sum();
                    }
                }
            }
        },
    }
    Table { rows, cols, values }
}

fn max_rate(b: &Basis) -> f64 {
    (0..b.len()).map(|j| b.wavenumber(j)).fold(0.0, f64::max)
}

/// The engine data of a plan: dense tables evaluated with `method` (stored column-major), spring points as vectors of
/// test-function values (deduplicated per body and position), terms with block offsets.
pub fn bake(c: &CheckedSpec, plan: &Plan, method: Method) -> Baked {
    let mut baked = Baked::default();
    let mut dense_of: Vec<Option<usize>> = vec![None; plan.tables.len()];
    let mut vector_of: HashMap<(usize, u64), usize> = HashMap::new();
    let bodies = c.bodies();
    for t in &plan.terms {
        let key = &plan.tables[t.table];
        let mut vector = |body: usize, x: f64| -> usize {
            *vector_of.entry((body, x.to_bits())).or_insert_with(|| {
                let basis = &bodies[body].basis;
                baked
                    .vectors
                    .push((0..basis.len()).map(|j| basis.eval(j, 0, x)).collect());
                baked.vectors.len() - 1
            })
        };
        let block = match key.integrand {
            Integrand::Product { .. } => {
                let table = match dense_of[t.table] {
                    Some(i) => i,
                    None => {
                        // Column-major, so that the engine adds each block column contiguously.
                        let tab = evaluate_one(c, key, method);
                        let mut col_major = vec![0.0; tab.values.len()];
                        for i in 0..tab.rows {
                            for j in 0..tab.cols {
                                col_major[j * tab.rows + i] = tab.values[i * tab.cols + j];
                            }
                        }
                        baked.dense.push(col_major);
                        dense_of[t.table] = Some(baked.dense.len() - 1);
                        baked.dense.len() - 1
                    }
                };
                Block::Dense {
                    table,
                    cols: bodies[t.col].basis.len(),
                }
            }
            Integrand::Point { x_row, x_col } => Block::Outer {
                row: vector(key.row, x_row),
                col: vector(key.col, x_col),
            },
            Integrand::Entry { i, j } => Block::Entry { i, j },
        };
        baked.terms.push(BakedTerm {
            part: t.part,
            r0: bodies[t.row].offset,
            c0: bodies[t.col].offset,
            factor: t.factor,
            slot_start: baked.slots.len(),
            slot_len: t.slots.len(),
            block,
        });
        baked.slots.extend_from_slice(&t.slots);
    }
    for m in &plan.modal {
        let mass_start = baked.modal_terms.len();
        baked.modal_terms.extend_from_slice(&m.mass_terms);
        let stiffness_start = baked.modal_terms.len();
        baked.modal_terms.extend_from_slice(&m.stiffness_terms);
        baked.modal.push(BakedModal {
            zeta: m.zeta,
            offset: bodies[m.body].offset,
            len: bodies[m.body].basis.len(),
            mass_start,
            mass_len: m.mass_terms.len(),
            stiffness_start,
            stiffness_len: m.stiffness_terms.len(),
        });
    }
    baked
}
