//! What the OBJ and MTL readers share: reading a bounded text file, and its statements.

use std::io::Read;
use std::path::Path;

/// Why a file's bytes could not be read.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum ReadFailure {
    /// The system's error.
    Io(String),
    /// Over the size limit (or endless, like a device).
    TooLarge,
    /// A NUL byte on this line: a binary file.
    Binary {
        /// Its line.
        line: u32,
    },
}

/// The bytes of the file at `path`, read in chunks: a binary or endless file (a device, a
/// pipe) is rejected as soon as its first NUL byte or `max` bytes are read.
pub(crate) fn read_bounded(path: &Path, max: u64) -> Result<Vec<u8>, ReadFailure> {
    let io = |e: std::io::Error| ReadFailure::Io(e.to_string());
    let mut file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    let mut chunk = vec![0u8; 1 << 20];
    loop {
        let n = match file.read(&mut chunk) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(io(e)),
        };
        let start = bytes.len();
        bytes.extend_from_slice(&chunk[..n]);
        if let Some(at) = bytes[start..].iter().position(|&b| b == 0) {
            return Err(ReadFailure::Binary {
                line: line_of(&bytes, start + at),
            });
        }
        if bytes.len() as u64 > max {
            return Err(ReadFailure::TooLarge);
        }
    }
    Ok(bytes)
}

/// The 1-based line of byte `at`.
pub(crate) fn line_of(bytes: &[u8], at: usize) -> u32 {
    bytes[..at].iter().filter(|&&b| b == b'\n').count() as u32 + 1
}

/// Statements with their first line number, continuations joined and comments removed.
pub(crate) struct Lines<'a> {
    pub rest: &'a [u8],
    pub line: u32,
}

impl<'a> Lines<'a> {
    fn raw_line(&mut self) -> Option<&'a [u8]> {
        if self.rest.is_empty() {
            return None;
        }
        let end = self.rest.iter().position(|&b| b == b'\n');
        let (line, rest) = match end {
            Some(end) => (&self.rest[..end], &self.rest[end + 1..]),
            None => (self.rest, &self.rest[self.rest.len()..]),
        };
        self.rest = rest;
        self.line += 1;
        Some(line.strip_suffix(b"\r").unwrap_or(line))
    }

    pub fn next_statement(&mut self) -> Option<(u32, std::borrow::Cow<'a, [u8]>)> {
        let first = self.raw_line()?;
        let line = self.line;
        let uncomment = |l: &'a [u8]| match l.iter().position(|&b| b == b'#') {
            Some(hash) => &l[..hash],
            None => l,
        };
        let mut text = uncomment(first);
        if !text.ends_with(b"\\") {
            return Some((line, text.into()));
        }
        let mut joined = Vec::new();
        while let Some(head) = text.strip_suffix(b"\\") {
            joined.extend_from_slice(head);
            joined.push(b' ');
            let Some(next) = self.raw_line() else { break };
            text = uncomment(next);
        }
        if !text.ends_with(b"\\") {
            joined.extend_from_slice(text);
        }
        Some((line, joined.into()))
    }
}

/// `token` as text, invalid UTF-8 replaced.
pub(crate) fn lossy(token: &[u8]) -> String {
    String::from_utf8_lossy(token).into_owned()
}
