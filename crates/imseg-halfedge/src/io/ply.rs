//! PLY reader: ASCII and binary little/big endian, streaming, hand-written.
//!
//! Reference: Greg Turk, "The PLY Polygon File Format" (1994), and the `tristrips` element of
//! the Georgia Tech Large Models Archive files (Igea). What is read:
//! - `vertex`: the scalar properties `x`, `y`, `z` (any numeric type, in any position among the
//!   other properties); every other property, scalar or list, is skipped.
//! - `face`: the list property `vertex_indices` (or `vertex_index`), count type any integer,
//!   index type any integer; polygons fan-triangulated; other face properties skipped.
//! - `tristrips`: the integer list `vertex_indices`, strips separated by `-1`; triangle `k` of a
//!   strip is `(s[k], s[k+1], s[k+2])` for even `k` and `(s[k+1], s[k], s[k+2])` for odd `k`, and
//!   triangles with a repeated vertex (the strip's parity-fixing degenerates) are dropped.
//! - every other element (edges, materials, ...) is skipped record by record.
//!
//! Why hand-written: one pass with no per-element maps, precise errors (line for ASCII, byte
//! offset for binary), and header counts checked against the bytes left before anything is
//! allocated. A wrong declared endianness shows up as out-of-range indices, bad list counts,
//! non-finite coordinates or truncation, never as a panic.

use std::io::{self, BufRead, Read};

use super::ReadError;
use super::text::{LineReader, Tokens, capped_capacity, push_fan, read_bounded_line, show};
use crate::TriangleSoup;

/// Scalar property types of PLY, with both the old and the sized names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &[u8]) -> Option<Self> {
        Some(match name {
            b"char" | b"int8" => Self::I8,
            b"uchar" | b"uint8" => Self::U8,
            b"short" | b"int16" => Self::I16,
            b"ushort" | b"uint16" => Self::U16,
            b"int" | b"int32" => Self::I32,
            b"uint" | b"uint32" => Self::U32,
            b"float" | b"float32" => Self::F32,
            b"double" | b"float64" => Self::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::F64 => 8,
        }
    }

    fn is_integer(self) -> bool {
        !matches!(self, Self::F32 | Self::F64)
    }

    /// Decodes `b` (exactly `self.size()` bytes) as a number.
    fn decode_f64(self, b: &[u8], big: bool) -> f64 {
        match self {
            Self::F32 => f64::from(f32::from_bits(self.decode_bits(b, big) as u32)),
            Self::F64 => f64::from_bits(self.decode_bits(b, big)),
            _ => self.decode_i64(b, big) as f64,
        }
    }

    /// Decodes `b` as an integer (floats truncate; callers only use integer types here).
    fn decode_i64(self, b: &[u8], big: bool) -> i64 {
        let bits = self.decode_bits(b, big);
        match self {
            Self::I8 => i64::from(bits as u8 as i8),
            Self::U8 => i64::from(bits as u8),
            Self::I16 => i64::from(bits as u16 as i16),
            Self::U16 => i64::from(bits as u16),
            Self::I32 => i64::from(bits as u32 as i32),
            Self::U32 => i64::from(bits as u32),
            Self::F32 | Self::F64 => self.decode_f64(b, big) as i64,
        }
    }

    /// The raw bits, in native order, of a value stored in the file's order.
    fn decode_bits(self, b: &[u8], big: bool) -> u64 {
        let mut v = 0u64;
        if big {
            for &byte in b {
                v = (v << 8) | u64::from(byte);
            }
        } else {
            for &byte in b.iter().rev() {
                v = (v << 8) | u64::from(byte);
            }
        }
        v
    }
}

#[derive(Clone, Debug)]
enum Property {
    Scalar {
        name: Vec<u8>,
        ty: Scalar,
    },
    List {
        name: Vec<u8>,
        count: Scalar,
        item: Scalar,
    },
}

impl Property {
    fn name(&self) -> &[u8] {
        match self {
            Self::Scalar { name, .. } | Self::List { name, .. } => name,
        }
    }

    /// Bytes of the property in a binary record, lists counted as empty.
    fn min_binary_bytes(&self) -> u64 {
        match self {
            Self::Scalar { ty, .. } => ty.size() as u64,
            Self::List { count, .. } => count.size() as u64,
        }
    }
}

/// What the reader does with an element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    /// Positions from the scalar properties at these indices.
    Vertex([usize; 3]),
    /// Polygons from the list property at this index.
    Face(usize),
    /// Triangle strips from the list property at this index.
    Strips(usize),
    Skip,
}

#[derive(Debug)]
struct Element {
    name: String,
    count: u64,
    props: Vec<Property>,
    role: Role,
}

impl Element {
    /// Plural used in truncation messages.
    fn what(&self) -> String {
        match self.role {
            Role::Vertex(_) => "vertices".into(),
            Role::Face(_) => "faces".into(),
            _ => format!("{} records", self.name),
        }
    }

    /// Fixed record size in binary if every property is scalar.
    fn fixed_stride(&self) -> Option<usize> {
        self.props
            .iter()
            .map(|p| match p {
                Property::Scalar { ty, .. } => Some(ty.size()),
                Property::List { .. } => None,
            })
            .sum()
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Encoding {
    Ascii,
    Binary { big: bool },
}

#[derive(Debug)]
struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    n_vertices: u64,
}

/// Reads a PLY mesh (ASCII or binary) from any buffered reader.
///
/// Returns the `vertex` element's positions in file order and the triangles of the `face`
/// element (fan-triangulated, in file order) followed by those decoded from a `tristrips`
/// element.
///
/// # Errors
/// [`ReadError::Header`] for a malformed header (no `ply` magic, unknown format or type, a
/// vertex element without `x y z`, a face element without an index list),
/// [`ReadError::Truncated`] (with the byte offset for binary), [`ReadError::Syntax`] (ASCII,
/// with line), [`ReadError::Binary`] (a negative list count), [`ReadError::BadFace`],
/// [`ReadError::IndexOutOfRange`], [`ReadError::NonFinite`], and
/// [`ReadError::CountTooLarge`] for vertex or face counts beyond `u32`.
pub fn read_ply<R: BufRead>(reader: R) -> Result<TriangleSoup, ReadError> {
    read_ply_sized(reader, None).map(|(soup, _)| soup)
}

/// [`read_ply`] knowing that the input holds `size` bytes, so lying counts fail before reading;
/// with the number of faces before triangulation (a strip counts its triangles).
pub(crate) fn read_ply_sized<R: BufRead>(
    reader: R,
    size: Option<u64>,
) -> Result<(TriangleSoup, usize), ReadError> {
    let mut lines = LineReader::new(reader);
    let header = read_header(&mut lines)?;
    let offset = lines.consumed();
    let header_lines = lines.line();
    let remaining = size.map(|s| s.saturating_sub(offset));
    if let Some(remaining) = remaining {
        check_sizes(&header, remaining)?;
    }
    let mut out = Builder::new(&header, remaining);
    match header.encoding {
        Encoding::Ascii => {
            let mut tokens = AsciiTokens {
                reader: lines.into_inner(),
                buf: Vec::new(),
                pos: 0,
                line: header_lines,
            };
            for el in &header.elements {
                read_ascii_element(&mut tokens, el, &mut out)?;
            }
        }
        Encoding::Binary { big } => {
            let mut bin = Binary {
                reader: lines.into_inner(),
                offset,
                big,
            };
            for el in &header.elements {
                read_binary_element(&mut bin, el, &mut out)?;
            }
        }
    }
    Ok(out.finish())
}

/// Parses the header up to and including `end_header`.
fn read_header<R: BufRead>(lines: &mut LineReader<R>) -> Result<Header, ReadError> {
    // A header this long is not a PLY header; stop before reading a whole binary file as text.
    const MAX_HEADER_BYTES: u64 = 1 << 20;
    let bad = |line: usize, message: String| ReadError::Header { line, message };
    match lines.next_line()? {
        Some((_, b"ply")) => {}
        Some((line, text)) => {
            return Err(bad(
                line,
                format!("expected \"ply\", found {:?}", show(text)),
            ));
        }
        None => return Err(bad(1, "empty file (expected \"ply\")".into())),
    }
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        if lines.consumed() > MAX_HEADER_BYTES {
            return Err(bad(lines.line(), "no end_header in the first 1 MiB".into()));
        }
        let Some((line, text)) = lines.next_line()? else {
            return Err(bad(lines.line(), "file ends before end_header".into()));
        };
        let mut t = Tokens::new(text);
        match t.next() {
            None | Some(b"comment" | b"obj_info") => {}
            Some(b"format") => {
                encoding = Some(match (t.next(), t.next()) {
                    (Some(b"ascii"), Some(b"1.0")) => Encoding::Ascii,
                    (Some(b"binary_little_endian"), Some(b"1.0")) => {
                        Encoding::Binary { big: false }
                    }
                    (Some(b"binary_big_endian"), Some(b"1.0")) => Encoding::Binary { big: true },
                    _ => return Err(bad(line, format!("unknown format line {:?}", show(text)))),
                });
            }
            Some(b"element") => {
                let (Some(name), Some(count), None) = (t.next(), t.next(), t.next()) else {
                    return Err(bad(line, "expected \"element <name> <count>\"".into()));
                };
                let count = std::str::from_utf8(count)
                    .ok()
                    .and_then(|c| c.parse::<u64>().ok())
                    .ok_or_else(|| bad(line, format!("bad element count {:?}", show(count))))?;
                elements.push(Element {
                    name: String::from_utf8_lossy(name).into_owned(),
                    count,
                    props: Vec::new(),
                    role: Role::Skip,
                });
            }
            Some(b"property") => {
                let Some(el) = elements.last_mut() else {
                    return Err(bad(line, "property before any element".into()));
                };
                let scalar = |t: Option<&[u8]>| {
                    let t = t.unwrap_or_default();
                    Scalar::parse(t).ok_or_else(|| bad(line, format!("unknown type {:?}", show(t))))
                };
                let prop = match t.next() {
                    Some(b"list") => {
                        let count = scalar(t.next())?;
                        let item = scalar(t.next())?;
                        if !count.is_integer() {
                            return Err(bad(line, "list count type must be an integer".into()));
                        }
                        Property::List {
                            count,
                            item,
                            name: t.next().unwrap_or_default().to_vec(),
                        }
                    }
                    ty => Property::Scalar {
                        ty: scalar(ty)?,
                        name: t.next().unwrap_or_default().to_vec(),
                    },
                };
                if prop.name().is_empty() || t.next().is_some() {
                    return Err(bad(
                        line,
                        format!("malformed property line {:?}", show(text)),
                    ));
                }
                el.props.push(prop);
            }
            Some(b"end_header") => break,
            Some(other) => {
                return Err(bad(
                    line,
                    format!("unknown header keyword {:?}", show(other)),
                ));
            }
        }
    }
    let end_line = lines.line();
    let encoding = encoding.ok_or_else(|| bad(end_line, "no format line".into()))?;
    let mut n_vertices = None;
    for el in &mut elements {
        el.role = role_of(el).map_err(|m| bad(end_line, m))?;
        if matches!(el.role, Role::Vertex(_)) {
            if n_vertices.is_some() {
                return Err(bad(end_line, "more than one vertex element".into()));
            }
            n_vertices = Some(el.count);
        }
        let limit = u64::from(u32::MAX);
        if el.role != Role::Skip && el.count > limit {
            return Err(ReadError::CountTooLarge {
                what: el.what(),
                count: el.count,
                max: limit,
            });
        }
    }
    Ok(Header {
        encoding,
        elements,
        n_vertices: n_vertices.unwrap_or(0),
    })
}

/// Decides what to read from an element; errors name what is missing.
fn role_of(el: &Element) -> Result<Role, String> {
    let find_list = || {
        el.props.iter().position(|p| {
            matches!(p, Property::List { item, .. } if item.is_integer())
                && matches!(p.name(), b"vertex_indices" | b"vertex_index")
        })
    };
    match el.name.as_str() {
        "vertex" => {
            let mut xyz = [usize::MAX; 3];
            for (axis, name) in [&b"x"[..], b"y", b"z"].into_iter().enumerate() {
                xyz[axis] = el
                    .props
                    .iter()
                    .position(|p| matches!(p, Property::Scalar { .. }) && p.name() == name)
                    .ok_or_else(|| {
                        format!(
                            "vertex element has no scalar property {}",
                            String::from_utf8_lossy(name)
                        )
                    })?;
            }
            Ok(Role::Vertex(xyz))
        }
        "face" => find_list()
            .map(Role::Face)
            .ok_or_else(|| "face element has no integer list property vertex_indices".to_string()),
        "tristrips" => find_list().map(Role::Strips).ok_or_else(|| {
            "tristrips element has no integer list property vertex_indices".to_string()
        }),
        _ => Ok(Role::Skip),
    }
}

/// Rejects element counts whose smallest possible encoding exceeds the remaining bytes.
fn check_sizes(header: &Header, remaining: u64) -> Result<(), ReadError> {
    let mut used: u128 = 0;
    for el in &header.elements {
        let per_record: u64 = match header.encoding {
            Encoding::Binary { .. } => el.props.iter().map(Property::min_binary_bytes).sum(),
            // "0" plus a separator per property, except that the last one may end the file.
            Encoding::Ascii => 2 * el.props.len() as u64,
        };
        if per_record == 0 {
            continue;
        }
        let left = u128::from(remaining).saturating_sub(used) + 1;
        let need = u128::from(el.count) * u128::from(per_record);
        if need > left {
            return Err(ReadError::CountTooLarge {
                what: el.what(),
                count: el.count,
                max: (left / u128::from(per_record)) as u64,
            });
        }
        used += need;
    }
    Ok(())
}

/// Collects positions and triangles and checks every value as it arrives.
#[derive(Debug)]
struct Builder {
    n_vertices: u64,
    positions: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
    polygon: Vec<u32>,
    /// Face records finished, and the triangles they gave (the rest came from strips).
    faces: usize,
    face_triangles: usize,
}

impl Builder {
    fn new(header: &Header, remaining: Option<u64>) -> Self {
        let faces: u64 = header
            .elements
            .iter()
            .filter(|e| matches!(e.role, Role::Face(_)))
            .map(|e| e.count)
            .sum();
        Self {
            n_vertices: header.n_vertices,
            positions: Vec::with_capacity(capped_capacity(header.n_vertices, 6, remaining)),
            triangles: Vec::with_capacity(capped_capacity(faces, 4, remaining)),
            polygon: Vec::new(),
            faces: 0,
            face_triangles: 0,
        }
    }

    fn vertex(&mut self, p: [f64; 3], line: Option<usize>) -> Result<(), ReadError> {
        if !p.iter().all(|c| c.is_finite()) {
            return Err(ReadError::NonFinite {
                vertex: self.positions.len(),
                line,
            });
        }
        self.positions.push(p);
        Ok(())
    }

    /// Checks one index of face (or strip record) `face`.
    fn index(&self, face: u64, index: i64, line: Option<usize>) -> Result<u32, ReadError> {
        if index < 0 || index as u64 >= self.n_vertices {
            return Err(ReadError::IndexOutOfRange {
                face: face as usize,
                index,
                n_vertices: self.n_vertices as usize,
                line,
            });
        }
        Ok(index as u32)
    }

    /// Triangulates the polygon collected in `self.polygon`.
    fn finish_face(&mut self, face: u64, line: Option<usize>) -> Result<(), ReadError> {
        if self.polygon.len() < 3 {
            return Err(ReadError::BadFace {
                face: face as usize,
                arity: self.polygon.len(),
                line,
            });
        }
        push_fan(&self.polygon, &mut self.triangles);
        self.faces += 1;
        self.face_triangles += self.polygon.len() - 2;
        Ok(())
    }

    fn finish(self) -> (TriangleSoup, usize) {
        let faces = self.faces + (self.triangles.len() - self.face_triangles);
        (TriangleSoup::new(self.positions, self.triangles), faces)
    }
}

/// Decodes triangle strips item by item; the state survives across list items.
#[derive(Debug, Default)]
struct Strip {
    /// The last two vertices of the current strip.
    prev: [Option<u32>; 2],
    /// Triangle number within the strip (including dropped degenerate ones) for the parity.
    k: usize,
}

impl Strip {
    fn push(&mut self, v: Option<u32>, triangles: &mut Vec<[u32; 3]>) {
        let Some(c) = v else {
            *self = Self::default();
            return;
        };
        if let [Some(a), Some(b)] = self.prev {
            let t = if self.k % 2 == 0 {
                [a, b, c]
            } else {
                [b, a, c]
            };
            if a != b && b != c && a != c {
                triangles.push(t);
            }
            self.k += 1;
        }
        self.prev = [self.prev[1], Some(c)];
    }
}

/// Binary data source that tracks its byte offset.
#[derive(Debug)]
struct Binary<R> {
    reader: R,
    offset: u64,
    big: bool,
}

impl<R: BufRead> Binary<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<()> {
        self.reader.read_exact(buf)?;
        self.offset += buf.len() as u64;
        Ok(())
    }

    /// Reads one scalar of type `ty` as an integer.
    fn int(&mut self, ty: Scalar) -> io::Result<i64> {
        let mut b = [0u8; 8];
        let b = &mut b[..ty.size()];
        self.read(b)?;
        Ok(ty.decode_i64(b, self.big))
    }

    /// Skips `n` bytes; returns how many were actually there.
    fn skip(&mut self, n: u64) -> io::Result<u64> {
        let skipped = io::copy(&mut (&mut self.reader).take(n), &mut io::sink())?;
        self.offset += skipped;
        Ok(skipped)
    }
}

fn read_binary_element<R: BufRead>(
    bin: &mut Binary<R>,
    el: &Element,
    out: &mut Builder,
) -> Result<(), ReadError> {
    if el.props.is_empty() {
        return Ok(());
    }
    let mut index = 0u64;
    let truncated = |e: io::Error, found: u64, offset: u64| {
        if e.kind() == io::ErrorKind::UnexpectedEof {
            ReadError::Truncated {
                what: el.what(),
                expected: el.count,
                found,
                offset: Some(offset),
            }
        } else {
            ReadError::Io { error: e }
        }
    };
    match (el.role, el.fixed_stride()) {
        (Role::Skip, Some(stride)) => {
            // Whole element at once; the product cannot overflow once capped at u64::MAX.
            let bytes = el.count.saturating_mul(stride as u64);
            let skipped = bin.skip(bytes).map_err(|e| truncated(e, 0, bin.offset))?;
            if skipped < bytes {
                return Err(truncated(
                    io::ErrorKind::UnexpectedEof.into(),
                    skipped / stride as u64,
                    bin.offset,
                ));
            }
        }
        (Role::Vertex(xyz), Some(stride)) => {
            let mut at = [0usize; 3];
            let mut types = [Scalar::F32; 3];
            for axis in 0..3 {
                let before: usize = el.props[..xyz[axis]]
                    .iter()
                    .map(|p| p.min_binary_bytes() as usize)
                    .sum();
                at[axis] = before;
                if let Property::Scalar { ty, .. } = el.props[xyz[axis]] {
                    types[axis] = ty;
                }
            }
            let mut record = vec![0u8; stride];
            for v in 0..el.count {
                bin.read(&mut record)
                    .map_err(|e| truncated(e, v, bin.offset))?;
                let p = [0, 1, 2]
                    .map(|a| types[a].decode_f64(&record[at[a]..at[a] + types[a].size()], bin.big));
                out.vertex(p, None)?;
            }
        }
        _ => {
            let mut strip = Strip::default();
            let mut p = [0.0f64; 3];
            let mut scratch = [0u8; 8];
            while index < el.count {
                let record_start = bin.offset;
                out.polygon.clear();
                for (pi, prop) in el.props.iter().enumerate() {
                    match *prop {
                        Property::Scalar { ty, .. } => {
                            let b = &mut scratch[..ty.size()];
                            bin.read(b).map_err(|e| truncated(e, index, bin.offset))?;
                            if let Role::Vertex(xyz) = el.role {
                                if let Some(axis) = xyz.iter().position(|&x| x == pi) {
                                    p[axis] = ty.decode_f64(b, bin.big);
                                }
                            }
                        }
                        Property::List { count, item, .. } => {
                            let n = bin
                                .int(count)
                                .map_err(|e| truncated(e, index, bin.offset))?;
                            if n < 0 {
                                return Err(ReadError::Binary {
                                    element: el.name.clone(),
                                    index,
                                    offset: record_start,
                                    message: format!("negative list count {n}"),
                                });
                            }
                            let n = n as u64;
                            let target =
                                matches!(el.role, Role::Face(i) | Role::Strips(i) if i == pi);
                            if !target {
                                let bytes = n * item.size() as u64;
                                if bin
                                    .skip(bytes)
                                    .map_err(|e| truncated(e, index, bin.offset))?
                                    < bytes
                                {
                                    return Err(truncated(
                                        io::ErrorKind::UnexpectedEof.into(),
                                        index,
                                        bin.offset,
                                    ));
                                }
                                continue;
                            }
                            for _ in 0..n {
                                let v =
                                    bin.int(item).map_err(|e| truncated(e, index, bin.offset))?;
                                if matches!(el.role, Role::Strips(_)) {
                                    let v = if v == -1 {
                                        None
                                    } else {
                                        Some(out.index(index, v, None)?)
                                    };
                                    strip.push(v, &mut out.triangles);
                                } else {
                                    let v = out.index(index, v, None)?;
                                    out.polygon.push(v);
                                }
                            }
                        }
                    }
                }
                match el.role {
                    Role::Vertex(_) => out.vertex(p, None)?,
                    Role::Face(_) => out.finish_face(index, None)?,
                    // A strip ends with its record even without a trailing -1.
                    Role::Strips(_) => strip = Strip::default(),
                    Role::Skip => {}
                }
                index += 1;
            }
        }
    }
    Ok(())
}

/// ASCII PLY body as a stream of whitespace-separated tokens with line numbers.
#[derive(Debug)]
struct AsciiTokens<R> {
    reader: R,
    buf: Vec<u8>,
    pos: usize,
    line: usize,
}

impl<R: BufRead> AsciiTokens<R> {
    /// The next token and its line, or `None` at the end of the data.
    fn next(&mut self) -> Result<Option<(usize, &[u8])>, ReadError> {
        loop {
            let rest = &self.buf[self.pos..];
            if let Some(start) = rest.iter().position(|b| !b.is_ascii_whitespace()) {
                let len = rest[start..]
                    .iter()
                    .position(|b| b.is_ascii_whitespace())
                    .unwrap_or(rest.len() - start);
                let begin = self.pos + start;
                self.pos = begin + len;
                return Ok(Some((self.line, &self.buf[begin..begin + len])));
            }
            self.buf.clear();
            self.pos = 0;
            if read_bounded_line(&mut self.reader, &mut self.buf, self.line + 1)? == 0 {
                return Ok(None);
            }
            self.line += 1;
        }
    }
}

fn read_ascii_element<R: BufRead>(
    tokens: &mut AsciiTokens<R>,
    el: &Element,
    out: &mut Builder,
) -> Result<(), ReadError> {
    if el.props.is_empty() {
        return Ok(());
    }
    let truncated = |found: u64| ReadError::Truncated {
        what: el.what(),
        expected: el.count,
        found,
        offset: None,
    };
    let mut strip = Strip::default();
    for index in 0..el.count {
        out.polygon.clear();
        let mut p = [0.0f64; 3];
        let mut first_line = None;
        for (pi, prop) in el.props.iter().enumerate() {
            let Some((line, token)) = tokens.next()? else {
                return Err(truncated(index));
            };
            first_line.get_or_insert(line);
            match *prop {
                Property::Scalar { .. } => {
                    if let Role::Vertex(xyz) = el.role {
                        if let Some(axis) = xyz.iter().position(|&x| x == pi) {
                            p[axis] = super::text::parse_f64(token, line, "a vertex coordinate")?;
                        }
                    }
                }
                Property::List { .. } => {
                    let n = super::text::parse_i64(token, line, "a list count")?;
                    if n < 0 {
                        return Err(ReadError::Syntax {
                            line,
                            message: format!("negative list count {n} in {} {index}", el.name),
                        });
                    }
                    let target = matches!(el.role, Role::Face(i) | Role::Strips(i) if i == pi);
                    for _ in 0..n {
                        let Some((line, token)) = tokens.next()? else {
                            return Err(truncated(index));
                        };
                        if !target {
                            continue;
                        }
                        let v = super::text::parse_i64(token, line, "a vertex index")?;
                        if matches!(el.role, Role::Strips(_)) {
                            let v = if v == -1 {
                                None
                            } else {
                                Some(out.index(index, v, Some(line))?)
                            };
                            strip.push(v, &mut out.triangles);
                        } else {
                            let v = out.index(index, v, Some(line))?;
                            out.polygon.push(v);
                        }
                    }
                }
            }
        }
        match el.role {
            Role::Vertex(_) => out.vertex(p, first_line)?,
            Role::Face(_) => out.finish_face(index, first_line)?,
            Role::Strips(_) => strip = Strip::default(),
            Role::Skip => {}
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_decoding_both_orders() {
        assert_eq!(Scalar::I16.decode_i64(&[0xff, 0xfe], false), -257);
        assert_eq!(Scalar::I16.decode_i64(&[0xfe, 0xff], true), -257);
        assert_eq!(Scalar::U8.decode_i64(&[200], true), 200);
        assert_eq!(Scalar::I8.decode_i64(&[200], true), -56);
        assert_eq!(Scalar::F32.decode_f64(&1.5f32.to_le_bytes(), false), 1.5);
        assert_eq!(
            Scalar::F64.decode_f64(&(-2.25f64).to_be_bytes(), true),
            -2.25
        );
        assert_eq!(
            Scalar::U32.decode_i64(&u32::MAX.to_be_bytes(), true),
            i64::from(u32::MAX)
        );
    }

    #[test]
    fn strip_parity_and_degenerates() {
        let mut t = Vec::new();
        let mut s = Strip::default();
        for v in [0, 1, 2, 3, 3, 4, 5] {
            s.push(Some(v), &mut t);
        }
        // k=0 (0,1,2); k=1 (2,1,3); k=2 (2,3,3) dropped; k=3 (3,3,4) dropped; k=4 (3,4,5).
        assert_eq!(t, vec![[0, 1, 2], [2, 1, 3], [3, 4, 5]]);
        s.push(None, &mut t);
        for v in [6, 7, 8] {
            s.push(Some(v), &mut t);
        }
        assert_eq!(t.last(), Some(&[6, 7, 8]));
    }
}

/// Per-vertex colours, normals and texture coordinates of a PLY file (the `vertex`
/// element's `red green blue`, `nx ny nz`, and `s t`, `u v` or `texture_u texture_v`
/// properties), when present; see [`read_ply_attributes`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlyAttributes {
    /// `red green blue`, as bytes (other integer or float types converted to 0..=255).
    pub colors: Option<Vec<[u8; 3]>>,
    /// `nx ny nz`.
    pub normals: Option<Vec<[f64; 3]>>,
    /// `s t`, `u v` or `texture_u texture_v`.
    pub uvs: Option<Vec<[f64; 2]>>,
}

impl PlyAttributes {
    /// Whether the file has none of them.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.colors.is_none() && self.normals.is_none() && self.uvs.is_none()
    }
}

/// Reads the per-vertex attributes of a PLY file: a second pass over the same bytes as
/// [`read_ply`], one entry per vertex in file order. Only the element named `vertex` is read
/// (it must come first, as in every PLY writer's output; otherwise nothing is returned).
///
/// # Errors
/// As [`read_ply`] for the header and the vertex records.
pub fn read_ply_attributes<R: BufRead>(reader: R) -> Result<PlyAttributes, ReadError> {
    let mut lines = LineReader::new(reader);
    let header = read_header(&mut lines)?;
    let offset = lines.consumed();
    let header_lines = lines.line();
    let Some(el) = header.elements.first().filter(|e| e.name == "vertex") else {
        return Ok(PlyAttributes::default());
    };
    let find = |names: &[&str]| -> Option<Vec<usize>> {
        names
            .iter()
            .map(|n| {
                el.props
                    .iter()
                    .position(|p| matches!(p, Property::Scalar { .. }) && p.name() == n.as_bytes())
            })
            .collect()
    };
    let colors = find(&["red", "green", "blue"]);
    let normals = find(&["nx", "ny", "nz"]);
    let uvs = find(&["s", "t"])
        .or_else(|| find(&["u", "v"]))
        .or_else(|| find(&["texture_u", "texture_v"]));
    if colors.is_none() && normals.is_none() && uvs.is_none() {
        return Ok(PlyAttributes::default());
    }
    let n = usize::try_from(el.count).unwrap_or(usize::MAX);
    // Every scalar of every vertex, as f64, then picked apart.
    let mut values: Vec<f64> = Vec::with_capacity(n.min(1 << 16) * el.props.len());
    let n_props = el.props.len();
    let truncated = |found: u64, offset: Option<u64>| ReadError::Truncated {
        what: "vertices".into(),
        expected: el.count,
        found,
        offset,
    };
    match header.encoding {
        Encoding::Ascii => {
            let mut tokens = AsciiTokens {
                reader: lines.into_inner(),
                buf: Vec::new(),
                pos: 0,
                line: header_lines,
            };
            for v in 0..el.count {
                for _ in 0..n_props {
                    let Some((line, token)) = tokens.next()? else {
                        return Err(truncated(v, None));
                    };
                    values.push(super::text::parse_f64(token, line, "a vertex property")?);
                }
            }
        }
        Encoding::Binary { big } => {
            let Some(stride) = el.fixed_stride() else {
                return Ok(PlyAttributes::default()); // a list among vertex properties
            };
            let mut bin = Binary {
                reader: lines.into_inner(),
                offset,
                big,
            };
            let mut record = vec![0u8; stride];
            for v in 0..el.count {
                bin.read(&mut record).map_err(|e| {
                    if e.kind() == io::ErrorKind::UnexpectedEof {
                        truncated(v, Some(bin.offset))
                    } else {
                        ReadError::Io { error: e }
                    }
                })?;
                let mut at = 0;
                for p in &el.props {
                    if let Property::Scalar { ty, .. } = p {
                        values.push(ty.decode_f64(&record[at..at + ty.size()], big));
                        at += ty.size();
                    }
                }
            }
        }
    }
    let column = |i: usize| values.iter().skip(i).step_by(n_props).copied();
    let byte = |x: f64, ty: Scalar| -> u8 {
        let x = if ty.is_integer() { x } else { x * 255.0 };
        x.round().clamp(0.0, 255.0) as u8
    };
    let ty_of = |i: usize| match el.props[i] {
        Property::Scalar { ty, .. } => ty,
        Property::List { item, .. } => item,
    };
    Ok(PlyAttributes {
        colors: colors.map(|c| {
            let cols: Vec<Vec<f64>> = c.iter().map(|&i| column(i).collect()).collect();
            (0..cols[0].len())
                .map(|v| [0, 1, 2].map(|k| byte(cols[k][v], ty_of(c[k]))))
                .collect()
        }),
        normals: normals.map(|c| {
            let cols: Vec<Vec<f64>> = c.iter().map(|&i| column(i).collect()).collect();
            (0..cols[0].len())
                .map(|v| [cols[0][v], cols[1][v], cols[2][v]])
                .collect()
        }),
        uvs: uvs.map(|c| {
            let cols: Vec<Vec<f64>> = c.iter().map(|&i| column(i).collect()).collect();
            (0..cols[0].len())
                .map(|v| [cols[0][v], cols[1][v]])
                .collect()
        }),
    })
}
