//! The compile thread: the server hands it each new version of a document
//! and reads back diagnostics, so a slow compile (a file of 100 000
//! obstacles) never stops the server from answering.
//!
//! Versions are debounced and coalesced: the worker waits until no new
//! version has come for [`DEBOUNCE`], and before each compile it takes
//! every version that queued meanwhile, so it only compiles the newest
//! version of each document. The server drops a result whose version is
//! no longer the document's (a compile already under way is not stopped:
//! `model::compile` has no way to be interrupted, and its result is simply
//! dropped).

use std::collections::HashMap;
use std::sync::Arc;
use std::thread;
use std::time::Duration;

use crossbeam_channel::{Receiver, RecvTimeoutError, Sender};
use lsp_types::Uri;

use super::diagnostics;
use super::line_index::LineIndex;
use crate::model;

/// How long the worker waits for the typing to pause before it compiles.
pub const DEBOUNCE: Duration = Duration::from_millis(20);

/// A version of a document to compile.
#[derive(Debug, Clone)]
pub(crate) struct Job {
    pub uri: Uri,
    pub version: i32,
    pub text: Arc<str>,
    pub lines: Arc<LineIndex>,
}

/// What the worker is asked to do.
#[derive(Debug)]
pub(crate) enum Request {
    Compile(Job),
    /// The document was closed: forget any version still waiting.
    Forget(Uri),
}

/// The diagnostics of one version.
#[derive(Debug)]
pub(crate) struct Checked {
    pub uri: Uri,
    pub version: i32,
    pub diagnostics: Vec<lsp_types::Diagnostic>,
}

/// Starts the worker; it ends when `requests` is dropped.
pub(crate) fn spawn(
    requests: Receiver<Request>,
    results: Sender<Checked>,
) -> std::io::Result<thread::JoinHandle<()>> {
    thread::Builder::new()
        .name("lsp-compile".to_owned())
        .spawn(move || run(&requests, &results))
}

fn run(requests: &Receiver<Request>, results: &Sender<Checked>) {
    let mut waiting: HashMap<String, Job> = HashMap::new();
    while let Ok(request) = requests.recv() {
        take(&mut waiting, request);
        loop {
            match requests.recv_timeout(DEBOUNCE) {
                Ok(request) => take(&mut waiting, request),
                Err(RecvTimeoutError::Timeout) => break,
                Err(RecvTimeoutError::Disconnected) => return,
            }
        }
        while let Some(uri) = waiting.keys().next().cloned() {
            let Some(job) = waiting.remove(&uri) else {
                break;
            };
            if results.send(check(&job)).is_err() {
                return;
            }
            for request in requests.try_iter() {
                take(&mut waiting, request);
            }
        }
    }
}

/// Records `request`: a newer version replaces an older one. (Keyed by
/// the URI's text: `Uri` caches its parts inside, which a key should not.)
fn take(waiting: &mut HashMap<String, Job>, request: Request) {
    match request {
        Request::Compile(job) => {
            waiting.insert(job.uri.as_str().to_owned(), job);
        }
        Request::Forget(uri) => {
            waiting.remove(uri.as_str());
        }
    }
}

/// Compiles one version as `navsim check` does.
pub(crate) fn check(job: &Job) -> Checked {
    let name = job.uri.path().as_str().rsplit('/').next().unwrap_or("");
    let found = match model::compile(name, job.text.as_bytes()) {
        Ok(compiled) => compiled.warnings,
        Err(errors) => errors,
    };
    Checked {
        uri: job.uri.clone(),
        version: job.version,
        diagnostics: diagnostics::to_lsp(&found, &job.uri, &job.text, &job.lines),
    }
}
