//! Cage construction from the skin and the rest skeleton (the paper's section 3, with the
//! over-shooting fix of section 4).
//!
//! Every cage vertex is where a ray cast from the skeleton leaves the skin:
//! - **tubes**: along each chain of linear joints, a cross-section polygon of `d_c` vertices
//!   at each section boundary, in the plane perpendicular to the bone (the bisector of the two
//!   bones at a joint), and `d_b - 1` more between consecutive boundaries, placed by arc
//!   length along the bones. With layout sections ([`layout::SectionScheme::Layout`], the
//!   default) the boundaries are the ends of the body's canonical segments ([`layout`]:
//!   upper arm, forearm, thigh, shin, spine, neck), so a twist bone or an extra spine joint
//!   changes nothing; with per-bone sections (the paper's scheme) every joint is one and each
//!   bone is cut into `d_b` intervals;
//! - **junctions** ([`hub`]): where `k >= 3` links meet, each link's first cross-section is
//!   split by the junction plane into a front half and a back half; between neighbouring links
//!   a half-angle vertex is cast in the plane, halfway between the two rings' neighbouring
//!   vertices; the front halves and half-angle vertices form one closed loop around the front
//!   centre point (cast towards the direction deepest inside the loop), filled with `d_r - 1`
//!   concentric rings of rays slerped from the loop directions towards the centre's and a fan
//!   to the front centre; the same at the back. Links that continue the junction (the spine)
//!   cast their part of the rings from their own sections. The first cross-section of a link
//!   that turns away from the junction slides along its bone (up to 45% of it) until all its
//!   rays land on the link's own limb, which puts the thigh's first section below the crotch
//!   and the arm's below the armpit;
//! - **palms** (a hand with its fingers, [`crate::skeleton::CageSkeleton`]'s palm nodes): the
//!   junction at the knuckles, of the wrist, the thumb and the fingers. Every finger's first
//!   section slides past the web (as a limb's does) until its rays land on the finger's wall,
//!   where the skin faces across the bone, not up the web's slope; each half-angle vertex
//!   turns from the plane onto the hand's silhouette seen along the junction normal, where the
//!   palm and back sides meet; and the rings of each side are cast along the junction normal
//!   from points of the junction plane (the loop placed in it, smoothed and shrunk towards the
//!   centre), not fanned from the centre: the fingers leave side by side, and fanned rings
//!   would cross between them. The forearm's frames turn along the arm so that its wrist ring
//!   splits at the palm's plane. Known limit: the palm side of a cupped hand is not a height
//!   field over that plane, and most of the whole-body cage's initial intersecting pairs are
//!   there (the repair removes them);
//! - **caps** at end joints: a ring of `d_c` rays tilted 45 degrees from the end cross-section
//!   towards the last bone's direction, and a tip ray along it.
//!
//! A section ray that leaves the skin into a cavity (the mouth behind the lips: an exit much
//! nearer than the section's other rays', with the skin behind it still on the same bones)
//! moves on to that skin ([`rays::RayCaster::skip_cavities`]).
//!
//! Connectivity depends only on the body layout (the parts, their canonical segments and the
//! number of links of each junction), the angular order of each junction's links and
//! `(d_c, d_b, d_r)`; hubs, links and chains are visited in layout order, never in joint
//! order. Frames come from the skeleton (junction planes, bones, and frames carried along
//! each chain), never from world axes. Quads are split along the diagonal from their first
//! corner everywhere except in the pelvis's and the chest's front and back disks, whose halves
//! are split as mirror images of each other about the body's midplane, so that a symmetric
//! body gets a symmetric pelvis and chest when `d_c` is a multiple of 4 (the split from the
//! first corner everywhere would mirror each side's diagonals the wrong way round on the other
//! side).
//!
//! Vertex count: with chains of `n` spans (a chain runs from a junction link or an end to the
//! next junction link or end; `n` is its number of canonical segments with layout sections,
//! spine 1, neck 1, arm 2, leg 2, extra limb 2, and its number of bones with per-bone
//! sections), `k_h` links at hub `h` and `E` end joints,
//! `V = d_c * sum_chains (n d_b + 1) + E (d_c + 1) + sum_hubs (k_h + 2 ((d_r - 1) L_h + 1))`,
//! where `L_h = k_h (d_c / 2 + 2)` is the length of a hub's front (and back) loop
//! ([`layout::BodyLayout::vertex_count`]). For the sample rig at (8, 4, 2), in either scheme:
//! 368 + 45 + 41 + 54 = 508 vertices, the paper's count. [`build_cage`] refuses cages above
//! [`MAX_VERTICES`] before casting a ray, and its cost is linear in the joints on the paths
//! (the nearest-bone tests of the over-shooting fix go through a bounding-box tree).

mod builder;
mod faces;
pub mod hub;
pub mod layout;
pub mod rays;

pub use rays::OvershootOptions;

use crate::mesh::Mesh;
use crate::progress::{Cancelled, Progress};
use crate::skeleton::CageSkeleton;
use glam::DVec3;

/// The largest cage [`build_cage`] builds (a mean value binding of a bigger cage would not be
/// usable anyway).
pub const MAX_VERTICES: usize = 1 << 20;

/// Cage densities and tuning. `Default` gives the paper's working densities (8, 8, 4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CageOptions {
    /// `d_c`: vertices of each cross-section polygon; even, 4 ..= 64.
    pub cross_section: u32,
    /// `d_b`: intervals each bone is cut into by cross-sections; 1 ..= 64.
    pub bone_sections: u32,
    /// `d_r`: rings around each junction's front and back centre, counting the outer loop; 1 ..= 32.
    pub rings: u32,
    /// How chains are cut into cross-sections: by the body layout (default) or per bone.
    pub sections: layout::SectionScheme,
    pub overshoot: OvershootOptions,
}

impl Default for CageOptions {
    fn default() -> Self {
        CageOptions {
            cross_section: 8,
            bone_sections: 8,
            rings: 4,
            sections: layout::SectionScheme::default(),
            overshoot: OvershootOptions::default(),
        }
    }
}

impl CageOptions {
    pub fn with_density(cross_section: u32, bone_sections: u32, rings: u32) -> Self {
        CageOptions {
            cross_section,
            bone_sections,
            rings,
            ..CageOptions::default()
        }
    }

    pub fn validate(&self) -> Result<(), CageError> {
        let d = (self.cross_section, self.bone_sections, self.rings);
        if !(4..=64).contains(&d.0) || d.0 % 2 != 0 {
            return Err(CageError::InvalidOptions(format!(
                "d_c = {} must be even and within 4..=64",
                d.0
            )));
        }
        if !(1..=64).contains(&d.1) {
            return Err(CageError::InvalidOptions(format!(
                "d_b = {} must be within 1..=64",
                d.1
            )));
        }
        if !(1..=32).contains(&d.2) {
            return Err(CageError::InvalidOptions(format!(
                "d_r = {} must be within 1..=32",
                d.2
            )));
        }
        let o = &self.overshoot;
        let tuning_ok = o.deflection_degrees.is_finite()
            && (0.0..=30.0).contains(&o.deflection_degrees)
            && (1..=64).contains(&o.rays_per_ring)
            && o.distance_tolerance.is_finite()
            && o.distance_tolerance > 0.0;
        if !tuning_ok {
            return Err(CageError::InvalidOptions(
                "over-shooting fix: deflection must be within 0..=30 degrees, 1..=64 rays per ring, a positive tolerance".into(),
            ));
        }
        Ok(())
    }
}

/// Which construction placed a vertex.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VertexPart {
    /// A cross-section of a tube (at a joint or inside a bone).
    Section,
    /// The ring of an end cap.
    CapRing,
    /// The tip of an end cap.
    CapTip,
    /// A half-angle vertex between two links of a junction.
    JunctionHalfAngle,
    /// A concentric ring around a junction's front or back centre.
    JunctionRing,
    /// A junction's front or back centre.
    JunctionCentre,
}

/// Where a cage vertex came from: the ray that placed it and the skin point it hit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VertexOrigin {
    /// Cage skeleton node whose joint the vertex belongs to.
    pub node: usize,
    /// Rig joint index of that node.
    pub joint: usize,
    pub part: VertexPart,
    pub ray_origin: DVec3,
    /// The nominal unit direction of the ray.
    pub ray_direction: DVec3,
    /// Skin triangle hit and the barycentric weights of its corners.
    pub face: u32,
    pub barycentric: [f64; 3],
}

/// Counts of the over-shooting fix.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CageStats {
    pub rays_cast: usize,
    /// Vertices whose nominal ray was replaced by a deflected one.
    pub rays_replaced: usize,
    /// Vertices for which no ray met the bone criterion.
    pub unresolved: usize,
    /// Section vertices moved on along their ray out of a cavity of the skin (a mouth).
    pub rays_through_cavities: usize,
}

/// A closed, outward-oriented genus-0 triangle cage whose vertices lie on the skin.
#[derive(Debug, Clone)]
pub struct Cage {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    pub origins: Vec<VertexOrigin>,
    pub stats: CageStats,
}

/// Why a cage could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum CageError {
    InvalidOptions(String),
    JointOutsideSkin {
        joint: String,
    },
    RayMissedSkin {
        joint: String,
        part: VertexPart,
    },
    TooManyVertices {
        vertices: usize,
        max: usize,
    },
    /// A retarget's template and target bodies have different parts.
    BodiesDiffer(layout::LayoutMismatch),
    Cancelled,
}

impl std::fmt::Display for CageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CageError::InvalidOptions(message) => write!(f, "invalid cage options: {message}"),
            CageError::JointOutsideSkin { joint } => write!(
                f,
                "joint {joint} of the cage skeleton lies outside the skin; every joint on the paths to the end joints must be inside the body"
            ),
            CageError::RayMissedSkin { joint, part } => write!(
                f,
                "a {part:?} ray from joint {joint} found no skin to land on; the skin does not enclose the skeleton there"
            ),
            CageError::TooManyVertices { vertices, max } => write!(
                f,
                "the cage would have {vertices} vertices, more than the {max} cagecast builds; use lower densities or layout sections (per-bone sections grow with every joint on the paths)"
            ),
            CageError::BodiesDiffer(mismatch) => mismatch.fmt(f),
            CageError::Cancelled => write!(f, "cage construction was cancelled"),
        }
    }
}

impl std::error::Error for CageError {}

impl From<Cancelled> for CageError {
    fn from(_: Cancelled) -> Self {
        CageError::Cancelled
    }
}

/// Builds the cage of `skin` around `skeleton`, with the skeleton's body layout.
pub fn build_cage(
    skin: &Mesh,
    skeleton: &CageSkeleton,
    options: &CageOptions,
    progress: Progress,
) -> Result<Cage, CageError> {
    let layout = layout::BodyLayout::new(skeleton, skin.positions(), options.sections);
    build_cage_with_layout(skin, skeleton, &layout, options, progress)
}

/// [`build_cage`] with a layout given (one whose parts were matched to another body's).
/// `layout` must be the layout of `skeleton` with `options.sections`.
pub fn build_cage_with_layout(
    skin: &Mesh,
    skeleton: &CageSkeleton,
    layout: &layout::BodyLayout,
    options: &CageOptions,
    progress: Progress,
) -> Result<Cage, CageError> {
    options.validate()?;
    progress.report("cage", 0.0)?;
    let vertices = layout.vertex_count(options);
    if vertices > MAX_VERTICES {
        return Err(CageError::TooManyVertices {
            vertices,
            max: MAX_VERTICES,
        });
    }
    let bvh = skin.bvh();
    if let Some(node) = first_joint_outside(bvh, skeleton) {
        return Err(CageError::JointOutsideSkin {
            joint: skeleton.name(node).to_string(),
        });
    }
    let cage = builder::Builder::new(bvh, skeleton, layout, options).build(&progress)?;
    progress.report("cage", 1.0)?;
    Ok(cage)
}

/// The first cage skeleton node (in node order) outside the skin, if any. A run of collinear
/// bones whose start is inside and that no skin crosses has every joint inside, so a long
/// straight chain costs one ray instead of a containment test per joint; a run the skin
/// crosses is tested joint by joint.
fn first_joint_outside(
    bvh: &crate::raycast::TriangleBvh,
    skeleton: &CageSkeleton,
) -> Option<usize> {
    let p = |n: usize| skeleton.position(n);
    if !bvh.contains(p(0)) {
        return Some(0);
    }
    // Nodes come parents first, so a node's run start is known before its children's.
    let mut run_start = vec![0usize; skeleton.len()];
    let continues = |n: usize, parent: usize| {
        skeleton.children(parent).len() == 1
            && skeleton.parent(parent).is_some_and(|g| {
                let (a, b) = (
                    (p(parent) - p(g)).normalize_or_zero(),
                    (p(n) - p(parent)).normalize_or_zero(),
                );
                a.dot(b) > 1.0 - 1e-12
            })
    };
    let mut outside: Option<usize> = None;
    for n in 1..skeleton.len() {
        let Some(parent) = skeleton.parent(n) else {
            continue;
        };
        run_start[n] = if continues(n, parent) {
            run_start[parent]
        } else {
            parent
        };
        let run_ends = skeleton.children(n).len() != 1 || !continues(skeleton.children(n)[0], n);
        if !run_ends {
            continue;
        }
        let (a, b) = (p(run_start[n]), p(n));
        let length = a.distance(b);
        let crosses = length > 0.0 && bvh.first_hit(a, (b - a) / length, length).is_some();
        if crosses || length == 0.0 {
            let mut node = n;
            while node != run_start[n] {
                if !bvh.contains(p(node)) {
                    outside = Some(outside.map_or(node, |o: usize| o.min(node)));
                }
                node = skeleton.parent(node).unwrap_or(run_start[n]);
            }
        }
    }
    outside
}

#[cfg(test)]
mod tests;

/// Extracts the cage skeleton for `end_joints` of `rig` and builds the cage of `skin`.
pub fn build_cage_for_rig(
    skin: &Mesh,
    rig: &crate::skeleton::Skeleton,
    end_joints: &[usize],
    options: &CageOptions,
    progress: Progress,
) -> Result<(CageSkeleton, Cage), crate::Error> {
    let cage_skeleton = CageSkeleton::new(rig, end_joints)?;
    let cage = build_cage(skin, &cage_skeleton, options, progress)?;
    Ok((cage_skeleton, cage))
}
