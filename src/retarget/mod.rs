//! Retargeting: cages for a template and a target built with the same options, embedded
//! geometry carried from one to the other with mean value coordinates (then, if asked for,
//! fitted to the target's skin, see [`skin_fit`]), and the fit measured.

pub mod fit;
pub mod region;
pub mod skin_fit;

use crate::cage::layout::{match_layouts, BodyLayout, PartMatch};
use crate::cage::{build_cage_for_rig, build_cage_with_layout, Cage, CageError, CageOptions};
use crate::mesh::Mesh;
use crate::mvc::{map_points, MvcError};
use crate::progress::Progress;
use crate::repair::{
    repair_together, sphere_map_of, CageOnSkin, RepairOptions, RepairReport, SphereStats,
};
use crate::skeleton::{CageSkeleton, Skeleton};
use crate::sphere::SphereMap;
use crate::Error;
use fit::{inside_flags, inside_flags_after_moves, measure_fit, share_inside, share_of, FitReport};
use glam::DVec3;
use region::body_region;
use skin_fit::{fit_to_skin, SkinFitReport};
use std::time::Instant;

/// A character: its skin, its rest skeleton, the end joints its cage is capped at and those
/// of the paper's fit region.
#[derive(Clone, Copy)]
pub struct Character<'a> {
    pub skin: &'a Mesh,
    pub rig: &'a Skeleton,
    pub end_joints: &'a [usize],
    /// The wrists, ankles and head whose subtrees the fit's region (the paper's torso, arms
    /// and legs, [`region::body_region`]) leaves out: `end_joints` itself unless the cage
    /// follows the hands and feet to their tips ([`crate::skeleton::whole_body_end_joints`]).
    pub region_end_joints: &'a [usize],
}

/// Wall-clock seconds of each stage.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timings {
    /// Building (and repairing) the template's cage; one build may serve several retargets.
    pub template_cage: f64,
    pub target_cage: f64,
    /// Spherical parameterizations and the joint repair, when asked for.
    pub repair: f64,
    pub map: f64,
    pub skin_fit: f64,
    pub measure: f64,
}

/// Everything a retarget produced.
#[derive(Debug, Clone)]
pub struct Retargeted {
    pub template_cage: Cage,
    pub target_cage: Cage,
    /// What the repair did to each cage, when asked for.
    pub template_repair: Option<(RepairReport, Option<SphereStats>)>,
    pub target_repair: Option<(RepairReport, Option<SphereStats>)>,
    /// The template skin's vertices mapped into the target (the template's topology).
    pub mapped_skin: Vec<DVec3>,
    /// The embedded points mapped into the target (and fitted to its skin, when asked for),
    /// in input order.
    pub mapped_embedded: Vec<DVec3>,
    pub fit: FitReport,
    /// Per template skin vertex: whether it is in the region `fit` measures the mapped skin on
    /// (torso, arms and legs), so pictures of the fit can show the same region.
    pub fit_region: Vec<bool>,
    /// Share of the mapped embedded points inside the target skin (None without embedded points).
    pub embedded_inside: Option<f64>,
    /// The same share straight from the mean value mapping, before the skin fit.
    pub embedded_inside_mapped: Option<f64>,
    /// What the skin fit did, when asked for and there were embedded points.
    pub skin_fit: Option<SkinFitReport>,
    /// Share of the embedded points inside the template skin, before mapping.
    pub embedded_inside_template: Option<f64>,
    /// The template's parts matched to the target's, with their cage joints (empty when the
    /// cages were built by the caller, [`retarget_with_cages`]).
    pub part_match: Vec<PartMatch>,
    pub timings: Timings,
}

/// A character's cage as a retarget uses it: built, repaired when asked for, and what that took.
#[derive(Debug, Clone)]
pub struct BuiltCage {
    pub cage: Cage,
    /// What the repair did, when the cage was repaired.
    pub repair: Option<(RepairReport, Option<SphereStats>)>,
    /// Wall-clock seconds of the build and the repair.
    pub seconds: f64,
}

/// Builds `character`'s cage with `options` (to repair it for a retarget, use [`repair_pair`]).
pub fn build_character_cage(
    character: Character,
    options: &CageOptions,
    progress: Progress,
) -> Result<BuiltCage, Error> {
    let started = Instant::now();
    let (_, cage) = build_cage_for_rig(
        character.skin,
        character.rig,
        character.end_joints,
        options,
        progress,
    )?;
    Ok(BuiltCage {
        cage,
        repair: None,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// Builds both cages with `options` (and repairs them when `repair` is given), maps the
/// template skin and `embedded` into the target, fits the mapped `embedded` to the target's
/// skin when `skin_fit` gives a radius (see [`retarget_with_cages`]) and measures the fit.
/// The rigs may differ (names, joint order, joints inside a segment): the cages correspond
/// through the body layout ([`crate::cage::layout`]); bodies with different parts are an
/// error naming the part.
pub fn retarget(
    template: Character,
    target: Character,
    embedded: &[DVec3],
    options: &CageOptions,
    repair: Option<&RepairOptions>,
    skin_fit: Option<f64>,
    progress: Progress,
) -> Result<Retargeted, Error> {
    retarget_mapped(
        template,
        target,
        &[],
        embedded,
        options,
        repair,
        skin_fit,
        progress,
    )
}

/// [`retarget`] with an explicit joint map: each `(template joint, target joint)` pair (rig
/// joint indices, both on their cage skeletons) makes the target's part through that joint
/// the part of the template's joint, overriding the automatic match.
#[allow(clippy::too_many_arguments)]
pub fn retarget_mapped(
    template: Character,
    target: Character,
    joint_map: &[(usize, usize)],
    embedded: &[DVec3],
    options: &CageOptions,
    repair: Option<&RepairOptions>,
    skin_fit: Option<f64>,
    progress: Progress,
) -> Result<Retargeted, Error> {
    check_skin_fit(skin_fit)?;
    let matched = match_parts(template, target, joint_map, options)?;
    let template_cage = build_matched_cage(template, &matched.template, options, progress)?;
    let target_cage = build_matched_cage(target, &matched.target, options, progress)?;
    let (template_cage, target_cage) = match repair {
        None => (template_cage, target_cage),
        Some(repair) => {
            let (repaired_template, repaired_target) = repair_pair(
                template,
                &template_cage.cage,
                target,
                &target_cage.cage,
                repair,
                progress,
            )?;
            // Keep the build times; the repair's own time is in its report.
            (
                BuiltCage {
                    seconds: template_cage.seconds,
                    ..repaired_template
                },
                BuiltCage {
                    seconds: target_cage.seconds,
                    ..repaired_target
                },
            )
        }
    };
    let mut result = retarget_with_cages(
        template,
        template_cage,
        target,
        target_cage,
        embedded,
        skin_fit,
        progress,
    )?;
    result.part_match = matched.parts;
    Ok(result)
}

/// A character's cage skeleton and body layout.
pub struct LaidOut {
    pub skeleton: CageSkeleton,
    pub layout: BodyLayout,
}

/// Both characters laid out with their parts matched.
pub struct MatchedParts {
    pub template: LaidOut,
    pub target: LaidOut,
    pub parts: Vec<PartMatch>,
}

/// Lays out both characters (the target's parts forced by `joint_map`, see
/// [`retarget_mapped`]) and matches their parts; bodies with different parts are
/// [`CageError::BodiesDiffer`].
pub fn match_parts(
    template: Character,
    target: Character,
    joint_map: &[(usize, usize)],
    options: &CageOptions,
) -> Result<MatchedParts, Error> {
    let template_skeleton = CageSkeleton::new(template.rig, template.end_joints)?;
    let target_skeleton = CageSkeleton::new(target.rig, target.end_joints)?;
    let template_layout = BodyLayout::new(
        &template_skeleton,
        template.skin.positions(),
        options.sections,
    );
    let on_cage = |skeleton: &CageSkeleton, rig: &Skeleton, joint: usize, side: &str| {
        skeleton.node_of_joint(joint).ok_or_else(|| {
            Error::Argument(format!(
                "joint map: {side} joint {} is not on the paths to the end joints",
                rig.name(joint)
            ))
        })
    };
    let given = joint_map
        .iter()
        .map(|&(from, to)| {
            let from = on_cage(&template_skeleton, template.rig, from, "template")?;
            let to = on_cage(&target_skeleton, target.rig, to, "target")?;
            Ok((to, template_layout.node_parts[from]))
        })
        .collect::<Result<Vec<_>, Error>>()?;
    let target_layout = BodyLayout::with_parts(
        &target_skeleton,
        target.skin.positions(),
        options.sections,
        &given,
    );
    let parts = match_layouts(
        (&template_skeleton, &template_layout),
        (&target_skeleton, &target_layout),
    )
    .map_err(CageError::BodiesDiffer)?;
    Ok(MatchedParts {
        template: LaidOut {
            skeleton: template_skeleton,
            layout: template_layout,
        },
        target: LaidOut {
            skeleton: target_skeleton,
            layout: target_layout,
        },
        parts,
    })
}

/// Builds a character's cage with its matched layout.
fn build_matched_cage(
    character: Character,
    laid_out: &LaidOut,
    options: &CageOptions,
    progress: Progress,
) -> Result<BuiltCage, Error> {
    let started = Instant::now();
    let cage = build_cage_with_layout(
        character.skin,
        &laid_out.skeleton,
        &laid_out.layout,
        options,
        progress,
    )?;
    Ok(BuiltCage {
        cage,
        repair: None,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// [`retarget`] with both cages already built (and, if wanted, repaired together with
/// [`repair_pair`]), so one template cage serves many unrepaired targets: maps the template
/// skin and `embedded` from `template_cage` into `target_cage` (which must have the same
/// connectivity) and measures the fit. With `skin_fit`, a radius as a fraction of the target
/// skin's diagonal, the mapped embedded points are then fitted to the target's skin
/// ([`skin_fit`]; [`skin_fit::DEFAULT_RADIUS`] is the usual choice).
pub fn retarget_with_cages(
    template: Character,
    template_cage: BuiltCage,
    target: Character,
    target_cage: BuiltCage,
    embedded: &[DVec3],
    skin_fit: Option<f64>,
    progress: Progress,
) -> Result<Retargeted, Error> {
    check_skin_fit(skin_fit)?;
    let mut timings = Timings {
        template_cage: template_cage.seconds,
        target_cage: target_cage.seconds,
        ..Timings::default()
    };
    let (template_cage, template_repair) = (template_cage.cage, template_cage.repair);
    let (target_cage, target_repair) = (target_cage.cage, target_cage.repair);
    let sphere_seconds = |r: &Option<(RepairReport, Option<SphereStats>)>| {
        r.as_ref()
            .and_then(|(_, stats)| stats.as_ref())
            .map_or(0.0, |stats| stats.seconds)
    };
    let repair_seconds = template_repair
        .as_ref()
        .or(target_repair.as_ref())
        .map_or(0.0, |(r, _)| r.seconds);
    timings.repair =
        repair_seconds + sphere_seconds(&template_repair) + sphere_seconds(&target_repair);
    check_same_connectivity(&template_cage, &target_cage)?;
    let started = Instant::now();
    let points: Vec<DVec3> = template
        .skin
        .positions()
        .iter()
        .chain(embedded)
        .copied()
        .collect();
    let mut mapped = map_points(
        &template_cage.positions,
        &template_cage.triangles,
        &target_cage.positions,
        &points,
        progress,
    )?;
    let mapped_embedded = mapped.split_off(template.skin.positions().len());
    timings.map = started.elapsed().as_secs_f64();
    let has_embedded = !embedded.is_empty();
    let started = Instant::now();
    let fitted = skin_fit.filter(|_| has_embedded).map(|radius| {
        fit_to_skin(
            &mapped,
            target.skin,
            &mapped_embedded,
            radius * target.skin.diagonal(),
        )
    });
    timings.skin_fit = started.elapsed().as_secs_f64();
    let started = Instant::now();
    // The fit and the inside shares are independent: side by side they keep both cores busy.
    let (fit, inside) = rayon::join(
        || {
            let region_of =
                |c: &Character| body_region(c.rig, c.region_end_joints, c.skin.positions());
            let (template_region, target_region) =
                rayon::join(|| region_of(&template), || region_of(&target));
            let fit = measure_fit(
                template.skin,
                &template_region,
                &mapped,
                target.skin,
                &target_region,
                &progress,
            );
            fit.map(|fit| (fit, template_region))
        },
        || {
            let fitted_points = fitted.as_ref().map(|(points, _)| points.as_slice());
            inside_shares(
                embedded,
                &mapped_embedded,
                fitted_points,
                template.skin,
                target.skin,
            )
        },
    );
    let (fit, template_region) = fit?;
    let (mapped_embedded, skin_fit) = match fitted {
        Some((points, report)) => (points, Some(report)),
        None => (mapped_embedded, None),
    };
    timings.measure = started.elapsed().as_secs_f64();
    Ok(Retargeted {
        template_cage,
        target_cage,
        template_repair,
        target_repair,
        mapped_skin: mapped,
        mapped_embedded,
        fit,
        fit_region: template_region,
        embedded_inside: inside.fitted,
        embedded_inside_mapped: inside.mapped,
        skin_fit,
        embedded_inside_template: inside.template,
        part_match: Vec::new(),
        timings,
    })
}

/// Shares of the embedded points inside the skins; all `None` without embedded points.
struct InsideShares {
    /// Inside the target skin as mapped.
    mapped: Option<f64>,
    /// Inside the target skin after the skin fit (as mapped without one).
    fitted: Option<f64>,
    /// Inside the template skin, before mapping.
    template: Option<f64>,
}

/// The [`InsideShares`] of `embedded` (in the template), mapped into the target as
/// `mapped_embedded` and, with a skin fit, moved to `fitted`.
fn inside_shares(
    embedded: &[DVec3],
    mapped_embedded: &[DVec3],
    fitted: Option<&[DVec3]>,
    template: &Mesh,
    target: &Mesh,
) -> InsideShares {
    if embedded.is_empty() {
        return InsideShares {
            mapped: None,
            fitted: None,
            template: None,
        };
    }
    let (mapped_flags, in_template) = rayon::join(
        || inside_flags(mapped_embedded, target),
        || share_inside(embedded, template),
    );
    let mapped = share_of(&mapped_flags);
    let fitted = fitted.map_or(mapped, |points| {
        share_of(&inside_flags_after_moves(
            points,
            mapped_embedded,
            &mapped_flags,
            target,
        ))
    });
    InsideShares {
        mapped: Some(mapped),
        fitted: Some(fitted),
        template: Some(in_template),
    }
}

/// Repairs a template's and a target's cages together so they keep corresponding vertex for
/// vertex (see [`crate::repair::repair_together`]); repaired one by one they would not, and a
/// mean value mapping between them breaks. The seconds of each result include both skins'
/// spherical parameterizations and the joint repair.
pub fn repair_pair(
    template: Character,
    template_cage: &Cage,
    target: Character,
    target_cage: &Cage,
    options: &RepairOptions,
    progress: Progress,
) -> Result<(BuiltCage, BuiltCage), Error> {
    let started = Instant::now();
    let template_sphere = sphere_map_of(template.skin, progress)?;
    let target_sphere = sphere_map_of(target.skin, progress)?;
    let cages = [
        CageOnSkin {
            skin: template.skin,
            sphere: template_sphere.as_ref().map(|(map, _)| map),
            cage: template_cage,
        },
        CageOnSkin {
            skin: target.skin,
            sphere: target_sphere.as_ref().map(|(map, _)| map),
            cage: target_cage,
        },
    ];
    let stats = |sphere: &Option<(SphereMap, SphereStats)>| sphere.as_ref().map(|(_, s)| *s);
    let (template_stats, target_stats) = (stats(&template_sphere), stats(&target_sphere));
    let mut repaired = repair_together(&cages, options, progress)?.into_iter();
    let seconds = started.elapsed().as_secs_f64();
    let mut next = |stats| {
        repaired
            .next()
            .map(|(cage, report)| BuiltCage {
                cage,
                repair: Some((report, stats)),
                seconds,
            })
            .ok_or_else(|| {
                Error::Argument("the repair returned fewer cages than it was given".into())
            })
    };
    Ok((next(template_stats)?, next(target_stats)?))
}

/// A skin fit radius must be a fraction of the diagonal in (1e-9, 1].
fn check_skin_fit(radius: Option<f64>) -> Result<(), Error> {
    match radius {
        Some(r) if !(r > 1e-9 && r <= 1.0) => Err(Error::Argument(format!(
            "skin fit radius {r} must be a fraction of the diagonal within (1e-9, 1]"
        ))),
        _ => Ok(()),
    }
}

/// The two cages must have the same triangles for their vertices to correspond.
pub fn check_same_connectivity(template: &Cage, target: &Cage) -> Result<(), MvcError> {
    if template.positions.len() != target.positions.len() {
        return Err(MvcError::CageVertexCountMismatch {
            expected: template.positions.len(),
            actual: target.positions.len(),
        });
    }
    if template.triangles.len() != target.triangles.len() {
        return Err(MvcError::CageTriangleCountMismatch {
            expected: template.triangles.len(),
            actual: target.triangles.len(),
        });
    }
    match template
        .triangles
        .iter()
        .zip(&target.triangles)
        .position(|(a, b)| a != b)
    {
        Some(index) => Err(MvcError::CageTriangleMismatch {
            index,
            expected: template.triangles[index],
            actual: target.triangles[index],
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample_data::{character, END_JOINTS};

    #[test]
    fn a_built_cage_serves_a_retarget_as_given() {
        let (skin, rig) = character("template").unwrap();
        let ends = rig.find_all(&END_JOINTS).unwrap();
        let template = Character {
            skin: &skin,
            rig: &rig,
            end_joints: &ends,
            region_end_joints: &ends,
        };
        let built = build_character_cage(
            template,
            &CageOptions::with_density(4, 2, 1),
            Progress::none(),
        )
        .unwrap();
        assert!(built.repair.is_none() && built.seconds > 0.0);
        let given = BuiltCage {
            seconds: 123.0,
            ..built.clone()
        };
        // Into itself: mean value coordinates reproduce every point.
        let result = retarget_with_cages(
            template,
            given.clone(),
            template,
            given,
            &[],
            Some(skin_fit::DEFAULT_RADIUS),
            Progress::none(),
        )
        .unwrap();
        assert_eq!(result.template_cage.positions, built.cage.positions);
        assert_eq!(result.timings.template_cage, 123.0);
        let worst = skin
            .positions()
            .iter()
            .zip(&result.mapped_skin)
            .map(|(a, b)| a.distance(*b))
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-6 * skin.diagonal(),
            "identity retarget moved a vertex by {worst}"
        );
        assert_eq!(result.embedded_inside, None);
    }
}
