//! How the command line takes a repair's outcome: `--allow-residual` and `--repair-rounds`,
//! shared by `cage`, `retarget` and `demo`. A repair that leaves faces meeting is an error
//! naming the pairs (1-based faces of the written cage OBJ, their joints) unless residuals
//! are allowed.

use cagecast::cage::Cage;
use cagecast::repair::{describe_residual, residual_pairs, RepairOptions, RepairReport};
use cagecast::skeleton::Skeleton;

/// Why a repair worked in 3D only, for the messages that say so.
pub const WHY_NO_SPHERE_MAP: &str = "as the skin has handles (genus > 0) and so no sphere map";

/// How a repair that leaves faces meeting is taken.
#[derive(clap::Args)]
pub struct RepairOutcomeArgs {
    /// Accept a repair that leaves pairs of cage faces intersecting or touching: write the
    /// outputs, warn, and exit 0. Without it such a repair is an error (exit code 1, no output).
    #[arg(long = "allow-residual")]
    pub allow_residual: bool,
    /// Stop the repair after this many rounds (default: no limit; rounds go on while the
    /// problems fall).
    #[arg(long = "repair-rounds")]
    pub repair_rounds: Option<u32>,
}

impl RepairOutcomeArgs {
    /// The repair's options: the library's defaults (the search goes on until the sphere folds
    /// are gone too, for whole-body cages as for the others), with `--repair-rounds`.
    pub fn options(&self) -> RepairOptions {
        RepairOptions {
            max_iterations: self.repair_rounds.unwrap_or(u32::MAX),
            ..RepairOptions::default()
        }
    }

    /// `Err` naming the remaining pairs (1-based faces of the written cage OBJ, their joints)
    /// when `report` is incomplete and residuals are not allowed; with `--allow-residual` the
    /// same text as a warning on stderr. Without a sphere map (`sphere_map` false: the skin
    /// has handles) the text says that the repair worked in 3D only, and why.
    pub fn check(
        &self,
        which: &str,
        cage: &Cage,
        report: &RepairReport,
        sphere_map: bool,
        rig: &Skeleton,
    ) -> Result<(), String> {
        if report.is_complete() {
            return Ok(());
        }
        let text = describe_residual(
            &residual_pairs(cage),
            report.after.degenerate_faces,
            &|joint| rig.name(joint).to_string(),
            &|face| (face + 1).to_string(),
        );
        let how = if sphere_map {
            String::new()
        } else {
            format!(", repaired in 3D only {WHY_NO_SPHERE_MAP}")
        };
        let text = format!("{which}: {text} (faces numbered from 1 as in the cage OBJ){how}");
        if self.allow_residual {
            eprintln!("cagecast: warning: {text}; written anyway (--allow-residual)");
            Ok(())
        } else {
            Err(format!(
                "repair incomplete: {text}; nothing was written (--allow-residual writes the cage anyway)"
            ))
        }
    }
}
