//! The greedy search of the paper's Table 1, over problems first and energy second.

use super::energy::{ray_deviation, triangle_area, AreaSums, Energy, FaceTerms};
use super::intersect::{corners, intersecting_pairs, triangles_intersect};
use super::{Problems, RepairOptions, RepairReport};
use crate::cage::{Cage, VertexOrigin};
use crate::mesh::Mesh;
use crate::progress::Progress;
use crate::random::SplitMix64;
use crate::sphere::{spherical_triangle_area, SphereMap};
use crate::Error;
use glam::DVec3;
use rayon::prelude::*;
use std::time::Instant;

/// A place a vertex could move to: where a deflected copy of its original ray leaves the skin.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    position: DVec3,
    sphere_point: DVec3,
    direction: DVec3,
    face: u32,
    barycentric: [f64; 3],
}

/// How good a cage (or a move) is: fewer problems first, then lower energy.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Score {
    problems: usize,
    energy: f64,
}

impl Score {
    fn better_than(&self, other: &Score) -> bool {
        self.problems < other.problems || (self.problems == other.problems && self.energy < other.energy - 1e-12 * other.energy.abs())
    }
}

struct State<'a> {
    skin: &'a Mesh,
    sphere: &'a SphereMap,
    triangles: &'a [[u32; 3]],
    initial: Vec<VertexOrigin>,
    positions: Vec<DVec3>,
    sphere_points: Vec<DVec3>,
    origins: Vec<VertexOrigin>,
    incident: Vec<Vec<u32>>,
    faces: Vec<FaceTerms>,
    energy: Energy,
    sums: AreaSums,
    degenerate_below: f64,
    hits: Vec<u32>,
    pairs: usize,
    /// Face boxes, and faces sorted by their box's lowest x, for overlap queries.
    boxes: Vec<(DVec3, DVec3)>,
    by_x: Vec<u32>,
    widest: f64,
}

/// Repairs the folds and self-intersections of `cage`, built on `skin` whose spherical
/// parameterization is `sphere`. Returns the repaired cage (same triangles, vertices moved on
/// the skin) and the report. A cage without problems comes back unchanged.
pub fn repair_cage(
    skin: &Mesh,
    sphere: &SphereMap,
    cage: &Cage,
    options: &RepairOptions,
    progress: Progress,
) -> Result<(Cage, RepairReport), Error> {
    options.validate().map_err(Error::Argument)?;
    let started = Instant::now();
    progress.report("repair", 0.0)?;
    let mut state = State::new(skin, sphere, cage, options);
    let mut report = RepairReport {
        before: state.problems(),
        sphere_area_excess_before: state.area_excess(),
        energy_before: state.total_energy(),
        ..RepairReport::default()
    };
    let mut moved = vec![false; cage.positions.len()];
    let mut current = state.score();
    report.labelled_vertices = state.labelled().len();
    // Table 1, with every vertex's best move of a round proposed at once: proposals are
    // applied best first, each re-scored against the cage as it is by then and kept only if
    // it still improves it, so a round moves many vertices and never makes the cage worse.
    while current.problems > 0 && report.iterations < options.max_iterations as usize {
        let iteration = report.iterations as u64;
        let mut proposals: Vec<(u32, Candidate, Score)> = state
            .labelled()
            .par_iter()
            .filter_map(|&v| state.best_move(v, iteration, options))
            .collect::<Vec<_>>()
            .into_iter()
            .filter(|m| m.2.better_than(&current))
            .collect();
        proposals.sort_by(|a, b| a.2.problems.cmp(&b.2.problems).then(a.2.energy.total_cmp(&b.2.energy)).then(a.0.cmp(&b.0)));
        report.iterations += 1;
        let mut applied = 0;
        for (v, candidate, _) in proposals {
            let score = state.score_after(v, &candidate, &state.score_parts());
            if score.better_than(&current) {
                state.apply(v, candidate);
                moved[v as usize] = true;
                current = state.score();
                applied += 1;
            }
        }
        report.moves += applied;
        if applied == 0 {
            break;
        }
        progress.report("repair", report.iterations as f64 / options.max_iterations as f64)?;
    }
    report.after = state.problems();
    report.sphere_area_excess_after = state.area_excess();
    report.energy_after = state.total_energy();
    report.moved_vertices = moved.iter().filter(|&&m| m).count();
    report.seconds = started.elapsed().as_secs_f64();
    progress.report("repair", 1.0)?;
    let repaired = Cage { positions: state.positions, triangles: cage.triangles.clone(), origins: state.origins, stats: cage.stats };
    Ok((repaired, report))
}

impl<'a> State<'a> {
    fn new(skin: &'a Mesh, sphere: &'a SphereMap, cage: &'a Cage, options: &RepairOptions) -> State<'a> {
        let sphere_points: Vec<DVec3> = cage.origins.iter().map(|o| sphere.map(o.face, o.barycentric)).collect();
        let mut incident = vec![Vec::new(); cage.positions.len()];
        for (f, t) in cage.triangles.iter().enumerate() {
            t.iter().for_each(|&v| incident[v as usize].push(f as u32));
        }
        let faces: Vec<FaceTerms> = (0..cage.triangles.len()).map(|f| face_terms(&cage.positions, &sphere_points, cage.triangles[f])).collect();
        let energy = Energy::new(&faces, options.k_area, options.k_ray);
        let sums = AreaSums::of(&faces);
        let degenerate_below = options.degenerate_relative_area * sums.sum / sums.count.max(1.0);
        let mut state = State {
            skin,
            sphere,
            triangles: &cage.triangles,
            initial: cage.origins.clone(),
            positions: cage.positions.clone(),
            sphere_points,
            origins: cage.origins.clone(),
            incident,
            faces,
            energy,
            sums,
            degenerate_below,
            hits: Vec::new(),
            pairs: 0,
            boxes: Vec::new(),
            by_x: Vec::new(),
            widest: 0.0,
        };
        state.recount_intersections();
        state
    }

    fn index_boxes(&mut self) {
        self.boxes = self.triangles.iter().map(|t| bounds(corners(&self.positions, t))).collect();
        self.by_x = (0..self.triangles.len() as u32).collect();
        self.by_x.sort_by(|&a, &b| self.boxes[a as usize].0.x.total_cmp(&self.boxes[b as usize].0.x));
        self.widest = self.boxes.iter().map(|b| b.1.x - b.0.x).fold(0.0, f64::max);
    }

    fn recount_intersections(&mut self) {
        self.index_boxes();
        let pairs = intersecting_pairs(&self.positions, self.triangles);
        self.hits = vec![0; self.triangles.len()];
        for [a, b] in &pairs {
            self.hits[*a as usize] += 1;
            self.hits[*b as usize] += 1;
        }
        self.pairs = pairs.len();
    }

    fn is_fold(&self, t: [u32; 3]) -> bool {
        super::is_sphere_fold(t.map(|v| self.sphere_points[v as usize]))
    }

    fn problems(&self) -> Problems {
        Problems {
            sphere_folds: self.triangles.iter().filter(|&&t| self.is_fold(t)).count(),
            intersecting_pairs: self.pairs,
            degenerate_faces: self.faces.iter().filter(|f| f.area < self.degenerate_below).count(),
        }
    }

    fn area_excess(&self) -> f64 {
        self.faces.iter().map(|f| f.patch_area.abs()).sum::<f64>() - 4.0 * std::f64::consts::PI
    }

    fn ray_term(&self) -> f64 {
        (0..self.positions.len()).map(|v| self.deviation(v, self.positions[v])).sum()
    }

    fn deviation(&self, v: usize, position: DVec3) -> f64 {
        ray_deviation(self.initial[v].ray_origin, self.initial[v].ray_direction, position)
    }

    fn total_energy(&self) -> f64 {
        let sphere: f64 = self.faces.iter().enumerate().map(|(f, t)| self.energy.sphere_term(f, *t)).sum();
        sphere + self.energy.k_area * self.sums.degeneracy() + self.energy.k_ray * self.ray_term()
    }

    fn score(&self) -> Score {
        Score { problems: self.problems().total(), energy: self.total_energy() }
    }

    /// Vertices of faces with a problem (the paper's "intersection vertices").
    fn labelled(&self) -> Vec<u32> {
        let mut flagged = vec![false; self.positions.len()];
        for (f, &t) in self.triangles.iter().enumerate() {
            if self.is_fold(t) || self.hits[f] > 0 || self.faces[f].area < self.degenerate_below {
                t.iter().for_each(|&v| flagged[v as usize] = true);
            }
        }
        (0..self.positions.len() as u32).filter(|&v| flagged[v as usize]).collect()
    }

    /// Candidate positions of `v` at `iteration`: deflections of its original ray.
    fn candidates(&self, v: u32, iteration: u64, options: &RepairOptions) -> Vec<Candidate> {
        let origin = &self.initial[v as usize];
        let axis = origin.ray_direction.normalize();
        let (u, w) = axis.any_orthonormal_pair();
        let mut random = SplitMix64::for_stream(options.seed ^ iteration.wrapping_mul(0x9e37_79b9_7f4a_7c15), v as u64);
        let max_angle = options.max_deflection_degrees.to_radians();
        (0..options.candidates_per_vertex)
            .filter_map(|_| {
                let tilt = max_angle * random.next_unit().sqrt();
                let azimuth = std::f64::consts::TAU * random.next_unit();
                let direction = axis * tilt.cos() + (u * azimuth.cos() + w * azimuth.sin()) * tilt.sin();
                let hit = self.skin.bvh().first_hit(origin.ray_origin, direction, f64::INFINITY).filter(|h| h.facing > 0.0)?;
                Some(Candidate {
                    position: hit.point,
                    sphere_point: self.sphere.map(hit.face, hit.barycentric),
                    direction,
                    face: hit.face,
                    barycentric: hit.barycentric,
                })
            })
            .collect()
    }

    /// The best candidate move of `v`, with the score the cage would have after it.
    fn best_move(&self, v: u32, iteration: u64, options: &RepairOptions) -> Option<(u32, Candidate, Score)> {
        let base = self.score_parts();
        self.candidates(v, iteration, options)
            .into_iter()
            .map(|c| (v, c, self.score_after(v, &c, &base)))
            .fold(None, |best: Option<(u32, Candidate, Score)>, m| match best {
                Some(b) if !m.2.better_than(&b.2) => Some(b),
                _ => Some(m),
            })
    }

    fn score_parts(&self) -> (Problems, f64, f64) {
        let sphere: f64 = self.faces.iter().enumerate().map(|(f, t)| self.energy.sphere_term(f, *t)).sum();
        (self.problems(), sphere, self.ray_term())
    }

    /// The score if `v` moved to `c`: only its faces change.
    fn score_after(&self, v: u32, c: &Candidate, base: &(Problems, f64, f64)) -> Score {
        let (mut problems, mut sphere, mut rays) = (base.0, base.1, base.2);
        let mut sums = self.sums;
        let mut positions_override = |i: u32| if i == v { c.position } else { self.positions[i as usize] };
        let sphere_override = |i: u32| if i == v { c.sphere_point } else { self.sphere_points[i as usize] };
        for &f in &self.incident[v as usize] {
            let t = self.triangles[f as usize];
            let old = self.faces[f as usize];
            let corners_now = t.map(&mut positions_override);
            let s = t.map(sphere_override);
            let new = FaceTerms { patch_area: spherical_triangle_area(s[0], s[1], s[2]), area: triangle_area(corners_now) };
            sphere += self.energy.sphere_term(f as usize, new) - self.energy.sphere_term(f as usize, old);
            sums = sums.with(old.area, new.area);
            let was_fold = self.is_fold(t);
            let is_fold = super::is_sphere_fold(s);
            problems.sphere_folds = problems.sphere_folds + usize::from(is_fold) - usize::from(was_fold);
            let (was_degenerate, is_degenerate) = (old.area < self.degenerate_below, new.area < self.degenerate_below);
            problems.degenerate_faces = problems.degenerate_faces + usize::from(is_degenerate) - usize::from(was_degenerate);
            let hits = self.hits_of(f as usize, corners_now);
            problems.intersecting_pairs = problems.intersecting_pairs + hits - self.hits[f as usize] as usize;
        }
        rays += self.deviation(v as usize, c.position) - self.deviation(v as usize, self.positions[v as usize]);
        Score { problems: problems.total(), energy: sphere + self.energy.k_area * sums.degeneracy() + self.energy.k_ray * rays }
    }

    /// Faces sharing no vertex with face `f` that intersect it when its corners are `own`.
    /// Faces of the moving vertex are looked up by their current boxes, which is exact for
    /// them: they share the vertex with `f` and are skipped anyway.
    fn hits_of(&self, f: usize, own: [DVec3; 3]) -> usize {
        let t = self.triangles[f];
        let own_box = bounds(own);
        let start = self.by_x.partition_point(|&g| self.boxes[g as usize].0.x < own_box.0.x - self.widest);
        self.by_x[start..]
            .iter()
            .take_while(|&&g| self.boxes[g as usize].0.x <= own_box.1.x)
            .filter(|&&g| {
                let u = self.triangles[g as usize];
                let b = self.boxes[g as usize];
                !u.iter().any(|w| t.contains(w))
                    && own_box.0.cmple(b.1).all()
                    && b.0.cmple(own_box.1).all()
                    && triangles_intersect(own, corners(&self.positions, &u))
            })
            .count()
    }

    fn apply(&mut self, v: u32, c: Candidate) {
        let i = v as usize;
        self.positions[i] = c.position;
        self.sphere_points[i] = c.sphere_point;
        self.origins[i].ray_direction = c.direction;
        self.origins[i].face = c.face;
        self.origins[i].barycentric = c.barycentric;
        for &f in &self.incident[i] {
            let old = self.faces[f as usize];
            let new = face_terms(&self.positions, &self.sphere_points, self.triangles[f as usize]);
            self.sums = self.sums.with(old.area, new.area);
            self.faces[f as usize] = new;
        }
        self.recount_intersections();
    }
}

fn bounds(c: [DVec3; 3]) -> (DVec3, DVec3) {
    (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]))
}

fn face_terms(positions: &[DVec3], sphere_points: &[DVec3], t: [u32; 3]) -> FaceTerms {
    let s = t.map(|v| sphere_points[v as usize]);
    FaceTerms { patch_area: spherical_triangle_area(s[0], s[1], s[2]), area: triangle_area(corners(positions, &t)) }
}
