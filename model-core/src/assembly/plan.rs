//! The assembly plan: every Galerkin contribution as `factor * product of coefficients * table`.
//!
//! This is the one place the physics of MODEL.md section 4 is written down. A [`Term`] adds
//! `factor * prod(coefficients[slots]) * T` to one block (row body, column body) of one matrix
//! part, where the table `T[i][j]` is an [`Integrand`] evaluated on the two bodies' test
//! functions. Both roads share the plan and differ only in how they evaluate tables: the macro
//! exactly at compile time, the runtime assembler by quadrature. The physics is checked against
//! closed forms, which a shared plan cannot fake.

use crate::check::CheckedSpec;
use crate::spec::{BodyKind, MomentForm, GROUND};

/// Which matrix a term adds to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Part {
    /// Mass `M`.
    Mass,
    /// Zero-friction stiffness `K0` (symmetric positive definite).
    K0,
    /// Follower-force stiffness `K_FF`.
    Kff,
    /// Lining-deformation stiffness `K_LD`.
    Kld,
}

/// What a table holds: `T[i][j]` for row function `i` and column function `j`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integrand {
    /// `integral_a^b phi_i^(dr) phi_j^(dc) dx`.
    Product {
        /// Lower limit, m.
        a: f64,
        /// Upper limit, m.
        b: f64,
        /// Derivative order of the row function.
        dr: u32,
        /// Derivative order of the column function.
        dc: u32,
    },
    /// `phi_i(x_row) phi_j(x_col)`: a point spring.
    Point {
        /// Position on the row body, m.
        x_row: f64,
        /// Position on the column body, m.
        x_col: f64,
    },
    /// 1 at `(i, j)`, 0 elsewhere: rigid-body mass.
    Entry {
        /// Row function.
        i: usize,
        /// Column function.
        j: usize,
    },
}

/// One contribution to one block of one matrix part.
#[derive(Clone, Debug, PartialEq)]
pub struct Term {
    /// Matrix part.
    pub part: Part,
    /// Row body index.
    pub row: usize,
    /// Column body index.
    pub col: usize,
    /// Constant factor (signs, `1/2`, `4/Lp^2`).
    pub factor: f64,
    /// Runtime coefficients multiplied together (indices into `CheckedSpec::coefficients`).
    pub slots: Vec<usize>,
    /// Index into [`Plan::tables`].
    pub table: usize,
}

/// A table to evaluate once: an integrand on a (row body, column body) pair.
#[derive(Clone, Debug, PartialEq)]
pub struct TableKey {
    /// Row body index.
    pub row: usize,
    /// Column body index.
    pub col: usize,
    /// What to evaluate.
    pub integrand: Integrand,
}

/// Every term of a model, with the distinct tables they use.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Contributions.
    pub terms: Vec<Term>,
    /// Distinct tables (each evaluated once).
    pub tables: Vec<TableKey>,
}

impl Plan {
    /// The plan of a checked spec.
    pub fn new(c: &CheckedSpec) -> Plan {
        let mut plan = Plan {
            terms: Vec::new(),
            tables: Vec::new(),
        };
        plan.bodies(c);
        plan.linings(c);
        plan.springs(c);
        plan
    }

    fn add(
        &mut self,
        part: Part,
        row: usize,
        col: usize,
        factor: f64,
        slots: Vec<usize>,
        integrand: Integrand,
    ) {
        let key = TableKey {
            row,
            col,
            integrand,
        };
        let table = match self.tables.iter().position(|t| *t == key) {
            Some(t) => t,
            None => {
                self.tables.push(key);
                self.tables.len() - 1
            }
        };
        self.terms.push(Term {
            part,
            row,
            col,
            factor,
            slots,
            table,
        });
    }

    fn bodies(&mut self, c: &CheckedSpec) {
        for (i, b) in c.spec.bodies.iter().enumerate() {
            let path = |f: &str| format!("bodies.{}.{f}", b.name);
            let prod = |a: f64, b: f64, d: u32| Integrand::Product { a, b, dr: d, dc: d };
            match &b.kind {
                BodyKind::Disc(d) => {
                    let (a, e) = (-d.length / 2.0, d.length / 2.0);
                    self.add(
                        Part::Mass,
                        i,
                        i,
                        1.0,
                        vec![c.slot(&d.mass, &path("mass"))],
                        prod(a, e, 0),
                    );
                    self.add(
                        Part::K0,
                        i,
                        i,
                        1.0,
                        vec![c.slot(&d.ei, &path("ei"))],
                        prod(a, e, 2),
                    );
                    self.add(
                        Part::K0,
                        i,
                        i,
                        1.0,
                        vec![c.slot(&d.foundation, &path("foundation"))],
                        prod(a, e, 0),
                    );
                }
                BodyKind::Pad(p) => {
                    let (a, e) = (p.centre - p.length / 2.0, p.centre + p.length / 2.0);
                    self.add(
                        Part::Mass,
                        i,
                        i,
                        1.0,
                        vec![c.slot(&p.mass, &path("mass"))],
                        prod(a, e, 0),
                    );
                    self.add(
                        Part::K0,
                        i,
                        i,
                        1.0,
                        vec![c.slot(&p.ei, &path("ei"))],
                        prod(a, e, 2),
                    );
                }
                BodyKind::Rigid(r) => {
                    let m = c.slot(&r.mass, &path("mass"));
                    self.add(
                        Part::Mass,
                        i,
                        i,
                        1.0,
                        vec![m],
                        Integrand::Entry { i: 0, j: 0 },
                    );
                    if let Some(pitch) = &r.pitch {
                        let lp = pitch.length;
                        // The pitch dof q moves x by q 2(x - c)/Lp: rotation 2q/Lp, so M = 4J/Lp^2.
                        let (factor, slot) = match &pitch.inertia {
                            Some(j) => (4.0 / (lp * lp), c.slot(j, &path("pitch.inertia"))),
                            None => (1.0 / 3.0, m), // J = M Lp^2 / 12
                        };
                        self.add(
                            Part::Mass,
                            i,
                            i,
                            factor,
                            vec![slot],
                            Integrand::Entry { i: 1, j: 1 },
                        );
                    }
                }
            }
        }
    }

    /// Per lining between disc `D` and pad `P` over the pad `[a, b]` (MODEL.md 4, one side):
    /// `K0`: `DD +k_l I`, `DP -k_l I`, `PD -k_l I`, `PP +k_l I`;
    /// `K_LD`: `DD +mu k_l h/2 J`, `DP -mu k_l h/2 J`, `PD +mu k_l t J`, `PP -mu k_l t J`;
    /// `K_FF`: `DD +mu N0 F`, `PD -mu N0 F`; friction terms times the rotation sign.
    /// The side of the pad drops out: both the compression and the lever arm flip with it.
    fn linings(&mut self, c: &CheckedSpec) {
        for (li, l) in c.spec.linings.iter().enumerate() {
            let path = |f: &str| format!("linings[{li}].{f}");
            let d = c.body_index(&l.disc).expect("checked");
            let BodyKind::Disc(disc) = &c.spec.bodies[d].kind else {
                unreachable!("checked")
            };
            let kl = c.slot(&l.stiffness, &path("stiffness"));
            let mu = c.slot(&l.friction, &path("friction"));
            let n0 = c.slot(&l.preload, &path("preload"));
            let h = c.slot(&disc.thickness, &format!("bodies.{}.thickness", l.disc));
            let sign = l.rotation.sign();
            let pad = if l.pad == GROUND {
                None
            } else {
                c.body_index(&l.pad)
            };
            let (a, b, t) = match pad {
                Some(p) => {
                    let BodyKind::Pad(pd) = &c.spec.bodies[p].kind else {
                        unreachable!("checked")
                    };
                    let t = c.slot(&pd.offset, &format!("bodies.{}.offset", l.pad));
                    (
                        pd.centre - pd.length / 2.0,
                        pd.centre + pd.length / 2.0,
                        Some(t),
                    )
                }
                None => {
                    let [a, b] = l.span.expect("checked");
                    (a, b, None)
                }
            };
            let i = Integrand::Product { a, b, dr: 0, dc: 0 };
            let f = Integrand::Product { a, b, dr: 0, dc: 1 };
            // J: paper form integral phi_a phi_b'; consistent form -integral phi_a' phi_b.
            let (j, js) = match l.form {
                MomentForm::Paper => (f, 1.0),
                MomentForm::Consistent => (Integrand::Product { a, b, dr: 1, dc: 0 }, -1.0),
            };
            self.add(Part::K0, d, d, 1.0, vec![kl], i);
            if l.lining_deformation {
                self.add(Part::Kld, d, d, sign * js * 0.5, vec![mu, kl, h], j);
            }
            if l.follower_force {
                self.add(Part::Kff, d, d, sign, vec![mu, n0], f);
            }
            if let (Some(p), Some(t)) = (pad, t) {
                self.add(Part::K0, d, p, -1.0, vec![kl], i);
                self.add(Part::K0, p, d, -1.0, vec![kl], i);
                self.add(Part::K0, p, p, 1.0, vec![kl], i);
                if l.lining_deformation {
                    self.add(Part::Kld, d, p, -sign * js * 0.5, vec![mu, kl, h], j);
                    self.add(Part::Kld, p, d, sign * js, vec![mu, kl, t], j);
                    self.add(Part::Kld, p, p, -sign * js, vec![mu, kl, t], j);
                }
                if l.follower_force {
                    self.add(Part::Kff, p, d, -sign, vec![mu, n0], f);
                }
            }
        }
    }

    /// Each spring `k` adds `k g g^T`, `g = +phi_a(x_a)` on `a`, `-phi_b(x_b)` on `b`.
    fn springs(&mut self, c: &CheckedSpec) {
        for (si, s) in c.spec.springs.iter().enumerate() {
            let a = c.body_index(&s.a);
            let b = c.body_index(&s.b);
            let at_b = s.at_b.as_ref().unwrap_or(&s.at);
            for (q, (&xa, &xb)) in s.at.iter().zip(at_b).enumerate() {
                let kq = if s.stiffness.len() == 1 { 0 } else { q };
                let k = c.slot(&s.stiffness[kq], &format!("springs[{si}].stiffness[{kq}]"));
                let point = |x_row, x_col| Integrand::Point { x_row, x_col };
                if let Some(a) = a {
                    self.add(Part::K0, a, a, 1.0, vec![k], point(xa, xa));
                }
                if let Some(b) = b {
                    self.add(Part::K0, b, b, 1.0, vec![k], point(xb, xb));
                }
                if let (Some(a), Some(b)) = (a, b) {
                    self.add(Part::K0, a, b, -1.0, vec![k], point(xa, xb));
                    self.add(Part::K0, b, a, -1.0, vec![k], point(xb, xa));
                }
            }
        }
    }
}
