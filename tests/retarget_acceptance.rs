//! Acceptance of retargeting on the bundled characters at (8,8,4), template = `template`:
//! fit of the mapped template skin (paper's Table 2 measure), the identity baseline, the share
//! of mapped muscle vertices inside the target skin (after the skin fit; the share straight
//! from the mean value mapping is printed beside it), determinism over thread counts, and
//! with whole-body cages (fingers, toes, head) the fit over the whole skin, fingers included,
//! with the paper's region as good as with capped cages.
//! Heavy: run with `cargo test --release`.

#[path = "common/sample_data.rs"]
mod sample_data;

use cagecast::cage::CageOptions;
use cagecast::io::obj::read_obj;
use cagecast::progress::Progress;
use cagecast::repair::RepairOptions;
use cagecast::retarget::{retarget, skin_fit, Character, Retargeted};
use cagecast::skeleton::whole_body_end_joints;
use sample_data::{character, folder, END_JOINTS};

/// The cage's end joints: the wrists, ankles and head, or (`Body::Whole`) the hands and feet
/// followed to their tips, the paper's region still capped at the wrists, ankles and head.
#[derive(Clone, Copy, PartialEq)]
enum Body {
    PapersRegion,
    Whole,
}

fn run(name: &str, repair: bool, threads: usize) -> Retargeted {
    run_body(name, Body::PapersRegion, repair, threads)
}

const TARGETS: [&str; 4] = ["muscular", "fat", "chubby", "slim_female"];

/// The repaired retargets to each target with cages capped at wrists, ankles and head, made
/// once for the tests that look at them.
fn capped_retargets() -> &'static [Retargeted] {
    static RETARGETS: std::sync::OnceLock<Vec<Retargeted>> = std::sync::OnceLock::new();
    RETARGETS.get_or_init(|| TARGETS.iter().map(|name| run(name, true, 2)).collect())
}

fn run_body(name: &str, body: Body, repair: bool, threads: usize) -> Retargeted {
    let (template_skin, template_rig) = character("template").unwrap();
    let (skin, rig) = character(name).unwrap();
    let (ends_t, ends) = (
        template_rig.find_all(&END_JOINTS).unwrap(),
        rig.find_all(&END_JOINTS).unwrap(),
    );
    let cage_ends = |rig, ends: &[usize]| match body {
        Body::PapersRegion => ends.to_vec(),
        Body::Whole => whole_body_end_joints(rig, ends),
    };
    let (cage_ends_t, cage_ends_f) = (cage_ends(&template_rig, &ends_t), cage_ends(&rig, &ends));
    let muscles = read_obj(&folder().join("template_muscles.obj"))
        .unwrap()
        .positions;
    let template = Character {
        skin: &template_skin,
        rig: &template_rig,
        end_joints: &cage_ends_t,
        region_end_joints: &ends_t,
    };
    let target = Character {
        skin: &skin,
        rig: &rig,
        end_joints: &cage_ends_f,
        region_end_joints: &ends,
    };
    let repair = repair.then(RepairOptions::default);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        retarget(
            template,
            target,
            &muscles,
            &CageOptions::with_density(8, 8, 4),
            repair.as_ref(),
            Some(skin_fit::DEFAULT_RADIUS),
            Progress::none(),
        )
    })
    .unwrap()
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes in a debug build; run with cargo test --release"
)]
fn repaired_retargets_fit_every_character() {
    for (name, r) in TARGETS.iter().zip(capped_retargets()) {
        let f = &r.fit;
        let (mean, max) = (
            f.percent(f.mapped_to_target.mean),
            f.percent(f.mapped_to_target.max),
        );
        let identity = f.percent(f.identity_to_target.mean);
        let inside = 100.0 * r.embedded_inside.unwrap();
        let mapped_inside = 100.0 * r.embedded_inside_mapped.unwrap();
        let largest_move = f.percent(r.skin_fit.unwrap().largest_move);
        println!(
            "{name}: Metro mean {mean:.3}% max {max:.3}% (identity {identity:.3}%), muscles inside {inside:.2}% \
             ({mapped_inside:.2}% before the skin fit, largest move {largest_move:.3}%)"
        );
        let whole = &f.whole_skin;
        println!(
            "{name}: whole skin Metro mean {:.3}% max {:.3}%, back {:.3}% / {:.3}%",
            f.percent(whole.mapped_to_target.mean),
            f.percent(whole.mapped_to_target.max),
            f.percent(whole.target_to_mapped.mean),
            f.percent(whole.target_to_mapped.max)
        );
        assert!(
            whole.mapped_to_target.count > f.mapped_to_target.count
                && whole.mapped_to_target.max >= f.mapped_to_target.max
                && whole.target_to_mapped.max >= f.target_to_mapped.max,
            "{name}: the whole skin's samples include the region's"
        );
        assert!(mean <= 0.30, "{name}: mean {mean}% of the diagonal");
        assert!(max <= 2.5, "{name}: max {max}% of the diagonal");
        assert!(
            mean < identity,
            "{name}: the mapping must beat leaving the template unchanged"
        );
        assert_eq!(
            r.embedded_inside_template,
            Some(1.0),
            "the muscle pack lies inside the template"
        );
        assert!(
            inside >= 99.5,
            "{name}: {inside}% of the muscle vertices inside"
        );
        assert!(
            inside >= mapped_inside,
            "{name}: the skin fit must not push muscles out"
        );
        assert!(largest_move <= 1.0, "{name}: the skin fit is a correction, not a reshaping ({largest_move}% of the diagonal)");
        let (target_repair, _) = r.target_repair.as_ref().unwrap();
        assert_eq!(
            (
                target_repair.after.sphere_folds,
                target_repair.after.intersecting_pairs
            ),
            (0, 0),
            "{name}: the joint repair leaves a clean target cage"
        );
        assert_eq!(target_repair.after.degenerate_faces, 0);
    }
}

/// The paper's-region fit (worst of both directions, mean and max in % of the diagonal) of the
/// default retarget when issue 13 asked for whole-body cages: commit 2f670d9's `cagecast
/// retarget --repair --end-joints hand_l,hand_r,foot_l,foot_r,head` at (8,8,4). The margins
/// are narrow: the whole-body figures measured with 1.3.4 are 0.7% (fat's max) to 14% below.
const FIT_WHEN_FILED: [(&str, f64, f64); 4] = [
    ("muscular", 0.084128, 0.738220),
    ("fat", 0.080851, 0.742953),
    ("chubby", 0.101683, 1.084241),
    ("slim_female", 0.071638, 0.754765),
];

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes in a debug build; run with cargo test --release"
)]
fn whole_body_retargets_fit_the_whole_skin_fingers_included() {
    for (name, capped) in TARGETS.iter().zip(capped_retargets()) {
        let whole_body = run_body(name, Body::Whole, true, 2);
        let f = &whole_body.fit;
        let whole = &f.whole_skin;
        let worst = |a: f64, b: f64| f.percent(a.max(b));
        let (whole_mean, whole_max) = (
            worst(whole.mapped_to_target.mean, whole.target_to_mapped.mean),
            worst(whole.mapped_to_target.max, whole.target_to_mapped.max),
        );
        let region = |r: &Retargeted| {
            let f = &r.fit;
            (
                f.percent(f.mapped_to_target.mean.max(f.target_to_mapped.mean)),
                f.percent(f.mapped_to_target.max.max(f.target_to_mapped.max)),
            )
        };
        let (region_mean, region_max) = region(&whole_body);
        let (capped_mean, capped_max) = region(capped);
        println!(
            "{name}: whole body: whole skin mean {whole_mean:.3}% max {whole_max:.3}%, paper's region \
             mean {region_mean:.4}% max {region_max:.3}% (capped cage: {capped_mean:.4}% / {capped_max:.3}%)"
        );
        assert!(whole_mean <= 0.15, "{name}: whole-skin mean {whole_mean}%");
        assert!(whole_max <= 1.5, "{name}: whole-skin max {whole_max}%");
        assert!(
            whole.mapped_to_target.count > f.mapped_to_target.count,
            "{name}: the region is the paper's, not the whole body"
        );
        // The paper's region fits as well as with the cage capped at wrists, ankles and head,
        // within how much the repair's seed moves these figures. Measured: means -0.5% to
        // +0.2%, maxima -2.1% to +0.1%.
        assert!(
            region_mean <= 1.05 * capped_mean && region_max <= 1.05 * capped_max,
            "{name}: the paper's region fits worse with the whole-body cage"
        );
        // ... and no worse than the default retarget did when the whole body was asked for
        // (issue 13).
        let (_, filed_mean, filed_max) = FIT_WHEN_FILED.iter().find(|f| f.0 == *name).unwrap();
        assert!(
            region_mean <= *filed_mean && region_max <= *filed_max,
            "{name}: the paper's region fits worse than before whole-body cages: mean \
             {region_mean}% (was {filed_mean}%), max {region_max}% (was {filed_max}%)"
        );
        for (which, repaired) in [
            ("template", &whole_body.template_repair),
            ("target", &whole_body.target_repair),
        ] {
            let (report, _) = repaired.as_ref().unwrap();
            assert!(
                report.is_clean(),
                "{name}: the joint repair leaves the whole-body {which} cage clean: {:?}",
                report.after
            );
        }
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes in a debug build; run with cargo test --release"
)]
fn output_is_the_same_on_one_and_two_threads() {
    let (one, two) = (run("chubby", true, 1), run("chubby", true, 2));
    assert_eq!(one.target_cage.positions, two.target_cage.positions);
    assert_eq!(one.mapped_skin, two.mapped_skin);
    assert_eq!(one.mapped_embedded, two.mapped_embedded);
    assert_eq!(one.fit, two.fit);
}
