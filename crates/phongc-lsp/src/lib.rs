//! `phongc lsp`: a language server for `.phong` files, over standard input and output.
//!
//! It answers with the checker's own diagnostics (codes, spans, related spans, help) for
//! every file of the program on each change, hover (a material's resolved coefficients
//! and where each comes from; a shader's or object's variant, what it keeps and prunes; a
//! mesh's triangles and bounds), definitions and references, document and workspace
//! symbols, renaming a material, completion of properties, values, materials and file
//! names, and colour swatches for `rgb(…)`. It sends no custom request. A malformed
//! message gets an error answer and the server reads on: it leaves only on `exit` or at
//! the end of its input.
//!
//! Work per keystroke is bounded: changes that arrive together are analysed once, after
//! the last of them, and a request is answered from the analysis of the texts it follows.

mod features;
mod index;
mod server;
pub mod text;
pub mod transport;
pub mod uri;
mod workspace;

pub use server::serve;
