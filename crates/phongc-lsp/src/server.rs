//! The server's loop: messages in, answers and diagnostics out.

use crate::features;
use crate::transport::{Frame, read_frame, write_frame};
use crate::workspace::Workspace;
use lsp_types as lsp;
use serde_json::{Value, json};
use std::io::{BufRead, Write};
use std::path::PathBuf;
use std::sync::mpsc;

/// JSON-RPC's error codes.
mod code {
    pub const PARSE_ERROR: i64 = -32700;
    pub const INVALID_REQUEST: i64 = -32600;
    pub const METHOD_NOT_FOUND: i64 = -32601;
    pub const INVALID_PARAMS: i64 = -32602;
    pub const SERVER_NOT_INITIALIZED: i64 = -32002;
    pub const REQUEST_FAILED: i64 = -32803;
}

struct Server<W: Write> {
    output: W,
    workspace: Workspace,
    initialized: bool,
    shutting_down: bool,
    /// Documents changed since diagnostics were last published.
    dirty: bool,
    /// The URIs diagnostics were published for, so files that leave the program are
    /// cleared.
    published: Vec<String>,
}

/// Serves the protocol on `input` and `output` until `exit` or the end of `input`; the
/// process's exit status (0 after `shutdown`, 1 otherwise, as the protocol asks).
pub fn serve<R: BufRead + Send + 'static, W: Write>(input: R, output: W) -> std::io::Result<i32> {
    // Frames are read on their own thread, so that changes arriving together can be
    // analysed once, after the last of them.
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let mut input = input;
        loop {
            let frame = read_frame(&mut input);
            let end = !matches!(frame, Ok(Some(_)));
            if tx.send(frame).is_err() || end {
                return;
            }
        }
    });
    let mut server = Server {
        output,
        workspace: Workspace::default(),
        initialized: false,
        shutting_down: false,
        dirty: false,
        published: Vec::new(),
    };
    loop {
        let frame = match rx.recv() {
            Ok(Ok(Some(frame))) => frame,
            // The end of the input, or a read error: the client is gone.
            _ => return Ok(1),
        };
        if let Some(status) = server.handle(frame)? {
            return Ok(status);
        }
        // Publish once the queue is empty: a burst of changes is analysed once.
        loop {
            match rx.try_recv() {
                Ok(Ok(Some(frame))) => {
                    if let Some(status) = server.handle(frame)? {
                        return Ok(status);
                    }
                }
                Ok(_) => return Ok(1),
                Err(_) => break,
            }
        }
        if server.dirty {
            server.publish()?;
        }
    }
}

impl<W: Write> Server<W> {
    fn send(&mut self, message: Value) -> std::io::Result<()> {
        write_frame(&mut self.output, &message)
    }

    fn error(&mut self, id: Value, code: i64, message: impl Into<String>) -> std::io::Result<()> {
        let message: String = message.into();
        self.send(
            json!({ "jsonrpc": "2.0", "id": id, "error": { "code": code, "message": message } }),
        )
    }

    /// Handles one frame; `Some(status)` when the server must exit.
    fn handle(&mut self, frame: Frame) -> std::io::Result<Option<i32>> {
        let message = match frame {
            Frame::Message(message) => message,
            Frame::Malformed(why) => {
                self.error(Value::Null, code::PARSE_ERROR, why)?;
                return Ok(None);
            }
        };
        let Some(object) = message.as_object() else {
            self.error(
                Value::Null,
                code::INVALID_REQUEST,
                "a message must be a JSON object",
            )?;
            return Ok(None);
        };
        let id = object.get("id").cloned();
        let Some(method) = object.get("method").and_then(Value::as_str) else {
            // A response to a request of ours (we send none), or nonsense.
            if object.get("result").is_none() && object.get("error").is_none() {
                self.error(
                    id.unwrap_or(Value::Null),
                    code::INVALID_REQUEST,
                    "a message without `method`",
                )?;
            }
            return Ok(None);
        };
        let method = method.to_string();
        let params = object.get("params").cloned().unwrap_or(Value::Null);
        match id {
            Some(id) => self.request(id, &method, params)?,
            None => return self.notification(&method, params),
        }
        Ok(None)
    }

    fn request(&mut self, id: Value, method: &str, params: Value) -> std::io::Result<()> {
        if !(id.is_number() || id.is_string()) {
            return self.error(
                Value::Null,
                code::INVALID_REQUEST,
                "an id must be a number or a string",
            );
        }
        if method == "initialize" {
            self.initialize(&params);
            return self.send(json!({ "jsonrpc": "2.0", "id": id, "result": capabilities() }));
        }
        if !self.initialized {
            return self.error(id, code::SERVER_NOT_INITIALIZED, "initialize first");
        }
        if method == "shutdown" {
            self.shutting_down = true;
            return self.send(json!({ "jsonrpc": "2.0", "id": id, "result": null }));
        }
        match self.answer(method, params) {
            Ok(result) => self.send(json!({ "jsonrpc": "2.0", "id": id, "result": result })),
            Err((code, message)) => self.error(id, code, message),
        }
    }

    fn initialize(&mut self, params: &Value) {
        self.initialized = true;
        let mut roots: Vec<PathBuf> = params["workspaceFolders"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(|f| crate::uri::to_path(f["uri"].as_str()?))
            .collect();
        if roots.is_empty()
            && let Some(root) = params["rootUri"].as_str().and_then(crate::uri::to_path)
        {
            roots.push(root);
        }
        self.workspace.set_roots(roots);
    }

    fn notification(&mut self, method: &str, params: Value) -> std::io::Result<Option<i32>> {
        if method == "exit" {
            return Ok(Some(if self.shutting_down { 0 } else { 1 }));
        }
        if !self.initialized {
            return Ok(None); // the protocol drops notifications before `initialize`
        }
        let document = |params: &Value| -> Option<PathBuf> {
            crate::uri::to_path(params["textDocument"]["uri"].as_str()?)
        };
        match method {
            "textDocument/didOpen" => {
                if let (Some(path), Some(text)) =
                    (document(&params), params["textDocument"]["text"].as_str())
                {
                    self.workspace.set(path, text.to_string());
                    self.dirty = true;
                }
            }
            "textDocument/didChange" => {
                // Full synchronisation: the last change holds the whole text.
                let text = params["contentChanges"]
                    .as_array()
                    .and_then(|c| c.last())
                    .and_then(|c| c["text"].as_str());
                if let (Some(path), Some(text)) = (document(&params), text) {
                    self.workspace.set(path, text.to_string());
                    self.dirty = true;
                }
            }
            "textDocument/didClose" => {
                if let Some(path) = document(&params) {
                    self.workspace.close(&path);
                    self.dirty = true;
                }
            }
            "textDocument/didSave" => {
                let saved = document(&params).map(|path| vec![path]);
                self.workspace.changed_on_disk(saved.as_deref());
                self.dirty = true;
            }
            "workspace/didChangeWatchedFiles" => {
                // Every changed file, or, where one cannot be named, any may have.
                let changed: Option<Vec<PathBuf>> =
                    params["changes"].as_array().and_then(|changes| {
                        changes
                            .iter()
                            .map(|c| crate::uri::to_path(c["uri"].as_str()?))
                            .collect()
                    });
                self.workspace.changed_on_disk(changed.as_deref());
                self.dirty = true;
            }
            // `initialized`, `$/cancelRequest`, `$/setTrace`, …: nothing to do.
            _ => {}
        }
        Ok(None)
    }

    fn publish(&mut self) -> std::io::Result<()> {
        self.dirty = false;
        let mut all = features::diagnostics(self.workspace.analysis());
        for uri in std::mem::take(&mut self.published) {
            all.entry(uri).or_default();
        }
        for (uri, diagnostics) in &all {
            self.send(json!({
                "jsonrpc": "2.0",
                "method": "textDocument/publishDiagnostics",
                "params": { "uri": uri, "diagnostics": diagnostics },
            }))?;
        }
        self.published = all
            .into_iter()
            .filter(|(_, d)| !d.is_empty())
            .map(|(uri, _)| uri)
            .collect();
        Ok(())
    }

    fn answer(&mut self, method: &str, params: Value) -> Result<Value, (i64, String)> {
        fn parse<T: serde::de::DeserializeOwned>(params: Value) -> Result<T, (i64, String)> {
            serde_json::from_value(params).map_err(|e| (code::INVALID_PARAMS, e.to_string()))
        }
        let to_value = |v: Result<Value, serde_json::Error>| {
            v.map_err(|e| (code::REQUEST_FAILED, e.to_string()))
        };
        // A position in a document, as a byte offset of the analysed text.
        macro_rules! at {
            ($position:expr) => {{
                let p: &lsp::TextDocumentPositionParams = $position;
                let path = crate::uri::to_path(p.text_document.uri.as_str());
                let analysis = self.workspace.analysis();
                match path.and_then(|path| analysis.document(&path)) {
                    Some(document) => {
                        let offset = document.lines.offset(&document.text, p.position);
                        Some((analysis, document, offset))
                    }
                    None => None,
                }
            }};
        }
        match method {
            "textDocument/hover" => {
                let p: lsp::HoverParams = parse(params)?;
                let answer = at!(&p.text_document_position_params)
                    .and_then(|(a, d, o)| features::hover(a, d, o));
                to_value(serde_json::to_value(answer))
            }
            "textDocument/definition" => {
                let p: lsp::GotoDefinitionParams = parse(params)?;
                let answer = at!(&p.text_document_position_params)
                    .map(|(a, d, o)| features::definition(a, d, o))
                    .unwrap_or_default();
                to_value(serde_json::to_value(answer))
            }
            "textDocument/references" => {
                let p: lsp::ReferenceParams = parse(params)?;
                let answer = at!(&p.text_document_position)
                    .map(|(a, d, o)| features::references(a, d, o))
                    .unwrap_or_default();
                to_value(serde_json::to_value(answer))
            }
            "textDocument/rename" => {
                let p: lsp::RenameParams = parse(params)?;
                let new_name = p.new_name.clone();
                match at!(&p.text_document_position) {
                    Some((a, d, o)) => match features::rename(a, d, o, &new_name) {
                        Ok(edit) => to_value(serde_json::to_value(edit)),
                        Err(why) => Err((code::REQUEST_FAILED, why)),
                    },
                    None => Err((code::REQUEST_FAILED, "not a file of the program".into())),
                }
            }
            "textDocument/completion" => {
                let p: lsp::CompletionParams = parse(params)?;
                let answer = at!(&p.text_document_position)
                    .map(|(a, d, o)| features::completion(a, d, o))
                    .unwrap_or_default();
                to_value(serde_json::to_value(answer))
            }
            "textDocument/documentSymbol" => {
                let p: lsp::DocumentSymbolParams = parse(params)?;
                let path = crate::uri::to_path(p.text_document.uri.as_str());
                let analysis = self.workspace.analysis();
                let answer = path
                    .and_then(|path| analysis.document(&path))
                    .map(features::document_symbols)
                    .unwrap_or_default();
                to_value(serde_json::to_value(answer))
            }
            "workspace/symbol" => {
                let p: lsp::WorkspaceSymbolParams = parse(params)?;
                let answer = features::workspace_symbols(self.workspace.analysis(), &p.query);
                to_value(serde_json::to_value(answer))
            }
            "textDocument/documentColor" => {
                let p: lsp::DocumentColorParams = parse(params)?;
                let path = crate::uri::to_path(p.text_document.uri.as_str());
                let analysis = self.workspace.analysis();
                let answer = path
                    .and_then(|path| analysis.document(&path))
                    .map(features::document_colors)
                    .unwrap_or_default();
                to_value(serde_json::to_value(answer))
            }
            "textDocument/colorPresentation" => {
                let p: lsp::ColorPresentationParams = parse(params)?;
                to_value(serde_json::to_value(features::color_presentation(p.color)))
            }
            _ => Err((code::METHOD_NOT_FOUND, format!("`{method}` is not served"))),
        }
    }
}

fn capabilities() -> Value {
    let capabilities = lsp::ServerCapabilities {
        text_document_sync: Some(lsp::TextDocumentSyncCapability::Options(
            lsp::TextDocumentSyncOptions {
                open_close: Some(true),
                change: Some(lsp::TextDocumentSyncKind::FULL),
                save: Some(lsp::TextDocumentSyncSaveOptions::Supported(true)),
                ..Default::default()
            },
        )),
        hover_provider: Some(lsp::HoverProviderCapability::Simple(true)),
        definition_provider: Some(lsp::OneOf::Left(true)),
        references_provider: Some(lsp::OneOf::Left(true)),
        rename_provider: Some(lsp::OneOf::Left(true)),
        document_symbol_provider: Some(lsp::OneOf::Left(true)),
        workspace_symbol_provider: Some(lsp::OneOf::Left(true)),
        color_provider: Some(lsp::ColorProviderCapability::Simple(true)),
        completion_provider: Some(lsp::CompletionOptions {
            trigger_characters: Some(vec!["=".into(), "\"".into(), ":".into(), " ".into()]),
            ..Default::default()
        }),
        ..Default::default()
    };
    json!({
        "capabilities": capabilities,
        "serverInfo": { "name": "phongc", "version": env!("CARGO_PKG_VERSION") },
    })
}
