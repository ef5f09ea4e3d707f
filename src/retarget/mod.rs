//! Retargeting: cages for a template and a target built with the same options, embedded
//! geometry carried from one to the other with mean value coordinates, and the fit measured.

pub mod fit;
pub mod region;

use crate::cage::{build_cage_for_rig, Cage, CageOptions};
use crate::mesh::Mesh;
use crate::mvc::{map_points, MvcError};
use crate::progress::Progress;
use crate::repair::{repair_together, CageOnSkin, RepairOptions, RepairReport, SphereStats};
use crate::sphere::SphereMap;
use crate::skeleton::Skeleton;
use crate::Error;
use fit::{measure_fit, share_inside, FitReport};
use glam::DVec3;
use region::body_region;
use std::time::Instant;

/// A character: its skin, its rest skeleton and the end joints its cage is capped at.
#[derive(Clone, Copy)]
pub struct Character<'a> {
    pub skin: &'a Mesh,
    pub rig: &'a Skeleton,
    pub end_joints: &'a [usize],
}

/// Wall-clock seconds of each stage.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timings {
    pub template_cage: f64,
    pub target_cage: f64,
    /// Spherical parameterizations and the joint repair, when asked for.
    pub repair: f64,
    pub map: f64,
    pub measure: f64,
}

/// Everything a retarget produced.
#[derive(Debug, Clone)]
pub struct Retargeted {
    pub template_cage: Cage,
    pub target_cage: Cage,
    /// What the repair did to each cage, when asked for.
    pub template_repair: Option<(RepairReport, SphereStats)>,
    pub target_repair: Option<(RepairReport, SphereStats)>,
    /// The template skin's vertices mapped into the target (the template's topology).
    pub mapped_skin: Vec<DVec3>,
    /// The embedded points mapped into the target, in input order.
    pub mapped_embedded: Vec<DVec3>,
    pub fit: FitReport,
    /// Share of the mapped embedded points inside the target skin (None without embedded points).
    pub embedded_inside: Option<f64>,
    /// Share of the embedded points inside the template skin, before mapping.
    pub embedded_inside_template: Option<f64>,
    pub timings: Timings,
}

/// Builds both cages with `options` (and repairs them when `repair` is given), maps the
/// template skin and `embedded` into the target and measures the fit. The two rigs must give
/// cages of the same connectivity.
pub fn retarget(
    template: Character,
    target: Character,
    embedded: &[DVec3],
    options: &CageOptions,
    repair: Option<&RepairOptions>,
    progress: Progress,
) -> Result<Retargeted, Error> {
    let mut timings = Timings::default();
    let started = Instant::now();
    let (_, template_cage) = build_cage_for_rig(template.skin, template.rig, template.end_joints, options, progress)?;
    timings.template_cage = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let (_, target_cage) = build_cage_for_rig(target.skin, target.rig, target.end_joints, options, progress)?;
    timings.target_cage = started.elapsed().as_secs_f64();
    check_same_connectivity(&template_cage, &target_cage)?;
    let started = Instant::now();
    let (template_cage, target_cage, template_repair, target_repair) = match repair {
        None => (template_cage, target_cage, None, None),
        Some(repair) => {
            let [(t, tr, ts), (g, gr, gs)] = repair_pair(template.skin, &template_cage, target.skin, &target_cage, repair, progress)?;
            (t, g, Some((tr, ts)), Some((gr, gs)))
        }
    };
    timings.repair = started.elapsed().as_secs_f64();
    check_same_connectivity(&template_cage, &target_cage)?;
    let started = Instant::now();
    let points: Vec<DVec3> = template.skin.positions().iter().chain(embedded).copied().collect();
    let mut mapped = map_points(&template_cage.positions, &template_cage.triangles, &target_cage.positions, &points, progress)?;
    let mapped_embedded = mapped.split_off(template.skin.positions().len());
    timings.map = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let template_region = body_region(template.rig, template.end_joints, template.skin.positions());
    let target_region = body_region(target.rig, target.end_joints, target.skin.positions());
    let fit = measure_fit(template.skin, &template_region, &mapped, target.skin, &target_region, &progress)?;
    let has_embedded = !embedded.is_empty();
    let embedded_inside = has_embedded.then(|| share_inside(&mapped_embedded, target.skin));
    let embedded_inside_template = has_embedded.then(|| share_inside(embedded, template.skin));
    timings.measure = started.elapsed().as_secs_f64();
    Ok(Retargeted {
        template_cage,
        target_cage,
        template_repair,
        target_repair,
        mapped_skin: mapped,
        mapped_embedded,
        fit,
        embedded_inside,
        embedded_inside_template,
        timings,
    })
}

/// Repairs a template's and a target's cages together so they keep corresponding (see
/// [`crate::repair::repair_together`]).
fn repair_pair(
    template_skin: &Mesh,
    template_cage: &Cage,
    target_skin: &Mesh,
    target_cage: &Cage,
    options: &RepairOptions,
    progress: Progress,
) -> Result<[(Cage, RepairReport, SphereStats); 2], Error> {
    let sphere_of = |skin: &Mesh| -> Result<(SphereMap, SphereStats), Error> {
        let started = Instant::now();
        let sphere = SphereMap::new(skin.positions(), skin.triangles(), progress)?;
        let stats = SphereStats {
            seconds: started.elapsed().as_secs_f64(),
            smallest_relative_area: sphere.smallest_relative_area(),
            inverted_triangles: sphere.inverted_triangles(),
        };
        Ok((sphere, stats))
    };
    let (template_sphere, template_stats) = sphere_of(template_skin)?;
    let (target_sphere, target_stats) = sphere_of(target_skin)?;
    let cages = [
        CageOnSkin { skin: template_skin, sphere: &template_sphere, cage: template_cage },
        CageOnSkin { skin: target_skin, sphere: &target_sphere, cage: target_cage },
    ];
    let mut repaired = repair_together(&cages, options, progress)?.into_iter();
    let mut next = |stats| repaired.next().map(|(cage, report)| (cage, report, stats)).ok_or_else(|| Error::Argument("repair lost a cage".into()));
    Ok([next(template_stats)?, next(target_stats)?])
}

/// The two cages must have the same triangles for their vertices to correspond.
pub fn check_same_connectivity(template: &Cage, target: &Cage) -> Result<(), MvcError> {
    if template.positions.len() != target.positions.len() {
        return Err(MvcError::CageVertexCountMismatch { expected: template.positions.len(), actual: target.positions.len() });
    }
    if template.triangles.len() != target.triangles.len() {
        return Err(MvcError::CageTriangleCountMismatch { expected: template.triangles.len(), actual: target.triangles.len() });
    }
    match template.triangles.iter().zip(&target.triangles).position(|(a, b)| a != b) {
        Some(index) => Err(MvcError::CageTriangleMismatch {
            index,
            expected: template.triangles[index],
            actual: target.triangles[index],
        }),
        None => Ok(()),
    }
}
