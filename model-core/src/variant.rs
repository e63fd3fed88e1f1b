//! Variants as differences: a TOML spec may start from a base file and state only what differs.
//!
//! ```toml
//! base = "heavy_vehicle.toml"      # relative to this file
//! name = "ShortPads"
//!
//! [[bodies]]                       # matched by `name`: only the fields given change
//! name = "outer"
//! length = "200 mm"
//! ```
//!
//! Merging, by [`merge`]:
//! - Top-level `name` and `doc` replace the base's; `[damping]` (and a body's `[bodies.pitch]`)
//!   merge field by field.
//! - `[[params]]` and `[[bodies]]` entries are matched by `name`.
//! - `[[linings]]` are matched by the fields of `disc` and `pad` that the entry gives (usually
//!   just `pad = "outer"`), `[[springs]]` by `a` and `b`. When only one entry joins those items,
//!   it is the one meant and a `span` (`at`) given is a change (`at = [0.1]` moves the spring);
//!   when several do, `span` (`at`) chooses one of them by its current value (a number matches
//!   whether written bare or with a unit) and stays as it is.
//! - An entry with `remove = true` (and only its matching fields) removes the one it matches;
//!   an entry with `add = true` is appended as written (a complete entry). Without either, an
//!   entry must match exactly one base entry: a missing body, a misspelled field or an
//!   ambiguous match is an error with a did-you-mean. A body's `kind` cannot change (remove
//!   and add it). An optional field the base gives cannot be unset: remove and re-add the entry.
//! - A base may itself have a base, up to [`MAX_BASE_DEPTH`] files deep; a cycle is an error
//!   naming the files.
//!
//! Why TOML `base` rather than serde-level defaults: the spec types deny unknown fields and
//! stay a plain IR; resolving at the document level lets the loader and `brake_model!` (which
//! reads the base file at compile time) share this one merge. [`load_spec`] is the whole
//! loading road: resolve bases, convert units ([`crate::units::normalize_units`]), read a
//! [`Spec`].

use crate::brake::shown;
use crate::spec::Spec;
use crate::suggest::did_you_mean;
use crate::units::{self, fields, Section, UnitProblem};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Longest chain of `base` links followed (a file, its base, that base's base, ...).
pub const MAX_BASE_DEPTH: usize = 8;
/// Largest spec file read, in bytes (as the CLI's limit).
pub const MAX_FILE_BYTES: u64 = 10 * 1024 * 1024;

/// Why a variant could not be resolved.
#[derive(Debug, Error)]
pub enum VariantError {
    /// A file in the chain could not be read.
    #[error("cannot read {}: {source}", shown(path))]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A file in the chain is not TOML.
    #[error("{} is not valid TOML:\n{message}", shown(path))]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// `base` is not a string.
    #[error("{}: `base` must be the name of a TOML file (a string)", shown(path))]
    BadBase {
        /// The file.
        path: PathBuf,
    },
    /// More than [`MAX_BASE_DEPTH`] bases.
    #[error("more than {MAX_BASE_DEPTH} bases: {chain}")]
    TooDeep {
        /// The files, each followed by its base.
        chain: String,
    },
    /// A file is its own (indirect) base.
    #[error("the bases form a cycle: {chain}")]
    Cycle {
        /// The files of the cycle, first and last the same.
        chain: String,
    },
    /// Overrides that name missing entries or fields, or are malformed.
    #[error("{} does not apply to its base:\n  {}", shown(path), problems.join("\n  "))]
    Override {
        /// The variant file.
        path: PathBuf,
        /// Every problem, each starting with where it is.
        problems: Vec<String>,
    },
}

/// A resolved spec document and the files it was read from.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolved {
    /// The merged document, without `base`.
    pub value: toml::Value,
    /// The file itself, then its base, that base's base, ...: every file the result depends on.
    pub files: Vec<PathBuf>,
}

/// Reads a spec document and merges it onto its bases, if any.
pub fn resolve_base(path: &Path) -> Result<toml::Value, VariantError> {
    resolve(path).map(|r| r.value)
}

/// [`resolve_base`], also listing the files read (for rebuild tracking in `brake_model!`).
pub fn resolve(path: &Path) -> Result<Resolved, VariantError> {
    let mut chain: Vec<(PathBuf, PathBuf, toml::Table)> = Vec::new();
    let mut next = Some(path.to_path_buf());
    while let Some(p) = next.take() {
        let io = |source| VariantError::Io {
            path: p.clone(),
            source,
        };
        let canon = std::fs::canonicalize(&p).map_err(io)?;
        let names = |from: usize| {
            let mut names: Vec<String> = chain[from..].iter().map(|c| shown(&c.1)).collect();
            names.push(shown(&p));
            names.join(" -> ")
        };
        if let Some(i) = chain.iter().position(|c| c.0 == canon) {
            return Err(VariantError::Cycle { chain: names(i) });
        }
        if chain.len() > MAX_BASE_DEPTH {
            return Err(VariantError::TooDeep { chain: names(0) });
        }
        let text = read_limited(&p)?;
        let mut table: toml::Table = toml::from_str(&text).map_err(|e| VariantError::Parse {
            path: p.clone(),
            message: crate::brake::reader::toml_message(&text, &e),
        })?;
        match table.remove("base") {
            None => {}
            Some(toml::Value::String(b)) => {
                next = Some(p.parent().unwrap_or(Path::new("")).join(b));
            }
            Some(_) => return Err(VariantError::BadBase { path: p }),
        }
        chain.push((canon, p, table));
    }
    let files = chain.iter().map(|c| c.1.clone()).collect();
    let mut acc = match chain.pop() {
        Some((_, _, root)) => root,
        None => toml::Table::new(),
    };
    while let Some((_, p, over)) = chain.pop() {
        merge(&mut acc, over).map_err(|problems| VariantError::Override { path: p, problems })?;
    }
    Ok(Resolved {
        value: toml::Value::Table(acc),
        files,
    })
}

/// Reads a file of at most [`MAX_FILE_BYTES`] by the one reader (a FIFO, a device or a
/// directory is refused before it is opened; the file joins the input set).
fn read_limited(path: &Path) -> Result<String, VariantError> {
    use crate::brake::reader::{read_text, ReadError};
    read_text(path, MAX_FILE_BYTES).map_err(|e| VariantError::Io {
        path: path.to_path_buf(),
        source: match e {
            ReadError::Io(io) => io,
            other => std::io::Error::other(other.to_string()),
        },
    })
}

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
        return;
    }
    let matching = |keys: &[&str]| -> Vec<usize> {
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
    };
    // The only spring between `a` and `b` (lining on `disc ~ pad`) is the one meant, and its
    // `at` (`span`) may change; among several, `at` (`span`) chooses.
    let by_names = matching(list.naming());
    let unique = !add && !remove && by_names.len() == 1;
    let matches = if unique {
        by_names
    } else {
        matching(list.identity())
    };
    if add {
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
        return;
    }
    let j = match matches.as_slice() {
        [j] => *j,
        [] => {
            problems.push(no_match(list, &ident, target, &at));
            return;
        }
        many => {
            let missing: Vec<String> = list
                .identity()
                .iter()
                .filter(|k| !t.contains_key(**k))
                .map(|k| format!("`{k}`"))
                .collect();
            let described: Vec<String> = ident.iter().map(|(k, v)| format!("{k} = {v}")).collect();
            problems.push(format!(
                "{at}: {} {}s match {}; give {} to choose one",
                many.len(),
                list.noun(),
                described.join(", "),
                missing.join(" or ")
            ));
            return;
        }
    };
    if remove {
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
        return;
    }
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
    let fixed = if unique {
        list.naming()
    } else {
        list.identity()
    };
    set_fields(entry, t, section, &path, fixed, problems);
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

/// Why a spec file could not be loaded.
#[derive(Debug, Error)]
pub enum LoadError {
    /// Its bases could not be resolved.
    #[error(transparent)]
    Variant(#[from] VariantError),
    /// Quantities with wrong or unknown units.
    #[error("{} has unit errors:\n  {}", shown(path), problems.iter().map(ToString::to_string).collect::<Vec<_>>().join("\n  "))]
    Units {
        /// The file.
        path: PathBuf,
        /// Every problem with its field path.
        problems: Vec<UnitProblem>,
    },
    /// The merged, converted document is not a spec.
    #[error("{} is not a valid brake spec:\n{message}", shown(path))]
    Spec {
        /// The file.
        path: PathBuf,
        /// The reader's message.
        message: String,
    },
}

/// Loads a spec file: bases merged, units converted to SI, then read as a [`Spec`].
pub fn load_spec(path: &Path) -> Result<Spec, LoadError> {
    let invalid = |e: toml::de::Error| LoadError::Spec {
        path: path.to_path_buf(),
        message: e.to_string().trim_end().to_string(),
    };
    let resolved = resolve(path)?;
    let mut value = resolved.value;
    let plain = resolved.files.len() == 1;
    let before = plain.then(|| value.clone());
    units::normalize_units(&mut value).map_err(|problems| LoadError::Units {
        path: path.to_path_buf(),
        problems,
    })?;
    if before.as_ref() == Some(&value) {
        // Nothing merged or converted: read the text itself so errors keep line and column.
        return toml::from_str(&read_limited(path)?).map_err(invalid);
    }
    value.try_into().map_err(invalid)
}

/// The TOML text a spec reader should read for the file at `path` whose text is `text`: the
/// text itself when it has no `base` and no unit strings (so messages keep its lines), else the
/// merged document with every quantity in SI. Text that is not TOML comes back as it is, for
/// the reader to report.
pub fn prepare_text(path: &Path, text: &str) -> Result<String, LoadError> {
    let Ok(table) = toml::from_str::<toml::Table>(text) else {
        return Ok(text.to_string());
    };
    let mut value = if table.contains_key("base") {
        resolve(path)?.value
    } else {
        toml::Value::Table(table.clone())
    };
    units::normalize_units(&mut value).map_err(|problems| LoadError::Units {
        path: path.to_path_buf(),
        problems,
    })?;
    if value == toml::Value::Table(table) {
        return Ok(text.to_string());
    }
    toml::to_string(&value).map_err(|e| LoadError::Spec {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// A merged spec document with its units normalised to SI, read as a [`Spec`].
fn normalized_spec(mut value: toml::Value) -> Result<Spec, String> {
    units::normalize_units(&mut value).map_err(|p| {
        p.iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("\n")
    })?;
    value.try_into().map_err(|e: toml::de::Error| e.to_string())
}

/// Reads a spec from TOML text (no `base`: it has no file to be relative to), units converted.
pub fn spec_from_str(text: &str) -> Result<Spec, String> {
    let value: toml::Value = toml::Value::Table(toml::from_str(text).map_err(|e| e.to_string())?);
    if value.get("base").is_some() {
        return Err("`base` needs a file: load the spec from its path".into());
    }
    normalized_spec(value)
}

/// Reads a spec from in-memory TOML: `text`, whose `base` (if any) names one of `files`
/// (`(name, text)` pairs, the name as `base` writes it), which may name another, up to
/// [`MAX_BASE_DEPTH`] deep; merged as [`resolve`] does, units converted. For specs compiled into
/// a binary (`include_str!`), which have no directory to resolve a base in.
pub fn spec_from_texts(text: &str, files: &[(&str, &str)]) -> Result<Spec, String> {
    let mut chain: Vec<toml::Table> = Vec::new();
    let mut names: Vec<&str> = vec!["<text>"];
    let mut next = Some(text);
    while let Some(t) = next.take() {
        if chain.len() > MAX_BASE_DEPTH {
            return Err(format!(
                "more than {MAX_BASE_DEPTH} bases: {}",
                names.join(" -> ")
            ));
        }
        let mut table: toml::Table = toml::from_str(t).map_err(|e| {
            format!(
                "{} is not valid TOML: {e}",
                names.last().unwrap_or(&"<text>")
            )
        })?;
        match table.remove("base") {
            None => {}
            Some(toml::Value::String(b)) => {
                let Some((name, body)) = files.iter().find(|(n, _)| *n == b) else {
                    let known: Vec<&str> = files.iter().map(|(n, _)| *n).collect();
                    return Err(format!(
                        "base {b:?} is not one of the given texts{}",
                        did_you_mean(&b, &known)
                    ));
                };
                names.push(name);
                next = Some(body);
            }
            Some(_) => return Err("`base` must be the name of a TOML text (a string)".into()),
        }
        chain.push(table);
    }
    let mut acc = chain.pop().unwrap_or_default();
    while let Some(over) = chain.pop() {
        merge(&mut acc, over).map_err(|p| p.join("\n"))?;
    }
    normalized_spec(toml::Value::Table(acc))
}

#[cfg(test)]
mod tests;
