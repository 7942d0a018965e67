//! JSON-RPC over standard input and output, framed by `Content-Length`
//! headers.
//!
//! `lsp-server`'s own stdio transport ends the connection at the first
//! payload that is not a JSON-RPC message. This one keeps its message
//! types and answers such a payload as JSON-RPC asks, with an error whose
//! id is `null` (`-32700` for text that is not JSON, `-32600` for JSON that
//! is not a message, with the message's id when it has one), then reads
//! on. A header it cannot read is skipped up to the next blank line, and
//! answered with `-32600`; only the end of the input ends the reader.

use std::io::{self, BufRead, Read, Write};
use std::thread;

use crossbeam_channel::{Receiver, Sender};
use lsp_server::{ErrorCode, Message};
use serde_json::{json, Value};

/// The largest payload read; a larger one is skipped and refused (a file
/// the compiler refuses anyway, with room for its JSON escapes).
const MAX_PAYLOAD_BYTES: usize = 2 * crate::model::MAX_FILE_BYTES;

/// The JSON text of `message`, as sent: with its `"jsonrpc": "2.0"`.
pub(crate) fn encode(message: &Message) -> String {
    let mut value = serde_json::to_value(message).unwrap_or(Value::Null);
    if let Value::Object(fields) = &mut value {
        fields.insert("jsonrpc".to_owned(), json!("2.0"));
    }
    value.to_string()
}

/// Starts the reader (stdin → `incoming`) and the writer (the server's
/// `to_write` and the reader's answers to malformed payloads → stdout)
/// threads. The writer ends once the server drops its end of `to_write`
/// and all of it is written; the reader, when the input ends.
pub(crate) fn stdio(
    incoming: Sender<Message>,
    to_write: Receiver<String>,
) -> io::Result<thread::JoinHandle<()>> {
    let (answers, answered) = crossbeam_channel::unbounded();
    thread::Builder::new()
        .name("lsp-reader".to_owned())
        .spawn(move || read_messages(&mut io::stdin().lock(), &incoming, &answers))?;
    thread::Builder::new()
        .name("lsp-writer".to_owned())
        .spawn(move || write_messages(&mut io::stdout().lock(), &to_write, answered))
}

fn write_messages(
    output: &mut impl Write,
    to_write: &Receiver<String>,
    mut answered: Receiver<String>,
) {
    loop {
        let body = crossbeam_channel::select! {
            recv(to_write) -> body => match body {
                Ok(body) => body,
                Err(_) => return,
            },
            recv(answered) -> body => match body {
                Ok(body) => body,
                // The reader is done: only the server writes from now on.
                Err(_) => {
                    answered = crossbeam_channel::never();
                    continue;
                }
            },
        };
        if write_frame(output, &body).is_err() {
            return;
        }
    }
}

/// Reads frames until the input ends (or `incoming` is dropped).
fn read_messages(input: &mut impl BufRead, incoming: &Sender<Message>, outgoing: &Sender<String>) {
    loop {
        let message = match read_frame(input) {
            Ok(Some(body)) => decode(&body),
            Ok(None) => return,
            Err(Refused::Closed) => return,
            Err(Refused::Header(why)) => Err(error_without_id(ErrorCode::InvalidRequest, &why)),
        };
        let sent = match message {
            Ok(message) => incoming.send(message).is_ok(),
            Err(reply) => outgoing.send(reply).is_ok(),
        };
        if !sent {
            return;
        }
    }
}

/// Why a frame was not read.
enum Refused {
    /// The input failed, or ended inside a frame.
    Closed,
    Header(String),
}

/// One payload, `None` at the end of the input.
fn read_frame(input: &mut impl BufRead) -> Result<Option<Vec<u8>>, Refused> {
    let mut length = None;
    let mut bad_header = None;
    let mut line = String::new();
    loop {
        line.clear();
        if input.read_line(&mut line).map_err(|_| Refused::Closed)? == 0 {
            return Ok(None);
        }
        let header = line.trim_end_matches(['\r', '\n']);
        if header.is_empty() {
            if length.is_some() || bad_header.is_some() {
                break;
            }
            continue;
        }
        match header.split_once(':') {
            Some((name, value)) if name.trim().eq_ignore_ascii_case("content-length") => {
                match value.trim().parse::<usize>() {
                    Ok(n) => length = Some(n),
                    Err(_) => bad_header = Some(format!("unreadable Content-Length {value:?}")),
                }
            }
            Some(_) => {}
            None => bad_header = Some(format!("malformed header {header:?}")),
        }
    }
    let Some(length) = length.filter(|_| bad_header.is_none()) else {
        let why = bad_header.unwrap_or_else(|| "no Content-Length header".to_owned());
        return Err(Refused::Header(why));
    };
    if length > MAX_PAYLOAD_BYTES {
        io::copy(&mut input.take(length as u64), &mut io::sink()).map_err(|_| Refused::Closed)?;
        let why = format!("a payload of {length} bytes is over the limit of {MAX_PAYLOAD_BYTES}");
        return Err(Refused::Header(why));
    }
    let mut body = vec![0; length];
    input.read_exact(&mut body).map_err(|_| Refused::Closed)?;
    Ok(Some(body))
}

/// The message in `body`, or the error to answer it with.
fn decode(body: &[u8]) -> Result<Message, String> {
    let value: Value = serde_json::from_slice(body)
        .map_err(|e| error_without_id(ErrorCode::ParseError, &format!("not JSON: {e}")))?;
    let id = value.get("id").cloned();
    serde_json::from_value(value).map_err(|e| {
        let message = format!("not a JSON-RPC message: {e}");
        match id {
            Some(id) => error_body(id, ErrorCode::InvalidRequest, &message),
            None => error_without_id(ErrorCode::InvalidRequest, &message),
        }
    })
}

fn error_without_id(code: ErrorCode, message: &str) -> String {
    error_body(Value::Null, code, message)
}

fn error_body(id: Value, code: ErrorCode, message: &str) -> String {
    json!({ "jsonrpc": "2.0", "id": id, "error": { "code": code as i32, "message": message } })
        .to_string()
}

fn write_frame(output: &mut impl Write, body: &str) -> io::Result<()> {
    write!(output, "Content-Length: {}\r\n\r\n{body}", body.len())?;
    output.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(body: &str) -> String {
        format!("Content-Length: {}\r\n\r\n{body}", body.len())
    }

    /// Reads `input` to its end: the messages passed on, the replies sent.
    fn read_all(input: &str) -> (Vec<Message>, Vec<Value>) {
        let (incoming, messages) = crossbeam_channel::unbounded();
        let (outgoing, replies) = crossbeam_channel::unbounded();
        read_messages(&mut input.as_bytes(), &incoming, &outgoing);
        let replies = replies
            .try_iter()
            .map(|r| serde_json::from_str(&r).expect("JSON"));
        (messages.try_iter().collect(), replies.collect())
    }

    #[test]
    fn malformed_payloads_are_answered_and_reading_goes_on() {
        let exit = r#"{"jsonrpc":"2.0","method":"exit"}"#;
        let input = [
            frame("{not json"),
            frame(r#"{"jsonrpc":"2.0","id":7,"params":{}}"#),
            "Content-Length: x\r\n\r\n".to_owned(),
            frame(exit),
        ]
        .concat();
        let (messages, replies) = read_all(&input);
        assert_eq!(messages.len(), 1, "{messages:?}");
        let codes: Vec<(Value, Value)> = replies
            .iter()
            .map(|r| (r["id"].clone(), r["error"]["code"].clone()))
            .collect();
        assert_eq!(
            codes,
            [
                (Value::Null, json!(-32700)),
                (json!(7), json!(-32600)),
                (Value::Null, json!(-32600))
            ]
        );
    }

    #[test]
    fn frames_round_trip_through_encode() {
        let message = Message::Notification(lsp_server::Notification::new("exit".to_owned(), ()));
        let (messages, replies) = read_all(&frame(&encode(&message)));
        assert!(replies.is_empty());
        assert!(matches!(&messages[..], [Message::Notification(n)] if n.method == "exit"));
    }
}
