//! Did-you-mean for a name that is not known: the one policy of validation, coefficients, units
//! and variants (a leaf: it imports nothing of the crate, so every stage can use it).

/// ` (did you mean `x`?)` for the candidate closest to `name` within a third of its length in
/// edits (at least two), or nothing.
pub fn did_you_mean(name: &str, candidates: &[&str]) -> String {
    candidates
        .iter()
        .map(|c| (edit_distance(name, c), *c))
        .filter(|(d, c)| *d <= 2.max(name.len() / 3) && *d < c.len().max(1))
        .min()
        .map(|(_, c)| format!(" (did you mean `{c}`?)"))
        .unwrap_or_default()
}

/// Levenshtein distance in characters.
pub fn edit_distance(a: &str, b: &str) -> usize {
    strsim::levenshtein(a, b)
}
