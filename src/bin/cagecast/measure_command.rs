//! `cagecast measure A.obj B.obj`: Metro-style surface distances between two meshes.

use cagecast::io::obj::read_obj;
use cagecast::metrics::{
    sample_points, sample_surface, two_sided_distance, DistanceStats, SampleDensity, SampledSurface,
};
use cagecast::progress::Progress;
use cagecast::raycast::TriangleBvh;
use cagecast::retarget::fit::FIT_FACE_SAMPLES;
use glam::DVec3;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct MeasureArgs {
    /// First mesh (OBJ).
    a: PathBuf,
    /// Second mesh (OBJ); percentages are of its bounding-box diagonal.
    b: PathBuf,
    /// Face samples per surface (vertices are sampled too).
    #[arg(long, default_value_t = FIT_FACE_SAMPLES)]
    samples: usize,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

struct Surface {
    positions: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    bvh: TriangleBvh,
}

fn load(path: &Path) -> Result<Surface, String> {
    let mesh = read_obj(path)?;
    let mut triangles = Vec::new();
    let mut start = 0usize;
    for &count in &mesh.face_counts {
        let corners = &mesh.face_indices[start..start + count as usize];
        triangles.extend((1..corners.len() - 1).map(|k| [corners[0], corners[k], corners[k + 1]]));
        start += count as usize;
    }
    let bvh = TriangleBvh::new(&mesh.positions, &triangles)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(Surface {
        positions: mesh.positions,
        triangles,
        bvh,
    })
}

pub fn run(args: &MeasureArgs) -> Result<(), String> {
    let (a, b) = (load(&args.a)?, load(&args.b)?);
    let sample = |s: &Surface| -> Result<Vec<DVec3>, String> {
        let samples = sample_surface(
            &s.positions,
            &s.triangles,
            SampleDensity::Total(args.samples),
            1,
        )
        .map_err(|e| e.to_string())?;
        Ok(sample_points(&samples))
    };
    let (samples_a, samples_b) = (sample(&a)?, sample(&b)?);
    let distance = two_sided_distance(
        SampledSurface {
            samples: &samples_a,
            surface: &a.bvh,
            filter: None,
        },
        SampledSurface {
            samples: &samples_b,
            surface: &b.bvh,
            filter: None,
        },
        &Progress::none(),
    )
    .map_err(|e| e.to_string())?;
    let diagonal = b.bvh.diagonal();
    let rows = [
        ("a_to_b", distance.a_to_b),
        ("b_to_a", distance.b_to_a),
        ("two_sided", distance.combined),
    ];
    if args.json {
        let value: serde_json::Map<String, serde_json::Value> = rows
            .iter()
            .map(|(k, s)| (k.to_string(), stats_json(s, diagonal)))
            .collect();
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::Value::Object(value))
                .map_err(|e| e.to_string())?
        );
        return Ok(());
    }
    println!("diagonal of B: {diagonal:.6}");
    println!(
        "{:<10} {:>9} {:>12} {:>12} {:>12} {:>9} {:>9}",
        "direction", "samples", "mean", "rms", "max", "mean %", "max %"
    );
    for (name, s) in rows {
        println!(
            "{name:<10} {:>9} {:>12.6} {:>12.6} {:>12.6} {:>9.4} {:>9.4}",
            s.count,
            s.mean,
            s.rms,
            s.max,
            100.0 * s.mean / diagonal,
            100.0 * s.max / diagonal
        );
    }
    Ok(())
}

fn stats_json(s: &DistanceStats, diagonal: f64) -> serde_json::Value {
    serde_json::json!({ "samples": s.count, "mean": s.mean, "rms": s.rms, "max": s.max,
        "mean_percent": 100.0 * s.mean / diagonal, "max_percent": 100.0 * s.max / diagonal })
}
