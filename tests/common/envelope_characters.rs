//! Characters made of many parts, built from the sample skeleton and skin for the tests:
//! (a) a robot of one box per bone, (b) the skin cut into 40 overlapping patches each
//! thickened into a closed shell, (c) the same with 20 shells left open at their rims,
//! (d) the robot posed with its left hand on its thigh.
//!
//! For tests and benchmarks only (not library API): the library's unit tests and the
//! envelope benchmark include this file as their own module, beside their `sample_data`.
#![allow(dead_code)] // each crate uses a part

use cagecast::io::normals::area_weighted_normals;
use cagecast::raycast::TriangleBvh;
use cagecast::skeleton::Skeleton;
use glam::{DQuat, DVec3};

/// Positions and triangles of a bundled sample skin.
struct TriangleMesh {
    positions: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
}

fn sample_skin(name: &str) -> TriangleMesh {
    let mesh = crate::sample_data::skin(name).expect("bundled sample skin");
    TriangleMesh {
        positions: mesh.positions().to_vec(),
        triangles: mesh.triangles().to_vec(),
    }
}

/// A triangle soup with the triangle range of each part it was built from.
#[derive(Debug, Clone)]
pub struct Soup {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    /// First triangle of each part, then the triangle count at the end.
    pub part_starts: Vec<usize>,
}

impl Soup {
    fn empty() -> Soup {
        Soup {
            positions: Vec::new(),
            triangles: Vec::new(),
            part_starts: vec![0],
        }
    }

    /// The triangle range of each part.
    pub fn part_ranges(&self) -> Vec<std::ops::Range<usize>> {
        self.part_starts.windows(2).map(|w| w[0]..w[1]).collect()
    }

    /// Appends a part given by its own positions and triangles.
    fn push_part(&mut self, positions: &[DVec3], triangles: &[[u32; 3]]) {
        let offset = self.positions.len() as u32;
        self.positions.extend_from_slice(positions);
        self.triangles
            .extend(triangles.iter().map(|t| t.map(|v| v + offset)));
        self.part_starts.push(self.triangles.len());
    }
}

/// A bundled sample rig.
pub fn sample_rig(name: &str) -> Skeleton {
    crate::sample_data::character(name)
        .expect("bundled character")
        .1
}

/// Bones shorter than this (fingers, in the rig's decimetres) get no box.
const SHORTEST_BOX_BONE: f64 = 0.5;

/// Half-width of the box of the bone ending at `joint`, by the rig's joint names.
fn box_half_width(joint: &str) -> f64 {
    match joint {
        "head_end" => 0.9,
        j if j.starts_with("spine") => 1.3,
        j if j.starts_with("clavicle") => 0.9,
        j if j.starts_with("thigh") || j.starts_with("calf") => 0.6,
        j if j.starts_with("upperarm") || j.starts_with("foot") => 0.45,
        j if j.starts_with("lowerarm") || j.starts_with("neck") || j.starts_with("head") => 0.4,
        j if j.ends_with("_01_l") || j.ends_with("_01_r") => 0.2,
        _ => 0.3,
    }
}

/// (a) One closed box per bone of `rig` (bones of at least [`SHORTEST_BOX_BONE`]), each
/// reaching half its width past both joints so neighbours overlap.
pub fn robot(rig: &Skeleton) -> Soup {
    let mut soup = Soup::empty();
    for joint in 0..rig.len() {
        let Some(parent) = rig.parent(joint) else {
            continue;
        };
        let (from, to) = (rig.position(parent), rig.position(joint));
        if from.distance(to) < SHORTEST_BOX_BONE {
            continue;
        }
        let (positions, triangles) = bone_box(from, to, box_half_width(rig.name(joint)));
        soup.push_part(&positions, &triangles);
    }
    soup
}

/// A closed box around the segment `from`-`to`, counter-clockwise from outside.
fn bone_box(from: DVec3, to: DVec3, half_width: f64) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let axis = (to - from).normalize();
    let side = if axis.z.abs() < 0.9 {
        DVec3::Z
    } else {
        DVec3::X
    };
    let u = side.cross(axis).normalize() * half_width;
    let v = axis.cross(u).normalize() * half_width;
    let (start, end) = (from - axis * 0.5 * half_width, to + axis * 0.5 * half_width);
    let positions: Vec<DVec3> = (0..8)
        .map(|i| {
            let along = if i & 4 == 0 { start } else { end };
            let su = if i & 1 == 0 { -1.0 } else { 1.0 };
            let sv = if i & 2 == 0 { -1.0 } else { 1.0 };
            along + u * su + v * sv
        })
        .collect();
    // Bits: 1 = +u, 2 = +v, 4 = +axis; (u, v, axis) is right-handed.
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let triangles = quads
        .iter()
        .flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]])
        .collect();
    (positions, triangles)
}

/// (d) `rig` with the left forearm turned about the elbow so the hand rests on the thigh.
pub fn hand_on_thigh(rig: &Skeleton) -> Skeleton {
    let joint = |name: &str| rig.find(name).expect("sample rig joint");
    let (elbow, wrist) = (joint("lowerarm_l"), joint("hand_l"));
    let target = rig.position(joint("thigh_l")) + DVec3::new(0.75, 0.4, 0.1);
    let pivot = rig.position(elbow);
    let turn = DQuat::from_rotation_arc(
        (rig.position(wrist) - pivot).normalize(),
        (target - pivot).normalize(),
    );
    let positions: Vec<DVec3> = (0..rig.len())
        .map(|j| {
            let moves = j != elbow && descends_from(rig, j, elbow);
            let p = rig.position(j);
            if moves {
                pivot + turn * (p - pivot)
            } else {
                p
            }
        })
        .collect();
    let parents: Vec<i64> = (0..rig.len())
        .map(|j| rig.parent(j).map_or(-1, |p| p as i64))
        .collect();
    let names = (0..rig.len()).map(|j| rig.name(j).to_string()).collect();
    Skeleton::new(&positions, &parents, names).expect("posed rig")
}

fn descends_from(rig: &Skeleton, mut joint: usize, ancestor: usize) -> bool {
    loop {
        if joint == ancestor {
            return true;
        }
        match rig.parent(joint) {
            Some(parent) => joint = parent,
            None => return false,
        }
    }
}

/// Patches the sample skin is cut into.
pub const PATCHES: usize = 40;
/// Shell thickness (decimetres), thinner where the body is thinner.
const SHELL_THICKNESS: f64 = 0.3;

/// (b) The template skin cut into [`PATCHES`] patches (faces nearest to farthest-point seeds,
/// each grown by one ring of faces so neighbours overlap), each thickened inwards into a
/// closed shell; with `open_shells`, that many shells keep their rims open (no side walls).
pub fn skin_shells(open_shells: usize) -> Soup {
    let skin = sample_skin("template");
    let patches = overlapping_patches(&skin, PATCHES);
    let inward = inward_offsets(&skin);
    let mut soup = Soup::empty();
    for (index, faces) in patches.iter().enumerate() {
        let open = index % 2 == 1 && index / 2 < open_shells;
        let (positions, triangles) = shell(&skin, faces, &inward, !open);
        soup.push_part(&positions, &triangles);
    }
    soup
}

/// Face sets: each face goes to its nearest seed (by centroid), then each set gains the
/// faces that share a vertex with it.
fn overlapping_patches(skin: &TriangleMesh, count: usize) -> Vec<Vec<usize>> {
    let centroids: Vec<DVec3> = skin
        .triangles
        .iter()
        .map(|t| t.iter().map(|&v| skin.positions[v as usize]).sum::<DVec3>() / 3.0)
        .collect();
    let mut seeds = vec![0usize];
    let mut nearest: Vec<f64> = centroids
        .iter()
        .map(|c| c.distance_squared(centroids[0]))
        .collect();
    while seeds.len() < count {
        let next = (0..centroids.len())
            .max_by(|&a, &b| nearest[a].total_cmp(&nearest[b]))
            .unwrap();
        seeds.push(next);
        for (d, c) in nearest.iter_mut().zip(&centroids) {
            *d = d.min(c.distance_squared(centroids[next]));
        }
    }
    let owner: Vec<usize> = centroids
        .iter()
        .map(|c| {
            (0..seeds.len())
                .min_by(|&a, &b| {
                    c.distance_squared(centroids[seeds[a]])
                        .total_cmp(&c.distance_squared(centroids[seeds[b]]))
                })
                .unwrap()
        })
        .collect();
    let mut vertex_patches: Vec<Vec<usize>> = vec![Vec::new(); skin.positions.len()];
    for (face, t) in skin.triangles.iter().enumerate() {
        for &v in t {
            if !vertex_patches[v as usize].contains(&owner[face]) {
                vertex_patches[v as usize].push(owner[face]);
            }
        }
    }
    let mut patches = vec![Vec::new(); count];
    for (face, t) in skin.triangles.iter().enumerate() {
        let mut touching: Vec<usize> = t
            .iter()
            .flat_map(|&v| vertex_patches[v as usize].iter().copied())
            .collect();
        touching.sort_unstable();
        touching.dedup();
        for patch in touching {
            patches[patch].push(face);
        }
    }
    patches
}

/// Per vertex, the inward offset: along minus the vertex normal by the shell thickness, but
/// at most 0.4 of the body's thickness there (so thin fingers do not turn inside out).
fn inward_offsets(skin: &TriangleMesh) -> Vec<DVec3> {
    let normals = area_weighted_normals(&skin.positions, &skin.triangles);
    let bvh = TriangleBvh::new(&skin.positions, &skin.triangles).expect("sample skin");
    normals
        .iter()
        .zip(&skin.positions)
        .map(|(n, &p)| {
            let inward = -n.normalize();
            let thickness = bvh
                .first_hit(p + inward * 1e-6, inward, f64::INFINITY)
                .map_or(SHELL_THICKNESS, |hit| hit.t);
            inward * SHELL_THICKNESS.min(0.4 * thickness)
        })
        .collect()
}

/// The shell of `faces`: the faces themselves, their copies moved inwards and turned, and
/// (when `closed`) side walls along the patch's rim.
fn shell(
    skin: &TriangleMesh,
    faces: &[usize],
    inward: &[DVec3],
    closed: bool,
) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut local = std::collections::HashMap::new();
    let mut positions = Vec::new();
    let mut outer = Vec::with_capacity(faces.len());
    for &face in faces {
        outer.push(skin.triangles[face].map(|v| {
            *local.entry(v).or_insert_with(|| {
                positions.push(v);
                positions.len() as u32 - 1
            })
        }));
    }
    let n = positions.len() as u32;
    let mut points: Vec<DVec3> = positions
        .iter()
        .map(|&v| skin.positions[v as usize])
        .collect();
    points.extend(
        positions
            .iter()
            .map(|&v| skin.positions[v as usize] + inward[v as usize]),
    );
    let mut triangles = outer.clone();
    triangles.extend(outer.iter().map(|&[a, b, c]| [a + n, c + n, b + n]));
    if closed {
        for (a, b) in rim_edges(&outer) {
            triangles.push([b, a, a + n]);
            triangles.push([b, a + n, b + n]);
        }
    }
    (points, triangles)
}

/// Directed edges of `triangles` whose reverse no triangle has.
fn rim_edges(triangles: &[[u32; 3]]) -> Vec<(u32, u32)> {
    let edges: std::collections::HashSet<(u32, u32)> = triangles
        .iter()
        .flat_map(|&[a, b, c]| [(a, b), (b, c), (c, a)])
        .collect();
    let mut rim: Vec<(u32, u32)> = edges
        .iter()
        .filter(|&&(a, b)| !edges.contains(&(b, a)))
        .copied()
        .collect();
    rim.sort_unstable();
    rim
}
