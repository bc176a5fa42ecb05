//! Line-numbered reading and tokenizing shared by the text readers (OBJ, OFF, ASCII PLY, `.seg`).
//!
//! Lines are handled as bytes so that stray non-UTF-8 text in ignored lines (material names,
//! comments) does not fail a file; only tokens that are parsed as numbers must be ASCII.
//! A UTF-8 byte-order mark at the very start of the data is skipped (it counts as consumed
//! bytes, not as text), and no line may be longer than [`MAX_LINE_BYTES`]: a longer one is
//! [`ReadError::LineTooLong`] with its number, found after buffering at most that many bytes.

use std::io::BufRead;

use super::ReadError;

/// Largest preallocation (elements) made from a header count alone when the input size is
/// unknown; vectors grow geometrically beyond it, so a lying header costs nothing up front.
pub(crate) const BLIND_CAPACITY: usize = 1 << 16;

/// Longest line (bytes, without its newline) a text reader accepts: 1 MiB. The longest lines of
/// real files are polygons with many corners (a 100,000-corner OBJ face is about 700 KB).
#[cfg(not(fuzzing))]
pub const MAX_LINE_BYTES: usize = 1 << 20;
/// Longest line a text reader accepts; under `cargo fuzz` (`--cfg fuzzing`) 2 KiB, so that fuzz
/// inputs of a few KB reach the bound. It must stay above the longest line the writers make
/// (about 1,040 bytes: an OBJ/OFF vertex line of three subnormal coordinates, which `{}`
/// prints in full decimal), or a write → read round trip would fail.
#[cfg(fuzzing)]
pub const MAX_LINE_BYTES: usize = 2048;

/// The UTF-8 byte-order mark some editors write at the start of a text file.
const BOM: &[u8] = b"\xEF\xBB\xBF";

/// Appends the next line of `reader` (with its `\n`, if any) to `buf`, reading at most
/// `MAX_LINE_BYTES + 1` bytes before the newline; returns the bytes consumed (0 at the end).
/// `line` is the number the line will have, for the error.
///
/// # Errors
/// [`ReadError::LineTooLong`] once the line exceeds [`MAX_LINE_BYTES`]; [`ReadError::Io`].
pub(crate) fn read_bounded_line<R: BufRead>(
    reader: &mut R,
    buf: &mut Vec<u8>,
    line: usize,
) -> Result<usize, ReadError> {
    let start = buf.len();
    let mut consumed = 0usize;
    loop {
        let chunk = match reader.fill_buf() {
            Ok(c) => c,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e.into()),
        };
        if chunk.is_empty() {
            return Ok(consumed);
        }
        let (take, done) = match chunk.iter().position(|&b| b == b'\n') {
            Some(i) => (i + 1, true),
            None => (chunk.len(), false),
        };
        let content = buf.len() - start + take - usize::from(done);
        if content > MAX_LINE_BYTES {
            return Err(ReadError::LineTooLong {
                line,
                max: MAX_LINE_BYTES,
            });
        }
        buf.extend_from_slice(&chunk[..take]);
        reader.consume(take);
        consumed += take;
        if done {
            return Ok(consumed);
        }
    }
}

/// Skips a UTF-8 byte-order mark at the current position of `reader`; returns the bytes
/// skipped (0 or 3).
pub(crate) fn skip_bom<R: BufRead>(reader: &mut R) -> Result<usize, ReadError> {
    let mut seen = 0;
    // The mark may straddle two buffer fills; compare byte by byte.
    while seen < BOM.len() {
        let chunk = reader.fill_buf()?;
        if chunk.is_empty() {
            break;
        }
        let n = (BOM.len() - seen).min(chunk.len());
        if chunk[..n] != BOM[seen..seen + n] {
            if seen > 0 {
                // A partial mark followed by other bytes: not a mark. Its bytes are gone from
                // the reader, so say so instead of silently dropping them.
                return Err(ReadError::Syntax {
                    line: 1,
                    message: "the data starts with an incomplete UTF-8 byte-order mark".into(),
                });
            }
            return Ok(0);
        }
        reader.consume(n);
        seen += n;
    }
    if seen > 0 && seen < BOM.len() {
        return Err(ReadError::Syntax {
            line: 1,
            message: "the data starts with an incomplete UTF-8 byte-order mark".into(),
        });
    }
    Ok(seen)
}

/// Capacity to reserve for `count` records of at least `min_bytes` each, given the number of
/// bytes that may remain (if known). Never more than the remaining bytes could hold.
pub(crate) fn capped_capacity(count: u64, min_bytes: u64, remaining: Option<u64>) -> usize {
    let cap = match remaining {
        Some(r) => r / min_bytes.max(1),
        None => BLIND_CAPACITY as u64,
    };
    usize::try_from(count.min(cap)).unwrap_or(BLIND_CAPACITY)
}

/// Reads a `BufRead` line by line, counting lines (1-based) and bytes.
#[derive(Debug)]
pub(crate) struct LineReader<R> {
    reader: R,
    buf: Vec<u8>,
    line: usize,
    consumed: u64,
    /// Whether the start of the data was checked for a byte-order mark.
    started: bool,
}

impl<R: BufRead> LineReader<R> {
    pub(crate) fn new(reader: R) -> Self {
        Self {
            reader,
            buf: Vec::new(),
            line: 0,
            consumed: 0,
            started: false,
        }
    }

    /// Number of the line last returned (0 before the first).
    pub(crate) fn line(&self) -> usize {
        self.line
    }

    /// Bytes consumed so far.
    pub(crate) fn consumed(&self) -> u64 {
        self.consumed
    }

    /// The next raw line without its `\n` / `\r\n` and its 1-based number, or `None` at the
    /// end of the data. A byte-order mark before the first line is skipped.
    ///
    /// # Errors
    /// [`ReadError::LineTooLong`] for a line beyond [`MAX_LINE_BYTES`], [`ReadError::Io`].
    pub(crate) fn next_line(&mut self) -> Result<Option<(usize, &[u8])>, ReadError> {
        if !self.started {
            self.started = true;
            self.consumed += skip_bom(&mut self.reader)? as u64;
        }
        self.buf.clear();
        let n = read_bounded_line(&mut self.reader, &mut self.buf, self.line + 1)?;
        if n == 0 {
            return Ok(None);
        }
        self.line += 1;
        self.consumed += n as u64;
        let mut end = self.buf.len();
        while end > 0 && (self.buf[end - 1] == b'\n' || self.buf[end - 1] == b'\r') {
            end -= 1;
        }
        Ok(Some((self.line, &self.buf[..end])))
    }

    /// The next line that has a token once everything from `comment` on is removed, or `None`
    /// at the end of the data; with its 1-based number.
    pub(crate) fn next_data_line(
        &mut self,
        comment: u8,
    ) -> Result<Option<(usize, &[u8])>, ReadError> {
        loop {
            // Two-step borrow: find the content range first, then return a slice of it.
            let range = match self.next_line()? {
                None => return Ok(None),
                Some((_, l)) => {
                    let end = l.iter().position(|&b| b == comment).unwrap_or(l.len());
                    let l = &l[..end];
                    l.iter().any(|b| !b.is_ascii_whitespace()).then_some(end)
                }
            };
            if let Some(end) = range {
                return Ok(Some((self.line, &self.buf[..end])));
            }
        }
    }

    /// Gives back the underlying reader (positioned just after the last line read).
    pub(crate) fn into_inner(self) -> R {
        self.reader
    }
}

/// Whitespace-separated tokens of one line.
#[derive(Debug, Clone)]
pub(crate) struct Tokens<'a> {
    rest: &'a [u8],
}

impl<'a> Tokens<'a> {
    pub(crate) fn new(line: &'a [u8]) -> Self {
        Self { rest: line }
    }

    /// What is left of the line (for statements whose argument may hold spaces, such as a
    /// material name).
    pub(crate) fn rest(&self) -> &'a [u8] {
        self.rest
    }
}

impl<'a> Iterator for Tokens<'a> {
    type Item = &'a [u8];

    fn next(&mut self) -> Option<&'a [u8]> {
        let start = self.rest.iter().position(|b| !b.is_ascii_whitespace())?;
        let rest = &self.rest[start..];
        let len = rest
            .iter()
            .position(|b| b.is_ascii_whitespace())
            .unwrap_or(rest.len());
        self.rest = &rest[len..];
        Some(&rest[..len])
    }
}

/// A token for an error message: lossy UTF-8, shortened to 40 characters.
pub(crate) fn show(token: &[u8]) -> String {
    let s = String::from_utf8_lossy(token);
    if s.chars().count() > 40 {
        let short: String = s.chars().take(40).collect();
        format!("{short}...")
    } else {
        s.into_owned()
    }
}

/// Parses a decimal number token (`f64` accepts `nan`/`inf`; callers check finiteness).
pub(crate) fn parse_f64(token: &[u8], line: usize, what: &str) -> Result<f64, ReadError> {
    std::str::from_utf8(token)
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .ok_or_else(|| ReadError::Syntax {
            line,
            message: format!("expected a number for {what}, found {:?}", show(token)),
        })
}

/// Parses an integer token (optional sign, ASCII digits); index parsing dominates OFF and PLY
/// reading, hence the byte loop instead of `str::parse`.
pub(crate) fn parse_i64(token: &[u8], line: usize, what: &str) -> Result<i64, ReadError> {
    let (negative, digits) = match token {
        [b'-', rest @ ..] => (true, rest),
        [b'+', rest @ ..] => (false, rest),
        _ => (false, token),
    };
    let mut value: i64 = 0;
    let mut ok = !digits.is_empty();
    for &d in digits {
        if !d.is_ascii_digit() {
            ok = false;
            break;
        }
        // Accumulate negatively so that i64::MIN parses too.
        match value
            .checked_mul(10)
            .and_then(|v| v.checked_sub(i64::from(d - b'0')))
        {
            Some(v) => value = v,
            None => {
                ok = false;
                break;
            }
        }
    }
    let value = if negative {
        Some(value)
    } else {
        value.checked_neg()
    };
    match value {
        Some(v) if ok => Ok(v),
        _ => Err(ReadError::Syntax {
            line,
            message: format!("expected an integer for {what}, found {:?}", show(token)),
        }),
    }
}

/// Parses a non-negative count token.
pub(crate) fn parse_count(token: &[u8], line: usize, what: &str) -> Result<u64, ReadError> {
    std::str::from_utf8(token)
        .ok()
        .and_then(|s| s.parse::<u64>().ok())
        .ok_or_else(|| ReadError::Header {
            line,
            message: format!(
                "expected a non-negative count of {what}, found {:?}",
                show(token)
            ),
        })
}

/// Appends the fan triangulation (v0, vi, vi+1) of a polygon with at least three corners.
pub(crate) fn push_fan(polygon: &[u32], triangles: &mut Vec<[u32; 3]>) {
    for w in 1..polygon.len().saturating_sub(1) {
        triangles.push([polygon[0], polygon[w], polygon[w + 1]]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_lines_skip_comments_and_blanks_and_count_lines() {
        let text = b"# c\n\n  \r\nOFF # x\r\n1 2 3\n";
        let mut r = LineReader::new(&text[..]);
        assert_eq!(r.next_data_line(b'#').unwrap(), Some((4, &b"OFF "[..])));
        assert_eq!(r.next_data_line(b'#').unwrap(), Some((5, &b"1 2 3"[..])));
        assert_eq!(r.line(), 5);
        assert_eq!(r.next_data_line(b'#').unwrap(), None);
        assert_eq!(r.consumed(), text.len() as u64);
    }

    #[test]
    fn tokens_split_on_any_whitespace() {
        let t: Vec<&[u8]> = Tokens::new(b" a\tbb  c ").collect();
        assert_eq!(t, vec![&b"a"[..], b"bb", b"c"]);
        assert_eq!(Tokens::new(b"   ").next(), None);
    }

    #[test]
    fn integers_parse_like_str_parse() {
        for t in [
            "0",
            "-0",
            "+7",
            "-12",
            "9223372036854775807",
            "-9223372036854775808",
        ] {
            assert_eq!(
                parse_i64(t.as_bytes(), 1, "x").unwrap(),
                t.parse::<i64>().unwrap()
            );
        }
        for t in [
            "",
            "-",
            "+",
            "1.5",
            "1e3",
            "9223372036854775808",
            "--1",
            "0x10",
            "１",
        ] {
            assert!(parse_i64(t.as_bytes(), 1, "x").is_err(), "{t}");
        }
    }

    #[test]
    fn fan_of_a_pentagon() {
        let mut t = Vec::new();
        push_fan(&[0, 1, 2, 3, 4], &mut t);
        assert_eq!(t, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
    }

    #[test]
    fn capacity_is_capped_by_remaining_bytes() {
        assert_eq!(capped_capacity(2_000_000_000, 6, Some(60)), 10);
        assert_eq!(capped_capacity(2_000_000_000, 6, None), BLIND_CAPACITY);
        assert_eq!(capped_capacity(5, 6, None), 5);
    }
}
