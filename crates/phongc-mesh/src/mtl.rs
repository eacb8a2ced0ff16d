//! The Wavefront MTL reader (docs/language.md, "Real assets").
//!
//! Every statement of Paul Bourke's MTL specification is read: `newmtl`, the colours
//! `Ka`, `Kd`, `Ks`, `Tf` (as `r [g b]`; the `spectral` and `xyz` forms are read past
//! with a warning), `Ns`, `Ni`, `d` (with or without `-halo`), `illum`, `sharpness`, and
//! the maps `map_Ka`, `map_Kd`, `map_Ks`, `map_Ns`, `map_d`, `map_aat`, `bump` (and
//! `map_bump`, `map_Bump`), `disp`, `decal`, `refl`; and the common extensions `Ke`,
//! `map_Ke`, `Tr` (1 − d) and `norm` (a tangent-space normal map). Keywords are matched
//! without regard to case, as exporters write them both ways.
//!
//! A map's options are split off its file name as assimp does: `-o`, `-s` and `-t` take
//! one to three numbers, `-bm`, `-boost`, `-texres` and `-mm` (two) numbers, `-blendu`,
//! `-blendv`, `-cc` and `-clamp` `on` or `off`, `-imfchan` a channel and `-type` a
//! projection; what follows the options, spaces included, is the file name. Names (of
//! materials and files) are the rest of their line, trimmed.
//!
//! The reader never opens another file; it reports what it accepts but does not apply
//! as [`MtlWarning`]s and what it cannot read as a located [`MtlError`].

use crate::text::{ReadFailure, SplitFailure, lossy};
use std::path::Path;

/// The largest MTL file read: a library of thousands of materials is well under it.
pub const MAX_MTL_BYTES: u64 = 16 << 20;

/// A parsed MTL file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MtlFile {
    /// Its materials, in file order; a name defined twice keeps its last definition.
    pub materials: Vec<MtlMaterial>,
    /// What was read but is not applied, in order of first line.
    pub warnings: Vec<MtlWarning>,
}

impl MtlFile {
    /// The material named `name`.
    pub fn material(&self, name: &str) -> Option<&MtlMaterial> {
        self.materials.iter().find(|m| m.name == name)
    }
}

/// One `newmtl` and its statements, as written (`None` where a statement is absent).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MtlMaterial {
    /// Its name.
    pub name: String,
    /// The line of its `newmtl`.
    pub line: u32,
    /// `Ka`.
    pub ambient: Option<[f64; 3]>,
    /// `Kd`.
    pub diffuse: Option<[f64; 3]>,
    /// `Ks`.
    pub specular: Option<[f64; 3]>,
    /// `Ke`.
    pub emissive: Option<[f64; 3]>,
    /// `Ns`.
    pub shininess: Option<f64>,
    /// `d`, and its line.
    pub dissolve: Option<(f64, u32)>,
    /// `Tr` (transparency, 1 − d), and its line.
    pub transparency: Option<(f64, u32)>,
    /// `illum`, and its line.
    pub illum: Option<(u32, u32)>,
    /// Its maps, in file order.
    pub maps: Vec<TextureMap>,
}

impl MtlMaterial {
    /// Its map of `kind` (the last one given).
    pub fn map(&self, kind: MapKind) -> Option<&TextureMap> {
        self.maps.iter().rev().find(|m| m.kind == kind)
    }
}

/// What a map modulates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MapKind {
    /// `map_Ka`.
    Ambient,
    /// `map_Kd`.
    Diffuse,
    /// `map_Ks`.
    Specular,
    /// `map_Ke`.
    Emissive,
    /// `map_Ns`.
    Shininess,
    /// `map_d`.
    Dissolve,
    /// `bump`, `map_bump`: a height map (or, as Blender writes it, often a normal map).
    Bump,
    /// `norm`: a tangent-space normal map.
    Normal,
    /// `disp`.
    Displacement,
    /// `decal`.
    Decal,
    /// `refl`.
    Reflection,
    /// `map_aat`: anti-aliasing on or off.
    AntiAliasing,
}

impl MapKind {
    /// The statement as the specification spells it.
    pub fn keyword(self) -> &'static str {
        match self {
            MapKind::Ambient => "map_Ka",
            MapKind::Diffuse => "map_Kd",
            MapKind::Specular => "map_Ks",
            MapKind::Emissive => "map_Ke",
            MapKind::Shininess => "map_Ns",
            MapKind::Dissolve => "map_d",
            MapKind::Bump => "bump",
            MapKind::Normal => "norm",
            MapKind::Displacement => "disp",
            MapKind::Decal => "decal",
            MapKind::Reflection => "refl",
            MapKind::AntiAliasing => "map_aat",
        }
    }

    fn of(keyword: &str) -> Option<MapKind> {
        Some(match keyword.to_ascii_lowercase().as_str() {
            "map_ka" => MapKind::Ambient,
            "map_kd" => MapKind::Diffuse,
            "map_ks" => MapKind::Specular,
            "map_ke" => MapKind::Emissive,
            "map_ns" => MapKind::Shininess,
            "map_d" => MapKind::Dissolve,
            "bump" | "map_bump" => MapKind::Bump,
            "norm" | "map_kn" | "map_normal" => MapKind::Normal,
            "disp" | "map_disp" => MapKind::Displacement,
            "decal" => MapKind::Decal,
            "refl" | "map_refl" => MapKind::Reflection,
            "map_aat" => MapKind::AntiAliasing,
            _ => return None,
        })
    }
}

/// A map statement: its file and options.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureMap {
    /// What it modulates.
    pub kind: MapKind,
    /// Its statement as the file spells it (`map_Bump`, `map_refl`): what a message
    /// quotes, so that a search of the file finds it.
    pub statement: String,
    /// The file name as written (relative to the MTL file), spaces included.
    pub file: String,
    /// Its line.
    pub line: u32,
    /// Its options.
    pub options: MapOptions,
}

/// A map's options (`-o`, `-s`, `-clamp`, `-bm` are applied; the others are kept by name).
#[derive(Clone, Debug, PartialEq)]
pub struct MapOptions {
    /// `-o u v w`: the UV offset (0 by default).
    pub offset: [f64; 3],
    /// `-s u v w`: the UV scale (1 by default).
    pub scale: [f64; 3],
    /// `-clamp on`: clamp to the edge instead of repeating.
    pub clamp: bool,
    /// `-bm`: a bump map's multiplier.
    pub bump_multiplier: Option<f64>,
    /// `-imfchan`: the channel a scalar map (`map_d`, `map_Ns`, `bump`) is read from.
    pub channel: Option<MapChannel>,
    /// Options read but not applied, by name (`-blendu`, `-cc`, `-mm`, `-t`, …).
    pub ignored: Vec<String>,
}

impl Default for MapOptions {
    fn default() -> Self {
        MapOptions {
            offset: [0.0; 3],
            scale: [1.0; 3],
            clamp: false,
            bump_multiplier: None,
            channel: None,
            ignored: Vec::new(),
        }
    }
}

/// A channel `-imfchan` names (Bourke's `r`, `g`, `b`, `m`, `l`, `z`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapChannel {
    /// `r`.
    Red,
    /// `g`.
    Green,
    /// `b`.
    Blue,
    /// `m`: the matte (alpha) channel.
    Matte,
    /// `l`: the luminance.
    Luminance,
    /// `z`: the depth.
    Depth,
}

impl MapChannel {
    fn named(word: &str) -> Option<MapChannel> {
        Some(match word.to_ascii_lowercase().as_str() {
            "r" => MapChannel::Red,
            "g" => MapChannel::Green,
            "b" => MapChannel::Blue,
            "m" => MapChannel::Matte,
            "l" => MapChannel::Luminance,
            "z" => MapChannel::Depth,
            _ => return None,
        })
    }
}

/// Why an MTL file cannot be used, and where.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}{kind}", line.map(|l| format!("line {l}: ")).unwrap_or_default())]
pub struct MtlError {
    /// The line the problem is on; `None` for the file as a whole.
    pub line: Option<u32>,
    /// What is wrong.
    pub kind: MtlErrorKind,
}

/// What is wrong with an MTL file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MtlErrorKind {
    /// The file could not be read.
    #[error("cannot read the file: {0}")]
    Read(String),
    /// Over [`MAX_MTL_BYTES`] (or endless).
    #[error("the file is larger than {} MiB, the most phongc reads of a material library", MAX_MTL_BYTES >> 20)]
    TooLarge,
    /// A NUL byte.
    #[error("a NUL byte: this is a binary file, not MTL text")]
    Binary,
    /// A number that does not parse.
    #[error("`{0}` is not a number")]
    NotANumber(String),
    /// A NaN or infinity.
    #[error("`{0}` is not finite")]
    NonFinite(String),
    /// The wrong number of values.
    #[error("`{keyword}` takes {expected}, found {found} values")]
    WrongCount {
        /// The statement.
        keyword: String,
        /// What it takes.
        expected: &'static str,
        /// How many were given.
        found: usize,
    },
    /// A material statement before any `newmtl`.
    #[error("`{0}` before any `newmtl`: it belongs to no material")]
    OutsideMaterial(String),
    /// A map statement with options but no file name.
    #[error("`{0}` names no file")]
    NoFile(String),
    /// A map option whose values are missing.
    #[error("the map option `{option}` needs {expected}")]
    OptionValue {
        /// The option.
        option: String,
        /// What it takes.
        expected: &'static str,
    },
    /// `illum` that is not a whole number.
    #[error("`illum` takes a whole number from 0 to 10, found `{0}`")]
    BadIllum(String),
}

/// Something read but not applied.
#[derive(Clone, Debug, PartialEq)]
pub struct MtlWarning {
    /// The first line it is on.
    pub line: u32,
    /// How many times the file has it.
    pub count: u32,
    /// What it is.
    pub kind: MtlWarningKind,
}

/// The kinds of statements read but not applied.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MtlWarningKind {
    /// A statement no reader agrees on, named as written.
    Unknown(String),
    /// A colour in the `spectral` or `xyz` form (kept at its default).
    ColorForm(String),
    /// A material defined twice: the last definition is used.
    Redefined(String),
    /// NUL bytes after the last line (as ZBrush writes its files): ignored.
    NulPadding,
    /// A map statement no specification names, read as the one it means (ZBrush's
    /// `map_normal` as `norm`), as written.
    Alias(String),
}

impl std::fmt::Display for MtlWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let what = match &self.kind {
            MtlWarningKind::Unknown(k) => format!("unknown statement `{k}` ignored"),
            MtlWarningKind::ColorForm(k) => {
                format!("`{k}` in the spectral or xyz form is not read; its default is used")
            }
            MtlWarningKind::Redefined(name) => {
                format!("material `{name}` is defined again; the last definition is used")
            }
            MtlWarningKind::Alias(k) => format!(
                "`{k}` is no MTL statement (ZBrush writes it); it is read as `norm`, a tangent-space normal map"
            ),
            MtlWarningKind::NulPadding => {
                "the file ends in NUL bytes after its last line (as ZBrush writes it); they are ignored".to_string()
            }
        };
        write!(f, "line {}: {what} ({} in the file)", self.line, self.count)
    }
}

/// Reads and parses the MTL file at `path` (at most [`MAX_MTL_BYTES`]).
pub fn read_mtl(path: &Path) -> Result<MtlFile, MtlError> {
    let mut file = MtlFile::default();
    let ending = crate::text::read_statements(path, MAX_MTL_BYTES, &mut |line, text| {
        statement(&mut file, line, &lossy(text))
    })
    .map_err(|f| match f {
        ReadFailure::Io(e) => MtlError {
            line: None,
            kind: MtlErrorKind::Read(e),
        },
        ReadFailure::TooLarge => MtlError {
            line: None,
            kind: MtlErrorKind::TooLarge,
        },
        ReadFailure::Split(split) => split_error(split),
    })?;
    Ok(ended(file, ending))
}

/// Parses MTL text (any bytes; names that are not UTF-8 are read lossily).
pub fn parse_mtl(bytes: &[u8]) -> Result<MtlFile, MtlError> {
    let mut file = MtlFile::default();
    let ending = crate::text::split_statements(bytes, &mut |line, text| {
        statement(&mut file, line, &lossy(text))
    })
    .map_err(split_error)?;
    Ok(ended(file, ending))
}

/// `file` with what its ending says.
fn ended(mut file: MtlFile, ending: crate::text::Ending) -> MtlFile {
    if let Some(line) = ending.nul_padding {
        warn(&mut file, line, MtlWarningKind::NulPadding);
    }
    file
}

fn split_error(failure: SplitFailure<MtlErrorKind>) -> MtlError {
    let (line, kind) = match failure {
        SplitFailure::Binary(line) => (line, MtlErrorKind::Binary),
        // A statement over 16 MiB is in a file over the 16 MiB limit.
        SplitFailure::TooLong(line) => (line, MtlErrorKind::TooLarge),
        SplitFailure::Statement(line, kind) => (line, kind),
    };
    MtlError {
        line: Some(line),
        kind,
    }
}

fn warn(file: &mut MtlFile, line: u32, kind: MtlWarningKind) {
    match file.warnings.iter_mut().find(|w| w.kind == kind) {
        Some(w) => w.count += 1,
        None => file.warnings.push(MtlWarning {
            line,
            count: 1,
            kind,
        }),
    }
}

fn number(token: &str) -> Result<f64, MtlErrorKind> {
    let value: f64 = token
        .parse()
        .map_err(|_| MtlErrorKind::NotANumber(token.to_string()))?;
    if !value.is_finite() {
        return Err(MtlErrorKind::NonFinite(token.to_string()));
    }
    Ok(value)
}

/// Statements of a material that hold no value the equation reads (ray tracing's).
const READ_PAST: &[&str] = &["ni", "sharpness", "tf"];

fn statement(file: &mut MtlFile, line: u32, text: &str) -> Result<(), MtlErrorKind> {
    let text = text.trim();
    let (keyword, rest) = match text.find(|c: char| c.is_ascii_whitespace()) {
        Some(at) => (&text[..at], text[at..].trim()),
        None => (text, ""),
    };
    if keyword.is_empty() {
        return Ok(());
    }
    let lower = keyword.to_ascii_lowercase();
    // `newmtl` with no name (Blender writes one for a material it has none for) is a
    // material named "", which `usemtl` with no name selects.
    if lower == "newmtl" {
        if let Some(at) = file.materials.iter().position(|m| m.name == rest) {
            file.materials.remove(at);
            warn(file, line, MtlWarningKind::Redefined(rest.to_string()));
        }
        file.materials.push(MtlMaterial {
            name: rest.to_string(),
            line,
            ..MtlMaterial::default()
        });
        return Ok(());
    }
    let known = matches!(
        lower.as_str(),
        "ka" | "kd" | "ks" | "ke" | "ns" | "d" | "tr" | "illum"
    ) || READ_PAST.contains(&lower.as_str())
        || MapKind::of(&lower).is_some();
    if !known {
        warn(file, line, MtlWarningKind::Unknown(keyword.to_string()));
        return Ok(());
    }
    if file.materials.is_empty() {
        return Err(MtlErrorKind::OutsideMaterial(keyword.to_string()));
    }
    if let Some(kind) = MapKind::of(&lower) {
        if lower == "map_normal" {
            warn(file, line, MtlWarningKind::Alias(keyword.to_string()));
        }
        let map = texture_map(kind, keyword, rest, line)?;
        if let Some(m) = file.materials.last_mut() {
            m.maps.push(map);
        }
        return Ok(());
    }
    let values: Vec<&str> = rest.split_ascii_whitespace().collect();
    let colour = |values: &[&str]| -> Result<Option<[f64; 3]>, MtlErrorKind> {
        match values {
            [first, ..]
                if first.eq_ignore_ascii_case("spectral") || first.eq_ignore_ascii_case("xyz") =>
            {
                Ok(None)
            }
            [r] => {
                let r = number(r)?;
                Ok(Some([r; 3]))
            }
            [r, g, b] => Ok(Some([number(r)?, number(g)?, number(b)?])),
            _ => Err(MtlErrorKind::WrongCount {
                keyword: keyword.to_string(),
                expected: "r g b (or r alone)",
                found: values.len(),
            }),
        }
    };
    let scalar = |values: &[&str], expected| match values {
        [v] => number(v),
        _ => Err(MtlErrorKind::WrongCount {
            keyword: keyword.to_string(),
            expected,
            found: values.len(),
        }),
    };
    let mut form_warning = false;
    let material_line = line;
    let Some(m) = file.materials.last_mut() else {
        return Ok(());
    };
    match lower.as_str() {
        "ka" | "kd" | "ks" | "ke" => {
            let value = colour(&values)?;
            form_warning = value.is_none();
            let slot = match lower.as_str() {
                "ka" => &mut m.ambient,
                "kd" => &mut m.diffuse,
                "ks" => &mut m.specular,
                _ => &mut m.emissive,
            };
            if value.is_some() {
                *slot = value;
            }
        }
        "ns" => m.shininess = Some(scalar(&values, "one number")?),
        // `d -halo factor`: the halo form's factor is the dissolve.
        "d" => {
            let values = match values.first() {
                Some(h) if h.eq_ignore_ascii_case("-halo") => &values[1..],
                _ => &values[..],
            };
            m.dissolve = Some((scalar(values, "one number (or -halo and one)")?, line));
        }
        "tr" => m.transparency = Some((scalar(&values, "one number")?, line)),
        "illum" => {
            let [v] = values[..] else {
                return Err(MtlErrorKind::WrongCount {
                    keyword: keyword.to_string(),
                    expected: "one whole number",
                    found: values.len(),
                });
            };
            let illum = v
                .parse::<u32>()
                .map_err(|_| MtlErrorKind::BadIllum(v.to_string()))?;
            m.illum = Some((illum, line));
        }
        // Ni, sharpness, Tf: read, checked, and not applied (nothing in the equation).
        _ => {
            if lower == "tf" {
                colour(&values)?;
            } else {
                scalar(&values, "one number")?;
            }
        }
    }
    if form_warning {
        warn(
            file,
            material_line,
            MtlWarningKind::ColorForm(keyword.to_string()),
        );
    }
    Ok(())
}

/// A map statement's options and file name: options before the name, and (as some
/// exporters write them) after it.
fn texture_map(
    kind: MapKind,
    keyword: &str,
    rest: &str,
    line: u32,
) -> Result<TextureMap, MtlErrorKind> {
    let mut options = MapOptions::default();
    let mut rest = rest;
    leading_options(&mut rest, &mut options)?;
    let mut file = rest.trim();
    // Trailing options: from a token that starts an option list running to the end.
    let mut at = 0;
    while let Some(space) = file[at..].find(|c: char| c.is_ascii_whitespace()) {
        let start = at + space;
        let tail = file[start..].trim_start();
        let mut probe = tail;
        let mut trailing = options.clone();
        if tail.starts_with('-')
            && leading_options(&mut probe, &mut trailing).is_ok()
            && probe.trim().is_empty()
            && probe.len() < tail.len()
        {
            options = trailing;
            file = file[..start].trim_end();
            break;
        }
        at = start + 1;
    }
    if file.is_empty() {
        return Err(MtlErrorKind::NoFile(keyword.to_string()));
    }
    Ok(TextureMap {
        kind,
        statement: keyword.to_string(),
        file: file.to_string(),
        line,
        options,
    })
}

/// Takes the next whitespace-separated token off `rest`.
fn token<'a>(rest: &mut &'a str) -> Option<&'a str> {
    let trimmed = rest.trim_start();
    if trimmed.is_empty() {
        return None;
    }
    let end = trimmed
        .find(|c: char| c.is_ascii_whitespace())
        .unwrap_or(trimmed.len());
    *rest = &trimmed[end..];
    Some(&trimmed[..end])
}

/// The next token, where it is a number.
fn number_token(rest: &mut &str) -> Option<f64> {
    let mut probe = *rest;
    let value = token(&mut probe)?.parse::<f64>().ok()?;
    *rest = probe;
    Some(value)
}

/// Reads the options at the start of `rest` into `options`, leaving `rest` after them.
fn leading_options(rest: &mut &str, options: &mut MapOptions) -> Result<(), MtlErrorKind> {
    loop {
        let mut probe = *rest;
        let Some(option) = token(&mut probe).filter(|t| t.starts_with('-') && t.len() > 1) else {
            return Ok(());
        };
        let lower = option.to_ascii_lowercase();
        // Options whose value is a word, and how many numbers the others take.
        let (words, numbers): (&[&str], (usize, usize)) = match lower.as_str() {
            "-blendu" | "-blendv" | "-cc" | "-clamp" => (&["on", "off"], (0, 0)),
            "-imfchan" => (&["r", "g", "b", "m", "l", "z"], (0, 0)),
            "-type" => (
                &[
                    "sphere",
                    "cube_top",
                    "cube_bottom",
                    "cube_front",
                    "cube_back",
                    "cube_left",
                    "cube_right",
                ],
                (0, 0),
            ),
            "-o" | "-s" | "-t" => (&[], (1, 3)),
            "-bm" | "-boost" | "-texres" => (&[], (1, 1)),
            "-mm" => (&[], (2, 2)),
            // Not an option: a file name that starts with `-`.
            _ => return Ok(()),
        };
        *rest = probe;
        if !words.is_empty() {
            let value = token(rest)
                .filter(|v| words.iter().any(|w| v.eq_ignore_ascii_case(w)))
                .ok_or(MtlErrorKind::OptionValue {
                    option: option.to_string(),
                    expected: if words.len() == 2 {
                        "`on` or `off`"
                    } else {
                        "a channel or projection name"
                    },
                })?;
            if lower == "-clamp" {
                options.clamp = value.eq_ignore_ascii_case("on");
            } else if lower == "-imfchan" {
                options.channel = MapChannel::named(value);
            } else {
                options.ignored.push(option.to_string());
            }
            continue;
        }
        let mut values = Vec::new();
        while values.len() < numbers.1 {
            match number_token(rest) {
                Some(v) if v.is_finite() => values.push(v),
                Some(_) => return Err(MtlErrorKind::NonFinite(option.to_string())),
                None => break,
            }
        }
        if values.len() < numbers.0 {
            return Err(MtlErrorKind::OptionValue {
                option: option.to_string(),
                expected: if numbers.0 == 2 {
                    "two numbers"
                } else {
                    "a number"
                },
            });
        }
        match lower.as_str() {
            "-o" | "-s" => {
                let target = if lower == "-o" {
                    &mut options.offset
                } else {
                    &mut options.scale
                };
                for (t, v) in target.iter_mut().zip(&values) {
                    *t = *v;
                }
            }
            "-bm" => options.bump_multiplier = Some(values[0]),
            _ => options.ignored.push(option.to_string()),
        }
    }
}

#[cfg(test)]
mod tests;
