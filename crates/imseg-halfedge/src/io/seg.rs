//! PSB `.seg` label files: one non-negative integer per line, line `i` is the label of face `i`.
//!
//! Reference: `README_seg.txt` of the Princeton Segmentation Benchmark (Chen et al. 2009).

use std::io::{BufRead, Write};

use super::ReadError;
use super::text::{LineReader, Tokens, show};

/// Reads one label per line. Surrounding whitespace and blank lines at the end are allowed;
/// a blank line followed by more labels is an error, because it would shift the face numbering.
///
/// # Errors
/// [`ReadError::Syntax`] (with the line) for a negative, non-numeric or out-of-`u32` label, two
/// values on one line, or a blank line inside the list; [`ReadError::Io`] from the reader.
pub fn read_seg<R: BufRead>(reader: R) -> Result<Vec<u32>, ReadError> {
    let mut r = LineReader::new(reader);
    let mut labels = Vec::new();
    let mut blank_at = None;
    while let Some((line, text)) = r.next_line()? {
        let mut tokens = Tokens::new(text);
        let Some(token) = tokens.next() else {
            blank_at.get_or_insert(line);
            continue;
        };
        if let Some(blank) = blank_at {
            return Err(ReadError::Syntax {
                line: blank,
                message: "blank line between labels".into(),
            });
        }
        let label = parse_label(token, line)?;
        if let Some(extra) = tokens.next() {
            return Err(ReadError::Syntax {
                line,
                message: format!("one label per line expected, found also {:?}", show(extra)),
            });
        }
        labels.push(label);
    }
    Ok(labels)
}

/// A label token: digits (an optional `+`) within `u32`.
fn parse_label(token: &[u8], line: usize) -> Result<u32, ReadError> {
    let digits = token.strip_prefix(b"+").unwrap_or(token);
    if digits.is_empty() || !digits.iter().all(u8::is_ascii_digit) {
        return Err(ReadError::Syntax {
            line,
            message: format!(
                "expected a non-negative integer label, found {:?}",
                show(token)
            ),
        });
    }
    std::str::from_utf8(digits)
        .ok()
        .and_then(|s| s.parse::<u32>().ok())
        .ok_or_else(|| ReadError::Syntax {
            line,
            message: format!(
                "label {} out of range (labels go up to {})",
                show(token),
                u32::MAX
            ),
        })
}

/// Writes one label per line.
///
/// # Errors
/// Whatever the writer reports.
pub fn write_seg<W: Write>(mut writer: W, labels: &[u32]) -> std::io::Result<()> {
    for l in labels {
        writeln!(writer, "{l}")?;
    }
    writer.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trailing_blank_lines_are_fine_inner_ones_are_not() {
        assert_eq!(
            read_seg("0\n1\r\n 2 \n\n\n".as_bytes()).unwrap(),
            vec![0, 1, 2]
        );
        let e = read_seg("0\n\n1\n".as_bytes()).unwrap_err();
        assert!(matches!(e, ReadError::Syntax { line: 2, .. }));
        let e = read_seg("0\n-1\n".as_bytes()).unwrap_err();
        assert!(matches!(e, ReadError::Syntax { line: 2, .. }));
        let e = read_seg("0\n4294967296\n".as_bytes()).unwrap_err();
        assert!(e.to_string().contains("out of range"), "{e}");
        assert_eq!(read_seg("4294967295\n".as_bytes()).unwrap(), vec![u32::MAX]);
    }
}
