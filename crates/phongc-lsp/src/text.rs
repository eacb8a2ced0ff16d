//! Positions as the protocol counts them (lines, and UTF-16 code units within a line) and
//! as phongc does (byte offsets). A position past a line's end or the text's end is
//! clamped, never an error: clients send such positions.

use lsp_types::{Position, Range};

/// The byte offset of each line's start in a text.
#[derive(Clone, Debug)]
pub struct Lines {
    starts: Vec<usize>,
}

impl Lines {
    /// The lines of `text`.
    pub fn new(text: &str) -> Lines {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        Lines { starts }
    }

    /// The position of byte `offset` of `text` (clamped to the text, and to a character
    /// boundary).
    pub fn position(&self, text: &str, offset: usize) -> Position {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.starts.partition_point(|&s| s <= offset) - 1;
        let start = self.starts[line];
        let character: usize = text[start..offset].chars().map(char::len_utf16).sum();
        Position::new(line as u32, character as u32)
    }

    /// The range of bytes `start..end` of `text`.
    pub fn range(&self, text: &str, start: usize, end: usize) -> Range {
        Range::new(self.position(text, start), self.position(text, end))
    }

    /// The byte offset of `position` in `text`, clamped to its line and to the text.
    pub fn offset(&self, text: &str, position: Position) -> usize {
        let Some(&start) = self.starts.get(position.line as usize) else {
            return text.len();
        };
        let end = self
            .starts
            .get(position.line as usize + 1)
            .map_or(text.len(), |&next| next.saturating_sub(1));
        let mut units = 0;
        for (i, c) in text[start..end].char_indices() {
            if units >= position.character as usize {
                return start + i;
            }
            units += c.len_utf16();
        }
        end
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf16_columns_and_clamping() {
        let text = "a\nwü😀x\n";
        let lines = Lines::new(text);
        // `x` is after w (1), ü (1) and 😀 (2 UTF-16 units).
        let x = text.find('x').unwrap();
        assert_eq!(lines.position(text, x), Position::new(1, 4));
        assert_eq!(lines.offset(text, Position::new(1, 4)), x);
        // Past the line's end: its end; past the last line: the text's end.
        assert_eq!(lines.offset(text, Position::new(0, 99)), 1);
        assert_eq!(lines.offset(text, Position::new(99, 0)), text.len());
        // Inside a character: its start.
        assert_eq!(lines.position(text, x - 1), Position::new(1, 2));
    }
}
