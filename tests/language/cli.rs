//! `navsim check` and `navsim compile` through the real binary.

use std::io::Write;
use std::process::{Command, Output, Stdio};

pub fn navsim(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_navsim"))
        .args(args)
        .env_remove("NO_COLOR")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("navsim starts");
    if let Some(text) = stdin {
        child
            .stdin
            .take()
            .expect("stdin")
            .write_all(text.as_bytes())
            .expect("stdin written");
    }
    drop(child.stdin.take());
    child.wait_with_output().expect("navsim finishes")
}

fn code(output: &Output) -> i32 {
    output.status.code().expect("exit code")
}

#[test]
fn check_accepts_every_example() {
    let examples: Vec<String> = std::fs::read_dir("examples")
        .expect("examples/")
        .map(|e| e.expect("entry").path().display().to_string())
        .filter(|p| p.ends_with(".nav"))
        .collect();
    let mut args = vec!["check", "--deny-warnings"];
    args.extend(examples.iter().map(String::as_str));
    let output = navsim(&args, None);
    assert_eq!(
        code(&output),
        0,
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(output.stderr.is_empty());
}

#[test]
fn check_fails_on_an_invalid_file_and_prints_plain_diagnostics() {
    let output = navsim(
        &[
            "check",
            "examples/fig1.nav",
            "tests/fixtures/invalid/unknown_property.nav",
        ],
        None,
    );
    assert_eq!(code(&output), 1);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("navsim::unknown_property"), "{stderr}");
    assert!(
        !stderr.contains('\u{1b}'),
        "colour escapes on a pipe: {stderr}"
    );
}

#[test]
fn warnings_pass_unless_denied() {
    let file = "tests/fixtures/warnings/target_in_sensing_zone.nav";
    let allowed = navsim(&["check", file], None);
    assert_eq!(code(&allowed), 0);
    assert!(String::from_utf8_lossy(&allowed.stderr).contains("navsim::target_in_sensing_zone"));
    assert_eq!(code(&navsim(&["check", "--deny-warnings", file], None)), 1);
}

#[test]
fn usage_errors_exit_with_2() {
    assert_eq!(code(&navsim(&["check"], None)), 2);
    assert_eq!(code(&navsim(&["check", "no/such/file.nav"], None)), 2);
    assert_eq!(
        code(&navsim(
            &["compile", "examples/fig1.nav", "--format", "xml"],
            None
        )),
        2
    );
    let unknown = navsim(&["compile", "examples/fig1.nav", "--scenario", "fig"], None);
    assert_eq!(code(&unknown), 2);
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("did you mean \"fig1\""));
}

#[test]
fn a_dash_reads_standard_input() {
    let source = std::fs::read_to_string("examples/fig4_rp_arm.nav").expect("fig4 exists");
    let ok = navsim(&["check", "-"], Some(&source));
    assert_eq!(code(&ok), 0);
    let bad = navsim(&["check", "-"], Some("scenario \"x\" {"));
    assert_eq!(code(&bad), 1);
    assert!(String::from_utf8_lossy(&bad.stderr).contains("<stdin>"));
}

#[test]
fn compile_prints_the_model_as_json_or_yaml() {
    let json = navsim(&["compile", "examples/fig1.nav"], None);
    assert_eq!(code(&json), 0);
    let value: serde_json::Value = serde_json::from_slice(&json.stdout).expect("JSON on stdout");
    assert_eq!(value["scenarios"][0]["name"], "fig1");
    assert_eq!(
        value["scenarios"][0]["obstacles"].as_array().map(Vec::len),
        Some(6)
    );

    let yaml = navsim(
        &[
            "compile",
            "examples/fig4_rp_arm.nav",
            "--format",
            "yaml",
            "--scenario",
            "fig4",
        ],
        None,
    );
    assert_eq!(code(&yaml), 0);
    let file: navsim::model::ScenarioFile =
        serde_yaml::from_slice(&yaml.stdout).expect("YAML model");
    assert_eq!(file.scenarios[0].robot.kind_name(), "rp_arm");
}

#[test]
fn compile_of_an_invalid_file_exits_with_1() {
    let output = navsim(
        &["compile", "tests/fixtures/invalid/missing_robot.nav"],
        None,
    );
    assert_eq!(code(&output), 1);
    assert!(output.stdout.is_empty());
}
