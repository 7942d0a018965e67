//! The editor files under `editors/`: the VS Code extension's JSON is
//! valid, every regular expression of its TextMate grammar compiles
//! (with `fancy-regex`, which reads the Oniguruma features the grammar
//! uses: look-ahead), and a small tokenizer applying the grammar's
//! patterns covers every line of every example with no text left over.

use std::path::Path;

use fancy_regex::Regex;
use serde_json::Value;

const EXTENSION: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/editors/vscode");

fn json(file: &str) -> Value {
    let path = Path::new(EXTENSION).join(file);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// One `match` rule of the grammar: its scope, or the scope of each
/// numbered capture.
struct Rule {
    scope: Option<String>,
    captures: Vec<(usize, String)>,
    regex: Regex,
}

/// The grammar's top-level patterns in order, with `include`s expanded.
fn rules(grammar: &Value) -> Vec<Rule> {
    let mut rules = Vec::new();
    for pattern in grammar["patterns"].as_array().expect("top-level patterns") {
        expand(grammar, pattern, &mut rules);
    }
    rules
}

fn expand(grammar: &Value, pattern: &Value, rules: &mut Vec<Rule>) {
    if let Some(include) = pattern["include"].as_str() {
        let name = include.strip_prefix('#').expect("a repository include");
        let entry = &grammar["repository"][name];
        assert!(!entry.is_null(), "{include} is not in the repository");
        return expand(grammar, entry, rules);
    }
    if let Some(patterns) = pattern["patterns"].as_array() {
        for inner in patterns {
            expand(grammar, inner, rules);
        }
        return;
    }
    let source = pattern["match"]
        .as_str()
        .expect("a match rule (no begin/end here)");
    let regex = Regex::new(source).unwrap_or_else(|e| panic!("{source}: {e}"));
    let scope = pattern["name"].as_str().map(str::to_owned);
    let captures = pattern["captures"]
        .as_object()
        .map_or_else(Vec::new, |captures| {
            let scope_of = |(group, c): (&String, &Value)| {
                let group = group.parse().expect("a numbered capture");
                (
                    group,
                    c["name"].as_str().expect("a capture's scope").to_owned(),
                )
            };
            captures.iter().map(scope_of).collect()
        });
    assert!(
        scope.is_some() || !captures.is_empty(),
        "{source} names no scope"
    );
    rules.push(Rule {
        scope,
        captures,
        regex,
    });
}

#[test]
fn the_extension_files_are_valid_json_and_name_each_other() {
    let package = json("package.json");
    let grammar = json("syntaxes/nav.tmLanguage.json");
    let configuration = json("language-configuration.json");
    let contributed = &package["contributes"]["grammars"][0];
    assert_eq!(contributed["scopeName"], grammar["scopeName"]);
    assert_eq!(contributed["path"], "./syntaxes/nav.tmLanguage.json");
    assert_eq!(
        package["contributes"]["languages"][0]["extensions"][0],
        ".nav"
    );
    assert_eq!(configuration["comments"]["lineComment"], "#");
    assert!(Path::new(EXTENSION).join("extension.js").is_file());
    for key in ["increaseIndentPattern", "decreaseIndentPattern"] {
        let source = configuration["indentationRules"][key]
            .as_str()
            .expect("a pattern");
        Regex::new(source).unwrap_or_else(|e| panic!("{key}: {e}"));
    }
}

#[test]
fn every_grammar_regex_compiles() {
    let rules = rules(&json("syntaxes/nav.tmLanguage.json"));
    assert!(rules.len() >= 10, "only {} rules", rules.len());
}

/// The tokens of `line` (byte range and scope) and the text no rule
/// covers, applying the rules as a TextMate engine does: at each position
/// the rule matching earliest wins (the first listed on a tie), and
/// scanning goes on after its match.
fn tokenise<'r>(rules: &'r [Rule], line: &str) -> (Vec<(std::ops::Range<usize>, &'r str)>, String) {
    let mut tokens = Vec::new();
    let mut left = String::new();
    let mut at = 0;
    while at < line.len() {
        let earliest = rules
            .iter()
            .filter_map(|rule| {
                let found = rule.regex.captures_from_pos(line, at).ok().flatten()?;
                let whole = found.get(0)?.range();
                (!whole.is_empty()).then_some((whole, found, rule))
            })
            .min_by_key(|(whole, _, _)| whole.start);
        let Some((whole, found, rule)) = earliest else {
            left += &line[at..];
            break;
        };
        left += &line[at..whole.start];
        if let Some(scope) = &rule.scope {
            tokens.push((whole.clone(), scope.as_str()));
        }
        for (group, scope) in &rule.captures {
            if let Some(captured) = found.get(*group) {
                tokens.push((captured.range(), scope.as_str()));
            }
        }
        at = whole.end;
    }
    (
        tokens,
        left.split_whitespace().collect::<Vec<_>>().join(" "),
    )
}

#[test]
fn the_grammar_tokenises_every_line_of_every_example() {
    let rules = rules(&json("syntaxes/nav.tmLanguage.json"));
    let examples = concat!(env!("CARGO_MANIFEST_DIR"), "/examples");
    let mut files = 0;
    for entry in walk(Path::new(examples)) {
        let text = std::fs::read_to_string(&entry).expect("an example");
        files += 1;
        for (number, line) in text.lines().enumerate() {
            let (_, left) = tokenise(&rules, line);
            assert!(
                left.is_empty(),
                "{}:{}: {left:?} unmatched in {line:?}",
                entry.display(),
                number + 1
            );
        }
    }
    assert!(files >= 10, "only {files} examples");
}

#[test]
fn comments_labels_and_units_get_their_scopes() {
    let rules = rules(&json("syntaxes/nav.tmLanguage.json"));
    let scope_at = |line: &str, needle: &str| -> String {
        let at = line.find(needle).expect("the needle");
        let (tokens, _) = tokenise(&rules, line);
        let token = tokens.into_iter().find(|(range, _)| range.contains(&at));
        token.map_or_else(String::new, |(_, scope)| scope.to_owned())
    };
    assert_eq!(
        scope_at("# a { comment", "{"),
        "comment.line.number-sign.navsim"
    );
    assert_eq!(
        scope_at("let x = 2 ^ 3", "^"),
        "keyword.operator.arithmetic.navsim"
    );
    let obstacle = "  ellipse \"big\" { angle = 20deg }";
    assert_eq!(scope_at(obstacle, "ellipse"), "storage.type.block.navsim");
    assert_eq!(
        scope_at(obstacle, "angle"),
        "variable.other.property.navsim"
    );
    assert_eq!(scope_at(obstacle, "deg"), "keyword.other.unit.navsim");
    assert_eq!(
        scope_at("  robot point_mass { }", "point_mass"),
        "support.type.variant.navsim"
    );
    assert_eq!(scope_at(obstacle, "\"big"), "string.quoted.double.navsim");
}

/// Every `.nav` file under `dir`.
fn walk(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).expect("a directory") {
        let path = entry.expect("an entry").path();
        if path.is_dir() {
            found.extend(walk(&path));
        } else if path.extension().is_some_and(|e| e == "nav") {
            found.push(path);
        }
    }
    found.sort();
    found
}
