//! The Wavefront OBJ reader (docs/language.md, "Scenes and the cross-check").
//!
//! Accepted: `v x y z [w]` and `v x y z r g b` (colours in 0..1), `vt u [v [w]]`, `vn`,
//! `f` with `v`, `v/vt`, `v//vn` or `v/vt/vn` corners (1-based or negative, relative
//! indices; corners of one face may mix forms), `s` smoothing groups, a `\` line
//! continuation, CRLF line ends, a UTF-8 byte-order mark, and any bytes that are not
//! UTF-8 in comments and names. `g` and `o` are read past; `usemtl` groups the faces into
//! parts, one per material, and `mtllib` names are returned: material files are never
//! opened here. `l`, `p` and free-form geometry are not drawn and are
//! reported as warnings.
//!
//! Faces become triangles by ear clipping (a convex face gives the fan from its first
//! corner). A corner without `vn` gets the angle-weighted average of the normals of every
//! face that shares its *position* and smoothing group, whatever their texture
//! coordinates, groups or objects, and faces the same way (a face more than 90° from the
//! sum so far starts a sum of its own: the twin faces of a double-sided shell never
//! cancel); under `s off` (or `s 0`) it gets its face's normal.
//! Before any `s` line, faces are smoothed together, as most exporters of scans expect.

use crate::MeshData;
use crate::normals::{unit_or_zero, weighted_corners};
use crate::text::{ReadFailure, SplitFailure, lossy};
use crate::triangulate::{P3, newell_normal, triangulate};
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::path::Path;

mod index;
mod smooth;

/// The largest OBJ file read (a million-triangle scan is about 60 MiB).
pub const MAX_FILE_BYTES: u64 = 512 << 20;
/// The most corners one face may have.
pub const MAX_FACE_CORNERS: usize = 4096;

/// The largest magnitude of a coordinate in a scene, a vertex's included: with it (and the
/// bounds on scale), every vector a shader normalizes has a length it accepts. The
/// checker bounds the scene's own positions by the same number.
pub const MAX_COORDINATE: f64 = 1e9;

/// A parsed OBJ file: its triangles and what was accepted but not drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjFile {
    /// The triangles, grouped by part: each part's indices are one range of
    /// `mesh.indices`.
    pub mesh: MeshData,
    /// Elements read past, in order of their first line.
    pub warnings: Vec<ObjWarning>,
    /// The faces of each material the file names with `usemtl` (and of none, for faces
    /// before any `usemtl`), in order of first use: one part when the file names none.
    pub parts: Vec<MeshPart>,
    /// Each `mtllib` statement: its line and the library names as written.
    pub mtllibs: Vec<(u32, String)>,
}

/// The faces of one material.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MeshPart {
    /// The `usemtl` name; `None` for faces before any `usemtl`.
    pub material: Option<String>,
    /// The line of its first `usemtl` (of its first face, without one).
    pub line: u32,
    /// Its triangles: this range of `mesh.indices`, three per triangle.
    pub indices: std::ops::Range<u32>,
}

/// The three kinds of indexed OBJ data.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Element {
    /// `v`.
    Position,
    /// `vt`.
    TextureCoordinate,
    /// `vn`.
    Normal,
}

impl Element {
    /// The statement that defines it.
    pub fn keyword(self) -> &'static str {
        match self {
            Element::Position => "v",
            Element::TextureCoordinate => "vt",
            Element::Normal => "vn",
        }
    }
}

/// Why an OBJ file was rejected, with the line (1-based) where that applies.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}{kind}", line.map(|l| format!("line {l}: ")).unwrap_or_default())]
pub struct ObjError {
    /// The line the problem is on; `None` for the file as a whole.
    pub line: Option<u32>,
    /// What is wrong.
    pub kind: ObjErrorKind,
}

/// What is wrong with an OBJ file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ObjErrorKind {
    /// The file could not be opened or read.
    #[error("cannot read the file: {0}")]
    Read(String),
    /// The file is over [`MAX_FILE_BYTES`] (or endless, like a device).
    #[error("the file is larger than {} MiB, the most phongc reads", MAX_FILE_BYTES >> 20)]
    TooLarge,
    /// A NUL byte: not a text file.
    #[error("a NUL byte: this is a binary file, not Wavefront OBJ text")]
    Binary,
    /// A statement longer than any a real file has (16 MiB).
    #[error("a statement longer than 16 MiB (a line without an end, or a binary file)")]
    StatementTooLong,
    /// A statement with the wrong number of values.
    #[error("`{keyword}` takes {expected}, found {found}")]
    WrongCount {
        /// The statement.
        keyword: &'static str,
        /// What it takes, in words.
        expected: &'static str,
        /// How many values were given.
        found: usize,
    },
    /// A value that is not a number.
    #[error("`{0}` is not a number")]
    NotANumber(String),
    /// `nan` or `inf` written out.
    #[error("`{0}` is not finite")]
    NonFinite(String),
    /// A number beyond f32, which the mesh is stored in.
    #[error("`{0}` is beyond the range of f32")]
    OutOfRange(String),
    /// A vertex coordinate beyond [`MAX_COORDINATE`] in magnitude.
    #[error("vertex coordinate `{0}` is beyond ±1e9, the bound on coordinates in a scene")]
    CoordinateOutOfRange(String),
    /// A vertex colour component outside 0..1.
    #[error("vertex colour component `{0}` is outside 0..1")]
    ColorOutOfRange(String),
    /// A face corner that is not `v`, `v/vt`, `v//vn` or `v/vt/vn`.
    #[error("`{0}` is not a face corner (v, v/vt, v//vn or v/vt/vn)")]
    BadCorner(String),
    /// Index 0, which OBJ does not have.
    #[error("{} index 0: OBJ indices start at 1 (or count back from -1)", .0.keyword())]
    ZeroIndex(Element),
    /// An index past the data defined.
    #[error("{} index {index} refers to none of the {count} `{}` lines", .element.keyword(), .element.keyword())]
    IndexOutOfRange {
        /// What it indexes.
        element: Element,
        /// The index as written.
        index: i64,
        /// How many there are (before the face, for a negative index; in the file, else).
        count: usize,
    },
    /// A face with fewer than 3 corners.
    #[error("a face needs 3 corners or more, found {0}")]
    TooFewCorners(usize),
    /// A face over [`MAX_FACE_CORNERS`].
    #[error("a face with {0} corners; phongc takes at most {MAX_FACE_CORNERS}")]
    TooManyCorners(usize),
    /// `s` with something other than a number or `off`.
    #[error("`s` takes a group number or `off`, found `{0}`")]
    BadSmoothingGroup(String),
    /// No `f` statement.
    #[error("the file holds no faces, so no triangles{}", if *lines + *points > 0 { format!(" (only {lines} line and {points} point elements, which are not drawn)") } else { String::new() })]
    NoFaces {
        /// `l` elements seen.
        lines: usize,
        /// `p` elements seen.
        points: usize,
    },
}

/// Something an OBJ file holds that is accepted but not drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjWarning {
    /// The first line it occurs on.
    pub line: u32,
    /// How many times it occurs.
    pub count: usize,
    /// What it is.
    pub kind: ObjWarningKind,
}

/// The kinds of elements read past.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ObjWarningKind {
    /// `l` polylines.
    Lines,
    /// `p` points.
    Points,
    /// Curves and surfaces (`vp`, `curv`, `surf`, …).
    FreeForm,
    /// A statement OBJ readers do not agree on, named as written.
    Unknown(String),
    /// A face corner names a `vt` or `vn` the file does not have: the corner goes
    /// without it (a computed normal; UV (0, 0)), as other readers do (docs/language.md,
    /// "Meshes from files").
    MissingData(Element),
    /// NUL bytes after the last line (ZBrush pads its OBJ files so): ignored.
    NulPadding,
}

impl std::fmt::Display for ObjWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let what = match &self.kind {
            ObjWarningKind::Lines => "`l` (polyline) elements are not drawn".to_string(),
            ObjWarningKind::Points => "`p` (point) elements are not drawn".to_string(),
            ObjWarningKind::FreeForm => "free-form curves and surfaces are not drawn".to_string(),
            ObjWarningKind::Unknown(k) => format!("unknown statement `{k}` ignored"),
            ObjWarningKind::MissingData(Element::Normal) => {
                "a face names a `vn` the file does not have; its normal is computed".to_string()
            }
            ObjWarningKind::MissingData(element) => format!(
                "a face names a `{}` the file does not have; the corner goes without it",
                element.keyword()
            ),
            ObjWarningKind::NulPadding => {
                "the file ends in NUL bytes after its last line (as ZBrush writes it); they are ignored".to_string()
            }
        };
        write!(f, "line {}: {what} ({} in the file)", self.line, self.count)
    }
}

/// Reads and parses the OBJ file at `path`. A binary or endless file (a device, a
/// pipe) is rejected as soon as its first NUL byte (but for NUL padding after the last
/// line) or its size limit is read.
pub fn read_obj(path: &Path) -> Result<ObjFile, ObjError> {
    let mut parsed = Parsed::new();
    let ending = crate::text::read_statements(path, MAX_FILE_BYTES, &mut |line, text| {
        parsed.statement(line, text)
    })
    .map_err(|failure| match failure {
        ReadFailure::Io(e) => ObjError {
            line: None,
            kind: ObjErrorKind::Read(e),
        },
        ReadFailure::TooLarge => ObjError {
            line: None,
            kind: ObjErrorKind::TooLarge,
        },
        ReadFailure::Split(split) => split_error(split),
    })?;
    parsed.ended(ending);
    parsed.finish()
}

/// The located error of a statement the splitter or the parser rejected.
fn split_error(failure: SplitFailure<ObjErrorKind>) -> ObjError {
    let (line, kind) = match failure {
        SplitFailure::Binary(line) => (line, ObjErrorKind::Binary),
        SplitFailure::TooLong(line) => (line, ObjErrorKind::StatementTooLong),
        SplitFailure::Statement(line, kind) => (line, kind),
    };
    ObjError {
        line: Some(line),
        kind,
    }
}

const NONE: u32 = u32::MAX;
/// A `vt` or `vn` index that refers before the file's first one: past every count, so the
/// end-of-file check drops it with a warning.
const MISSING: u32 = u32::MAX - 1;
/// The smoothing state of `s off`.
const FACETED: u32 = u32::MAX;

#[derive(Clone, Copy)]
struct Corner {
    position: u32,
    uv: u32,
    normal: u32,
}

struct Face {
    start: u32,
    len: u32,
    line: u32,
    /// A dense smoothing-group number, or [`FACETED`].
    smoothing: u32,
    /// Its index in `Parsed::parts`.
    part: u32,
}

#[derive(Default)]
struct Parsed {
    positions: Vec<[f32; 3]>,
    /// Empty when no vertex has a colour, else one per position.
    colors: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    normals: Vec<[f32; 3]>,
    corners: Vec<Corner>,
    faces: Vec<Face>,
    /// Smoothing-group numbers as written, to dense numbers in order of appearance.
    groups: HashMap<u64, u32>,
    smoothing: u32,
    warnings: Vec<ObjWarning>,
    /// Each part's material and first line, in order of first use.
    parts: Vec<(Option<String>, u32)>,
    /// The `usemtl` in force, and its line.
    material: Option<(String, u32)>,
    mtllibs: Vec<(u32, String)>,
    /// The first vertex: what the positions are relative to.
    origin: Option<[f64; 3]>,
}

/// Parses OBJ text (any bytes; see the module documentation for what is accepted).
pub fn parse_obj(bytes: &[u8]) -> Result<ObjFile, ObjError> {
    let mut parsed = Parsed::new();
    let ending =
        crate::text::split_statements(bytes, &mut |line, text| parsed.statement(line, text))
            .map_err(split_error)?;
    parsed.ended(ending);
    parsed.finish()
}

fn number(token: &[u8]) -> Result<f64, ObjErrorKind> {
    let text = std::str::from_utf8(token).map_err(|_| ObjErrorKind::NotANumber(lossy(token)))?;
    let value: f64 = text
        .parse()
        .map_err(|_| ObjErrorKind::NotANumber(text.to_string()))?;
    if value.is_nan() || (value.is_infinite() && !text.bytes().any(|b| b.is_ascii_digit())) {
        return Err(ObjErrorKind::NonFinite(text.to_string()));
    }
    if value.abs() > f64::from(f32::MAX) {
        return Err(ObjErrorKind::OutOfRange(text.to_string()));
    }
    Ok(value)
}

fn numbers<'t>(
    tokens: impl Iterator<Item = &'t [u8]>,
    out: &mut [f64; 8],
) -> Result<usize, ObjErrorKind> {
    let mut count = 0;
    for token in tokens {
        if count < out.len() {
            out[count] = number(token)?;
        }
        count += 1;
    }
    Ok(count)
}

/// Statements read past without a word: names, materials, and rendering attributes.
const SILENT: &[&[u8]] = &[
    b"g",
    b"o",
    b"maplib",
    b"usemap",
    b"lod",
    b"bevel",
    b"c_interp",
    b"d_interp",
    b"shadow_obj",
    b"trace_obj",
];
/// Free-form geometry statements.
const FREE_FORM: &[&[u8]] = &[
    b"vp", b"cstype", b"deg", b"bmat", b"step", b"curv", b"curv2", b"surf", b"parm", b"trim",
    b"hole", b"scrv", b"sp", b"end", b"con",
];

impl Parsed {
    fn new() -> Self {
        Parsed {
            groups: HashMap::from([(u64::MAX, 0)]),
            ..Parsed::default()
        }
    }

    fn statement(&mut self, line: u32, text: &[u8]) -> Result<(), ObjErrorKind> {
        let mut tokens = text
            .split(|b| b.is_ascii_whitespace())
            .filter(|t| !t.is_empty());
        let Some(keyword) = tokens.next() else {
            return Ok(());
        };
        let mut values = [0.0; 8];
        match keyword {
            b"v" => {
                let count = numbers(tokens, &mut values)?;
                for (c, text) in values[..3].iter().zip(text_tokens(text).skip(1)) {
                    if c.abs() > MAX_COORDINATE {
                        return Err(ObjErrorKind::CoordinateOutOfRange(lossy(text)));
                    }
                }
                // Relative to the first vertex, in f64, then rounded once.
                let origin = *self.origin.get_or_insert([values[0], values[1], values[2]]);
                let p = [0, 1, 2].map(|k| (values[k] - origin[k]) as f32);
                let color = match count {
                    3 | 4 => None,
                    6 => {
                        for (c, text) in values[3..6].iter().zip(text_tokens(text).skip(4)) {
                            if !(0.0..=1.0).contains(c) {
                                return Err(ObjErrorKind::ColorOutOfRange(lossy(text)));
                            }
                        }
                        Some([values[3], values[4], values[5]].map(|c| c as f32))
                    }
                    found => {
                        return Err(ObjErrorKind::WrongCount {
                            keyword: "v",
                            expected: "x y z [w] or x y z r g b",
                            found,
                        });
                    }
                };
                // Colours are stored from the first coloured vertex on; the ones before
                // it are white.
                if color.is_some() && self.colors.is_empty() {
                    self.colors.resize(self.positions.len(), [1.0; 3]);
                }
                if color.is_some() || !self.colors.is_empty() {
                    self.colors.push(color.unwrap_or([1.0; 3]));
                }
                self.positions.push(p);
            }
            b"vt" => match numbers(tokens, &mut values)? {
                1..=3 => self.uvs.push([values[0] as f32, 1.0 - values[1] as f32]),
                found => {
                    return Err(ObjErrorKind::WrongCount {
                        keyword: "vt",
                        expected: "u [v [w]]",
                        found,
                    });
                }
            },
            b"vn" => match numbers(tokens, &mut values)? {
                3 => self
                    .normals
                    .push([values[0], values[1], values[2]].map(|c| c as f32)),
                found => {
                    return Err(ObjErrorKind::WrongCount {
                        keyword: "vn",
                        expected: "x y z",
                        found,
                    });
                }
            },
            b"f" | b"fo" => self.face(line, tokens)?,
            b"s" => {
                let group = tokens.next().unwrap_or(b"off");
                self.smoothing = match group {
                    b"off" | b"0" => FACETED,
                    _ => {
                        let n: u64 = std::str::from_utf8(group)
                            .ok()
                            .and_then(|t| t.parse().ok())
                            .ok_or_else(|| ObjErrorKind::BadSmoothingGroup(lossy(group)))?;
                        let next = self.groups.len() as u32;
                        *self.groups.entry(n).or_insert(next)
                    }
                };
            }
            b"usemtl" => {
                let name = lossy(rest_of(text, b"usemtl")).trim().to_string();
                self.material = Some((name, line));
            }
            b"mtllib" => {
                let names = lossy(rest_of(text, b"mtllib")).trim().to_string();
                self.mtllibs.push((line, names));
            }
            b"l" => self.warn(line, ObjWarningKind::Lines),
            b"p" => self.warn(line, ObjWarningKind::Points),
            k if SILENT.contains(&k) => {}
            k if FREE_FORM.contains(&k) => self.warn(line, ObjWarningKind::FreeForm),
            k => self.warn(line, ObjWarningKind::Unknown(lossy(k))),
        }
        Ok(())
    }

    /// What the text's ending says: NUL padding after the last line is a warning.
    fn ended(&mut self, ending: crate::text::Ending) {
        if let Some(line) = ending.nul_padding {
            self.warn(line, ObjWarningKind::NulPadding);
        }
    }

    fn warn(&mut self, line: u32, kind: ObjWarningKind) {
        match self.warnings.iter_mut().find(|w| w.kind == kind) {
            Some(w) => w.count += 1,
            None => self.warnings.push(ObjWarning {
                line,
                count: 1,
                kind,
            }),
        }
    }

    fn face<'t>(
        &mut self,
        line: u32,
        mut tokens: impl Iterator<Item = &'t [u8]>,
    ) -> Result<(), ObjErrorKind> {
        let start = self.corners.len();
        while let Some(token) = tokens.next() {
            if self.corners.len() - start >= MAX_FACE_CORNERS {
                // The whole face's count, so that the message says how far over it is.
                let corners = self.corners.len() - start + 1 + tokens.count();
                self.corners.truncate(start);
                return Err(ObjErrorKind::TooManyCorners(corners));
            }
            let corner = self.corner(token)?;
            self.corners.push(corner);
        }
        let len = self.corners.len() - start;
        if len < 3 {
            self.corners.truncate(start);
            return Err(ObjErrorKind::TooFewCorners(len));
        }
        let material = self.material.as_ref().map(|(name, _)| name.as_str());
        let part = match self
            .parts
            .iter()
            .position(|(m, _)| m.as_deref() == material)
        {
            Some(part) => part,
            None => {
                let first = self.material.as_ref().map_or(line, |&(_, l)| l);
                self.parts.push((material.map(str::to_string), first));
                self.parts.len() - 1
            }
        };
        self.faces.push(Face {
            start: start as u32,
            len: len as u32,
            line,
            smoothing: self.smoothing,
            part: part as u32,
        });
        Ok(())
    }

    fn corner(&self, token: &[u8]) -> Result<Corner, ObjErrorKind> {
        let mut parts = token.split(|&b| b == b'/');
        let bad = || ObjErrorKind::BadCorner(lossy(token));
        let position = parts.next().filter(|p| !p.is_empty()).ok_or_else(bad)?;
        let uv = parts.next().filter(|p| !p.is_empty());
        let normal = parts.next().filter(|p| !p.is_empty());
        if parts.next().is_some() {
            return Err(bad());
        }
        let resolve = |text: &[u8], element: Element, count: usize| {
            let index: i64 = std::str::from_utf8(text)
                .ok()
                .and_then(|t| t.parse().ok())
                .ok_or_else(bad)?;
            let out_of_range = || ObjErrorKind::IndexOutOfRange {
                element,
                index,
                count,
            };
            let absolute = match index {
                0 => return Err(ObjErrorKind::ZeroIndex(element)),
                i if i < 0 => count as i64 + i,
                i => i - 1,
            };
            // Positive indices may refer forwards; they are checked at the end of the file.
            if absolute < 0 && element != Element::Position {
                // Dropped with a warning at the end of the file, like a positive one.
                return Ok(MISSING);
            }
            if absolute < 0 || absolute >= i64::from(MISSING) {
                return Err(out_of_range());
            }
            Ok(absolute as u32)
        };
        Ok(Corner {
            position: resolve(position, Element::Position, self.positions.len())?,
            uv: match uv {
                Some(t) => resolve(t, Element::TextureCoordinate, self.uvs.len())?,
                None => NONE,
            },
            normal: match normal {
                Some(n) => resolve(n, Element::Normal, self.normals.len())?,
                None => NONE,
            },
        })
    }

    /// A position index past the file's positions is an error; a `vt` or `vn` index past
    /// theirs is dropped from its corner with a warning at the face's line.
    fn check_indices(&mut self) -> Result<(), ObjError> {
        let (uvs, normals) = (self.uvs.len(), self.normals.len());
        let mut dropped = Vec::new();
        for face in &self.faces {
            for corner in &mut self.corners[face.start as usize..(face.start + face.len) as usize] {
                if corner.position as usize >= self.positions.len() {
                    return Err(ObjError {
                        line: Some(face.line),
                        kind: ObjErrorKind::IndexOutOfRange {
                            element: Element::Position,
                            index: i64::from(corner.position) + 1,
                            count: self.positions.len(),
                        },
                    });
                }
                for (index, element, count) in [
                    (&mut corner.uv, Element::TextureCoordinate, uvs),
                    (&mut corner.normal, Element::Normal, normals),
                ] {
                    if *index != NONE && *index as usize >= count {
                        *index = NONE;
                        dropped.push((face.line, element));
                    }
                }
            }
        }
        for (line, element) in dropped {
            self.warn(line, ObjWarningKind::MissingData(element));
        }
        Ok(())
    }
}

/// What follows `keyword` in the statement `text`.
fn rest_of<'t>(text: &'t [u8], keyword: &[u8]) -> &'t [u8] {
    let start = text
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(0);
    &text[(start + keyword.len()).min(text.len())..]
}

/// The whitespace-separated tokens of a statement (for re-reading values as written).
fn text_tokens(text: &[u8]) -> impl Iterator<Item = &[u8]> {
    text.split(|b| b.is_ascii_whitespace())
        .filter(|t| !t.is_empty())
}

/// A fast, deterministic hasher for integer keys (the default SipHash costs a third of a
/// million-triangle parse); keys come from the file, but a collision only costs time.
#[derive(Default)]
struct MixHasher(u64);

impl Hasher for MixHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }

    fn write_u32(&mut self, n: u32) {
        self.write_u64(u64::from(n));
    }

    fn write_u64(&mut self, n: u64) {
        self.0 = (self.0.rotate_left(5) ^ n).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}
