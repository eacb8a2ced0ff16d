//! The base protocol: `Content-Length`-framed JSON-RPC messages on a byte stream. A
//! malformed frame is reported, not fatal: the reader resynchronises at the next header.

use std::io::{BufRead, Write};

/// The longest header line accepted, in bytes.
pub const MAX_HEADER_LINE: usize = 8 * 1024;

/// The largest message body accepted, in bytes.
pub const MAX_BODY: usize = 64 << 20;

/// What one frame held.
#[derive(Debug)]
pub enum Frame {
    /// A JSON value.
    Message(serde_json::Value),
    /// A frame that is not a JSON-RPC message, and why.
    Malformed(String),
}

/// The next frame on `input`; `None` at the end of the stream.
pub fn read_frame<R: BufRead>(input: &mut R) -> std::io::Result<Option<Frame>> {
    let mut length: Option<usize> = None;
    let mut problem: Option<String> = None;
    let mut any = false;
    loop {
        let mut line = Vec::new();
        let mut limited = std::io::Read::take(&mut *input, MAX_HEADER_LINE as u64 + 1);
        let read = limited.read_until(b'\n', &mut line)?;
        if read == 0 {
            return Ok(None);
        }
        if line.len() > MAX_HEADER_LINE {
            problem.get_or_insert_with(|| format!("a header line over {MAX_HEADER_LINE} bytes"));
            // The rest of the line, up to its end.
            let mut rest = Vec::new();
            input.read_until(b'\n', &mut rest)?;
            continue;
        }
        let text = String::from_utf8_lossy(&line);
        let text = text.trim_end_matches(['\r', '\n']);
        if text.is_empty() {
            if any {
                break;
            }
            continue; // blank lines between messages
        }
        any = true;
        let Some((name, value)) = text.split_once(':') else {
            problem.get_or_insert_with(|| format!("a header line without `:`: {text:?}"));
            continue;
        };
        if name.trim().eq_ignore_ascii_case("content-length") {
            match value.trim().parse::<usize>() {
                Ok(n) if n <= MAX_BODY => length = Some(n),
                Ok(n) => {
                    problem
                        .get_or_insert_with(|| format!("a body of {n} bytes (at most {MAX_BODY})"));
                }
                Err(_) => {
                    problem.get_or_insert_with(|| {
                        format!("Content-Length {:?} is not a length", value.trim())
                    });
                }
            }
        }
    }
    let Some(length) = length else {
        return Ok(Some(Frame::Malformed(
            problem.unwrap_or_else(|| "a message without Content-Length".into()),
        )));
    };
    let mut body = vec![0; length];
    if input.read_exact(&mut body).is_err() {
        return Ok(None);
    }
    if let Some(problem) = problem {
        return Ok(Some(Frame::Malformed(problem)));
    }
    Ok(Some(match serde_json::from_slice(&body) {
        Ok(value) => Frame::Message(value),
        Err(e) => Frame::Malformed(format!("the body is not JSON: {e}")),
    }))
}

/// Writes `message` as one frame.
pub fn write_frame(output: &mut impl Write, message: &serde_json::Value) -> std::io::Result<()> {
    let body = message.to_string();
    write!(output, "Content-Length: {}\r\n\r\n{body}", body.len())?;
    output.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames(bytes: &[u8]) -> Vec<String> {
        let mut input = std::io::BufReader::new(bytes);
        let mut out = Vec::new();
        while let Some(frame) = read_frame(&mut input).unwrap() {
            out.push(match frame {
                Frame::Message(v) => v.to_string(),
                Frame::Malformed(why) => format!("malformed: {why}"),
            });
        }
        out
    }

    #[test]
    fn malformed_frames_are_reported_and_reading_goes_on() {
        let ok = "{\"jsonrpc\":\"2.0\",\"method\":\"x\"}";
        let stream = format!(
            "Content-Length: {}\r\n\r\n{ok}Content-Length: 5\r\n\r\n{{bad}}\
             Content-Type: x\r\n\r\nContent-Length: {}\r\ncontent-type: utf-8\r\n\r\n{ok}",
            ok.len(),
            ok.len()
        );
        assert_eq!(
            frames(stream.as_bytes()),
            [
                ok.to_string(),
                "malformed: the body is not JSON: key must be a string at line 1 column 2".into(),
                "malformed: a message without Content-Length".into(),
                ok.to_string(),
            ]
        );
    }

    #[test]
    fn a_body_over_the_limit_or_cut_off_is_not_read() {
        let huge = format!("Content-Length: {}\r\n\r\n", MAX_BODY + 1);
        assert_eq!(
            frames(huge.as_bytes()),
            [format!(
                "malformed: a body of {} bytes (at most {MAX_BODY})",
                MAX_BODY + 1
            )]
        );
        assert!(frames(b"Content-Length: 100\r\n\r\n{}").is_empty());
    }
}
