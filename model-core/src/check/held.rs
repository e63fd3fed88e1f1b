//! The "something holds every body" rule: without it `K0` is singular.
//!
//! A body's rigid-body motions (a pad's translation and rotation, a rigid body's translation
//! and pitch) must be held: by a lining (to the disc or to ground), or by springs at as many
//! distinct points as it has rigid motions, to ground or to a body already held. The disc has no
//! rigid motion in its basis (no `k = 0` function), so it is always held. Holding spreads from
//! ground outwards until nothing changes; what is left is reported.

use super::{Problem, Site};
use crate::spec::{BodyKind, Spec};
use std::collections::HashMap;

/// Reports every body that nothing holds (by a lining, or springs to ground or a held body).
pub(super) fn check_held(spec: &Spec, problems: &mut Vec<Problem>) {
    let names: HashMap<&str, usize> = spec
        .bodies
        .iter()
        .enumerate()
        .map(|(i, b)| (b.name.as_str(), i))
        .collect();
    let index = |name: &str| names.get(name).copied();
    let rigid_motions: Vec<usize> = spec
        .bodies
        .iter()
        .map(|b| match &b.kind {
            BodyKind::Disc(_) => 0,
            BodyKind::Pad(_) => 2,
            BodyKind::Rigid(r) => 1 + usize::from(r.pitch.is_some()),
        })
        .collect();
    let mut held: Vec<bool> = rigid_motions.iter().map(|&m| m == 0).collect();
    for l in &spec.linings {
        if let Some(p) = index(&l.pad) {
            held[p] = true;
        }
    }
    // Each spring side: (body, other body or None for ground, positions on the body).
    let mut sides: Vec<(usize, Option<usize>, &[f64])> = Vec::new();
    for s in &spec.springs {
        let positions_b = s.at_b.as_deref().unwrap_or(&s.at);
        let (a, b) = (index(&s.a), index(&s.b));
        if let Some(a) = a {
            sides.push((a, b, &s.at));
        }
        if let Some(b) = b {
            sides.push((b, a, positions_b));
        }
    }
    spread(&sides, &rigid_motions, &mut held);
    for (i, b) in spec.bodies.iter().enumerate() {
        if !held[i] {
            let what = match rigid_motions[i] {
                1 => "its translation",
                _ => "its translation and rotation",
            };
            let message = format!(
                "nothing holds {what} (K0 would be singular): connect `{}` by a lining, or by springs at {} distinct point(s), to ground or to a held body",
                b.name, rigid_motions[i]
            );
            problems.push(Problem::at(spec, Site::BodyNamed(i), message));
        }
    }
}

/// Spreads holding from ground outwards over the spring `sides` until nothing changes: a body
/// with springs at as many distinct points as its `rigid_motions`, to held ends, is held.
fn spread(sides: &[(usize, Option<usize>, &[f64])], rigid_motions: &[usize], held: &mut [bool]) {
    let n = held.len();
    // Holding spreads by at least one body per round, so at most `n` rounds of one pass over
    // the springs each: O(n * springs), with n bounded by `MAX_DOFS`.
    let mut points: Vec<Vec<f64>> = vec![Vec::new(); n];
    for _round in 0..=n {
        for p in &mut points {
            p.clear();
        }
        for &(me, other, xs) in sides {
            if !held[me] && other.is_none_or(|o| held[o]) {
                points[me].extend_from_slice(xs);
            }
        }
        let mut changed = false;
        for i in 0..n {
            if held[i] {
                continue;
            }
            let p = &mut points[i];
            p.sort_by(f64::total_cmp);
            p.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
            let enough = if rigid_motions[i] == 1 {
                !p.is_empty()
            } else {
                p.len() >= rigid_motions[i]
            };
            if enough {
                held[i] = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
}
