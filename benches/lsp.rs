//! The language server's answer to an edit: a change to a file of 1000
//! obstacles, from the `didChange` to its `publishDiagnostics` (the
//! debounce included), served in-process over the same channels the stdio
//! transport feeds (target: under 50 ms).

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use crossbeam_channel::{unbounded, Receiver, Sender};
use lsp_server::{Message, Notification, Request};
use serde_json::{json, Value};

const URI: &str = "file:///bench/field.nav";

/// A field of `count` circles, one per line, with one fault to report.
fn field(count: usize) -> String {
    let mut text = String::from("scenario \"grid\" {\n  robot point_mass { start = (-1, -1) }\n  target { center = (400, 400)  radius = 0.5 }\n  d_max = 0.2\n");
    for i in 0..count {
        text += &format!(
            "  circle {{ center = ({}.5, {}.5)  radius = 0.2 }}\n",
            i % 100,
            i / 100
        );
    }
    text + "  circle { center = (-5, -5)  radius = 0 }\n}\n"
}

fn notify(to_server: &Sender<Message>, method: &str, params: Value) {
    let message = Notification::new(method.to_owned(), params);
    to_server.send(message.into()).expect("the server runs");
}

/// Waits for the diagnostics of `version`; they must report the fault.
fn diagnostics(from_server: &Receiver<String>, version: i32) {
    loop {
        let text = from_server
            .recv_timeout(Duration::from_secs(60))
            .expect("an answer");
        let message: Value = serde_json::from_str(&text).expect("JSON");
        if message["method"] == "textDocument/publishDiagnostics"
            && message["params"]["version"] == version
        {
            assert_eq!(
                message["params"]["diagnostics"][0]["code"],
                "navsim::out_of_range"
            );
            return;
        }
    }
}

fn change(c: &mut Criterion) {
    let (to_server, incoming) = unbounded();
    let (outgoing, from_server) = unbounded();
    let server = std::thread::spawn(move || navsim::lsp::serve(&incoming, outgoing));
    let initialize = Request::new(
        1.into(),
        "initialize".to_owned(),
        json!({ "capabilities": {} }),
    );
    to_server.send(initialize.into()).expect("the server runs");
    let text = field(1000);
    let document = json!({ "uri": URI, "languageId": "navsim", "version": 1, "text": text });
    notify(
        &to_server,
        "textDocument/didOpen",
        json!({ "textDocument": document }),
    );
    diagnostics(&from_server, 1);
    let last_circle = text
        .lines()
        .nth(1003)
        .expect("the last circle of the field");
    let radius = last_circle.find("radius = ").expect("a radius") + "radius = ".len();
    let mut version = 1;
    let mut group = c.benchmark_group("lsp");
    group.sample_size(30);
    group.bench_function("change_1000_obstacles_to_diagnostics", |b| {
        b.iter(|| {
            version += 1;
            // Type one digit into the last radius of the field and back.
            let digit = if version % 2 == 0 { "0.25" } else { "0.2" };
            let written = if version % 2 == 0 { "0.2" } else { "0.25" };
            let at = json!({ "line": 1003, "character": radius });
            let end = json!({ "line": 1003, "character": radius + written.len() });
            let edit = json!([{ "range": { "start": at, "end": end }, "text": digit }]);
            let document = json!({ "uri": URI, "version": version });
            notify(
                &to_server,
                "textDocument/didChange",
                json!({ "textDocument": document, "contentChanges": edit }),
            );
            diagnostics(&from_server, version);
        })
    });
    group.finish();
    notify(&to_server, "exit", Value::Null);
    server.join().expect("the server ends");
}

criterion_group!(benches, change);
criterion_main!(benches);
