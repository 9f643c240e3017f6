//! The command line's dispatch: parse, set the tables cache, run one command, and map its
//! error to an exit code (2 for bad input, 1 for a failed simulation or I/O).

use super::args::{self, Cli, Command};
use super::commands::*;
use super::words::message;
use super::{bench, bench_goals, bench_process, stability};
use boomerang::Error;
use clap::Parser;

pub fn run() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return code;
        }
    };
    boomerang::smoothed::cache::set_dir(
        boomerang::smoothed::cache::default_dir().filter(|_| !cli.no_cache),
    );
    let result = match cli.command {
        Command::Inspect { file, json } => inspect(&file, json),
        Command::Stability(args) => stability::run(&args),
        Command::Polar {
            file,
            profile,
            reynolds,
            out,
            plot,
        } => polar(
            &file,
            profile.as_deref(),
            reynolds,
            out.as_deref(),
            plot.as_deref(),
        ),
        Command::Tables {
            file,
            alpha_deg,
            reduced_spin,
            out,
            aero,
        } => tables(&file, alpha_deg, reduced_spin, out, &aero),
        Command::Fly(args) => fly(&args),
        Command::Compare(args) => compare(&args),
        Command::Sweep(args) => sweep(&args),
        Command::Return(args) => return_search(&args),
        Command::Bench(args) => bench_command(&args),
        Command::Validate {
            quick,
            only,
            bless,
            root,
            out_dir,
            no_progress,
            png,
        } => {
            let args = crate::validate::ValidateArgs {
                quick,
                only,
                bless,
                root,
                out_dir,
                progress: !no_progress,
                png,
            };
            return match crate::validate::run(&args) {
                Ok(true) => 0,
                Ok(false) => 1,
                Err(e) => {
                    eprintln!("error: {}", message(&e));
                    exit_code(&e)
                }
            };
        }
        Command::Trim {
            file,
            reduced_spin,
            theta_deg,
            psi_deg,
            speed_m_s,
            model,
            tables,
            aero,
        } => trim(
            &file,
            reduced_spin,
            theta_deg,
            psi_deg,
            speed_m_s,
            model,
            tables.as_deref(),
            &aero,
        ),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {}", message(&e));
            exit_code(&e)
        }
    }
}

/// `bench` in the mode its flags choose.
fn bench_command(a: &args::BenchArgs) -> Result<(), Error> {
    if a.whole_process {
        bench_process::whole_process(&a.file, &a.peer_python)
    } else if a.full_body_levers {
        bench::full_body_levers(&a.file, a.launch.as_deref())
    } else if a.scipy_peer {
        bench_process::scipy_peer(&a.file, &a.peer_python)
    } else if a.kernel_only {
        bench::kernel_only(&a.file)
    } else if a.speed_goals {
        // A launch that cannot be read stops the run before any timing.
        if let Some(l) = &a.launch {
            resolve_launch(Some(l), &args::LaunchFlags::default())?;
        }
        let figures = bench::bench(&a.file, a.repeats)?;
        bench_goals::print(&a.file, &figures, &a.peer_python)?;
        // What --speed-goals printed before issue 47: the full body's levers.
        bench::full_body_levers(&a.file, a.launch.as_deref())
    } else {
        bench::bench(&a.file, a.repeats).map(|_| ())
    }
}

/// 2 for bad input, 1 for a failed simulation or I/O (README).
fn exit_code(e: &Error) -> i32 {
    match e {
        Error::Input(_) => 2,
        _ => 1,
    }
}
