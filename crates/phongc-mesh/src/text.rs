//! What the OBJ and MTL readers share: reading a bounded text file statement by
//! statement.

use std::io::Read;
use std::path::Path;

/// Why a file's statements could not all be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum ReadFailure<E> {
    /// The system's error.
    Io(String),
    /// Over the size limit (or endless, like a device).
    TooLarge,
    /// The text could not be split, or a statement was rejected.
    Split(SplitFailure<E>),
}

/// How the text ended.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Ending {
    /// The line from which the text is NUL bytes and nothing else, after its last line's
    /// end (ZBrush pads its OBJ files so); `None` where it has none.
    pub nul_padding: Option<u32>,
}

/// Reads the file at `path` in chunks and calls `emit` with each statement, holding one
/// chunk and one statement at a time; stops at the first NUL byte (unless the rest of the
/// file, after a line's end, is NUL bytes alone), past `max` bytes, or at the first
/// statement `emit` rejects.
pub(crate) fn read_statements<E>(
    path: &Path,
    max: u64,
    emit: &mut impl FnMut(u32, &[u8]) -> Result<(), E>,
) -> Result<Ending, ReadFailure<E>> {
    let io = |e: std::io::Error| ReadFailure::Io(e.to_string());
    let mut file = std::fs::File::open(path).map_err(io)?;
    let mut statements = Statements::default();
    let mut chunk = vec![0u8; 1 << 20];
    let mut read = 0u64;
    loop {
        let n = match file.read(&mut chunk) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(io(e)),
        };
        read += n as u64;
        if read > max {
            return Err(ReadFailure::TooLarge);
        }
        statements
            .feed(&chunk[..n], emit)
            .map_err(ReadFailure::Split)?;
    }
    statements.finish(emit).map_err(ReadFailure::Split)
}

/// Calls `emit` with each statement of `bytes`.
pub(crate) fn split_statements<E>(
    bytes: &[u8],
    emit: &mut impl FnMut(u32, &[u8]) -> Result<(), E>,
) -> Result<Ending, SplitFailure<E>> {
    let mut statements = Statements::default();
    statements.feed(bytes, emit)?;
    statements.finish(emit)
}

/// The longest statement read (a face of 4,096 corners with `v/vt/vn` indices in the
/// millions is about 128 KiB); a longer one is refused rather than held in memory.
pub(crate) const MAX_STATEMENT_BYTES: usize = 16 << 20;

/// Why text could not be split into statements.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum SplitFailure<E> {
    /// A NUL byte on this line: a binary file.
    Binary(u32),
    /// A statement starting on this line is over [`MAX_STATEMENT_BYTES`].
    TooLong(u32),
    /// The statement starting on this line was rejected.
    Statement(u32, E),
}

/// Splits text fed in chunks of any size into statements, each with its first line:
/// comments (`#` to the end of the line) are skipped as they are read, not kept, `\`
/// continuations are joined with a space, a CR before a LF is dropped, and a UTF-8
/// byte-order mark at the start is skipped. It holds one statement at a time, so a file
/// of any length (a 200 MB comment included) is read in the memory of its longest
/// statement.
pub(crate) struct Statements {
    /// The statement so far, comments removed.
    current: Vec<u8>,
    /// The line `current` started on.
    first: u32,
    /// The line being read.
    line: u32,
    /// Whether the rest of this line is a comment.
    in_comment: bool,
    /// How many bytes of a byte-order mark have been matched at the start; 3 once past it.
    bom: usize,
    /// The line where NUL padding began, once it has: every byte after it must be NUL.
    nul_padding: Option<u32>,
}

impl Default for Statements {
    fn default() -> Self {
        Statements {
            current: Vec::new(),
            first: 1,
            line: 1,
            in_comment: false,
            bom: 0,
            nul_padding: None,
        }
    }
}

const BOM: &[u8] = b"\xEF\xBB\xBF";

impl Statements {
    /// Splits `bytes`, the next part of the text, calling `emit` with each statement
    /// completed.
    pub fn feed<E>(
        &mut self,
        mut bytes: &[u8],
        emit: &mut impl FnMut(u32, &[u8]) -> Result<(), E>,
    ) -> Result<(), SplitFailure<E>> {
        while self.bom < BOM.len() {
            match bytes.first() {
                None => return Ok(()),
                Some(&b) if b == BOM[self.bom] => {
                    self.bom += 1;
                    bytes = &bytes[1..];
                }
                Some(_) => {
                    // Not a mark: what matched of it is text.
                    self.current.extend_from_slice(&BOM[..self.bom]);
                    self.bom = BOM.len();
                }
            }
        }
        if let Some(line) = self.nul_padding {
            return match bytes.iter().all(|&b| b == 0) {
                true => Ok(()),
                false => Err(SplitFailure::Binary(line)),
            };
        }
        if let Some(at) = bytes.iter().position(|&b| b == 0) {
            // The text before the NUL, then: padding only at a line's start, after at
            // least one line, with nothing but NUL bytes after it.
            self.feed(&bytes[..at], emit)?;
            let at_line_start = self.current.is_empty() && !self.in_comment && self.line > 1;
            if !at_line_start || !bytes[at..].iter().all(|&b| b == 0) {
                return Err(SplitFailure::Binary(self.line));
            }
            self.nul_padding = Some(self.line);
            return Ok(());
        }
        while !bytes.is_empty() {
            let end = bytes.iter().position(|&b| b == b'\n');
            let segment = &bytes[..end.unwrap_or(bytes.len())];
            if !self.in_comment {
                let content = match segment.iter().position(|&b| b == b'#') {
                    Some(hash) => {
                        self.in_comment = true;
                        &segment[..hash]
                    }
                    None => segment,
                };
                if self.current.len() + content.len() > MAX_STATEMENT_BYTES {
                    return Err(SplitFailure::TooLong(self.first));
                }
                self.current.extend_from_slice(content);
            }
            let Some(end) = end else {
                return Ok(());
            };
            self.end_line(emit)?;
            bytes = &bytes[end + 1..];
        }
        Ok(())
    }

    /// At a line's end: the statement goes on (a `\` before the end) or is emitted.
    fn end_line<E>(
        &mut self,
        emit: &mut impl FnMut(u32, &[u8]) -> Result<(), E>,
    ) -> Result<(), SplitFailure<E>> {
        if !self.in_comment && self.current.last() == Some(&b'\r') {
            self.current.pop();
        }
        self.in_comment = false;
        self.line += 1;
        if self.current.last() == Some(&b'\\') {
            self.current.pop();
            self.current.push(b' ');
            return Ok(());
        }
        let first = self.first;
        self.first = self.line;
        let result = emit(first, &self.current);
        self.current.clear();
        result.map_err(|e| SplitFailure::Statement(first, e))
    }

    /// The text has ended: emits the last statement (one without a final newline).
    pub fn finish<E>(
        mut self,
        emit: &mut impl FnMut(u32, &[u8]) -> Result<(), E>,
    ) -> Result<Ending, SplitFailure<E>> {
        let ending = Ending {
            nul_padding: self.nul_padding,
        };
        if self.current.is_empty() && self.first == self.line {
            return Ok(ending);
        }
        if !self.in_comment && self.current.last() == Some(&b'\r') {
            self.current.pop();
        }
        let first = self.first;
        emit(first, &self.current).map_err(|e| SplitFailure::Statement(first, e))?;
        Ok(ending)
    }
}

/// `token` as text, invalid UTF-8 replaced.
pub(crate) fn lossy(token: &[u8]) -> String {
    String::from_utf8_lossy(token).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn statements(chunks: &[&[u8]]) -> Result<Vec<(u32, String)>, SplitFailure<()>> {
        let mut out = Vec::new();
        let mut splitter = Statements::default();
        let mut emit = |line, text: &[u8]| {
            out.push((line, lossy(text)));
            Ok(())
        };
        for chunk in chunks {
            splitter.feed(chunk, &mut emit)?;
        }
        splitter.finish(&mut emit)?;
        Ok(out)
    }

    const TEXT: &[u8] =
        b"\xEF\xBB\xBFv 1 2 3\r\n# a comment \\\nf 1 \\\r\n  2 3 # the rest\nvt 0.5\\\n\nvn 0 0 1";

    #[test]
    fn chunks_of_any_size_give_the_same_statements() {
        let whole = statements(&[TEXT]).unwrap();
        assert_eq!(
            whole,
            [
                (1, "v 1 2 3".to_string()),
                (2, String::new()),
                (3, "f 1    2 3 ".to_string()),
                (5, "vt 0.5 ".to_string()),
                (7, "vn 0 0 1".to_string()),
            ]
        );
        let bytes: Vec<&[u8]> = TEXT.chunks(1).collect();
        assert_eq!(statements(&bytes).unwrap(), whole);
        for size in [2, 3, 5, 7] {
            let chunks: Vec<&[u8]> = TEXT.chunks(size).collect();
            assert_eq!(statements(&chunks).unwrap(), whole, "chunks of {size}");
        }
    }

    fn ending(chunks: &[&[u8]]) -> Result<Ending, SplitFailure<()>> {
        let mut splitter = Statements::default();
        let mut emit = |_: u32, _: &[u8]| Ok(());
        for chunk in chunks {
            splitter.feed(chunk, &mut emit)?;
        }
        splitter.finish(&mut emit)
    }

    /// ZBrush ends its OBJ files with NUL bytes after the last line: read, and said. A NUL
    /// anywhere else (in a line, before more text, in a file of no line) is a binary file.
    #[test]
    fn nul_padding_after_the_last_line_is_read_and_any_other_nul_is_binary() {
        let padded: &[u8] = b"v 0 0 0\r\nf 1 1 1\r\n\r\n\0";
        assert_eq!(
            ending(&[padded]),
            Ok(Ending {
                nul_padding: Some(4)
            })
        );
        let chunks: Vec<&[u8]> = b"v 0 0 0\n\0\0\0\0".chunks(3).collect();
        assert_eq!(
            ending(&chunks),
            Ok(Ending {
                nul_padding: Some(2)
            })
        );
        assert_eq!(ending(&[b"v 0 0 0\n"]), Ok(Ending::default()));
        for (binary, line) in [
            (&b"v 0 0 0\n\0f 1 1 1\n"[..], 2),
            (b"v 0 0 0\nf 1\0", 2),
            (b"v 0 0 0\n# the end\0", 2),
            (b"\0\0\0", 1),
        ] {
            assert_eq!(
                ending(&[binary]),
                Err(SplitFailure::Binary(line)),
                "{binary:?}"
            );
        }
        // Text after the padding, in a later chunk.
        assert_eq!(
            ending(&[b"v 0 0 0\n\0", b"\0v 1 1 1"]),
            Err(SplitFailure::Binary(2))
        );
    }

    #[test]
    fn a_nul_is_found_on_its_line_and_a_long_comment_is_not_held() {
        assert_eq!(
            statements(&[b"v 1 2 3\n", b"v 1\n2\0"]),
            Err(SplitFailure::Binary(3))
        );
        // A 200 MB comment tail, fed as a reader feeds it: nothing of it is kept.
        let mut splitter = Statements::default();
        let mut count = 0;
        let mut emit = |_: u32, _: &[u8]| -> Result<(), ()> {
            count += 1;
            Ok(())
        };
        splitter.feed(b"v 0 0 0\n# tail", &mut emit).unwrap();
        let comment = vec![b'x'; 1 << 20];
        for _ in 0..200 {
            splitter.feed(&comment, &mut emit).unwrap();
        }
        assert!(
            splitter.current.capacity() < 1024,
            "{}",
            splitter.current.capacity()
        );
        splitter.finish(&mut emit).unwrap();
        assert_eq!(count, 1);
        // A statement without an end is refused once it passes the limit.
        let mut emit = |_: u32, _: &[u8]| -> Result<(), ()> { Ok(()) };
        let mut splitter = Statements::default();
        let long = vec![b'1'; MAX_STATEMENT_BYTES / 4];
        let mut failure = None;
        for _ in 0..5 {
            if let Err(e) = splitter.feed(&long, &mut emit) {
                failure = Some(e);
                break;
            }
        }
        assert_eq!(failure, Some(SplitFailure::TooLong(1)));
    }
}
