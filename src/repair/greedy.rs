//! The greedy search of the paper's Table 1, over problems first and energy second.

use super::energy::{ray_deviation, triangle_area, Energy, FaceTerms};
use super::face_grid::{Aabb, FaceGrid};
use super::intersect::{
    contact_tolerance, corners, faces_meet, intersecting_pairs, padded_bounds, share_vertex,
};
use super::patch::{cage_corners, PatchCorner, Patches};
use super::{Problems, RepairOptions, RepairReport};
use crate::cage::{Cage, VertexOrigin};
use crate::mesh::Mesh;
use crate::progress::Progress;
use crate::random::SplitMix64;
use crate::sphere::SphereMap;
use crate::Error;
use glam::DVec3;
use rayon::prelude::*;
use std::cmp::Ordering;
use std::time::Instant;

/// Rounds in a row without any improving move after which the search stops.
const PATIENCE_ROUNDS: usize = 6;

/// Rounds in a row in which the problems did not fall after which the search stops even if
/// moves still lower the energy.
const PROGRESS_ROUNDS: usize = 8 * PATIENCE_ROUNDS;

/// With [`RepairOptions::stop_when_solid`], rounds in a row without 3D problems in which the
/// folds (or their inverted area) did not fall, after which the search stops. Measured on the
/// sample characters' whole-body cages at (8,4,2) and (8,8,4), 10 cages: 1 fold is left
/// (chubby's (8,8,4) cage), each repair within 0.7 s; the full search leaves none, in
/// 0.2-0.7 s (the spread is mostly the machine's: two runs of the bench differ by 30%).
const FOLD_PATIENCE_ROUNDS: usize = 2;

/// Whether the search still makes progress: the problems of the best cage so far (3D
/// problems, folds, inverted area), how many rounds ago they last fell, and how many rounds in
/// a row moved nothing.
struct Stall {
    start: Score,
    best: Score,
    rounds: usize,
    idle: usize,
}

impl Stall {
    fn new(start: Score) -> Stall {
        Stall {
            start,
            best: start,
            rounds: 0,
            idle: 0,
        }
    }

    /// Records the score after a round that applied `moves`; true once no move was found for
    /// [`PATIENCE_ROUNDS`] rounds in a row, or the problems have not fallen for
    /// [`PROGRESS_ROUNDS`] (energy moves may still reshape the cage so a fold can go).
    fn after_round(&mut self, now: Score, moves: usize) -> bool {
        let fell = (now.solid, now.folds) < (self.best.solid, self.best.folds)
            || ((now.solid, now.folds) == (self.best.solid, self.best.folds)
                && now.inverted < self.best.inverted * (1.0 - 1e-9));
        if fell {
            self.best = now;
            self.rounds = 0;
        } else {
            self.rounds += 1;
        }
        self.idle = if moves == 0 { self.idle + 1 } else { 0 };
        self.idle >= PATIENCE_ROUNDS || self.rounds >= PROGRESS_ROUNDS
    }

    /// How many rings of neighbours join the problem vertices as movable
    /// ([`State::labelled`]) when only folds are left (`now` has no 3D problem): none while
    /// the problems fall, one more every two rounds they do not, at most [`MAX_RINGS`]. While
    /// faces still meet, the vertices of those faces are many and the rings would multiply
    /// the work of every round.
    fn rings(&self, now: Score) -> usize {
        if now.solid > 0 {
            return 0;
        }
        (self.rounds / 2).min(MAX_RINGS)
    }

    /// The share of the starting problems gone, below 1 until none is left.
    fn fraction_done(&self, now: Score) -> f64 {
        let count = |s: Score| (s.solid + s.folds) as f64;
        if count(self.start) == 0.0 {
            return 0.0;
        }
        (1.0 - count(now) / count(self.start)).clamp(0.0, 0.99)
    }
}

/// The most rings of neighbours a stalled search adds to the problem vertices.
const MAX_RINGS: usize = 3;

/// Blends of a vertex's position towards its neighbours' centroid tried as moves each round
/// ([`Move::Toward`]): a tangle of thin faces (a junction between fingers) often unfolds when
/// a vertex slides along the skin between its neighbours, where no deflected ray lands.
const TOWARD_NEIGHBOURS: [f64; 3] = [1.0, 0.5, 0.25];

/// One way to move a vertex, the same in every cage repaired together.
#[derive(Debug, Clone, Copy)]
enum Move {
    /// Its original ray deflected by `tilt` towards `azimuth` ([`State::deflection_frame`]).
    Deflect { tilt: f64, azimuth: f64 },
    /// To the skin point nearest the blend, by this weight, of its position and the centroid
    /// of its neighbours.
    Toward(f64),
    /// Back to where its original ray left the skin, once it has moved away.
    Back,
    /// Part of the way back: its ray turned by this share of the angle to its original ray.
    PartWayBack(f64),
}

/// A place a vertex could move to: where a deflected copy of its original ray leaves the
/// skin, or a skin point between its neighbours.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    position: DVec3,
    sphere_point: DVec3,
    direction: DVec3,
    face: u32,
    barycentric: [f64; 3],
}

/// How good a cage (or a move) is: fewer 3D problems (intersecting face pairs, degenerate
/// faces) first, then fewer sphere folds, then less inverted patch area, then lower energy.
/// The inverted area lets a fold that no single move can undo be undone a step at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Score {
    solid: usize,
    folds: usize,
    inverted: f64,
    energy: f64,
}

impl Score {
    fn of(problems: &Problems, inverted: f64, energy: f64) -> Score {
        Score {
            solid: problems.intersecting_pairs + problems.degenerate_faces,
            folds: problems.sphere_folds,
            inverted,
            energy,
        }
    }

    fn better_than(&self, other: &Score) -> bool {
        let less = |a: f64, b: f64| a < b - 1e-12 * b.abs();
        match (self.solid, self.folds).cmp(&(other.solid, other.folds)) {
            Ordering::Less => true,
            Ordering::Greater => false,
            Ordering::Equal if less(self.inverted, other.inverted) => true,
            Ordering::Equal => {
                !less(other.inverted, self.inverted) && less(self.energy, other.energy)
            }
        }
    }

    /// Best first, in the order of [`Score::better_than`].
    fn rank(&self, other: &Score) -> Ordering {
        (self.solid, self.folds)
            .cmp(&(other.solid, other.folds))
            .then(self.inverted.total_cmp(&other.inverted))
            .then(self.energy.total_cmp(&other.energy))
    }

    fn done(&self) -> bool {
        self.solid == 0 && self.folds == 0
    }
}

/// The new sphere images of a moving vertex's edges, by edge.
type MovedImages = Vec<(u32, Vec<DVec3>)>;

/// A cage's score in parts a move updates: problems, sphere term, ray term, inverted area.
type Parts = (Problems, f64, f64, f64);

struct State<'a> {
    skin: &'a Mesh,
    /// The sphere patches of the cage's faces; `None` on a skin without a sphere map, where
    /// the repair works in 3D only.
    patches: Option<Patches<'a>>,
    triangles: &'a [[u32; 3]],
    initial: Vec<VertexOrigin>,
    initial_positions: Vec<DVec3>,
    positions: Vec<DVec3>,
    /// Per vertex, its ray term ([`Energy::ray_term`]) at its position.
    ray_terms: Vec<f64>,
    sphere_points: Vec<DVec3>,
    origins: Vec<VertexOrigin>,
    incident: Vec<Vec<u32>>,
    faces: Vec<FaceTerms>,
    energy: Energy,
    /// `k_A E_A`, the sum of the faces' [`Energy::degeneracy_term`].
    degeneracy: f64,
    degenerate_below: f64,
    /// Per face, the faces sharing no vertex with it that it intersects.
    partners: Vec<Vec<u32>>,
    /// The distance below which two faces touch ([`contact_tolerance`] of the cage as built).
    tolerance: f64,
    /// Face boxes grown by the tolerance, and a grid over them for overlap queries.
    boxes: Vec<Aabb>,
    grid: FaceGrid,
    edges: CageEdges,
    /// Per edge, its sphere image ([`Patches::edge_image`]): a move recomputes only the
    /// images of the moving vertex's edges.
    edge_images: Vec<Vec<DVec3>>,
}

/// A cage's edges, lower-numbered vertex first, and how faces and vertices refer to them.
struct CageEdges {
    ends: Vec<[u32; 2]>,
    /// Per face, the edges `t0 t1`, `t1 t2`, `t2 t0`.
    of_face: Vec<[u32; 3]>,
    of_vertex: Vec<Vec<u32>>,
}

impl CageEdges {
    fn new(triangles: &[[u32; 3]], vertex_count: usize) -> CageEdges {
        let mut index = std::collections::HashMap::new();
        let mut edges = CageEdges {
            ends: Vec::new(),
            of_face: Vec::with_capacity(triangles.len()),
            of_vertex: vec![Vec::new(); vertex_count],
        };
        for t in triangles {
            let of_face = [0, 1, 2].map(|k| {
                let (a, b) = (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]));
                *index.entry((a, b)).or_insert_with(|| {
                    let e = edges.ends.len() as u32;
                    edges.ends.push([a, b]);
                    edges.of_vertex[a as usize].push(e);
                    edges.of_vertex[b as usize].push(e);
                    e
                })
            });
            edges.of_face.push(of_face);
        }
        edges
    }
}

/// One cage to repair: the skin it was built on, the skin's spherical parameterization, the cage.
///
/// Without a sphere map (`sphere` is `None`: a skin of genus > 0 has none) the cage is
/// repaired directly in 3D: its vertices still move only to skin points (deflected rays'
/// exits, points between their neighbours), and moves are judged by the faces that meet, the
/// degenerate faces, the faces that turn against the skin under them (the folds there, see
/// [`super::Problems::sphere_folds`]) and the energy's area and ray terms.
#[derive(Clone, Copy)]
pub struct CageOnSkin<'a> {
    pub skin: &'a Mesh,
    pub sphere: Option<&'a SphereMap>,
    pub cage: &'a Cage,
}

/// Repairs the folds and self-intersections of `cage`, built on `skin` whose spherical
/// parameterization is `sphere` (`None` for a repair in 3D only, see [`CageOnSkin`]). Returns
/// the repaired cage (same triangles, vertices moved on the skin) and the report. A cage
/// without problems comes back unchanged.
pub fn repair_cage(
    skin: &Mesh,
    sphere: Option<&SphereMap>,
    cage: &Cage,
    options: &RepairOptions,
    progress: Progress,
) -> Result<(Cage, RepairReport), Error> {
    let mut repaired = repair_together(&[CageOnSkin { skin, sphere, cage }], options, progress)?;
    Ok(repaired.remove(0))
}

/// Repairs cages of the same connectivity together (a template's and a target's): every move
/// deflects the same vertex's ray by the same angles, measured in a frame each cage takes from
/// its own structure, in every cage at once, and is judged by the problems and energy of all
/// of them. The cages keep corresponding vertex for vertex, which a mean value mapping from one
/// to the other needs: repaired one by one, their vertices would move differently.
pub fn repair_together(
    cages: &[CageOnSkin],
    options: &RepairOptions,
    progress: Progress,
) -> Result<Vec<(Cage, RepairReport)>, Error> {
    options.validate().map_err(Error::Argument)?;
    let first = cages
        .first()
        .ok_or_else(|| Error::Argument("no cage to repair".into()))?;
    for other in &cages[1..] {
        crate::retarget::check_same_connectivity(first.cage, other.cage)?;
    }
    for c in cages {
        check_built_on(c.skin, c.cage)?;
    }
    let started = Instant::now();
    progress.report("repair", 0.0)?;
    let mut states: Vec<State> = cages
        .iter()
        .map(|c| State::new(c.skin, c.sphere, c.cage, options))
        .collect();
    let mut reports: Vec<RepairReport> = states
        .iter()
        .map(|s| RepairReport {
            before: s.problems(),
            sphere_area_excess_before: s.area_excess(),
            energy_before: s.total_energy(),
            labelled_vertices: s.labelled(!options.stop_when_solid, 0).len(),
            ..RepairReport::default()
        })
        .collect();
    let mut moved = vec![false; first.cage.positions.len()];
    let mut current = combined(states.iter().map(State::score));
    let mut rounds = 0usize;
    let mut moves = 0usize;
    let mut stall = Stall::new(current);
    // Table 1, with every vertex's best move of a round proposed at once: proposals are
    // applied best first, each re-scored against the cages as they are by then and kept only
    // if it still improves them, so a round moves many vertices and never makes things worse.
    // No round budget decides the outcome: rounds go on while the problems keep falling.
    while !current.done() && rounds < options.max_iterations as usize {
        // Folds are worked on from the start, or with `stop_when_solid` once no 3D problem is left.
        let folds = !options.stop_when_solid || current.solid == 0;
        let labelled = union_of_labelled(&states, folds, stall.rings(current));
        let mut parts: Vec<_> = states.iter().map(State::score_parts).collect();
        // A round without a move is retried with more candidates.
        let count = options
            .candidates_per_vertex
            .saturating_mul(1 + stall.idle as u32);
        let strict = stall.rounds == 0;
        let proposals = propose(&states, &parts, &labelled, current, strict, |v| {
            round_moves(v, (rounds as u64, count), options)
        });
        rounds += 1;
        let applied = apply_best_first(&mut states, proposals, &mut parts, &mut current);
        for v in &applied {
            moved[*v as usize] = true;
        }
        let applied = applied.len();
        moves += applied;
        let gave_up = stall.after_round(current, applied);
        let folds_stalled =
            options.stop_when_solid && current.solid == 0 && stall.rounds >= FOLD_PATIENCE_ROUNDS;
        if gave_up || folds_stalled {
            break;
        }
        progress.report("repair", stall.fraction_done(current))?;
    }
    // Polish: once no faces meet, the moved vertices try to go back to where the cage put
    // them or to slide between their neighbours, wherever that lowers the energy without a
    // new problem (most of all the ray term: vertices nearer their original rays).
    // A polish round that moves nothing is not counted; polish rounds count against
    // `max_iterations` like the others.
    for _ in 0..POLISH_ROUNDS {
        let labelled: Vec<u32> = (0..moved.len() as u32)
            .filter(|&v| moved[v as usize])
            .collect();
        if current.solid > 0 || labelled.is_empty() || rounds >= options.max_iterations as usize {
            break;
        }
        let mut parts: Vec<_> = states.iter().map(State::score_parts).collect();
        let proposals = propose(&states, &parts, &labelled, current, false, |_| {
            POLISH_MOVES.to_vec()
        });
        let applied = apply_best_first(&mut states, proposals, &mut parts, &mut current).len();
        if applied == 0 {
            break;
        }
        rounds += 1;
        moves += applied;
        progress.report("repair", stall.fraction_done(current))?;
    }
    progress.report("repair", 1.0)?;
    states.iter_mut().for_each(State::recount_intersections);
    let seconds = started.elapsed().as_secs_f64();
    // A vertex that went back to where the cage put it has not moved.
    let moved_vertices = (0..moved.len())
        .filter(|&v| {
            states
                .iter()
                .any(|s| s.positions[v] != s.initial_positions[v])
        })
        .count();
    Ok(states
        .into_iter()
        .zip(reports.iter_mut())
        .zip(cages)
        .map(|((state, report), original)| {
            report.after = state.problems();
            report.folded_faces = state.folded_faces();
            report.sphere_area_excess_after = state.area_excess();
            report.energy_after = state.total_energy();
            (
                report.iterations,
                report.moves,
                report.moved_vertices,
                report.seconds,
            ) = (rounds, moves, moved_vertices, seconds);
            let cage = Cage {
                positions: state.positions,
                triangles: original.cage.triangles.clone(),
                origins: state.origins,
                stats: original.cage.stats,
            };
            (cage, std::mem::take(report))
        })
        .collect())
}

/// An error if a vertex of `cage` names a face `skin` does not have (so the cage was built on
/// another skin, and its sphere points and skin normals would be read from wrong faces).
pub(crate) fn check_built_on(skin: &Mesh, cage: &Cage) -> Result<(), Error> {
    let faces = skin.triangles().len();
    match cage.origins.iter().position(|o| o.face as usize >= faces) {
        Some(v) => Err(Error::Argument(format!(
            "cage vertex {v} lies on skin face {}, but the skin has {faces} faces (0-based): \
             the cage was built on another skin",
            cage.origins[v].face
        ))),
        None => Ok(()),
    }
}

/// Rounds of the polish that ends a repair once no faces meet. Measured on the retarget
/// acceptance (paper's region, fat / chubby, Metro mean % of the diagonal), whole-body cages:
/// 0.083 / 0.102 without, 0.081 / 0.101 with 1 or 2 rounds, the same with 4 or 8; capped
/// cages 0.080 / 0.102 -> 0.079 / 0.101. With [`Move::Back`] they took whole-body (8,8,4)
/// repairs from 0.68-0.77 s to 0.96-1.06 s (`cargo bench --bench repair`).
const POLISH_ROUNDS: usize = 2;

/// The moves the polish tries: back to where the cage put the vertex, or part of the way (a
/// vertex that cannot go all the way back without a new problem may still get nearer its ray),
/// and the blends towards its neighbours. Measured on the whole-body retargets at (8,8,4), the
/// part-way moves lowered the paper's-region Metro mean on 5 of 6 repair seeds for fat and for
/// slim_female (by 0.25% and 0.3% on average), the maxima changing by less than the seeds do.
const POLISH_MOVES: [Move; 6] = [
    Move::Back,
    Move::PartWayBack(0.5),
    Move::PartWayBack(0.25),
    Move::Toward(TOWARD_NEIGHBOURS[0]),
    Move::Toward(TOWARD_NEIGHBOURS[1]),
    Move::Toward(TOWARD_NEIGHBOURS[2]),
];

/// Each of `labelled`'s best move among `moves_of` it, if it beats `current` ([`best_move`]),
/// found in parallel.
fn propose(
    states: &[State],
    parts: &[Parts],
    labelled: &[u32],
    current: Score,
    strict: bool,
    moves_of: impl Fn(u32) -> Vec<Move> + Sync,
) -> Vec<(u32, Vec<Candidate>, Score)> {
    labelled
        .par_iter()
        .filter_map(|&v| best_move(states, parts, v, &moves_of(v), current, strict))
        .collect()
}

/// Applies `proposals` best first, each re-scored against the cages as they are by then and
/// kept only if it still improves them; updates `parts` and `current`, returns the vertices
/// moved.
fn apply_best_first(
    states: &mut [State],
    mut proposals: Vec<(u32, Vec<Candidate>, Score)>,
    parts: &mut Vec<Parts>,
    current: &mut Score,
) -> Vec<u32> {
    proposals.sort_by(|a, b| a.2.rank(&b.2).then(a.0.cmp(&b.0)));
    let mut applied = Vec::new();
    for (v, candidates, _) in proposals {
        let images: Vec<MovedImages> = states
            .iter()
            .zip(&candidates)
            .map(|(s, c)| s.moved_images(v, c))
            .collect();
        let score = combined(
            states
                .iter()
                .zip(&candidates)
                .zip(&images)
                .zip(parts.iter())
                .map(|(((s, c), m), p)| s.score_after(v, c, p, m)),
        );
        if score.better_than(current) {
            states
                .iter_mut()
                .zip(candidates)
                .zip(images)
                .for_each(|((s, c), m)| s.apply(v, c, m));
            *parts = states.iter().map(State::score_parts).collect();
            *current = combined(states.iter().zip(parts.iter()).map(|(s, p)| s.score_of(p)));
            applied.push(v);
        }
    }
    applied
}

/// The moves tried for `v` in round `round`: `count` deflections, the blends towards its
/// neighbours, and back to where it started.
fn round_moves(v: u32, (round, count): (u64, u32), options: &RepairOptions) -> Vec<Move> {
    deflections(v, round, count, options)
        .into_iter()
        .map(|(tilt, azimuth)| Move::Deflect { tilt, azimuth })
        .chain(TOWARD_NEIGHBOURS.map(Move::Toward))
        .chain([Move::Back])
        .collect()
}

/// How the face with `corners` faces the skin under it: the cosine between its normal and the
/// sum of the (unit) normals of the skin faces its corners lie on, at or below 0 when it turns
/// away. Without a sphere map this is the fold the sphere would show: a face flipped over its
/// neighbour, which no intersection test sees (faces that share a vertex never count as
/// meeting).
fn cosine_to_skin(skin: &Mesh, corners: [PatchCorner; 3]) -> f64 {
    let p = corners.map(|c| c.position);
    let under: DVec3 = corners
        .iter()
        .map(|c| skin.bvh().face_normal(c.skin_face))
        .sum();
    (p[1] - p[0])
        .cross(p[2] - p[0])
        .normalize_or_zero()
        .dot(under.normalize_or_zero())
}

fn combined(scores: impl Iterator<Item = Score>) -> Score {
    scores.fold(
        Score {
            solid: 0,
            folds: 0,
            inverted: 0.0,
            energy: 0.0,
        },
        |a, b| Score {
            solid: a.solid + b.solid,
            folds: a.folds + b.folds,
            inverted: a.inverted + b.inverted,
            energy: a.energy + b.energy,
        },
    )
}

fn union_of_labelled(states: &[State], folds: bool, rings: usize) -> Vec<u32> {
    let mut all: Vec<u32> = states
        .iter()
        .flat_map(|s| s.labelled(folds, rings))
        .collect();
    all.sort_unstable();
    all.dedup();
    all
}

/// The best of `moves` of `v` for all cages at once, with the combined score after it,
/// if it beats `current`. `parts` are each cage's [`State::score_parts`]. With `strict`, while
/// 3D problems are left only candidates that lower them count; a candidate that leaves more
/// than the best so far cannot win either, so its sphere patches (the costly part) are not
/// computed.
fn best_move(
    states: &[State],
    parts: &[Parts],
    v: u32,
    moves: &[Move],
    current: Score,
    strict: bool,
) -> Option<(u32, Vec<Candidate>, Score)> {
    let mut best: Option<(u32, Vec<Candidate>, Score)> = None;
    for &m in moves {
        let Some(candidates) = states
            .iter()
            .map(|s| s.candidate(v, m))
            .collect::<Option<Vec<Candidate>>>()
        else {
            continue;
        };
        // While faces meet and the count falls, only a move that lowers it is worth its sphere
        // patches; once it stalls, moves that keep it are tried too (they may open the way).
        let limit = if strict {
            current.solid.saturating_sub(1)
        } else {
            current.solid
        };
        let bound = best.as_ref().map_or(limit, |b| b.2.solid.min(limit));
        let Some(solids) = states
            .iter()
            .zip(&candidates)
            .zip(parts)
            .map(|((s, c), p)| s.solid_after(v, c, p.0, bound))
            .collect::<Option<Vec<Problems>>>()
        else {
            continue;
        };
        let solid: usize = solids
            .iter()
            .map(|p| p.intersecting_pairs + p.degenerate_faces)
            .sum();
        if solid > bound {
            continue;
        }
        let score =
            combined(
                states.iter().zip(&candidates).zip(parts).zip(solids).map(
                    |(((s, c), p), solid)| s.score_with(v, c, p, solid, &s.moved_images(v, c)),
                ),
            );
        if score.better_than(&current) && best.as_ref().is_none_or(|b| score.better_than(&b.2)) {
            best = Some((v, candidates, score));
        }
    }
    best
}

/// `count` seeded random deflections (tilt from the original ray, azimuth around it) of
/// vertex `v` in round `round`, the same for every cage.
fn deflections(v: u32, round: u64, count: u32, options: &RepairOptions) -> Vec<(f64, f64)> {
    let mut random = SplitMix64::for_stream(
        options.seed ^ round.wrapping_mul(0x9e37_79b9_7f4a_7c15),
        v as u64,
    );
    let max_angle = options.max_deflection_degrees.to_radians();
    (0..count)
        .map(|_| {
            (
                max_angle * random.next_unit().sqrt(),
                std::f64::consts::TAU * random.next_unit(),
            )
        })
        .collect()
}

impl<'a> State<'a> {
    fn new(
        skin: &'a Mesh,
        sphere: Option<&'a SphereMap>,
        cage: &'a Cage,
        options: &RepairOptions,
    ) -> State<'a> {
        let corners = cage_corners(sphere, cage);
        let mut incident = vec![Vec::new(); cage.positions.len()];
        for (f, t) in cage.triangles.iter().enumerate() {
            t.iter().for_each(|&v| incident[v as usize].push(f as u32));
        }
        let patches = sphere.map(|sphere| Patches {
            skin,
            sphere,
            subdivision: options.patch_subdivision as usize,
        });
        let edges = CageEdges::new(&cage.triangles, cage.positions.len());
        let edge_images: Vec<Vec<DVec3>> = edges
            .ends
            .par_iter()
            .map(|&[a, b]| {
                patches.map_or_else(Vec::new, |p| {
                    p.edge_image(corners[a as usize], corners[b as usize])
                })
            })
            .collect();
        let faces: Vec<FaceTerms> = (cage.triangles.par_iter().zip(&edges.of_face))
            .map(|(t, e)| {
                face_terms(
                    skin,
                    patches.as_ref(),
                    t.map(|v| corners[v as usize]),
                    e.map(|e| edge_images[e as usize].as_slice()),
                )
            })
            .collect();
        let energy = Energy::new(
            &faces,
            &cage.triangles,
            cage.positions.len(),
            options.k_area,
            options.k_ray,
        );
        let degeneracy = (faces.iter().enumerate())
            .map(|(f, t)| energy.degeneracy_term(f, t.area))
            .sum();
        let mean_area = faces.iter().map(|t| t.area).sum::<f64>() / faces.len().max(1) as f64;
        let degenerate_below = options.degenerate_relative_area * mean_area;
        let mut state = State {
            skin,
            patches,
            triangles: &cage.triangles,
            initial: cage.origins.clone(),
            initial_positions: cage.positions.clone(),
            positions: cage.positions.clone(),
            ray_terms: (cage.origins.iter().zip(&cage.positions).enumerate())
                .map(|(v, (o, &p))| {
                    energy.ray_term(v, ray_deviation(o.ray_origin, o.ray_direction, p))
                })
                .collect(),
            sphere_points: corners.iter().map(|c| c.sphere_point).collect(),
            origins: cage.origins.clone(),
            incident,
            faces,
            energy,
            degeneracy,
            degenerate_below,
            partners: Vec::new(),
            tolerance: contact_tolerance(&cage.positions),
            boxes: Vec::new(),
            grid: FaceGrid::new(&[]),
            edges,
            edge_images,
        };
        state.recount_intersections();
        state
    }

    fn index_boxes(&mut self) {
        self.boxes = self
            .triangles
            .iter()
            .map(|t| padded_bounds(corners(&self.positions, t), self.tolerance))
            .collect();
        self.grid = FaceGrid::new(&self.boxes);
    }

    /// Counts the intersecting pairs from scratch with the one cage check
    /// ([`intersecting_pairs`]), at the tolerance of the cage as it is now.
    fn recount_intersections(&mut self) {
        self.tolerance = contact_tolerance(&self.positions);
        self.index_boxes();
        let pairs = intersecting_pairs(&self.positions, self.triangles);
        self.partners = vec![Vec::new(); self.triangles.len()];
        for [a, b] in &pairs {
            self.partners[*a as usize].push(*b);
            self.partners[*b as usize].push(*a);
        }
    }

    /// How many faces face `f` intersects.
    fn hits(&self, f: usize) -> usize {
        self.partners[f].len()
    }

    /// Updates the face boxes, their grid and the intersecting pairs after vertex `v` moved:
    /// only its faces changed, and two of them share `v`, so never count as a pair.
    fn update_intersections(&mut self, v: u32) {
        for &f in &self.incident[v as usize] {
            let fresh = padded_bounds(
                corners(&self.positions, &self.triangles[f as usize]),
                self.tolerance,
            );
            self.grid.update(f, self.boxes[f as usize], fresh);
            self.boxes[f as usize] = fresh;
        }
        for &f in &self.incident[v as usize] {
            for g in std::mem::take(&mut self.partners[f as usize]) {
                self.partners[g as usize].retain(|&x| x != f);
            }
        }
        for &f in &self.incident[v as usize] {
            let t = self.triangles[f as usize];
            let own = corners(&self.positions, &t);
            let mut found = Vec::new();
            self.grid
                .for_each_overlapping(&self.boxes, padded_bounds(own, self.tolerance), |g| {
                    let u = self.triangles[g as usize];
                    if !share_vertex(t, u)
                        && faces_meet(own, corners(&self.positions, &u), self.tolerance)
                    {
                        found.push(g);
                    }
                });
            for &g in &found {
                self.partners[g as usize].push(f);
            }
            self.partners[f as usize] = found;
        }
    }

    fn is_fold(&self, f: usize) -> bool {
        self.faces[f].is_fold()
    }

    /// The patch corner of vertex `v`, at `moved` if it is the vertex that moves.
    fn corner(&self, v: u32, moved: Option<(u32, &Candidate)>) -> PatchCorner {
        let (position, sphere_point, skin_face) = match moved {
            Some((m, c)) if m == v => (c.position, c.sphere_point, c.face),
            _ => (
                self.positions[v as usize],
                self.sphere_points[v as usize],
                self.origins[v as usize].face,
            ),
        };
        PatchCorner {
            vertex: v,
            ray_origin: self.initial[v as usize].ray_origin,
            position,
            sphere_point,
            skin_face,
        }
    }

    /// The faces that are folds ([`FaceTerms::is_fold`]), ascending.
    fn folded_faces(&self) -> Vec<u32> {
        (0..self.faces.len() as u32)
            .filter(|&f| self.is_fold(f as usize))
            .collect()
    }

    fn problems(&self) -> Problems {
        Problems {
            sphere_folds: self.faces.iter().filter(|f| f.is_fold()).count(),
            intersecting_pairs: self.partners.iter().map(Vec::len).sum::<usize>() / 2,
            degenerate_faces: self
                .faces
                .iter()
                .filter(|f| f.area < self.degenerate_below)
                .count(),
        }
    }

    /// Sum of the absolute patch areas minus 4 pi; 0 without a sphere map.
    fn area_excess(&self) -> f64 {
        if self.patches.is_none() {
            return 0.0;
        }
        let total: f64 = self
            .faces
            .iter()
            .filter_map(|f| f.patch_area)
            .map(f64::abs)
            .sum();
        total - 4.0 * std::f64::consts::PI
    }

    /// The sphere point of the skin point at `barycentric` in `face`; the origin without a
    /// sphere map, where no patch reads it.
    fn sphere_point(&self, face: u32, barycentric: [f64; 3]) -> DVec3 {
        self.patches
            .map_or(DVec3::ZERO, |p| p.sphere.map(face, barycentric))
    }

    fn ray_term(&self) -> f64 {
        self.ray_terms.iter().sum()
    }

    /// `v`'s ray term ([`Energy::ray_term`]) at `position`.
    fn ray_term_at(&self, v: usize, position: DVec3) -> f64 {
        let origin = &self.initial[v];
        self.energy.ray_term(
            v,
            ray_deviation(origin.ray_origin, origin.ray_direction, position),
        )
    }

    fn total_energy(&self) -> f64 {
        self.score().energy
    }

    fn score(&self) -> Score {
        self.score_of(&self.score_parts())
    }

    /// The score of the cage whose [`Self::score_parts`] are `parts`.
    fn score_of(&self, parts: &Parts) -> Score {
        let (problems, sphere, rays, inverted) = *parts;
        Score::of(&problems, inverted, sphere + self.degeneracy + rays)
    }

    /// Whether face `f` intersects or touches another or is degenerate.
    fn has_solid_problem(&self, f: usize) -> bool {
        self.hits(f) > 0 || self.faces[f].area < self.degenerate_below
    }

    /// Vertices of faces with a problem (the paper's "intersection vertices"): faces that meet
    /// another or are degenerate, and with `folds` folded faces. With `rings` > 0, their
    /// neighbours `rings` edges away too: a problem its own vertices cannot undo may go once
    /// the vertices around it make room.
    fn labelled(&self, folds: bool, rings: usize) -> Vec<u32> {
        let has_problem = |f: usize| self.has_solid_problem(f) || (folds && self.is_fold(f));
        let mut flagged = vec![false; self.positions.len()];
        for (f, &t) in self.triangles.iter().enumerate() {
            if has_problem(f) {
                t.iter().for_each(|&v| flagged[v as usize] = true);
            }
        }
        for _ in 0..rings {
            let ring: Vec<u32> = (0..self.positions.len())
                .filter(|&v| flagged[v])
                .flat_map(|v| {
                    self.edges.of_vertex[v]
                        .iter()
                        .map(|&e| self.edges.ends[e as usize])
                })
                .flatten()
                .collect();
            ring.into_iter().for_each(|v| flagged[v as usize] = true);
        }
        (0..self.positions.len() as u32)
            .filter(|&v| flagged[v as usize])
            .collect()
    }

    /// The frame deflections of `v`'s ray are measured in: its original ray's direction and
    /// two directions across it, the first towards `v`'s first neighbour in its first face, so
    /// corresponding cages deflect corresponding rays alike.
    fn deflection_frame(&self, v: u32) -> Option<[DVec3; 3]> {
        let axis = self.initial[v as usize].ray_direction.normalize();
        let face = self.triangles[*self.incident[v as usize].first()? as usize];
        let k = face.iter().position(|&w| w == v)?;
        let towards =
            self.initial_positions[face[(k + 1) % 3] as usize] - self.initial_positions[v as usize];
        let u = (towards - axis * towards.dot(axis)).normalize_or(axis.any_orthonormal_vector());
        Some([axis, u, axis.cross(u)])
    }

    /// Where move `m` takes `v`. A deflected ray lands at the exit nearest to `v`'s current
    /// distance from the ray origin, so a vertex stays on its sheet of skin (a vertex on the
    /// face does not fall into the mouth behind it, one on the torso does not jump to an arm).
    fn candidate(&self, v: u32, m: Move) -> Option<Candidate> {
        match m {
            Move::Deflect { tilt, azimuth } => self.deflected(v, tilt, azimuth),
            Move::Toward(weight) => self.toward_neighbours(v, weight),
            Move::Back => self.back_on_its_ray(v),
            Move::PartWayBack(share) => self.part_way_back(v, share),
        }
    }

    /// `v` where the cage put it, if it has moved since.
    fn back_on_its_ray(&self, v: u32) -> Option<Candidate> {
        let i = v as usize;
        let origin = &self.initial[i];
        (self.positions[i] != self.initial_positions[i]).then(|| Candidate {
            position: self.initial_positions[i],
            sphere_point: self.sphere_point(origin.face, origin.barycentric),
            direction: origin.ray_direction,
            face: origin.face,
            barycentric: origin.barycentric,
        })
    }

    /// Where `v`'s ray, turned by `share` of the angle from its current to its original
    /// direction, leaves the skin nearest the blend of the two depths.
    fn part_way_back(&self, v: u32, share: f64) -> Option<Candidate> {
        let i = v as usize;
        if self.positions[i] == self.initial_positions[i] {
            return None;
        }
        let origin = &self.initial[i];
        let direction = self.origins[i]
            .ray_direction
            .lerp(origin.ray_direction, share)
            .try_normalize()?;
        let (depth_now, depth_then) = (
            self.positions[i].distance(origin.ray_origin),
            self.initial_positions[i].distance(origin.ray_origin),
        );
        self.exit_along(v, direction, depth_now + (depth_then - depth_now) * share)
    }

    /// Where the ray from `v`'s ray origin along `direction` leaves the skin, at the exit
    /// nearest to `depth` from the origin.
    fn exit_along(&self, v: u32, direction: DVec3, depth: f64) -> Option<Candidate> {
        let origin = self.initial[v as usize].ray_origin;
        let hit = self
            .skin
            .bvh()
            .exit_nearest_to_depth(origin, direction, depth)?;
        Some(Candidate {
            position: hit.point,
            sphere_point: self.sphere_point(hit.face, hit.barycentric),
            direction,
            face: hit.face,
            barycentric: hit.barycentric,
        })
    }

    /// The skin point nearest the blend by `weight` of `v`'s position and its neighbours'
    /// centroid, its ray taken from `v`'s original ray origin.
    fn toward_neighbours(&self, v: u32, weight: f64) -> Option<Candidate> {
        let edges = &self.edges.of_vertex[v as usize];
        let centroid = edges
            .iter()
            .map(|&e| {
                let [a, b] = self.edges.ends[e as usize];
                self.positions[if a == v { b } else { a } as usize]
            })
            .sum::<DVec3>()
            / edges.len().max(1) as f64;
        let here = self.positions[v as usize];
        let near = self.skin.bvh().closest_point(here.lerp(centroid, weight))?;
        let origin = &self.initial[v as usize];
        Some(Candidate {
            position: near.point,
            sphere_point: self.sphere_point(near.face, near.barycentric),
            direction: (near.point - origin.ray_origin).normalize_or(origin.ray_direction),
            face: near.face,
            barycentric: near.barycentric,
        })
    }

    /// Where `v`'s original ray, deflected by `tilt` towards `azimuth` in its
    /// [`Self::deflection_frame`], leaves the skin (see [`Self::candidate`]).
    fn deflected(&self, v: u32, tilt: f64, azimuth: f64) -> Option<Candidate> {
        let origin = &self.initial[v as usize];
        let [axis, u, w] = self.deflection_frame(v)?;
        let direction = axis * tilt.cos() + (u * azimuth.cos() + w * azimuth.sin()) * tilt.sin();
        let depth = self.positions[v as usize].distance(origin.ray_origin);
        self.exit_along(v, direction, depth)
    }

    fn score_parts(&self) -> Parts {
        let sphere: f64 = self
            .faces
            .iter()
            .enumerate()
            .map(|(f, t)| self.energy.sphere_term(f, *t))
            .sum();
        let inverted = self.faces.iter().map(FaceTerms::inverted_area).sum();
        (self.problems(), sphere, self.ray_term(), inverted)
    }

    /// The score if `v` moved to `c`: only its faces change.
    fn score_after(&self, v: u32, c: &Candidate, base: &Parts, moved: &MovedImages) -> Score {
        let problems = self.solid_after(v, c, base.0, usize::MAX).unwrap_or(base.0);
        self.score_with(v, c, base, problems, moved)
    }

    /// The sphere images of `v`'s edges with `v` at candidate `c` (none without a sphere map).
    fn moved_images(&self, v: u32, c: &Candidate) -> MovedImages {
        let Some(patches) = &self.patches else {
            return Vec::new();
        };
        self.edges.of_vertex[v as usize]
            .iter()
            .map(|&e| (e, self.image_of(patches, e, (v, c))))
            .collect()
    }

    /// `problems` with the 3D counts (intersecting pairs, degenerate faces) as they would be
    /// if `v` moved to `c`: only its faces change. `None` as soon as the count is sure to
    /// exceed `bound` (a candidate that cannot win needs no exact count).
    fn solid_after(
        &self,
        v: u32,
        c: &Candidate,
        mut problems: Problems,
        bound: usize,
    ) -> Option<Problems> {
        let incident = &self.incident[v as usize];
        let is_degenerate = |area: f64| area < self.degenerate_below;
        let removed: usize = incident
            .iter()
            .map(|&f| {
                self.hits(f as usize) + usize::from(is_degenerate(self.faces[f as usize].area))
            })
            .sum();
        // A lower bound on the count after the move while the new counts of its faces are added.
        let mut lowest =
            (problems.intersecting_pairs + problems.degenerate_faces).saturating_sub(removed);
        for &f in incident {
            let t = self.triangles[f as usize];
            let corners_now = t.map(|w| {
                if w == v {
                    c.position
                } else {
                    self.positions[w as usize]
                }
            });
            let (was, now) = (
                is_degenerate(self.faces[f as usize].area),
                is_degenerate(triangle_area(corners_now)),
            );
            problems.degenerate_faces =
                problems.degenerate_faces + usize::from(now) - usize::from(was);
            let hits = self.hits_of(f as usize, corners_now);
            problems.intersecting_pairs =
                problems.intersecting_pairs + hits - self.hits(f as usize);
            lowest += hits + usize::from(now);
            if lowest > bound {
                return None;
            }
        }
        Some(problems)
    }

    /// The score if `v` moved to `c`, given the 3D counts after the move from [`Self::solid_after`].
    fn score_with(
        &self,
        v: u32,
        c: &Candidate,
        base: &Parts,
        mut problems: Problems,
        moved: &MovedImages,
    ) -> Score {
        let (mut sphere, mut rays, mut inverted) = (base.1, base.2, base.3);
        let mut degeneracy = self.degeneracy;
        let image = |e: u32| {
            moved
                .iter()
                .find(|m| m.0 == e)
                .map_or(self.edge_images[e as usize].as_slice(), |m| m.1.as_slice())
        };
        for &f in &self.incident[v as usize] {
            let old = self.faces[f as usize];
            let new = self.terms_of(f as usize, Some((v, c)), image);
            sphere +=
                self.energy.sphere_term(f as usize, new) - self.energy.sphere_term(f as usize, old);
            inverted += new.inverted_area() - old.inverted_area();
            degeneracy += self
                .energy
                .degeneracy_change(f as usize, old.area, new.area);
            problems.sphere_folds =
                problems.sphere_folds + usize::from(new.is_fold()) - usize::from(old.is_fold());
        }
        rays += self.ray_term_at(v as usize, c.position)
            - self.ray_term_at(v as usize, self.positions[v as usize]);
        Score::of(&problems, inverted, sphere + degeneracy + rays)
    }

    /// Faces sharing no vertex with face `f` that intersect it when its corners are `own`.
    /// Faces of the moving vertex are looked up by their current boxes, which is exact for
    /// them: they share the vertex with `f` and are skipped anyway.
    fn hits_of(&self, f: usize, own: [DVec3; 3]) -> usize {
        let t = self.triangles[f];
        let mut hits = 0;
        self.grid
            .for_each_overlapping(&self.boxes, padded_bounds(own, self.tolerance), |g| {
                let u = self.triangles[g as usize];
                if !share_vertex(t, u)
                    && faces_meet(own, corners(&self.positions, &u), self.tolerance)
                {
                    hits += 1;
                }
            });
        hits
    }

    /// The sphere image of edge `e` with `moved`'s vertex at its candidate position.
    fn image_of(&self, patches: &Patches, e: u32, moved: (u32, &Candidate)) -> Vec<DVec3> {
        let [a, b] = self.edges.ends[e as usize];
        patches.edge_image(self.corner(a, Some(moved)), self.corner(b, Some(moved)))
    }

    /// The terms of face `f` with `moved`'s vertex at its candidate position and the edge
    /// images that `image` gives.
    fn terms_of<'i>(
        &self,
        f: usize,
        moved: Option<(u32, &Candidate)>,
        image: impl Fn(u32) -> &'i [DVec3],
    ) -> FaceTerms {
        face_terms(
            self.skin,
            self.patches.as_ref(),
            self.triangles[f].map(|w| self.corner(w, moved)),
            self.edges.of_face[f].map(image),
        )
    }

    /// Moves `v` to `c`; `moved` are its edges' images there ([`Self::moved_images`]).
    fn apply(&mut self, v: u32, c: Candidate, moved: MovedImages) {
        let i = v as usize;
        self.positions[i] = c.position;
        self.ray_terms[i] = self.ray_term_at(i, c.position);
        self.sphere_points[i] = c.sphere_point;
        self.origins[i].ray_direction = c.direction;
        self.origins[i].face = c.face;
        self.origins[i].barycentric = c.barycentric;
        for (e, image) in moved {
            self.edge_images[e as usize] = image;
        }
        for &f in &self.incident[i] {
            let old = self.faces[f as usize];
            let new = self.terms_of(f as usize, None, |e| {
                self.edge_images[e as usize].as_slice()
            });
            self.degeneracy += self
                .energy
                .degeneracy_change(f as usize, old.area, new.area);
            self.faces[f as usize] = new;
        }
        self.update_intersections(v);
    }
}

/// The terms of a face with corners `corners` and edge images `edge_images` on `skin`; no
/// patch area without `patches`, and then whether the face turns against the skin instead.
fn face_terms(
    skin: &Mesh,
    patches: Option<&Patches>,
    corners: [PatchCorner; 3],
    edge_images: [&[DVec3]; 3],
) -> FaceTerms {
    FaceTerms {
        patch_area: patches.map(|p| p.area_within(corners, edge_images)),
        skin_cosine: patches.is_none().then(|| cosine_to_skin(skin, corners)),
        area: triangle_area(corners.map(|c| c.position)),
    }
}
