//! A fleet's geometry: robots starting inside each other (an error: the
//! run would begin with a collision), target centres too close for both
//! robots to reach them (a warning: the run is legal, and shows it).

use super::super::diagnostics::{self as diag, Diagnostic};
use super::super::lower::{Lowered, LoweredRobot};

/// Every pair `(i, j)` with `j < i`, in source order.
fn pairs(fleet: &[LoweredRobot]) -> impl Iterator<Item = (&LoweredRobot, &LoweredRobot)> {
    fleet
        .iter()
        .enumerate()
        .flat_map(move |(i, second)| fleet[..i].iter().map(move |first| (first, second)))
}

/// Reports robots whose disks overlap or touch at the start.
pub(super) fn check_overlaps(scenario: &Lowered, error: &mut dyn FnMut(Diagnostic)) {
    for (first, second) in pairs(&scenario.fleet) {
        let (a, b) = (&first.robot, &second.robot);
        let reach = a.robot.radius + b.robot.radius;
        if (a.robot.start - b.robot.start).norm() <= reach {
            error(diag::robots_overlap_at_start(
                second.start_span,
                first.start_span,
                (&b.label, &a.label),
            ));
        }
    }
}

/// Warns about target centres closer than the two robots' radii.
pub(super) fn warn_targets(scenario: &Lowered, report: &mut dyn FnMut(Diagnostic)) {
    for (first, second) in pairs(&scenario.fleet) {
        let (a, b) = (&first.robot, &second.robot);
        let reach = a.robot.radius + b.robot.radius;
        let gap = (a.target.center - b.target.center).norm();
        if gap < reach {
            report(diag::targets_too_close(
                second.target_span,
                first.target_span,
                (&b.label, &a.label),
                (gap, reach),
            ));
        }
    }
}
