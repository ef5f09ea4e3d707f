//! How well a mapped template skin fits the target skin: the paper's Table 2 measure (Metro,
//! Cignoni et al. 1998) restricted to torso, arms and legs and the same over the whole skin,
//! plus the per-vertex ground truth when both skins share topology and the share of embedded
//! points inside the target skin.

use super::region::face_region;
use crate::mesh::Mesh;
use crate::metrics::{
    distances_to_surface, one_sided_distance, per_vertex_error, points_inside_skin, sample_points,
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
    /// Both directions of the Metro distance over the whole skins (head, hands and feet
    /// included), from the same samples as the region's figures.
    pub whole_skin: WholeSkinFit,
}

/// The Metro distances between the mapped template skin and the target skin over all of both.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WholeSkinFit {
    /// The whole mapped template skin to the target skin.
    pub mapped_to_target: DistanceStats,
    /// The whole target skin to the mapped template skin.
    pub target_to_mapped: DistanceStats,
}

/// One-sided Metro distances from a whole surface to another and from its region.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WholeAndRegion {
    pub whole: DistanceStats,
    pub region: DistanceStats,
}

impl FitReport {
    /// A figure in % of the target's diagonal.
    pub fn percent(&self, value: f64) -> f64 {
        100.0 * value / self.diagonal
    }
}

/// One-sided Metro distance from the region of a surface to `target` (only the region's
/// samples are measured).
pub fn region_distance(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    vertex_region: &[bool],
    target: &TriangleBvh,
    progress: &Progress,
) -> Result<DistanceStats, MetricsError> {
    let (points, filter) = fit_sample_points(positions, triangles, vertex_region)?;
    one_sided_distance(&points, target, Some(&filter), progress)
}

/// [`region_distance`] and the same over the whole surface, every sample measured once: the
/// region's figures are those of its samples among the whole surface's.
pub fn whole_and_region_distance(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    vertex_region: &[bool],
    target: &TriangleBvh,
    progress: &Progress,
) -> Result<WholeAndRegion, MetricsError> {
    let (points, filter) = fit_sample_points(positions, triangles, vertex_region)?;
    let distances = distances_to_surface(&points, target, progress)?;
    Ok(WholeAndRegion {
        whole: DistanceStats::from_distances(&distances, None)?,
        region: DistanceStats::from_distances(&distances, Some(&filter))?,
    })
}

/// The points of the Metro samples of a surface (every vertex and [`FIT_FACE_SAMPLES`] on the
/// faces) and which of them lie on faces of the region. The samples themselves are dropped
/// here, before the distances are measured, so the measure reuses their memory.
fn fit_sample_points(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    vertex_region: &[bool],
) -> Result<(Vec<DVec3>, Vec<bool>), MetricsError> {
    let samples = sample_surface(
        positions,
        triangles,
        SampleDensity::Total(FIT_FACE_SAMPLES),
        FIT_SEED,
    )?;
    let filter = samples_on_faces(&samples, &face_region(triangles, vertex_region))?;
    Ok((sample_points(&samples), filter))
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
    // The three measures are independent, so they run side by side (each is parallel too;
    // together they also fill the cores while one samples or builds a tree). The mapped skin
    // keeps the template's triangles; a mapping may fold it, so it is measured against as it
    // is, not validated as a skin.
    // The template's tree refit to the mapped positions is a fraction of a new build. The
    // tree is taken before the join, so no task builds it while another waits for it.
    let template_tree = template.bvh();
    let (target_to_mapped, (mapped_to_target, identity_to_target)) = rayon::join(
        || {
            let mapped_surface = template_tree.moved(mapped).map_err(MetricsError::Mesh)?;
            whole_and_region_distance(
                target.positions(),
                target.triangles(),
                target_region,
                &mapped_surface,
                progress,
            )
        },
        || {
            rayon::join(
                || {
                    whole_and_region_distance(
                        mapped,
                        triangles,
                        template_region,
                        target.bvh(),
                        progress,
                    )
                },
                || {
                    region_distance(
                        template.positions(),
                        triangles,
                        template_region,
                        target.bvh(),
                        progress,
                    )
                },
            )
        },
    );
    // A mapped skin that cannot be measured fails as its tree would, whichever ran first.
    let target_to_mapped = target_to_mapped?;
    let (mapped_to_target, identity_to_target) = (mapped_to_target?, identity_to_target?);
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
        mapped_to_target: mapped_to_target.region,
        target_to_mapped: target_to_mapped.region,
        identity_to_target,
        ground_truth,
        identity_ground_truth,
        whole_skin: WholeSkinFit {
            mapped_to_target: mapped_to_target.whole,
            target_to_mapped: target_to_mapped.whole,
        },
    })
}

/// Share of `points` inside the closed `surface`.
pub fn share_inside(points: &[DVec3], surface: &Mesh) -> f64 {
    share_of(&inside_flags(points, surface))
}

/// Which of `points` are inside the closed `surface` ([`points_inside_skin`]).
pub fn inside_flags(points: &[DVec3], surface: &Mesh) -> Vec<bool> {
    points_inside_skin(points, surface)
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
    for (&i, inside) in changed.iter().zip(inside_flags(&changed_points, surface)) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_meshes::icosphere;

    #[test]
    fn the_whole_skin_fit_measures_every_sample_and_the_region_its_share_of_them() {
        let sphere = icosphere(3);
        let template = Mesh::from_triangles(&sphere.positions, &sphere.triangles).unwrap();
        // The upper half is the region; the mapped skin misses the target by 1% below the
        // equator and 0.5% above it.
        let region: Vec<bool> = sphere.positions.iter().map(|p| p.y > 0.0).collect();
        let mapped: Vec<DVec3> = sphere
            .positions
            .iter()
            .map(|&p| p * if p.y > 0.0 { 1.005 } else { 1.01 })
            .collect();
        let fit = measure_fit(
            &template,
            &region,
            &mapped,
            &template,
            &region,
            &Progress::none(),
        )
        .unwrap();
        let whole = fit.whole_skin;
        let samples = sphere.positions.len() + FIT_FACE_SAMPLES;
        assert_eq!(whole.mapped_to_target.count, samples);
        assert_eq!(whole.target_to_mapped.count, samples);
        assert!(fit.mapped_to_target.count < samples / 2 + samples / 10);
        assert!(fit.mapped_to_target.max < 0.0051 && whole.mapped_to_target.max > 0.0095);
        assert!(whole.mapped_to_target.mean > fit.mapped_to_target.mean);
        let everywhere = vec![true; mapped.len()];
        let alone = region_distance(
            &mapped,
            template.triangles(),
            &everywhere,
            template.bvh(),
            &Progress::none(),
        )
        .unwrap();
        assert_eq!(whole.mapped_to_target, alone);
        let region_alone = region_distance(
            &mapped,
            template.triangles(),
            &region,
            template.bvh(),
            &Progress::none(),
        )
        .unwrap();
        assert_eq!(fit.mapped_to_target, region_alone);
    }
}
