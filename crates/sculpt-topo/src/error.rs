//! The crate's one error type.

use sculpt_grid::{Cell, MapId};
use sculpt_harmonic::HarmonicError;

/// What kind of named item an error is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ItemKind {
    /// A via-point.
    ViaPoint,
    /// A visual feature.
    Feature,
}

impl std::fmt::Display for ItemKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ItemKind::ViaPoint => "via-point",
            ItemKind::Feature => "feature",
        })
    }
}

/// Why a world could not be built, or an operation on it failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TopoError {
    /// The world would take more memory than the limit allows.
    #[error(
        "the world is too large to build: {} maps, {} via-points, {} harmonic fields and up to {} controllers, estimated at {:.1} GB against a limit of {:.1} GB",
        estimate.maps, estimate.via_points, estimate.fields, estimate.pairs,
        estimate.bytes as f64 / 1e9, *limit as f64 / 1e9
    )]
    TooLarge {
        /// The estimate.
        estimate: crate::WorkEstimate,
        /// The limit in bytes.
        limit: u64,
    },
    /// The number of map grids does not match the tiling.
    #[error("expected {expected} maps for a {down}×{across} layout, got {got}")]
    MapCount {
        /// Maps the tiling needs.
        expected: usize,
        /// Maps rows of the layout.
        down: usize,
        /// Map columns of the layout.
        across: usize,
        /// Maps given.
        got: usize,
    },
    /// A map grid has another size than the tiling's maps.
    #[error(
        "map {map} is {got_rows}×{got_cols} but every map must be {rows}×{cols}: \
         all maps of a world have one size"
    )]
    MapSize {
        /// Index of the map.
        map: usize,
        /// Required rows.
        rows: usize,
        /// Required columns.
        cols: usize,
        /// Its rows.
        got_rows: usize,
        /// Its columns.
        got_cols: usize,
    },
    /// Two items of one kind share a name.
    #[error("duplicate {kind} name {name:?}: names must be unique")]
    DuplicateName {
        /// Via-point or feature.
        kind: ItemKind,
        /// The name.
        name: String,
    },
    /// A name is empty or has characters other than letters, digits, `_`, `-`.
    #[error("invalid {kind} name {name:?}: use letters, digits, '_' and '-'")]
    InvalidName {
        /// Via-point or feature.
        kind: ItemKind,
        /// The name.
        name: String,
    },
    /// An item lies outside every map.
    #[error("{kind} {name:?} at {cell} lies outside the {rows}×{cols} world")]
    OutsideWorld {
        /// Via-point or feature.
        kind: ItemKind,
        /// The name.
        name: String,
        /// Its cell (global).
        cell: Cell,
        /// World rows.
        rows: usize,
        /// World columns.
        cols: usize,
    },
    /// An item lies on an obstacle.
    #[error("{kind} {name:?} at {cell} lies on an obstacle: move it to a free cell")]
    OnObstacle {
        /// Via-point or feature.
        kind: ItemKind,
        /// The name.
        name: String,
        /// Its cell (global).
        cell: Cell,
    },
    /// Two via-points on one cell (they would be one state twice).
    #[error(
        "via-points {first:?} and {second:?} are both at {cell}: give each via-point its own cell"
    )]
    SharedCell {
        /// One name.
        first: String,
        /// The other.
        second: String,
        /// The cell.
        cell: Cell,
    },
    /// No item of that name.
    #[error("unknown {kind} {name:?}{hint}")]
    UnknownName {
        /// Via-point or feature.
        kind: ItemKind,
        /// The name asked for.
        name: String,
        /// ", did you mean …?" or a list of the known names.
        hint: String,
    },
    /// An id from another world, or an action not applicable at a state.
    #[error("action a^{to} is not applicable at via-point {from}: they share no map region")]
    NotApplicable {
        /// The state's name.
        from: String,
        /// The action's target name.
        to: String,
    },
    /// A parameter is out of range.
    #[error("invalid parameter {name} = {value}: {expected}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Value given.
        value: f64,
        /// What is accepted.
        expected: &'static str,
    },
    /// A line of a points list does not parse.
    #[error("{source_name}:{line}: {message}")]
    Points {
        /// Where the text came from (a file name, or `<points>`).
        source_name: String,
        /// 1-based line.
        line: usize,
        /// What was wrong and what was expected.
        message: String,
    },
    /// A map's harmonic solver failed.
    #[error("harmonic solver for map {map:?} failed")]
    Harmonic {
        /// The map.
        map: MapId,
        /// The cause.
        #[source]
        source: HarmonicError,
    },
    /// A controller between two connected via-points does not reach its goal
    /// (its field underflowed f64): the world cannot promise what its graph
    /// says, so it is refused rather than silently dropping the edge.
    #[error("controller a^{to} from {from} in map {map:?} does not reach its goal")]
    ControllerFailed {
        /// The start's name.
        from: String,
        /// The target's name.
        to: String,
        /// The map.
        map: MapId,
        /// The cause.
        #[source]
        source: HarmonicError,
    },
    /// An error of `sculpt-grid` (tiling, padding).
    #[error(transparent)]
    Grid(#[from] sculpt_grid::GridError),
}
