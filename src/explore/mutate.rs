//! Local mutations of a field: one obstacle moved, resized or rotated, or
//! the start or the target moved, always within the rules `navsim gen`
//! samples by (our reading of the paper's Assumption 1, see `gen`): every
//! sensing disk (radius `max(a, b) + d_max`) keeps `gap` from every other,
//! from the start and the target disk, from the workspace border and from
//! the arm's link, and semi-axes stay in gen's range. Numbers are rounded as
//! gen rounds them, so the text written later is exactly the model run now.

use crate::gen::{round_to, GenSettings, RandomStream};
use crate::model::{Robot, Scenario, Vec2};

/// Draws a mutation may take before it gives up on a parent.
const ATTEMPTS: usize = 32;
/// The largest shift of an obstacle's centre, per coordinate.
const OBSTACLE_SHIFT: f64 = 1.0;
/// The largest shift of the start or the target, per coordinate.
const POINT_SHIFT: f64 = 2.0;
/// The largest rotation, radians.
const ROTATION: f64 = 0.5;
/// A semi-axis is multiplied by a factor in this range.
const RESIZE: std::ops::Range<f64> = 0.6..1.5;

/// A valid mutant of `parent`, preferring to change obstacle `focus` (the
/// one the robot came closest to); `None` when no draw was valid.
pub(super) fn mutate(
    parent: &Scenario,
    focus: Option<usize>,
    settings: &GenSettings,
    random: &mut RandomStream,
) -> Option<Scenario> {
    (0..ATTEMPTS).find_map(|_| {
        let mut mutant = parent.clone();
        change(&mut mutant, focus, settings, random);
        (mutant != *parent && respects_assumption_1(&mutant, settings)).then_some(mutant)
    })
}

fn change(
    scenario: &mut Scenario,
    focus: Option<usize>,
    settings: &GenSettings,
    random: &mut RandomStream,
) {
    let count = scenario.obstacles.len();
    let operation = random.count(0..=4);
    if operation >= 3 || count == 0 {
        let shift = shift(random, POINT_SHIFT);
        let point = if operation == 4 {
            &mut scenario.target.center
        } else {
            start(&mut scenario.robot)
        };
        *point = round_point(*point + shift);
        return;
    }
    let index = match focus.filter(|&index| index < count) {
        Some(index) if random.count(0..=1) == 0 => index,
        _ => random.count(0..=count - 1),
    };
    let obstacle = &mut scenario.obstacles[index];
    match operation {
        0 => obstacle.center = round_point(obstacle.center + shift(random, OBSTACLE_SHIFT)),
        1 => {
            let (smallest, largest) = settings.semi_axes;
            let factor = random.in_range(RESIZE);
            let axis = if random.count(0..=1) == 0 {
                &mut obstacle.semi_axes.x
            } else {
                &mut obstacle.semi_axes.y
            };
            *axis = round_to((*axis * factor).clamp(smallest, largest), 100.0);
        }
        _ => {
            let turned = obstacle.angle + random.in_range(-ROTATION..ROTATION);
            obstacle.angle = round_to(turned.rem_euclid(std::f64::consts::PI), 1000.0);
        }
    }
}

fn shift(random: &mut RandomStream, largest: f64) -> Vec2 {
    Vec2::new(
        random.in_range(-largest..largest),
        random.in_range(-largest..largest),
    )
}

fn round_point(point: Vec2) -> Vec2 {
    Vec2::new(round_to(point.x, 100.0), round_to(point.y, 100.0))
}

fn start(robot: &mut Robot) -> &mut Vec2 {
    match robot {
        Robot::PointMass(point) => &mut point.start,
        Robot::RpArm(arm) => &mut arm.start,
    }
}

/// Whether `scenario` keeps the rules gen samples by (module docs). Pairs
/// are checked directly: explore's fields hold a few dozen disks at most.
pub(super) fn respects_assumption_1(scenario: &Scenario, settings: &GenSettings) -> bool {
    let gap = settings.gap;
    let mut disks = vec![
        (scenario.robot.start(), 0.0),
        (scenario.target.center, scenario.target.radius),
    ];
    disks.extend(scenario.obstacles.iter().map(|obstacle| {
        let d_max = obstacle.effective_d_max(scenario.d_max);
        (obstacle.center, obstacle.semi_axes.max() + d_max)
    }));
    let workspace = &scenario.workspace;
    let inside = |&(center, radius): &(Vec2, f64)| {
        workspace.contains(center - Vec2::repeat(radius))
            && workspace.contains(center + Vec2::repeat(radius))
    };
    let link_clear = |&(center, radius): &(Vec2, f64)| match &scenario.robot {
        Robot::PointMass(_) => true,
        Robot::RpArm(arm) => center.norm() >= arm.link + scenario.d_max + radius + gap,
    };
    let apart = disks.iter().enumerate().all(|(i, &(center, radius))| {
        disks[i + 1..]
            .iter()
            .all(|&(other, other_radius)| (center - other).norm() >= radius + other_radius + gap)
    });
    let (smallest, largest) = settings.semi_axes;
    let sizes = scenario.obstacles.iter().all(|obstacle| {
        let axes = obstacle.semi_axes;
        axes.min() >= smallest && axes.max() <= largest
    });
    apart && sizes && disks.iter().all(|disk| inside(disk) && link_clear(disk))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gen::{generate, RobotKind};

    #[test]
    fn sampled_fields_respect_the_rules_and_so_do_their_mutants() {
        for robot in [RobotKind::PointMass, RobotKind::RpArm] {
            let settings = GenSettings {
                obstacles: "5..=15".parse().expect("a count"),
                robot,
                ..GenSettings::default()
            };
            for index in 0..20 {
                let field = generate(&settings, index).expect("a field").scenario;
                assert!(respects_assumption_1(&field, &settings), "field {index}");
                let mut random = RandomStream::new(7, index as u64);
                for _ in 0..20 {
                    let mutant = mutate(&field, Some(0), &settings, &mut random)
                        .expect("a crowded field still has valid mutants");
                    assert!(respects_assumption_1(&mutant, &settings));
                    assert_ne!(mutant, field, "a mutant differs from its parent");
                    assert_eq!(mutant.obstacles.len(), field.obstacles.len());
                }
            }
        }
    }

    #[test]
    fn overlapping_sensing_disks_break_the_rules() {
        let settings = GenSettings::default();
        let mut field = generate(&settings, 3).expect("a field").scenario;
        let first = field.obstacles[0].center;
        field.obstacles[1].center = first + Vec2::new(0.5, 0.0);
        assert!(!respects_assumption_1(&field, &settings));
    }
}
