//! `navsim check` keeps its output within budget on hostile input: no
//! diagnostic longer than 30 lines, nothing but printable text and line
//! breaks on a pipe, long lists cut with a count.

use std::path::{Path, PathBuf};

use super::cli::navsim;

/// The most lines one rendered diagnostic may take.
const MAX_DIAGNOSTIC_LINES: usize = 30;

/// A file `name` in a fresh directory of the test's own.
fn scratch_file(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("navsim-floods-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    let path = dir.join(name);
    std::fs::write(&path, bytes).expect("the file is written");
    path
}

/// `navsim check --quiet FILE`'s stderr (a pipe: plain rendering), checked to
/// hold no control byte but line breaks and to keep every diagnostic
/// within [`MAX_DIAGNOSTIC_LINES`].
fn checked_output(path: &Path) -> String {
    let output = navsim(&["check", "--quiet", &path.display().to_string()], None);
    assert!(
        output.stdout.is_empty(),
        "--quiet prints nothing on stdout: {}",
        String::from_utf8_lossy(&output.stdout)
    );
    let control: Vec<u8> = output
        .stderr
        .iter()
        .copied()
        .filter(|&b| (b < 0x20 && b != b'\n') || b == 0x7f)
        .collect();
    assert!(
        control.is_empty(),
        "control bytes reach stderr: {control:?}"
    );
    let stderr = String::from_utf8(output.stderr).expect("stderr is UTF-8");
    for diagnostic in stderr.split("\n\n") {
        let lines = diagnostic.lines().count();
        assert!(
            lines <= MAX_DIAGNOSTIC_LINES,
            "a diagnostic of {lines} lines:\n{diagnostic}"
        );
    }
    stderr
}

/// `count` circles of radius 1 along a line, 0.5 apart: every one overlaps
/// its neighbours.
fn overlapping_circles(count: usize) -> String {
    let mut source = String::from(
        "scenario \"crowd\" {\n  robot point_mass { start = (-10, -10) }\n  target { center = (-20, -20) }\n  d_max = 0.1\n",
    );
    for i in 0..count {
        source.push_str(&format!(
            "  circle {{ center = ({}, 50)  radius = 1 }}\n",
            i as f64 * 0.5
        ));
    }
    source.push_str("}\n");
    source
}

#[test]
fn three_thousand_overlapping_circles_print_twenty_pairs_then_the_count() {
    let path = scratch_file("crowd.nav", overlapping_circles(3000).as_bytes());
    let stderr = checked_output(&path);
    assert!(stderr.len() < 40_000, "{} bytes", stderr.len());
    let count_at = stderr
        .find("more pairs of obstacles overlap")
        .expect("the count of the rest");
    let last_pair = stderr
        .rfind("! obstacles #")
        .expect("pairs reported one by one");
    assert!(
        last_pair < count_at,
        "the count comes before the pairs:\n{stderr}"
    );
}

#[test]
fn binary_garbage_prints_little_and_no_control_bytes() {
    // A fixed linear congruential sequence: 200 KB of every byte value.
    let mut state: u32 = 12_345;
    let garbage: Vec<u8> = (0..200_000)
        .map(|_| {
            state = state.wrapping_mul(1_103_515_245).wrapping_add(12_345);
            (state >> 16) as u8
        })
        .collect();
    let path = scratch_file("garbage.nav", &garbage);
    let stderr = checked_output(&path);
    assert!(stderr.len() < 4_000, "{} bytes:\n{stderr}", stderr.len());
}

#[test]
fn control_characters_of_valid_utf8_are_escaped_in_lines_and_messages() {
    // In a message (the scenario's name) and in the quoted lines.
    let source = "scenario \"a\u{1b}[31m\u{7}\" {\n  target { center = (9, 9) }\n  d_max = 1\n}\n";
    let path = scratch_file("in_message.nav", source.as_bytes());
    let stderr = checked_output(&path);
    assert!(
        stderr.contains("\"a\\u{1b}[31m\\u{7}\" has no robot"),
        "{stderr}"
    );
    // In the token a syntax error found.
    let path = scratch_file("in_token.nav", b"scenario \"a\" {\n  bad\0name = 1\n}\n");
    let stderr = checked_output(&path);
    assert!(stderr.contains("found `\\u{0}`"), "{stderr}");
}

#[test]
fn a_very_long_line_is_cut_around_its_label() {
    let padding = "1 + ".repeat(50_000);
    let source = format!(
        "scenario \"a\" {{\n  robot point_mass {{ start = (1, 1) }}\n  target {{ center = (9, 9) }}\n  d_max = {padding}nope\n}}\n"
    );
    let path = scratch_file("long_line.nav", source.as_bytes());
    let stderr = checked_output(&path);
    assert!(stderr.contains("navsim::unknown_name"), "{stderr}");
    assert!(stderr.len() < 3_000, "{} bytes:\n{stderr}", stderr.len());
}

/// Two overlapping circles on lines 105 and 166, far apart but with the
/// second's line below twice the first's: miette's own line count quoted
/// all the lines between them as one snippet.
#[test]
fn far_apart_labels_are_quoted_apart() {
    let small_circles = |count: usize, y: usize| -> String {
        (0..count)
            .map(|i| format!("  circle {{ center = ({}, {y})  radius = 0.1 }}\n", 10 * i))
            .collect()
    };
    let source = format!(
        "scenario \"far\" {{\n  robot point_mass {{ start = (-10, -10) }}\n  target {{ center = (-20, -20) }}\n  d_max = 0.1\n{}  circle {{ center = (5, 5)  radius = 1 }}\n{}  circle {{ center = (5, 6)  radius = 1 }}\n}}\n",
        small_circles(100, 100),
        small_circles(60, 200),
    );
    let path = scratch_file("far.nav", source.as_bytes());
    let stderr = checked_output(&path);
    assert!(
        stderr.contains("obstacles #100 and #161 overlap"),
        "{stderr}"
    );
    assert!(stderr.lines().count() < 30, "{stderr}");
}

#[test]
fn more_than_fifty_findings_end_with_a_count_of_the_rest() {
    let mut source = String::from(
        "scenario \"a\" {\n  robot point_mass { start = (1, 1) }\n  target { center = (9, 9) }\n  d_max = 1\n",
    );
    for i in 0..80 {
        source.push_str(&format!(
            "  circle {{ center = ({i}, 50)  radius = 1  colour{i} = 1 }}\n"
        ));
    }
    source.push_str("}\n");
    let path = scratch_file("many.nav", source.as_bytes());
    let stderr = checked_output(&path);
    assert!(stderr.contains("many.nav: 80 errors\n"), "{stderr}");
    assert_eq!(stderr.matches("navsim::unknown_property").count(), 50);
    assert!(
        stderr.contains("30 more findings are not shown"),
        "{stderr}"
    );
}
