//! What preparation changed, with counts and example element indices in the caller's
//! numbering (0-based), and the maps between the caller's vertices and the prepared skin's.

use crate::mesh::Mesh;
use serde::Serialize;

/// How many examples each change lists.
const EXAMPLES: usize = 8;

/// One kind of change: how many elements it touched and the first few of them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Change<T> {
    pub count: usize,
    pub examples: Vec<T>,
}

impl<T> Default for Change<T> {
    fn default() -> Self {
        Change {
            count: 0,
            examples: Vec::new(),
        }
    }
}

impl<T> Change<T> {
    pub fn of(items: impl IntoIterator<Item = T>) -> Change<T> {
        let mut change = Change::default();
        for item in items {
            if change.examples.len() < EXAMPLES {
                change.examples.push(item);
            }
            change.count += 1;
        }
        change
    }
}

/// A piece of the input set aside because it does not enclose the cage skeleton.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SetAsidePart {
    /// The OBJ objects/groups (or glTF meshes) its faces belong to, or its face range.
    pub name: String,
    pub faces: usize,
    pub vertices: usize,
    pub example_face: u32,
}

/// A boundary loop closed with a cap that exists only inside cagecast.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClosedHole {
    pub boundary_vertices: usize,
    /// A vertex of the loop, in the caller's numbering.
    pub example_vertex: u32,
    pub cap_triangles: usize,
}

/// Everything preparation changed; see the module documentation of [`crate::prepare`].
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct PrepareReport {
    /// The strict checks ran instead of preparation: nothing was changed.
    pub strict: bool,
    pub input_vertices: usize,
    pub input_faces: usize,
    /// The weld tolerance in the mesh's units.
    pub weld_distance: f64,
    /// Input vertices welded into another (lower-numbered) vertex.
    pub welded_vertices: Change<u32>,
    /// Input faces dropped as degenerate.
    pub degenerate_faces: Change<u32>,
    /// Edges (input vertex pairs) shared by more than two faces, split into manifold sheets.
    pub non_manifold_edges: Change<[u32; 2]>,
    /// Input vertices copied because several fans met at them.
    pub split_vertices: Change<u32>,
    /// Input faces flipped to agree with their neighbours.
    pub flipped_faces: Change<u32>,
    /// Every face was reversed at the end because the surface pointed inward.
    pub turned_outward: bool,
    pub set_aside: Vec<SetAsidePart>,
    pub holes_closed: Vec<ClosedHole>,
    /// For every prepared vertex, the caller's vertex it stands for (`u32::MAX` for the
    /// centre of a cap).
    #[serde(skip)]
    pub vertex_source: Vec<u32>,
    /// For every caller's vertex, the prepared vertex it became (`u32::MAX` when it is in a
    /// set-aside part, in a dropped face only, or in no face).
    #[serde(skip)]
    pub vertex_target: Vec<u32>,
    /// For every prepared polygon, the caller's face it came from (`u32::MAX` for caps).
    #[serde(skip)]
    pub polygon_source: Vec<u32>,
    /// Prepared polygons from this index on are caps.
    pub first_cap_polygon: usize,
}

impl PrepareReport {
    /// True when preparation left the input as it was.
    pub fn is_unchanged(&self) -> bool {
        self.welded_vertices.count == 0
            && self.degenerate_faces.count == 0
            && self.non_manifold_edges.count == 0
            && self.split_vertices.count == 0
            && self.flipped_faces.count == 0
            && !self.turned_outward
            && self.set_aside.is_empty()
            && self.holes_closed.is_empty()
    }

    /// Whether triangle `t` of the prepared `mesh` belongs to a cap.
    pub fn is_cap_triangle(&self, mesh: &Mesh, t: u32) -> bool {
        mesh.triangle_polygon()[t as usize] as usize >= self.first_cap_polygon
    }

    /// How many of the skin triangles `faces` (e.g. those the cage's rays landed on) are caps.
    pub fn count_on_caps(&self, mesh: &Mesh, faces: impl IntoIterator<Item = u32>) -> usize {
        faces
            .into_iter()
            .filter(|&t| self.is_cap_triangle(mesh, t))
            .count()
    }

    /// One line per change, for a terminal.
    pub fn summary(&self) -> Vec<String> {
        let mut lines = Vec::new();
        let mut line = |count: usize, what: &str, examples: String| {
            if count > 0 {
                lines.push(format!("{count} {what} (e.g. {examples})"));
            }
        };
        let list = |v: &[u32]| v.iter().map(u32::to_string).collect::<Vec<_>>().join(", ");
        line(
            self.welded_vertices.count,
            "vertices welded",
            format!("vertex {}", list(&self.welded_vertices.examples)),
        );
        line(
            self.degenerate_faces.count,
            "degenerate faces dropped",
            format!("face {}", list(&self.degenerate_faces.examples)),
        );
        let edges: Vec<String> = self
            .non_manifold_edges
            .examples
            .iter()
            .map(|[a, b]| format!("{a}-{b}"))
            .collect();
        line(
            self.non_manifold_edges.count,
            "non-manifold edges split",
            format!("edge {}", edges.join(", ")),
        );
        line(
            self.split_vertices.count,
            "non-manifold vertices split",
            format!("vertex {}", list(&self.split_vertices.examples)),
        );
        line(
            self.flipped_faces.count,
            "faces flipped to agree with their neighbours",
            format!("face {}", list(&self.flipped_faces.examples)),
        );
        if self.turned_outward {
            lines.push("faces reversed to point outward".into());
        }
        for part in &self.set_aside {
            lines.push(format!(
                "set aside {} ({} faces, {} vertices): it does not enclose the cage skeleton",
                part.name, part.faces, part.vertices
            ));
        }
        for hole in &self.holes_closed {
            lines.push(format!(
                "closed a hole of {} boundary vertices (e.g. vertex {}) with a cap of {} triangles",
                hole.boundary_vertices, hole.example_vertex, hole.cap_triangles
            ));
        }
        lines
    }
}
