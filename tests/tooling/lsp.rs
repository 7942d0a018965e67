//! `navsim lsp`, driven as an editor drives it: the real binary over
//! JSON-RPC on its stdin and stdout, every wait bounded by a timeout.

use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, Command, ExitStatus, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

use serde_json::{json, Value};

/// The longest any answer may take, even on a loaded machine.
const TIMEOUT: Duration = Duration::from_secs(30);

/// A running server and what it has sent.
struct Session {
    child: Child,
    stdin: ChildStdin,
    received: Receiver<Value>,
    /// Notifications read while waiting for something else.
    notifications: Vec<Value>,
    next_id: i64,
    /// Every message both ways, for the docs.
    transcript: Vec<(&'static str, Value)>,
}

impl Session {
    /// Starts the server; not yet initialized.
    fn spawn() -> Self {
        let mut child = Command::new(env!("CARGO_BIN_EXE_navsim"))
            .arg("lsp")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("navsim starts");
        let stdin = child.stdin.take().expect("a stdin");
        let stdout = child.stdout.take().expect("a stdout");
        let (sender, received) = mpsc::channel();
        std::thread::spawn(move || {
            let mut stdout = BufReader::new(stdout);
            while let Some(message) = read_frame(&mut stdout) {
                if sender.send(message).is_err() {
                    return;
                }
            }
        });
        Session {
            child,
            stdin,
            received,
            notifications: Vec::new(),
            next_id: 1,
            transcript: Vec::new(),
        }
    }

    /// Starts and initializes the server.
    fn start() -> Self {
        let mut session = Session::spawn();
        let result = session.request("initialize", json!({ "capabilities": {} }));
        assert_eq!(
            result["result"]["capabilities"]["positionEncoding"],
            "utf-16"
        );
        session.notify("initialized", json!({}));
        session
    }

    fn send(&mut self, message: Value) {
        self.transcript.push(("-->", message.clone()));
        self.write_raw(&message.to_string());
    }

    /// Writes `body` in one frame, whatever it holds.
    fn write_raw(&mut self, body: &str) {
        let frame = format!("Content-Length: {}\r\n\r\n{body}", body.len());
        self.stdin
            .write_all(frame.as_bytes())
            .expect("the server reads");
        self.stdin.flush().expect("the server reads");
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.send(json!({ "jsonrpc": "2.0", "method": method, "params": params }));
    }

    /// Sends a request and waits for its response (error or result).
    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(json!({ "jsonrpc": "2.0", "id": id, "method": method, "params": params }));
        self.wait_for(|m| m["id"] == id)
    }

    /// The `result` of a request that must succeed.
    fn result(&mut self, method: &str, params: Value) -> Value {
        let response = self.request(method, params);
        assert!(response.get("error").is_none(), "{method}: {response}");
        response["result"].clone()
    }

    /// The next message from the server that `wanted` accepts; the
    /// notifications passed over on the way are kept.
    fn wait_for(&mut self, wanted: impl Fn(&Value) -> bool) -> Value {
        if let Some(at) = self.notifications.iter().position(&wanted) {
            return self.notifications.remove(at);
        }
        let deadline = Instant::now() + TIMEOUT;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            let message = match self.received.recv_timeout(left) {
                Ok(message) => message,
                Err(RecvTimeoutError::Timeout) => panic!("no answer in {TIMEOUT:?}"),
                Err(RecvTimeoutError::Disconnected) => panic!("the server closed its output"),
            };
            self.transcript.push(("<--", message.clone()));
            if wanted(&message) {
                return message;
            }
            if message.get("id").is_none() {
                self.notifications.push(message);
            }
        }
    }

    /// The diagnostics published for `uri` at `version`.
    fn diagnostics(&mut self, uri: &str, version: i64) -> Vec<Value> {
        let published = self.wait_for(|m| {
            m["method"] == "textDocument/publishDiagnostics"
                && m["params"]["uri"] == uri
                && m["params"]["version"] == version
        });
        published["params"]["diagnostics"]
            .as_array()
            .expect("a list")
            .clone()
    }

    fn open(&mut self, uri: &str, text: &str) {
        let document = json!({ "uri": uri, "languageId": "navsim", "version": 1, "text": text });
        self.notify("textDocument/didOpen", json!({ "textDocument": document }));
    }

    /// `shutdown` then `exit`: the server must end with status 0.
    fn shut_down(mut self) -> ExitStatus {
        assert_eq!(self.result("shutdown", Value::Null), Value::Null);
        self.notify("exit", Value::Null);
        self.wait_for_exit()
    }

    fn wait_for_exit(mut self) -> ExitStatus {
        let deadline = Instant::now() + TIMEOUT;
        loop {
            if let Some(status) = self.child.try_wait().expect("a child to wait for") {
                return status;
            }
            assert!(Instant::now() < deadline, "the server did not exit");
            std::thread::sleep(Duration::from_millis(10));
        }
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        // A failed test must not leave a server behind.
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// One message from the server, `None` when its output ends.
fn read_frame(input: &mut impl BufRead) -> Option<Value> {
    let mut length = None;
    loop {
        let mut line = String::new();
        if input.read_line(&mut line).ok()? == 0 {
            return None;
        }
        let line = line.trim_end();
        if line.is_empty() {
            break;
        }
        if let Some(value) = line.strip_prefix("Content-Length: ") {
            length = value.parse::<usize>().ok();
        }
    }
    let mut body = vec![0; length?];
    input.read_exact(&mut body).ok()?;
    serde_json::from_slice(&body).ok()
}

/// The protocol's position of byte `offset` in `text`: line, and column in
/// UTF-16 units (computed here apart from the server's own conversion).
fn position(text: &str, offset: usize) -> Value {
    let line_start = text[..offset].rfind('\n').map_or(0, |at| at + 1);
    let line = text[..offset].matches('\n').count();
    let column = text[line_start..offset].encode_utf16().count();
    json!({ "line": line, "character": column })
}

/// The position of the `nth` occurrence of `needle` (plus `shift` bytes).
fn position_of(text: &str, needle: &str, nth: usize, shift: usize) -> Value {
    let (at, _) = text
        .match_indices(needle)
        .nth(nth)
        .expect("the needle is in the text");
    position(text, at + shift)
}

fn at(uri: &str, position: Value) -> Value {
    json!({ "textDocument": { "uri": uri }, "position": position })
}

const URI: &str = "file:///work/fields/kappa.nav";

/// Non-ASCII text before the fault on its line: its column in UTF-16
/// units differs from its byte offset.
const INVALID: &str = "# é and 𝜅: two widths\nlet r = 1\nscenario \"a\" {\n  robot point_mass { start = (1, 1) }\n  target { center = (9, 9) }\n  d_max = 1\n  circle \"𝜅é\" { center = (5, 5)  radius = r  radius = 2 }\n}\n";

#[test]
fn diagnostics_arrive_on_open_with_utf16_ranges_related_labels_and_help() {
    let mut session = Session::start();
    session.open(URI, INVALID);
    let diagnostics = session.diagnostics(URI, 1);
    assert_eq!(diagnostics.len(), 1, "{diagnostics:?}");
    let d = &diagnostics[0];
    assert_eq!(d["code"], "navsim::duplicate_property");
    assert_eq!(d["severity"], 1);
    assert_eq!(d["source"], "navsim");
    let again = INVALID
        .match_indices("radius = ")
        .nth(1)
        .expect("the second radius")
        .0;
    let expected_range = json!({
        "start": position(INVALID, again),
        "end": position(INVALID, again + "radius = 2".len()),
    });
    assert_eq!(d["range"], expected_range);
    assert_eq!(
        d["range"]["start"]["character"], 46,
        "UTF-16 units, not the 49 bytes"
    );
    let message = d["message"].as_str().expect("a message");
    assert!(
        message.starts_with("`radius` is set twice\nhelp: "),
        "{message}"
    );
    let related: Vec<(&str, Value)> = d["relatedInformation"]
        .as_array()
        .expect("related information")
        .iter()
        .map(|r| {
            (
                r["message"].as_str().expect("a label"),
                r["location"]["range"]["start"].clone(),
            )
        })
        .collect();
    assert_eq!(
        related,
        [
            ("set again here", position(INVALID, again)),
            ("first set here", position_of(INVALID, "radius = r", 0, 0)),
        ]
    );
    assert!(session.shut_down().success());
}

#[test]
fn a_change_republishes_and_only_the_newest_version_counts() {
    let mut session = Session::start();
    session.open(URI, INVALID);
    let fixed = INVALID.replace("  radius = 2", "");
    let whole = |text: &str| json!([{ "text": text }]);
    for version in 2..=5 {
        let text = if version == 5 {
            fixed.clone()
        } else {
            format!("{INVALID}{}", "\n".repeat(version))
        };
        let document = json!({ "uri": URI, "version": version });
        session.notify(
            "textDocument/didChange",
            json!({ "textDocument": document, "contentChanges": whole(&text) }),
        );
    }
    assert!(
        session.diagnostics(URI, 5).is_empty(),
        "the fixed file has no finding"
    );
    let stale = session
        .notifications
        .iter()
        .filter(|m| m["method"] == "textDocument/publishDiagnostics")
        .filter_map(|m| m["params"]["version"].as_i64())
        .filter(|&v| v > 1 && v < 5)
        .count();
    assert!(stale <= 3, "at most one publish per version");
    // An incremental edit (UTF-16 range) that brings the fault back.
    let end_of_radius = position_of(&fixed, "radius = r", 0, "radius = r".len());
    let edit = json!([{ "range": { "start": end_of_radius, "end": end_of_radius }, "text": "  radius = 3" }]);
    let document = json!({ "uri": URI, "version": 6 });
    session.notify(
        "textDocument/didChange",
        json!({ "textDocument": document, "contentChanges": edit }),
    );
    let diagnostics = session.diagnostics(URI, 6);
    assert_eq!(diagnostics[0]["code"], "navsim::duplicate_property");
    assert!(session.shut_down().success());
}

/// A valid file for the requests about names, blocks and layout.
const VALID: &str = "let r = 0.5\nscenario \"field\" {\n  sweep d in [1, 2]\n  d_max = d\n  robot point_mass { start = (1, 1) }\n  target { center = (9, 9)  radius = r }\n  circle \"big\" { center = (5, 5)  radius = r * 2 }\n  solver rk4 {  }\n}\n";

#[test]
fn hover_shows_the_schema_for_blocks_properties_and_laws_and_values_for_names() {
    let mut session = Session::start();
    session.open(URI, VALID);
    let hover = |session: &mut Session, needle: &str, nth: usize| {
        let result = session.result(
            "textDocument/hover",
            at(URI, position_of(VALID, needle, nth, 1)),
        );
        result["contents"]["value"]
            .as_str()
            .unwrap_or("")
            .to_owned()
    };
    let d_max = hover(&mut session, "d_max", 0);
    assert!(
        d_max.contains("`d_max`") && d_max.contains("the sensing margin of Definition 3"),
        "{d_max}"
    );
    assert!(d_max.contains("| length | > 0 | required |"), "{d_max}");
    let speedless_robot = hover(&mut session, "point_mass", 0);
    assert!(
        speedless_robot.contains("A disk-shaped point mass"),
        "{speedless_robot}"
    );
    let radius = hover(&mut session, "radius", 1);
    assert!(
        radius.contains("the circle's radius") && radius.contains("≥ 1e-150"),
        "{radius}"
    );
    let solver = hover(&mut session, "solver", 0);
    assert!(
        solver.contains("Runge–Kutta") && !solver.contains("Dormand"),
        "{solver}"
    );
    let r = hover(&mut session, "r * 2", 0);
    assert!(r.contains("let r = 0.5") && r.contains("= 0.5"), "{r}");
    let d = hover(&mut session, "= d\n", 0);
    assert!(d.is_empty(), "the `=` is no name: {d}");
    let swept = hover(&mut session, "d\n", 0);
    assert!(swept.contains("sweep d in [1, 2]"), "{swept}");
    assert!(session.shut_down().success());
}

#[test]
fn hover_on_a_law_name_shows_the_law() {
    let mut session = Session::start();
    let text = VALID.replace("solver rk4 {  }", "law apf { eta = 2 }");
    session.open(URI, &text);
    let result = session.result(
        "textDocument/hover",
        at(URI, position_of(&text, "apf", 0, 0)),
    );
    let shown = result["contents"]["value"].as_str().expect("markdown");
    assert!(
        shown.contains("Khatib's artificial potential field") && shown.contains("`rho0`"),
        "{shown}"
    );
    assert!(session.shut_down().success());
}

#[test]
fn completion_offers_what_fits_where_the_cursor_is() {
    let mut session = Session::start();
    session.open(URI, VALID);
    let mut labels = |position: Value| -> Vec<String> {
        let result = session.result("textDocument/completion", at(URI, position));
        let items = result.as_array().expect("a list of items");
        items
            .iter()
            .map(|i| i["label"].as_str().expect("a label").to_owned())
            .collect()
    };
    let in_solver = labels(position_of(VALID, "rk4 {  }", 0, "rk4 { ".len()));
    assert_eq!(in_solver, ["dt", "t_max", "tolerance"]);
    let in_robot = labels(position_of(VALID, "start", 0, 0));
    assert_eq!(
        in_robot,
        ["start", "speed", "radius"],
        "the word being typed is offered too"
    );
    let after_robot = labels(position_of(VALID, "point_mass", 0, 0));
    assert_eq!(after_robot, ["point_mass", "rp_arm"]);
    let in_scenario = labels(position_of(VALID, "  robot", 0, 0));
    assert!(
        in_scenario.contains(&"ellipse".to_owned()) && !in_scenario.contains(&"d_max".to_owned())
    );
    assert!(session.shut_down().success());
}

#[test]
fn definition_and_references_follow_let_and_sweep_names() {
    let mut session = Session::start();
    session.open(URI, VALID);
    let use_of_r = position_of(VALID, "r * 2", 0, 0);
    let definition = session.result("textDocument/definition", at(URI, use_of_r.clone()));
    assert_eq!(definition["uri"], URI);
    assert_eq!(
        definition["range"]["start"],
        position_of(VALID, "r = 0.5", 0, 0)
    );
    let mut params = at(URI, use_of_r);
    params["context"] = json!({ "includeDeclaration": true });
    let references = session.result("textDocument/references", params);
    let starts: Vec<Value> = references
        .as_array()
        .expect("locations")
        .iter()
        .map(|l| l["range"]["start"].clone())
        .collect();
    let expected = [
        position_of(VALID, "r = 0.5", 0, 0),
        position_of(VALID, "r }", 0, 0),
        position_of(VALID, "r * 2", 0, 0),
    ];
    assert_eq!(starts, expected);
    let swept = session.result(
        "textDocument/definition",
        at(URI, position_of(VALID, "= d\n", 0, 2)),
    );
    assert_eq!(swept["range"]["start"], position_of(VALID, "d in", 0, 0));
    assert!(session.shut_down().success());
}

#[test]
fn symbols_outline_scenarios_blocks_and_labelled_obstacles() {
    let mut session = Session::start();
    session.open(URI, VALID);
    let symbols = session.result(
        "textDocument/documentSymbol",
        json!({ "textDocument": { "uri": URI } }),
    );
    let names = |list: &Value| -> Vec<String> {
        list.as_array()
            .expect("symbols")
            .iter()
            .map(|s| s["name"].as_str().expect("a name").to_owned())
            .collect()
    };
    assert_eq!(names(&symbols), ["let r", "scenario \"field\""]);
    assert_eq!(
        names(&symbols[1]["children"]),
        [
            "sweep d",
            "robot point_mass",
            "target",
            "circle \"big\"",
            "solver rk4"
        ]
    );
    assert_eq!(
        symbols[1]["children"][3]["selectionRange"]["start"],
        position_of(VALID, "circle", 0, 0)
    );
    assert!(session.shut_down().success());
}

#[test]
fn formatting_returns_the_layout_of_fmt_and_nothing_for_a_file_that_does_not_parse() {
    let mut session = Session::start();
    let messy = "scenario \"a\" {\nrobot point_mass {   start = (1,1) }\n    target { center = (9, 9) }\n  d_max = 1\n}\n";
    session.open(URI, messy);
    let options = json!({ "tabSize": 2, "insertSpaces": true });
    let params = json!({ "textDocument": { "uri": URI }, "options": options });
    let edits = session.result("textDocument/formatting", params.clone());
    let formatted = navsim::format::format_source(messy).expect("the file parses");
    assert_ne!(formatted, messy);
    assert_eq!(edits[0]["newText"], formatted.as_str());
    assert_eq!(edits[0]["range"]["end"], position(messy, messy.len()));
    let document = json!({ "uri": URI, "version": 2 });
    let broken = json!([{ "text": "scenario \"a\" {" }]);
    session.notify(
        "textDocument/didChange",
        json!({ "textDocument": document, "contentChanges": broken }),
    );
    assert_eq!(
        session.result("textDocument/formatting", params),
        Value::Null
    );
    assert!(session.shut_down().success());
}

// ------------------------------------------------------------- robustness --

#[test]
fn malformed_messages_and_unknown_methods_get_errors_and_the_server_goes_on() {
    let mut session = Session::spawn();
    let early = session.request(
        "textDocument/hover",
        at(URI, json!({ "line": 0, "character": 0 })),
    );
    assert_eq!(early["error"]["code"], -32002, "not initialized yet");
    session.result("initialize", json!({ "capabilities": {} }));
    session.write_raw("{ this is not json");
    let parse_error = session.wait_for(|m| m["id"].is_null() && m.get("error").is_some());
    assert_eq!(parse_error["error"]["code"], -32700);
    let unknown = session.request("navsim/teleport", json!({}));
    assert_eq!(unknown["error"]["code"], -32601);
    let bad_params = session.request("textDocument/hover", json!({ "nonsense": true }));
    assert_eq!(bad_params["error"]["code"], -32602);
    session.open(URI, VALID);
    let far = session.result(
        "textDocument/hover",
        at(URI, json!({ "line": 9999, "character": 9999 })),
    );
    assert_eq!(
        far,
        Value::Null,
        "past the end of the file is the end: nothing to show"
    );
    let close = json!({ "textDocument": { "uri": URI } });
    session.notify("textDocument/didClose", close.clone());
    session.notify("textDocument/didClose", close);
    let closed = session.request(
        "textDocument/hover",
        at(URI, json!({ "line": 0, "character": 0 })),
    );
    assert_eq!(closed["error"]["code"], -32602, "{closed}");
    assert!(session.shut_down().success());
}

#[test]
fn exit_without_shutdown_ends_with_status_1_and_requests_after_shutdown_are_refused() {
    let mut session = Session::start();
    session.notify("exit", Value::Null);
    assert_eq!(session.wait_for_exit().code(), Some(1));
    let mut session = Session::start();
    session.result("shutdown", Value::Null);
    let late = session.request(
        "textDocument/hover",
        at(URI, json!({ "line": 0, "character": 0 })),
    );
    assert_eq!(late["error"]["code"], -32600);
    session.notify("exit", Value::Null);
    assert_eq!(session.wait_for_exit().code(), Some(0));
}

/// A field of `count` circles, one per line, `d_max` last.
fn field(count: usize) -> String {
    let mut text = String::from("scenario \"grid\" {\n  robot point_mass { start = (-1, -1) }\n  target { center = (400, 400)  radius = 0.5 }\n");
    for i in 0..count {
        text += &format!(
            "  circle {{ center = ({}.5, {}.5)  radius = 0.2 }}\n",
            i % 316,
            i / 316
        );
    }
    text + "  d_max = 0.2\n}\n"
}

#[test]
fn a_hover_is_answered_while_a_file_of_100_000_obstacles_compiles() {
    let mut session = Session::start();
    let text = field(100_000);
    let big = "file:///work/fields/big.nav";
    session.open(big, &text);
    let asked = Instant::now();
    let hover = session.request(
        "textDocument/hover",
        at(big, position_of(&text, "d_max", 0, 0)),
    );
    let answered = asked.elapsed();
    let shown = hover["result"]["contents"]["value"]
        .as_str()
        .expect("markdown");
    assert!(shown.contains("`d_max`"), "{shown}");
    let diagnostics_first = session
        .notifications
        .iter()
        .any(|m| m["params"]["uri"] == big);
    assert!(
        !diagnostics_first,
        "the hover waited for the compile ({answered:?})"
    );
    let compiled = session.diagnostics(big, 1);
    assert!(compiled.is_empty(), "{compiled:?}");
    assert!(
        answered < Duration::from_secs(2),
        "a hover took {answered:?}"
    );
    assert!(session.shut_down().success());
}

/// The transcript of a short session, for docs/tooling.md: a diagnostic
/// and a hover, as the server sends them.
#[test]
fn a_short_session_transcript() {
    let mut session = Session::start();
    session.transcript.clear();
    let text = "scenario \"a\" {\n  robot point_mass { start = (1, 1) }\n  target { centre = (9, 9) }\n  d_max = 1\n}\n";
    session.open("file:///demo.nav", text);
    session.diagnostics("file:///demo.nav", 1);
    session.result(
        "textDocument/hover",
        at("file:///demo.nav", position_of(text, "d_max", 0, 2)),
    );
    let lines: Vec<String> = session
        .transcript
        .iter()
        .map(|(from, message)| format!("{from} {message}"))
        .collect();
    insta::with_settings!(
        { snapshot_path => concat!(env!("CARGO_MANIFEST_DIR"), "/tests/snapshots") },
        { insta::assert_snapshot!(lines.join("\n")) }
    );
    assert!(session.shut_down().success());
}
