//! The `squeal` command-line tool.
fn main() {}
