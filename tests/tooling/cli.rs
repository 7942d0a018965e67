//! `navsim fmt`, `navsim completions` and `navsim man` as a user runs them:
//! what they write, print and exit with.

use std::path::Path;
use std::process::Output;

const MESSY: &str =
    "scenario \"m\" {robot point_mass{start=(1,1)}\n target {center=(9,9)}  d_max=1 }\n";
const CANONICAL: &str = "\
scenario \"m\" {
  robot point_mass { start = (1, 1) }
  target { center = (9, 9) }
  d_max = 1
}
";

/// `navsim ARGS…` run in `dir`, with `stdin` as its input.
fn navsim(dir: &Path, args: &[&str], stdin: &str) -> Output {
    crate::support::navsim_with_stdin(dir, args, stdin)
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).expect("readable")
}

/// A temporary directory holding `files` (name, text).
fn directory(files: &[(&str, &str)]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("a temporary directory");
    for (name, text) in files {
        let path = dir.path().join(name);
        std::fs::create_dir_all(path.parent().expect("a parent")).expect("its directory");
        std::fs::write(path, text).expect("written");
    }
    dir
}

#[test]
fn fmt_rewrites_files_in_place_and_below_directories() {
    let dir = directory(&[
        ("a.nav", MESSY),
        ("sub/b.nav", MESSY),
        ("sub/c.txt", MESSY),
        ("ok.nav", CANONICAL),
    ]);
    let output = navsim(dir.path(), &["fmt", "a.nav", "sub", "ok.nav"], "");
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
    assert_eq!(read(&dir.path().join("a.nav")), CANONICAL);
    assert_eq!(read(&dir.path().join("sub/b.nav")), CANONICAL);
    assert_eq!(
        read(&dir.path().join("sub/c.txt")),
        MESSY,
        "only .nav files below a directory"
    );
    assert!(
        text(&output.stderr).contains("2 of 3 files reformatted"),
        "{}",
        text(&output.stderr)
    );
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .expect("listable")
        .flatten()
        .collect();
    assert_eq!(leftovers.len(), 3, "no temporary file is left behind");
}

#[test]
fn fmt_check_lists_what_would_change_and_changes_nothing() {
    let dir = directory(&[("messy.nav", MESSY), ("ok.nav", CANONICAL)]);
    let output = navsim(dir.path(), &["fmt", "--check", "messy.nav", "ok.nav"], "");
    assert_eq!(output.status.code(), Some(1));
    assert_eq!(text(&output.stdout), "messy.nav\n");
    assert_eq!(read(&dir.path().join("messy.nav")), MESSY);
    let clean = navsim(dir.path(), &["fmt", "--check", "ok.nav"], "");
    assert_eq!(clean.status.code(), Some(0));
    assert_eq!(text(&clean.stdout), "");
}

#[test]
fn fmt_diff_prints_a_unified_diff_and_changes_nothing() {
    let dir = directory(&[("messy.nav", MESSY)]);
    let output = navsim(dir.path(), &["fmt", "--diff", "messy.nav"], "");
    assert_eq!(output.status.code(), Some(1));
    let diff = text(&output.stdout);
    let mut expected = vec![
        "--- messy.nav".to_owned(),
        "+++ messy.nav (formatted)".to_owned(),
        "@@ -1,2 +1,5 @@".to_owned(),
    ];
    expected.extend(MESSY.lines().map(|line| format!("-{line}")));
    expected.extend(CANONICAL.lines().map(|line| format!("+{line}")));
    assert_eq!(diff.lines().collect::<Vec<_>>(), expected, "{diff}");
    assert_eq!(read(&dir.path().join("messy.nav")), MESSY);
}

#[test]
fn fmt_of_stdin_writes_stdout() {
    let dir = directory(&[]);
    let output = navsim(dir.path(), &["fmt", "-"], MESSY);
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
    assert_eq!(text(&output.stdout), CANONICAL);
    let check = navsim(dir.path(), &["fmt", "--check", "-"], MESSY);
    assert_eq!(
        (check.status.code(), text(&check.stdout)),
        (Some(1), "<stdin>\n".to_owned())
    );
}

#[test]
fn a_file_with_a_syntax_error_is_left_alone_with_the_diagnostics_check_prints() {
    let broken = "scenario \"b\" {\n  d_max = 30 deg\n}\n";
    let dir = directory(&[("broken.nav", broken), ("messy.nav", MESSY)]);
    let output = navsim(dir.path(), &["fmt", "broken.nav", "messy.nav"], "");
    assert_eq!(output.status.code(), Some(1));
    assert_eq!(read(&dir.path().join("broken.nav")), broken);
    assert_eq!(
        read(&dir.path().join("messy.nav")),
        CANONICAL,
        "the other file is formatted"
    );
    let check = navsim(dir.path(), &["check", "broken.nav"], "");
    let diagnostics = text(&check.stderr);
    assert!(diagnostics.contains("deg"), "{diagnostics}");
    assert!(
        text(&output.stderr).starts_with(&diagnostics),
        "{}",
        text(&output.stderr)
    );
    let stdin = navsim(dir.path(), &["fmt", "-"], broken);
    assert_eq!(
        (stdin.status.code(), text(&stdin.stdout)),
        (Some(1), String::new())
    );
}

#[test]
fn fmt_refuses_what_is_not_utf8_or_not_there() {
    let dir = directory(&[]);
    std::fs::write(dir.path().join("latin1.nav"), b"scenario \"caf\xe9\" {}\n").expect("written");
    let output = navsim(dir.path(), &["fmt", "latin1.nav"], "");
    assert_eq!(output.status.code(), Some(1));
    assert!(
        text(&output.stderr).contains("UTF-8"),
        "{}",
        text(&output.stderr)
    );
    let missing = navsim(dir.path(), &["fmt", "missing.nav"], "");
    assert_eq!(missing.status.code(), Some(2));
}

#[test]
fn the_examples_are_in_the_canonical_layout() {
    let output = navsim(
        Path::new(env!("CARGO_MANIFEST_DIR")),
        &["fmt", "--check", "examples"],
        "",
    );
    assert_eq!(
        output.status.code(),
        Some(0),
        "would change:\n{}",
        text(&output.stdout)
    );
}

/// The subcommands `navsim --help` lists (`help` aside).
fn subcommands() -> Vec<String> {
    let help = text(&navsim(Path::new("."), &["--help"], "").stdout);
    let listed = help
        .split("Commands:\n")
        .nth(1)
        .expect("a list of commands");
    // A name is indented by two blanks; a wrapped description, by more.
    let names: Vec<String> = listed
        .lines()
        .take_while(|line| !line.trim().is_empty())
        .filter_map(|line| {
            line.strip_prefix("  ")
                .filter(|rest| !rest.starts_with(' '))
        })
        .filter_map(|line| line.split_whitespace().next())
        .filter(|name| *name != "help")
        .map(str::to_owned)
        .collect();
    assert!(
        names.len() >= 10 && names.iter().any(|n| n == "fmt"),
        "{names:?}"
    );
    names
}

#[test]
fn every_shell_gets_a_completion_script_naming_every_subcommand() {
    let subcommands = subcommands();
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let output = navsim(Path::new("."), &["completions", shell], "");
        assert_eq!(output.status.code(), Some(0), "{shell}");
        let script = text(&output.stdout);
        for subcommand in &subcommands {
            assert!(
                script.contains(subcommand.as_str()),
                "{shell} lacks {subcommand}"
            );
        }
    }
    let zsh = text(&navsim(Path::new("."), &["completions", "zsh"], "").stdout);
    assert!(zsh.contains(":FILE:_files'"), "a FILE completes as a file");
    assert!(
        zsh.contains(":DIR:_files -/'"),
        "a DIR completes as a directory"
    );
    assert!(zsh.contains(":SEED:_default'"), "a seed is no path");
}

#[test]
fn man_writes_one_page_per_subcommand() {
    let dir = directory(&[]);
    let output = navsim(dir.path(), &["man", "pages"], "");
    assert_eq!(output.status.code(), Some(0), "{}", text(&output.stderr));
    let mut pages: Vec<String> = std::fs::read_dir(dir.path().join("pages"))
        .expect("the directory was made")
        .flatten()
        .map(|entry| entry.file_name().to_string_lossy().into_owned())
        .collect();
    pages.sort();
    let mut expected: Vec<String> = subcommands()
        .iter()
        .map(|name| format!("navsim-{name}.1"))
        .collect();
    expected.push("navsim.1".to_owned());
    expected.sort();
    assert_eq!(pages, expected);
    let fmt_page = read(&dir.path().join("pages/navsim-fmt.1"));
    assert!(
        fmt_page.starts_with(".ie") || fmt_page.contains(".TH"),
        "roff: {fmt_page}"
    );
    assert!(fmt_page.contains("check"), "the page documents --check");
    // The synopsis says the files repeat, as `--help`'s usage line does.
    let synopsis = fmt_page
        .split(".SH SYNOPSIS")
        .nth(1)
        .and_then(|rest| rest.split(".SH").next())
        .expect("a synopsis section");
    assert!(synopsis.contains("<PATH>..."), "synopsis: {synopsis}");
}
