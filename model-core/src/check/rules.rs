//! The field-by-field rules of a valid spec.

use super::{resolve, Problem, MAX_DOFS, MAX_FUNCTIONS};
use crate::spec::{BodyKind, Spec, Value, GROUND};

/// Slack on span checks, so that a spring at a pad's end (`x = l/2`) is inside.
const SPAN_TOL: f64 = 1e-9;

struct Out<'a>(&'a mut Vec<Problem>);

impl Out<'_> {
    fn push(&mut self, path: impl Into<String>, message: impl Into<String>) {
        self.0.push(Problem {
            path: path.into(),
            message: message.into(),
        });
    }

    /// A geometric number: finite, and `> 0` when `positive`.
    fn number(&mut self, path: &str, x: f64, positive: bool) -> bool {
        if !x.is_finite() {
            self.push(path, format!("must be finite, got {x}"));
            false
        } else if positive && x <= 0.0 {
            self.push(path, format!("must be > 0, got {x}"));
            false
        } else {
            true
        }
    }

    /// A coefficient: a known parameter or a finite literal, `> 0` (or `>= 0` when `zero_ok`).
    fn value(&mut self, spec: &Spec, path: &str, v: &Value, zero_ok: bool) {
        let Some(x) = resolve(spec, v) else {
            let Value::Param(name) = v else {
                unreachable!()
            };
            let names: Vec<&str> = spec.params.iter().map(|p| p.name.as_str()).collect();
            self.push(
                path,
                format!("unknown parameter `{name}`{}", did_you_mean(name, &names)),
            );
            return;
        };
        let via = match v {
            Value::Param(n) => format!(" (parameter `{n}`)"),
            Value::Num(_) => String::new(),
        };
        if !x.is_finite() {
            self.push(path, format!("must be finite, got {x}{via}"));
        } else if zero_ok && x < 0.0 {
            self.push(path, format!("must be >= 0, got {x}{via}"));
        } else if !zero_ok && x <= 0.0 {
            self.push(path, format!("must be > 0, got {x}{via}"));
        }
    }
}

/// ` (did you mean `x`?)` for the closest candidate within two edits, or nothing.
pub fn did_you_mean(name: &str, candidates: &[&str]) -> String {
    candidates
        .iter()
        .map(|c| (edit_distance(name, c), *c))
        .filter(|(d, c)| *d <= 2.max(name.len() / 3) && *d < c.len().max(1))
        .min()
        .map(|(_, c)| format!(" (did you mean `{c}`?)"))
        .unwrap_or_default()
}

/// Levenshtein distance.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != *cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The span `[lo, hi]` a body's positions must lie in (`None`: any position, a translating
/// body; or a body whose own geometry is invalid, already reported, so that one bad length
/// does not bring a problem for every spring on the body).
fn span(kind: &BodyKind) -> Option<(f64, f64)> {
    let (lo, hi) = match kind {
        BodyKind::Disc(d) => (-d.length / 2.0, d.length / 2.0),
        BodyKind::Pad(p) => (p.centre - p.length / 2.0, p.centre + p.length / 2.0),
        BodyKind::Rigid(r) => {
            let p = r.pitch.as_ref()?;
            (r.centre - p.length / 2.0, r.centre + p.length / 2.0)
        }
    };
    (lo.is_finite() && hi.is_finite() && lo < hi).then_some((lo, hi))
}

fn inside(x: f64, (lo, hi): (f64, f64)) -> bool {
    x >= lo - SPAN_TOL && x <= hi + SPAN_TOL
}

pub(super) fn check_all(spec: &Spec, problems: &mut Vec<Problem>) {
    let mut out = Out(problems);
    check_params(spec, &mut out);
    check_bodies(spec, &mut out);
    check_linings(spec, &mut out);
    check_springs(spec, &mut out);
}

fn is_identifier(s: &str) -> bool {
    let mut c = s.chars();
    matches!(c.next(), Some(ch) if ch.is_ascii_alphabetic() || ch == '_')
        && c.all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
}

fn check_params(spec: &Spec, out: &mut Out) {
    for (i, p) in spec.params.iter().enumerate() {
        let path = format!("params.{}", p.name);
        if !is_identifier(&p.name) {
            out.push(
                format!("params[{i}].name"),
                format!("must be an identifier, got `{}`", p.name),
            );
        }
        if spec.params[..i].iter().any(|q| q.name == p.name) {
            out.push(
                format!("params[{i}].name"),
                format!("duplicate parameter `{}`", p.name),
            );
        }
        if !p.value.is_finite() {
            out.push(path, format!("must be finite, got {}", p.value));
        }
    }
}

fn check_bodies(spec: &Spec, out: &mut Out) {
    let mut discs = 0;
    let mut ndof = 0usize;
    for (i, b) in spec.bodies.iter().enumerate() {
        if !is_identifier(&b.name) {
            out.push(
                format!("bodies[{i}].name"),
                format!("must be an identifier, got `{}`", b.name),
            );
        } else if b.name == GROUND {
            out.push(
                format!("bodies[{i}].name"),
                "`ground` is reserved for the fixed frame",
            );
        }
        if spec.bodies[..i].iter().any(|c| c.name == b.name) {
            out.push(
                format!("bodies[{i}].name"),
                format!("duplicate body name `{}`", b.name),
            );
        }
        let p = |f: &str| format!("bodies.{}.{f}", b.name);
        match &b.kind {
            BodyKind::Disc(d) => {
                discs += 1;
                if discs == 2 {
                    out.push(
                        format!("bodies[{i}]"),
                        format!("a model has one disc; `{}` is a second", b.name),
                    );
                }
                out.number(&p("length"), d.length, true);
                out.value(spec, &p("ei"), &d.ei, false);
                out.value(spec, &p("mass"), &d.mass, false);
                out.value(spec, &p("thickness"), &d.thickness, false);
                out.value(spec, &p("foundation"), &d.foundation, true);
                if d.functions == 0 || d.functions % 2 == 1 {
                    out.push(
                        p("functions"),
                        format!("must be even and >= 2 (a sine and a cosine per nodal-diameter count), got {}", d.functions),
                    );
                }
                functions_limit(out, &p("functions"), d.functions);
                ndof = ndof.saturating_add(d.functions);
            }
            BodyKind::Pad(pad) => {
                out.number(&p("length"), pad.length, true);
                out.number(&p("centre"), pad.centre, false);
                out.value(spec, &p("ei"), &pad.ei, false);
                out.value(spec, &p("mass"), &pad.mass, false);
                out.value(spec, &p("offset"), &pad.offset, true);
                if pad.functions < 2 {
                    out.push(
                        p("functions"),
                        format!(
                            "must be >= 2 (translation and rotation come first), got {}",
                            pad.functions
                        ),
                    );
                }
                functions_limit(out, &p("functions"), pad.functions);
                ndof = ndof.saturating_add(pad.functions);
            }
            BodyKind::Rigid(r) => {
                out.value(spec, &p("mass"), &r.mass, false);
                out.number(&p("centre"), r.centre, false);
                ndof = ndof.saturating_add(1 + usize::from(r.pitch.is_some()));
                if let Some(pitch) = &r.pitch {
                    out.number(&p("pitch.length"), pitch.length, true);
                    if let Some(j) = &pitch.inertia {
                        out.value(spec, &p("pitch.inertia"), j, false);
                    }
                }
            }
        }
    }
    if ndof > MAX_DOFS {
        out.push(
            "bodies",
            format!("{ndof} degrees of freedom in all exceed the limit of {MAX_DOFS}"),
        );
    }
}

fn functions_limit(out: &mut Out, path: &str, n: usize) {
    if n > MAX_FUNCTIONS {
        out.push(path, format!("must be <= {MAX_FUNCTIONS}, got {n}"));
    }
}

/// The body a coupling names, or a problem naming the path and a close match.
fn lookup<'s>(spec: &'s Spec, out: &mut Out, path: &str, name: &str) -> Option<&'s BodyKind> {
    match spec.body(name) {
        Some(b) => Some(&b.kind),
        None => {
            let mut names: Vec<&str> = spec.bodies.iter().map(|b| b.name.as_str()).collect();
            names.push(GROUND);
            out.push(
                path,
                format!("unknown body `{name}`{}", did_you_mean(name, &names)),
            );
            None
        }
    }
}

fn check_linings(spec: &Spec, out: &mut Out) {
    for (i, l) in spec.linings.iter().enumerate() {
        let p = |f: &str| format!("linings[{i}].{f}");
        let disc = match lookup(spec, out, &p("disc"), &l.disc) {
            Some(BodyKind::Disc(d)) => Some(d),
            Some(_) => {
                out.push(p("disc"), format!("`{}` is not a disc", l.disc));
                None
            }
            None => None,
        };
        let extent = if l.pad == GROUND {
            match l.span {
                None => {
                    out.push(p("span"), "a lining to ground needs a span [x0, x1]");
                    None
                }
                Some([a, b]) => {
                    let ok = out.number(&format!("{}[0]", p("span")), a, false)
                        & out.number(&format!("{}[1]", p("span")), b, false);
                    if ok && a >= b {
                        out.push(p("span"), format!("must have x0 < x1, got [{a}, {b}]"));
                        None
                    } else if ok {
                        Some((a, b))
                    } else {
                        None
                    }
                }
            }
        } else {
            if l.span.is_some() {
                out.push(p("span"), format!("a lining to a pad covers the pad; drop the span or use `ground` instead of `{}`", l.pad));
            }
            match lookup(spec, out, &p("pad"), &l.pad) {
                Some(kind @ BodyKind::Pad(_)) => span(kind),
                Some(_) => {
                    out.push(p("pad"), format!("`{}` is not a pad", l.pad));
                    None
                }
                None => None,
            }
        };
        if let (Some(d), Some((a, b))) = (disc, extent) {
            if let Some(s) = span(&BodyKind::Disc(d.clone())) {
                if !inside(a, s) || !inside(b, s) {
                    out.push(
                        if l.pad == GROUND { p("span") } else { p("pad") },
                        format!(
                            "lining over [{a}, {b}] lies outside the disc [{}, {}]",
                            s.0, s.1
                        ),
                    );
                }
            }
        }
        out.value(spec, &p("stiffness"), &l.stiffness, false);
        if let Some(mu) = resolve(spec, &l.friction) {
            if mu.is_finite() && mu < 0.0 {
                out.push(
                    p("friction"),
                    format!("friction coefficient must be >= 0, got {mu}"),
                );
                continue;
            }
        }
        out.value(spec, &p("friction"), &l.friction, true);
        out.value(spec, &p("preload"), &l.preload, true);
    }
}

fn check_springs(spec: &Spec, out: &mut Out) {
    for (i, s) in spec.springs.iter().enumerate() {
        let p = |f: &str| format!("springs[{i}].{f}");
        if s.a == GROUND && s.b == GROUND {
            out.push(p("a"), "a spring from ground to ground does nothing");
        }
        if s.a == s.b && s.a != GROUND {
            out.push(
                p("b"),
                format!("a spring from `{}` to itself does nothing", s.a),
            );
        }
        let body = |out: &mut Out, f: &str, name: &str| {
            if name == GROUND {
                Some(None)
            } else {
                lookup(spec, out, &p(f), name).map(Some)
            }
        };
        let ka = body(out, "a", &s.a);
        let kb = body(out, "b", &s.b);
        if s.at.is_empty() {
            out.push(p("at"), "needs at least one position");
        }
        let n = s.at.len();
        if let Some(at_b) = &s.at_b {
            if at_b.len() != n {
                out.push(
                    p("at_b"),
                    format!("has {} positions but `at` has {n}", at_b.len()),
                );
            }
        }
        if s.stiffness.len() != n && s.stiffness.len() != 1 {
            out.push(
                p("stiffness"),
                format!(
                    "has {} values but `at` has {n} positions (give one value or one per position)",
                    s.stiffness.len()
                ),
            );
        }
        for (j, k) in s.stiffness.iter().enumerate() {
            out.value(spec, &format!("{}[{j}]", p("stiffness")), k, false);
        }
        let positions_b = s.at_b.as_ref().unwrap_or(&s.at);
        for (field, xs, kind, name) in [("at", &s.at, ka, &s.a), ("at_b", positions_b, kb, &s.b)] {
            let field = if s.at_b.is_none() { "at" } else { field };
            for (j, &x) in xs.iter().enumerate() {
                let path = format!("{}[{j}]", p(field));
                if !out.number(&path, x, false) {
                    continue;
                }
                if let Some(Some(kind)) = kind {
                    if let Some(sp) = span(kind) {
                        if !inside(x, sp) {
                            out.push(
                                path,
                                format!(
                                    "spring at x = {x} lies outside `{name}`, which spans [{}, {}]",
                                    sp.0, sp.1
                                ),
                            );
                        }
                    }
                }
            }
        }
    }
}
