//! The CBF filter's step ends keep its barriers (issue 11): rk4 re-does a
//! step that breaks `R_l + B ≥ e^{−γh} (R_l + B)` in halves, so no step end
//! lies deeper than `B` inside an obstacle. The two fields are contacts
//! measured before it did (see each file's header): sliding round the tip of
//! a slender ellipse, rk4's truncation error took `R_l` past −1e-9.

use navsim::dynamics::laws::cbf::STEP_MARGIN;
use navsim::model::{compile, Scenario};
use navsim::solver::{simulate, EventKind, Recorder, Summary};

fn fixture(name: &str) -> Scenario {
    let path = format!("tests/fixtures/cbf/{name}.nav");
    let text = std::fs::read(&path).unwrap();
    compile(&path, &text).unwrap().file.scenarios.remove(0)
}

/// Runs the field and checks what the sub-steps promise: it converges,
/// slides along an obstacle (its closest approach is within 1e-9 of it),
/// and every step end is outside or at most `B` (plus rounding) inside,
/// on the unchanged grid `n · dt`.
fn assert_rounds_the_tip(name: &str, dt: f64) -> Summary {
    let scenario = fixture(name);
    let mut recorder = Recorder::default();
    let summary = simulate(&scenario, &mut recorder);
    assert!(
        summary.result.outcome.is_converged(),
        "{name}: {:?}",
        summary.result.outcome
    );
    assert_slides_within_the_margin(name, &summary, &recorder);
    let collided = recorder
        .events
        .iter()
        .any(|e| matches!(e.kind, EventKind::Collision { .. }));
    assert!(!collided, "{name}");
    let (last, grid) = recorder.samples.split_last().unwrap();
    for (n, sample) in grid.iter().enumerate() {
        assert_eq!(sample.t, n as f64 * dt, "{name}: sample {n} off the grid");
    }
    assert_eq!(last.t, summary.final_time);
    summary
}

/// The run slid along an obstacle (its closest approach is within 1e-9 of
/// it), and no step end lies deeper than `B` (plus rounding) inside one.
fn assert_slides_within_the_margin(name: &str, summary: &Summary, recorder: &Recorder) {
    let closest = summary.result.clearance.as_ref().unwrap();
    assert!(
        closest.min_r < 1e-9,
        "{name}: never slid along a boundary: {closest:?}"
    );
    let deepest = recorder
        .samples
        .iter()
        .map(|s| s.min_r)
        .fold(f64::INFINITY, f64::min);
    assert!(
        deepest >= -STEP_MARGIN - 1e-13,
        "{name}: a step end at R = {deepest:e}"
    );
}

#[test]
fn gen_0316_rounds_the_slender_tip_without_contact() {
    let summary = assert_rounds_the_tip("slender_tip", 0.01);
    let closest = summary.result.clearance.unwrap();
    assert_eq!(closest.obstacle.index, Some(1));
}

#[test]
fn at_gamma_4_gen_0217_rounds_the_slender_tip_without_contact() {
    let summary = assert_rounds_the_tip("gamma_4", 0.01);
    let closest = summary.result.clearance.unwrap();
    assert_eq!(closest.obstacle.index, Some(7));
}

/// dopri5 rejects a step that passes its error test but breaks the barrier
/// check, as rk4 re-does one: `examples/dopri5.nav` under `cbf` ended a step
/// at `R_2 = −5.9e-10` before (inside the collision rule's −1e-9, not the
/// margin `B`).
#[test]
fn dopri5_keeps_the_barriers_to_the_margin_too() {
    let text = std::fs::read("examples/dopri5.nav").unwrap();
    let mut scenario = compile("dopri5.nav", &text)
        .unwrap()
        .file
        .scenarios
        .remove(0);
    assert_eq!(scenario.solver.method_name(), "dopri5");
    scenario.law = navsim::model::Law::Cbf { gamma: 1.0 };
    let mut recorder = Recorder::default();
    let summary = simulate(&scenario, &mut recorder);
    assert!(
        summary.result.outcome.is_converged(),
        "{:?}",
        summary.result.outcome
    );
    assert_slides_within_the_margin("dopri5", &summary, &recorder);
    assert!(summary.stats.rejected > 0);
}
