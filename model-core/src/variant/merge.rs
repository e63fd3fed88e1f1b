//! The merge of a variant document onto its base: top-level fields, `[damping]`, and the
//! arrays of tables matched entry by entry (the rules are in the docs of [`super`]).

use crate::suggest::did_you_mean;
use crate::units::{self, fields, Section};

/// The arrays of tables a variant merges entry by entry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum List {
    Params,
    Bodies,
    Linings,
    Springs,
}

impl List {
    fn of(key: &str) -> Option<List> {
        match key {
            "params" => Some(List::Params),
            "bodies" => Some(List::Bodies),
            "linings" => Some(List::Linings),
            "springs" => Some(List::Springs),
            _ => None,
        }
    }

    fn key(self) -> &'static str {
        match self {
            List::Params => "params",
            List::Bodies => "bodies",
            List::Linings => "linings",
            List::Springs => "springs",
        }
    }

    fn noun(self) -> &'static str {
        match self {
            List::Params => "parameter",
            List::Bodies => "body",
            List::Linings => "lining",
            List::Springs => "spring",
        }
    }

    /// The fields that say which entry an override means.
    fn identity(self) -> &'static [&'static str] {
        match self {
            List::Params | List::Bodies => &["name"],
            List::Linings => &["disc", "pad", "span"],
            List::Springs => &["a", "b", "at"],
        }
    }

    /// The matching fields that name items (`a`, `b`, `disc`, `pad`); the others (`at`, `span`)
    /// only choose among several entries that join the same items.
    fn naming(self) -> &'static [&'static str] {
        match self {
            List::Params | List::Bodies => &["name"],
            List::Linings => &["disc", "pad"],
            List::Springs => &["a", "b"],
        }
    }

    /// The section whose fields an entry may set.
    fn section(self, entry: &toml::Table) -> Option<Section> {
        match self {
            List::Params => Some(Section::Param),
            List::Bodies => Section::of_body(entry.get("kind")?.as_str()?),
            List::Linings => Some(Section::Lining),
            List::Springs => Some(Section::Spring),
        }
    }

    /// Where an entry of the merged list is, in the paths `check` uses.
    fn path(self, entry: &toml::Table, index: usize) -> String {
        match (self, entry.get("name").and_then(|n| n.as_str())) {
            (List::Params | List::Bodies, Some(n)) => format!("{}.{n}", self.key()),
            _ => format!("{}[{index}]", self.key()),
        }
    }
}

/// A number written bare or with a unit, in SI.
fn number(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(i) => Some(*i as f64),
        toml::Value::String(s) if units::is_quantity(s) => units::parse(s).ok().map(|q| q.value),
        _ => None,
    }
}

/// Whether two matching-field values mean the same (`0.0325` and `"32.5 mm"` do).
fn same(a: &toml::Value, b: &toml::Value) -> bool {
    match (a, b) {
        (toml::Value::Array(x), toml::Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(a, b)| same(a, b))
        }
        (toml::Value::String(x), toml::Value::String(y)) if x == y => true,
        _ => matches!((number(a), number(b)), (Some(x), Some(y)) if x == y),
    }
}

/// Takes a boolean marker (`add`, `remove`) out of an override entry.
fn take_flag(t: &mut toml::Table, flag: &str, at: &str, problems: &mut Vec<String>) -> bool {
    match t.remove(flag) {
        None => false,
        Some(toml::Value::Boolean(b)) => b,
        Some(v) => {
            problems.push(format!("{at}: `{flag}` must be true or false, got {v}"));
            false
        }
    }
}

/// Sets the fields of `over` on `target`, each checked against the fields of `section`.
fn set_fields(
    target: &mut toml::Table,
    over: toml::Table,
    section: Section,
    at: &str,
    skip: &[&str],
    problems: &mut Vec<String>,
) {
    let known: Vec<&str> = fields(section).iter().map(|(f, _)| *f).collect();
    for (field, v) in over {
        if skip.contains(&field.as_str()) {
            continue;
        }
        if !known.contains(&field.as_str()) {
            problems.push(format!(
                "{at}.{field}: unknown field{}",
                did_you_mean(&field, &known)
            ));
            continue;
        }
        if field == "kind" && target.get("kind") != Some(&v) {
            problems.push(format!(
                "{at}.kind: a body's kind cannot change in a variant; remove the body and add a new one"
            ));
            continue;
        }
        match (field.as_str(), target.get_mut(&field), v) {
            ("pitch", Some(toml::Value::Table(old)), toml::Value::Table(new)) => {
                set_fields(
                    old,
                    new,
                    Section::Pitch,
                    &format!("{at}.pitch"),
                    &[],
                    problems,
                );
            }
            ("pitch", _, toml::Value::Table(new)) => {
                let mut fresh = toml::Table::new();
                set_fields(
                    &mut fresh,
                    new,
                    Section::Pitch,
                    &format!("{at}.pitch"),
                    &[],
                    problems,
                );
                target.insert(field, toml::Value::Table(fresh));
            }
            (_, _, v) => {
                target.insert(field, v);
            }
        }
    }
}

/// Why no base entry matches, with a did-you-mean on the first matching field that fits none.
fn no_match(list: List, ident: &[(&str, toml::Value)], base: &[toml::Value], at: &str) -> String {
    let described: Vec<String> = ident.iter().map(|(k, v)| format!("{k} = {v}")).collect();
    let mut msg = match list {
        List::Params | List::Bodies => format!(
            "{at}: no {} named {} in the base",
            list.noun(),
            ident.first().map_or(String::new(), |(_, v)| v.to_string())
        ),
        _ => format!(
            "{at}: no {} with {} in the base",
            list.noun(),
            described.join(", ")
        ),
    };
    for (k, v) in ident {
        let values: Vec<&toml::Value> = base.iter().filter_map(|e| e.get(*k)).collect();
        if values.iter().any(|b| same(b, v)) {
            continue;
        }
        if let toml::Value::String(s) = v {
            let names: Vec<&str> = values.iter().filter_map(|b| b.as_str()).collect();
            msg.push_str(&did_you_mean(s, &names));
        } else {
            // A position list: say which ones the other matching fields allow.
            let others: Vec<String> = base
                .iter()
                .filter(|e| {
                    ident
                        .iter()
                        .filter(|(k2, _)| k2 != k)
                        .all(|(k2, v2)| e.get(*k2).is_some_and(|b| same(b, v2)))
                })
                .filter_map(|e| e.get(*k).map(|b| b.to_string()))
                .collect();
            if !others.is_empty() {
                msg.push_str(&format!(" (the {k} of those are {})", others.join(", ")));
            }
        }
        break;
    }
    msg
}

/// The matching fields an override entry gives, as (field, value); None (with the problem
/// pushed) when they cannot say which entry it means.
fn entry_ident(
    list: List,
    t: &toml::Table,
    at: &str,
    add: bool,
    problems: &mut Vec<String>,
) -> Option<Vec<(&'static str, toml::Value)>> {
    let ident: Vec<(&str, toml::Value)> = list
        .identity()
        .iter()
        .filter_map(|k| t.get(*k).map(|v| (*k, v.clone())))
        .collect();
    let needs_name = matches!(list, List::Params | List::Bodies);
    if ident.is_empty() || (needs_name && !t.contains_key("name")) {
        let keys: Vec<String> = list.identity().iter().map(|k| format!("`{k}`")).collect();
        problems.push(format!(
            "{at}: give {} to say which {} it {}",
            keys.join(" or "),
            list.noun(),
            if add { "adds" } else { "changes" }
        ));
        return None;
    }
    Some(ident)
}

/// The indices of the entries of `target` that agree with `ident` on the fields `keys`.
fn matching(target: &[toml::Value], ident: &[(&str, toml::Value)], keys: &[&str]) -> Vec<usize> {
    target
        .iter()
        .enumerate()
        .filter(|(_, e)| {
            ident
                .iter()
                .filter(|(k, _)| keys.contains(k))
                .all(|(k, v)| e.get(*k).is_some_and(|b| same(b, v)))
        })
        .map(|(j, _)| j)
        .collect()
}

/// Appends an `add = true` entry, unless the base already has one it matches.
fn add_entry(
    list: List,
    target: &mut Vec<toml::Value>,
    t: toml::Table,
    (ident, matches): (&[(&str, toml::Value)], &[usize]),
    at: &str,
    problems: &mut Vec<String>,
) {
    if matches.is_empty() {
        target.push(toml::Value::Table(t));
    } else {
        let described: Vec<String> = ident.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        problems.push(format!(
            "{at}: the base already has a {} with {}; change it without `add`",
            list.noun(),
            described.join(", ")
        ));
    }
}

/// The one base entry an override means, or the problem (none or several match).
fn the_match(
    list: List,
    target: &[toml::Value],
    t: &toml::Table,
    (ident, matches): (&[(&str, toml::Value)], &[usize]),
    at: &str,
) -> Result<usize, String> {
    match matches {
        [j] => Ok(*j),
        [] => Err(no_match(list, ident, target, at)),
        many => {
            let missing: Vec<String> = list
                .identity()
                .iter()
                .filter(|k| !t.contains_key(**k))
                .map(|k| format!("`{k}`"))
                .collect();
            let described: Vec<String> = ident.iter().map(|(k, v)| format!("{k} = {v}")).collect();
            Err(format!(
                "{at}: {} {}s match {}; give {} to choose one",
                many.len(),
                list.noun(),
                described.join(", "),
                missing.join(" or ")
            ))
        }
    }
}

/// Removes entry `j` for a `remove = true` entry that gives only matching fields.
fn remove_entry(
    list: List,
    target: &mut Vec<toml::Value>,
    t: &toml::Table,
    j: usize,
    at: &str,
    problems: &mut Vec<String>,
) {
    let extra: Vec<&str> = t
        .keys()
        .map(String::as_str)
        .filter(|k| !list.identity().contains(k))
        .collect();
    if extra.is_empty() {
        target.remove(j);
    } else {
        problems.push(format!(
            "{at}: a removal gives only the matching fields, not {}",
            extra.join(", ")
        ));
    }
}

/// Sets the override's fields on entry `j`, leaving its matching fields `fixed` as they are.
fn change_entry(
    list: List,
    target: &mut [toml::Value],
    t: toml::Table,
    j: usize,
    fixed: &[&str],
    problems: &mut Vec<String>,
) {
    let Some(entry) = target[j].as_table_mut() else {
        problems.push(format!("{}: not a table in the base", list.path(&t, j)));
        return;
    };
    let path = list.path(entry, j);
    let Some(section) = list.section(entry) else {
        problems.push(format!(
            "{path}: the base's entry has no known `kind` to check the overrides against"
        ));
        return;
    };
    set_fields(entry, t, section, &path, fixed, problems);
}

/// Applies one override entry of `list` to the merged list.
fn merge_entry(
    list: List,
    index: usize,
    target: &mut Vec<toml::Value>,
    item: toml::Value,
    problems: &mut Vec<String>,
) {
    let at = format!("{}[{index}] of the variant", list.key());
    let toml::Value::Table(mut t) = item else {
        problems.push(format!("{at}: must be a table ([[{}]])", list.key()));
        return;
    };
    let add = take_flag(&mut t, "add", &at, problems);
    let remove = take_flag(&mut t, "remove", &at, problems);
    if add && remove {
        problems.push(format!("{at}: `add` and `remove` together"));
        return;
    }
    let Some(ident) = entry_ident(list, &t, &at, add, problems) else {
        return;
    };
    // The only spring between `a` and `b` (lining on `disc ~ pad`) is the one meant, and its
    // `at` (`span`) may change; among several, `at` (`span`) chooses.
    let by_names = matching(target, &ident, list.naming());
    let unique = !add && !remove && by_names.len() == 1;
    let matches = if unique {
        by_names
    } else {
        matching(target, &ident, list.identity())
    };
    if add {
        add_entry(list, target, t, (&ident, &matches), &at, problems);
        return;
    }
    let j = match the_match(list, target, &t, (&ident, &matches), &at) {
        Ok(j) => j,
        Err(problem) => {
            problems.push(problem);
            return;
        }
    };
    if remove {
        remove_entry(list, target, &t, j, &at, problems);
        return;
    }
    let fixed = if unique {
        list.naming()
    } else {
        list.identity()
    };
    change_entry(list, target, t, j, fixed, problems);
}

/// Merges the variant document `over` onto `base` (both without `base`), as the module says.
pub fn merge(base: &mut toml::Table, over: toml::Table) -> Result<(), Vec<String>> {
    let mut problems = Vec::new();
    for (key, v) in over {
        if let Some(list) = List::of(&key) {
            let toml::Value::Array(items) = v else {
                problems.push(format!("{key}: must be an array of tables ([[{key}]])"));
                continue;
            };
            let slot = base
                .entry(key.clone())
                .or_insert_with(|| toml::Value::Array(Vec::new()));
            let Some(target) = slot.as_array_mut() else {
                problems.push(format!("{key}: not an array in the base"));
                continue;
            };
            for (i, item) in items.into_iter().enumerate() {
                merge_entry(list, i, target, item, &mut problems);
            }
            continue;
        }
        match (key.as_str(), v) {
            ("name" | "doc", v) => {
                base.insert(key, v);
            }
            ("damping", toml::Value::Table(t)) => {
                let slot = base
                    .entry(key.clone())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                match slot.as_table_mut() {
                    Some(old) => {
                        set_fields(old, t, Section::Damping, "damping", &[], &mut problems)
                    }
                    None => problems.push("damping: not a table in the base".into()),
                }
            }
            ("damping", _) => problems.push("damping: must be a table ([damping])".into()),
            (other, _) => {
                let mut known: Vec<&str> = fields(Section::Top).iter().map(|(f, _)| *f).collect();
                known.push("base");
                problems.push(format!(
                    "{other}: unknown top-level field{}",
                    did_you_mean(other, &known)
                ));
            }
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems)
    }
}
