//! Where in a spec a problem lies, as a typed key: the macro maps each [`Site`] back to the
//! tokens it came from, and a [`super::Problem`]'s path is its text form.
//!
//! The text forms are the field paths of [`super`]: `params.<name>`, `params[<i>].name`,
//! `bodies`, `bodies[<i>]`, `bodies[<i>].name`, `bodies.<name>`, `bodies.<name>.<field>`,
//! `linings[<i>].<field>`, `springs[<i>].<field>[<j>]` and `damping.<field>`.
//! [`Site::render`] makes them and [`Site::parse`] reads them back.

use crate::coefficient::{CoefficientId, Field, Owner};
use crate::spec::Spec;

/// A place in a spec a problem can be about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Site {
    /// The bodies as a whole (`bodies`: their total size); also where a problem whose path
    /// names nothing narrower lies.
    Bodies,
    /// A runtime coefficient's value: `params.<name>` for a parameter, else its field path.
    Coefficient(CoefficientId),
    /// Parameter `i`'s name (`params[i].name`).
    ParamName(usize),
    /// Body statement `i` as a whole (`bodies[i]`).
    Body(usize),
    /// Body `i`'s name (`bodies[i].name`).
    BodyName(usize),
    /// Body `i` by its name (`bodies.<name>`).
    BodyNamed(usize),
    /// A fixed field of body `i` (`bodies.<name>.length`).
    BodyField(usize, BodyField),
    /// Lining statement `i` as a whole (`linings[i]`).
    Lining(usize),
    /// A fixed field of lining `i` (`linings[i].span`).
    LiningField(usize, LiningField),
    /// Spring statement `i` as a whole (`springs[i]`).
    Spring(usize),
    /// A field of spring statement `i` other than one coefficient (`springs[i].at[2]`).
    SpringField(usize, SpringField),
    /// The global damping statement (`damping`).
    Damping,
}

/// A body field fixed at build time (geometry or a count).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BodyField {
    /// `length`.
    Length,
    /// `centre`.
    Centre,
    /// `functions`.
    Functions,
    /// `pitch`: a rigid body's pitch table.
    Pitch,
    /// `pitch.length`.
    PitchLength,
}

/// A lining field that is not a coefficient.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum LiningField {
    /// `disc`.
    Disc,
    /// `pad`.
    Pad,
    /// `span`.
    Span,
    /// `span[k]`, one end of the span.
    SpanEnd(usize),
}

/// A spring field that is not one coefficient.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SpringField {
    /// `name`.
    Name,
    /// `a`.
    A,
    /// `b`.
    B,
    /// `at`: the positions (on `a`, and on `b` unless `at_b` is given).
    At,
    /// `at[j]`.
    AtIndex(usize),
    /// `at_b`: the positions on `b`.
    AtB,
    /// `at_b[j]`.
    AtBIndex(usize),
    /// `stiffness`: the whole list.
    Stiffness,
    /// `damping`: the whole list.
    Damping,
}

impl BodyField {
    const ALL: [BodyField; 5] = [
        BodyField::Length,
        BodyField::Centre,
        BodyField::Functions,
        BodyField::Pitch,
        BodyField::PitchLength,
    ];

    /// The field's name in a path.
    pub fn as_str(self) -> &'static str {
        match self {
            BodyField::Length => "length",
            BodyField::Centre => "centre",
            BodyField::Functions => "functions",
            BodyField::Pitch => "pitch",
            BodyField::PitchLength => "pitch.length",
        }
    }
}

impl SpringField {
    fn render(self) -> String {
        match self {
            SpringField::Name => "name".into(),
            SpringField::A => "a".into(),
            SpringField::B => "b".into(),
            SpringField::At => "at".into(),
            SpringField::AtIndex(j) => format!("at[{j}]"),
            SpringField::AtB => "at_b".into(),
            SpringField::AtBIndex(j) => format!("at_b[{j}]"),
            SpringField::Stiffness => "stiffness".into(),
            SpringField::Damping => "damping".into(),
        }
    }

    fn parse(s: &str) -> Option<SpringField> {
        let indexed = |prefix: &str| -> Option<usize> {
            s.strip_prefix(prefix)?.strip_suffix(']')?.parse().ok()
        };
        Some(match s {
            "name" => SpringField::Name,
            "a" => SpringField::A,
            "b" => SpringField::B,
            "at" => SpringField::At,
            "at_b" => SpringField::AtB,
            "stiffness" => SpringField::Stiffness,
            "damping" => SpringField::Damping,
            _ => {
                if let Some(j) = indexed("at[") {
                    SpringField::AtIndex(j)
                } else {
                    SpringField::AtBIndex(indexed("at_b[")?)
                }
            }
        })
    }
}

impl Site {
    /// The enclosing site (`bodies.pad.pitch.length` -> `bodies.pad.pitch` -> `bodies.pad` ->
    /// `bodies`), `None` at the top: where a diagnostic goes when a site has no tokens itself.
    pub fn parent(self) -> Option<Site> {
        Some(match self {
            Site::Bodies | Site::ParamName(_) | Site::Lining(_) | Site::Spring(_) => return None,
            Site::Damping => return None,
            Site::Body(_) | Site::BodyNamed(_) => Site::Bodies,
            Site::BodyName(i) => Site::Body(i),
            Site::BodyField(i, BodyField::PitchLength) => Site::BodyField(i, BodyField::Pitch),
            Site::BodyField(i, _) => Site::BodyNamed(i),
            Site::LiningField(i, LiningField::SpanEnd(_)) => {
                Site::LiningField(i, LiningField::Span)
            }
            Site::LiningField(i, _) => Site::Lining(i),
            Site::SpringField(i, SpringField::AtIndex(_)) => Site::SpringField(i, SpringField::At),
            Site::SpringField(i, SpringField::AtBIndex(_)) => {
                Site::SpringField(i, SpringField::AtB)
            }
            Site::SpringField(i, _) => Site::Spring(i),
            Site::Coefficient(CoefficientId::Param(_)) => return None,
            Site::Coefficient(CoefficientId::Field { owner, field }) => match owner {
                Owner::Global => Site::Damping,
                Owner::Body(i) if field == Field::PitchInertia => {
                    Site::BodyField(i, BodyField::Pitch)
                }
                Owner::Body(i) => Site::BodyNamed(i),
                Owner::Lining(i) => Site::Lining(i),
                Owner::Spring { spring, .. } => Site::SpringField(
                    spring,
                    match field {
                        Field::Damping => SpringField::Damping,
                        _ => SpringField::Stiffness,
                    },
                ),
            },
        })
    }

    /// The text form in `spec` (a body by its name where the path names it so).
    pub fn render(self, spec: &Spec) -> String {
        let body = |i: usize| match spec.bodies.get(i) {
            Some(b) => format!("bodies.{}", b.name),
            None => format!("bodies[{i}]"),
        };
        match self {
            Site::Bodies => "bodies".into(),
            Site::Coefficient(CoefficientId::Param(i)) => match spec.params.get(i) {
                Some(p) => format!("params.{}", p.name),
                None => format!("params[{i}]"),
            },
            Site::Coefficient(id) => id.render(spec),
            Site::ParamName(i) => format!("params[{i}].name"),
            Site::Body(i) => format!("bodies[{i}]"),
            Site::BodyName(i) => format!("bodies[{i}].name"),
            Site::BodyNamed(i) => body(i),
            Site::BodyField(i, f) => format!("{}.{}", body(i), f.as_str()),
            Site::Lining(i) => format!("linings[{i}]"),
            Site::LiningField(i, f) => format!(
                "linings[{i}].{}",
                match f {
                    LiningField::Disc => "disc".into(),
                    LiningField::Pad => "pad".into(),
                    LiningField::Span => "span".into(),
                    LiningField::SpanEnd(k) => format!("span[{k}]"),
                }
            ),
            Site::Spring(i) => format!("springs[{i}]"),
            Site::SpringField(i, f) => format!("springs[{i}].{}", f.render()),
            Site::Damping => "damping".into(),
        }
    }

    /// Reads a path back against `spec`: the site it names, else the closest ancestor path
    /// that names one (`bodies.pad.side` -> `bodies.pad`), else [`Site::Bodies`]. A body or
    /// parameter named twice is its first occurrence.
    pub fn parse(spec: &Spec, path: &str) -> Site {
        let mut p = path;
        loop {
            if let Some(site) = Site::exact(spec, p) {
                return site;
            }
            match p.rfind(['.', '[']) {
                Some(i) => p = &p[..i],
                None => return Site::Bodies,
            }
        }
    }

    /// The site `path` names exactly, if any.
    fn exact(spec: &Spec, path: &str) -> Option<Site> {
        let index = |s: &str| s.parse::<usize>().ok();
        if path == "bodies" {
            return Some(Site::Bodies);
        }
        if path == "damping" {
            return Some(Site::Damping);
        }
        if let Some(name) = path.strip_prefix("params.") {
            let i = spec.params.iter().position(|p| p.name == name)?;
            return Some(Site::Coefficient(CoefficientId::Param(i)));
        }
        if let Some(rest) = path.strip_prefix("params[") {
            return Some(Site::ParamName(index(rest.strip_suffix("].name")?)?));
        }
        if let Some(rest) = path.strip_prefix("bodies[") {
            return match rest.strip_suffix("].name") {
                Some(i) => Some(Site::BodyName(index(i)?)),
                None => Some(Site::Body(index(rest.strip_suffix(']')?)?)),
            };
        }
        if let Some(rest) = path.strip_prefix("bodies.") {
            return body_site(spec, rest);
        }
        if let Some(rest) = path.strip_prefix("linings[") {
            let Some((i, f)) = rest.split_once("].") else {
                return Some(Site::Lining(index(rest.strip_suffix(']')?)?));
            };
            let i = index(i)?;
            let field = match f {
                "disc" => LiningField::Disc,
                "pad" => LiningField::Pad,
                "span" => LiningField::Span,
                _ => match f.strip_prefix("span[").and_then(|k| k.strip_suffix(']')) {
                    Some(k) => LiningField::SpanEnd(index(k)?),
                    None => return coefficient(spec, path),
                },
            };
            return Some(Site::LiningField(i, field));
        }
        if let Some(rest) = path.strip_prefix("springs[") {
            let Some((i, f)) = rest.split_once("].") else {
                return Some(Site::Spring(index(rest.strip_suffix(']')?)?));
            };
            return match SpringField::parse(f) {
                Some(field) => Some(Site::SpringField(index(i)?, field)),
                None => coefficient(spec, path),
            };
        }
        coefficient(spec, path)
    }
}

/// `rest` of `bodies.<rest>`: the body by name, one of its fixed fields, or a coefficient.
fn body_site(spec: &Spec, rest: &str) -> Option<Site> {
    let (name, field) = match rest.split_once('.') {
        Some((n, f)) => (n, Some(f)),
        None => (rest, None),
    };
    let i = spec.bodies.iter().position(|b| b.name == name)?;
    let Some(field) = field else {
        return Some(Site::BodyNamed(i));
    };
    match BodyField::ALL.into_iter().find(|f| f.as_str() == field) {
        Some(f) => Some(Site::BodyField(i, f)),
        None => coefficient(spec, &format!("bodies.{rest}")),
    }
}

/// A literal coefficient field's path (one `spec` holds), read by the one coefficient-name
/// reader; a bare parameter name is not a path.
fn coefficient(spec: &Spec, path: &str) -> Option<Site> {
    match CoefficientId::parse(spec, path)? {
        id @ CoefficientId::Field { .. } => Some(Site::Coefficient(id)),
        CoefficientId::Param(_) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::check;
    use crate::spec::Spec;

    fn spec() -> Spec {
        crate::brakes::calibrated()
    }

    #[test]
    fn every_site_renders_and_parses_back() {
        let spec = spec();
        let mut sites = vec![Site::Bodies, Site::Damping, Site::ParamName(0)];
        for i in 0..spec.bodies.len() {
            sites.extend([Site::Body(i), Site::BodyName(i), Site::BodyNamed(i)]);
            sites.extend(BodyField::ALL.map(|f| Site::BodyField(i, f)));
        }
        for i in 0..spec.linings.len() {
            sites.push(Site::Lining(i));
            sites.extend(
                [
                    LiningField::Disc,
                    LiningField::Pad,
                    LiningField::Span,
                    LiningField::SpanEnd(1),
                ]
                .map(|f| Site::LiningField(i, f)),
            );
        }
        for i in 0..spec.springs.len() {
            sites.push(Site::Spring(i));
            sites.extend(
                [
                    SpringField::Name,
                    SpringField::A,
                    SpringField::B,
                    SpringField::At,
                    SpringField::AtIndex(3),
                    SpringField::AtB,
                    SpringField::AtBIndex(0),
                    SpringField::Stiffness,
                    SpringField::Damping,
                ]
                .map(|f| Site::SpringField(i, f)),
            );
        }
        for (owner, field, _) in crate::coefficient::value_fields(&spec) {
            sites.push(Site::Coefficient(CoefficientId::Field { owner, field }));
        }
        assert!(sites.len() > 40, "{} sites", sites.len());
        for site in sites {
            let text = site.render(&spec);
            assert_eq!(Site::parse(&spec, &text), site, "{text}");
        }
    }

    #[test]
    fn a_path_naming_nothing_falls_back_to_its_closest_ancestor() {
        let spec = spec();
        let name = &spec.bodies[1].name;
        let at = |p: &str| Site::parse(&spec, p);
        assert_eq!(at(&format!("bodies.{name}.side")), Site::BodyNamed(1));
        assert_eq!(at("linings[0].form"), Site::Lining(0));
        assert_eq!(
            at("springs[0].at[7].x"),
            Site::SpringField(0, SpringField::AtIndex(7))
        );
        assert_eq!(at("bodies.nobody.length"), Site::Bodies);
        assert_eq!(at("nothing"), Site::Bodies);
    }

    #[test]
    fn each_problem_of_a_bad_spec_carries_the_site_its_path_names() {
        let mut spec = spec();
        spec.bodies[0].name = "2disc".into();
        spec.linings[0].pad = "nowhere".into();
        spec.springs[0].at[0] = f64::NAN;
        spec.params.push(crate::spec::Param {
            name: "x".into(),
            value: f64::INFINITY,
        });
        let problems = check(&spec).expect_err("invalid").0;
        assert!(problems.len() >= 4, "{problems:?}");
        for p in &problems {
            assert_eq!(Site::parse(&spec, &p.path), p.site, "{p}");
            assert_eq!(p.site.render(&spec), p.path, "{p}");
        }
    }
}
