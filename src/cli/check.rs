//! `squeal check`: reads, validates and assembles a brake, and lists every problem it has (the
//! other commands' errors show the first few lines only).

use super::brake::BrakeArgs;
use super::error::CliError;
use clap::Args;
use model_core::Model;

/// Options of `squeal check`.
#[derive(Args, Clone, Debug)]
pub struct CheckArgs {
    #[command(flatten)]
    /// Which brake, and overrides.
    pub brake: BrakeArgs,
}

/// Runs `squeal check`: one line when the brake is sound, else the whole error (exit code 2).
pub fn run(args: &CheckArgs) -> Result<String, CliError> {
    let loaded = args.brake.model()?;
    Ok(format!(
        "{}: no problems ({} dofs, {} runtime coefficients)\n",
        loaded.brake.title(),
        loaded.model.ndof(),
        loaded.model.coefficients().len()
    ))
}
