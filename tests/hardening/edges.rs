//! Inputs at the edges of f64: each file gives a diagnostic, or a run with a
//! finite, defined outcome, no NaN anywhere, and no hang.

use std::time::{Duration, Instant};

use navsim::solver::{simulate_with, Limits};

use crate::support::{assert_summary_defined, NoNan};

/// Far more than any of these runs needs in a debug build; a hang fails.
const WALL_LIMIT: Duration = Duration::from_secs(20);

/// Steps a run may take here, so a debug build stays quick; a run that
/// reaches it ends as `numerical_error` (`step_limit`), a defined outcome.
const MAX_STEPS: u64 = 200_000;

/// `(what, scenario body)`: each goes into `scenario "edge" { … }`.
const EDGES: &[(&str, &str)] = &[
    (
        "tiny axes near the path",
        "robot point_mass { start = (5, 5) }  target { center = (25, 25) radius = 0.5 }  d_max = 1
         ellipse { center = (15, 15.5)  axes = (1e-300, 1e-300) }",
    ),
    (
        "tiny axes exactly on the path",
        "robot point_mass { start = (5, 5) }  target { center = (25, 25) radius = 0.5 }  d_max = 1
         ellipse { center = (15, 15)  axes = (1e-300, 1e-300) }",
    ),
    (
        "huge axes far away",
        "robot point_mass { start = (5, 5) }  target { center = (25, 25) radius = 0.5 }  d_max = 1
         ellipse { center = (0, 3e300)  axes = (1e300, 1e300) }",
    ),
    (
        "huge axes covering the start",
        "robot point_mass { start = (5, 5) }  target { center = (25, 25) radius = 0.5 }  d_max = 1
         ellipse { center = (0, 0)  axes = (1e300, 1e300) }",
    ),
    (
        "huge and tiny axes together",
        "robot point_mass { start = (5, 5) }  target { center = (25, 25) radius = 0.5 }  d_max = 1
         ellipse { center = (15, 1e300)  axes = (1e300, 1e-300) }",
    ),
    (
        "coordinates of 1e15, steps below their ulp",
        "robot point_mass { start = (1e15, 1e15) }
         target { center = (1e15 + 20, 1e15 + 20) radius = 0.5 }  d_max = 1
         ellipse { center = (1e15 + 10, 1e15 + 10.5)  axes = (1, 2) }
         solver rk4 { dt = 0.01  t_max = 100 }",
    ),
    (
        "a run of 1e15 units",
        "robot point_mass { start = (0, 0) }  target { center = (1e15, 1e15) radius = 0.5 }
         d_max = 1  ellipse { center = (5e14, 5e14)  axes = (3, 2) }",
    ),
    (
        "d_max of 1e-12",
        "robot point_mass { start = (5, 5) }  target { center = (25, 25) radius = 0.5 }
         d_max = 1e-12  ellipse { center = (15, 15.2)  axes = (2, 1) angle = 30deg }",
    ),
    (
        "an obstacle's own d_max of 1e-12 with a protective radius",
        "robot point_mass { start = (5, 5) radius = 0.5 }
         target { center = (25, 25) radius = 0.5 }  d_max = 1
         ellipse { center = (15, 15.2)  axes = (2, 1)  d_max = 1e-12 }",
    ),
    (
        "speed of 1e300",
        "robot point_mass { start = (5, 5) speed = 1e300 }
         target { center = (25, 25) radius = 0.5 }  d_max = 1
         ellipse { center = (15, 15.5)  axes = (2, 1) }",
    ),
    (
        "dt of 1e-300",
        "robot point_mass { start = (5, 5) }  target { center = (25, 25) radius = 0.5 }
         d_max = 1  solver rk4 { dt = 1e-300  t_max = 1e300 }",
    ),
    (
        "dopri5 with tolerances of 1e-300",
        "robot point_mass { start = (5, 5) }  target { center = (25, 25) radius = 0.5 }
         d_max = 1  ellipse { center = (15, 15.5)  axes = (2, 1) }
         solver dopri5 { rtol = 1e-300  atol = 1e-300  t_max = 1e300 }",
    ),
    (
        "arm with a link of 1e-300 and far target",
        "robot rp_arm { link = 1e-300  start = (4, 4) }
         target { center = (1e15, -1e15) radius = 0.5 }  d_max = 1e-12",
    ),
    (
        "arm with max_extension of 1e300",
        "robot rp_arm { link = 5  start = (4.3, 8.4)  max_extension = 1e300 }
         target { center = (-9.3, -1.9) radius = 0.5 }  d_max = 1.5",
    ),
];

#[test]
fn f64_edges_give_a_diagnostic_or_a_defined_finite_outcome() {
    let limits = Limits {
        max_steps: MAX_STEPS,
        ..Limits::default()
    };
    let mut ran = 0;
    for (what, body) in EDGES {
        let text = format!("scenario \"edge\" {{\n{body}\n}}\n");
        let Ok(compiled) = navsim::model::compile("edge.nav", text.as_bytes()) else {
            continue;
        };
        for scenario in &compiled.file.scenarios {
            let started = Instant::now();
            let mut watch = NoNan::default();
            let summary = simulate_with(scenario, &limits, &mut watch);
            assert!(
                started.elapsed() < WALL_LIMIT,
                "{what}: took {:?}",
                started.elapsed()
            );
            assert!(watch.samples >= 1, "{what}: no sample at all");
            assert!(
                summary.stats.steps <= MAX_STEPS,
                "{what}: past the step cap"
            );
            assert_summary_defined(&summary);
            ran += 1;
        }
    }
    // The tiny axes (below 1e-150) and the start inside a 1e300 ellipse are
    // diagnostics today, the rest run; if validation grows to reject more of
    // them, they still count as handled.
    assert!(
        ran >= 8,
        "only {ran} edge scenarios ran: the test lost its teeth"
    );
}
