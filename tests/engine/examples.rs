//! Every example file: snapshots of its summary and downsampled trajectory,
//! and agreement between rk4 and dopri5.

use std::path::PathBuf;

use navsim::cli::trajectory::TrajectoryCsv;
use navsim::model::{self, Robot, Scenario, SolverSettings, Vec2};
use navsim::number::Sig;
use navsim::solver::{simulate, EventKind, ObstacleNames, Recorder, Sampling, Summary};

/// Every scenario of every `examples/*.nav`, as `(file stem, scenario)`.
fn examples() -> Vec<(String, Scenario)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("examples/ exists")
        .map(|entry| entry.expect("readable entry").path())
        .filter(|path| path.extension().is_some_and(|e| e == "nav"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 4, "{paths:?}");
    paths
        .iter()
        .flat_map(|path| {
            let bytes = std::fs::read(path).expect("readable example");
            let name = path.display().to_string();
            let compiled = model::compile(&name, &bytes).unwrap_or_else(|d| panic!("{d}"));
            let stem = path
                .file_stem()
                .expect("file name")
                .to_string_lossy()
                .into_owned();
            compiled
                .file
                .scenarios
                .into_iter()
                .map(move |s| (stem.clone(), s))
        })
        .collect()
}

fn in_snapshot_dir(assertion: impl FnOnce()) {
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/snapshots"));
    settings.set_prepend_module_to_snapshot(true);
    settings.bind(assertion);
}

/// Every number of a JSON value rounded to 6 significant digits.
fn rounded(value: serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match value {
        Value::Number(n) if n.is_f64() => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            let text = format!("{:.5e}", x);
            serde_json::from_str(&text).unwrap_or(Value::String(text))
        }
        Value::Array(items) => Value::Array(items.into_iter().map(rounded).collect()),
        Value::Object(map) => {
            Value::Object(map.into_iter().map(|(k, v)| (k, rounded(v))).collect())
        }
        other => other,
    }
}

fn summary_snapshot(summary: &Summary) -> serde_json::Value {
    let mut value = serde_json::to_value(summary).expect("summary serialises");
    value["wall_time"] = serde_json::Value::String("[redacted]".to_owned());
    rounded(value)
}

/// Every 100th CSV row (and the events and the last row), 6 significant digits.
fn downsampled_trajectory(scenario: &Scenario) -> String {
    let mut buffer = Vec::new();
    let names = ObstacleNames::new(scenario);
    let mut csv = TrajectoryCsv::new(&mut buffer, names, 100, Sampling::Steps);
    simulate(scenario, &mut csv);
    csv.close().expect("writes to memory");
    let text = String::from_utf8(buffer).expect("CSV is UTF-8");
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default().to_owned();
    let rows = lines.map(|line| {
        line.split(',')
            .map(|field| match field.parse::<f64>() {
                Ok(x) => Sig(x).to_string(),
                Err(_) => field.to_owned(),
            })
            .collect::<Vec<_>>()
            .join(",")
    });
    std::iter::once(header)
        .chain(rows)
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn every_example_matches_its_snapshots() {
    for (stem, scenario) in examples() {
        let summary = simulate(&scenario, &mut ());
        let name = format!("{stem}__{}", scenario.name);
        in_snapshot_dir(|| {
            insta::assert_json_snapshot!(format!("{name}__summary"), summary_snapshot(&summary));
            insta::assert_snapshot!(
                format!("{name}__trajectory"),
                downsampled_trajectory(&scenario)
            );
        });
    }
}

/// The five laws of docs/laws.md, as `--law` takes them.
const LAWS: [&str; 5] = [
    "paper",
    "paper { turn = \"gradient\" }",
    "apf",
    "cbf",
    "navigation",
];

/// Every point-mass example under each law (the arm runs only the paper's):
/// one line per run with its outcome, path length and ratio and closest
/// approach, numbers to 6 significant digits as `navsim run` prints them.
#[test]
fn every_law_on_every_point_mass_example_matches_its_snapshot() {
    let mut lines = Vec::new();
    for (stem, scenario) in examples() {
        if !matches!(scenario.robot, Robot::PointMass(_)) {
            continue;
        }
        for spec in LAWS {
            let law = model::parse_law(spec).expect("a law");
            let summary = simulate(
                &Scenario {
                    law,
                    ..scenario.clone()
                },
                &mut (),
            );
            let ratio = summary
                .result
                .path_ratio
                .map_or("-".to_owned(), |r| Sig(r).to_string());
            let closest = summary.result.clearance.map_or("-".to_owned(), |c| {
                format!("{} to {}", Sig(c.min_r), c.obstacle.name)
            });
            lines.push(format!(
                "{stem}/{} under {spec}: {}; path {} (ratio {ratio}); min R {closest}",
                scenario.name,
                summary.result.outcome,
                Sig(summary.result.path_length),
            ));
        }
    }
    assert!(lines.len() >= 5 * 6, "{lines:?}");
    in_snapshot_dir(|| insta::assert_snapshot!("every_law_on_the_examples", lines.join("\n")));
}

fn as_dopri5(scenario: &Scenario) -> Scenario {
    let mut tight = scenario.clone();
    tight.solver = SolverSettings::Dopri5 {
        rtol: 1e-11,
        atol: 1e-13,
        t_max: scenario.solver.t_max(),
        tolerance: scenario.solver.tolerance(),
    };
    tight
}

#[test]
fn dopri5_and_rk4_agree_on_every_example() {
    for (stem, scenario) in examples() {
        let (mut fixed, mut adaptive) = (Recorder::default(), Recorder::default());
        let a = simulate(&scenario, &mut fixed);
        let b = simulate(&as_dopri5(&scenario), &mut adaptive);
        assert_eq!(
            a.result.outcome.kind_name(),
            b.result.outcome.kind_name(),
            "{stem}"
        );
        let gap = (a.result.final_position - b.result.final_position).norm();
        assert!(gap < 1e-5, "{stem}: final positions {gap:e} apart");
        // The same events in the same order, at the same places (a
        // collision's contact point is its place, compared below).
        let kinds = |r: &Recorder| {
            let kinds = r.events.iter().map(|e| match e.kind {
                EventKind::Collision { obstacle, part, .. } => EventKind::Collision {
                    obstacle,
                    part,
                    contact: Vec2::zeros(),
                },
                kind => kind,
            });
            kinds.collect::<Vec<EventKind>>()
        };
        assert_eq!(kinds(&fixed), kinds(&adaptive), "{stem}");
        for (x, y) in fixed.events.iter().zip(&adaptive.events) {
            let gap = (x.position() - y.position()).norm();
            assert!(gap < 1e-5, "{stem}: {:?} {gap:e} apart", x.kind);
        }
    }
}

/// The trajectory writer tells once, when the file reaches the row count it
/// was given, and goes on writing.
#[test]
fn the_trajectory_writer_tells_once_when_it_reaches_a_row_count() {
    let (_, scenario) = examples().remove(0);
    let mut told = Vec::new();
    let mut buffer = Vec::new();
    let names = ObstacleNames::new(&scenario);
    let mut csv = TrajectoryCsv::new(&mut buffer, names, 1, Sampling::Steps)
        .tell_at_rows(25, |rows| told.push(rows));
    simulate(&scenario, &mut csv);
    csv.close().expect("writes to memory");
    let rows = String::from_utf8(buffer)
        .expect("CSV is UTF-8")
        .lines()
        .count()
        - 1;
    assert!(rows > 25, "the run wrote {rows} rows");
    assert_eq!(told, [25]);
}
