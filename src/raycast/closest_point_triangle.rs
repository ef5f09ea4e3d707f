//! Exact closest point on a triangle, after Ericson, "Real-Time Collision Detection" (2005),
//! section 5.1.5: the Voronoi region of the query point (corner, edge or face) is found from
//! dot products, then the point is projected onto that feature.

use glam::DVec3;

/// The closest point of a triangle as corner weights (they sum to 1).
pub(crate) fn closest_point_weights(p: DVec3, corners: &[DVec3; 3]) -> [f64; 3] {
    if is_degenerate(corners) {
        return closest_point_on_edges(p, corners);
    }
    regular_closest_point_weights(p, corners)
}

/// [`closest_point_weights`] of a triangle known not to be degenerate ([`is_degenerate`] is
/// false), for callers that test that once per triangle instead of once per query.
pub(crate) fn regular_closest_point_weights(p: DVec3, corners: &[DVec3; 3]) -> [f64; 3] {
    let [a, b, c] = *corners;
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return [1.0, 0.0, 0.0];
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return [0.0, 1.0, 0.0];
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return [1.0 - v, v, 0.0];
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return [0.0, 0.0, 1.0];
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return [1.0 - w, 0.0, w];
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return [0.0, 1.0 - w, w];
    }
    let denominator = va + vb + vc;
    if denominator <= 0.0 || !denominator.is_finite() {
        return closest_point_on_edges(p, corners);
    }
    let v = vb / denominator;
    let w = vc / denominator;
    [1.0 - v - w, v, w]
}

/// The point with corner weights `weights`.
pub(crate) fn interpolate(corners: &[DVec3; 3], weights: [f64; 3]) -> DVec3 {
    corners[0] * weights[0] + corners[1] * weights[1] + corners[2] * weights[2]
}

/// True when the triangle is too thin for Ericson's formulas: the sine of its angle at the
/// first corner is below 1e-12 (an edge of zero length included), or its size overflows.
/// For every other triangle all of the method's divisors are positive.
pub(crate) fn is_degenerate(corners: &[DVec3; 3]) -> bool {
    let ab = corners[1] - corners[0];
    let ac = corners[2] - corners[0];
    let cross = ab.cross(ac).length_squared();
    let threshold = 1e-24 * ab.length_squared() * ac.length_squared();
    cross <= threshold || !cross.is_finite() || !threshold.is_finite()
}

/// Closest point over the three edges, for degenerate triangles (segments or points).
fn closest_point_on_edges(p: DVec3, corners: &[DVec3; 3]) -> [f64; 3] {
    let mut best = ([1.0, 0.0, 0.0], f64::INFINITY);
    for (i, j) in [(0, 1), (1, 2), (2, 0)] {
        let s = closest_parameter_on_segment(p, corners[i], corners[j]);
        let distance = p.distance_squared(corners[i].lerp(corners[j], s));
        if distance < best.1 {
            let mut weights = [0.0; 3];
            weights[i] = 1.0 - s;
            weights[j] = s;
            best = (weights, distance);
        }
    }
    best.0
}

/// Parameter in [0, 1] of the point of segment `a`..`b` closest to `p` (0 when `a == b`).
fn closest_parameter_on_segment(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let length_squared = ab.length_squared();
    if length_squared > 0.0 {
        ((p - a).dot(ab) / length_squared).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRIANGLE: [DVec3; 3] = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::new(0.0, 2.0, 0.0),
    ];

    fn closest(p: DVec3, corners: &[DVec3; 3]) -> DVec3 {
        interpolate(corners, closest_point_weights(p, corners))
    }

    #[test]
    fn each_voronoi_region_projects_correctly() {
        let cases = [
            (DVec3::new(0.5, 0.5, 3.0), DVec3::new(0.5, 0.5, 0.0)),
            (DVec3::new(-1.0, -1.0, 1.0), DVec3::new(0.0, 0.0, 0.0)),
            (DVec3::new(3.0, -1.0, 0.0), DVec3::new(2.0, 0.0, 0.0)),
            (DVec3::new(-1.0, 3.0, 0.0), DVec3::new(0.0, 2.0, 0.0)),
            (DVec3::new(1.0, -1.0, 0.0), DVec3::new(1.0, 0.0, 0.0)),
            (DVec3::new(-1.0, 1.0, 0.0), DVec3::new(0.0, 1.0, 0.0)),
            (DVec3::new(2.0, 2.0, 1.0), DVec3::new(1.0, 1.0, 0.0)),
        ];
        for (query, expected) in cases {
            let got = closest(query, &TRIANGLE);
            assert!(
                got.distance(expected) < 1e-14,
                "{query} -> {got}, expected {expected}"
            );
        }
    }

    #[test]
    fn weights_sum_to_one() {
        let weights = closest_point_weights(DVec3::new(0.3, 0.7, -2.0), &TRIANGLE);
        assert!((weights.iter().sum::<f64>() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn the_regular_method_gives_the_same_weights_on_non_degenerate_triangles() {
        let mut random = crate::random::SplitMix64::new(9);
        let mut point =
            || DVec3::new(random.next_unit(), random.next_unit(), random.next_unit()) * 4.0 - 2.0;
        for _ in 0..2000 {
            let corners = [point(), point(), point()];
            let p = point();
            assert!(!is_degenerate(&corners));
            assert_eq!(
                regular_closest_point_weights(p, &corners),
                closest_point_weights(p, &corners)
            );
        }
    }

    #[test]
    fn degenerate_triangles_fall_back_to_segments_without_nan() {
        let segment = [DVec3::ZERO, DVec3::X, DVec3::X * 2.0];
        let got = closest(DVec3::new(1.5, 1.0, 0.0), &segment);
        assert!(got.distance(DVec3::new(1.5, 0.0, 0.0)) < 1e-15);
        let point = [DVec3::ONE; 3];
        let weights = closest_point_weights(DVec3::ZERO, &point);
        assert!(weights.iter().all(|w| w.is_finite()));
        assert_eq!(closest(DVec3::ZERO, &point), DVec3::ONE);
    }
}
