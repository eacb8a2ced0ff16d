use crate::ast::{BinaryOp, Block, Entry, Expr, ExprKind, File, Ident, Property};
use crate::{Code, Diagnostic, FileId, Span, Token, TokenKind, lex};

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
    let tokens = lex(file, text, diagnostics);
    let mut parser = Parser {
        text,
        tokens,
        pos: 0,
        depth: 0,
        diagnostics,
    };
    parser.file()
}

/// A syntax error has been reported; the caller resynchronises.
struct Reported;

type PResult<T> = Result<T, Reported>;

struct Parser<'a, 'd> {
    text: &'a str,
    tokens: Vec<Token>,
    pos: usize,
    depth: usize,
    diagnostics: &'d mut Vec<Diagnostic>,
}

impl Parser<'_, '_> {
    fn peek(&self) -> Token {
        self.tokens[self.pos.min(self.tokens.len() - 1)]
    }

    fn bump(&mut self) -> Token {
        let token = self.peek();
        if token.kind != TokenKind::Eof {
            self.pos += 1;
        }
        token
    }

    fn at(&self, kind: TokenKind) -> bool {
        self.peek().kind == kind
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
        if found.kind == TokenKind::Eof
            && self
                .diagnostics
                .iter()
                .any(|d| d.code == Code::Unterminated)
        {
            return Reported;
        }
        let found_text = match found.kind {
            TokenKind::Ident | TokenKind::Number | TokenKind::Str => {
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
        self.expect(TokenKind::LBrace)?;
        self.enter()?;
        let entries = self.entries();
        self.depth -= 1;
        let close = self.expect(TokenKind::RBrace)?;
        Ok(Block {
            span: keyword.span.to(close.span),
            keyword,
            name,
            parent,
            entries,
        })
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
        if self.eat(TokenKind::Eq) {
            let value = self.expr()?;
            if !matches!(
                self.peek().kind,
                TokenKind::Newline | TokenKind::Semi | TokenKind::RBrace | TokenKind::Eof
            ) {
                return Err(self.error("a line break or `;` after the value"));
            }
            Ok(Entry::Property(Property { name, value }))
        } else if self.starts_nested_block() {
            Ok(Entry::Block(self.block_after_keyword(name)?))
        } else {
            Err(self.error("`=` after the property name"))
        }
    }

    /// After an entry's first name: `{`, `: parent {` or `name [: parent] {` follows.
    fn starts_nested_block(&self) -> bool {
        let kind = |offset: usize| {
            self.tokens
                .get(self.pos + offset)
                .map_or(TokenKind::Eof, |t| t.kind)
        };
        match kind(0) {
            TokenKind::LBrace | TokenKind::Colon => true,
            TokenKind::Ident => matches!(
                kind(1),
                TokenKind::LBrace | TokenKind::Colon | TokenKind::Newline
            ),
            _ => false,
        }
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
                        kind: ExprKind::Call { callee, args },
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
