//! The every-problem TOML reader of brake specs: a file that does not describe a brake gets
//! every problem the reader can find, each with its field path
//! (`bodies.outer.functions: expected an integer, got 20.5`) and a did-you-mean for unknown keys.

use super::templates;
use crate::spec::Spec;
use crate::suggest::did_you_mean;
use crate::units::unsigned_zeros;
use serde::de::DeserializeOwned;
use serde::Serialize;

/// Most problems of a spec file listed in one message.
pub const MAX_PROBLEMS: usize = 100;

/// Parses a spec: the TOML syntax first, then each body, lining, spring and parameter on its
/// own, so that every one with a problem is reported, each under its path.
pub fn parse_spec(text: &str) -> Result<Spec, Vec<String>> {
    let mut table: toml::Table =
        toml::from_str(text).map_err(|e| vec![super::reader::toml_message(text, &e)])?;
    table.iter_mut().for_each(|(_, v)| unsigned_zeros(v));
    let mut problems = Vec::new();
    let mut top = table.clone();
    for key in ["bodies", "linings", "springs", "params"] {
        let Some(value) = top.get_mut(key) else {
            continue;
        };
        let toml::Value::Array(items) = value else {
            problems.push(format!(
                "{key}: expected an array of tables ([[{key}]]), got {}",
                got(value)
            ));
            *value = toml::Value::Array(vec![]);
            continue;
        };
        for (i, item) in items.iter().enumerate() {
            let name = item
                .get("name")
                .and_then(toml::Value::as_str)
                .map(str::to_string);
            let at = match (&name, key) {
                (Some(n), "bodies") => format!("bodies.{n}"),
                (Some(n), "params") => format!("params.{n}"),
                _ => format!("{key}[{i}]"),
            };
            let result = match key {
                "bodies" => check_body(item),
                "linings" => every_problem(item, &templates::lining()),
                "springs" => every_problem(item, &templates::spring()),
                _ => every_problem(item, &templates::param()),
            };
            problems.extend(result.iter().map(|p| join(&at, p)));
        }
        *value = toml::Value::Array(vec![]);
    }
    // The `[damping]` table field by field, then the top level without its lists and that
    // table: unknown keys, `name`, `doc`.
    if let Some(damping) = top.get_mut("damping") {
        let found = every_problem(damping, &templates::damping());
        problems.extend(found.iter().map(|p| join("damping", p)));
        *damping = toml::Value::try_from(templates::damping())
            .map_err(|e| vec![format!("damping: {e}")])?;
    }
    problems.extend(every_problem(&toml::Value::Table(top), &templates::spec()));
    if !problems.is_empty() {
        return Err(problems);
    }
    // Every part read on its own; the whole reads too (with a message if it somehow does not).
    typed::<Spec>(&toml::Value::Table(table))
}

/// `at.field` from a path prefix and a problem that may start with its own path.
fn join(at: &str, problem: &str) -> String {
    if problem.starts_with(": ") {
        format!("{at}{problem}")
    } else {
        format!("{at}.{problem}")
    }
}

/// A body: its `kind` chosen first, then the kind's fields read with their paths.
fn check_body(item: &toml::Value) -> Vec<String> {
    let Some(t) = item.as_table() else {
        return vec![format!(": expected a table, got {}", got(item))];
    };
    let mut problems = Vec::new();
    match t.get("name") {
        Some(toml::Value::String(_)) => {}
        Some(v) => problems.push(format!("name: expected a string, got {}", got(v))),
        None => problems.push(": missing field `name`".into()),
    }
    let kinds = ["disc", "pad", "rigid"];
    let mut rest = t.clone();
    rest.remove("name");
    let kind = rest.remove("kind");
    let rest = toml::Value::Table(rest);
    let found = match kind.as_ref().map(|k| (k, k.as_str())) {
        None => {
            problems.push(": missing field `kind` (disc, pad or rigid)".into());
            return problems;
        }
        Some((_, Some(k))) => k.to_string(),
        Some((v, None)) => {
            problems.push(format!("kind: expected a string, got {}", got(v)));
            return problems;
        }
    };
    let fields = match found.as_str() {
        "disc" => every_problem(&rest, &templates::disc()),
        "pad" => every_problem(&rest, &templates::pad()),
        "rigid" => every_problem(&rest, &templates::rigid()),
        other => vec![format!(
            "kind: unknown kind `{other}`{}; expected disc, pad or rigid",
            did_you_mean(other, &kinds)
        )],
    };
    problems.extend(fields);
    problems
}

/// The problems of a read, none when it succeeded.
fn problems_of<T>(r: Result<T, Vec<String>>) -> Vec<String> {
    r.err().unwrap_or_default()
}

/// Every problem of reading a `T` from `item`, each with its path inside it.
///
/// serde stops at a struct's first bad field, so when the whole does not read, each of the
/// user's fields is read again on its own: put into `template` (a valid `T` whose other fields
/// stand in for the user's), so that only that field can fail. A field the template has and the
/// user left out is missing when the template without it does not read. A valid item costs one
/// read; a bad one a read per field (a fixed, small number).
fn every_problem<T: Serialize + DeserializeOwned>(item: &toml::Value, template: &T) -> Vec<String> {
    let Err(first) = typed::<T>(item) else {
        return Vec::new();
    };
    let (Some(user), Ok(toml::Value::Table(base))) =
        (item.as_table(), toml::Value::try_from(template))
    else {
        return first;
    };
    let probe = |table: toml::Table| problems_of(typed::<T>(&toml::Value::Table(table)));
    let mut problems = Vec::new();
    for (key, value) in user {
        let mut one = base.clone();
        one.insert(key.clone(), value.clone());
        problems.extend(probe(one));
    }
    for key in base.keys().filter(|k| !user.contains_key(*k)) {
        let mut without = base.clone();
        without.remove(key);
        problems.extend(probe(without));
    }
    // A problem only the whole shows (none is known) is still reported.
    if problems.is_empty() {
        first
    } else {
        problems
    }
}

/// Valid parts of a spec, into which [`every_problem`] puts one field of the user's at a time.
/// Reads `T` from a TOML value; on failure the problem with its path inside the value.
fn typed<T: DeserializeOwned>(value: &toml::Value) -> Result<T, Vec<String>> {
    serde_path_to_error::deserialize::<_, T>(value.clone()).map_err(|e| {
        let path = e.path().to_string();
        let message = plain(&e.inner().to_string());
        if path == "." || path.is_empty() {
            vec![format!(": {message}")]
        } else {
            vec![format!("{path}: {message}")]
        }
    })
}

/// How a TOML value is named in a message: its text for scalars, its kind otherwise.
fn got(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => format!("the string {s:?}"),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => f.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::Datetime(d) => format!("the date {d}"),
        toml::Value::Array(_) => "an array".into(),
        toml::Value::Table(_) => "a table".into(),
    }
}

/// A serde type name (`usize`, `f64`, ...) in the words of a spec file.
fn expected_text(e: &str) -> String {
    match e.trim() {
        "usize" | "u32" | "u64" | "u8" | "u16" => "an integer >= 0".into(),
        "i64" | "i32" => "an integer".into(),
        "f64" | "f32" => "a number".into(),
        "a boolean" | "bool" => "true or false".into(),
        "a string" => "a string".into(),
        other => other.to_string(),
    }
}

/// A serde description of a value found (`floating point `20.5``, `sequence`) as a spec file
/// shows it.
fn got_text(g: &str) -> String {
    let g = g.trim();
    for (kind, shown) in [
        ("floating point ", ""),
        ("integer ", ""),
        ("boolean ", ""),
        ("string ", "the string "),
    ] {
        if let Some(v) = g.strip_prefix(kind) {
            return format!("{shown}{}", v.trim_matches('`'));
        }
    }
    match g {
        "sequence" => "an array".into(),
        "map" => "a table".into(),
        other => other.to_string(),
    }
}

/// serde's messages in the words of a spec file: `invalid type: floating point `20.5`, expected
/// usize` becomes `expected an integer, got 20.5`; unknown fields get a did-you-mean.
fn plain(message: &str) -> String {
    // toml appends `in `key`` lines; the path already says where.
    let first: Vec<&str> = message
        .lines()
        .filter(|l| !l.trim_start().starts_with("in `"))
        .collect();
    let message = first.join(" ");
    let message = message.trim().trim_end_matches('.');
    for prefix in ["invalid type: ", "invalid value: "] {
        if let Some(rest) = message.strip_prefix(prefix) {
            if let Some((g, e)) = rest.split_once(", expected ") {
                return format!("expected {}, got {}", expected_text(e), got_text(g));
            }
        }
    }
    if let Some(rest) = message.strip_prefix("unknown field `") {
        if let Some((name, tail)) = rest.split_once('`') {
            let known: Vec<&str> = tail
                .split('`')
                .skip(1)
                .step_by(2)
                .filter(|s| !s.is_empty())
                .collect();
            let hint = did_you_mean(name, &known);
            // With a did-you-mean the list adds nothing but length (the line must fit 160).
            if !hint.is_empty() {
                return format!("unknown field `{name}`{hint}");
            }
            return format!(
                "unknown field `{name}`; expected {}",
                if known.is_empty() {
                    "no fields".to_string()
                } else {
                    known.join(", ")
                }
            );
        }
    }
    if let Some(rest) = message.strip_prefix("unknown variant `") {
        if let Some((name, tail)) = rest.split_once('`') {
            let known: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
            return format!(
                "unknown value `{name}`{}; expected {}",
                did_you_mean(name, &known),
                known.join(" or ")
            );
        }
    }
    if message.starts_with("data did not match any variant of untagged enum Value") {
        return "expected a number or the name of a [[params]] entry".into();
    }
    message.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped example spec (the calibrated brake, no units or base).
    fn example() -> String {
        include_str!("../../../examples/heavy_vehicle.toml").to_string()
    }

    #[test]
    fn every_problem_is_named_by_its_path() {
        // The second `functions = 20` is the outer pad's; `thickness` is the disc's.
        let text = example();
        let at = text.match_indices("functions = 20").nth(1).unwrap().0;
        let text = format!("{}functions = 20.5{}", &text[..at], &text[at + 14..]).replacen(
            "thickness =",
            "thicknes =",
            1,
        );
        let problems = parse_spec(&text).unwrap_err();
        let all = problems.join("\n");
        assert!(
            all.contains("bodies.outer.functions: expected an integer >= 0, got 20.5"),
            "{all}"
        );
        assert!(
            all.contains(
                "bodies.disc.thicknes: unknown field `thicknes` (did you mean `thickness`?)"
            ),
            "{all}"
        );
        assert!(problems.len() >= 2, "{all}");
    }

    #[test]
    fn every_field_of_every_item_is_checked_in_one_read() {
        // Three type errors in two bodies, an unknown and a missing field in a lining, a bad
        // Rayleigh factor and a bad parameter: each one named, none hiding another.
        let text = example()
            .replacen("functions = 20", "functions = 20.5", 2)
            .replacen("length = 0.25", "length = \"abc\"", 1)
            .replacen("mass = 30.32", "mass = true", 1)
            .replacen("preload = \"n0\"", "preloda = \"n0\"", 1)
            .replacen("value = 1e5", "value = \"x\"", 1)
            .replacen(
                "[[params]]\nname = \"mu\"",
                "[damping]\nalpha = \"q\"\nbeta = [1]\n\n[[params]]\nname = \"mu\"",
                1,
            );
        let problems = parse_spec(&text).unwrap_err();
        let all = problems.join("\n");
        for expected in [
            "bodies.disc.functions: expected an integer >= 0, got 20.5",
            "bodies.disc.mass: expected a number or the name of a [[params]] entry",
            "bodies.outer.functions: expected an integer >= 0, got 20.5",
            "bodies.outer.length: expected a number, got the string \"abc\"",
            "linings[0].preloda: unknown field `preloda` (did you mean `preload`?)",
            "linings[0]: missing field `preload`",
            "params.n0.value: expected a number, got the string \"x\"",
            "damping.beta: expected a number or the name",
        ] {
            assert!(all.contains(expected), "`{expected}` not in\n{all}");
        }
        // `alpha = "q"` is a parameter name: valid TOML, left for the checking stage.
        assert_eq!(problems.len(), 8, "{all}");
    }

    #[test]
    fn bad_kinds_and_values_are_named() {
        let text = example().replacen("kind = \"pad\"", "kind = \"pda\"", 1);
        let all = parse_spec(&text).unwrap_err().join("\n");
        assert!(
            all.contains("unknown kind `pda` (did you mean `pad`?)"),
            "{all}"
        );
        let text = example().replacen("friction = \"mu\"", "friction = true", 1);
        let all = parse_spec(&text).unwrap_err().join("\n");
        assert!(
            all.contains("linings[0].friction: expected a number or the name"),
            "{all}"
        );
    }

    #[test]
    fn syntax_errors_keep_their_line() {
        let all = parse_spec("name = \n").unwrap_err().join("\n");
        assert!(all.contains("line 1"), "{all}");
    }
}
