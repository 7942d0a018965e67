//! Integration tests of `navsim explore`: what it writes compiles cleanly
//! and fails again, minimally; it does not depend on the thread count; its
//! exit statuses; and the counterexamples kept in `examples/` still fail.

use std::path::{Path, PathBuf};
use std::process::Output;

use navsim::explore::FailureKind;
use navsim::model::{compile, Scenario};
use navsim::solver::simulate;

// The batch tests' helpers for running the binary; this binary uses a few.
#[allow(dead_code)]
#[path = "batch/support.rs"]
mod support;
use support::{names_in, navsim, stderr};

fn nav_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("the directory lists")
        .map(|entry| entry.expect("an entry").path())
        .filter(|path| path.extension().is_some_and(|extension| extension == "nav"))
        .collect();
    files.sort();
    files
}

/// The failure kind a file's name ends in: `003_collision.nav` → collision.
fn kind_in_name(path: &Path) -> FailureKind {
    let stem = path
        .file_stem()
        .and_then(|stem| stem.to_str())
        .expect("a name");
    let kind = stem.split_once('_').expect("NNN_KIND").1;
    FailureKind::ALL
        .into_iter()
        .find(|candidate| candidate.name() == kind)
        .unwrap_or_else(|| panic!("{} names no failure kind", path.display()))
}

/// The file's one scenario; the file must compile with no warning.
fn compiled_without_warnings(path: &Path) -> Scenario {
    let bytes = std::fs::read(path).expect("the file reads");
    let compiled = compile(&path.display().to_string(), &bytes)
        .unwrap_or_else(|errors| panic!("{} does not compile: {errors}", path.display()));
    assert!(
        compiled.warnings.is_empty(),
        "{} warns: {}",
        path.display(),
        compiled.warnings
    );
    compiled
        .file
        .only_scenario()
        .unwrap_or_else(|error| panic!("{}: {error}", path.display()))
}

fn failure_kind(scenario: &Scenario) -> Option<FailureKind> {
    FailureKind::of(&simulate(scenario, &mut ()).result.outcome)
}

fn explore(dir: &Path, out: &str, extra: &[&str]) -> Output {
    let mut args = vec!["explore", "--runs", "128", "--seed", "1", "--out", out];
    args.extend_from_slice(extra);
    navsim(dir, &args)
}

#[test]
fn every_file_compiles_cleanly_fails_again_minimally_and_jobs_do_not_matter() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let one = explore(dir.path(), "one", &["--jobs", "1"]);
    assert!(one.status.success(), "{}", stderr(&one));
    let two = explore(dir.path(), "two", &["--jobs", "2"]);
    assert!(two.status.success(), "{}", stderr(&two));

    let files = nav_files(&dir.path().join("one"));
    assert!(!files.is_empty(), "128 runs of seed 1 find a failure");
    let names = |sub: &str| names_in(&dir.path().join(sub));
    assert_eq!(names("one"), names("two"));
    for name in names("one") {
        let read = |sub: &str| std::fs::read(dir.path().join(sub).join(&name)).expect("reads");
        assert!(
            read("one") == read("two"),
            "{name} differs between --jobs 1 and 2"
        );
    }

    for path in &files {
        let (scenario, kind) = reproduced(dir.path(), path);
        assert_one_minimal(&scenario, kind, path);
        let text = std::fs::read_to_string(path).expect("reads");
        for needed in [
            "# Outcome: ",
            "# Class: ",
            "# Found: seed 1, run ",
            "# Reproduce: navsim run ",
        ] {
            assert!(text.contains(needed), "{} lacks {needed:?}", path.display());
        }
    }

    let summary = std::fs::read_to_string(dir.path().join("one/summary.jsonl")).expect("reads");
    let rows: Vec<serde_json::Value> = summary
        .lines()
        .map(|line| serde_json::from_str(line).expect("JSON"))
        .collect();
    assert_eq!(rows.len(), files.len());
    for (row, path) in rows.iter().zip(&files) {
        let file = path.file_name().and_then(|name| name.to_str());
        assert_eq!(row["file"].as_str(), file);
        assert_eq!(row["kind"].as_str(), Some(kind_in_name(path).name()));
        let obstacles = compiled_without_warnings(path).obstacles.len();
        assert_eq!(row["obstacles"].as_u64(), Some(obstacles as u64));
    }
    let markdown = std::fs::read_to_string(dir.path().join("one/summary.md")).expect("reads");
    assert!(markdown.contains("| collision |"), "{markdown}");
}

#[test]
fn a_found_failure_exits_3_only_with_fail_on_found() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let found = navsim(
        dir.path(),
        &[
            "explore",
            "--runs",
            "96",
            "--seed",
            "1",
            "--fail-on-found",
            "--out",
            "found",
        ],
    );
    assert_eq!(found.status.code(), Some(3), "{}", stderr(&found));
    assert!(!nav_files(&dir.path().join("found")).is_empty());
}

#[test]
fn bad_usage_exits_2_and_a_bad_law_exits_1() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let both = navsim(
        dir.path(),
        &["explore", "--runs", "5", "--time", "3", "--out", "x"],
    );
    assert_eq!(both.status.code(), Some(2), "{}", stderr(&both));
    std::fs::create_dir(dir.path().join("full")).expect("a directory");
    std::fs::write(dir.path().join("full/notes.txt"), "keep").expect("a file");
    let full = navsim(dir.path(), &["explore", "--runs", "5", "--out", "full"]);
    assert_eq!(full.status.code(), Some(2));
    assert!(stderr(&full).contains("is not empty"), "{}", stderr(&full));
    let law = navsim(
        dir.path(),
        &["explore", "--runs", "5", "--law", "papr", "--out", "law"],
    );
    assert_eq!(law.status.code(), Some(1), "{}", stderr(&law));
    let kinds = navsim(
        dir.path(),
        &["explore", "--kinds", "crash", "--out", "kinds"],
    );
    assert_eq!(kinds.status.code(), Some(2));
    let arm_fleet = navsim(
        dir.path(),
        &[
            "explore", "--robot", "rp_arm", "--robots", "2", "--out", "arm",
        ],
    );
    assert_eq!(arm_fleet.status.code(), Some(2), "{}", stderr(&arm_fleet));
    assert!(stderr(&arm_fleet).contains("a fleet (--robots > 1) is made of point masses"));
    // A refused search creates no directory.
    for out in ["x", "law", "kinds", "arm"] {
        assert!(!dir.path().join(out).exists(), "{out} was created");
    }
}

#[test]
fn a_chosen_law_is_written_into_every_file() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let law = r#"paper { turn = "gradient" }"#;
    let output = explore(dir.path(), "gradient", &["--law", law]);
    assert!(output.status.success(), "{}", stderr(&output));
    let markdown = std::fs::read_to_string(dir.path().join("gradient/summary.md")).expect("reads");
    assert!(markdown.contains(&format!("Law `{law}`")), "{markdown}");
    for path in nav_files(&dir.path().join("gradient")) {
        let scenario = compiled_without_warnings(&path);
        assert_eq!(scenario.law.to_string(), law, "{}", path.display());
    }
}

/// The file's scenario and the failure its name gives, after checking that
/// it compiles cleanly, `navsim run` exits 3 on it and it fails that way.
fn reproduced(dir: &Path, path: &Path) -> (Scenario, FailureKind) {
    let kind = kind_in_name(path);
    let scenario = compiled_without_warnings(path);
    let run = navsim(dir, &["run", &path.display().to_string(), "--headless"]);
    assert_eq!(
        run.status.code(),
        Some(3),
        "{}: {}",
        path.display(),
        stderr(&run)
    );
    assert_eq!(failure_kind(&scenario), Some(kind), "{}", path.display());
    (scenario, kind)
}

/// Every part of `scenario` is needed: without any one ellipse, wall or
/// robot of a fleet of several, it no longer fails with `kind`.
fn assert_one_minimal(scenario: &Scenario, kind: FailureKind, path: &Path) {
    let mut fewer: Vec<(String, Scenario)> = Vec::new();
    for skip in 0..scenario.obstacles.len() {
        let mut candidate = scenario.clone();
        candidate.obstacles.remove(skip);
        fewer.push((format!("obstacle #{skip}"), candidate));
    }
    for skip in 0..scenario.walls.len() {
        let mut candidate = scenario.clone();
        candidate.walls.remove(skip);
        fewer.push((format!("wall #{skip}"), candidate));
    }
    if scenario.fleet.len() > 1 {
        for skip in 0..scenario.fleet.len() {
            let mut candidate = scenario.clone();
            candidate.fleet.remove(skip);
            if skip == 0 {
                let first = &candidate.fleet[0];
                candidate.robot = navsim::model::Robot::PointMass(first.robot.clone());
                candidate.target = first.target.clone();
            }
            fewer.push((format!("robot #{skip}"), candidate));
        }
    }
    for (what, candidate) in fewer {
        assert_ne!(
            failure_kind(&candidate),
            Some(kind),
            "{}: {what} is not needed",
            path.display()
        );
    }
}

/// Explores fields of `gen --shapes`, `--moving` and `--robots` (one law
/// other than the paper's among walls): every file compiles cleanly, `run`
/// reproduces its failure, it is 1-minimal over every kind of part, and it
/// keeps the kind of part its search was about.
#[test]
fn fields_with_walls_moving_obstacles_and_fleets_shrink_and_round_trip() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let walls = "--seed 1 --obstacles 3..6 --shapes segment,arc";
    let searches = [
        ("walls", walls.to_owned(), "width = "),
        ("apf", format!("{walls} --law apf"), "law apf"),
        (
            "moving",
            "--seed 3 --obstacles 3..6 --moving 0.5".to_owned(),
            "* t)",
        ),
        (
            "fleet",
            "--seed 2 --obstacles 0..=2 --robots 4".to_owned(),
            "target {",
        ),
    ];
    for (out, settings, shown) in searches {
        let mut args = vec!["explore", "--runs", "32", "--jobs", "2", "--out", out];
        args.extend(settings.split_whitespace());
        let explored = navsim(dir.path(), &args);
        assert!(explored.status.success(), "{out}: {}", stderr(&explored));
        let files = nav_files(&dir.path().join(out));
        assert!(!files.is_empty(), "{out}: 32 runs find a failure");
        let mut shows = false;
        for path in &files {
            let (scenario, kind) = reproduced(dir.path(), path);
            assert_one_minimal(&scenario, kind, path);
            shows |= std::fs::read_to_string(path)
                .expect("reads")
                .contains(shown);
        }
        assert!(shows, "{out}: some file shows {shown:?}");
    }
    let fleet = compiled_without_warnings(&nav_files(&dir.path().join("fleet"))[0]);
    assert!(
        fleet.fleet.len() > 1,
        "two robots are needed for that collision"
    );
}

/// Under the CBF filter a fleet is explored; the RP arm is refused.
#[test]
fn the_cbf_filter_explores_fleets_and_refuses_the_rp_arm() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let cases = [
        ("--robots", "2", 0, ""),
        ("--robot", "rp_arm", 1, "the RP arm runs the paper's law"),
    ];
    for (flag, value, status, says) in cases {
        let args = [
            "explore", "--runs", "8", flag, value, "--law", "cbf", "--out", value,
        ];
        let output = navsim(dir.path(), &args);
        assert_eq!(output.status.code(), Some(status), "{}", stderr(&output));
        assert!(stderr(&output).contains(says), "{}", stderr(&output));
        assert_eq!(dir.path().join(value).exists(), status == 0, "{value}");
    }
}

/// The three smallest failures found are kept as examples: a change that
/// "fixes" the law shows up here.
#[test]
fn the_counterexamples_in_examples_still_fail() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/counterexamples");
    let files = nav_files(&dir);
    assert_eq!(files.len(), 3, "three counterexamples are kept");
    for path in files {
        let scenario = compiled_without_warnings(&path);
        assert_eq!(
            failure_kind(&scenario),
            Some(kind_in_name(&path)),
            "{}",
            path.display()
        );
    }
}
