//! The `law` block, `--law SPEC` and string values: each law block
//! compiles to its `Law`, `--law` replaces the law of every scenario, and
//! every bad law gets the language's diagnostics in the text it was
//! written in.

use navsim::model::{self, CompileOptions, Compiled, Diagnostics, Law, Turn};

use super::{assert_spans_valid, compile_str};

const FREE: &str =
    "scenario \"free\" {\n  robot point_mass { start = (0, 0) }\n  target { center = (10, 0) }\n  d_max = 1\n";

const ARM: &str = "scenario \"arm\" {\n  robot rp_arm { link = 2  start = (4, 0) }\n  target { center = (0, 5) }\n  d_max = 1\n";

/// `scenario` (one of the constants above, still open) with `extra` in its body.
fn with(scenario: &str, extra: &str) -> String {
    format!("{scenario}  {extra}\n}}\n")
}

fn law_of(compiled: &Compiled) -> Law {
    compiled.file.scenarios[0].law
}

fn compile(source: &str, sets: &[&str], law: Option<&str>) -> Result<Compiled, Diagnostics> {
    let options = CompileOptions::with_overrides(sets)?;
    let options = match law {
        Some(spec) => options.with_law(spec)?,
        None => options,
    };
    model::compile_with("lab.nav", source.as_bytes(), &options)
}

/// Each law block, with its defaults and with every parameter written.
#[test]
fn every_law_block_compiles_to_its_law() {
    let cases = [
        ("", Law::Paper { turn: Turn::Centre }),
        ("law paper {}", Law::Paper { turn: Turn::Centre }),
        (
            "law paper { turn = \"gradient\" }",
            Law::Paper {
                turn: Turn::Gradient,
            },
        ),
        (
            "law apf {}",
            Law::Apf {
                eta: Law::DEFAULT_ETA,
                rho0: None,
            },
        ),
        (
            "law apf { eta = 2  rho0 = 0.5 }",
            Law::Apf {
                eta: 2.0,
                rho0: Some(0.5),
            },
        ),
        (
            "law cbf {}",
            Law::Cbf {
                gamma: Law::DEFAULT_GAMMA,
            },
        ),
        ("law cbf { gamma = 4 }", Law::Cbf { gamma: 4.0 }),
        (
            "law navigation {}",
            Law::Navigation {
                kappa: Law::DEFAULT_KAPPA,
            },
        ),
        (
            "law navigation { kappa = 2 * 8 }",
            Law::Navigation { kappa: 16.0 },
        ),
    ];
    for (block, law) in cases {
        let compiled = compile_str(&with(FREE, block))
            .unwrap_or_else(|d| panic!("{block}: {}", model::render_plain(&d)));
        assert!(compiled.warnings.is_empty(), "{block}");
        assert_eq!(law_of(&compiled), law, "{block}");
    }
}

/// The RP arm runs the paper's law with either turn rule.
#[test]
fn an_rp_arm_runs_the_papers_law_with_either_turn() {
    let compiled = compile_str(&with(ARM, "law paper { turn = \"gradient\" }")).expect("valid");
    assert_eq!(
        law_of(&compiled),
        Law::Paper {
            turn: Turn::Gradient
        }
    );
    let compiled =
        compile(&with(ARM, ""), &[], Some("paper { turn = \"gradient\" }")).expect("valid");
    assert_eq!(
        law_of(&compiled),
        Law::Paper {
            turn: Turn::Gradient
        }
    );
}

#[test]
fn law_parameters_are_overridable_with_set() {
    let compiled =
        compile(&with(FREE, "law apf { rho0 = 2 }"), &["law.eta=3"], None).expect("valid");
    assert_eq!(
        law_of(&compiled),
        Law::Apf {
            eta: 3.0,
            rho0: Some(2.0)
        }
    );
    let compiled = compile(&with(FREE, ""), &["law.turn=\"gradient\""], None).expect("valid");
    assert_eq!(
        law_of(&compiled),
        Law::Paper {
            turn: Turn::Gradient
        }
    );
}

/// `parse_law` reads every spec form, and reads back what a law displays.
#[test]
fn parse_law_reads_every_spec_form_and_its_own_display() {
    let cases = [
        ("paper", Law::Paper { turn: Turn::Centre }),
        (
            "paper { turn = \"gradient\" }",
            Law::Paper {
                turn: Turn::Gradient,
            },
        ),
        (
            "apf",
            Law::Apf {
                eta: 1.0,
                rho0: None,
            },
        ),
        (
            "  apf {eta=2, rho0 = 1e-1}  ",
            Law::Apf {
                eta: 2.0,
                rho0: Some(0.1),
            },
        ),
        ("cbf { gamma = 0.5 }", Law::Cbf { gamma: 0.5 }),
        (
            "navigation { kappa = 8 } # the large kappa",
            Law::Navigation { kappa: 8.0 },
        ),
    ];
    for (spec, law) in cases {
        assert_eq!(
            model::parse_law(spec).map_err(|d| model::render_plain(&d)),
            Ok(law),
            "{spec}"
        );
        let shown = law.to_string();
        assert_eq!(model::parse_law(&shown).ok(), Some(law), "{shown}");
    }
}

/// A bad spec: its diagnostics point into the spec (source `--law`); an
/// empty one, which has no line to show, into the spec quoted.
fn spec_errors(spec: &str, codes: &[&str]) -> String {
    let d = model::parse_law(spec).expect_err(spec);
    assert_eq!(d.name(), model::LAW_SOURCE_NAME);
    let shown = if spec.trim().is_empty() {
        format!("'{spec}'")
    } else {
        spec.to_owned()
    };
    assert_eq!(d.text(), shown);
    assert_eq!(d.codes(), codes, "{spec}");
    assert_spans_valid(&d);
    format!("--law {spec:?}\n{}", model::render_plain(&d))
}

#[test]
fn bad_law_specs_get_the_languages_diagnostics_in_their_own_text() {
    let rendered = [
        spec_errors("apff", &["navsim::unknown_law"]),
        spec_errors("paper { turn = \"gradiant\" }", &["navsim::unknown_choice"]),
        spec_errors(
            "apf { eta = -1  rho = 2 }",
            &["navsim::out_of_range", "navsim::unknown_property"],
        ),
        spec_errors("cbf { gamma = 1deg }", &["navsim::wrong_unit"]),
        spec_errors("navigation { kappa = \"big\" }", &["navsim::wrong_type"]),
        spec_errors("apf { let x = 1 }", &["navsim::misplaced_item"]),
        spec_errors("apf { eta = 2", &["navsim::syntax"]),
        spec_errors("", &["navsim::missing_kind"]),
        spec_errors(" ", &["navsim::missing_kind"]),
        spec_errors("apf cbf", &["navsim::syntax"]),
    ];
    assert_rendered!(rendered.join("\n"));
}

/// `--law` replaces the law of every scenario and sweep instance, the
/// written one too, and still reports what is wrong with the written one.
#[test]
fn a_command_line_law_replaces_every_scenarios_law() {
    let source = format!(
        "{}\n{}",
        with(FREE, "law cbf { gamma = 2 }"),
        with(
            &FREE.replace("\"free\"", "\"swept\""),
            "sweep d in [1, 2]  law apf {}"
        )
    );
    let compiled = compile(&source, &[], Some("navigation { kappa = 8 }")).expect("valid");
    let laws: Vec<Law> = compiled.file.scenarios.iter().map(|s| s.law).collect();
    assert_eq!(laws, vec![Law::Navigation { kappa: 8.0 }; 3]);
    let broken = with(FREE, "law cbf { gamma = -2 }");
    let d = compile(&broken, &[], Some("apf")).expect_err("the written law is still checked");
    assert_eq!(d.codes(), vec!["navsim::out_of_range"]);
}

/// An RP arm given another law: in the file, the error is at the law block;
/// from `--law`, in the `--law` text, with the note at the robot in the file.
#[test]
fn another_law_on_an_rp_arm_is_an_error_at_the_law_with_a_note_at_the_robot() {
    let d = compile_str(&with(ARM, "law apf {}")).expect_err("apf on an arm");
    assert_eq!(d.codes(), vec!["navsim::law_on_rp_arm"]);
    let span = d.items()[0].primary_span();
    assert_eq!(&d.text()[span.start..span.end], "law apf");
    let note = d.items()[0].note.as_deref().expect("a note at the robot");
    assert_eq!(
        &d.text()[note.primary_span().start..note.primary_span().end],
        "robot rp_arm"
    );
    // `--law paper` replaces the written `apf`: the arm is fine then.
    assert!(compile(&with(ARM, "law apf {}"), &[], Some("paper")).is_ok());
    let d = compile(&with(ARM, ""), &[], Some("cbf { gamma = 2 }")).expect_err("cbf on an arm");
    assert_eq!(d.name(), model::LAW_SOURCE_NAME);
    assert_eq!(d.codes(), vec!["navsim::law_on_rp_arm"]);
    assert_eq!(d.items()[0].primary_span().end, "cbf { gamma = 2 }".len());
    assert_rendered!(model::render_plain(&d));
}

/// `--set law.…` would change the law `--law` replaces: refused, in the
/// `--set` text.
#[test]
fn a_law_override_beside_a_command_line_law_is_refused() {
    let d = compile(&with(FREE, ""), &["d_max=2", "law.eta=2"], Some("apf")).expect_err("refused");
    assert_eq!(d.name(), model::OVERRIDES_SOURCE_NAME);
    assert_eq!(d.codes(), vec!["navsim::override_not_applicable"]);
    let span = d.items()[0].primary_span();
    assert_eq!(&d.text()[span.start..span.end], "law.eta=2");
}

/// A word given to `--set` is checked against the property's choices.
#[test]
fn a_word_override_is_checked_against_the_choices() {
    for (set, code) in [
        ("law.turn=\"gradiant\"", "navsim::unknown_choice"),
        ("law.turn=1", "navsim::wrong_type"),
        ("d_max=\"far\"", "navsim::wrong_type"),
        ("law.tur=\"centre\"", "navsim::unknown_override"),
        ("law.turn=\"centre\" + 1", "navsim::misplaced_string"),
    ] {
        let d = compile(&with(FREE, ""), &[set], None).expect_err(set);
        assert_eq!(d.name(), model::OVERRIDES_SOURCE_NAME, "{set}");
        assert_eq!(d.codes(), vec![code], "{set}");
        assert_spans_valid(&d);
    }
}

mod cli {
    use super::super::cli::{code, navsim};
    use super::super::set_flag::stderr;

    /// A bad `--law` is a usage error (exit 2) quoting the spec, on every
    /// subcommand that takes one.
    #[test]
    fn a_bad_law_is_a_usage_error_quoting_the_spec_on_run_plot_and_batch() {
        let fig1 = "examples/fig1.nav";
        // The law is read before anything is drawn: nothing is written.
        for command in [
            vec!["run", "--headless", fig1],
            vec!["plot", fig1, "-o", "no-such-directory/fig1.svg"],
            vec!["batch", fig1],
        ] {
            for (bad, code_name) in [
                ("apff", "navsim::unknown_law"),
                ("cbf { gamma = 0 }", "navsim::out_of_range"),
            ] {
                let args = [command.as_slice(), &["--law", bad]].concat();
                let output = navsim(&args, None);
                let text = stderr(&output);
                let quoted = ["[--law:1:", bad, code_name]
                    .iter()
                    .all(|t| text.contains(t));
                assert!(code(&output) == 2 && quoted, "{args:?}: {text}");
            }
        }
    }

    /// A good `--law` reaches the run: its summary names the law (and ten
    /// simulated seconds end in a timeout, exit 3).
    #[test]
    fn run_runs_the_law_it_is_given() {
        for (spec, law) in [
            (
                "cbf { gamma = 2 }",
                serde_json::json!({"name": "cbf", "gamma": 2.0}),
            ),
            (
                "paper { turn = \"gradient\" }",
                serde_json::json!({"name": "paper", "turn": "gradient"}),
            ),
        ] {
            let args = [
                "run",
                "--headless",
                "examples/fig1.nav",
                "--format",
                "json",
                "--set",
                "solver.t_max=10",
                "--law",
                spec,
            ];
            let output = navsim(&args, None);
            assert_eq!(code(&output), 3, "{}", stderr(&output));
            let summary: serde_json::Value =
                serde_json::from_slice(&output.stdout).expect("a JSON summary");
            assert_eq!(summary["law"], law, "{spec}");
            assert_eq!(summary["outcome"]["kind"], "timeout", "{spec}");
        }
    }

    /// Several `--law`: one summary per law in their order, as text
    /// blocks apart by a blank line or as one JSON object per line.
    #[test]
    fn several_laws_print_one_summary_each() {
        let args = |format| {
            navsim(
                &[
                    "run",
                    "--headless",
                    "examples/fig1.nav",
                    "--law",
                    "paper",
                    "--law",
                    "cbf",
                    "--format",
                    format,
                ],
                None,
            )
        };
        let text = args("text");
        assert_eq!(code(&text), 0, "{}", stderr(&text));
        let text = String::from_utf8_lossy(&text.stdout).into_owned();
        let blocks: Vec<&str> = text.split("\n\n").collect();
        assert_eq!(blocks.len(), 2, "{text}");
        assert!(blocks[0].contains("law             paper"), "{text}");
        assert!(blocks[1].contains("law             cbf"), "{text}");
        let json = args("json");
        assert_eq!(code(&json), 0, "{}", stderr(&json));
        let laws: Vec<String> = String::from_utf8_lossy(&json.stdout)
            .lines()
            .map(|line| {
                let summary: serde_json::Value =
                    serde_json::from_str(line).expect("each line is one summary");
                summary["law"]["name"]
                    .as_str()
                    .unwrap_or_default()
                    .to_owned()
            })
            .collect();
        assert_eq!(laws, ["paper", "cbf"]);
        let trajectory = navsim(
            &[
                "run",
                "examples/fig1.nav",
                "--law",
                "paper",
                "--law",
                "cbf",
                "--trajectory",
                "-",
            ],
            None,
        );
        assert_eq!(code(&trajectory), 2);
        assert!(stderr(&trajectory).contains("--trajectory writes one run"));
    }

    /// Another law on an RP arm, from `--law`: a usage error at the spec
    /// with a note at the robot; in a batch, naming the files it fits not.
    #[test]
    fn a_law_an_rp_arm_cannot_run_is_a_usage_error() {
        let output = navsim(
            &[
                "run",
                "--headless",
                "examples/fig4_rp_arm.nav",
                "--law",
                "cbf",
            ],
            None,
        );
        let text = stderr(&output);
        assert_eq!(code(&output), 2, "{text}");
        assert!(
            text.contains("navsim::law_on_rp_arm") && text.contains("robot rp_arm"),
            "{text}"
        );
        let output = navsim(&["batch", "examples", "--law", "apf"], None);
        let text = stderr(&output);
        assert_eq!(code(&output), 2, "{text}");
        assert!(
            text.contains(
                "--law does not apply to 4 files: examples/arms.nav, examples/fig4_rp_arm.nav, \
                 examples/moving/arm.nav, examples/walls/arm.nav\n"
            ),
            "{text}"
        );
    }
}
