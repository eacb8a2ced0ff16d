//! The page's HTTP interface: JSON in and out, every refusal a 4xx (or a 503 when busy)
//! with a message. Every request passes the guard first (`guard.rs`: Host, Origin, the
//! run's secret); checking, drawing and judging are bounded work (`work.rs`).

use crate::files::{FileError, Root};
use crate::guard::{self, Access};
use crate::page;
use crate::program::{self, ProgramError};
use crate::work::{Capacity, Ticket, Turned, Work};
use axum::Json;
use axum::extract::rejection::JsonRejection;
use axum::extract::{DefaultBodyLimit, FromRequest, Query, Request, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use serde::Deserialize;
use serde::de::DeserializeOwned;
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

/// The largest request body accepted, in bytes: a program's unsaved files together.
pub const MAX_BODY_BYTES: usize = 4 << 20;

/// What every request shares.
#[derive(Clone)]
struct Served {
    root: Root,
    /// Held while a file is compared with its base version and replaced, so two saves of
    /// one file cannot both pass the comparison.
    writing: Arc<Mutex<()>>,
    /// Checking, drawing and judging, bounded.
    work: Work,
}

/// The router of the page and its API, serving `root` to the requests `access` allows,
/// with at most `capacity` of checking, drawing and judging at once.
pub fn router(root: Root, access: Access, capacity: Capacity) -> axum::Router {
    let served = Served {
        root,
        writing: Arc::new(Mutex::new(())),
        work: Work::new(capacity),
    };
    axum::Router::new()
        .route("/", get(|| async { page::asset("index.html") }))
        .route("/app.js", get(|| async { page::asset("app.js") }))
        .route("/style.css", get(|| async { page::asset("style.css") }))
        .route("/webgl.js", get(|| async { page::asset("webgl.js") }))
        .route("/webgpu.js", get(|| async { page::asset("webgpu.js") }))
        .route("/api/files", get(list))
        .route("/api/file", get(read).put(write))
        .route("/api/versions", get(versions))
        .route("/api/check", post(check))
        .route("/api/reference", post(reference))
        .route("/api/draw", post(draw))
        .route("/api/compare", post(compare))
        .route("/api/probe", post(probe))
        .route("/api/terms", post(terms))
        .route("/api/models", post(models))
        .layer(DefaultBodyLimit::max(MAX_BODY_BYTES))
        .with_state(served)
        .layer(axum::middleware::from_fn_with_state(access, guard::guard))
}

/// A refusal: a status, a JSON body `{ "error": message, ... }` and any headers.
struct Refusal(Response);

impl Refusal {
    fn new(status: StatusCode, body: serde_json::Value) -> Refusal {
        Refusal((status, Json(body)).into_response())
    }
}

impl IntoResponse for Refusal {
    fn into_response(self) -> Response {
        self.0
    }
}

impl From<Turned> for Refusal {
    fn from(turned: Turned) -> Refusal {
        Refusal(turned.into_response())
    }
}

impl From<JsonRejection> for Refusal {
    fn from(rejection: JsonRejection) -> Refusal {
        Refusal::new(
            rejection.status(),
            serde_json::json!({ "error": rejection.body_text() }),
        )
    }
}

fn file_status(e: &FileError) -> StatusCode {
    match e {
        FileError::OutsideRoot(_) | FileError::Kind { .. } => StatusCode::FORBIDDEN,
        FileError::NotFound(_) => StatusCode::NOT_FOUND,
        FileError::Conflict { .. } => StatusCode::CONFLICT,
        FileError::NotText(_) => StatusCode::UNPROCESSABLE_ENTITY,
        FileError::Io { .. } => StatusCode::INTERNAL_SERVER_ERROR,
    }
}

impl From<FileError> for Refusal {
    fn from(e: FileError) -> Refusal {
        let mut body = serde_json::json!({ "error": e.to_string() });
        if let FileError::Conflict { current, .. } = &e {
            body["current"] = serde_json::json!(current);
        }
        Refusal::new(file_status(&e), body)
    }
}

impl From<ProgramError> for Refusal {
    fn from(e: ProgramError) -> Refusal {
        let status = match &e {
            ProgramError::File(f) => file_status(f),
            ProgramError::NotProgram(_) => StatusCode::FORBIDDEN,
            ProgramError::TooManyEdits(_) => StatusCode::PAYLOAD_TOO_LARGE,
            ProgramError::HasErrors
            | ProgramError::NoScene(_)
            | ProgramError::NoObject(..)
            | ProgramError::NoShader(_)
            | ProgramError::BadSize(..)
            | ProgramError::BadImage(_)
            | ProgramError::BadCoefficients(_)
            | ProgramError::Probe(phongc_reference::ProbeError::Outside { .. }) => {
                StatusCode::UNPROCESSABLE_ENTITY
            }
            ProgramError::Probe(phongc_reference::ProbeError::Render(_)) => {
                StatusCode::INTERNAL_SERVER_ERROR
            }
            ProgramError::Generate(_) => StatusCode::INTERNAL_SERVER_ERROR,
        };
        Refusal::new(status, serde_json::json!({ "error": e.to_string() }))
    }
}

/// Runs file work off the server's thread.
async fn blocking<T: Send + 'static>(
    work: impl FnOnce() -> Result<T, Refusal> + Send + 'static,
) -> Result<T, Refusal> {
    tokio::task::spawn_blocking(work).await.unwrap_or_else(|e| {
        Err(Refusal::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            serde_json::json!({ "error": format!("the request failed: {e}") }),
        ))
    })
}

async fn list(State(s): State<Served>) -> Result<Json<serde_json::Value>, Refusal> {
    let files = blocking(move || Ok(s.root.list()?)).await?;
    Ok(Json(serde_json::json!({ "files": files })))
}

async fn versions(State(s): State<Served>) -> Result<Json<serde_json::Value>, Refusal> {
    let versions = blocking(move || Ok(s.root.versions()?)).await?;
    Ok(Json(serde_json::json!({ "versions": versions })))
}

#[derive(Deserialize)]
struct PathQuery {
    path: String,
}

async fn read(
    State(s): State<Served>,
    Query(q): Query<PathQuery>,
) -> Result<Json<serde_json::Value>, Refusal> {
    let path = q.path;
    blocking(move || {
        let (text, version) = s.root.read(&path)?;
        Ok(Json(
            serde_json::json!({ "path": path, "text": text, "version": version }),
        ))
    })
    .await
}

#[derive(Deserialize)]
struct Save {
    path: String,
    text: String,
    /// The version the page read; `None` for a new file.
    base: Option<String>,
}

async fn write(
    State(s): State<Served>,
    Json(save): Json<Save>,
) -> Result<Json<serde_json::Value>, Refusal> {
    blocking(move || {
        let _one_at_a_time = s.writing.lock().unwrap_or_else(|p| p.into_inner());
        let version = s.root.write(&save.path, &save.text, save.base.as_deref())?;
        Ok(Json(
            serde_json::json!({ "path": save.path, "version": version }),
        ))
    })
    .await
}

#[derive(Deserialize)]
struct Edits {
    /// Unsaved files: relative path → text.
    #[serde(default)]
    edits: BTreeMap<String, String>,
    /// The scene whose controls to list.
    scene: Option<String>,
}

/// A place in the work for `request`, then its JSON body: a request turned away is
/// answered before its body is read.
async fn admitted<T: DeserializeOwned>(
    s: &Served,
    request: Request,
) -> Result<(Ticket, T), Refusal> {
    let ticket = s.work.admit(request.headers())?;
    let Json(body) = Json::<T>::from_request(request, &()).await?;
    Ok((ticket, body))
}

/// `work` in its turn, with `ticket`'s place.
async fn in_turn<T: Send + 'static>(
    s: &Served,
    ticket: Ticket,
    work: impl FnOnce() -> Result<T, Refusal> + Send + 'static,
) -> Result<T, Refusal> {
    s.work.run(ticket, work).await?
}

async fn check(
    State(s): State<Served>,
    request: Request,
) -> Result<Json<program::Checked>, Refusal> {
    let (ticket, request): (_, Edits) = admitted(&s, request).await?;
    let root = s.root.clone();
    in_turn(&s, ticket, move || {
        let sources = program::sources(&root, &request.edits)?;
        let compilation = program::compile_sources(&root, sources.clone());
        let mut checked = program::checked(&compilation);
        if let Some(scene) = &request.scene {
            checked.controls = program::controls(&sources, &compilation, scene);
        }
        Ok(Json(checked))
    })
    .await
}

/// What every drawing request names: the unsaved files, the scene (or a preview) and the
/// image's size.
#[derive(Deserialize)]
struct Target {
    #[serde(default)]
    edits: BTreeMap<String, String>,
    #[serde(default)]
    scene: String,
    width: u32,
    height: u32,
    /// A uniform-material shader to preview instead of a scene.
    preview: Option<crate::preview::Preview>,
}

impl AsRef<Target> for Target {
    fn as_ref(&self) -> &Target {
        self
    }
}

/// `work` on the program drawn as the request's target says, in the request's turn.
async fn drawing<R, T>(
    s: &Served,
    request: Request,
    work: impl FnOnce(program::Drawn, &R) -> Result<T, ProgramError> + Send + 'static,
) -> Result<T, Refusal>
where
    R: DeserializeOwned + AsRef<Target> + Send + 'static,
    T: Send + 'static,
{
    let (ticket, request): (_, R) = admitted(s, request).await?;
    let root = s.root.clone();
    in_turn(s, ticket, move || {
        let t = request.as_ref();
        let d = program::drawn(&root, &t.edits, &t.scene, t.preview.as_ref())?;
        Ok(work(d, &request)?)
    })
    .await
}

async fn reference(State(s): State<Served>, request: Request) -> Result<Response, Refusal> {
    let png = drawing(&s, request, |d, t: &Target| {
        program::reference_png(&d.compilation, &d.scene, t.width, t.height)
    })
    .await?;
    Ok(([(header::CONTENT_TYPE, "image/png")], png).into_response())
}

async fn draw(
    State(s): State<Served>,
    request: Request,
) -> Result<Json<crate::webgl::DrawList>, Refusal> {
    drawing(&s, request, |d, t: &Target| {
        let list = crate::webgl::draw_list(
            &d.compilation,
            &d.scene,
            t.width,
            t.height,
            d.shader.as_deref(),
        )?;
        Ok(Json(list))
    })
    .await
}

#[derive(Deserialize)]
struct ProbeRequest {
    #[serde(flatten)]
    target: Target,
    /// The pixel, from the top left.
    x: u32,
    y: u32,
}

impl AsRef<Target> for ProbeRequest {
    fn as_ref(&self) -> &Target {
        &self.target
    }
}

/// One pixel of the reference's image explained: what `phongc explain` prints.
async fn probe(
    State(s): State<Served>,
    request: Request,
) -> Result<Json<program::Probed>, Refusal> {
    drawing(&s, request, |d, r: &ProbeRequest| {
        let size = (r.target.width, r.target.height);
        Ok(Json(program::probe(
            &d.compilation,
            &d.scene,
            size,
            (r.x, r.y),
        )?))
    })
    .await
}

#[derive(Deserialize)]
struct ModelsRequest {
    #[serde(flatten)]
    target: Target,
    /// The object's index in the scene.
    object: usize,
}

impl AsRef<Target> for ModelsRequest {
    fn as_ref(&self) -> &Target {
        &self.target
    }
}

/// One object under the four models, for the page's side-by-side view.
async fn models(
    State(s): State<Served>,
    request: Request,
) -> Result<Json<Vec<program::ModelView>>, Refusal> {
    drawing(&s, request, |d, r: &ModelsRequest| {
        let size = (r.target.width, r.target.height);
        Ok(Json(program::models(
            &d.compilation,
            &d.scene,
            size,
            r.object,
        )?))
    })
    .await
}

/// The reference's image term by term, for the page's term buttons.
async fn terms(State(s): State<Served>, request: Request) -> Result<Json<program::Terms>, Refusal> {
    drawing(&s, request, |d, t: &Target| {
        Ok(Json(program::terms(
            &d.compilation,
            &d.scene,
            t.width,
            t.height,
        )?))
    })
    .await
}

#[derive(Deserialize)]
struct CompareRequest {
    #[serde(flatten)]
    target: Target,
    /// The page's images by witness (`webgl2`, `webgpu`): RGBA8 rows from the top,
    /// base64. None: the reference's image alone.
    #[serde(default)]
    images: BTreeMap<String, String>,
}

impl AsRef<Target> for CompareRequest {
    fn as_ref(&self) -> &Target {
        &self.target
    }
}

async fn compare(
    State(s): State<Served>,
    request: Request,
) -> Result<Json<program::Judged>, Refusal> {
    drawing(&s, request, |d, r: &CompareRequest| {
        let t = &r.target;
        Ok(Json(program::compare(
            &d.compilation,
            &d.scene,
            t.width,
            t.height,
            &r.images,
        )?))
    })
    .await
}
