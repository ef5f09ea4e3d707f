//! A low-poly copy of a closed skin, for tests only: shortest edges first are collapsed to
//! their midpoints until a vertex budget is reached. A collapse is refused when it would
//! change the topology (the link condition: the two end vertices share exactly the two
//! vertices opposite their edge), fold a face (its normal turns by more than about 32
//! degrees) or leave a sliver, so the result stays closed, edge-manifold, consistently
//! oriented and of the input's genus. It may still meet itself where the input is thin:
//! callers check. Deterministic: ties in length are broken by vertex numbers.

use glam::DVec3;
use std::cmp::Reverse;
use std::collections::{BTreeSet, BinaryHeap};

/// The smallest cosine between a face's normal before and after a collapse.
const MIN_NORMAL_COSINE: f64 = 0.85;
/// The smallest ratio of a face's area to its squared longest edge after a collapse (an
/// equilateral triangle has 0.43).
const MIN_FACE_QUALITY: f64 = 0.05;

/// The surface `triangles` over `positions` reduced to at most `vertices` vertices (fewer
/// collapses happen when every remaining one is refused). Returns the new positions and
/// triangles; vertices no triangle used are dropped.
pub fn decimate(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    vertices: usize,
) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut surface = Surface::new(positions, triangles);
    let mut queue = BinaryHeap::new();
    for face in &surface.faces {
        for k in 0..3 {
            queue.push(surface.entry(face[k], face[(k + 1) % 3]));
        }
    }
    let mut alive = surface.alive_vertices();
    // Below five vertices no collapse keeps a closed surface.
    while alive > vertices.max(5) {
        let Some(Reverse((_, a, b, stamp))) = queue.pop() else {
            break;
        };
        if stamp != surface.stamp(a, b) || !surface.collapse(a, b) {
            continue;
        }
        alive -= 1;
        for n in surface.neighbours(a) {
            queue.push(surface.entry(a, n));
        }
    }
    surface.compacted()
}

type Entry = Reverse<(u64, u32, u32, u64)>;

struct Surface {
    positions: Vec<DVec3>,
    faces: Vec<[u32; 3]>,
    face_alive: Vec<bool>,
    /// Live faces around each vertex.
    around: Vec<BTreeSet<usize>>,
    /// Bumped when a vertex moves or dies: queue entries naming an old stamp are stale.
    version: Vec<u64>,
}

impl Surface {
    fn new(positions: &[DVec3], triangles: &[[u32; 3]]) -> Surface {
        let mut around = vec![BTreeSet::new(); positions.len()];
        for (f, t) in triangles.iter().enumerate() {
            t.iter().for_each(|&v| {
                around[v as usize].insert(f);
            });
        }
        Surface {
            positions: positions.to_vec(),
            faces: triangles.to_vec(),
            face_alive: vec![true; triangles.len()],
            around,
            version: vec![0; positions.len()],
        }
    }

    fn alive_vertices(&self) -> usize {
        self.around.iter().filter(|a| !a.is_empty()).count()
    }

    fn stamp(&self, a: u32, b: u32) -> u64 {
        self.version[a as usize] * 1_000_003 + self.version[b as usize]
    }

    fn entry(&self, a: u32, b: u32) -> Entry {
        let (a, b) = (a.min(b), a.max(b));
        let length = self.positions[a as usize].distance(self.positions[b as usize]);
        Reverse((length.to_bits(), a, b, self.stamp(a, b)))
    }

    fn neighbours(&self, v: u32) -> BTreeSet<u32> {
        self.around[v as usize]
            .iter()
            .flat_map(|&f| self.faces[f])
            .filter(|&n| n != v)
            .collect()
    }

    /// Moves `a` to the middle of edge `a`-`b` and removes `b`, unless that is refused.
    fn collapse(&mut self, a: u32, b: u32) -> bool {
        let shared: Vec<usize> = self.around[a as usize]
            .intersection(&self.around[b as usize])
            .copied()
            .collect();
        let common = self.neighbours(a).intersection(&self.neighbours(b)).count();
        if shared.len() != 2 || common != 2 {
            return false;
        }
        let middle = (self.positions[a as usize] + self.positions[b as usize]) * 0.5;
        let moved: Vec<usize> = self.around[a as usize]
            .union(&self.around[b as usize])
            .copied()
            .filter(|f| !shared.contains(f))
            .collect();
        if !moved.iter().all(|&f| self.stays_sound(f, a, b, middle)) {
            return false;
        }
        for &f in &shared {
            self.face_alive[f] = false;
            self.faces[f].iter().for_each(|&v| {
                self.around[v as usize].remove(&f);
            });
        }
        for &f in &moved {
            self.faces[f]
                .iter_mut()
                .filter(|v| **v == b)
                .for_each(|v| *v = a);
            self.around[a as usize].insert(f);
        }
        self.around[b as usize].clear();
        self.positions[a as usize] = middle;
        self.version[a as usize] += 1;
        self.version[b as usize] += 1;
        true
    }

    /// Whether face `f`, with `a` and `b` both moved to `middle`, keeps its facing and shape.
    fn stays_sound(&self, f: usize, a: u32, b: u32, middle: DVec3) -> bool {
        let corners = self.faces[f].map(|v| self.positions[v as usize]);
        let after = self.faces[f].map(|v| {
            if v == a || v == b {
                middle
            } else {
                self.positions[v as usize]
            }
        });
        let normal = |c: [DVec3; 3]| (c[1] - c[0]).cross(c[2] - c[0]);
        let (before_n, after_n) = (normal(corners), normal(after));
        let longest = (0..3)
            .map(|k| after[k].distance_squared(after[(k + 1) % 3]))
            .fold(0.0, f64::max);
        let quality = 0.5 * after_n.length() / longest.max(f64::MIN_POSITIVE);
        let cosine = before_n
            .normalize_or_zero()
            .dot(after_n.normalize_or_zero());
        cosine >= MIN_NORMAL_COSINE && quality >= MIN_FACE_QUALITY
    }

    fn compacted(&self) -> (Vec<DVec3>, Vec<[u32; 3]>) {
        let mut index = vec![u32::MAX; self.positions.len()];
        let mut positions = Vec::new();
        let mut triangles = Vec::new();
        for (f, face) in self.faces.iter().enumerate() {
            if !self.face_alive[f] {
                continue;
            }
            triangles.push(face.map(|v| {
                if index[v as usize] == u32::MAX {
                    index[v as usize] = positions.len() as u32;
                    positions.push(self.positions[v as usize]);
                }
                index[v as usize]
            }));
        }
        (positions, triangles)
    }
}
