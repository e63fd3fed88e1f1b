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
                let (order, a, b) = quadrature_rule(rb, cb, a, b);
                let fr = samples(rb, dr, a, b, order);
                let fc = samples(cb, dc, a, b, order);
                values = quadrature_table(&fr, &fc, &gauss::GaussRule::new(order).on(a, b).1);
            }
        },
    }
    Table { rows, cols, values }
}

fn max_rate(b: &Basis) -> f64 {
    (0..b.len()).map(|j| b.wavenumber(j)).fold(0.0, f64::max)
}

/// The Gauss rule of a product table over `[a, b]`: its order (set by the two bodies' highest
/// rates) and the interval, as the key its samples are shared under.
fn quadrature_rule(rb: &Basis, cb: &Basis, a: f64, b: f64) -> (usize, f64, f64) {
    let rate = max_rate(rb) + max_rate(cb);
    (gauss::order_for(rate, 0.5 * (b - a)), a, b)
}

/// `phi_i^(d)` of every function of `basis` at the nodes of the `order`-point rule on `[a, b]`.
fn samples(basis: &Basis, d: u32, a: f64, b: f64, order: usize) -> Vec<Vec<f64>> {
    let (x, _) = gauss::GaussRule::new(order).on(a, b);
    (0..basis.len())
        .map(|i| basis.eval_points(i, d, &x))
        .collect()
}

/// `T[i][j] = sum_k fr[i][k] fc[j][k] w[k]`, row-major.
fn quadrature_table(fr: &[Vec<f64>], fc: &[Vec<f64>], w: &[f64]) -> Vec<f64> {
    let mut values = Vec::with_capacity(fr.len() * fc.len());
    for p in fr {
        for q in fc {
            values.push(p.iter().zip(q).zip(w).map(|((p, q), w)| p * q * w).sum());
        }
    }
    values
}

/// Runs `f` on every item, in parallel where rayon is built in (the tables of a plan are
/// independent; the result is in item order and does not depend on the thread count).
fn map_all<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    #[cfg(feature = "linalg")]
    {
        use rayon::prelude::*;
        items.par_iter().map(f).collect()
    }
    #[cfg(not(feature = "linalg"))]
    {
        items.iter().map(f).collect()
    }
}

/// The dense table of every `Product` key of `plan` that a term uses (`None` for the others),
/// row-major. By quadrature, each body's samples on a rule are evaluated once and shared by
/// every table over that rule (the same bits as [`evaluate_one`]); tables and samples are
/// evaluated in parallel where rayon is built in: this runs on the serial start-up of every
/// command that reads a spec.
fn product_tables(c: &CheckedSpec, plan: &Plan, method: Method) -> Vec<Option<Table>> {
    let bodies = c.bodies();
    let mut used = vec![false; plan.tables.len()];
    for t in &plan.terms {
        used[t.table] = matches!(plan.tables[t.table].integrand, Integrand::Product { .. });
    }
    let keys: Vec<usize> = (0..plan.tables.len()).filter(|&k| used[k]).collect();
    let tables: Vec<Table> = match method {
        Method::Exact => map_all(&keys, |&k| evaluate_one(c, &plan.tables[k], method)),
        Method::Quadrature => {
            // (body, derivative, a, b, order) of every sample set, and which two each table uses.
            type SampleKey = (usize, u32, u64, u64, usize);
            let mut sample_keys: Vec<SampleKey> = Vec::new();
            let mut index: HashMap<SampleKey, usize> = HashMap::new();
            let mut pairs: Vec<(usize, usize, usize, f64, f64)> = Vec::with_capacity(keys.len());
            for &k in &keys {
                let key = &plan.tables[k];
                let Integrand::Product { a, b, dr, dc } = key.integrand else {
                    continue;
                };
                let (rb, cb) = (&bodies[key.row].basis, &bodies[key.col].basis);
                let (order, a, b) = quadrature_rule(rb, cb, a, b);
                let mut id = |body: usize, d: u32| -> usize {
                    let sk = (body, d, a.to_bits(), b.to_bits(), order);
                    *index.entry(sk).or_insert_with(|| {
                        sample_keys.push(sk);
                        sample_keys.len() - 1
                    })
                };
                let (r, q) = (id(key.row, dr), id(key.col, dc));
                pairs.push((r, q, order, a, b));
            }
            let sampled = map_all(&sample_keys, |&(body, d, a, b, order)| {
                let (a, b) = (f64::from_bits(a), f64::from_bits(b));
                samples(&bodies[body].basis, d, a, b, order)
            });
            map_all(&pairs, |&(r, q, order, a, b)| {
                let w = gauss::GaussRule::new(order).on(a, b).1;
                Table {
                    rows: sampled[r].len(),
                    cols: sampled[q].len(),
                    values: quadrature_table(&sampled[r], &sampled[q], &w),
                }
            })
        }
    };
    let mut out: Vec<Option<Table>> = vec![None; plan.tables.len()];
    for (k, t) in keys.into_iter().zip(tables) {
        out[k] = Some(t);
    }
    out
}

/// The engine data of a plan: dense tables evaluated with `method` (stored column-major), spring points as vectors of
/// test-function values (deduplicated per body and position), terms with block offsets.
pub fn bake(c: &CheckedSpec, plan: &Plan, method: Method) -> Baked {
    let mut baked = Baked::default();
    let mut dense_of: Vec<Option<usize>> = vec![None; plan.tables.len()];
    let mut evaluated = product_tables(c, plan, method);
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
                        let tab = evaluated[t.table]
                            .take()
                            .unwrap_or_else(|| evaluate_one(c, key, method));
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check;

    /// The shared-sample, parallel road of [`bake`] gives every dense table bit for bit as
    /// [`evaluate_one`] evaluates it alone, by quadrature and exactly, and in first-use order.
    #[test]
    fn baked_tables_equal_tables_evaluated_one_by_one() {
        for spec in [crate::brakes::calibrated(), crate::brakes::appendix_b()] {
            let c = check::check(&spec).expect("a built-in brake checks");
            let plan = Plan::new(&c);
            for method in [Method::Quadrature, Method::Exact] {
                let baked = bake(&c, &plan, method);
                let mut expected: Vec<Vec<f64>> = Vec::new();
                let mut seen = vec![false; plan.tables.len()];
                for t in &plan.terms {
                    let key = &plan.tables[t.table];
                    if !matches!(key.integrand, Integrand::Product { .. }) || seen[t.table] {
                        continue;
                    }
                    seen[t.table] = true;
                    let tab = evaluate_one(&c, key, method);
                    let mut col_major = vec![0.0; tab.values.len()];
                    for i in 0..tab.rows {
                        for j in 0..tab.cols {
                            col_major[j * tab.rows + i] = tab.values[i * tab.cols + j];
                        }
                    }
                    expected.push(col_major);
                }
                assert!(expected.len() > 10, "{method:?}: {} tables", expected.len());
                assert_eq!(baked.dense.len(), expected.len(), "{method:?}");
                for (k, (a, b)) in baked.dense.iter().zip(&expected).enumerate() {
                    let same = a.len() == b.len()
                        && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
                    assert!(same, "{method:?}: table {k} differs");
                }
            }
        }
    }
}
