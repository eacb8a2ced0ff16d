use crate::limits::MAX_IDENTIFIER_BYTES;
use crate::{Code, Diagnostic, FileId, Span, Token, TokenKind};
use std::collections::VecDeque;

/// Splits `text` into tokens, ending with [`TokenKind::Eof`].
///
/// Lexical errors are pushed to `diagnostics` and the offending characters skipped, so the
/// parser still sees the rest of the file. Line breaks inside `(…)` and `[…]` are dropped:
/// a vector or a light list may span lines without ending the property.
pub fn lex(file: FileId, text: &str, diagnostics: &mut Vec<Diagnostic>) -> Vec<Token> {
    let mut lexer = Lexer::new(file, text);
    let mut tokens = Vec::new();
    loop {
        let token = lexer.next_token();
        tokens.push(token);
        if token.kind == TokenKind::Eof {
            break;
        }
    }
    diagnostics.append(&mut lexer.diagnostics);
    tokens
}

/// Tokens on demand, so that a file's tokens never all exist at once (the parser keeps a
/// few of lookahead): a library of thousands of shaders parses in the memory of its tree.
pub(crate) struct Lexer<'a> {
    file: FileId,
    bytes: &'a [u8],
    text: &'a str,
    pos: usize,
    nesting: usize,
    /// Tokens read but not yet handed out (one step of the scanner yields at most one).
    pending: VecDeque<Token>,
    done: bool,
    /// The lexical errors so far, in source order.
    pub(crate) diagnostics: Vec<Diagnostic>,
}

impl<'a> Lexer<'a> {
    pub(crate) fn new(file: FileId, text: &'a str) -> Self {
        Lexer {
            file,
            bytes: text.as_bytes(),
            text,
            // A UTF-8 byte-order mark (editors on Windows write one) is not a character of
            // the program; spans still count it, so they stay byte offsets into `text`.
            pos: if text.starts_with('\u{feff}') { 3 } else { 0 },
            nesting: 0,
            pending: VecDeque::new(),
            done: false,
            diagnostics: Vec::new(),
        }
    }

    /// The next token; [`TokenKind::Eof`] at the end, and again after it.
    pub(crate) fn next_token(&mut self) -> Token {
        while self.pending.is_empty() && !self.done {
            self.step();
        }
        self.pending.pop_front().unwrap_or(Token {
            kind: TokenKind::Eof,
            span: Span::new(self.file, self.text.len(), self.text.len()),
        })
    }

    /// Scans one token, or one run of whitespace, comment or erroneous characters.
    fn step(&mut self) {
        let Some(&byte) = self.bytes.get(self.pos) else {
            let end = self.text.len();
            self.push(TokenKind::Eof, end);
            self.done = true;
            return;
        };
        let start = self.pos;
        match byte {
            b'\n' => {
                self.pos += 1;
                if self.nesting == 0 {
                    self.push(TokenKind::Newline, start);
                }
            }
            b' ' | b'\t' | b'\r' => self.pos += 1,
            b'/' if self.bytes.get(start + 1) == Some(&b'/') => self.line_comment(),
            b'/' if self.bytes.get(start + 1) == Some(&b'*') => self.block_comment(),
            b'"' => self.string(),
            b'0'..=b'9' | b'.' => self.number(),
            b'a'..=b'z' | b'A'..=b'Z' | b'_' => {
                while matches!(self.bytes.get(self.pos), Some(b) if b.is_ascii_alphanumeric() || *b == b'_')
                {
                    self.pos += 1;
                }
                if self.bare_path_continues() {
                    self.bare_path(start);
                    return;
                }
                if self.text[self.pos..]
                    .chars()
                    .next()
                    .is_some_and(char::is_alphabetic)
                {
                    self.non_ascii_name(start);
                    return;
                }
                if self.pos - start > MAX_IDENTIFIER_BYTES {
                    self.diagnostics.push(Diagnostic::new(
                        Code::LimitExceeded,
                        format!(
                            "a name of {} bytes, over the limit of {MAX_IDENTIFIER_BYTES}",
                            self.pos - start
                        ),
                        Span::new(self.file, start, self.pos),
                        "name too long",
                    ));
                }
                self.push(TokenKind::Ident, start);
            }
            _ => self.punctuation(byte, start),
        }
    }

    fn push(&mut self, kind: TokenKind, start: usize) {
        self.pending.push_back(Token {
            kind,
            span: Span::new(self.file, start, self.pos),
        });
    }

    fn punctuation(&mut self, byte: u8, start: usize) {
        let kind = match byte {
            b'{' => TokenKind::LBrace,
            b'}' => TokenKind::RBrace,
            b'(' => TokenKind::LParen,
            b')' => TokenKind::RParen,
            b'[' => TokenKind::LBracket,
            b']' => TokenKind::RBracket,
            b',' => TokenKind::Comma,
            b';' => TokenKind::Semi,
            b':' => TokenKind::Colon,
            b'=' => TokenKind::Eq,
            b'+' => TokenKind::Plus,
            b'-' => TokenKind::Minus,
            b'*' => TokenKind::Star,
            b'/' => TokenKind::Slash,
            _ => {
                let ch = self.text[start..].chars().next().unwrap_or('\u{fffd}');
                if ch.is_alphabetic() {
                    self.non_ascii_name(start);
                    return;
                }
                self.pos += ch.len_utf8();
                self.diagnostics.push(Diagnostic::new(
                    Code::UnexpectedCharacter,
                    format!("unexpected character `{}`", ch.escape_debug()),
                    Span::new(self.file, start, self.pos),
                    "not part of the language",
                ));
                return;
            }
        };
        self.pos += 1;
        match kind {
            TokenKind::LParen | TokenKind::LBracket => self.nesting += 1,
            TokenKind::RParen | TokenKind::RBracket => {
                self.nesting = self.nesting.saturating_sub(1)
            }
            // A stray `}` must not leave line breaks swallowed for the rest of the file.
            TokenKind::LBrace | TokenKind::RBrace => self.nesting = 0,
            _ => {}
        }
        self.push(kind, start);
    }

    /// `teapot.obj` after the name `teapot`: a file name the user forgot to quote.
    fn bare_path_continues(&self) -> bool {
        self.bytes.get(self.pos) == Some(&b'.')
            && matches!(self.bytes.get(self.pos + 1), Some(b) if b.is_ascii_alphabetic())
    }

    /// Reads the rest of an unquoted file name as one token, so the parser reports it once
    /// and reads on as if it were quoted.
    fn bare_path(&mut self, start: usize) {
        while matches!(self.bytes.get(self.pos), Some(b) if b.is_ascii_alphanumeric() || matches!(b, b'_' | b'.' | b'-'))
        {
            self.pos += 1;
        }
        self.push(TokenKind::BarePath, start);
    }

    /// A word with letters outside ASCII (`rubí`), from `start`: one error for the word, and a
    /// name token so that the parser does not cascade.
    fn non_ascii_name(&mut self, start: usize) {
        let rest = &self.text[self.pos..];
        let len = rest
            .char_indices()
            .find(|&(_, c)| !(c.is_alphanumeric() || c == '_'))
            .map_or(rest.len(), |(i, _)| i);
        self.pos += len;
        self.diagnostics.push(
            Diagnostic::new(
                Code::UnexpectedCharacter,
                format!(
                    "the name `{}` has characters outside ASCII",
                    &self.text[start..self.pos]
                ),
                Span::new(self.file, start, self.pos),
                "not an ASCII name",
            )
            .with_help("names are ASCII letters, digits and `_`, not starting with a digit"),
        );
        self.push(TokenKind::Ident, start);
    }

    fn line_comment(&mut self) {
        while matches!(self.bytes.get(self.pos), Some(b) if *b != b'\n') {
            self.pos += 1;
        }
    }

    fn block_comment(&mut self) {
        let start = self.pos;
        match self.text[start + 2..].find("*/") {
            Some(offset) => self.pos = start + 2 + offset + 2,
            None => {
                self.pos = self.bytes.len();
                self.diagnostics.push(
                    Diagnostic::new(
                        Code::Unterminated,
                        "unterminated block comment",
                        Span::new(self.file, start, start + 2),
                        "this comment is never closed",
                    )
                    .with_help("close it with `*/`"),
                );
            }
        }
    }

    fn string(&mut self) {
        let start = self.pos;
        self.pos += 1;
        while let Some(&b) = self.bytes.get(self.pos) {
            self.pos += 1;
            match b {
                b'"' => {
                    self.push(TokenKind::Str, start);
                    return;
                }
                b'\n' => break,
                _ => {}
            }
        }
        let end = self.pos;
        self.diagnostics.push(
            Diagnostic::new(
                Code::Unterminated,
                "unterminated string",
                Span::new(self.file, start, end),
                "this string is never closed",
            )
            .with_help("strings end with `\"` on the same line"),
        );
    }

    fn number(&mut self) {
        let start = self.pos;
        let digits = |lexer: &mut Self| {
            while matches!(lexer.bytes.get(lexer.pos), Some(b) if b.is_ascii_digit()) {
                lexer.pos += 1;
            }
        };
        digits(self);
        if self.bytes.get(self.pos) == Some(&b'.') {
            self.pos += 1;
            digits(self);
        }
        if matches!(self.bytes.get(self.pos), Some(b'e' | b'E')) {
            let mark = self.pos;
            self.pos += 1;
            if matches!(self.bytes.get(self.pos), Some(b'+' | b'-')) {
                self.pos += 1;
            }
            let exponent_start = self.pos;
            digits(self);
            if self.pos == exponent_start {
                self.pos = mark;
            }
        }
        // `2x`, `1.2.3`: one malformed literal, not several tokens.
        let mut malformed = false;
        while matches!(self.bytes.get(self.pos), Some(b) if b.is_ascii_alphanumeric() || *b == b'_' || *b == b'.')
        {
            self.pos += 1;
            malformed = true;
        }
        let span = Span::new(self.file, start, self.pos);
        let lexeme = &self.text[start..self.pos];
        // The token is kept either way, so the parser sees a value and does not cascade;
        // it drops a literal that is not a finite number without a second error.
        self.push(TokenKind::Number, start);
        match lexeme.parse::<f64>() {
            Ok(value) if !malformed && value.is_finite() => {}
            Ok(_) if !malformed => self.diagnostics.push(
                Diagnostic::new(
                    Code::InvalidNumber,
                    format!("number `{lexeme}` is out of range"),
                    span,
                    "not a finite number",
                )
                .with_help("numbers must be finite 64-bit floats"),
            ),
            _ => self.diagnostics.push(Diagnostic::new(
                Code::InvalidNumber,
                format!("invalid number `{lexeme}`"),
                span,
                "not a number",
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> (Vec<TokenKind>, Vec<Diagnostic>) {
        let mut diagnostics = Vec::new();
        let tokens = lex(0, text, &mut diagnostics);
        (tokens.into_iter().map(|t| t.kind).collect(), diagnostics)
    }

    #[test]
    fn line_breaks_inside_parentheses_do_not_separate() {
        use TokenKind::*;
        let (tokens, diagnostics) = kinds("a = (1,\n 2)\nb");
        assert!(diagnostics.is_empty());
        assert_eq!(
            tokens,
            [
                Ident, Eq, LParen, Number, Comma, Number, RParen, Newline, Ident, Eof
            ]
        );
    }

    #[test]
    fn comments_are_skipped() {
        use TokenKind::*;
        let (tokens, _) = kinds("a /* x\n y */ b // c\n");
        assert_eq!(tokens, [Ident, Ident, Newline, Eof]);
    }

    #[test]
    fn overflowing_literal_is_rejected() {
        let (tokens, diagnostics) = kinds("1e400");
        assert_eq!(tokens, [TokenKind::Number, TokenKind::Eof]);
        assert_eq!(diagnostics[0].code, Code::InvalidNumber);
        assert_eq!(diagnostics[0].primary.span.range(), 0..5);
    }

    #[test]
    fn a_byte_order_mark_is_skipped_and_spans_still_count_it() {
        let mut diagnostics = Vec::new();
        let tokens = lex(0, "\u{feff}shader", &mut diagnostics);
        assert!(diagnostics.is_empty(), "{diagnostics:?}");
        assert_eq!(tokens[0].kind, TokenKind::Ident);
        assert_eq!(tokens[0].span.range(), 3..9);
        // Only at the start: elsewhere it is a character like any other.
        let (_, diagnostics) = kinds("a \u{feff}");
        assert_eq!(diagnostics[0].code, Code::UnexpectedCharacter);
    }
}
