//! The `squeal` command-line tool: which modes of a disc brake squeal. See `squeal --help` and
//! the README; the library is the `model-core` crate.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
