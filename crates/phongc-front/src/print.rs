//! `.phong` text from syntax trees: what `phongc import` and the page's preview write.
//!
//! A tree built in code (with [`Span::SYNTHETIC`]) or parsed is printed so that parsing
//! the text gives the same tree back: one property per line, four spaces a level,
//! parentheses only where precedence needs them, numbers with every digit an f64 has.
//! A name, string or number the language cannot write is an error, and nothing of the
//! block that holds it is printed.

use crate::Span;
use crate::ast::{BinaryOp, Block, Entry, Expr, ExprKind, File, Ident, Property};
use crate::keywords::BlockKind;
use crate::limits::MAX_IDENTIFIER_BYTES;
use std::fmt::Write as _;

/// Why a tree cannot be written as `.phong` text.
#[derive(Clone, Debug, PartialEq)]
pub enum PrintError {
    /// Not an identifier of the language (empty, a leading digit, a character outside
    /// `[A-Za-z0-9_]`, or over the length limit).
    Name(String),
    /// A string with a `"`, a line break or another control character: the language's
    /// strings have no escapes.
    Text(String),
    /// NaN or an infinity: the language's numbers are finite.
    Number(f64),
    /// A tuple of fewer than two values, which would read back as a parenthesized value.
    ShortTuple,
}

impl std::fmt::Display for PrintError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PrintError::Name(name) => write!(f, "`{name}` is not a name the language can write"),
            PrintError::Text(text) => write!(
                f,
                "{text:?} holds a quote, a line break or a control character, which a .phong string cannot"
            ),
            PrintError::Number(n) => write!(f, "{n} is not a finite number"),
            PrintError::ShortTuple => write!(f, "a tuple needs two or more values"),
        }
    }
}

impl std::error::Error for PrintError {}

/// Writes blocks and comments, in order, into one `.phong` text.
#[derive(Debug, Default)]
pub struct Printer {
    out: String,
}

impl Printer {
    /// An empty text.
    pub fn new() -> Self {
        Self::default()
    }

    /// `text` as `//` comments, one per line (an empty line is `//`).
    pub fn comment(&mut self, text: &str) {
        for line in text.lines() {
            let line = line.trim_end();
            match line {
                "" => self.out.push_str("//\n"),
                line => {
                    let _ = writeln!(self.out, "// {line}");
                }
            }
        }
    }

    /// An empty line between blocks.
    pub fn blank_line(&mut self) {
        self.out.push('\n');
    }

    /// `block`, whole, or nothing of it when a part cannot be written.
    pub fn block(&mut self, block: &Block) -> Result<(), PrintError> {
        let mut text = String::new();
        write_block(&mut text, block, 0)?;
        self.out.push_str(&text);
        Ok(())
    }

    /// The text written so far.
    pub fn finish(self) -> String {
        self.out
    }
}

/// `file` as `.phong` text, its blocks separated by empty lines.
pub fn print(file: &File) -> Result<String, PrintError> {
    let mut printer = Printer::new();
    for (i, block) in file.blocks.iter().enumerate() {
        if i > 0 {
            printer.blank_line();
        }
        printer.block(block)?;
    }
    Ok(printer.finish())
}

fn name(n: &str) -> Result<&str, PrintError> {
    let starts = n.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_');
    let rest = n.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_');
    if starts && rest && n.len() <= MAX_IDENTIFIER_BYTES {
        Ok(n)
    } else {
        Err(PrintError::Name(n.to_string()))
    }
}

fn write_block(out: &mut String, block: &Block, depth: usize) -> Result<(), PrintError> {
    let indent = "    ".repeat(depth);
    let _ = write!(out, "{indent}{}", name(&block.keyword.name)?);
    if let Some(n) = &block.name {
        let _ = write!(out, " {}", name(&n.name)?);
    }
    if let Some(parent) = &block.parent {
        let _ = write!(out, " : {}", name(&parent.name)?);
    }
    out.push_str(" {\n");
    for entry in &block.entries {
        match entry {
            Entry::Property(p) => {
                let _ = write!(out, "{indent}    {} = ", name(&p.name.name)?);
                write_expr(out, &p.value)?;
                out.push('\n');
            }
            Entry::Block(b) => write_block(out, b, depth + 1)?,
        }
    }
    let _ = writeln!(out, "{indent}}}");
    Ok(())
}

fn precedence(op: BinaryOp) -> u8 {
    match op {
        BinaryOp::Add | BinaryOp::Sub => 1,
        BinaryOp::Mul | BinaryOp::Div => 2,
    }
}

/// Whether `e` needs parentheses as an operand of `op` (`right`: on its right).
fn needs_parentheses(e: &Expr, op: BinaryOp, right: bool) -> bool {
    match &e.kind {
        ExprKind::Binary { op: inner, .. } => {
            let (inner, outer) = (precedence(*inner), precedence(op));
            inner < outer || (right && inner == outer)
        }
        ExprKind::Number(n) => n.is_sign_negative(),
        ExprKind::Negate(_) => true,
        _ => false,
    }
}

fn write_list(out: &mut String, items: &[Expr]) -> Result<(), PrintError> {
    for (i, item) in items.iter().enumerate() {
        if i > 0 {
            out.push_str(", ");
        }
        write_expr(out, item)?;
    }
    Ok(())
}

fn write_expr(out: &mut String, e: &Expr) -> Result<(), PrintError> {
    match &e.kind {
        ExprKind::Number(n) if !n.is_finite() => return Err(PrintError::Number(*n)),
        // `{:?}` is the shortest text that reads back as the same f64.
        ExprKind::Number(n) if n.is_sign_negative() => {
            let _ = write!(out, "-{:?}", -n);
        }
        ExprKind::Number(n) => {
            let _ = write!(out, "{n:?}");
        }
        ExprKind::Name(n) => out.push_str(name(n)?),
        ExprKind::Str(s) => {
            if s.chars().any(|c| c == '"' || c.is_control()) {
                return Err(PrintError::Text(s.clone()));
            }
            let _ = write!(out, "\"{s}\"");
        }
        ExprKind::Tuple(items) if items.len() < 2 => return Err(PrintError::ShortTuple),
        ExprKind::Tuple(items) => {
            out.push('(');
            write_list(out, items)?;
            out.push(')');
        }
        ExprKind::List(items) => {
            out.push('[');
            write_list(out, items)?;
            out.push(']');
        }
        ExprKind::Call { callee, args } => {
            out.push_str(name(&callee.name)?);
            out.push('(');
            write_list(out, args)?;
            out.push(')');
        }
        ExprKind::Negate(inner) => {
            out.push('-');
            let grouped = matches!(inner.kind, ExprKind::Binary { .. } | ExprKind::Negate(_))
                || matches!(inner.kind, ExprKind::Number(n) if n.is_sign_negative());
            operand(out, inner, grouped)?;
        }
        ExprKind::Binary { op, lhs, rhs } => {
            operand(out, lhs, needs_parentheses(lhs, *op, false))?;
            let _ = write!(out, " {} ", op.symbol());
            operand(out, rhs, needs_parentheses(rhs, *op, true))?;
        }
    }
    Ok(())
}

fn operand(out: &mut String, e: &Expr, grouped: bool) -> Result<(), PrintError> {
    if grouped {
        out.push('(');
    }
    write_expr(out, e)?;
    if grouped {
        out.push(')');
    }
    Ok(())
}

impl Ident {
    /// A name built in code, not parsed.
    pub fn new(name: impl Into<String>) -> Self {
        Ident {
            name: name.into(),
            span: Span::SYNTHETIC,
        }
    }
}

impl Expr {
    fn synthetic(kind: ExprKind) -> Self {
        Expr {
            kind,
            span: Span::SYNTHETIC,
        }
    }

    /// A number literal built in code.
    pub fn number(n: f64) -> Self {
        Self::synthetic(ExprKind::Number(n))
    }

    /// A bare name built in code: `blinn`, `ruby`.
    pub fn name(name: impl Into<String>) -> Self {
        Self::synthetic(ExprKind::Name(name.into()))
    }

    /// A string literal built in code.
    pub fn string(text: impl Into<String>) -> Self {
        Self::synthetic(ExprKind::Str(text.into()))
    }

    /// A boolean, as the language writes it.
    pub fn boolean(value: bool) -> Self {
        Self::name(if value { "true" } else { "false" })
    }

    /// `callee(args…)` built in code.
    pub fn call(callee: &str, args: Vec<Expr>) -> Self {
        Self::synthetic(ExprKind::Call {
            callee: Box::new(Ident::new(callee)),
            args,
        })
    }

    /// `rgb(r, g, b)`.
    pub fn rgb(c: [f64; 3]) -> Self {
        Self::call("rgb", c.map(Expr::number).to_vec())
    }

    /// `(x, y, z)`.
    pub fn vector(v: [f64; 3]) -> Self {
        Self::synthetic(ExprKind::Tuple(v.map(Expr::number).to_vec()))
    }

    /// `[a, b, …]` built in code.
    pub fn list(items: Vec<Expr>) -> Self {
        Self::synthetic(ExprKind::List(items))
    }

    /// `lhs op rhs` built in code.
    pub fn binary(op: BinaryOp, lhs: Expr, rhs: Expr) -> Self {
        Self::synthetic(ExprKind::Binary {
            op,
            lhs: Box::new(lhs),
            rhs: Box::new(rhs),
        })
    }
}

impl Block {
    /// An empty block of `kind`, named or not, built in code.
    pub fn new(kind: BlockKind, name: Option<&str>) -> Self {
        Block {
            keyword: Ident::new(kind.keyword()),
            name: name.map(Ident::new),
            parent: None,
            entries: Vec::new(),
            span: Span::SYNTHETIC,
        }
    }

    /// The block with `name = value` added last.
    pub fn with(mut self, name: &str, value: Expr) -> Self {
        self.entries.push(Entry::Property(Property {
            name: Ident::new(name),
            value,
        }));
        self
    }

    /// The block with `name = value` added last where there is a value.
    pub fn with_some(self, name: &str, value: Option<Expr>) -> Self {
        match value {
            Some(value) => self.with(name, value),
            None => self,
        }
    }

    /// The block with `child` nested last.
    pub fn nest(mut self, child: Block) -> Self {
        self.entries.push(Entry::Block(Box::new(child)));
        self
    }
}

#[cfg(test)]
mod tests;
