//! The front end of phongc: turns `.phong` source text into an [`ast::File`].
//!
//! This crate knows the language's *syntax* only. What a name means, whether a property
//! exists or a value is in range is decided later, by `phongc-check`. Everything here
//! reports problems as [`Diagnostic`]s with byte spans and keeps going after an error,
//! so one run shows every syntax error in a file.

#![warn(missing_docs)]

pub mod ast;
mod diagnostic;
pub mod keywords;
mod lexer;
pub mod limits;
pub mod names;
mod parser;
pub mod print;
mod source;
mod suggest;
mod token;

pub use diagnostic::{Code, Diagnostic, Label, Severity};
pub use keywords::BlockKind;
pub use lexer::lex;
pub use names::UniqueNames;
pub use parser::parse;
pub use print::{PrintError, Printer, print};
pub use source::{FileId, SourceMap, Span};
pub use suggest::closest_match;
pub use token::{Token, TokenKind};
