//! The syntax tree: blocks of properties and nested blocks, exactly as written.
//!
//! The grammar is uniform (`keyword [name] [: parent] { entries }`) so that the parser can
//! recover from errors without knowing what a `material` or a `scene` may contain; the
//! checker gives each block its meaning.

use crate::Span;

/// A parsed `.phong` file.
#[derive(Clone, Debug, PartialEq)]
pub struct File {
    /// The top-level blocks, in source order.
    pub blocks: Vec<Block>,
}

/// A name as written, with its place.
#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    /// The identifier's text.
    pub name: String,
    /// Where it is written.
    pub span: Span,
}

/// `keyword [name] [: parent] { entries }`, e.g. `material glowing_ruby : ruby { … }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    /// `material`, `shader`, `scene`, `camera`, `light`, `object`.
    pub keyword: Ident,
    /// The block's name, if it has one.
    pub name: Option<Ident>,
    /// The block it inherits from, if any.
    pub parent: Option<Ident>,
    /// Properties and nested blocks, in source order.
    pub entries: Vec<Entry>,
    /// From the keyword to the closing brace.
    pub span: Span,
}

/// One entry of a block body.
#[derive(Clone, Debug, PartialEq)]
pub enum Entry {
    /// `name = value`.
    Property(Property),
    /// A nested block such as `camera { … }` (boxed: most entries are properties, and a
    /// library of thousands of blocks is held whole while it is checked).
    Block(Box<Block>),
}

/// `name = value`.
#[derive(Clone, Debug, PartialEq)]
pub struct Property {
    /// The property's name.
    pub name: Ident,
    /// Its value.
    pub value: Expr,
}

/// A value expression.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    /// What it is.
    pub kind: ExprKind,
    /// Where it is written.
    pub span: Span,
}

/// The kinds of value expression.
#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// A number literal.
    Number(f64),
    /// A bare name: `blinn`, `vertex_color`, `ruby`.
    Name(String),
    /// A string literal, without its quotes.
    Str(String),
    /// `(x, y, z)`: two or more comma-separated values in parentheses.
    Tuple(Vec<Expr>),
    /// `[a, b]`.
    List(Vec<Expr>),
    /// `rgb(…)`, `sphere(…)`.
    Call {
        /// The constructor's name (boxed to keep every expression small).
        callee: Box<Ident>,
        /// Its arguments.
        args: Vec<Expr>,
    },
    /// `-x`.
    Negate(Box<Expr>),
    /// `a * b`, …
    Binary {
        /// The operator.
        op: BinaryOp,
        /// Left operand.
        lhs: Box<Expr>,
        /// Right operand.
        rhs: Box<Expr>,
    },
}

/// The arithmetic operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinaryOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
}

impl BinaryOp {
    /// The operator as written.
    pub fn symbol(self) -> &'static str {
        match self {
            BinaryOp::Add => "+",
            BinaryOp::Sub => "-",
            BinaryOp::Mul => "*",
            BinaryOp::Div => "/",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A library of thousands of shaders is held as this tree while it is checked, so its
    /// nodes stay small (as rustc's `static_assert_size!`). Growing one is a choice to make
    /// on purpose, with `tests/bench/scale_build.sh` run again.
    #[test]
    fn tree_nodes_stay_small() {
        assert_eq!(std::mem::size_of::<Expr>(), 48);
        assert_eq!(std::mem::size_of::<Entry>(), 88);
    }
}
