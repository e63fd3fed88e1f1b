//! Evaluating a plan's tables: exactly (closed forms) or by Gauss-Legendre quadrature.

use super::plan::{Integrand, Plan, TableKey};
use crate::basis::Basis;
use crate::check::CheckedSpec;
use crate::integrals::{exact, gauss};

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

/// Evaluates every table of a plan.
pub fn evaluate(c: &CheckedSpec, plan: &Plan, method: Method) -> Vec<Table> {
    plan.tables
        .iter()
        .map(|key| evaluate_one(c, key, method))
        .collect()
}

/// Evaluates one table.
pub fn evaluate_one(c: &CheckedSpec, key: &TableKey, method: Method) -> Table {
    let rb = &c.bodies[key.row].basis;
    let cb = &c.bodies[key.col].basis;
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
