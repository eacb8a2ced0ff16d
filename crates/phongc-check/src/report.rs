//! Diagnostics that several checks report in the same words.

use crate::value::Evaluator;
use phongc_front::ast::Expr;
use phongc_front::{Code, Diagnostic};

/// A W0002 warning for `property`, which does nothing in `context`.
pub(crate) fn no_effect(span: phongc_front::Span, property: &str, context: &str) -> Diagnostic {
    Diagnostic::new(
        Code::NoEffect,
        format!("`{property}` has no effect on {context}"),
        span,
        "ignored",
    )
    .with_help(format!("remove `{property}`"))
}

/// An E0012 error: `expr`'s value is outside what its property accepts.
pub(crate) fn out_of_range(eval: &mut Evaluator<'_>, expr: &Expr, message: String, help: &str) {
    eval.diagnostics.push(
        Diagnostic::new(Code::OutOfRange, message, expr.span, "out of range").with_help(help),
    );
}

/// `x` to four significant figures, for a message.
pub(crate) fn round(x: f64) -> String {
    format!("{}", format!("{x:.3e}").parse::<f64>().unwrap_or(x))
}
