//! Small closed meshes for the sphere tests: genus 0 (icosphere, long capsule, a starfish
//! with thin arms) and genus 1 (torus, sphere with a handle).

use glam::DVec3;

/// The shared test icosphere (unit sphere, faces counter-clockwise seen from outside),
/// subdivided `levels` times.
pub fn icosphere(levels: usize) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mesh = crate::test_meshes::icosphere(levels as u32);
    (mesh.positions, mesh.triangles)
}

/// A closed surface of revolution around +Z: `rings` circles of `around` vertices with the
/// given (radius, height) profile, closed by a pole vertex below the first and above the last.
pub fn revolution(
    around: usize,
    profile: &[(f64, f64)],
    bottom: f64,
    top: f64,
) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut positions = vec![DVec3::new(0.0, 0.0, bottom)];
    for &(radius, height) in profile {
        for k in 0..around {
            let angle = k as f64 * std::f64::consts::TAU / around as f64;
            positions.push(DVec3::new(
                radius * angle.cos(),
                radius * angle.sin(),
                height,
            ));
        }
    }
    positions.push(DVec3::new(0.0, 0.0, top));
    let ring = |r: usize, k: usize| (1 + r * around + k % around) as u32;
    let top_index = positions.len() as u32 - 1;
    let mut triangles = Vec::new();
    for k in 0..around {
        triangles.push([0, ring(0, k + 1), ring(0, k)]);
        triangles.push([
            top_index,
            ring(profile.len() - 1, k),
            ring(profile.len() - 1, k + 1),
        ]);
        for r in 0..profile.len() - 1 {
            triangles.push([ring(r, k), ring(r, k + 1), ring(r + 1, k + 1)]);
            triangles.push([ring(r, k), ring(r + 1, k + 1), ring(r + 1, k)]);
        }
    }
    (positions, triangles)
}

/// A capsule of radius 1 and cylinder length `length`: a conformal map squeezes its ends by
/// about `exp(-length)` in area.
pub fn capsule(around: usize, length: f64) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let cap_rings = around / 4;
    let cylinder_rings = (length / (std::f64::consts::TAU / around as f64)).ceil() as usize;
    let mut profile = Vec::new();
    for r in 1..=cap_rings {
        let angle = r as f64 / cap_rings as f64 * std::f64::consts::FRAC_PI_2;
        profile.push((angle.sin(), -angle.cos()));
    }
    for r in 1..cylinder_rings {
        profile.push((1.0, length * r as f64 / cylinder_rings as f64));
    }
    for r in (1..=cap_rings).rev() {
        let angle = r as f64 / cap_rings as f64 * std::f64::consts::FRAC_PI_2;
        profile.push((angle.sin(), length + angle.cos()));
    }
    revolution(around, &profile, -1.0, length + 1.0)
}

/// An icosphere pushed out into `arms` long thin arms of length `length` along fixed
/// directions: a star-shaped body whose arm tips a conformal map would squeeze away.
pub fn starfish(levels: usize, length: f64) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let (mut positions, triangles) = icosphere(levels);
    let arms = [
        DVec3::X,
        DVec3::NEG_X,
        DVec3::Y,
        DVec3::new(0.3, -1.0, 0.2).normalize(),
        DVec3::Z,
    ];
    for p in positions.iter_mut() {
        let reach: f64 = arms.iter().map(|a| p.dot(*a).max(0.0).powi(24)).sum();
        *p *= 1.0 + length * reach;
    }
    (positions, triangles)
}

/// A torus with `major × minor` quads split in two.
pub fn torus(major: usize, minor: usize) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut positions = Vec::new();
    for i in 0..major {
        let u = i as f64 * std::f64::consts::TAU / major as f64;
        for j in 0..minor {
            let v = j as f64 * std::f64::consts::TAU / minor as f64;
            let radius = 2.0 + v.cos();
            positions.push(DVec3::new(radius * u.cos(), radius * u.sin(), v.sin()));
        }
    }
    let index = |i: usize, j: usize| ((i % major) * minor + j % minor) as u32;
    let mut triangles = Vec::new();
    for i in 0..major {
        for j in 0..minor {
            let (a, b, c, d) = (
                index(i, j),
                index(i + 1, j),
                index(i + 1, j + 1),
                index(i, j + 1),
            );
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    (positions, triangles)
}

/// An icosphere with `handles` (1 or 2) pairs of opposite faces, around ±X and ±Y, each
/// replaced by a triangular tube between them: genus `handles`.
pub fn sphere_with_handles(handles: usize) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let (positions, mut triangles) = icosphere(2);
    let centroid = |f: [u32; 3]| f.iter().map(|&v| positions[v as usize]).sum::<DVec3>();
    let nearest = |triangles: &[[u32; 3]], direction: DVec3| {
        (0..triangles.len())
            .max_by(|&x, &y| {
                let (cx, cy) = (centroid(triangles[x]), centroid(triangles[y]));
                cx.dot(direction).total_cmp(&cy.dot(direction))
            })
            .unwrap()
    };
    for direction in [DVec3::X, DVec3::Y].into_iter().take(handles) {
        let near = triangles.remove(nearest(&triangles, direction));
        let second = triangles.remove(nearest(&triangles, -direction));
        let far = [second[0], second[2], second[1]];
        for k in 0..3 {
            let (a, b) = (near[k], near[(k + 1) % 3]);
            let (c, d) = (far[k], far[(k + 1) % 3]);
            triangles.push([a, b, d]);
            triangles.push([a, d, c]);
        }
    }
    (positions, triangles)
}
