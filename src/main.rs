//! The `boomerang` command: argument parsing and exit codes only; the work is in the library.

mod cli;

fn main() {
    std::process::exit(cli::run());
}
