//! The crate's one error type, [`GridError`].
//!
//! Every error about a file names the file (in-memory sources get a name such
//! as `<text>`) and the place: `line:column` for text maps, `line` for YAML,
//! the byte offset for PGM images. Messages end without a period, so they
//! compose in chains printed with `{:#}`.

use std::io;
use std::path::PathBuf;

use thiserror::Error;

use crate::grid::MAX_CELLS;

/// What went wrong while loading, parsing, framing or tiling a map.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum GridError {
    /// A file could not be read.
    #[error("cannot read {}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: io::Error,
    },

    /// A map is larger than [`MAX_CELLS`] cells.
    #[error("{}: a {rows}×{cols} map exceeds the limit of {MAX_CELLS} cells", .path.display())]
    TooLarge {
        /// The source.
        path: PathBuf,
        /// Number of rows (the image height).
        rows: u64,
        /// Number of columns (the image width).
        cols: u64,
    },

    // ---- text maps -------------------------------------------------------
    /// A text map has no rows.
    #[error("{}: empty map, expected at least one row of `#` and `.`", .path.display())]
    TextEmpty {
        /// The source.
        path: PathBuf,
    },

    /// A text map holds a character other than `#` and `.`.
    #[error(
        "{}:{line}:{column}: unexpected character {found:?}, expected `#` (obstacle) or `.` (free)",
        .path.display()
    )]
    TextUnexpectedChar {
        /// The source.
        path: PathBuf,
        /// Line, 1-based.
        line: usize,
        /// Column in characters, 1-based.
        column: usize,
        /// The character found.
        found: char,
    },

    /// A row of a text map is not as long as the first row.
    #[error(
        "{}:{line}: row of {len} cells, expected {expected} like the first row (line {first_line})",
        .path.display()
    )]
    TextRaggedRow {
        /// The source.
        path: PathBuf,
        /// Line of the offending row, 1-based.
        line: usize,
        /// Its length in cells.
        len: usize,
        /// The length of the first row.
        expected: usize,
        /// Line of the first row, 1-based.
        first_line: usize,
    },

    /// A blank line comes before a row of a text map: only trailing blank
    /// lines are ignored.
    #[error("{}:{line}: blank line before the end of the map, expected a row", .path.display())]
    TextBlankLine {
        /// The source.
        path: PathBuf,
        /// Line of the (first) blank line, 1-based.
        line: usize,
    },

    /// A text map file is not valid UTF-8.
    #[error(
        "{}:{line}:{column}: invalid UTF-8 at byte offset {offset}, expected a text map",
        .path.display()
    )]
    TextNotUtf8 {
        /// The file.
        path: PathBuf,
        /// Byte offset of the first invalid byte.
        offset: usize,
        /// Its line, 1-based.
        line: usize,
        /// Its column in characters, 1-based.
        column: usize,
    },

    // ---- PGM images ------------------------------------------------------
    /// A file does not start with a PGM magic number.
    #[error(
        "{}: byte offset 0: expected the PGM magic number `P5` or `P2`, found `{found}`",
        .path.display()
    )]
    PgmMagic {
        /// The source.
        path: PathBuf,
        /// The first bytes, escaped.
        found: String,
    },

    /// A PGM header ends early.
    #[error("{}: byte offset {offset}: header ends, expected {expected}", .path.display())]
    PgmTruncatedHeader {
        /// The source.
        path: PathBuf,
        /// Offset of the end of the data.
        offset: usize,
        /// What the header still needed.
        expected: &'static str,
    },

    /// A PGM header, or a plain (P2) raster, holds something unexpected.
    #[error("{}: byte offset {offset}: expected {expected}, found {found}", .path.display())]
    PgmSyntax {
        /// The source.
        path: PathBuf,
        /// Offset of what was found.
        offset: usize,
        /// What was expected.
        expected: &'static str,
        /// What was found, described.
        found: String,
    },

    /// A PGM maxval is 0 or above 65535.
    #[error("{}: byte offset {offset}: maxval {maxval}, expected 1 to 65535", .path.display())]
    PgmMaxval {
        /// The source.
        path: PathBuf,
        /// Offset of the maxval.
        offset: usize,
        /// The maxval found.
        maxval: u64,
    },

    /// A PGM width or height is zero.
    #[error(
        "{}: byte offset {offset}: image of {width}×{height} pixels, expected at least 1×1",
        .path.display()
    )]
    PgmZeroSize {
        /// The source.
        path: PathBuf,
        /// Offset of the width.
        offset: usize,
        /// The width found.
        width: u64,
        /// The height found.
        height: u64,
    },

    /// A binary (P5) raster is shorter than its header says.
    #[error(
        "{}: byte offset {offset}: pixel data truncated, expected {expected} bytes, found {found}",
        .path.display()
    )]
    PgmTruncatedData {
        /// The source.
        path: PathBuf,
        /// Offset where the raster starts.
        offset: usize,
        /// Bytes the header calls for.
        expected: u64,
        /// Bytes present.
        found: u64,
    },

    /// A plain (P2) raster has fewer samples than its header says.
    #[error(
        "{}: byte offset {offset}: pixel data truncated, expected {expected} samples, found {found}",
        .path.display()
    )]
    PgmTruncatedSamples {
        /// The source.
        path: PathBuf,
        /// Offset of the end of the data.
        offset: usize,
        /// Samples the header calls for.
        expected: u64,
        /// Samples present.
        found: u64,
    },

    /// A PGM sample exceeds the maxval.
    #[error("{}: byte offset {offset}: sample {sample}, expected at most maxval {maxval}", .path.display())]
    PgmSample {
        /// The source.
        path: PathBuf,
        /// Offset of the sample.
        offset: usize,
        /// The sample.
        sample: u64,
        /// The maxval.
        maxval: u16,
    },

    // ---- ROS map_server YAML --------------------------------------------
    /// A YAML line is outside the supported subset.
    #[error("{}:{line}: expected {expected}, found `{found}`", .path.display())]
    YamlSyntax {
        /// The YAML file.
        path: PathBuf,
        /// Line, 1-based.
        line: usize,
        /// What was expected.
        expected: &'static str,
        /// The text found.
        found: String,
    },

    /// A key the loader uses appears twice.
    #[error("{}:{line}: duplicate key `{key}`, first given on line {first_line}", .path.display())]
    YamlDuplicateKey {
        /// The YAML file.
        path: PathBuf,
        /// Line of the second occurrence, 1-based.
        line: usize,
        /// The key.
        key: &'static str,
        /// Line of the first occurrence, 1-based.
        first_line: usize,
    },

    /// A required key is absent.
    #[error("{}: missing required key `{key}`", .path.display())]
    YamlMissingKey {
        /// The YAML file.
        path: PathBuf,
        /// The key.
        key: &'static str,
    },

    /// A key has a value of the wrong kind or out of range.
    #[error("{}:{line}: invalid `{key}`: expected {expected}, found `{found}`", .path.display())]
    YamlValue {
        /// The YAML file.
        path: PathBuf,
        /// Line, 1-based.
        line: usize,
        /// The key.
        key: &'static str,
        /// What was expected.
        expected: &'static str,
        /// The value found.
        found: String,
    },

    /// `free_thresh` is not below `occupied_thresh`.
    #[error(
        "{}:{line}: free_thresh {free}, expected below occupied_thresh {occupied} (line {occupied_line})",
        .path.display()
    )]
    YamlThresholds {
        /// The YAML file.
        path: PathBuf,
        /// Line of `free_thresh`, 1-based.
        line: usize,
        /// Line of `occupied_thresh`, 1-based.
        occupied_line: usize,
        /// `free_thresh`.
        free: f64,
        /// `occupied_thresh`.
        occupied: f64,
    },

    /// The image named by a YAML file cannot be loaded.
    #[error("{}:{line}: cannot load the map image {}", .path.display(), .image.display())]
    RosImage {
        /// The YAML file.
        path: PathBuf,
        /// Line of the `image` key, 1-based.
        line: usize,
        /// The image path, resolved against the YAML file's folder.
        image: PathBuf,
        /// The cause.
        #[source]
        source: Box<GridError>,
    },

    // ---- values built in code -------------------------------------------
    /// Occupancy thresholds outside `0 <= free < occupied <= 1` (or NaN).
    #[error(
        "invalid occupancy thresholds free {free}, occupied {occupied}: expected 0 <= free < occupied <= 1"
    )]
    InvalidThresholds {
        /// The free threshold.
        free: f64,
        /// The occupied threshold.
        occupied: f64,
    },

    /// A world frame with a resolution that is not finite and positive, a
    /// non-finite origin or no cells.
    #[error(
        "invalid world frame: resolution {resolution}, origin ({x}, {y}, {yaw}), {rows}×{cols} cells, \
         expected a finite resolution > 0, a finite origin and at least one cell"
    )]
    InvalidFrame {
        /// The resolution.
        resolution: f64,
        /// Origin x.
        x: f64,
        /// Origin y.
        y: f64,
        /// Origin yaw.
        yaw: f64,
        /// Number of rows.
        rows: usize,
        /// Number of columns.
        cols: usize,
    },

    /// A [`GrayImage`](crate::GrayImage) built in code with a bad shape.
    #[error(
        "invalid image: {width}×{height} pixels, maxval {maxval}, {len} samples, \
         expected at least 1×1 pixels, maxval >= 1 and width × height samples"
    )]
    ImageShape {
        /// The width.
        width: usize,
        /// The height.
        height: usize,
        /// The maxval.
        maxval: u16,
        /// Number of samples given.
        len: usize,
    },

    /// A [`GrayImage`](crate::GrayImage) built in code with a sample above
    /// its maxval.
    #[error("invalid image: sample {sample} at index {index}, expected at most maxval {maxval}")]
    ImageSample {
        /// Row-major index of the sample.
        index: usize,
        /// The sample.
        sample: u16,
        /// The maxval.
        maxval: u16,
    },

    // ---- tiling -----------------------------------------------------------
    /// Tiling sizes that are zero, or a grid over [`MAX_CELLS`] cells.
    #[error(
        "cannot tile a {grid_rows}×{grid_cols} grid into {map_rows}×{map_cols} maps: \
         expected sizes of at least 1 and a grid of at most {MAX_CELLS} cells"
    )]
    TilingSize {
        /// Grid rows.
        grid_rows: usize,
        /// Grid columns.
        grid_cols: usize,
        /// Rows per map.
        map_rows: usize,
        /// Columns per map.
        map_cols: usize,
    },

    /// A grid that is not a whole number of maps.
    #[error(
        "a {grid_rows}×{grid_cols} grid is not a whole number of {map_rows}×{map_cols} maps, \
         expected multiples (pad it with Tiling::covering and Tiling::pad)"
    )]
    TilingNotMultiple {
        /// Grid rows.
        grid_rows: usize,
        /// Grid columns.
        grid_cols: usize,
        /// Rows per map.
        map_rows: usize,
        /// Columns per map.
        map_cols: usize,
    },

    /// A grid of another size than the tiling's.
    #[error(
        "grid of {rows}×{cols} cells, expected {expected_rows}×{expected_cols} (the tiling's size; at most that for padding)"
    )]
    TilingGridSize {
        /// Rows of the tiling.
        expected_rows: usize,
        /// Columns of the tiling.
        expected_cols: usize,
        /// Rows of the grid given.
        rows: usize,
        /// Columns of the grid given.
        cols: usize,
    },

    /// [`Tiling::assemble`](crate::Tiling::assemble) given the wrong number
    /// of maps.
    #[error("{found} maps, expected {expected} for this tiling")]
    TilingMapCount {
        /// Maps in the tiling.
        expected: usize,
        /// Maps given.
        found: usize,
    },

    /// [`Tiling::assemble`](crate::Tiling::assemble) given a map of the
    /// wrong size.
    #[error("map {map} of {rows}×{cols} cells, expected {expected_rows}×{expected_cols}")]
    TilingMapSize {
        /// The map's id.
        map: u32,
        /// Rows per map.
        expected_rows: usize,
        /// Columns per map.
        expected_cols: usize,
        /// Rows of the map given.
        rows: usize,
        /// Columns of the map given.
        cols: usize,
    },
}
