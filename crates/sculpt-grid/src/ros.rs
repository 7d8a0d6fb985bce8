//! ROS map_server maps: YAML metadata beside a PGM image, and the rule that
//! turns pixels into occupancy.

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::GridError;
use crate::grid::{Grid, Occupancy};
use crate::load::LoadOptions;
use crate::pgm::{GrayImage, read_pgm};
use crate::world::WorldFrame;

/// How pixel values become occupancy: map_server's `mode`.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, Default)]
pub enum MapMode {
    /// p > occupied_thresh is occupied, p < free_thresh is free, anything
    /// between is unknown. The default.
    #[default]
    Trinary,
    /// As [`Trinary`](MapMode::Trinary) for a free-or-obstacle grid:
    /// map_server gives the cells between the thresholds a scaled
    /// probability, and this crate treats them as unknown.
    Scale,
    /// The sample itself is the occupancy in percent: `0..=100` gives
    /// p = value / 100, classified with the thresholds as above; values
    /// above 100 are unknown. With `negate`, the value is `maxval - sample`
    /// (map_server negates before reading raw values too).
    Raw,
}

/// What unknown cells (neither free nor occupied) become in a [`Grid`].
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, Default)]
pub enum UnknownAs {
    /// Unknown space is blocked. The default: the robot stays where the map
    /// is known.
    #[default]
    Obstacle,
    /// Unknown space is free.
    Free,
}

impl UnknownAs {
    /// The occupancy unknown cells get.
    pub fn occupancy(self) -> Occupancy {
        match self {
            UnknownAs::Obstacle => Occupancy::Obstacle,
            UnknownAs::Free => Occupancy::Free,
        }
    }
}

/// The class of a pixel under an [`OccupancyRule`].
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum PixelClass {
    /// Below the free threshold.
    Free,
    /// Above the occupied threshold.
    Occupied,
    /// In between, or a raw value above 100.
    Unknown,
}

/// The map_server rule from pixel values to occupancy.
///
/// A pixel's occupancy probability is `p = (maxval - value) / maxval`, or
/// `value / maxval` with `negate` (so black is occupied unless negated);
/// `p > occupied_thresh` is [`Occupied`](PixelClass::Occupied),
/// `p < free_thresh` is [`Free`](PixelClass::Free), anything between is
/// [`Unknown`](PixelClass::Unknown). [`MapMode::Raw`] reads `p` differently.
/// Valid rules have `0 <= free_thresh < occupied_thresh <= 1`
/// ([`OccupancyRule::validate`]).
#[derive(Clone, Copy, PartialEq, Debug)]
pub struct OccupancyRule {
    /// How values are read. By default, [`MapMode::Trinary`].
    pub mode: MapMode,
    /// Whether white is occupied. By default, `false`.
    pub negate: bool,
    /// Above this, occupied. By default, 0.65 (map_server's usual value).
    pub occupied_thresh: f64,
    /// Below this, free. By default, 0.196 (map_server's usual value).
    pub free_thresh: f64,
}

impl Default for OccupancyRule {
    fn default() -> OccupancyRule {
        OccupancyRule {
            mode: MapMode::Trinary,
            negate: false,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
        }
    }
}

impl OccupancyRule {
    /// Checks `0 <= free_thresh < occupied_thresh <= 1`.
    ///
    /// # Errors
    /// [`GridError::InvalidThresholds`] otherwise (also for NaN).
    pub fn validate(&self) -> Result<(), GridError> {
        let (free, occupied) = (self.free_thresh, self.occupied_thresh);
        if 0.0 <= free && free < occupied && occupied <= 1.0 {
            Ok(())
        } else {
            Err(GridError::InvalidThresholds { free, occupied })
        }
    }

    /// The class of a sample `value` of an image with the given `maxval`.
    /// Values above `maxval` are read as `maxval`; a `maxval` of 0 as 1.
    pub fn classify(&self, value: u16, maxval: u16) -> PixelClass {
        let maxval = maxval.max(1);
        let value = value.min(maxval);
        let p = match self.mode {
            MapMode::Trinary | MapMode::Scale => {
                let (v, m) = (f64::from(value), f64::from(maxval));
                if self.negate { v / m } else { (m - v) / m }
            }
            MapMode::Raw => {
                let v = if self.negate { maxval - value } else { value };
                if v > 100 {
                    return PixelClass::Unknown;
                }
                f64::from(v) / 100.0
            }
        };
        if p > self.occupied_thresh {
            PixelClass::Occupied
        } else if p < self.free_thresh {
            PixelClass::Free
        } else {
            PixelClass::Unknown
        }
    }
}

impl GrayImage {
    /// The occupancy grid of this image, row 0 at the top, classified by
    /// `rule` with unknown cells set by `unknown_as`.
    pub fn to_grid(&self, rule: &OccupancyRule, unknown_as: UnknownAs) -> Grid {
        let unknown = unknown_as.occupancy();
        // One classification per possible sample value.
        let table: Vec<Occupancy> = (0..=self.maxval())
            .map(|v| match rule.classify(v, self.maxval()) {
                PixelClass::Free => Occupancy::Free,
                PixelClass::Occupied => Occupancy::Obstacle,
                PixelClass::Unknown => unknown,
            })
            .collect();
        let (w, pixels) = (self.width(), self.pixels());
        Grid::from_fn(self.height(), w, |c| {
            table[usize::from(pixels[c.row * w + c.col])]
        })
    }
}

/// The metadata of a ROS map_server YAML file.
///
/// # The YAML subset
///
/// map_server files are flat, and [`RosMapMeta::parse`] reads only that flat
/// subset:
///
/// - one `key: value` per line, the key at the start of the line, made of
///   letters, digits, `_`, `-` and `.`; the `:` is followed by a space, a TAB
///   or the end of the line;
/// - a value is a plain scalar (`0.05`, `map.pgm`, `true`), a quoted string
///   (`"map.pgm"` with the escapes `\\` and `\"`, or `'map.pgm'` with `''`
///   for a quote), or a one-line flow sequence of such scalars
///   (`[-10.0, -10.0, 0.0]`);
/// - `#` starts a comment when it begins the line or the value, or follows a
///   space or TAB, outside quotes; blank lines are ignored; a `\r` before
///   the line end is ignored;
/// - keys other than the seven below are ignored together with their values,
///   which are not checked, including indented lines that follow them (a
///   nested block). Indented lines anywhere else, block sequences, flow
///   mappings, anchors, tags, multi-line values and `---` are errors.
///
/// # Keys
///
/// | key | required | value |
/// |---|---|---|
/// | `image` | yes | path of the image, relative to the YAML file's folder unless absolute |
/// | `resolution` | yes | metres per cell, finite and > 0 |
/// | `origin` | yes | `[x, y, yaw]`: pose of the lower-left corner of the lower-left pixel (see [`WorldFrame`]) |
/// | `negate` | yes | `0`, `1`, `true` or `false` (any case) |
/// | `occupied_thresh` | yes | in `[0, 1]` |
/// | `free_thresh` | yes | in `[0, 1]`, below `occupied_thresh` |
/// | `mode` | no | `trinary` (the default), `scale` or `raw` |
///
/// As in map_server, `negate` and both thresholds are required. A known key
/// given twice is an error. Numbers may be quoted. The image must be a PGM
/// ([`GrayImage`]), whatever its extension.
#[derive(Clone, PartialEq, Debug)]
pub struct RosMapMeta {
    /// The image path, resolved against the YAML file's folder.
    pub image: PathBuf,
    /// Metres per cell.
    pub resolution: f64,
    /// `[x, y, yaw]` of the lower-left corner of the lower-left pixel, in
    /// metres and radians.
    pub origin: [f64; 3],
    /// `mode`, `negate`, `occupied_thresh` and `free_thresh`.
    pub rule: OccupancyRule,
}

impl RosMapMeta {
    /// Parses map_server YAML (the subset [above](RosMapMeta)). `path` is
    /// the YAML file's path, which is not read: errors name it, and a
    /// relative image path is resolved against its folder.
    ///
    /// # Errors
    /// [`GridError::YamlSyntax`], [`GridError::YamlDuplicateKey`],
    /// [`GridError::YamlMissingKey`], [`GridError::YamlValue`] or
    /// [`GridError::YamlThresholds`].
    pub fn parse(src: &str, path: impl AsRef<Path>) -> Result<RosMapMeta, GridError> {
        parse_meta(src, path.as_ref()).map(|(meta, _)| meta)
    }
}

/// A map loaded from ROS map_server YAML and its image.
#[derive(Clone, Debug)]
pub struct RosMap {
    /// The occupancy grid, row 0 at the top of the image.
    pub grid: Grid,
    /// The metadata.
    pub meta: RosMapMeta,
    /// World coordinates of the cells.
    pub frame: WorldFrame,
}

/// Loads a ROS map_server YAML file and the PGM image it names.
///
/// The image is classified with the YAML's rule; unknown cells become
/// `options.unknown_as` (`options.pgm_rule` is not used).
///
/// # Errors
/// [`GridError::Io`] if the YAML file cannot be read, the errors of
/// [`RosMapMeta::parse`], and [`GridError::RosImage`] wrapping the error
/// from reading the image.
pub fn load_ros_yaml(path: impl AsRef<Path>, options: &LoadOptions) -> Result<RosMap, GridError> {
    let path = path.as_ref();
    let src = fs::read_to_string(path).map_err(|source| GridError::Io {
        path: path.to_owned(),
        source,
    })?;
    let (meta, image_line) = parse_meta(&src, path)?;
    let image = read_pgm(&meta.image).map_err(|source| GridError::RosImage {
        path: path.to_owned(),
        line: image_line,
        image: meta.image.clone(),
        source: Box::new(source),
    })?;
    let grid = image.to_grid(&meta.rule, options.unknown_as);
    let frame = WorldFrame::from_ros(meta.resolution, meta.origin, grid.rows(), grid.cols())?;
    Ok(RosMap { grid, meta, frame })
}

/// Loads a PGM file as a grid, with `options.pgm_rule` (by default
/// map_server's trinary rule with thresholds 0.65 and 0.196) and
/// `options.unknown_as`.
///
/// # Errors
/// [`GridError::InvalidThresholds`] if the rule is invalid, [`GridError::Io`]
/// or the errors of [`GrayImage::parse_pgm`].
pub fn load_pgm(path: impl AsRef<Path>, options: &LoadOptions) -> Result<Grid, GridError> {
    options.pgm_rule.validate()?;
    Ok(read_pgm(path)?.to_grid(&options.pgm_rule, options.unknown_as))
}

// ---- the YAML subset -------------------------------------------------------

const KEYS: [&str; 7] = [
    "image",
    "resolution",
    "origin",
    "negate",
    "occupied_thresh",
    "free_thresh",
    "mode",
];
const IMAGE: usize = 0;
const RESOLUTION: usize = 1;
const ORIGIN: usize = 2;
const NEGATE: usize = 3;
const OCCUPIED: usize = 4;
const FREE: usize = 5;
const MODE: usize = 6;

/// A parsed value.
#[derive(Debug)]
enum Value {
    /// Nothing after the `:`.
    Empty,
    Scalar(String),
    Seq(Vec<String>),
}

/// A known key's value, with its line and text.
struct Entry<'a> {
    line: usize,
    text: &'a str,
    value: Value,
}

/// What was expected and what was found, for [`GridError::YamlSyntax`].
type Syntax = (&'static str, String);

/// The message for an indented line outside an unknown key's block.
const NESTED: &str =
    "a `key: value` line at the start of the line (nested values are not supported)";

/// The metadata in `src`, the YAML file at `path`, and the line of `image`.
fn parse_meta(src: &str, path: &Path) -> Result<(RosMapMeta, usize), GridError> {
    let entries = Entries::read(src, path)?;
    let (image, image_line) = entries.image()?;
    let resolution = entries.resolution()?;
    let origin = entries.origin()?;
    let negate = entries.negate()?;
    let (occupied_thresh, free_thresh) = entries.thresholds()?;
    let mode = entries.mode()?;
    let rule = OccupancyRule {
        mode,
        negate,
        occupied_thresh,
        free_thresh,
    };
    Ok((
        RosMapMeta {
            image,
            resolution,
            origin,
            rule,
        },
        image_line,
    ))
}

/// One line of the file, with its `\r` dropped.
enum Line<'a> {
    /// Blank, or only a comment.
    Blank,
    /// Indented: the line.
    Indented(&'a str),
    /// `key: value` with a key the loader does not use.
    Unknown,
    /// `key: rest` with the known key `KEYS[k]`.
    Known(usize, &'a str),
}

impl Line<'_> {
    /// Reads the line `raw` (without its `\n`).
    fn read(raw: &str) -> Result<Line<'_>, Syntax> {
        let line = raw.strip_suffix('\r').unwrap_or(raw);
        let body = line.trim_start_matches([' ', '\t']);
        if body.is_empty() || body.starts_with('#') {
            return Ok(Line::Blank);
        }
        if body.len() != line.len() {
            return Ok(Line::Indented(line));
        }
        let (key, rest) = split_key(line)?;
        Ok(match KEYS.iter().position(|&known| known == key) {
            Some(k) => Line::Known(k, rest),
            None => Line::Unknown,
        })
    }
}

impl<'a> Entry<'a> {
    /// The entry of line `line`, whose text after the key's `:` is `rest`.
    fn read(line: usize, rest: &'a str) -> Result<Entry<'a>, Syntax> {
        let value = parse_value(rest)?;
        let trimmed = rest.trim();
        let text = if trimmed.starts_with(['"', '\'', '[']) {
            trimmed
        } else {
            strip_comment(rest).trim()
        };
        Ok(Entry { line, text, value })
    }
}

/// The known keys' entries of one file, indexed as [`KEYS`].
struct Entries<'a> {
    /// The YAML file, for errors and for resolving the image path.
    path: &'a Path,
    entries: [Option<Entry<'a>>; 7],
}

impl<'a> Entries<'a> {
    /// Reads every line of `src`, the file at `path`.
    fn read(src: &'a str, path: &'a Path) -> Result<Entries<'a>, GridError> {
        let syntax = |line: usize, (expected, found): Syntax| GridError::YamlSyntax {
            path: path.to_owned(),
            line,
            expected,
            found,
        };
        let mut entries: [Option<Entry<'_>>; 7] = Default::default();
        // Whether the last key line had an unknown key, whose nested block
        // (indented lines) is skipped.
        let mut in_unknown = false;
        for (i, raw) in src.split('\n').enumerate() {
            let line_no = i + 1;
            match Line::read(raw).map_err(|e| syntax(line_no, e))? {
                Line::Blank => {}
                Line::Indented(_) if in_unknown => {}
                Line::Indented(line) => {
                    return Err(syntax(line_no, (NESTED, line.trim().to_owned())));
                }
                Line::Unknown => in_unknown = true,
                Line::Known(k, rest) => {
                    in_unknown = false;
                    if let Some(first) = &entries[k] {
                        return Err(GridError::YamlDuplicateKey {
                            path: path.to_owned(),
                            line: line_no,
                            key: KEYS[k],
                            first_line: first.line,
                        });
                    }
                    entries[k] = Some(Entry::read(line_no, rest).map_err(|e| syntax(line_no, e))?);
                }
            }
        }
        Ok(Entries { path, entries })
    }

    /// The entry of the required key `KEYS[k]`.
    fn required(&self, k: usize) -> Result<&Entry<'a>, GridError> {
        self.entries[k]
            .as_ref()
            .ok_or_else(|| GridError::YamlMissingKey {
                path: self.path.to_owned(),
                key: KEYS[k],
            })
    }

    /// The error for `e`, the entry of `KEYS[k]`, when its value is not
    /// `expected`.
    fn invalid(&self, k: usize, e: &Entry<'_>, expected: &'static str) -> GridError {
        GridError::YamlValue {
            path: self.path.to_owned(),
            line: e.line,
            key: KEYS[k],
            expected,
            found: if e.text.is_empty() {
                "(nothing)".to_owned()
            } else {
                e.text.to_owned()
            },
        }
    }

    /// `image`, resolved against the YAML file's folder, and its line.
    fn image(&self) -> Result<(PathBuf, usize), GridError> {
        let e = self.required(IMAGE)?;
        let image = match &e.value {
            Value::Scalar(s) if !s.is_empty() => PathBuf::from(s),
            _ => return Err(self.invalid(IMAGE, e, "a file name")),
        };
        let image = if image.is_absolute() {
            image
        } else {
            let dir = self
                .path
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            dir.join(image)
        };
        Ok((image, e.line))
    }

    /// `resolution`.
    fn resolution(&self) -> Result<f64, GridError> {
        let e = self.required(RESOLUTION)?;
        scalar_number(&e.value)
            .filter(|r| *r > 0.0)
            .ok_or_else(|| self.invalid(RESOLUTION, e, "a finite number > 0"))
    }

    /// `origin`.
    fn origin(&self) -> Result<[f64; 3], GridError> {
        let e = self.required(ORIGIN)?;
        let expected = "`[x, y, yaw]`, three finite numbers";
        match &e.value {
            Value::Seq(items) if items.len() == 3 => {
                let mut xs = [0.0; 3];
                for (x, item) in xs.iter_mut().zip(items) {
                    *x = number(item).ok_or_else(|| self.invalid(ORIGIN, e, expected))?;
                }
                Ok(xs)
            }
            _ => Err(self.invalid(ORIGIN, e, expected)),
        }
    }

    /// `negate`.
    fn negate(&self) -> Result<bool, GridError> {
        let e = self.required(NEGATE)?;
        match &e.value {
            Value::Scalar(s) if s == "0" => Ok(false),
            Value::Scalar(s) if s == "1" => Ok(true),
            Value::Scalar(s) if s.eq_ignore_ascii_case("false") => Ok(false),
            Value::Scalar(s) if s.eq_ignore_ascii_case("true") => Ok(true),
            _ => Err(self.invalid(NEGATE, e, "0, 1, true or false")),
        }
    }

    /// The threshold `KEYS[k]` and its line.
    fn threshold(&self, k: usize) -> Result<(f64, usize), GridError> {
        let e = self.required(k)?;
        let t = scalar_number(&e.value)
            .filter(|t| (0.0..=1.0).contains(t))
            .ok_or_else(|| self.invalid(k, e, "a number from 0 to 1"))?;
        Ok((t, e.line))
    }

    /// `(occupied_thresh, free_thresh)`, free below occupied.
    fn thresholds(&self) -> Result<(f64, f64), GridError> {
        let (occupied_thresh, occupied_line) = self.threshold(OCCUPIED)?;
        let (free_thresh, free_line) = self.threshold(FREE)?;
        if free_thresh >= occupied_thresh {
            return Err(GridError::YamlThresholds {
                path: self.path.to_owned(),
                line: free_line,
                occupied_line,
                free: free_thresh,
                occupied: occupied_thresh,
            });
        }
        Ok((occupied_thresh, free_thresh))
    }

    /// `mode`, [`MapMode::Trinary`] when absent.
    fn mode(&self) -> Result<MapMode, GridError> {
        match &self.entries[MODE] {
            None => Ok(MapMode::Trinary),
            Some(e) => match &e.value {
                Value::Scalar(s) if s == "trinary" => Ok(MapMode::Trinary),
                Value::Scalar(s) if s == "scale" => Ok(MapMode::Scale),
                Value::Scalar(s) if s == "raw" => Ok(MapMode::Raw),
                _ => Err(self.invalid(MODE, e, "trinary, scale or raw")),
            },
        }
    }
}

/// A finite number.
fn number(s: &str) -> Option<f64> {
    s.trim().parse::<f64>().ok().filter(|x| x.is_finite())
}

fn scalar_number(v: &Value) -> Option<f64> {
    match v {
        Value::Scalar(s) => number(s),
        _ => None,
    }
}

/// Splits `key: rest` at the first `:` followed by a space, a TAB or the end.
fn split_key(line: &str) -> Result<(&str, &str), Syntax> {
    let bytes = line.as_bytes();
    let colon = (0..bytes.len())
        .find(|&i| bytes[i] == b':' && matches!(bytes.get(i + 1), None | Some(b' ' | b'\t')));
    let Some(colon) = colon else {
        return Err(("a `key: value` line", line.trim().to_owned()));
    };
    let key = line[..colon].trim_end_matches([' ', '\t']);
    let valid = |c: char| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.');
    if key.is_empty() || !key.chars().all(valid) {
        return Err(("a key of letters, digits, `_`, `-` and `.`", key.to_owned()));
    }
    Ok((key, &line[colon + 1..]))
}

/// The text before a comment: `#` at the start or after a space or TAB.
/// Only for text without quotes.
fn strip_comment(s: &str) -> &str {
    let bytes = s.as_bytes();
    let at = (0..bytes.len())
        .find(|&i| bytes[i] == b'#' && (i == 0 || matches!(bytes[i - 1], b' ' | b'\t')));
    &s[..at.unwrap_or(s.len())]
}

/// Requires nothing but whitespace and an optional comment.
fn expect_end(rest: &str) -> Result<(), Syntax> {
    let rest = rest.trim_start_matches([' ', '\t']);
    if rest.is_empty() || rest.starts_with('#') {
        Ok(())
    } else {
        Err(("the end of the line or a comment", rest.to_owned()))
    }
}

fn parse_value(rest: &str) -> Result<Value, Syntax> {
    let s = rest.trim_start_matches([' ', '\t']);
    match s.chars().next() {
        None | Some('#') => Ok(Value::Empty),
        Some('"' | '\'') => {
            let (v, after) = quoted(s)?;
            expect_end(after)?;
            Ok(Value::Scalar(v))
        }
        Some('[') => {
            let (items, after) = sequence(&s[1..])?;
            expect_end(after)?;
            Ok(Value::Seq(items))
        }
        Some(_) => Ok(Value::Scalar(plain(strip_comment(s))?.to_owned())),
    }
}

/// A plain scalar: trimmed, not starting with an unsupported indicator.
fn plain(s: &str) -> Result<&str, Syntax> {
    let s = s.trim_matches([' ', '\t']);
    match s.chars().next() {
        Some('{' | '&' | '*' | '!' | '|' | '>' | '%' | '@' | '`' | ']' | ',') => Err((
            "a plain scalar, a quoted string or a flow sequence `[a, b, c]`",
            s.to_owned(),
        )),
        _ => Ok(s),
    }
}

/// A quoted string at the start of `s`, and the text after it.
fn quoted(s: &str) -> Result<(String, &str), Syntax> {
    let mut chars = s.char_indices();
    let quote = chars.next().map_or('"', |(_, c)| c);
    let mut out = String::new();
    while let Some((i, c)) = chars.next() {
        match c {
            '\\' if quote == '"' => match chars.next() {
                Some((_, e @ ('\\' | '"'))) => out.push(e),
                _ => return Err(("a supported escape, `\\\\` or `\\\"`", s[i..].to_owned())),
            },
            '\'' if quote == '\'' => {
                if s[i + 1..].starts_with('\'') {
                    chars.next();
                    out.push('\'');
                } else {
                    return Ok((out, &s[i + 1..]));
                }
            }
            c if c == quote => return Ok((out, &s[i + 1..])),
            c => out.push(c),
        }
    }
    Err(("a closing quote on the same line", s.to_owned()))
}

/// The items of a flow sequence whose `[` has been read, and the text after
/// its `]`.
fn sequence(mut s: &str) -> Result<(Vec<String>, &str), Syntax> {
    let mut items = Vec::new();
    loop {
        s = s.trim_start_matches([' ', '\t']);
        if items.is_empty() && s.starts_with(']') {
            return Ok((items, &s[1..]));
        }
        let item;
        if s.starts_with(['"', '\'']) {
            let (v, after) = quoted(s)?;
            item = v;
            s = after;
        } else {
            let end = s.find([',', ']', '[', '{', '#']).unwrap_or(s.len());
            let v = s[..end].trim_matches([' ', '\t']);
            if v.is_empty() || s[end..].starts_with(['[', '{', '#']) {
                return Err((
                    "a sequence item (nested collections are not supported)",
                    s.to_owned(),
                ));
            }
            item = v.to_owned();
            s = &s[end..];
        }
        items.push(item);
        s = s.trim_start_matches([' ', '\t']);
        if let Some(after) = s.strip_prefix(',') {
            s = after;
        } else if let Some(after) = s.strip_prefix(']') {
            return Ok((items, after));
        } else {
            return Err(("`,` or `]` in the sequence (on one line)", s.to_owned()));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn meta(src: &str) -> Result<RosMapMeta, GridError> {
        RosMapMeta::parse(src, "maps/a.yaml")
    }

    const BASE: &str = "image: map.pgm\nresolution: 0.05\norigin: [-10.0, -10.0, 0.0]\n\
                        negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

    #[test]
    fn parses_map_saver_output() {
        let m = meta(BASE).unwrap();
        assert_eq!(m.image, Path::new("maps/map.pgm"));
        assert_eq!(m.resolution, 0.05);
        assert_eq!(m.origin, [-10.0, -10.0, 0.0]);
        assert_eq!(m.rule, OccupancyRule::default());
    }

    #[test]
    fn quotes_comments_unknown_keys_and_crlf() {
        let src = "# header\r\nimage: \"my map.pgm\"  # quoted\r\nresolution: '0.1'\r\n\
                   origin: [ 1, '2' ,3e0 ] # pose\r\nnegate: TRUE\r\noccupied_thresh: 1\r\n\
                   free_thresh: 0\r\nmode: raw\r\nextra:\r\n  nested: [1, {a: b}]\r\n  - item\r\n\
                   other: {x: 1}\r\n";
        let m = meta(src).unwrap();
        assert_eq!(m.image, Path::new("maps/my map.pgm"));
        assert_eq!(m.resolution, 0.1);
        assert_eq!(m.origin, [1.0, 2.0, 3.0]);
        assert!(m.rule.negate);
        assert_eq!(m.rule.mode, MapMode::Raw);
        assert_eq!((m.rule.free_thresh, m.rule.occupied_thresh), (0.0, 1.0));
    }

    #[test]
    fn hash_inside_a_plain_scalar_is_text() {
        let m = meta(&BASE.replace("map.pgm", "map#1.pgm")).unwrap();
        assert_eq!(m.image, Path::new("maps/map#1.pgm"));
    }

    #[test]
    fn absolute_image_and_bare_file_name() {
        let m = RosMapMeta::parse(&BASE.replace("map.pgm", "/abs/m.pgm"), "a.yaml").unwrap();
        assert_eq!(m.image, Path::new("/abs/m.pgm"));
        let m = RosMapMeta::parse(BASE, "a.yaml").unwrap();
        assert_eq!(m.image, Path::new("./map.pgm"));
    }

    #[test]
    fn syntax_errors_name_the_line() {
        let cases = [
            ("  image: x\n", 1),
            ("image: map.pgm\n  nested: 1\n", 2),
            ("image: \"open\n", 1),
            ("image: \"bad \\n escape\"\n", 1),
            ("image:map.pgm\n", 1),
            ("resolution: 1\norigin: [1, 2\n", 2),
            ("origin: [1, [2], 3]\n", 1),
            ("origin: [1, 2, 3] junk\n", 1),
            ("negate: {a: 1}\n", 1),
            ("\"image\": x\n", 1),
        ];
        for (src, line) in cases {
            match meta(src) {
                Err(GridError::YamlSyntax { line: l, .. }) => assert_eq!(l, line, "{src:?}"),
                other => panic!("{src:?}: {other:?}"),
            }
        }
    }

    #[test]
    fn value_errors() {
        let cases = [
            ("resolution: 0.05", "resolution: -1", "resolution"),
            ("resolution: 0.05", "resolution: nan", "resolution"),
            ("resolution: 0.05", "resolution:", "resolution"),
            ("origin: [-10.0, -10.0, 0.0]", "origin: [1, 2]", "origin"),
            (
                "origin: [-10.0, -10.0, 0.0]",
                "origin: [1, 2, inf]",
                "origin",
            ),
            ("negate: 0", "negate: 2", "negate"),
            (
                "occupied_thresh: 0.65",
                "occupied_thresh: 1.5",
                "occupied_thresh",
            ),
            ("free_thresh: 0.196", "free_thresh: -0.1", "free_thresh"),
            ("image: map.pgm", "image: [a]", "image"),
        ];
        for (from, to, key) in cases {
            let src = BASE.replace(from, to);
            match meta(&src) {
                Err(GridError::YamlValue { key: k, .. }) => assert_eq!(k, key, "{to}"),
                other => panic!("{to}: {other:?}"),
            }
        }
        let err = meta(&format!("{BASE}mode: Trinary\n")).unwrap_err();
        assert!(
            matches!(
                err,
                GridError::YamlValue {
                    key: "mode",
                    line: 7,
                    ..
                }
            ),
            "{err}"
        );
    }

    #[test]
    fn raw_mode_reads_percent() {
        let rule = OccupancyRule {
            mode: MapMode::Raw,
            ..OccupancyRule::default()
        };
        assert_eq!(rule.classify(0, 255), PixelClass::Free);
        assert_eq!(rule.classify(19, 255), PixelClass::Free);
        assert_eq!(rule.classify(50, 255), PixelClass::Unknown);
        assert_eq!(rule.classify(66, 255), PixelClass::Occupied);
        assert_eq!(rule.classify(100, 255), PixelClass::Occupied);
        assert_eq!(rule.classify(101, 255), PixelClass::Unknown);
        assert_eq!(rule.classify(255, 255), PixelClass::Unknown);
        let negated = OccupancyRule {
            negate: true,
            ..rule
        };
        assert_eq!(negated.classify(255, 255), PixelClass::Free);
        assert_eq!(negated.classify(155, 255), PixelClass::Occupied);
    }

    #[test]
    fn trinary_and_negate() {
        let rule = OccupancyRule::default();
        assert_eq!(rule.classify(0, 255), PixelClass::Occupied);
        assert_eq!(rule.classify(254, 255), PixelClass::Free);
        assert_eq!(rule.classify(205, 255), PixelClass::Unknown);
        assert_eq!(rule.classify(65535, 65535), PixelClass::Free);
        let negated = OccupancyRule {
            negate: true,
            ..rule
        };
        assert_eq!(negated.classify(0, 255), PixelClass::Free);
        assert_eq!(negated.classify(255, 255), PixelClass::Occupied);
        let scale = OccupancyRule {
            mode: MapMode::Scale,
            ..rule
        };
        assert_eq!(scale.classify(205, 255), PixelClass::Unknown);
    }

    #[test]
    fn to_grid_applies_unknown_as() {
        let img = GrayImage::new(3, 1, 255, vec![0, 205, 254]).unwrap();
        let rule = OccupancyRule::default();
        assert_eq!(img.to_grid(&rule, UnknownAs::Obstacle).to_string(), "##.\n");
        assert_eq!(img.to_grid(&rule, UnknownAs::Free).to_string(), "#..\n");
    }
}
