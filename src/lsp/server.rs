//! The dispatch loop: messages from the client on one side, results from
//! the compile worker on the other; every request is answered here, at
//! once, from the documents' text (and their tree, for names), never by
//! waiting for a compile.

use std::collections::HashMap;

use crossbeam_channel::{select, unbounded, Receiver, Sender};
use lsp_server::{ErrorCode, Message, Notification, Request, Response};
use lsp_types::notification::{self as notify, Notification as _};
use lsp_types::request::{self as ask, Request as _};
use lsp_types::{
    CompletionResponse, DocumentSymbolResponse, GotoDefinitionResponse, Hover, HoverContents,
    HoverProviderCapability, InitializeResult, Location, MarkupContent, MarkupKind, OneOf,
    PositionEncodingKind, PublishDiagnosticsParams, ServerCapabilities, ServerInfo,
    TextDocumentPositionParams, TextDocumentSyncCapability, TextDocumentSyncKind, TextEdit, Uri,
};
use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::Value;

use super::documents::Document;
use super::transport::encode;
use super::worker::{self, Checked, Job};
use super::{completion, hover, symbols};
use crate::syntax::Span;

/// Where the conversation is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    /// Before `initialize`: requests are refused with `ServerNotInitialized`.
    Starting,
    Running,
    /// After `shutdown`: requests are refused, `exit` is awaited.
    ShutDown,
}

/// A request refused: a JSON-RPC error code and why.
type Refusal = (ErrorCode, String);

struct Server {
    outgoing: Sender<String>,
    worker: Sender<worker::Request>,
    /// By the URI's text (`Uri` caches its parts inside, which a key
    /// should not).
    documents: HashMap<String, Document>,
    phase: Phase,
}

/// Serves `incoming` until `exit` (or the end of the input), answering on
/// `outgoing`; true when the client shut the server down first, as the
/// protocol asks (the process then exits with 0, otherwise 1).
pub fn serve(incoming: &Receiver<Message>, outgoing: Sender<String>) -> bool {
    let (requests, worker_requests) = unbounded();
    let (worker_results, results) = unbounded();
    if let Err(error) = worker::spawn(worker_requests, worker_results) {
        eprintln!("navsim lsp: cannot start the compile thread: {error}");
        return false;
    }
    let mut server = Server {
        outgoing,
        worker: requests,
        documents: HashMap::new(),
        phase: Phase::Starting,
    };
    loop {
        select! {
            recv(incoming) -> message => match message {
                Ok(Message::Notification(n)) if n.method == notify::Exit::METHOD => break,
                Ok(message) => server.handle(message),
                Err(_) => break,
            },
            recv(results) -> checked => {
                if let Ok(checked) = checked {
                    server.publish(checked);
                }
            }
        }
    }
    server.phase == Phase::ShutDown
}

impl Server {
    fn send(&self, message: impl Into<Message>) {
        // The writer is gone only when the client is: nothing to tell then.
        let _ = self.outgoing.send(encode(&message.into()));
    }

    fn handle(&mut self, message: Message) {
        match message {
            Message::Request(request) => self.answer(request),
            Message::Notification(notification) if self.phase == Phase::Running => {
                self.notice(notification);
            }
            // Notifications before `initialize` or after `shutdown`, and
            // responses (the server asks nothing), are dropped.
            Message::Notification(_) | Message::Response(_) => {}
        }
    }

    fn answer(&mut self, request: Request) {
        let id = request.id.clone();
        let result = match (self.phase, request.method.as_str()) {
            (Phase::Starting, ask::Initialize::METHOD) => {
                self.phase = Phase::Running;
                Ok(serde_json::to_value(initialize_result()).unwrap_or_default())
            }
            (Phase::Starting, _) => Err((
                ErrorCode::ServerNotInitialized,
                "the server is not initialized yet".to_owned(),
            )),
            (Phase::ShutDown, _) => Err((
                ErrorCode::InvalidRequest,
                "the server has been shut down".to_owned(),
            )),
            (Phase::Running, ask::Initialize::METHOD) => Err((
                ErrorCode::InvalidRequest,
                "the server is initialized already".to_owned(),
            )),
            (Phase::Running, ask::Shutdown::METHOD) => {
                self.phase = Phase::ShutDown;
                Ok(Value::Null)
            }
            (Phase::Running, _) => self.dispatch(request),
        };
        self.send(match result {
            Ok(value) => Response::new_ok(id, value),
            Err((code, message)) => Response::new_err(id, code as i32, message),
        });
    }

    fn dispatch(&mut self, request: Request) -> Result<Value, Refusal> {
        match request.method.as_str() {
            ask::HoverRequest::METHOD => handle(request, |p| self.hover(p)),
            ask::Completion::METHOD => handle(request, |p| self.completion(p)),
            ask::GotoDefinition::METHOD => handle(request, |p| self.definition(p)),
            ask::References::METHOD => handle(request, |p| self.references(p)),
            ask::DocumentSymbolRequest::METHOD => handle(request, |p| self.symbols(p)),
            ask::Formatting::METHOD => handle(request, |p| self.format(p)),
            method => Err((ErrorCode::MethodNotFound, format!("no method {method:?}"))),
        }
    }

    fn notice(&mut self, notification: Notification) {
        match notification.method.as_str() {
            notify::DidOpenTextDocument::METHOD => {
                if let Ok(p) = params::<lsp_types::DidOpenTextDocumentParams>(notification) {
                    let document = p.text_document;
                    let opened = Document::new(document.version, document.text);
                    self.documents
                        .insert(document.uri.as_str().to_owned(), opened);
                    self.compile(&document.uri);
                }
            }
            notify::DidChangeTextDocument::METHOD => {
                if let Ok(p) = params::<lsp_types::DidChangeTextDocumentParams>(notification) {
                    let uri = p.text_document.uri;
                    if let Some(document) = self.documents.get_mut(uri.as_str()) {
                        document.change(p.text_document.version, p.content_changes);
                        self.compile(&uri);
                    }
                }
            }
            notify::DidCloseTextDocument::METHOD => {
                if let Ok(p) = params::<lsp_types::DidCloseTextDocumentParams>(notification) {
                    let uri = p.text_document.uri;
                    // A document closed twice is closed once.
                    if self.documents.remove(uri.as_str()).is_some() {
                        let _ = self.worker.send(worker::Request::Forget(uri.clone()));
                        self.publish_diagnostics(uri, Vec::new(), None);
                    }
                }
            }
            // Everything else (`initialized`, `didSave`, `$/cancelRequest`:
            // each request is answered before the next is read) needs nothing.
            _ => {}
        }
    }

    /// Hands the document's current version to the worker.
    fn compile(&self, uri: &Uri) {
        if let Some(document) = self.documents.get(uri.as_str()) {
            let _ = self.worker.send(worker::Request::Compile(Job {
                uri: uri.clone(),
                version: document.version,
                text: document.text.clone(),
                lines: document.lines.clone(),
            }));
        }
    }

    /// Publishes a compile's diagnostics, unless the document has changed
    /// (or closed) since that version.
    fn publish(&self, checked: Checked) {
        let current = self.documents.get(checked.uri.as_str()).map(|d| d.version);
        if current == Some(checked.version) {
            self.publish_diagnostics(checked.uri, checked.diagnostics, Some(checked.version));
        }
    }

    fn publish_diagnostics(
        &self,
        uri: Uri,
        diagnostics: Vec<lsp_types::Diagnostic>,
        version: Option<i32>,
    ) {
        let params = PublishDiagnosticsParams {
            uri,
            diagnostics,
            version,
        };
        self.send(Notification::new(
            notify::PublishDiagnostics::METHOD.to_owned(),
            params,
        ));
    }

    fn document(&self, uri: &Uri) -> Result<&Document, Refusal> {
        self.documents.get(uri.as_str()).ok_or_else(|| {
            (
                ErrorCode::InvalidParams,
                format!("no open document {}", uri.as_str()),
            )
        })
    }

    /// The document and byte offset a position request is about.
    fn located(&self, at: &TextDocumentPositionParams) -> Result<(&Document, usize), Refusal> {
        let document = self.document(&at.text_document.uri)?;
        let offset = document.lines.offset(&document.text, at.position);
        Ok((document, offset))
    }

    fn hover(&self, p: lsp_types::HoverParams) -> Result<Option<Hover>, Refusal> {
        let (document, offset) = self.located(&p.text_document_position_params)?;
        Ok(hover::at(document, offset).map(|(markdown, span)| Hover {
            contents: HoverContents::Markup(MarkupContent {
                kind: MarkupKind::Markdown,
                value: markdown,
            }),
            range: Some(document.lines.range(&document.text, span)),
        }))
    }

    fn completion(&self, p: lsp_types::CompletionParams) -> Result<CompletionResponse, Refusal> {
        let (document, offset) = self.located(&p.text_document_position)?;
        Ok(CompletionResponse::Array(completion::at(
            &document.text,
            offset,
        )))
    }

    /// The binding named or used at a position: its document, and the
    /// spans of its name and of its uses.
    fn binding_at(
        &self,
        at: &TextDocumentPositionParams,
    ) -> Result<Option<(Span, Vec<Span>)>, Refusal> {
        let (document, offset) = self.located(at)?;
        let Some(parsed) = document.parsed() else {
            return Ok(None);
        };
        let names = &parsed.names;
        Ok(names.binding_at(offset).map(|index| {
            (
                names.bindings[index].name_span,
                names.uses_of(index).collect(),
            )
        }))
    }

    fn location(&self, uri: &Uri, span: Span) -> Location {
        let document = &self.documents[uri.as_str()];
        Location::new(uri.clone(), document.lines.range(&document.text, span))
    }

    fn definition(
        &self,
        p: lsp_types::GotoDefinitionParams,
    ) -> Result<Option<GotoDefinitionResponse>, Refusal> {
        let at = &p.text_document_position_params;
        let found = self.binding_at(at)?;
        let uri = &at.text_document.uri;
        Ok(found.map(|(name, _)| GotoDefinitionResponse::Scalar(self.location(uri, name))))
    }

    fn references(&self, p: lsp_types::ReferenceParams) -> Result<Option<Vec<Location>>, Refusal> {
        let at = &p.text_document_position;
        let Some((name, uses)) = self.binding_at(at)? else {
            return Ok(None);
        };
        let declaration = p.context.include_declaration.then_some(name);
        let spans = declaration.into_iter().chain(uses);
        let uri = &at.text_document.uri;
        Ok(Some(spans.map(|span| self.location(uri, span)).collect()))
    }

    fn symbols(
        &self,
        p: lsp_types::DocumentSymbolParams,
    ) -> Result<Option<DocumentSymbolResponse>, Refusal> {
        let document = self.document(&p.text_document.uri)?;
        Ok(document.parsed().map(|parsed| {
            let outline = symbols::of(&parsed.file, &document.text, &document.lines);
            DocumentSymbolResponse::Nested(outline)
        }))
    }

    /// The document in the layout of `navsim fmt`, as one edit of the whole
    /// text; no edit when it is formatted already, or does not parse (its
    /// diagnostics say why).
    fn format(
        &self,
        p: lsp_types::DocumentFormattingParams,
    ) -> Result<Option<Vec<TextEdit>>, Refusal> {
        let document = self.document(&p.text_document.uri)?;
        let text = &*document.text;
        let Ok(formatted) = crate::format::format_source(text) else {
            return Ok(None);
        };
        let whole = document.lines.range(text, Span::new(0, text.len()));
        Ok((formatted != text).then(|| vec![TextEdit::new(whole, formatted)]))
    }
}

/// Reads a request's params and runs `handler` on them.
fn handle<P: DeserializeOwned, R: Serialize>(
    request: Request,
    handler: impl FnOnce(P) -> Result<R, Refusal>,
) -> Result<Value, Refusal> {
    let params = serde_json::from_value(request.params)
        .map_err(|e| (ErrorCode::InvalidParams, format!("{}: {e}", request.method)))?;
    let result = handler(params)?;
    serde_json::to_value(result).map_err(|e| (ErrorCode::InternalError, e.to_string()))
}

/// A notification's params; a malformed one is dropped, as the protocol
/// has no way to answer a notification.
fn params<P: DeserializeOwned>(notification: Notification) -> Result<P, serde_json::Error> {
    serde_json::from_value(notification.params)
}

fn initialize_result() -> InitializeResult {
    InitializeResult {
        capabilities: ServerCapabilities {
            position_encoding: Some(PositionEncodingKind::UTF16),
            text_document_sync: Some(TextDocumentSyncCapability::Kind(
                TextDocumentSyncKind::INCREMENTAL,
            )),
            hover_provider: Some(HoverProviderCapability::Simple(true)),
            completion_provider: Some(lsp_types::CompletionOptions::default()),
            definition_provider: Some(OneOf::Left(true)),
            references_provider: Some(OneOf::Left(true)),
            document_symbol_provider: Some(OneOf::Left(true)),
            document_formatting_provider: Some(OneOf::Left(true)),
            ..ServerCapabilities::default()
        },
        server_info: Some(ServerInfo {
            name: "navsim".to_owned(),
            version: Some(env!("CARGO_PKG_VERSION").to_owned()),
        }),
    }
}
