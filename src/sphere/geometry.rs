//! Spherical triangle geometry: the exact orientation predicate, signed spherical areas, and
//! the per-face distortion energy that the embedding minimises.

use glam::DVec3;

/// Sign-exact `det(a, b, c) = a · (b × c)`: positive when the geodesic triangle `a, b, c`
/// is counter-clockwise seen from outside the sphere, zero only when the three points and the
/// origin are exactly coplanar. The magnitude is only approximate.
///
/// Shewchuk's `orient3d` against the origin: the floating-point determinant is returned when
/// it exceeds his static error bound (inlined here, the common case), otherwise the adaptive
/// exact evaluation of the `robust` crate decides.
#[inline]
pub fn orientation(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (bc, ca, ab) = (
        b.x * c.y - c.x * b.y,
        c.x * a.y - a.x * c.y,
        a.x * b.y - b.x * a.y,
    );
    let determinant = a.z * bc + b.z * ca + c.z * ab;
    let permanent = ((b.x * c.y).abs() + (c.x * b.y).abs()) * a.z.abs()
        + ((c.x * a.y).abs() + (a.x * c.y).abs()) * b.z.abs()
        + ((a.x * b.y).abs() + (b.x * a.y).abs()) * c.z.abs();
    if determinant.abs() > ORIENT3D_ERROR_BOUND * permanent {
        return determinant;
    }
    let coord = |p: DVec3| robust::Coord3D {
        x: p.x,
        y: p.y,
        z: p.z,
    };
    robust::orient3d(coord(a), coord(b), coord(c), coord(DVec3::ZERO))
}

/// Shewchuk's `o3derrboundA`, `(7 + 56ε)ε` with `ε = 2⁻⁵³`.
const ORIENT3D_ERROR_BOUND: f64 = (7.0 + 56.0 * f64::EPSILON / 2.0) * f64::EPSILON / 2.0;

/// `det(a, b, c)` computed from the edge vectors `b - a`, `c - a`, which keeps its relative
/// precision for tiny triangles of nearby unit vectors (the plain triple product does not).
pub(crate) fn triple_product(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    a.dot((b - a).cross(c - a))
}

/// Signed area of the geodesic triangle `a, b, c` on the unit sphere, i.e. the solid angle
/// the triangle subtends at the origin: Van Oosterom & Strackee (1983),
/// `tan(Ω/2) = det(a,b,c) / (|a||b||c| + (a·b)|c| + (b·c)|a| + (c·a)|b|)`.
///
/// Positive for counter-clockwise triangles seen from outside, negative for clockwise ones,
/// in (-2π, 2π]. Any non-zero vectors are accepted; their directions define the triangle.
pub fn spherical_triangle_area(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    let determinant = triple_product(a, b, c);
    let denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    2.0 * determinant.atan2(denominator)
}

/// The reference shape a face should take on the sphere: the cotangents of its three corner
/// angles and its target area (steradians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ReferenceTriangle {
    pub cotangents: [f64; 3],
    pub area: f64,
}

/// Smallest shape quality `4√3·area / Σ edge²` (1 for equilateral) a reference triangle may
/// have; skinnier skin triangles are blended towards equilateral so the energy stays well
/// conditioned.
const MIN_REFERENCE_QUALITY: f64 = 0.15;

impl ReferenceTriangle {
    /// The triangle with corners `corners` (3D skin positions), reshaped if needed to quality
    /// [`MIN_REFERENCE_QUALITY`] by blending its squared edge lengths with an equilateral
    /// triangle's, then scaled to `area`. `area` must be positive and finite.
    pub fn new(corners: [DVec3; 3], area: f64) -> ReferenceTriangle {
        // Squared length of the edge opposite each corner, normalised to sum 1.
        let mut squared = [
            corners[1].distance_squared(corners[2]),
            corners[2].distance_squared(corners[0]),
            corners[0].distance_squared(corners[1]),
        ];
        let sum: f64 = squared.iter().sum();
        if !(sum > 0.0 && sum.is_finite()) {
            squared = [1.0 / 3.0; 3];
        } else {
            squared.iter_mut().for_each(|s| *s /= sum);
        }
        let mut blended = squared;
        for weight in [0.0, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0] {
            blended = squared.map(|s| (1.0 - weight) * s + weight / 3.0);
            if shape_quality(blended) >= MIN_REFERENCE_QUALITY {
                break;
            }
        }
        let unscaled_area = heron_area(blended);
        let cotangents = [0, 1, 2].map(|k| {
            let (opposite, next, previous) =
                (blended[k], blended[(k + 1) % 3], blended[(k + 2) % 3]);
            (next + previous - opposite) / (4.0 * unscaled_area)
        });
        ReferenceTriangle { cotangents, area }
    }
}

/// Area of a triangle from its squared edge lengths (Heron, in the form without square
/// roots of lengths).
fn heron_area(squared: [f64; 3]) -> f64 {
    let [a, b, c] = squared;
    let sixteen_area_squared = 2.0 * (a * b + b * c + c * a) - (a * a + b * b + c * c);
    0.25 * sixteen_area_squared.max(0.0).sqrt()
}

fn shape_quality(squared: [f64; 3]) -> f64 {
    4.0 * 3f64.sqrt() * heron_area(squared) / squared.iter().sum::<f64>()
}

/// One face of a vertex's star, seen from the moving vertex `p`: the other two corners in
/// counter-clockwise order and the reference cotangents at `p`, `b`, `c`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StarFace {
    pub b: DVec3,
    pub c: DVec3,
    pub cot_p: f64,
    pub cot_b: f64,
    pub cot_c: f64,
    pub reference_area: f64,
}

impl StarFace {
    /// The face `[p, b, c]` (rotated so the moving vertex is first) with its reference.
    pub fn new(b: DVec3, c: DVec3, reference: &ReferenceTriangle, corner_of_p: usize) -> StarFace {
        let cot = reference.cotangents;
        StarFace {
            b,
            c,
            cot_p: cot[corner_of_p],
            cot_b: cot[(corner_of_p + 1) % 3],
            cot_c: cot[(corner_of_p + 2) % 3],
            reference_area: reference.area,
        }
    }

    /// Dirichlet part `area_ref · ‖J‖²` of the map from the reference triangle to the chordal
    /// triangle `p, b, c` (the cotangent formula).
    fn dirichlet(&self, p: DVec3) -> f64 {
        0.5 * (self.cot_c * p.distance_squared(self.b)
            + self.cot_b * p.distance_squared(self.c)
            + self.cot_p * self.b.distance_squared(self.c))
    }

    /// Symmetric Dirichlet energy `area_ref · (‖J‖² + ‖J⁻¹‖²)` of the map from the reference
    /// triangle to the spherical triangle `p, b, c`:
    /// - `‖J‖²` from the chordal triangle scaled up to the spherical area `A` (chordal lengths
    ///   saturate on large triangles, so without it a coarse face could grow for free);
    /// - `det J` from `2 sin(A/2) = 2 det / √(det² + den²)` (the Van Oosterom terms), which is
    ///   `A` to `O(A³)` on small triangles and vanishes both when the triangle collapses and
    ///   when it opens up to a hemisphere, so the energy is a barrier at both;
    /// - times [`long_edge_penalty`] of each edge (1 for edges under 100°, so only coarse faces
    ///   ever feel it), which keeps them away from near-antipodal corners, where a geodesic
    ///   triangle is ill-defined.
    ///
    /// `None` when the spherical triangle is not positively oriented (exact test) or has an
    /// edge longer than 150°.
    pub fn energy(&self, p: DVec3) -> Option<f64> {
        let shape = SphericalShape::new(p, self.b, self.c)?;
        let ratio = self.reference_area / shape.barrier_area;
        Some(self.dirichlet(p) * shape.scale * (1.0 + ratio * ratio) * shape.edge_factor)
    }
}

/// `atan2(y, x)` for `y > 0`, by its odd Taylor series when `y/x` is below 0.1 (where 8 terms
/// are exact to rounding: the next one is below 1e-17 relative), which is the case for every
/// face of a fine mesh and several times faster than the library call.
fn positive_atan2(y: f64, x: f64) -> f64 {
    if x > 10.0 * y {
        let t = y / x;
        let t2 = t * t;
        let series = 1.0
            + t2 * (-1.0 / 3.0
                + t2 * (1.0 / 5.0
                    + t2 * (-1.0 / 7.0
                        + t2 * (1.0 / 9.0 + t2 * (-1.0 / 11.0 + t2 * (1.0 / 13.0 - t2 / 15.0))))));
        t * series
    } else {
        y.atan2(x)
    }
}

/// The measures of a positively oriented spherical triangle `p, b, c` that its energy uses.
struct SphericalShape {
    determinant: f64,
    denominator: f64,
    /// `2 sin(A/2)`, `A` the spherical area.
    barrier_area: f64,
    chordal_normal: DVec3,
    chordal_area: f64,
    /// `A / chordal area`.
    scale: f64,
    /// Product of [`long_edge_penalty`] over the edges.
    edge_factor: f64,
}

/// Cosine of the longest edge (150°) a face may have during the optimisation: near-antipodal
/// corners make a geodesic triangle ill-defined (its `det` and `den` both vanish).
/// Cosine of the edge length (100°) above which [`long_edge_penalty`] starts.
const LONG_EDGE_COSINE: f64 = -0.17;

/// `(f, df/dcos θ)` of the factor `f = 1 + t²`, `t = (cos θ₀ - cos θ) / (1 + cos θ)` for edges
/// longer than θ₀ = 100° (1 below, continuously differentiable, infinite at 180°).
fn long_edge_penalty(cosine: f64) -> (f64, f64) {
    if cosine >= LONG_EDGE_COSINE {
        return (1.0, 0.0);
    }
    let t = (LONG_EDGE_COSINE - cosine) / (1.0 + cosine);
    let dt = -(1.0 + LONG_EDGE_COSINE) / ((1.0 + cosine) * (1.0 + cosine));
    (1.0 + t * t, 2.0 * t * dt)
}

const MIN_EDGE_COSINE: f64 = -0.866;

impl SphericalShape {
    /// `None` unless the triangle is positively oriented (exact test) with edges below 150°.
    fn new(p: DVec3, b: DVec3, c: DVec3) -> Option<SphericalShape> {
        let cosines = [p.dot(b), b.dot(c), c.dot(p)];
        let short_edges = cosines.iter().all(|&cosine| cosine > MIN_EDGE_COSINE);
        if !short_edges || orientation(p, b, c) <= 0.0 {
            return None;
        }
        // The triple product from the edge vectors (see `triple_product`).
        let chordal_normal = (b - p).cross(c - p);
        let determinant = p.dot(chordal_normal);
        let denominator = 1.0 + cosines[0] + cosines[1] + cosines[2];
        let chordal_area = 0.5 * chordal_normal.length();
        if determinant.is_nan() || determinant <= 0.0 || chordal_area <= 0.0 {
            return None;
        }
        let area = 2.0 * positive_atan2(determinant, denominator);
        let barrier_area =
            2.0 * determinant / (determinant * determinant + denominator * denominator).sqrt();
        let edge_factor = cosines
            .iter()
            .map(|&cosine| long_edge_penalty(cosine).0)
            .product();
        Some(SphericalShape {
            determinant,
            denominator,
            barrier_area,
            chordal_normal,
            chordal_area,
            scale: area / chordal_area,
            edge_factor,
        })
    }
}

/// Energy, tangent gradient and a positive definite approximation of the tangent Hessian of
/// a vertex's star energy, in the tangent basis `basis` at `p`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LocalModel {
    pub energy: f64,
    pub gradient: [f64; 2],
    /// `[h11, h12, h22]` of the symmetric 2×2 matrix.
    pub hessian: [f64; 3],
}

/// Sums the symmetric Dirichlet energy of `star` at `p` with its gradient and a Gauss-Newton
/// Hessian (the exact Hessian without the indefinite cross terms) in the tangent basis
/// `basis = [e1, e2]`. `None` if any face is inverted or degenerate at `p`.
pub(crate) fn local_model(p: DVec3, basis: [DVec3; 2], star: &[StarFace]) -> Option<LocalModel> {
    let mut energy = 0.0;
    let mut gradient = DVec3::ZERO;
    let (mut h11, mut h12, mut h22) = (0.0, 0.0, 0.0);
    for face in star {
        let shape = SphericalShape::new(p, face.b, face.c)?;
        let (determinant, denominator) = (shape.determinant, shape.denominator);
        let hypot_squared = determinant * determinant + denominator * denominator;
        let area_gradient = 2.0
            * (denominator * face.b.cross(face.c) - determinant * (face.b + face.c))
            / hypot_squared;
        let barrier_gradient = area_gradient * (denominator / hypot_squared.sqrt());
        let chordal_gradient =
            0.5 * (shape.chordal_normal / (2.0 * shape.chordal_area)).cross(face.c - face.b);
        let scale_gradient = (area_gradient - shape.scale * chordal_gradient) / shape.chordal_area;
        let dirichlet = face.dirichlet(p) * shape.scale;
        let dirichlet_gradient = (face.cot_c * (p - face.b) + face.cot_b * (p - face.c))
            * shape.scale
            + face.dirichlet(p) * scale_gradient;
        let barrier_area = shape.barrier_area;
        let ratio_squared = (face.reference_area / barrier_area).powi(2);
        let factor = shape.edge_factor;
        let face_energy = dirichlet * (1.0 + ratio_squared) * factor;
        let log_factor_gradient = [face.b, face.c].iter().fold(DVec3::ZERO, |sum, &q| {
            let (f, df) = long_edge_penalty(p.dot(q));
            sum + q * (df / f)
        });
        energy += face_energy;
        gradient += (dirichlet_gradient * (1.0 + ratio_squared)
            - 2.0 * dirichlet * ratio_squared / barrier_area * barrier_gradient)
            * factor
            + face_energy * log_factor_gradient;
        let curvature = factor * shape.scale * (face.cot_b + face.cot_c) * (1.0 + ratio_squared);
        let barrier = factor * 6.0 * dirichlet * ratio_squared / (barrier_area * barrier_area);
        let (a1, a2) = (
            barrier_gradient.dot(basis[0]),
            barrier_gradient.dot(basis[1]),
        );
        h11 += curvature + barrier * a1 * a1;
        h12 += barrier * a1 * a2;
        h22 += curvature + barrier * a2 * a2;
    }
    Some(LocalModel {
        energy,
        gradient: [gradient.dot(basis[0]), gradient.dot(basis[1])],
        hessian: [h11, h12, h22],
    })
}

/// Energy of the star at `p`, or `None` if any face is inverted there.
pub(crate) fn star_energy(p: DVec3, star: &[StarFace]) -> Option<f64> {
    star.iter()
        .try_fold(0.0, |sum, face| face.energy(p).map(|e| sum + e))
}

/// Half-size of the square (in gnomonic coordinates around the anchor, i.e. up to about 84°
/// away) that bounds the kernel before clipping.
const KERNEL_BOUND: f64 = 10.0;

/// The area centroid of the kernel of a star of faces `[p, b, c]` (the points `p` that see
/// every face positively, `det(p, b, c) > 0`), computed in gnomonic coordinates around the
/// unit vector `anchor` by clipping a square with one half-plane per face. Coordinates
/// relative to `anchor` keep tiny kernels resolvable. `None` if the clipped polygon is
/// empty. The caller must still check the result with the exact predicate.
pub(crate) fn kernel_centroid(anchor: DVec3, star: &[StarFace]) -> Option<DVec3> {
    let [e1, e2] = tangent_basis(anchor);
    let r = KERNEL_BOUND;
    let mut polygon = vec![[-r, -r], [r, -r], [r, r], [-r, r]];
    let mut clipped = Vec::with_capacity(polygon.len() + star.len());
    for face in star {
        // det(anchor + x e1 + y e2, b, c) = offset + x·n·e1 + y·n·e2 with n = b × c.
        let normal = face.b.cross(face.c);
        let offset = triple_product(anchor, face.b, face.c);
        let (gx, gy) = (normal.dot(e1), normal.dot(e2));
        let value = |[x, y]: [f64; 2]| offset + gx * x + gy * y;
        clipped.clear();
        for (k, &current) in polygon.iter().enumerate() {
            let next = polygon[(k + 1) % polygon.len()];
            let (vc, vn) = (value(current), value(next));
            if vc > 0.0 {
                clipped.push(current);
            }
            if (vc > 0.0) != (vn > 0.0) {
                let t = vc / (vc - vn);
                clipped.push([
                    current[0] + t * (next[0] - current[0]),
                    current[1] + t * (next[1] - current[1]),
                ]);
            }
        }
        std::mem::swap(&mut polygon, &mut clipped);
        if polygon.len() < 3 {
            return None;
        }
    }
    let (mut area, mut cx, mut cy) = (0.0, 0.0, 0.0);
    let origin = polygon[0];
    for k in 1..polygon.len() - 1 {
        let (a, b) = (
            [polygon[k][0] - origin[0], polygon[k][1] - origin[1]],
            [polygon[k + 1][0] - origin[0], polygon[k + 1][1] - origin[1]],
        );
        let twice = a[0] * b[1] - a[1] * b[0];
        area += twice;
        cx += twice * (a[0] + b[0]) / 3.0;
        cy += twice * (a[1] + b[1]) / 3.0;
    }
    if area.is_nan() || area <= 0.0 {
        return None;
    }
    let (x, y) = (origin[0] + cx / area, origin[1] + cy / area);
    Some((anchor + x * e1 + y * e2).normalize())
}

/// An orthonormal basis of the tangent plane at the unit vector `p`.
pub(crate) fn tangent_basis(p: DVec3) -> [DVec3; 2] {
    let e1 = p.any_orthonormal_vector();
    [e1, p.cross(e1)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn octant_triangle_has_area_half_pi_and_sign_follows_orientation() {
        let (x, y, z) = (DVec3::X, DVec3::Y, DVec3::Z);
        assert!((spherical_triangle_area(x, y, z) - PI / 2.0).abs() < 1e-15);
        assert!((spherical_triangle_area(x, z, y) + PI / 2.0).abs() < 1e-15);
        assert!(orientation(x, y, z) > 0.0 && orientation(x, z, y) < 0.0);
        // Directions only: scaling a corner changes nothing.
        assert!((spherical_triangle_area(3.0 * x, y, 0.5 * z) - PI / 2.0).abs() < 1e-15);
    }

    #[test]
    fn series_atan_matches_the_library() {
        for t in [1e-12, 1e-6, 1e-3, 0.05, 0.0999, 0.1, 0.3, 3.0] {
            let (y, x) = (t * 2.5, 2.5);
            assert!(
                (positive_atan2(y, x) / y.atan2(x) - 1.0).abs() < 4e-16,
                "{t}"
            );
        }
    }

    #[test]
    fn tiny_triangle_area_keeps_relative_precision() {
        let a = DVec3::new(0.3, -0.4, 0.8).normalize();
        let [e1, e2] = tangent_basis(a);
        let h = 1e-6;
        let b = (a + h * e1).normalize();
        let c = (a + h * e2).normalize();
        let area = spherical_triangle_area(a, b, c);
        // A right isosceles triangle of legs ~h: area h²/2 up to O(h⁴).
        assert!((area / (0.5 * h * h) - 1.0).abs() < 1e-9, "{area}");
    }

    #[test]
    fn orientation_agrees_with_the_adaptive_predicate() {
        let coord = |p: DVec3| robust::Coord3D {
            x: p.x,
            y: p.y,
            z: p.z,
        };
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for _ in 0..10_000 {
            let a = DVec3::new(next(), next(), next()).normalize();
            // Nearly coplanar triples with the origin exercise the exact fallback.
            let b = (a + 1e-3 * DVec3::new(next(), next(), next())).normalize();
            let c = (a + (b - a) * (1.0 + next()) + 1e-17 * DVec3::new(next(), next(), next()))
                .normalize();
            let exact = robust::orient3d(coord(a), coord(b), coord(c), coord(DVec3::ZERO));
            assert_eq!(orientation(a, b, c).signum(), exact.signum());
        }
    }

    #[test]
    fn orientation_is_exact_for_points_on_a_great_circle() {
        let a = DVec3::new(1.0, 0.0, 0.0);
        let b = DVec3::new(0.0, 1.0, 0.0);
        let c = DVec3::new(-0.1, 0.7, 0.0);
        assert_eq!(orientation(a, b, c), 0.0);
        assert!(orientation(a, b, c + DVec3::new(0.0, 0.0, 1e-300)) > 0.0);
    }

    #[test]
    fn reference_keeps_good_shapes_and_fixes_slivers() {
        let right = ReferenceTriangle::new([DVec3::ZERO, DVec3::X, DVec3::Y], 2.0);
        assert!((right.cotangents[0]).abs() < 1e-12);
        assert!(
            (right.cotangents[1] - 1.0).abs() < 1e-12 && (right.cotangents[2] - 1.0).abs() < 1e-12
        );
        assert_eq!(right.area, 2.0);
        let sliver =
            ReferenceTriangle::new([DVec3::ZERO, DVec3::X, DVec3::new(0.5, 1e-9, 0.0)], 1.0);
        assert!(
            sliver
                .cotangents
                .iter()
                .all(|c| c.is_finite() && c.abs() < 20.0),
            "{sliver:?}"
        );
        let collapsed = ReferenceTriangle::new([DVec3::ONE; 3], 1.0);
        let equilateral = 1.0 / 3f64.sqrt();
        assert!(collapsed
            .cotangents
            .iter()
            .all(|c| (c - equilateral).abs() < 1e-12));
    }

    #[test]
    fn energy_is_minimal_for_the_reference_shape_and_a_barrier_at_flips() {
        // A small equilateral spherical triangle with the reference equal to its own shape.
        let p = DVec3::Z;
        let [e1, e2] = tangent_basis(p);
        let h = 1e-2;
        let corner = |angle: f64| (p + h * (angle.cos() * e1 + angle.sin() * e2)).normalize();
        let (a, b, c) = (corner(0.0), corner(2.0 * PI / 3.0), corner(4.0 * PI / 3.0));
        let area = spherical_triangle_area(a, b, c);
        let reference = ReferenceTriangle::new([a, b, c], area);
        let face = StarFace::new(b, c, &reference, 0);
        let at_rest = face.energy(a).unwrap();
        assert!(
            (at_rest / (4.0 * area) - 1.0).abs() < 1e-3,
            "{}",
            at_rest / area
        );
        for moved in [
            corner(0.3),
            (a + 0.2 * h * e2).normalize(),
            (a - 0.3 * h * e1).normalize(),
        ] {
            assert!(face.energy(moved).unwrap() > at_rest);
        }
        // Beyond the edge b-c the face is inverted.
        assert!(face.energy(corner(PI)).is_none());
    }

    #[test]
    fn kernel_centroid_lies_inside_a_non_convex_star() {
        // A star-shaped but non-convex ring (alternating radii) around the pole.
        let p = DVec3::Z;
        let [e1, e2] = tangent_basis(p);
        let ring: Vec<DVec3> = (0..8)
            .map(|k| {
                let angle = k as f64 * PI / 4.0;
                let radius = if k % 2 == 0 { 1e-6 } else { 2e-7 };
                (p + radius * (angle.cos() * e1 + angle.sin() * e2) + 3e-7 * e1).normalize()
            })
            .collect();
        let reference = ReferenceTriangle::new([DVec3::ZERO, DVec3::X, DVec3::Y], 1e-13);
        let star: Vec<StarFace> = (0..8)
            .map(|k| StarFace::new(ring[k], ring[(k + 1) % 8], &reference, 0))
            .collect();
        // Anchored at a ring vertex, as when a collapsed vertex is restored.
        let centre = kernel_centroid(ring[1], &star).unwrap();
        assert!(star_energy(centre, &star).is_some());
        // A point outside the ring has no kernel.
        let outside: Vec<StarFace> = star
            .iter()
            .map(|f| StarFace {
                b: f.c,
                c: f.b,
                ..*f
            })
            .collect();
        assert!(
            kernel_centroid(p, &outside).is_none()
                || star_energy(kernel_centroid(p, &outside).unwrap(), &outside).is_none()
        );
    }

    #[test]
    fn local_model_gradient_matches_finite_differences() {
        let p = DVec3::new(0.1, 0.2, 1.0).normalize();
        let [e1, e2] = tangent_basis(p);
        let ring: Vec<DVec3> = (0..5)
            .map(|k| {
                let angle = k as f64 * 2.0 * PI / 5.0 + 0.1 * k as f64;
                (p + 0.05 * (1.0 + 0.2 * k as f64) * (angle.cos() * e1 + angle.sin() * e2))
                    .normalize()
            })
            .collect();
        let star: Vec<StarFace> = (0..5)
            .map(|k| {
                let (b, c) = (ring[k], ring[(k + 1) % 5]);
                let reference = ReferenceTriangle::new(
                    [DVec3::ZERO, DVec3::X, DVec3::new(0.3, 0.8, 0.0)],
                    0.002,
                );
                StarFace::new(b, c, &reference, k % 3)
            })
            .collect();
        let model = local_model(p, [e1, e2], &star).unwrap();
        assert!((model.energy - star_energy(p, &star).unwrap()).abs() < 1e-12 * model.energy);
        let step = 1e-7;
        for (axis, analytic) in [(e1, model.gradient[0]), (e2, model.gradient[1])] {
            let plus = star_energy((p + step * axis).normalize(), &star).unwrap();
            let minus = star_energy((p - step * axis).normalize(), &star).unwrap();
            let numeric = (plus - minus) / (2.0 * step);
            assert!(
                (numeric - analytic).abs() < 1e-5 * analytic.abs().max(1.0),
                "{numeric} vs {analytic}"
            );
        }
        let [h11, h12, h22] = model.hessian;
        assert!(h11 > 0.0 && h22 > 0.0 && h11 * h22 > h12 * h12);
    }
}
