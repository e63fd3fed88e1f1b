//! The assembly plan: every Galerkin contribution as `factor * product of coefficients * table`.
//!
//! This is the one place the physics of docs/model.md section 4 is written down. A [`Term`] adds
//! `factor * prod(coefficients[slots]) * T` to one block (row body, column body) of one matrix
//! part, where the table `T[i][j]` is an [`Integrand`] evaluated on the two bodies' test
//! functions. Both roads share the plan and differ only in how they evaluate tables: the macro
//! exactly at compile time, the runtime assembler by quadrature. The physics is checked against
//! closed forms, which a shared plan cannot fake.

use crate::check::CheckedSpec;
use crate::coefficient::{Field, Owner};
use crate::spec::{BodyKind, MomentForm, GROUND};
use std::collections::HashMap;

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
    /// Viscous damping `C` (Rayleigh, dashpots; body modal ratios are added at assembly).
    Damping,
    /// Imaginary stiffness `K_imag` (structural loss factors).
    KImag,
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
    /// Bodies with a modal damping ratio (added to `C` at assembly, not a product of
    /// coefficients).
    pub modal: Vec<Modal>,
    /// Table index by key bits (dedup in O(1), so long spring lists stay linear).
    index: HashMap<(usize, usize, [u64; 5]), usize>,
}

/// A body's modal damping ratio: `c_jj = 2 zeta sqrt(k_jj m_jj)` over the body's own dofs,
/// from the diagonals of its own mass and stiffness terms (no springs or linings).
#[derive(Clone, Debug, PartialEq)]
pub struct Modal {
    /// Body index.
    pub body: usize,
    /// Coefficient slot of `zeta`.
    pub zeta: usize,
    /// Indices into [`Plan::terms`] of the body's own mass terms.
    pub mass_terms: Vec<usize>,
    /// Indices into [`Plan::terms`] of the body's own stiffness terms.
    pub stiffness_terms: Vec<usize>,
}

fn key_bits(k: &TableKey) -> (usize, usize, [u64; 5]) {
    let bits = match k.integrand {
        Integrand::Product { a, b, dr, dc } => {
            [0, a.to_bits(), b.to_bits(), u64::from(dr), u64::from(dc)]
        }
        Integrand::Point { x_row, x_col } => [1, x_row.to_bits(), x_col.to_bits(), 0, 0],
        Integrand::Entry { i, j } => [2, i as u64, j as u64, 0, 0],
    };
    (k.row, k.col, bits)
}

impl Plan {
    /// The plan of a checked spec.
    pub fn new(c: &CheckedSpec) -> Plan {
        let mut plan = Plan {
            terms: Vec::new(),
            tables: Vec::new(),
            modal: Vec::new(),
            index: HashMap::new(),
        };
        plan.bodies(c);
        plan.linings(c);
        plan.springs(c);
        plan.rayleigh(c);
        plan
    }

    /// Whether the plan has any damping term (viscous, modal or structural).
    pub fn has_damping(&self) -> bool {
        !self.modal.is_empty()
            || self
                .terms
                .iter()
                .any(|t| matches!(t.part, Part::Damping | Part::KImag))
    }

    /// Adds a term; returns its index (`None` when a slot is missing, which a checked spec
    /// never has: the term is left out rather than panicking).
    fn add(
        &mut self,
        part: Part,
        row: usize,
        col: usize,
        factor: f64,
        slots: &[Option<usize>],
        integrand: Integrand,
    ) -> Option<usize> {
        let slots = slots.iter().copied().collect::<Option<Vec<usize>>>()?;
        let key = TableKey {
            row,
            col,
            integrand,
        };
        let bits = key_bits(&key);
        let table = match self.index.get(&bits) {
            Some(&t) => t,
            None => {
                self.tables.push(key);
                self.index.insert(bits, self.tables.len() - 1);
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
        Some(self.terms.len() - 1)
    }

    /// A body's own terms: mass and bending (and foundation), plus its loss factor on the same
    /// stiffness tables and its modal damping ratio.
    fn bodies(&mut self, c: &CheckedSpec) {
        for (i, b) in c.spec().bodies.iter().enumerate() {
            let o = Owner::Body(i);
            let slot = |f| c.slot(o, f);
            let prod = |a: f64, b: f64, d: u32| Integrand::Product { a, b, dr: d, dc: d };
            let mut mass_terms = Vec::new();
            let mut stiffness_terms = Vec::new();
            let mut stiffness = |plan: &mut Plan, field: Field, integrand: Integrand| {
                let k = plan.add(Part::K0, i, i, 1.0, &[slot(field)], integrand);
                stiffness_terms.extend(k);
                if let Some(eta) = slot(Field::LossFactor) {
                    plan.add(Part::KImag, i, i, 1.0, &[Some(eta), slot(field)], integrand);
                }
            };
            match &b.kind {
                BodyKind::Disc(d) => {
                    let (a, e) = (-d.length / 2.0, d.length / 2.0);
                    let m = self.add(Part::Mass, i, i, 1.0, &[slot(Field::Mass)], prod(a, e, 0));
                    mass_terms.extend(m);
                    stiffness(self, Field::Ei, prod(a, e, 2));
                    stiffness(self, Field::Foundation, prod(a, e, 0));
                }
                BodyKind::Pad(p) => {
                    let (a, e) = (p.centre - p.length / 2.0, p.centre + p.length / 2.0);
                    let m = self.add(Part::Mass, i, i, 1.0, &[slot(Field::Mass)], prod(a, e, 0));
                    mass_terms.extend(m);
                    stiffness(self, Field::Ei, prod(a, e, 2));
                }
                BodyKind::Rigid(r) => {
                    let m = slot(Field::Mass);
                    self.add(Part::Mass, i, i, 1.0, &[m], Integrand::Entry { i: 0, j: 0 });
                    if let Some(pitch) = &r.pitch {
                        let lp = pitch.length;
                        // The pitch dof q moves x by q 2(x - c)/Lp: rotation 2q/Lp, so M = 4J/Lp^2.
                        let (factor, slot) = match &pitch.inertia {
                            Some(_) => (4.0 / (lp * lp), slot(Field::PitchInertia)),
                            None => (1.0 / 3.0, m), // J = M Lp^2 / 12
                        };
                        self.add(
                            Part::Mass,
                            i,
                            i,
                            factor,
                            &[slot],
                            Integrand::Entry { i: 1, j: 1 },
                        );
                    }
                }
            }
            if let Some(zeta) = slot(Field::DampingRatio) {
                self.modal.push(Modal {
                    body: i,
                    zeta,
                    mass_terms,
                    stiffness_terms,
                });
            }
        }
    }

    /// Per lining between disc `D` and pad `P` over the pad `[a, b]` (docs/model.md section 4,
    /// one side):
    /// `K0`: `DD +k_l I`, `DP -k_l I`, `PD -k_l I`, `PP +k_l I`;
    /// `K_LD`: `DD +mu k_l h/2 J`, `DP -mu k_l h/2 J`, `PD +mu k_l t J`, `PP -mu k_l t J`;
    /// `K_FF`: `DD +mu N0 F`, `PD -mu N0 F`; friction terms times the rotation sign.
    /// The side of the pad drops out: both the compression and the lever arm flip with it.
    /// A lining dashpot `c_l` adds the `K0` blocks with `c_l` for `k_l` to `C`.
    fn linings(&mut self, c: &CheckedSpec) {
        let spec = c.spec();
        for (li, l) in spec.linings.iter().enumerate() {
            let o = Owner::Lining(li);
            let Some(d) = c.body_index(&l.disc) else {
                continue;
            };
            let kl = c.slot(o, Field::Stiffness);
            let cl = c.slot(o, Field::Damping);
            let mu = c.slot(o, Field::Friction);
            let n0 = c.slot(o, Field::Preload);
            let h = c.slot(Owner::Body(d), Field::Thickness);
            let sign = l.rotation.sign();
            let pad = if l.pad == GROUND {
                None
            } else {
                c.body_index(&l.pad)
            };
            let (a, b, t) = match (pad, l.span) {
                (Some(p), _) => {
                    let BodyKind::Pad(pd) = &spec.bodies[p].kind else {
                        continue;
                    };
                    let t = c.slot(Owner::Body(p), Field::Offset);
                    (pd.centre - pd.length / 2.0, pd.centre + pd.length / 2.0, t)
                }
                (None, Some([a, b])) => (a, b, None),
                (None, None) => continue,
            };
            let i = Integrand::Product { a, b, dr: 0, dc: 0 };
            let f = Integrand::Product { a, b, dr: 0, dc: 1 };
            // J: paper form integral phi_a phi_b'; consistent form -integral phi_a' phi_b.
            let (j, js) = match l.form {
                MomentForm::Paper => (f, 1.0),
                MomentForm::Consistent => (Integrand::Product { a, b, dr: 1, dc: 0 }, -1.0),
            };
            let normal = |plan: &mut Plan, row, col, factor| {
                plan.add(Part::K0, row, col, factor, &[kl], i);
                if cl.is_some() {
                    plan.add(Part::Damping, row, col, factor, &[cl], i);
                }
            };
            normal(self, d, d, 1.0);
            if l.lining_deformation {
                self.add(Part::Kld, d, d, sign * js * 0.5, &[mu, kl, h], j);
            }
            if l.follower_force {
                self.add(Part::Kff, d, d, sign, &[mu, n0], f);
            }
            if let (Some(p), Some(t)) = (pad, t) {
                normal(self, d, p, -1.0);
                normal(self, p, d, -1.0);
                normal(self, p, p, 1.0);
                if l.lining_deformation {
                    self.add(Part::Kld, d, p, -sign * js * 0.5, &[mu, kl, h], j);
                    self.add(Part::Kld, p, d, sign * js, &[mu, kl, Some(t)], j);
                    self.add(Part::Kld, p, p, -sign * js, &[mu, kl, Some(t)], j);
                }
                if l.follower_force {
                    self.add(Part::Kff, p, d, -sign, &[mu, n0], f);
                }
            }
        }
    }

    /// Each spring `k` adds `k g g^T`, `g = +phi_a(x_a)` on `a`, `-phi_b(x_b)` on `b`; its
    /// dashpot `c` adds `c g g^T` to `C`.
    fn springs(&mut self, c: &CheckedSpec) {
        for (si, s) in c.spec().springs.iter().enumerate() {
            let a = c.body_index(&s.a);
            let b = c.body_index(&s.b);
            let at_b = s.at_b.as_ref().unwrap_or(&s.at);
            let nc = s.damping.as_ref().map_or(0, Vec::len);
            for (q, (&xa, &xb)) in s.at.iter().zip(at_b).enumerate() {
                let kq = if s.stiffness.len() == 1 { 0 } else { q };
                let k = c.slot(
                    Owner::Spring {
                        spring: si,
                        position: kq,
                    },
                    Field::Stiffness,
                );
                let damper = (nc > 0).then(|| {
                    let cq = if nc == 1 { 0 } else { q };
                    let owner = Owner::Spring {
                        spring: si,
                        position: cq,
                    };
                    c.slot(owner, Field::Damping)
                });
                let point = |x_row, x_col| Integrand::Point { x_row, x_col };
                let block = |plan: &mut Plan, row, col, factor, integrand| {
                    plan.add(Part::K0, row, col, factor, &[k], integrand);
                    if let Some(cq) = damper {
                        plan.add(Part::Damping, row, col, factor, &[cq], integrand);
                    }
                };
                if let Some(a) = a {
                    block(self, a, a, 1.0, point(xa, xa));
                }
                if let Some(b) = b {
                    block(self, b, b, 1.0, point(xb, xb));
                }
                if let (Some(a), Some(b)) = (a, b) {
                    block(self, a, b, -1.0, point(xa, xb));
                    block(self, b, a, -1.0, point(xb, xa));
                }
            }
        }
    }

    /// Global Rayleigh damping `C += alpha M + beta K0`: every mass term again with `alpha`,
    /// every `K0` term again with `beta`.
    fn rayleigh(&mut self, c: &CheckedSpec) {
        let alpha = c.slot(Owner::Global, Field::Alpha);
        let beta = c.slot(Owner::Global, Field::Beta);
        if alpha.is_none() && beta.is_none() {
            return;
        }
        let existing = self.terms.clone();
        for t in existing {
            let extra = match t.part {
                Part::Mass => alpha,
                Part::K0 => beta,
                _ => None,
            };
            if let Some(x) = extra {
                let mut slots: Vec<Option<usize>> = vec![Some(x)];
                slots.extend(t.slots.iter().map(|&s| Some(s)));
                let integrand = self.tables[t.table].integrand;
                self.add(Part::Damping, t.row, t.col, t.factor, &slots, integrand);
            }
        }
    }
}
