//! `cagecast demo`: cages for every bundled character, written to a folder.

use crate::cage_command::{elapsed_ms, skin_to_cage};
use cagecast::cage::{build_cage_for_rig, CageOptions};
use cagecast::io::{obj, write_atomically};
use cagecast::progress::Progress;
use cagecast::sample_data::{character, CHARACTERS, END_JOINTS};
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct DemoArgs {
    /// Output folder.
    #[arg(short = 'o', long = "output", default_value = "out/demo")]
    output: PathBuf,
    /// Cage densities d_c,d_b,d_r.
    #[arg(long, default_value = "8,8,4")]
    density: String,
}

pub fn run(args: &DemoArgs) -> Result<(), String> {
    let options: CageOptions = crate::inputs::density(&args.density)?;
    std::fs::create_dir_all(&args.output).map_err(|e| format!("{}: {e}", args.output.display()))?;
    println!("{:<12} {:>8} {:>9} {:>9} {:>12} {:>11}", "character", "vertices", "triangles", "replaced", "skin->cage %", "build ms");
    for name in CHARACTERS {
        let (skin, rig) = character(name)?;
        let ends = rig.find_all(&END_JOINTS).map_err(|e| e.to_string())?;
        let started = Instant::now();
        let (_, cage) = build_cage_for_rig(&skin, &rig, &ends, &options, Progress::none()).map_err(|e| format!("{name}: {e}"))?;
        let build_ms = elapsed_ms(started);
        let distances = skin_to_cage(&skin, &cage)?;
        let path = args.output.join(format!("{name}_cage.obj"));
        let text = obj::format_obj(&obj::triangles_to_polygons(&cage.positions, &cage.triangles), &format!("cagecast cage of {name}"));
        write_atomically(&path, text.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
        println!(
            "{:<12} {:>8} {:>9} {:>9} {:>12.3} {:>11.1}",
            name,
            cage.positions.len(),
            cage.triangles.len(),
            cage.stats.rays_replaced,
            distances["mean_percent"].as_f64().unwrap_or(f64::NAN),
            build_ms
        );
    }
    println!("cages written to {}", args.output.display());
    Ok(())
}
