//! Test cages with known insides: a non-convex star-shaped blob (a subdivided icosahedron
//! with an angle-modulated radius) and a blocky humanoid made of unit voxels (many
//! coplanar faces and planes of faces that cut through the inside), plus a small
//! deterministic random generator.

use glam::DVec3;
use std::collections::{HashMap, HashSet};

/// `full` in optimised builds, a tenth of it (at least 1) in debug builds: the accuracy
/// tests evaluate tens of thousands of points, minutes of unoptimised code. Run
/// `cargo test --release mvc` for the full sizes.
pub fn test_size(full: usize) -> usize {
    if cfg!(debug_assertions) {
        (full / 10).max(1)
    } else {
        full
    }
}

/// SplitMix64: small, deterministic, good enough for test sampling.
pub struct TestRng(u64);

impl TestRng {
    pub fn new(seed: u64) -> Self {
        TestRng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn range(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.unit()
    }

    pub fn in_box(&mut self, low: DVec3, high: DVec3) -> DVec3 {
        DVec3::new(
            self.range(low.x, high.x),
            self.range(low.y, high.y),
            self.range(low.z, high.z),
        )
    }

    pub fn unit_vector(&mut self) -> DVec3 {
        loop {
            let v = self.in_box(DVec3::splat(-1.0), DVec3::ONE);
            let length = v.length();
            if length > 0.1 && length <= 1.0 {
                return v / length;
            }
        }
    }
}

/// A closed triangle cage with its triangles oriented outwards.
pub struct TestCage {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
}

impl TestCage {
    pub fn diagonal(&self) -> f64 {
        let low = self
            .positions
            .iter()
            .fold(DVec3::INFINITY, |a, p| a.min(*p));
        let high = self
            .positions
            .iter()
            .fold(DVec3::NEG_INFINITY, |a, p| a.max(*p));
        (high - low).length()
    }

    pub fn corners(&self, triangle: usize) -> [DVec3; 3] {
        self.triangles[triangle].map(|c| self.positions[c as usize])
    }

    pub fn mean_edge_length(&self) -> f64 {
        let total: f64 = (0..self.triangles.len())
            .map(|t| {
                let [a, b, c] = self.corners(t);
                (b - a).length() + (c - b).length() + (a - c).length()
            })
            .sum();
        total / (3 * self.triangles.len()) as f64
    }
}

/// Unit icosphere with `subdivisions` midpoint subdivisions (642 vertices for 3).
pub fn icosphere(subdivisions: usize) -> TestCage {
    let g = (1.0 + 5f64.sqrt()) / 2.0;
    let mut positions: Vec<DVec3> = [
        [-1.0, g, 0.0],
        [1.0, g, 0.0],
        [-1.0, -g, 0.0],
        [1.0, -g, 0.0],
        [0.0, -1.0, g],
        [0.0, 1.0, g],
        [0.0, -1.0, -g],
        [0.0, 1.0, -g],
        [g, 0.0, -1.0],
        [g, 0.0, 1.0],
        [-g, 0.0, -1.0],
        [-g, 0.0, 1.0],
    ]
    .iter()
    .map(|p| DVec3::from_array(*p).normalize())
    .collect();
    let mut triangles: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut midpoints: HashMap<[u32; 2], u32> = HashMap::new();
        let mut midpoint = |a: u32, b: u32, positions: &mut Vec<DVec3>| -> u32 {
            *midpoints.entry([a.min(b), a.max(b)]).or_insert_with(|| {
                let m = (positions[a as usize] + positions[b as usize]).normalize();
                positions.push(m);
                positions.len() as u32 - 1
            })
        };
        let mut finer = Vec::with_capacity(triangles.len() * 4);
        for [a, b, c] in triangles {
            let ab = midpoint(a, b, &mut positions);
            let bc = midpoint(b, c, &mut positions);
            let ca = midpoint(c, a, &mut positions);
            finer.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        triangles = finer;
    }
    TestCage {
        positions,
        triangles,
    }
}

/// Radius of the star cage in direction `u` (unit): strongly non-convex, always >= 0.45.
fn star_radius(u: DVec3) -> f64 {
    let longitude = u.y.atan2(u.x);
    let latitude = u.z.asin();
    1.0 + 0.4 * latitude.cos().powi(2) * (3.0 * longitude).sin() + 0.15 * (4.0 * latitude).cos()
}

/// A non-convex, star-shaped (about the origin) closed cage: 642 vertices, 1280 triangles.
pub fn star_cage() -> TestCage {
    let mut cage = icosphere(3);
    for p in &mut cage.positions {
        *p *= star_radius(*p);
    }
    cage
}

/// A random point strictly inside the star cage: a random point of its surface scaled
/// towards the origin (every segment from the origin to the surface is inside).
pub fn point_inside_star(cage: &TestCage, rng: &mut TestRng) -> DVec3 {
    let triangle = (rng.next_u64() % cage.triangles.len() as u64) as usize;
    let [a, b, c] = cage.corners(triangle);
    let (mut s, mut t) = (rng.unit(), rng.unit());
    if s + t > 1.0 {
        (s, t) = (1.0 - s, 1.0 - t);
    }
    let surface = a + (b - a) * s + (c - a) * t;
    surface * rng.range(0.01, 0.999)
}

/// A humanoid made of unit voxels: legs, torso, arms hanging away from the torso, neck,
/// head. The planes of the arms' shoulder bars and of the crotch cut through the inside.
pub struct VoxelHuman {
    pub cage: TestCage,
    voxels: HashSet<[i32; 3]>,
    pub low: DVec3,
    pub high: DVec3,
}

impl VoxelHuman {
    /// Whether `p` lies inside a filled voxel (points on voxel boundaries are ambiguous).
    pub fn contains(&self, p: DVec3) -> bool {
        self.voxels
            .contains(&[p.x.floor() as i32, p.y.floor() as i32, p.z.floor() as i32])
    }

    pub fn random_inside(&self, rng: &mut TestRng) -> DVec3 {
        loop {
            let p = rng.in_box(self.low, self.high);
            if self.contains(p) {
                return p;
            }
        }
    }
}

pub fn voxel_human() -> VoxelHuman {
    let boxes: [([i32; 3], [i32; 3]); 9] = [
        ([1, 0, 0], [3, 6, 2]),    // left leg
        ([4, 0, 0], [6, 6, 2]),    // right leg
        ([1, 6, 0], [6, 12, 2]),   // torso
        ([-2, 11, 0], [1, 12, 2]), // left shoulder bar
        ([-2, 5, 0], [-1, 11, 2]), // left arm
        ([6, 11, 0], [9, 12, 2]),  // right shoulder bar
        ([8, 5, 0], [9, 11, 2]),   // right arm
        ([3, 12, 0], [4, 13, 2]),  // neck
        ([2, 13, 0], [5, 16, 2]),  // head
    ];
    let mut voxels = HashSet::new();
    for (low, high) in boxes {
        for x in low[0]..high[0] {
            for y in low[1]..high[1] {
                for z in low[2]..high[2] {
                    voxels.insert([x, y, z]);
                }
            }
        }
    }
    let cage = voxel_boundary(&voxels);
    VoxelHuman {
        cage,
        voxels,
        low: DVec3::new(-2.0, 0.0, 0.0),
        high: DVec3::new(9.0, 16.0, 2.0),
    }
}

/// The outward-oriented boundary of a voxel set, two triangles per exposed voxel face.
fn voxel_boundary(voxels: &HashSet<[i32; 3]>) -> TestCage {
    let mut sorted: Vec<[i32; 3]> = voxels.iter().copied().collect();
    sorted.sort();
    let mut index_of: HashMap<[i32; 3], u32> = HashMap::new();
    let mut positions = Vec::new();
    let mut vertex = |p: [i32; 3], positions: &mut Vec<DVec3>| -> u32 {
        *index_of.entry(p).or_insert_with(|| {
            positions.push(DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64));
            positions.len() as u32 - 1
        })
    };
    let mut triangles = Vec::new();
    for v in sorted {
        for axis in 0..3 {
            for side in [1, -1] {
                let mut neighbour = v;
                neighbour[axis] += side;
                if voxels.contains(&neighbour) {
                    continue;
                }
                let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
                let mut base = v;
                if side > 0 {
                    base[axis] += 1;
                }
                let offset = |db: i32, dc: i32| {
                    let mut p = base;
                    p[b] += db;
                    p[c] += dc;
                    p
                };
                let mut quad = [offset(0, 0), offset(1, 0), offset(1, 1), offset(0, 1)];
                if side < 0 {
                    quad.reverse();
                }
                let q = quad.map(|p| vertex(p, &mut positions));
                triangles.push([q[0], q[1], q[2]]);
                triangles.push([q[0], q[2], q[3]]);
            }
        }
    }
    TestCage {
        positions,
        triangles,
    }
}
