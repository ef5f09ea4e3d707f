//! Exact triangle-triangle intersection in 3D with robust orientation predicates (Shewchuk's
//! adaptive `orient3d` through the `robust` crate), and the self-intersection check of a cage.
//!
//! Two non-coplanar triangles intersect exactly when an edge of one crosses the other, so the
//! test runs the six edge-triangle tests; touching counts as intersecting. Coplanar pairs are
//! tested in the plane with `orient2d`.

use glam::DVec3;
use robust::{orient2d, orient3d, Coord, Coord3D};

fn c3(p: DVec3) -> Coord3D<f64> {
    Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

fn orient(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> f64 {
    orient3d(c3(a), c3(b), c3(c), c3(d))
}

fn same_side_or_touching(values: [f64; 3]) -> bool {
    values.iter().all(|&v| v >= 0.0) || values.iter().all(|&v| v <= 0.0)
}

/// Whether segment `a b` meets triangle `t` (which is not coplanar with it).
fn segment_meets_triangle(a: DVec3, b: DVec3, t: [DVec3; 3]) -> bool {
    let (sa, sb) = (orient(t[0], t[1], t[2], a), orient(t[0], t[1], t[2], b));
    if (sa > 0.0 && sb > 0.0) || (sa < 0.0 && sb < 0.0) || (sa == 0.0 && sb == 0.0) {
        return false;
    }
    same_side_or_touching([
        orient(a, b, t[0], t[1]),
        orient(a, b, t[1], t[2]),
        orient(a, b, t[2], t[0]),
    ])
}

/// Whether two triangles share at least one point.
pub fn triangles_intersect(t: [DVec3; 3], u: [DVec3; 3]) -> bool {
    let side_u = [
        orient(t[0], t[1], t[2], u[0]),
        orient(t[0], t[1], t[2], u[1]),
        orient(t[0], t[1], t[2], u[2]),
    ];
    if side_u.iter().all(|&s| s > 0.0) || side_u.iter().all(|&s| s < 0.0) {
        return false;
    }
    let side_t = [
        orient(u[0], u[1], u[2], t[0]),
        orient(u[0], u[1], u[2], t[1]),
        orient(u[0], u[1], u[2], t[2]),
    ];
    if side_t.iter().all(|&s| s > 0.0) || side_t.iter().all(|&s| s < 0.0) {
        return false;
    }
    if side_u.iter().all(|&s| s == 0.0) {
        return coplanar_intersect(t, u);
    }
    let edges = |x: [DVec3; 3]| [(x[0], x[1]), (x[1], x[2]), (x[2], x[0])];
    edges(t)
        .iter()
        .any(|&(a, b)| segment_meets_triangle(a, b, u))
        || edges(u)
            .iter()
            .any(|&(a, b)| segment_meets_triangle(a, b, t))
}

/// Coplanar triangles, tested in the coordinate plane where their normal is largest.
fn coplanar_intersect(t: [DVec3; 3], u: [DVec3; 3]) -> bool {
    let normal = (t[1] - t[0]).cross(t[2] - t[0]).abs();
    let drop = if normal.x >= normal.y && normal.x >= normal.z {
        0
    } else if normal.y >= normal.z {
        1
    } else {
        2
    };
    let flat = |p: DVec3| {
        let (x, y) = match drop {
            0 => (p.y, p.z),
            1 => (p.z, p.x),
            _ => (p.x, p.y),
        };
        Coord { x, y }
    };
    let (t2, u2) = (t.map(flat), u.map(flat));
    let o = |a: Coord<f64>, b: Coord<f64>, c: Coord<f64>| orient2d(a, b, c);
    let segments_cross = |a: Coord<f64>, b: Coord<f64>, c: Coord<f64>, d: Coord<f64>| {
        let (d1, d2, d3, d4) = (o(a, b, c), o(a, b, d), o(c, d, a), o(c, d, b));
        d1 * d2 <= 0.0 && d3 * d4 <= 0.0 && !(d1 == 0.0 && d2 == 0.0 && d3 == 0.0 && d4 == 0.0)
    };
    let inside = |p: Coord<f64>, x: [Coord<f64>; 3]| {
        let s = [o(x[0], x[1], p), o(x[1], x[2], p), o(x[2], x[0], p)];
        s.iter().all(|&v| v >= 0.0) || s.iter().all(|&v| v <= 0.0)
    };
    (0..3).any(|i| (0..3).any(|j| segments_cross(t2[i], t2[(i + 1) % 3], u2[j], u2[(j + 1) % 3])))
        || inside(t2[0], u2)
        || inside(u2[0], t2)
}

/// Pairs of faces that share no vertex and intersect, smaller index first, sorted.
pub fn intersecting_pairs(positions: &[DVec3], triangles: &[[u32; 3]]) -> Vec<[u32; 2]> {
    let boxes: Vec<(DVec3, DVec3)> = triangles
        .iter()
        .map(|t| bounds(corners(positions, t)))
        .collect();
    let mut order: Vec<usize> = (0..triangles.len()).collect();
    order.sort_by(|&a, &b| boxes[a].0.x.total_cmp(&boxes[b].0.x));
    let mut pairs = Vec::new();
    for (k, &a) in order.iter().enumerate() {
        for &b in &order[k + 1..] {
            if boxes[b].0.x > boxes[a].1.x {
                break;
            }
            if overlap(boxes[a], boxes[b])
                && !share_vertex(triangles[a], triangles[b])
                && triangles_intersect(
                    corners(positions, &triangles[a]),
                    corners(positions, &triangles[b]),
                )
            {
                pairs.push([a.min(b) as u32, a.max(b) as u32]);
            }
        }
    }
    pairs.sort_unstable();
    pairs
}

pub fn corners(positions: &[DVec3], t: &[u32; 3]) -> [DVec3; 3] {
    t.map(|v| positions[v as usize])
}

fn bounds(c: [DVec3; 3]) -> (DVec3, DVec3) {
    (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]))
}

fn overlap(a: (DVec3, DVec3), b: (DVec3, DVec3)) -> bool {
    a.0.cmple(b.1).all() && b.0.cmple(a.1).all()
}

fn share_vertex(a: [u32; 3], b: [u32; 3]) -> bool {
    a.iter().any(|v| b.contains(v))
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: [DVec3; 3] = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.0, 1.0, 0.0),
    ];

    #[test]
    fn piercing_and_separate_triangles() {
        let pierce = [
            DVec3::new(0.2, 0.2, -1.0),
            DVec3::new(0.3, 0.2, 1.0),
            DVec3::new(0.2, 0.3, 1.0),
        ];
        assert!(triangles_intersect(T, pierce));
        let above = pierce.map(|p| p + DVec3::new(0.0, 0.0, 3.0));
        assert!(!triangles_intersect(T, above));
        let beside = pierce.map(|p| p + DVec3::new(2.0, 0.0, 0.0));
        assert!(!triangles_intersect(T, beside));
    }

    #[test]
    fn touching_at_a_point_counts_and_coplanar_overlap_is_found() {
        let touching = [
            DVec3::new(0.25, 0.25, 0.0),
            DVec3::new(0.3, 0.2, 1.0),
            DVec3::new(0.2, 0.3, 1.0),
        ];
        assert!(triangles_intersect(T, touching));
        let coplanar = T.map(|p| p * 0.5 + DVec3::new(0.2, 0.2, 0.0));
        assert!(triangles_intersect(T, coplanar));
        let coplanar_apart = T.map(|p| p + DVec3::new(3.0, 0.0, 0.0));
        assert!(!triangles_intersect(T, coplanar_apart));
    }

    #[test]
    fn closed_cube_has_no_pairs_and_a_pushed_in_corner_has() {
        let (positions, counts, indices) = crate::mesh::test_shapes::cube_quads();
        let mesh = crate::mesh::Mesh::from_polygons(&positions, &counts, &indices).unwrap();
        assert!(intersecting_pairs(mesh.positions(), mesh.triangles()).is_empty());
        let mut dented = mesh.positions().to_vec();
        dented[7] = DVec3::new(0.3, 0.4, -0.5);
        assert!(!intersecting_pairs(&dented, mesh.triangles()).is_empty());
    }
}
