//! A closed, manifold, genus-0 envelope around a character made of many parts (closed,
//! open, overlapping or inconsistently oriented), so that a cage and a sphere map can be
//! built for it (the paper's section 4.1 needs one genus-0 skin).
//!
//! 1. The inside/outside field is the generalized winding number of the parts
//!    ([`crate::raycast::Solid`]), sampled at voxel centres in a narrow band ([`field`]).
//!    The voxel size is tied to the skeleton: its height over
//!    [`EnvelopeOptions::voxels_per_height`]. A gap of two voxels or more between limbs
//!    holds a row of outside voxel centres, so the limbs stay apart.
//! 2. The largest 6-connected piece of inside voxels is kept, its cavities filled, and a
//!    digital ball grown inside it from the deepest voxel, deepest first, by simple points
//!    only ([`topology`]): the voxels that never become simple cut the handles the field
//!    makes (a hand on a hip), at their thinnest, reached last. [`EnvelopeReport::cuts`] says
//!    where.
//! 3. The ball's boundary becomes a manifold surface with surface-net vertex placement on
//!    the distance to the parts ([`surface`]); it is validated as a closed genus-0 skin.
//!
//! Known limits: parts thinner than about a voxel (sheets, thin shells) enclose nothing at
//! that resolution, so a hollow made of them is not filled unless their winding number says
//! so; cut handles leave a notch one or two voxels wide.

mod corners;
mod field;
mod grid;
mod simple_point;
mod surface;
#[cfg(test)]
#[path = "../../tests/common/envelope_characters.rs"]
pub(crate) mod test_characters;
#[cfg(test)]
mod tests;
mod topology;

use crate::mesh::{Mesh, MeshError};
use crate::metrics::DistanceStats;
use crate::raycast::{Solid, SolidError};
use glam::DVec3;
use grid::{neighbour_offsets, Grid};
use std::time::Instant;

/// How the envelope is built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvelopeOptions {
    /// Voxels along the skeleton's largest extent (its height for a standing character).
    pub voxels_per_height: f64,
}

impl Default for EnvelopeOptions {
    fn default() -> Self {
        EnvelopeOptions {
            voxels_per_height: 160.0,
        }
    }
}

/// Most voxels a grid may have (about 1 GB of working memory).
const MAX_VOXELS: usize = 1 << 26;

/// A group of voxels left out to cut a handle.
#[derive(Debug, Clone, PartialEq)]
pub struct CutRegion {
    pub voxels: usize,
    /// Mean of the voxel centres.
    pub centre: DVec3,
    /// The joint nearest to `centre`, when joints were given.
    pub nearest_joint: Option<usize>,
}

/// How the envelope was built.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopeReport {
    /// Side of a voxel, in the character's units.
    pub voxel_size: f64,
    pub grid: [usize; 3],
    /// Parts of the soup (triangles joined through shared edges after welding).
    pub parts: usize,
    /// Triangles turned so each part is oriented outwards.
    pub turned_triangles: usize,
    /// Inside voxels in pieces apart from the largest one, left out.
    pub dropped_voxels: usize,
    /// Enclosed outside voxels (hollows of shells), filled.
    pub filled_voxels: usize,
    /// Where handles were cut.
    pub cuts: Vec<CutRegion>,
    /// Envelope vertices moved out over the parts' sharp corners ([`corners`]).
    pub covering_vertices: usize,
    /// Distances from the envelope's vertices to the nearest triangle of the parts.
    pub distance_to_parts: DistanceStats,
    pub seconds: f64,
    /// Where the time went.
    pub stages: StageSeconds,
}

/// Seconds spent in each stage of [`build_envelope`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageSeconds {
    /// Orienting the parts and building their tree.
    pub solid: f64,
    /// Sampling the winding-number field and the distances.
    pub field: f64,
    /// Keeping the largest piece, filling hollows, growing the genus-0 ball.
    pub topology: f64,
    /// Extracting and validating the surface.
    pub surface: f64,
    /// Measuring the distance to the parts and grouping the cuts.
    pub report: f64,
}

/// The envelope surface and how it was built.
#[derive(Debug, Clone)]
pub struct Envelope {
    /// Closed, manifold, genus 0, outward oriented.
    pub mesh: Mesh,
    pub report: EnvelopeReport,
}

/// What stops an envelope.
#[derive(Debug, Clone, PartialEq)]
pub enum EnvelopeError {
    /// The triangles have no inside (see [`SolidError`]).
    Soup(SolidError),
    /// `voxels_per_height` must be finite and at least 8.
    InvalidResolution { voxels_per_height: f64 },
    /// The grid would need more voxels than [`MAX_VOXELS`].
    GridTooLarge { voxels: f64 },
    /// No voxel centre is inside the parts: they are thinner than a voxel everywhere.
    NothingInside { voxel_size: f64 },
    /// A joint has a NaN or infinite coordinate.
    NonFiniteJoint { joint: usize },
    /// The surface failed validation; a bug, please report it with the input.
    InvalidSurface(MeshError),
    /// The surface came out with handles; a bug, please report it with the input.
    NotGenusZero { genus: usize },
}

impl std::fmt::Display for EnvelopeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EnvelopeError::Soup(error) => write!(f, "{error}"),
            EnvelopeError::InvalidResolution { voxels_per_height } => write!(
                f,
                "envelope resolution {voxels_per_height} voxels per height is not a finite number of at least 8"
            ),
            EnvelopeError::GridTooLarge { voxels } => write!(
                f,
                "the envelope grid would have {voxels:.0} voxels, more than {MAX_VOXELS}; lower the resolution"
            ),
            EnvelopeError::NothingInside { voxel_size } => write!(
                f,
                "no voxel centre (voxel size {voxel_size}) is inside the parts: every part is thinner than a voxel"
            ),
            EnvelopeError::NonFiniteJoint { joint } => {
                write!(f, "joint {joint} (0-based) has a non-finite position")
            }
            EnvelopeError::NotGenusZero { genus } => {
                write!(f, "internal error: the envelope surface has genus {genus}, not 0")
            }
            EnvelopeError::InvalidSurface(error) => {
                write!(f, "internal error: the envelope surface is invalid: {error}")
            }
        }
    }
}

impl std::error::Error for EnvelopeError {}

impl From<SolidError> for EnvelopeError {
    fn from(error: SolidError) -> Self {
        EnvelopeError::Soup(error)
    }
}

/// Builds the envelope of the parts `triangles` (corner indices into `positions`), at a
/// resolution tied to `joints` (the rest skeleton's joint positions; empty: the parts' own
/// largest extent stands for the height).
pub fn build_envelope(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    joints: &[DVec3],
    options: &EnvelopeOptions,
) -> Result<Envelope, EnvelopeError> {
    let started = Instant::now();
    let resolution = options.voxels_per_height;
    if !resolution.is_finite() || resolution < 8.0 {
        return Err(EnvelopeError::InvalidResolution {
            voxels_per_height: resolution,
        });
    }
    if let Some(joint) = joints.iter().position(|j| !j.is_finite()) {
        return Err(EnvelopeError::NonFiniteJoint { joint });
    }
    let mut stages = StageSeconds::default();
    let mut lap = Instant::now();
    let mut stage_done = |stage: &mut f64| {
        *stage = lap.elapsed().as_secs_f64();
        lap = Instant::now();
    };
    let solid = Solid::new(positions, triangles)?;
    let grid = grid_for(&solid, joints, resolution)?;
    stage_done(&mut stages.solid);
    let field = field::sample_field(&solid, &grid);
    stage_done(&mut stages.field);
    let ball = topology::genus_zero_ball(&grid, &field.inside, &field.walls).ok_or(
        EnvelopeError::NothingInside {
            voxel_size: grid.voxel,
        },
    )?;
    stage_done(&mut stages.topology);
    let floor = 0.05 * grid.voxel;
    let distance = field::boundary_distances(&solid, &grid, &ball.voxels);
    let mut surface = surface::ball_surface(&grid, &ball.voxels, &distance, floor);
    let mut cut = vec![false; grid.len()];
    ball.cut_voxels.iter().for_each(|&v| cut[v] = true);
    let covering_vertices = corners::cover_corners(
        &mut surface,
        solid.bvh().positions(),
        solid.bvh().triangles(),
        &grid,
        &cut,
    );
    let mesh = Mesh::from_triangles(&surface.positions, &surface.triangles)
        .map_err(EnvelopeError::InvalidSurface)?;
    if mesh.genus() != 0 {
        return Err(EnvelopeError::NotGenusZero {
            genus: mesh.genus(),
        });
    }
    stage_done(&mut stages.surface);
    let cuts = cut_regions(&grid, &ball.cut_voxels, joints);
    let distance_to_parts = distance_to_parts(&mesh, &solid);
    stage_done(&mut stages.report);
    let report = EnvelopeReport {
        voxel_size: grid.voxel,
        grid: grid.dims,
        parts: solid.part_count(),
        turned_triangles: solid.turned_triangles(),
        dropped_voxels: ball.dropped_voxels,
        filled_voxels: ball.filled_voxels,
        cuts,
        covering_vertices,
        distance_to_parts,
        seconds: started.elapsed().as_secs_f64(),
        stages,
    };
    Ok(Envelope { mesh, report })
}

fn distance_to_parts(mesh: &Mesh, solid: &Solid) -> DistanceStats {
    let distances: Vec<f64> = solid
        .bvh()
        .closest_points(mesh.positions())
        .iter()
        .map(|c| c.map_or(0.0, |c| c.distance))
        .collect();
    DistanceStats::from_distances(&distances, None).unwrap_or(DistanceStats::EMPTY)
}

/// The grid around the parts with voxels of the skeleton's height over `resolution`.
fn grid_for(solid: &Solid, joints: &[DVec3], resolution: f64) -> Result<Grid, EnvelopeError> {
    let bvh = solid.bvh();
    let used = bvh
        .triangles()
        .iter()
        .flatten()
        .map(|&v| bvh.positions()[v as usize]);
    let (lower, upper) = crate::mesh::bounds(used);
    let (joint_lower, joint_upper) = crate::mesh::bounds(joints.iter().copied());
    let skeleton_height = (joint_upper - joint_lower).max_element();
    let height = if joints.is_empty() || skeleton_height <= 0.0 {
        (upper - lower).max_element()
    } else {
        skeleton_height
    };
    let voxel = height / resolution;
    let cells = ((upper - lower) / voxel + 6.0).to_array();
    let voxels = cells.iter().product::<f64>();
    if voxels.is_nan() || voxels > MAX_VOXELS as f64 {
        return Err(EnvelopeError::GridTooLarge { voxels });
    }
    Ok(Grid::around(lower, upper, voxel))
}

/// Groups of 26-connected cut voxels, largest first (then by first voxel).
fn cut_regions(grid: &Grid, cut: &[usize], joints: &[DVec3]) -> Vec<CutRegion> {
    let mut member = vec![false; grid.len()];
    cut.iter().for_each(|&v| member[v] = true);
    let mut seen = vec![false; grid.len()];
    let mut regions = Vec::new();
    for &start in cut {
        if seen[start] {
            continue;
        }
        seen[start] = true;
        let mut stack = vec![start];
        let (mut sum, mut count) = (DVec3::ZERO, 0usize);
        while let Some(v) = stack.pop() {
            sum += grid.centre(v);
            count += 1;
            let cell = grid.cell(v);
            for n in neighbour_offsets().filter_map(|o| grid.offset(cell, o)) {
                if member[n] && !seen[n] {
                    seen[n] = true;
                    stack.push(n);
                }
            }
        }
        let centre = sum / count as f64;
        let nearest_joint = (0..joints.len()).min_by(|&a, &b| {
            joints[a]
                .distance_squared(centre)
                .total_cmp(&joints[b].distance_squared(centre))
        });
        regions.push(CutRegion {
            voxels: count,
            centre,
            nearest_joint,
        });
    }
    regions.sort_by_key(|r| std::cmp::Reverse(r.voxels));
    regions
}
