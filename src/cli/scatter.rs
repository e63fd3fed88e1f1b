//! The scatter of the coefficients (`--scatter FILE`, `--vary`), shared by `squeal propensity`
//! and `squeal report`.

use super::error::CliError;
use model_core::__private::studies::propensity::{parse_vary, Scatter, ScatterFile};
use std::path::Path;

/// The scatter of `--scatter FILE` then `--vary`, each entry validated (exit 2 naming it).
pub fn read_scatter(vary: &[String], file: Option<&Path>) -> Result<Vec<Scatter>, CliError> {
    let mut out = Vec::new();
    if let Some(path) = file {
        let text = super::brake::read_limited(path, "scatter file", 10 << 20)?;
        let file: ScatterFile = toml::from_str(&text).map_err(|e| {
            CliError::usage(format!(
                "{} is not a valid scatter file:\n{}",
                model_core::__private::brake::shown(path),
                model_core::__private::brake::reader::toml_message(&text, &e)
            ))
        })?;
        if file.scatter.is_empty() {
            return Err(CliError::usage(format!(
                "{}: no [[scatter]] entries",
                path.display()
            )));
        }
        for (i, entry) in file.scatter.iter().enumerate() {
            out.push(
                entry
                    .to_scatter(i)
                    .map_err(|e| CliError::usage(format!("{}: {e}", path.display())))?,
            );
        }
    }
    for v in vary {
        out.push(parse_vary(v).map_err(|e| CliError::usage(e.to_string()))?);
    }
    if out.is_empty() {
        return Err(CliError::usage(
            "nothing varies: give --vary NAME=DIST(ARGS), e.g. --vary 'mu=uniform(0.1,0.5)', or --scatter FILE",
        ));
    }
    Ok(out)
}
