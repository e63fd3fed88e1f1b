//! The "something holds every body" rule: without it `K0` is singular.
//!
//! A body's rigid-body motions (a pad's translation and rotation, a rigid body's translation
//! and pitch) must be held: by a lining (to the disc or to ground), or by springs at as many
//! distinct points as it has rigid motions, to ground or to a body already held. The disc has no
//! rigid motion in its basis (no `k = 0` function), so it is always held. Holding spreads from
//! ground outwards until nothing changes; what is left is reported.

use super::Problem;
use crate::spec::{BodyKind, Spec, GROUND};

pub(super) fn check_held(spec: &Spec, problems: &mut Vec<Problem>) {
    let n = spec.bodies.len();
    let index = |name: &str| spec.bodies.iter().position(|b| b.name == name);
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
    let mut lined = vec![false; n];
    for l in &spec.linings {
        if let Some(p) = index(&l.pad) {
            lined[p] = true;
        }
    }
    loop {
        let mut changed = false;
        for i in 0..n {
            if held[i] {
                continue;
            }
            let mut points: Vec<f64> = Vec::new();
            for s in &spec.springs {
                let positions_b = s.at_b.as_ref().unwrap_or(&s.at);
                let sides = [(&s.a, &s.b, &s.at), (&s.b, &s.a, positions_b)];
                for (me, other, xs) in sides {
                    if index(me) != Some(i) {
                        continue;
                    }
                    let other_held = other == GROUND || index(other).is_some_and(|o| held[o]);
                    if other_held {
                        points.extend(xs.iter().copied());
                    }
                }
            }
            points.sort_by(f64::total_cmp);
            points.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
            let translating_only = rigid_motions[i] == 1;
            let enough = if translating_only {
                !points.is_empty()
            } else {
                points.len() >= rigid_motions[i]
            };
            if lined[i] || enough {
                held[i] = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    for (i, b) in spec.bodies.iter().enumerate() {
        if !held[i] {
            let what = match rigid_motions[i] {
                1 => "its translation",
                _ => "its translation and rotation",
            };
            problems.push(Problem {
                path: format!("bodies.{}", b.name),
                message: format!(
                    "nothing holds {what} (K0 would be singular): connect `{}` by a lining, or by springs at {} distinct point(s), to ground or to a held body",
                    b.name, rigid_motions[i]
                ),
            });
        }
    }
}
