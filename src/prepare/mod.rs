//! Skin and rig preparation: the stage between a character as a DCC or game engine exports
//! it and the closed, welded, one-piece surface the cage is built on.
//!
//! [`prepare_skin`] runs, in order:
//! 1. [`weld`]: vertices within `weld_tolerance` x the bounding-box diagonal become one;
//! 2. [`degenerate`]: repeated corners merge, faces without area are dropped;
//! 3. [`manifold`]: non-manifold edges and vertices are split into manifold fans;
//! 4. [`orientation`]: faces are flipped to agree with their neighbours;
//! 5. [`holes`]: every boundary loop is closed with a cap that exists only inside cagecast;
//! 6. [`parts`]: of the pieces, the one enclosing the cage skeleton's joints is the body,
//!    the others (eyeballs, eyelashes, teeth) are set aside;
//! 7. the body is validated and triangulated by [`Mesh::from_polygons`] (turned outward when
//!    it points inward), and caps that cross the surface are refused.
//!
//! [`joints::prepare_joints`] then moves cage-skeleton joints that lie just outside the
//! prepared skin inside it. The [`PrepareReport`] lists every change with counts and example
//! indices in the caller's numbering, and maps vertices both ways. With
//! [`PrepareOptions::strict`] nothing is changed: the input must pass today's checks.
//! What cannot be fixed is reported all at once ([`PrepareError`], up to `max_problems`).
//!
//! Known limits: a cap is a fan from its loop's centroid, so a strongly non-convex loop may
//! give a cap that crosses the surface (refused, not fixed); a piece that is set aside is
//! not checked for problems of its own.

pub mod degenerate;
pub mod holes;
pub mod joints;
pub mod manifold;
pub mod orientation;
pub mod parts;
mod report;
pub mod weld;

use joints::MAX_JOINT_FIX;
pub use joints::{prepare_joints, MovedJoint};
pub use report::{Change, ClosedHole, PrepareReport, SetAsidePart};

use crate::mesh::{degenerate_area, face_problems, position_problems, Mesh, MeshError};
use degenerate::Polygons;
use glam::DVec3;
use parts::BodyChoice;

/// Preparation settings. `Default`: weld within 1e-6 of the diagonal, fix what can be fixed,
/// list up to 20 problems.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrepareOptions {
    /// Weld distance as a fraction of the bounding-box diagonal; 0 ..= 0.01.
    pub weld_tolerance: f64,
    /// Refuse anything today's strict checks refuse instead of fixing it.
    pub strict: bool,
    /// How many problems an error lists at most; >= 1.
    pub max_problems: usize,
}

impl Default for PrepareOptions {
    fn default() -> Self {
        PrepareOptions {
            weld_tolerance: 1e-6,
            strict: false,
            max_problems: 20,
        }
    }
}

impl PrepareOptions {
    pub fn validate(&self) -> Result<(), crate::Error> {
        if !(0.0..=0.01).contains(&self.weld_tolerance) || self.max_problems == 0 {
            return Err(crate::Error::Argument(format!(
                "preparation options: weld tolerance {} must be within 0..=0.01 of the diagonal and max_problems ({}) at least 1",
                self.weld_tolerance, self.max_problems
            )));
        }
        Ok(())
    }
}

/// A named range of input faces (an OBJ object or group, a glTF mesh), used to name parts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FaceGroup {
    pub name: String,
    pub faces: std::ops::Range<usize>,
}

impl FaceGroup {
    /// One group per object of a polygon mesh read from a file (an OBJ `o`/`g`, a glTF
    /// primitive).
    pub fn of_objects(polygons: &crate::io::obj::PolygonMesh) -> Vec<FaceGroup> {
        polygons
            .objects
            .iter()
            .map(|o| FaceGroup {
                name: o.name.clone(),
                faces: o.first_face..o.first_face + o.face_count,
            })
            .collect()
    }
}

/// A character's skin as it came in: positions, per-face corner counts, flat corner indices
/// (as for [`Mesh::from_polygons`]) and optional named face groups.
#[derive(Debug, Clone, Copy)]
pub struct SkinPolygons<'a> {
    pub positions: &'a [DVec3],
    pub face_counts: &'a [u32],
    pub face_indices: &'a [u32],
    pub groups: &'a [FaceGroup],
}

/// The prepared skin and what was changed to get it.
#[derive(Debug, Clone)]
pub struct PreparedSkin {
    pub mesh: Mesh,
    pub report: PrepareReport,
}

/// One thing preparation cannot fix. Indices are the caller's (0-based).
#[derive(Debug, Clone, PartialEq)]
pub enum PrepareProblem {
    /// The input's arrays or the prepared surface fail a mesh check.
    Mesh(MeshError),
    /// A piece cannot be oriented (a Moebius band); one of its faces.
    NonOrientable { face: u32 },
    /// Two boundary loops meet at this vertex.
    PinchedBoundary { vertex: u32 },
    /// No piece of the skin encloses a joint of the cage skeleton.
    NoBody { pieces: usize },
    /// Several pieces each enclose some of the cage skeleton's joints.
    SeveralBodies { parts: Vec<(String, usize)> },
    /// The cap of the hole at this vertex would cross the surface.
    CapCrossesSurface { vertex: u32 },
    /// A cage-skeleton joint is farther outside the skin than preparation moves joints.
    JointOutside {
        joint: String,
        distance: f64,
        percent: f64,
    },
}

impl std::fmt::Display for PrepareProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PrepareProblem::Mesh(e) => e.fmt(f),
            PrepareProblem::NonOrientable { face } => write!(
                f,
                "the piece of the skin with face {face} cannot be oriented (it is one-sided, like a Moebius band)"
            ),
            PrepareProblem::PinchedBoundary { vertex } => write!(
                f,
                "two holes meet at vertex {vertex}; their boundaries cannot be closed separately"
            ),
            PrepareProblem::NoBody { pieces } => write!(
                f,
                "none of the skin's {pieces} pieces encloses the cage skeleton's joints; the skin must surround the skeleton"
            ),
            PrepareProblem::SeveralBodies { parts } => {
                let list: Vec<String> =
                    parts.iter().map(|(name, n)| format!("{name} ({n} joints)")).collect();
                write!(
                    f,
                    "the skin is in several pieces that each enclose part of the cage skeleton: {}; the body must be one piece",
                    list.join(", ")
                )
            }
            PrepareProblem::CapCrossesSurface { vertex } => write!(
                f,
                "the hole at vertex {vertex} cannot be closed: a cap across it would cross the skin; close it in the modelling tool"
            ),
            PrepareProblem::JointOutside { joint, distance, percent } => write!(
                f,
                "joint {joint} of the cage skeleton lies {distance:.4} ({percent:.2}% of the diagonal) outside the skin; preparation moves joints up to {:.0}% outside",
                100.0 * MAX_JOINT_FIX
            ),
        }
    }
}

/// Everything found that preparation cannot fix (up to the options' limit).
#[derive(Debug, Clone, PartialEq)]
pub struct PrepareError {
    pub problems: Vec<PrepareProblem>,
    /// Problems found beyond the limit and left out.
    pub more: usize,
}

impl PrepareError {
    fn new(mut problems: Vec<PrepareProblem>, limit: usize) -> PrepareError {
        let more = problems.len().saturating_sub(limit);
        problems.truncate(limit);
        PrepareError { problems, more }
    }
}

impl std::fmt::Display for PrepareError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.problems[..] {
            [only] if self.more == 0 => only.fmt(f),
            problems => {
                write!(f, "{} problems", problems.len() + self.more)?;
                for (k, p) in problems.iter().enumerate() {
                    write!(f, "; {}) {p}", k + 1)?;
                }
                if self.more > 0 {
                    write!(f, "; and {} more", self.more)?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for PrepareError {}

impl From<MeshError> for PrepareError {
    fn from(e: MeshError) -> Self {
        PrepareError {
            problems: vec![PrepareProblem::Mesh(e)],
            more: 0,
        }
    }
}

/// A character ready for the cage build: its prepared skin and its rig with the joints that
/// were just outside the skin moved inside.
#[derive(Debug, Clone)]
pub struct PreparedCharacter {
    pub skin: PreparedSkin,
    pub rig: crate::skeleton::Skeleton,
    pub moved_joints: Vec<MovedJoint>,
}

/// Prepares a skin around the cage skeleton of `rig` for `end_joints`, then the rig
/// ([`prepare_joints`]). With `options.strict` the skin must pass the strict checks and the
/// rig is left as it is (a joint outside the skin is then refused by the cage build).
pub fn prepare_character(
    skin: SkinPolygons,
    rig: &crate::skeleton::Skeleton,
    end_joints: &[usize],
    options: &PrepareOptions,
) -> Result<PreparedCharacter, crate::Error> {
    let cage_skeleton = crate::skeleton::CageSkeleton::new(rig, end_joints)?;
    let joints: Vec<DVec3> = (0..cage_skeleton.len())
        .map(|n| cage_skeleton.position(n))
        .collect();
    let skin = prepare_skin(skin, &joints, options)?;
    if options.strict {
        return Ok(PreparedCharacter {
            skin,
            rig: rig.clone(),
            moved_joints: Vec::new(),
        });
    }
    let (rig, moved_joints) = prepare_joints(&skin.mesh, rig, end_joints, options.max_problems)?;
    Ok(PreparedCharacter {
        skin,
        rig,
        moved_joints,
    })
}

/// Prepares a skin; `joints` are the points the body must enclose (the cage skeleton's
/// joint positions; empty: the piece with the largest volume is the body).
pub fn prepare_skin(
    skin: SkinPolygons,
    joints: &[DVec3],
    options: &PrepareOptions,
) -> Result<PreparedSkin, crate::Error> {
    options.validate()?;
    if options.strict {
        return Ok(strict(skin)?);
    }
    Ok(Preparation::run(skin, joints, options.weld_tolerance)
        .map_err(|problems| PrepareError::new(problems, options.max_problems))?)
}

fn strict(skin: SkinPolygons) -> Result<PreparedSkin, MeshError> {
    let mesh = Mesh::from_polygons(skin.positions, skin.face_counts, skin.face_indices)?;
    let n = skin.positions.len() as u32;
    let report = PrepareReport {
        strict: true,
        input_vertices: skin.positions.len(),
        input_faces: skin.face_counts.len(),
        turned_outward: mesh.was_turned_outward(),
        vertex_source: (0..n).collect(),
        vertex_target: (0..n).collect(),
        polygon_source: (0..skin.face_counts.len() as u32).collect(),
        first_cap_polygon: skin.face_counts.len(),
        ..PrepareReport::default()
    };
    Ok(PreparedSkin { mesh, report })
}

/// The working state of one [`prepare_skin`] call.
struct Preparation<'a> {
    skin: SkinPolygons<'a>,
    report: PrepareReport,
    /// Input vertices, then copies made by the manifold split, then cap centres.
    positions: Vec<DVec3>,
    /// The input vertex each entry of `positions` stands for (`u32::MAX` for cap centres).
    origin: Vec<u32>,
    /// The vertex each input vertex is welded to.
    welded: Vec<u32>,
}

impl<'a> Preparation<'a> {
    fn run(
        skin: SkinPolygons<'a>,
        joints: &[DVec3],
        weld_tolerance: f64,
    ) -> Result<PreparedSkin, Vec<PrepareProblem>> {
        check_input(skin)?;
        let mut work = Preparation {
            skin,
            report: PrepareReport {
                input_vertices: skin.positions.len(),
                input_faces: skin.face_counts.len(),
                ..PrepareReport::default()
            },
            positions: skin.positions.to_vec(),
            origin: (0..skin.positions.len() as u32).collect(),
            welded: Vec::new(),
        };
        let polygons = work.weld_and_clean(weld_tolerance)?;
        let (polygons, component, component_count, boundary) = work.make_manifold(polygons)?;
        let (polygons, component, caps) = work.close_holes(polygons, component, &boundary)?;
        let body = work.choose_body(&polygons, &component, component_count, joints)?;
        work.set_aside(&polygons, &component, component_count, body);
        work.finish(&polygons, &component, body, &caps)
    }

    /// Welds coinciding vertices and drops the faces that leaves (or came) degenerate.
    fn weld_and_clean(&mut self, weld_tolerance: f64) -> Result<Polygons, Vec<PrepareProblem>> {
        let skin = self.skin;
        let mut used = vec![false; skin.positions.len()];
        skin.face_indices
            .iter()
            .for_each(|&v| used[v as usize] = true);
        let (lo, hi) = crate::mesh::bounds(
            skin.face_indices
                .iter()
                .map(|&v| skin.positions[v as usize]),
        );
        self.report.weld_distance = weld_tolerance * (hi - lo).length();
        let finite: Vec<bool> = skin.positions.iter().map(|p| p.is_finite()).collect();
        let map = weld::weld_map(skin.positions, &finite, self.report.weld_distance);
        self.report.welded_vertices =
            Change::of((0..map.len() as u32).filter(|&v| used[v as usize] && map[v as usize] != v));
        let min_area = degenerate_area(skin.positions, skin.face_indices);
        let (polygons, dropped) = degenerate::drop_degenerate_faces(
            skin.positions,
            skin.face_counts,
            skin.face_indices,
            &map,
            min_area,
        );
        self.report.degenerate_faces = Change::of(dropped);
        self.welded = map;
        if polygons.is_empty() {
            return Err(vec![PrepareProblem::Mesh(MeshError::Empty)]);
        }
        Ok(polygons)
    }

    /// Splits non-manifold edges and vertices, then orients each piece consistently. Returns
    /// the polygons, the piece of each, the number of pieces and the boundary edges as the
    /// oriented polygons run them.
    #[allow(clippy::type_complexity)]
    fn make_manifold(
        &mut self,
        polygons: Polygons,
    ) -> Result<(Polygons, Vec<u32>, usize, Vec<(u32, u32, u32)>), Vec<PrepareProblem>> {
        let split = manifold::split_non_manifold(&self.positions, polygons);
        self.report.non_manifold_edges = Change::of(split.non_manifold_edges.iter().copied());
        let mut copied: Vec<u32> = split.copies.clone();
        copied.sort_unstable();
        copied.dedup();
        self.report.split_vertices = Change::of(copied);
        for &v in &split.copies {
            self.positions.push(self.skin.positions[v as usize]);
            self.origin.push(v);
        }
        let orientation = orientation::orient(split.polygons.len(), &split.glue);
        let mut polygons = split.polygons;
        if !orientation.non_orientable.is_empty() {
            return Err(orientation
                .non_orientable
                .iter()
                .map(|&p| PrepareProblem::NonOrientable {
                    face: polygons.source[p as usize],
                })
                .collect());
        }
        let offsets = polygons.offsets();
        for (p, _) in orientation.flip.iter().enumerate().filter(|(_, &f)| f) {
            polygons.indices[offsets[p] + 1..offsets[p + 1]].reverse();
        }
        self.report.flipped_faces = Change::of(
            (0..polygons.len())
                .filter(|&p| orientation.flip[p])
                .map(|p| polygons.source[p]),
        );
        let boundary = split
            .boundary
            .iter()
            .map(|&(a, b, p)| match orientation.flip[p as usize] {
                true => (b, a, p),
                false => (a, b, p),
            })
            .collect();
        Ok((
            polygons,
            orientation.component,
            orientation.component_count,
            boundary,
        ))
    }

    fn close_holes(
        &mut self,
        mut polygons: Polygons,
        mut component: Vec<u32>,
        boundary: &[(u32, u32, u32)],
    ) -> Result<(Polygons, Vec<u32>, Vec<holes::Cap>), Vec<PrepareProblem>> {
        let caps = holes::close_holes(&mut self.positions, &mut polygons, &mut component, boundary)
            .map_err(|pinched| {
                pinched
                    .iter()
                    .map(|p| PrepareProblem::PinchedBoundary {
                        vertex: self.origin[p.vertex as usize],
                    })
                    .collect::<Vec<_>>()
            })?;
        self.origin.resize(self.positions.len(), u32::MAX);
        Ok((polygons, component, caps))
    }

    fn choose_body(
        &self,
        polygons: &Polygons,
        component: &[u32],
        component_count: usize,
        joints: &[DVec3],
    ) -> Result<u32, Vec<PrepareProblem>> {
        if component_count == 1 {
            return Ok(0);
        }
        let (triangles, triangle_component) = fan_triangles(polygons, component);
        match parts::choose_body(
            &self.positions,
            &triangles,
            &triangle_component,
            component_count,
            joints,
        ) {
            BodyChoice::Body(c) => Ok(c),
            BodyChoice::NoBody => Err(vec![PrepareProblem::NoBody {
                pieces: component_count,
            }]),
            BodyChoice::Several(holders) => Err(vec![PrepareProblem::SeveralBodies {
                parts: holders
                    .iter()
                    .map(|&(c, n)| (self.part_name(polygons, component, c), n))
                    .collect(),
            }]),
        }
    }

    fn set_aside(&mut self, polygons: &Polygons, component: &[u32], count: usize, body: u32) {
        let offsets = polygons.offsets();
        for c in (0..count as u32).filter(|&c| c != body) {
            let faces: Vec<usize> = (0..polygons.len())
                .filter(|&p| component[p] == c && polygons.source[p] != u32::MAX)
                .collect();
            let mut vertices: Vec<u32> = faces
                .iter()
                .flat_map(|&p| polygons.indices[offsets[p]..offsets[p + 1]].iter().copied())
                .collect();
            vertices.sort_unstable();
            vertices.dedup();
            self.report.set_aside.push(SetAsidePart {
                name: self.part_name(polygons, component, c),
                faces: faces.len(),
                vertices: vertices.len(),
                example_face: faces.first().map_or(0, |&p| polygons.source[p]),
            });
        }
    }

    /// The names of the groups a piece's faces belong to, or its face range.
    fn part_name(&self, polygons: &Polygons, component: &[u32], c: u32) -> String {
        let faces: Vec<usize> = (0..polygons.len())
            .filter(|&p| component[p] == c && polygons.source[p] != u32::MAX)
            .map(|p| polygons.source[p] as usize)
            .collect();
        let mut names: Vec<&str> = Vec::new();
        for &f in &faces {
            if let Some(g) = self.skin.groups.iter().find(|g| g.faces.contains(&f)) {
                if !names.contains(&g.name.as_str()) {
                    names.push(&g.name);
                }
            }
        }
        match (names.is_empty(), faces.first(), faces.last()) {
            (false, _, _) => names.join(" + "),
            (true, Some(first), Some(last)) => format!("faces {first}..={last}"),
            _ => "an empty piece".into(),
        }
    }

    /// Keeps the body, renumbers its vertices in input order, builds and checks the mesh.
    fn finish(
        mut self,
        polygons: &Polygons,
        component: &[u32],
        body: u32,
        caps: &[holes::Cap],
    ) -> Result<PreparedSkin, Vec<PrepareProblem>> {
        let offsets = polygons.offsets();
        let kept: Vec<usize> = (0..polygons.len())
            .filter(|&p| component[p] == body)
            .collect();
        let mut renumber = vec![u32::MAX; self.positions.len()];
        kept.iter()
            .flat_map(|&p| polygons.indices[offsets[p]..offsets[p + 1]].iter())
            .for_each(|&v| renumber[v as usize] = 0);
        let mut positions = Vec::new();
        for (v, slot) in renumber.iter_mut().enumerate() {
            if *slot == 0 {
                *slot = positions.len() as u32;
                positions.push(self.positions[v]);
                self.report.vertex_source.push(self.origin[v]);
            }
        }
        let mut counts = Vec::with_capacity(kept.len());
        let mut indices = Vec::with_capacity(kept.len() * 4);
        for &p in &kept {
            counts.push(polygons.counts[p]);
            indices.extend(
                polygons.indices[offsets[p]..offsets[p + 1]]
                    .iter()
                    .map(|&v| renumber[v as usize]),
            );
            self.report.polygon_source.push(polygons.source[p]);
        }
        self.report.first_cap_polygon = self
            .report
            .polygon_source
            .iter()
            .position(|&s| s == u32::MAX)
            .unwrap_or(kept.len());
        self.report.vertex_target = vec![u32::MAX; self.skin.positions.len()];
        self.map_input_vertices(&renumber);
        let mesh = Mesh::from_polygons(&positions, &counts, &indices)
            .map_err(|e| vec![PrepareProblem::Mesh(self.input_numbering(e))])?;
        self.report.turned_outward = mesh.was_turned_outward();
        self.check_caps(&mesh, caps, body)?;
        Ok(PreparedSkin {
            mesh,
            report: self.report,
        })
    }

    /// Each input vertex goes where its weld representative went (unused vertices weld to
    /// themselves and were not kept).
    fn map_input_vertices(&mut self, renumber: &[u32]) {
        for (target, &welded) in self.report.vertex_target.iter_mut().zip(&self.welded) {
            *target = renumber[welded as usize];
        }
    }

    fn check_caps(
        &mut self,
        mesh: &Mesh,
        caps: &[holes::Cap],
        body: u32,
    ) -> Result<(), Vec<PrepareProblem>> {
        let body_caps: Vec<&holes::Cap> = caps.iter().filter(|c| c.component == body).collect();
        let first_cap = self.report.first_cap_polygon;
        let crossings = holes::crossing_caps(mesh.positions(), mesh.triangles(), |t| {
            mesh.triangle_polygon()[t] as usize >= first_cap
        });
        let mut problems: Vec<PrepareProblem> = Vec::new();
        let mut polygon = first_cap;
        for cap in &body_caps {
            self.report.holes_closed.push(ClosedHole {
                boundary_vertices: cap.boundary.len(),
                example_vertex: self.origin[cap.boundary[0] as usize],
                cap_triangles: cap.polygons.len(),
            });
            let range = polygon..polygon + cap.polygons.len();
            polygon = range.end;
            let crosses = crossings
                .iter()
                .any(|[t, _]| range.contains(&(mesh.triangle_polygon()[*t as usize] as usize)));
            if crosses {
                problems.push(PrepareProblem::CapCrossesSurface {
                    vertex: self.origin[cap.boundary[0] as usize],
                });
            }
        }
        if !problems.is_empty() {
            return Err(problems);
        }
        Ok(())
    }

    /// A mesh error about the prepared mesh, renumbered to the caller's vertices.
    fn input_numbering(&self, e: MeshError) -> MeshError {
        let v = |i: u32| {
            self.report
                .vertex_source
                .get(i as usize)
                .copied()
                .unwrap_or(i)
        };
        match e {
            MeshError::NonManifoldEdge { edge, faces } => MeshError::NonManifoldEdge {
                edge: edge.map(v),
                faces,
            },
            MeshError::InconsistentOrientation { edge } => {
                MeshError::InconsistentOrientation { edge: edge.map(v) }
            }
            MeshError::Open {
                boundary_loops,
                boundary_edges,
                example_edge,
            } => MeshError::Open {
                boundary_loops,
                boundary_edges,
                example_edge: example_edge.map(v),
            },
            e => e,
        }
    }
}

/// Every problem of the input arrays (indices, corner counts, non-finite vertices).
fn check_input(skin: SkinPolygons) -> Result<(), Vec<PrepareProblem>> {
    let limit = usize::MAX;
    let faces = face_problems(
        skin.positions.len(),
        skin.face_counts,
        skin.face_indices,
        limit,
    );
    let problems: Vec<MeshError> = if faces.is_empty() {
        position_problems(skin.positions, skin.face_indices, limit)
    } else {
        faces
    };
    if problems.is_empty() {
        Ok(())
    } else {
        Err(problems.into_iter().map(PrepareProblem::Mesh).collect())
    }
}

/// Fan triangles of every polygon and the piece of each.
fn fan_triangles(polygons: &Polygons, component: &[u32]) -> (Vec<[u32; 3]>, Vec<u32>) {
    let offsets = polygons.offsets();
    let mut triangles = Vec::with_capacity(polygons.indices.len());
    let mut triangle_component = Vec::with_capacity(polygons.indices.len());
    for p in 0..polygons.len() {
        let c = &polygons.indices[offsets[p]..offsets[p + 1]];
        for i in 1..c.len() - 1 {
            triangles.push([c[0], c[i], c[i + 1]]);
            triangle_component.push(component[p]);
        }
    }
    (triangles, triangle_component)
}

#[cfg(test)]
mod tests;
