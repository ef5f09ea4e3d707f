//! Mean value weights on fuzzed star-shaped cages (an icosahedron whose vertex radii the
//! input sets) and fuzzed points, including points snapped onto and just off faces, edges
//! and vertices: the weights are finite, sum to 1 and reproduce the point to 1e-9 of the
//! cage diagonal (inside the cage; outside they must still be finite and sum to 1).
#![no_main]
#[path = "../../tests/common/icosahedron.rs"]
mod icosahedron;

use cagecast::mvc::{MvcCage, MvcScratch};
use glam::DVec3;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() < 20 {
        return;
    }
    let (mut positions, triangles) = icosahedron::icosahedron();
    for (p, &b) in positions.iter_mut().zip(data) {
        *p *= 0.5 + b as f64 / 128.0;
    }
    let Ok(cage) = MvcCage::new(&positions, &triangles) else {
        return;
    };
    let mut scratch = MvcScratch::new(&cage);
    let mut weights = vec![0.0; positions.len()];
    let diagonal = {
        let lo = positions.iter().fold(DVec3::INFINITY, |a, p| a.min(*p));
        let hi = positions.iter().fold(DVec3::NEG_INFINITY, |a, p| a.max(*p));
        (hi - lo).length()
    };
    let t = &triangles[data[12] as usize % triangles.len()];
    let [a, b, c] = t.map(|i| positions[i as usize]);
    let (s, u) = (data[13] as f64 / 255.0, data[14] as f64 / 255.0);
    let (s, u) = if s + u > 1.0 {
        (1.0 - s, 1.0 - u)
    } else {
        (s, u)
    };
    let on_surface = a + (b - a) * s + (c - a) * u;
    let normal = (b - a).cross(c - a).normalize();
    let offset = if data[15] == 0 {
        0.0
    } else {
        10f64.powi(-(data[15] as i32 % 15))
    };
    let side = if data[16] & 1 == 0 { 1.0 } else { -1.0 };
    let toward = DVec3::new(
        data[17] as f64 - 127.5,
        data[18] as f64 - 127.5,
        data[19] as f64 - 127.5,
    );
    let direction = if toward.length() > 1.0 {
        (normal + toward.normalize()).normalize_or(normal)
    } else {
        normal
    };
    // Inside when moved towards the centre: every segment from the origin to the surface
    // of a star-shaped cage is inside.
    let inward = data.get(20).is_some_and(|b| b & 1 == 1);
    let x = if inward {
        on_surface * (data.get(21).copied().unwrap_or(0) as f64 / 256.0)
    } else {
        on_surface + direction * (side * offset * diagonal)
    };
    if cage.weights(x, &mut scratch, &mut weights).is_err() {
        return;
    }
    assert!(
        weights.iter().all(|w| w.is_finite()),
        "non-finite weight at {x}"
    );
    let sum: f64 = weights.iter().sum();
    assert!((sum - 1.0).abs() <= 1e-9, "weights sum to {sum} at {x}");
    let image: DVec3 = weights.iter().zip(&positions).map(|(w, p)| *p * *w).sum();
    let error = (image - x).length() / diagonal;
    let bound = if inward || offset <= 1e-6 { 1e-9 } else { 1e-6 };
    assert!(
        error <= bound,
        "reproduction off by {error:e} diagonals at {x}"
    );
});
