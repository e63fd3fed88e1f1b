//! The `squeal` command-line tool: which modes of a disc brake squeal. See `squeal --help`.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
