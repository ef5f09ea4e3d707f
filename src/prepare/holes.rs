//! Holes: each boundary loop (an eye socket, the mouth, a neck cut) is closed with a cap, a
//! fan of triangles from the loop's centroid (a single triangle for a loop of three). Caps
//! run each boundary edge the other way from its face, so the closed surface stays
//! consistently oriented. Caps are cagecast's own: they are never written back to the
//! caller's mesh. Whether a cap crosses the surface is checked on the triangulated result
//! ([`crossing_caps`]).

use super::degenerate::Polygons;
use crate::repair::intersect::triangles_intersect;
use glam::DVec3;

/// A boundary loop and the cap that closes it.
#[derive(Debug, Clone, PartialEq)]
pub struct Cap {
    /// The loop's vertices in the order its faces run them.
    pub boundary: Vec<u32>,
    pub component: u32,
    /// Cap polygons, as indices into the polygons after the caps were appended.
    pub polygons: std::ops::Range<usize>,
}

/// Two boundary loops pass through this vertex: no cap closes them separately.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PinchedBoundary {
    pub vertex: u32,
}

/// Appends a cap for every loop of the `boundary` edges (as their polygons run them, with the
/// polygon): centroids are pushed onto `positions`, cap triangles onto `polygons` (source
/// `u32::MAX`), the piece of each loop's faces onto `component`.
pub fn close_holes(
    positions: &mut Vec<DVec3>,
    polygons: &mut Polygons,
    component: &mut Vec<u32>,
    boundary: &[(u32, u32, u32)],
) -> Result<Vec<Cap>, Vec<PinchedBoundary>> {
    let mut outgoing = vec![u32::MAX; positions.len()];
    let mut edge_component = vec![0u32; positions.len()];
    let mut problems = Vec::new();
    for &(a, b, p) in boundary {
        if outgoing[a as usize] != u32::MAX {
            problems.push(PinchedBoundary { vertex: a });
        }
        outgoing[a as usize] = b;
        edge_component[a as usize] = component[p as usize];
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    let mut caps = Vec::new();
    for &(start, _, _) in boundary {
        if outgoing[start as usize] == u32::MAX {
            continue;
        }
        let mut loop_vertices = Vec::new();
        let mut v = start;
        while outgoing[v as usize] != u32::MAX {
            loop_vertices.push(v);
            v = std::mem::replace(&mut outgoing[v as usize], u32::MAX);
        }
        let first = polygons.len();
        add_cap(positions, polygons, &loop_vertices);
        let loop_component = edge_component[start as usize];
        component.resize(polygons.len(), loop_component);
        caps.push(Cap {
            boundary: loop_vertices,
            component: loop_component,
            polygons: first..polygons.len(),
        });
    }
    Ok(caps)
}

fn add_cap(positions: &mut Vec<DVec3>, polygons: &mut Polygons, loop_vertices: &[u32]) {
    if let [a, b, c] = *loop_vertices {
        polygons.push(&[c, b, a], u32::MAX);
        return;
    }
    let centroid = loop_vertices
        .iter()
        .map(|&v| positions[v as usize])
        .sum::<DVec3>()
        / loop_vertices.len() as f64;
    let centre = positions.len() as u32;
    positions.push(centroid);
    for (k, &a) in loop_vertices.iter().enumerate() {
        let b = loop_vertices[(k + 1) % loop_vertices.len()];
        polygons.push(&[b, a, centre], u32::MAX);
    }
}

/// Cap triangles (those whose index is in `is_cap`) that cross another triangle of the
/// surface they do not share a vertex with: one `[cap triangle, other triangle]` per cap
/// triangle that crosses. Only triangles within the caps' bounding boxes are tested.
pub fn crossing_caps(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    is_cap: impl Fn(usize) -> bool,
) -> Vec<[u32; 2]> {
    let corners = |t: &[u32; 3]| t.map(|v| positions[v as usize]);
    let bounds = |t: &[u32; 3]| crate::mesh::bounds(corners(t).into_iter());
    let caps: Vec<usize> = (0..triangles.len()).filter(|&t| is_cap(t)).collect();
    if caps.is_empty() {
        return Vec::new();
    }
    let (lo, hi) = caps.iter().map(|&t| bounds(&triangles[t])).fold(
        (DVec3::INFINITY, DVec3::NEG_INFINITY),
        |(lo, hi), (l, h)| (lo.min(l), hi.max(h)),
    );
    let near: Vec<usize> = (0..triangles.len())
        .filter(|&t| {
            let (l, h) = bounds(&triangles[t]);
            l.cmple(hi).all() && h.cmpge(lo).all()
        })
        .collect();
    let mut crossings = Vec::new();
    for &c in &caps {
        let cap = triangles[c];
        let (cl, ch) = bounds(&cap);
        let hit = near.iter().copied().find(|&t| {
            let other = triangles[t];
            let (l, h) = bounds(&other);
            t != c
                && !other.iter().any(|v| cap.contains(v))
                && l.cmple(ch).all()
                && h.cmpge(cl).all()
                && triangles_intersect(corners(&cap), corners(&other))
        });
        if let Some(t) = hit {
            crossings.push([c as u32, t as u32]);
        }
    }
    crossings
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::test_shapes::cube_quads;

    #[test]
    fn an_open_cube_gets_one_cap_that_closes_it_consistently() {
        let (mut positions, counts, indices) = cube_quads();
        let mut polygons = Polygons::default();
        for (f, quad) in indices.chunks(4).enumerate().take(counts.len() - 1) {
            polygons.push(quad, f as u32);
        }
        // The missing x = 1 face [1, 3, 7, 5] leaves its edges run the other way by the others.
        let boundary = [(3, 1, 0), (1, 5, 2), (5, 7, 1), (7, 3, 3)];
        let mut component = vec![0; polygons.len()];
        let caps = close_holes(&mut positions, &mut polygons, &mut component, &boundary).unwrap();
        assert_eq!(caps.len(), 1);
        assert_eq!(caps[0].boundary.len(), 4);
        assert_eq!(caps[0].polygons, 5..9);
        assert_eq!(positions.len(), 9);
        assert_eq!(
            positions[8],
            DVec3::new(1.0, 0.5, 0.5),
            "the x = 1 face's centre"
        );
        assert_eq!(component.len(), 9);
        let triangles: Vec<[u32; 3]> = polygons
            .offsets()
            .windows(2)
            .flat_map(|w| {
                let c = &polygons.indices[w[0]..w[1]];
                (1..c.len() - 1).map(move |i| [c[0], c[i], c[i + 1]])
            })
            .collect();
        assert!(crate::mesh::Mesh::from_triangles(&positions, &triangles).is_ok());
        assert!(crossing_caps(&positions, &triangles, |t| t >= 10).is_empty());
    }

    #[test]
    fn two_loops_through_one_vertex_are_refused() {
        let mut positions = vec![DVec3::ZERO; 5];
        let boundary = [
            (0, 1, 0),
            (1, 2, 0),
            (2, 0, 0),
            (0, 3, 0),
            (3, 4, 0),
            (4, 0, 0),
        ];
        let error = close_holes(
            &mut positions,
            &mut Polygons::default(),
            &mut vec![0],
            &boundary,
        );
        assert_eq!(error.unwrap_err(), vec![PinchedBoundary { vertex: 0 }]);
    }

    #[test]
    fn a_cap_through_the_surface_is_found() {
        // A square with a triangle standing through its middle.
        let positions = vec![
            DVec3::new(-1.0, -1.0, 0.0),
            DVec3::new(1.0, -1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(0.0, 0.0, -1.0),
            DVec3::new(0.2, 0.0, 1.0),
            DVec3::new(-0.2, 0.0, 1.0),
        ];
        let triangles = vec![[0, 1, 2], [3, 4, 5]];
        assert_eq!(
            crossing_caps(&positions, &triangles, |t| t == 0),
            vec![[0, 1]]
        );
    }
}
