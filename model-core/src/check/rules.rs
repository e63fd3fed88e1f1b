//! The field-by-field rules of a valid spec.

use super::{Problem, Site, MAX_DOFS, MAX_FUNCTIONS};
use crate::coefficient::{CoefficientId, Field, Owner};
use crate::spec::{BodyKind, Disc, Pad, Rigid, Spec, Spring, Value, GROUND};
use crate::suggest::did_you_mean;
use std::collections::HashMap;

/// Slack on span checks, so that a spring at a pad's end (`x = l/2`) is inside.
const SPAN_TOL: f64 = 1e-9;

/// Largest magnitude of a length or position, m, and smallest of a positive length. Shape
/// functions bring lengths in up to the fourth power (`EI / L^3`, a pitch inertia `m L^2`);
/// within `[1e-30, 1e30]` such a power stays within `[1e-120, 1e120]`, so that times a
/// coefficient (within [`crate::coefficient::MAGNITUDE_LIMIT`]) it is finite and normal.
const GEOMETRY_LIMIT: f64 = 1e30;
/// Smallest positive length, m (the inverse of [`GEOMETRY_LIMIT`], written out so that
/// messages print `1e-30`).
const GEOMETRY_MIN: f64 = 1e-30;

/// The problems found so far, and the spec their paths are read against.
struct Out<'a>(&'a mut Vec<Problem>, &'a Spec);

impl Out<'_> {
    fn push(&mut self, path: impl Into<String>, message: impl Into<String>) {
        self.0.push(Problem::new(self.1, path, message));
    }

    /// A geometric number: finite, and `> 0` when `positive`.
    fn number(&mut self, path: &str, x: f64, positive: bool) -> bool {
        if !x.is_finite() {
            self.push(path, format!("must be finite, got {x}"));
            false
        } else if positive && x <= 0.0 {
            self.push(path, format!("must be > 0, got {x}"));
            false
        } else if x.abs() > GEOMETRY_LIMIT {
            let why = format!("must be at most {GEOMETRY_LIMIT:e} m in magnitude, got {x:e}");
            self.push(path, why);
            false
        } else if positive && x < GEOMETRY_MIN {
            let why = format!("must be at least {GEOMETRY_MIN:e} m, got {x:e}");
            self.push(path, why);
            false
        } else {
            true
        }
    }

    /// A coefficient field: a known parameter or a literal, obeying the field's rule (the
    /// rule table `Model::set` applies too).
    fn value(&mut self, cx: &Cx, owner: Owner, field: Field, v: &Value) {
        let site = Site::Coefficient(CoefficientId::Field { owner, field });
        let (x, via) = match v {
            Value::Num(x) => (*x, String::new()),
            Value::Param(name) => match cx.params.get(name.as_str()) {
                Some(&i) => (cx.spec.params[i].value, format!(" (parameter `{name}`)")),
                None => {
                    let names: Vec<&str> = cx.spec.params.iter().map(|p| p.name.as_str()).collect();
                    let message =
                        format!("unknown parameter `{name}`{}", did_you_mean(name, &names));
                    self.0.push(Problem::at(cx.spec, site, message));
                    return;
                }
            },
        };
        if let Some(why) = field.rule().violation(x) {
            self.0
                .push(Problem::at(cx.spec, site, format!("{why}{via}")));
        }
    }
}

/// What the rules look things up in: the spec, and its parameters and bodies by name (so that
/// checks over long lists stay O(n log n)).
struct Cx<'s> {
    spec: &'s Spec,
    params: HashMap<&'s str, usize>,
    bodies: HashMap<&'s str, usize>,
}

impl<'s> Cx<'s> {
    fn new(spec: &'s Spec) -> Self {
        // First occurrence wins, as in `Spec::body`; duplicates are reported separately.
        let mut params = HashMap::new();
        for (i, p) in spec.params.iter().enumerate() {
            params.entry(p.name.as_str()).or_insert(i);
        }
        let mut bodies = HashMap::new();
        for (i, b) in spec.bodies.iter().enumerate() {
            bodies.entry(b.name.as_str()).or_insert(i);
        }
        Cx {
            spec,
            params,
            bodies,
        }
    }

    fn body(&self, name: &str) -> Option<&'s BodyKind> {
        self.bodies.get(name).map(|&i| &self.spec.bodies[i].kind)
    }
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
    let mut out = Out(problems, spec);
    let cx = Cx::new(spec);
    check_params(&cx, &mut out);
    check_bodies(&cx, &mut out);
    check_linings(&cx, &mut out);
    check_springs(&cx, &mut out);
    check_damping(&cx, &mut out);
}

fn is_identifier(s: &str) -> bool {
    let mut c = s.chars();
    matches!(c.next(), Some(ch) if ch.is_ascii_alphabetic() || ch == '_')
        && c.all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
}

fn check_params(cx: &Cx, out: &mut Out) {
    let spec = cx.spec;
    for (i, p) in spec.params.iter().enumerate() {
        let path = format!("params.{}", p.name);
        if !is_identifier(&p.name) {
            out.push(
                format!("params[{i}].name"),
                format!("must be an identifier, got `{}`", p.name),
            );
        }
        if cx.params.get(p.name.as_str()) != Some(&i) {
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

fn check_bodies(cx: &Cx, out: &mut Out) {
    let spec = cx.spec;
    let mut discs = 0;
    let mut ndof = 0usize;
    for (i, b) in spec.bodies.iter().enumerate() {
        check_body_name(cx, out, i, &b.name);
        let o = Owner::Body(i);
        match &b.kind {
            BodyKind::Disc(d) => {
                discs += 1;
                if discs == 2 {
                    out.push(
                        format!("bodies[{i}]"),
                        format!("a model has one disc; `{}` is a second", b.name),
                    );
                }
                ndof = ndof.saturating_add(check_disc(cx, out, &b.name, o, d));
            }
            BodyKind::Pad(pad) => {
                ndof = ndof.saturating_add(check_pad(cx, out, &b.name, o, pad));
            }
            BodyKind::Rigid(r) => {
                ndof = ndof.saturating_add(check_rigid(cx, out, &b.name, o, r));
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

/// Body `i`'s name: an identifier, not `ground`, not used by another body.
fn check_body_name(cx: &Cx, out: &mut Out, i: usize, name: &str) {
    if !is_identifier(name) {
        out.push(
            format!("bodies[{i}].name"),
            format!("must be an identifier, got `{name}`"),
        );
    } else if name == GROUND {
        out.push(
            format!("bodies[{i}].name"),
            "`ground` is reserved for the fixed frame",
        );
    }
    if cx.bodies.get(name) != Some(&i) {
        out.push(
            format!("bodies[{i}].name"),
            format!("duplicate body name `{name}`"),
        );
    }
}

/// A disc body's fields; returns its degrees of freedom.
fn check_disc(cx: &Cx, out: &mut Out, name: &str, o: Owner, d: &Disc) -> usize {
    let p = |f: &str| format!("bodies.{name}.{f}");
    out.number(&p("length"), d.length, true);
    out.value(cx, o, Field::Ei, &d.ei);
    out.value(cx, o, Field::Mass, &d.mass);
    out.value(cx, o, Field::Thickness, &d.thickness);
    out.value(cx, o, Field::Foundation, &d.foundation);
    body_damping(cx, out, o, &d.damping_ratio, &d.loss_factor);
    if d.functions == 0 || d.functions % 2 == 1 {
        out.push(
            p("functions"),
            format!(
                "must be even and >= 2 (a sine and a cosine per nodal-diameter count), got {}",
                d.functions
            ),
        );
    }
    functions_limit(out, &p("functions"), d.functions);
    d.functions
}

/// A pad body's fields; returns its degrees of freedom.
fn check_pad(cx: &Cx, out: &mut Out, name: &str, o: Owner, pad: &Pad) -> usize {
    let p = |f: &str| format!("bodies.{name}.{f}");
    out.number(&p("length"), pad.length, true);
    out.number(&p("centre"), pad.centre, false);
    out.value(cx, o, Field::Ei, &pad.ei);
    out.value(cx, o, Field::Mass, &pad.mass);
    out.value(cx, o, Field::Offset, &pad.offset);
    body_damping(cx, out, o, &pad.damping_ratio, &pad.loss_factor);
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
    pad.functions
}

/// A rigid body's fields; returns its degrees of freedom.
fn check_rigid(cx: &Cx, out: &mut Out, name: &str, o: Owner, r: &Rigid) -> usize {
    let p = |f: &str| format!("bodies.{name}.{f}");
    out.value(cx, o, Field::Mass, &r.mass);
    out.number(&p("centre"), r.centre, false);
    if let Some(pitch) = &r.pitch {
        out.number(&p("pitch.length"), pitch.length, true);
        if let Some(j) = &pitch.inertia {
            out.value(cx, o, Field::PitchInertia, j);
        }
    }
    1 + usize::from(r.pitch.is_some())
}

/// A body's optional modal damping ratio and loss factor.
fn body_damping(cx: &Cx, out: &mut Out, o: Owner, zeta: &Option<Value>, eta: &Option<Value>) {
    if let Some(z) = zeta {
        out.value(cx, o, Field::DampingRatio, z);
    }
    if let Some(e) = eta {
        out.value(cx, o, Field::LossFactor, e);
    }
}

fn functions_limit(out: &mut Out, path: &str, n: usize) {
    if n > MAX_FUNCTIONS {
        out.push(path, format!("must be <= {MAX_FUNCTIONS}, got {n}"));
    }
}

/// The body a coupling names, or a problem naming the path and a close match.
fn lookup<'s>(cx: &Cx<'s>, out: &mut Out, path: &str, name: &str) -> Option<&'s BodyKind> {
    let spec = cx.spec;
    match cx.body(name) {
        Some(kind) => Some(kind),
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

fn check_linings(cx: &Cx, out: &mut Out) {
    let spec = cx.spec;
    for (i, l) in spec.linings.iter().enumerate() {
        let p = |f: &str| format!("linings[{i}].{f}");
        let disc = match lookup(cx, out, &p("disc"), &l.disc) {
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
            match lookup(cx, out, &p("pad"), &l.pad) {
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
                            "lining over [{}, {}] lies outside the disc [{}, {}]",
                            plain(a),
                            plain(b),
                            plain(s.0),
                            plain(s.1)
                        ),
                    );
                }
            }
        }
        let o = Owner::Lining(i);
        out.value(cx, o, Field::Stiffness, &l.stiffness);
        out.value(cx, o, Field::Friction, &l.friction);
        out.value(cx, o, Field::Preload, &l.preload);
        if let Some(c) = &l.damping {
            out.value(cx, o, Field::Damping, c);
        }
    }
}

/// A spring name is a word (it goes into coefficient names as `springs.NAME.stiffness[0]`) and
/// names one spring.
fn check_spring_name(spec: &Spec, i: usize, name: &str, path: &str, out: &mut Out) {
    let word = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
    if name.is_empty() || !name.chars().all(word) {
        out.push(
            path.to_string(),
            format!(
                "`{}` is not a name: use letters, digits, `_` and `-`",
                name.escape_debug()
            ),
        );
    } else if let Some(j) = spec.springs[..i]
        .iter()
        .position(|s| s.name.as_deref() == Some(name))
    {
        out.push(
            path.to_string(),
            format!("`{name}` already names springs[{j}]"),
        );
    }
}

fn check_springs(cx: &Cx, out: &mut Out) {
    let spec = cx.spec;
    for (i, s) in spec.springs.iter().enumerate() {
        let p = |f: &str| format!("springs[{i}].{f}");
        if let Some(name) = &s.name {
            check_spring_name(spec, i, name, &p("name"), out);
        }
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
                lookup(cx, out, &p(f), name).map(Some)
            }
        };
        let ka = body(out, "a", &s.a);
        let kb = body(out, "b", &s.b);
        check_spring_values(cx, out, i, s);
        check_spring_positions(out, i, s, [ka, kb]);
    }
}

/// Spring `i`'s positions and coefficients: as many stiffnesses (and dampings) as positions,
/// or one.
fn check_spring_values(cx: &Cx, out: &mut Out, i: usize, s: &Spring) {
    let p = |f: &str| format!("springs[{i}].{f}");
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
        let o = Owner::Spring {
            spring: i,
            position: j,
        };
        out.value(cx, o, Field::Stiffness, k);
    }
    if let Some(c) = &s.damping {
        if c.len() != n && c.len() != 1 {
            out.push(
                p("damping"),
                format!(
                    "has {} values but `at` has {n} positions (give one value or one per position)",
                    c.len()
                ),
            );
        }
        for (j, v) in c.iter().enumerate() {
            let o = Owner::Spring {
                spring: i,
                position: j,
            };
            out.value(cx, o, Field::Damping, v);
        }
    }
}

/// Spring `i`'s ends: finite positions inside the bodies they join (`kinds`: the bodies of `a`
/// and `b`, `Some(None)` for ground, None when unknown).
fn check_spring_positions(
    out: &mut Out,
    i: usize,
    s: &Spring,
    kinds: [Option<Option<&BodyKind>>; 2],
) {
    let p = |f: &str| format!("springs[{i}].{f}");
    let [ka, kb] = kinds;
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

fn check_damping(cx: &Cx, out: &mut Out) {
    if let Some(d) = &cx.spec.damping {
        out.value(cx, Owner::Global, Field::Alpha, &d.alpha);
        out.value(cx, Owner::Global, Field::Beta, &d.beta);
    }
}

/// A position as a message prints it: as written for everyday magnitudes, in exponent form for
/// huge or tiny ones (never the 309 digits of `1.8e308` in plain notation).
fn plain(x: f64) -> String {
    if x == 0.0 || (1e-4..1e7).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}
