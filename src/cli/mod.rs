//! Command-line front end. Parses flags into the library's config types, runs, and maps
//! errors to exit codes: 2 for bad input, 1 for a failed simulation or I/O.
//! `args`: the clap types and their checks; `commands`: one function a command; `bench`.

mod args;
mod bench;
mod bench_floor;
mod bench_goals;
mod bench_process;
mod commands;
mod ensembles;
mod run;
mod stability;
pub mod sweep_file;
mod words;

pub use run::run;
