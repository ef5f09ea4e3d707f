//! How well a mapped template skin fits the target skin: the paper's Table 2 measure (Metro,
//! Cignoni et al. 1998) restricted to torso, arms and legs, plus the per-vertex ground truth
//! when both skins share topology and the share of embedded points inside the target skin.

use super::region::face_region;
use crate::mesh::Mesh;
use crate::metrics::{
    inside_fraction, one_sided_distance, per_vertex_error, points_inside, sample_points,
    sample_surface, samples_on_faces, DistanceStats, MetricsError, SampleDensity,
};
use crate::progress::Progress;
use crate::raycast::TriangleBvh;
use glam::DVec3;

/// Face samples per Metro measure (vertices are sampled too), as in the independent checks.
pub const FIT_FACE_SAMPLES: usize = 200_000;
const FIT_SEED: u64 = 0x6361_6765;

/// Fit figures in absolute units; see [`FitReport::percent`] for % of the target's diagonal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitReport {
    /// Bounding-box diagonal of the target skin.
    pub diagonal: f64,
    /// Mapped template skin (region) to the target skin.
    pub mapped_to_target: DistanceStats,
    /// Target skin (its region) to the mapped template skin.
    pub target_to_mapped: DistanceStats,
    /// The unmapped template skin (region) to the target skin: the identity baseline.
    pub identity_to_target: DistanceStats,
    /// Per-vertex distance mapped -> target when the skins share topology (region vertices).
    pub ground_truth: Option<DistanceStats>,
    /// Per-vertex distance template -> target (the identity's ground truth).
    pub identity_ground_truth: Option<DistanceStats>,
}

impl FitReport {
    /// A figure in % of the target's diagonal.
    pub fn percent(&self, value: f64) -> f64 {
        100.0 * value / self.diagonal
    }
}

/// One-sided Metro distance from the region of a surface to `target`.
pub fn region_distance(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    vertex_region: &[bool],
    target: &TriangleBvh,
    progress: &Progress,
) -> Result<DistanceStats, MetricsError> {
    let samples = sample_surface(
        positions,
        triangles,
        SampleDensity::Total(FIT_FACE_SAMPLES),
        FIT_SEED,
    )?;
    let filter = samples_on_faces(&samples, &face_region(triangles, vertex_region))?;
    one_sided_distance(&sample_points(&samples), target, Some(&filter), progress)
}

/// Measures a mapped template skin (`mapped`, the template's topology) against `target`.
pub fn measure_fit(
    template: &Mesh,
    template_region: &[bool],
    mapped: &[DVec3],
    target: &Mesh,
    target_region: &[bool],
    progress: &Progress,
) -> Result<FitReport, MetricsError> {
    let triangles = template.triangles();
    // The mapped skin keeps the template's triangles; a mapping may fold it, so it is measured
    // against as it is, not validated as a skin.
    let mapped_surface = TriangleBvh::new(mapped, triangles).map_err(MetricsError::Mesh)?;
    let mapped_to_target =
        region_distance(mapped, triangles, template_region, target.bvh(), progress)?;
    let target_to_mapped = region_distance(
        target.positions(),
        target.triangles(),
        target_region,
        &mapped_surface,
        progress,
    )?;
    let identity_to_target = region_distance(
        template.positions(),
        triangles,
        template_region,
        target.bvh(),
        progress,
    )?;
    let same_topology = mapped.len() == target.positions().len();
    let ground_truth = same_topology
        .then(|| per_vertex_error(mapped, target.positions(), Some(template_region)))
        .transpose()?;
    let identity_ground_truth = same_topology
        .then(|| {
            per_vertex_error(
                template.positions(),
                target.positions(),
                Some(template_region),
            )
        })
        .transpose()?;
    Ok(FitReport {
        diagonal: target.diagonal(),
        mapped_to_target,
        target_to_mapped,
        identity_to_target,
        ground_truth,
        identity_ground_truth,
    })
}

/// Share of `points` inside the closed `surface`.
pub fn share_inside(points: &[DVec3], surface: &Mesh) -> f64 {
    inside_fraction(points, surface.bvh())
}

/// Which of `points` are inside the closed `surface`.
pub fn inside_flags(points: &[DVec3], surface: &Mesh) -> Vec<bool> {
    points_inside(points, surface.bvh())
}

/// [`inside_flags`] of `moved`, a copy of `points` (whose `flags` are known) in which some
/// points moved: only those are tested again.
pub fn inside_flags_after_moves(
    moved: &[DVec3],
    points: &[DVec3],
    flags: &[bool],
    surface: &Mesh,
) -> Vec<bool> {
    let changed: Vec<usize> = (0..moved.len())
        .filter(|&i| moved[i] != points[i])
        .collect();
    let changed_points: Vec<DVec3> = changed.iter().map(|&i| moved[i]).collect();
    let mut result = flags.to_vec();
    for (&i, inside) in changed
        .iter()
        .zip(points_inside(&changed_points, surface.bvh()))
    {
        result[i] = inside;
    }
    result
}

/// The share of true flags, in [0, 1]; 0 when there are none.
pub fn share_of(flags: &[bool]) -> f64 {
    if flags.is_empty() {
        return 0.0;
    }
    flags.iter().filter(|&&f| f).count() as f64 / flags.len() as f64
}
