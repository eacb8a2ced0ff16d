use crate::ast::{BinaryOp, Block, Entry, Expr, ExprKind, File, Ident, Property};
use crate::lexer::Lexer;
use crate::{BlockKind, Code, Diagnostic, FileId, Span, Token, TokenKind};
use std::collections::VecDeque;

use crate::limits::{MAX_NESTING, MAX_SOURCE_BYTES};

/// Parses one source file. Syntax errors are pushed to `diagnostics`; the parser skips to
/// the next property or block and goes on, so the returned tree holds everything that
/// could be read.
pub fn parse(file: FileId, text: &str, diagnostics: &mut Vec<Diagnostic>) -> File {
    if text.len() > MAX_SOURCE_BYTES {
        diagnostics.push(
            Diagnostic::new(
                Code::LimitExceeded,
                format!(
                    "the file is {} bytes, over the limit of {MAX_SOURCE_BYTES}",
                    text.len()
                ),
                Span::new(file, 0, 0),
                "file too large",
            )
            .with_help("split it into several files"),
        );
        return File { blocks: Vec::new() };
    }
    let mut parser = Parser {
        text,
        lexer: Lexer::new(file, text),
        lookahead: VecDeque::new(),
        depth: 0,
        unclosed_report: None,
        diagnostics: Vec::new(),
    };
    let tree = parser.file();
    // Lexical and syntax errors interleave in the source; callers sort by position.
    diagnostics.append(&mut parser.lexer.diagnostics);
    diagnostics.append(&mut parser.diagnostics);
    tree
}

/// A syntax error has been reported; the caller resynchronises.
struct Reported;

type PResult<T> = Result<T, Reported>;

struct Parser<'a> {
    text: &'a str,
    lexer: Lexer<'a>,
    /// Tokens looked at and not yet consumed.
    lookahead: VecDeque<Token>,
    depth: usize,
    /// The index of the diagnostic for a block the file ends inside, once reported.
    unclosed_report: Option<usize>,
    /// The syntax errors (the lexer keeps its own).
    diagnostics: Vec<Diagnostic>,
}

impl Parser<'_> {
    /// The token `offset` places ahead.
    fn nth(&mut self, offset: usize) -> Token {
        while self.lookahead.len() <= offset {
            let token = self.lexer.next_token();
            self.lookahead.push_back(token);
        }
        self.lookahead[offset]
    }

    fn peek(&mut self) -> Token {
        self.nth(0)
    }

    fn bump(&mut self) -> Token {
        let token = self.peek();
        if token.kind != TokenKind::Eof {
            self.lookahead.pop_front();
        }
        token
    }

    fn at(&mut self, kind: TokenKind) -> bool {
        self.peek().kind == kind
    }

    /// Whether a lexical error already said that the file ends inside a comment or string.
    fn ran_off_the_end(&self) -> bool {
        self.lexer
            .diagnostics
            .iter()
            .any(|d| d.code == Code::Unterminated)
    }

    fn eat(&mut self, kind: TokenKind) -> bool {
        let found = self.at(kind);
        if found {
            self.bump();
        }
        found
    }

    fn lexeme(&self, token: Token) -> &str {
        &self.text[token.span.range()]
    }

    fn skip_separators(&mut self) {
        while self.eat(TokenKind::Newline) || self.eat(TokenKind::Semi) {}
    }

    fn error(&mut self, expected: &str) -> Reported {
        let found = self.peek();
        // An unterminated comment or string ran to the end of the file: that error says it all.
        if found.kind == TokenKind::Eof && self.ran_off_the_end() {
            return Reported;
        }
        let found_text = match found.kind {
            TokenKind::Ident | TokenKind::Number | TokenKind::Str | TokenKind::BarePath => {
                format!("`{}`", self.lexeme(found))
            }
            other => other.describe().to_string(),
        };
        self.diagnostics.push(Diagnostic::new(
            Code::Syntax,
            format!("expected {expected}, found {found_text}"),
            found.span,
            format!("expected {expected}"),
        ));
        Reported
    }

    fn expect(&mut self, kind: TokenKind) -> PResult<Token> {
        if self.at(kind) {
            Ok(self.bump())
        } else {
            Err(self.error(kind.describe()))
        }
    }

    fn ident(&mut self, what: &str) -> PResult<Ident> {
        if self.at(TokenKind::Ident) {
            let token = self.bump();
            Ok(Ident {
                name: self.lexeme(token).to_string(),
                span: token.span,
            })
        } else {
            Err(self.error(what))
        }
    }

    fn enter(&mut self) -> PResult<()> {
        if self.depth >= MAX_NESTING {
            let span = self.peek().span;
            self.diagnostics.push(Diagnostic::new(
                Code::LimitExceeded,
                format!("nesting deeper than {MAX_NESTING} levels"),
                span,
                "too deeply nested",
            ));
            return Err(Reported);
        }
        self.depth += 1;
        Ok(())
    }

    fn file(&mut self) -> File {
        let mut blocks = Vec::new();
        loop {
            self.skip_separators();
            if self.at(TokenKind::Eof) {
                break;
            }
            match self.block_starting_with_keyword() {
                Ok(block) => blocks.push(block),
                Err(Reported) => self.recover_top_level(),
            }
        }
        blocks.shrink_to_fit();
        File { blocks }
    }

    fn block_starting_with_keyword(&mut self) -> PResult<Block> {
        let keyword = self.ident("`material`, `shader` or `scene`")?;
        self.block_after_keyword(keyword)
    }

    fn block_after_keyword(&mut self, keyword: Ident) -> PResult<Block> {
        let name = if self.at(TokenKind::Ident) {
            Some(self.ident("a name")?)
        } else {
            None
        };
        let parent = if self.eat(TokenKind::Colon) {
            Some(self.ident("the name of the block to inherit from")?)
        } else {
            None
        };
        while self.eat(TokenKind::Newline) {}
        let open = self.expect(TokenKind::LBrace)?;
        self.enter()?;
        let mut entries = self.entries();
        // Held until the whole program is checked: no room for growth.
        entries.shrink_to_fit();
        self.depth -= 1;
        if self.at(TokenKind::Eof) {
            return Err(self.unclosed(open, &keyword, name.as_ref(), &entries));
        }
        let close = self.expect(TokenKind::RBrace)?;
        Ok(Block {
            span: keyword.span.to(close.span),
            keyword,
            name,
            parent,
            entries,
        })
    }

    /// The file ended inside a block. The innermost unclosed block reports; the blocks around
    /// it add their braces to the same diagnostic.
    fn unclosed(
        &mut self,
        open: Token,
        keyword: &Ident,
        name: Option<&Ident>,
        entries: &[Entry],
    ) -> Reported {
        if let Some(index) = self.unclosed_report {
            if let Some(d) = self.diagnostics.get_mut(index) {
                d.secondary
                    .push(crate::Label::new(open.span, "and this `{`, around it"));
            }
            return Reported;
        }
        if self.ran_off_the_end() {
            return Reported;
        }
        let what = match name {
            Some(name) => format!("`{} {}`", keyword.name, name.name),
            None => format!("`{}`", keyword.name),
        };
        let mut diagnostic = Diagnostic::new(
            Code::Syntax,
            format!("unclosed `{{`: the file ends inside {what}"),
            open.span,
            "this `{` is never closed",
        );
        // Top-level blocks never nest: one found inside is where the `}` was forgotten.
        let stray = entries.iter().find_map(|entry| match entry {
            Entry::Block(block) if block.kind().is_some_and(BlockKind::is_top_level) => {
                Some(block.keyword.span)
            }
            _ => None,
        });
        diagnostic = match stray {
            Some(span) => diagnostic
                .with_label(span, "a `}` is probably missing before this")
                .with_help(format!("close {what} with `}}` before the next block")),
            None => diagnostic.with_help(format!("close {what} with `}}`")),
        };
        self.unclosed_report = Some(self.diagnostics.len());
        self.diagnostics.push(diagnostic);
        Reported
    }

    /// Entries up to (not including) the closing brace.
    fn entries(&mut self) -> Vec<Entry> {
        let mut entries = Vec::new();
        loop {
            self.skip_separators();
            if self.at(TokenKind::RBrace) || self.at(TokenKind::Eof) {
                return entries;
            }
            match self.entry() {
                Ok(entry) => entries.push(entry),
                Err(Reported) => self.recover_in_block(),
            }
        }
    }

    fn entry(&mut self) -> PResult<Entry> {
        let name = self.ident("a property name or `}`")?;
        if self.starts_nested_block() {
            return Ok(Entry::Block(Box::new(self.block_after_keyword(name)?)));
        }
        if !self.eat(TokenKind::Eq) {
            // `diffuse: rgb(…)`, as in CSS or YAML: say so, and read the value on.
            if !self.at(TokenKind::Colon) {
                return Err(self.error("`=` after the property name"));
            }
            let colon = self.bump();
            self.diagnostics.push(
                Diagnostic::new(
                    Code::Syntax,
                    "expected `=` after the property name, found `:`",
                    colon.span,
                    "properties are set with `=`",
                )
                .with_help(format!("write `{} = …`", name.name)),
            );
        }
        let value = self.expr()?;
        match self.peek().kind {
            TokenKind::Newline | TokenKind::Semi | TokenKind::RBrace | TokenKind::Eof => {}
            // `material = ruby, model = phong`: the next property is fine; keep it.
            TokenKind::Comma => {
                let comma = self.bump();
                self.diagnostics.push(
                    Diagnostic::new(
                        Code::Syntax,
                        "expected a line break or `;` after the value, found `,`",
                        comma.span,
                        "properties are not separated by `,`",
                    )
                    .with_help("separate properties with `;` or a line break"),
                );
            }
            _ => return Err(self.error("a line break or `;` after the value")),
        }
        Ok(Entry::Property(Property { name, value }))
    }

    /// After an entry's first name: `{`, `: parent {` or `name [: parent] {` follows.
    fn starts_nested_block(&mut self) -> bool {
        match (self.nth(0).kind, self.nth(1).kind) {
            (TokenKind::Colon, _) => self.inherits_at(1),
            (TokenKind::Ident, TokenKind::Colon) => self.inherits_at(2),
            (TokenKind::Ident, _) => self.brace_at(1),
            _ => self.brace_at(0),
        }
    }

    /// `parent {` starts `offset` places ahead.
    fn inherits_at(&mut self, offset: usize) -> bool {
        self.nth(offset).kind == TokenKind::Ident && self.brace_at(offset + 1)
    }

    /// A `{` is `offset` places ahead, perhaps on a later line.
    fn brace_at(&mut self, mut offset: usize) -> bool {
        while self.nth(offset).kind == TokenKind::Newline {
            offset += 1;
        }
        self.nth(offset).kind == TokenKind::LBrace
    }

    /// Skips to the end of the current property, stopping before a `}` that closes the block.
    fn recover_in_block(&mut self) {
        let mut braces = 0usize;
        loop {
            match self.peek().kind {
                TokenKind::Eof => return,
                TokenKind::Newline | TokenKind::Semi if braces == 0 => return,
                TokenKind::RBrace if braces == 0 => return,
                TokenKind::RBrace => braces -= 1,
                TokenKind::LBrace => braces += 1,
                _ => {}
            }
            self.bump();
        }
    }

    /// Skips to the next line that starts with a name at brace depth zero.
    fn recover_top_level(&mut self) {
        let mut braces = 0usize;
        let mut line_start = false;
        loop {
            let kind = self.peek().kind;
            if kind == TokenKind::Eof || (braces == 0 && line_start && kind == TokenKind::Ident) {
                return;
            }
            line_start = match kind {
                TokenKind::Newline => true,
                TokenKind::LBrace => {
                    braces += 1;
                    false
                }
                TokenKind::RBrace => {
                    braces = braces.saturating_sub(1);
                    braces == 0
                }
                _ => false,
            };
            self.bump();
        }
    }

    fn expr(&mut self) -> PResult<Expr> {
        self.enter()?;
        let result = self.sum();
        self.depth -= 1;
        result
    }

    fn sum(&mut self) -> PResult<Expr> {
        let mut lhs = self.product()?;
        loop {
            let op = match self.peek().kind {
                TokenKind::Plus => BinaryOp::Add,
                TokenKind::Minus => BinaryOp::Sub,
                _ => return Ok(lhs),
            };
            self.bump();
            let rhs = self.product()?;
            lhs = binary(op, lhs, rhs);
        }
    }

    fn product(&mut self) -> PResult<Expr> {
        let mut lhs = self.unary()?;
        loop {
            let op = match self.peek().kind {
                TokenKind::Star => BinaryOp::Mul,
                TokenKind::Slash => BinaryOp::Div,
                _ => return Ok(lhs),
            };
            self.bump();
            let rhs = self.unary()?;
            lhs = binary(op, lhs, rhs);
        }
    }

    fn unary(&mut self) -> PResult<Expr> {
        let token = self.peek();
        match token.kind {
            TokenKind::Minus | TokenKind::Plus => {
                self.bump();
                self.enter()?;
                let operand = self.unary();
                self.depth -= 1;
                let operand = operand?;
                let span = token.span.to(operand.span);
                Ok(if token.kind == TokenKind::Minus {
                    Expr {
                        kind: ExprKind::Negate(Box::new(operand)),
                        span,
                    }
                } else {
                    Expr { span, ..operand }
                })
            }
            _ => self.primary(),
        }
    }

    fn primary(&mut self) -> PResult<Expr> {
        let token = self.peek();
        match token.kind {
            TokenKind::Number => {
                self.bump();
                // The lexer has already reported a literal that is not a finite f64.
                let value = match self.lexeme(token).parse::<f64>() {
                    Ok(v) if v.is_finite() => v,
                    _ => return Err(Reported),
                };
                Ok(Expr {
                    kind: ExprKind::Number(value),
                    span: token.span,
                })
            }
            TokenKind::BarePath => {
                self.bump();
                let lexeme = self.lexeme(token).to_string();
                self.diagnostics.push(
                    Diagnostic::new(
                        Code::Syntax,
                        format!("the file name `{lexeme}` must be quoted"),
                        token.span,
                        "an unquoted file name",
                    )
                    .with_help(format!("write it as a string: \"{lexeme}\"")),
                );
                Ok(Expr {
                    kind: ExprKind::Str(lexeme),
                    span: token.span,
                })
            }
            TokenKind::Str => {
                self.bump();
                let lexeme = self.lexeme(token);
                Ok(Expr {
                    kind: ExprKind::Str(lexeme[1..lexeme.len() - 1].to_string()),
                    span: token.span,
                })
            }
            TokenKind::Ident => {
                let callee = self.ident("a name")?;
                if self.at(TokenKind::LParen) {
                    let (args, close) = self.delimited(TokenKind::LParen, TokenKind::RParen)?;
                    Ok(Expr {
                        span: callee.span.to(close),
                        kind: ExprKind::Call {
                            callee: Box::new(callee),
                            args,
                        },
                    })
                } else {
                    Ok(Expr {
                        kind: ExprKind::Name(callee.name),
                        span: callee.span,
                    })
                }
            }
            TokenKind::LParen => {
                let (mut items, close) = self.delimited(TokenKind::LParen, TokenKind::RParen)?;
                let span = token.span.to(close);
                match items.len() {
                    0 => {
                        self.diagnostics.push(Diagnostic::new(
                            Code::Syntax,
                            "expected a value inside `()`",
                            span,
                            "empty parentheses",
                        ));
                        Err(Reported)
                    }
                    1 => {
                        let inner = items.remove(0);
                        Ok(Expr { span, ..inner })
                    }
                    _ => Ok(Expr {
                        kind: ExprKind::Tuple(items),
                        span,
                    }),
                }
            }
            TokenKind::LBracket => {
                let (items, close) = self.delimited(TokenKind::LBracket, TokenKind::RBracket)?;
                Ok(Expr {
                    kind: ExprKind::List(items),
                    span: token.span.to(close),
                })
            }
            _ => Err(self.error("a value")),
        }
    }

    /// `open [expr (, expr)* [,]] close`; returns the items and the closing token's span.
    fn delimited(&mut self, open: TokenKind, close: TokenKind) -> PResult<(Vec<Expr>, Span)> {
        self.expect(open)?;
        let mut items = Vec::new();
        loop {
            if self.at(close) {
                break;
            }
            items.push(self.expr()?);
            if !self.eat(TokenKind::Comma) {
                break;
            }
        }
        let end = self.expect(close)?;
        Ok((items, end.span))
    }
}

fn binary(op: BinaryOp, lhs: Expr, rhs: Expr) -> Expr {
    Expr {
        span: lhs.span.to(rhs.span),
        kind: ExprKind::Binary {
            op,
            lhs: Box::new(lhs),
            rhs: Box::new(rhs),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_ok(text: &str) -> File {
        let mut diagnostics = Vec::new();
        let file = parse(0, text, &mut diagnostics);
        assert!(diagnostics.is_empty(), "{diagnostics:?}");
        file
    }

    #[test]
    fn parses_blocks_properties_and_nesting() {
        let file = parse_ok(
            "material a : b { shininess = 0.6 * 128; diffuse = rgb(1, 0, 0) }\n\
             scene s {\n camera { eye = (0, 0, 3) }\n light sun { direction = (-1, -1, -1) }\n}",
        );
        assert_eq!(file.blocks.len(), 2);
        let material = &file.blocks[0];
        assert_eq!(material.parent.as_ref().map(|p| p.name.as_str()), Some("b"));
        assert_eq!(material.entries.len(), 2);
        let Entry::Block(light) = &file.blocks[1].entries[1] else {
            panic!("expected a nested block");
        };
        assert_eq!(light.name.as_ref().map(|n| n.name.as_str()), Some("sun"));
    }

    #[test]
    fn precedence_is_the_usual_one() {
        let file = parse_ok("m { x = 1 + 2 * 3 }");
        let Entry::Property(p) = &file.blocks[0].entries[0] else {
            panic!()
        };
        let ExprKind::Binary { op, rhs, .. } = &p.value.kind else {
            panic!()
        };
        assert_eq!(*op, BinaryOp::Add);
        assert!(matches!(
            rhs.kind,
            ExprKind::Binary {
                op: BinaryOp::Mul,
                ..
            }
        ));
    }

    #[test]
    fn recovers_and_reports_every_syntax_error() {
        let mut diagnostics = Vec::new();
        let file = parse(
            0,
            "material a {\n x = \n y = 1 +\n z = )\n w = 2\n}\nmaterial b { }",
            &mut diagnostics,
        );
        assert_eq!(diagnostics.len(), 3, "{diagnostics:?}");
        assert_eq!(file.blocks.len(), 2);
        assert_eq!(file.blocks[0].entries.len(), 1);
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        let text = format!("m {{ x = {}1{} }}", "(".repeat(10_000), ")".repeat(10_000));
        let mut diagnostics = Vec::new();
        parse(0, &text, &mut diagnostics);
        assert!(!diagnostics.is_empty());
    }
}
