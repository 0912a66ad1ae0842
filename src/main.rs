//! The `powerpack` command-line tool.

use clap::Parser;

/// Exact power diagrams and dense multi-sized particle packings.
#[derive(Parser)]
#[command(version, about)]
struct Cli {}

fn main() {
    let _ = Cli::parse();
}
