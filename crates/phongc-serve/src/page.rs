//! The page's files, compiled into the binary: the machines it runs on may have no
//! network, and a page served from elsewhere could not be trusted with the files.

use axum::http::header;
use axum::response::{IntoResponse, Response};

const ASSETS: &[(&str, &str, &str)] = &[
    (
        "index.html",
        "text/html; charset=utf-8",
        include_str!("page/index.html"),
    ),
    (
        "app.js",
        "text/javascript; charset=utf-8",
        include_str!("page/app.js"),
    ),
    (
        "style.css",
        "text/css; charset=utf-8",
        include_str!("page/style.css"),
    ),
    (
        "webgpu.js",
        "text/javascript; charset=utf-8",
        include_str!("page/webgpu.js"),
    ),
    (
        "webgl.js",
        "text/javascript; charset=utf-8",
        include_str!("page/webgl.js"),
    ),
];

/// The page's file `name` with its content type.
pub fn asset(name: &str) -> Response {
    match ASSETS.iter().find(|(n, _, _)| *n == name) {
        Some((_, kind, text)) => (
            [
                (header::CONTENT_TYPE, *kind),
                (header::CACHE_CONTROL, "no-store"),
            ],
            *text,
        )
            .into_response(),
        None => axum::http::StatusCode::NOT_FOUND.into_response(),
    }
}
