//! Command-line front end. Parses flags into the library's config types, runs, and maps
//! errors to exit codes: 2 for bad input, 1 for a failed simulation or I/O.

use boomerang::{Boomerang, Error};
use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(name = "boomerang", version, about = "Boomerang flight dynamics: Hess's smoothed theory beside a full rigid body")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Mass properties, radius, λ and blade elements of a boomerang file.
    Inspect {
        file: PathBuf,
        /// One JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
}

pub fn run() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return code;
        }
    };
    let result = match cli.command {
        Command::Inspect { file, json } => inspect(&file, json),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e}");
            match e {
                Error::Input(_) => 2,
                _ => 1,
            }
        }
    }
}

fn inspect(file: &PathBuf, json: bool) -> Result<(), Error> {
    let b = Boomerang::load(file)?;
    let i = b.inertia_principal_kg_m2;
    let ax = b.principal_axes_drawing;
    if json {
        let v = serde_json::json!({
            "name": b.name,
            "file": b.file.display().to_string(),
            "handedness": format!("{:?}", b.handedness).to_lowercase(),
            "arms": b.arm_count,
            "mass_kg": b.mass_kg,
            "density_kg_m3": b.density_kg_m3,
            "com_m": [b.com_drawing_m.x, b.com_drawing_m.y, b.com_drawing_m.z],
            "inertia_principal_kg_m2": [i.x, i.y, i.z],
            "principal_axes": [
                [ax[(0, 0)], ax[(1, 0)], ax[(2, 0)]],
                [ax[(0, 1)], ax[(1, 1)], ax[(2, 1)]],
                [ax[(0, 2)], ax[(1, 2)], ax[(2, 2)]],
            ],
            "radius_m": b.radius_m,
            "lambda": b.lambda(),
            "inertia_gap": b.inertia_gap(),
            "area_m2": b.area_m2,
            "elements": b.aero.elements.len(),
            "elements_per_arm": b.aero.elements.len() / b.arm_count,
            "mass_overridden": b.mass_overridden,
        });
        println!("{}", serde_json::to_string_pretty(&v).expect("json"));
        return Ok(());
    }
    println!("boomerang        {} ({})", b.name, b.file.display());
    if let Some(s) = &b.source {
        println!("source           {s}");
    }
    println!("handedness       {:?}, {} arms", b.handedness, b.arm_count);
    println!(
        "mass             {:.6} kg{}   (density {:.1} kg/m³)",
        b.mass_kg,
        if b.mass_overridden { " (override)" } else { "" },
        b.density_kg_m3
    );
    println!(
        "c.m. (drawing)   [{:.6}, {:.6}, {:.6}] m",
        b.com_drawing_m.x, b.com_drawing_m.y, b.com_drawing_m.z
    );
    println!("I1, I2, I3       {:.6e}, {:.6e}, {:.6e} kg m²", i.x, i.y, i.z);
    for k in 0..3 {
        println!(
            "axis {}           [{:+.6}, {:+.6}, {:+.6}]",
            k + 1,
            ax[(0, k)],
            ax[(1, k)],
            ax[(2, k)]
        );
    }
    println!("radius a         {:.6} m", b.radius_m);
    println!("λ = I3/(m a²)    {:.6}", b.lambda());
    println!("(I3 − I2)/I3     {:.6}", b.inertia_gap());
    println!("planform area    {:.6e} m²", b.area_m2);
    println!(
        "blade elements   {} ({} per arm)",
        b.aero.elements.len(),
        b.aero.elements.len() / b.arm_count
    );
    Ok(())
}
