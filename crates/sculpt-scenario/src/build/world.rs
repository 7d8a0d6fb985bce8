//! The world section: maps, via-points and features, each error at the
//! declaration it is about.

use std::path::{Path, PathBuf};

use sculpt_grid::{Grid, LoadOptions, Tiling, UnknownAs, load_map};
use sculpt_topo::{
    ItemKind, Layout, PointList, PointSpec, TopoError, WorkLimits, World, WorldConfig,
};

use crate::ScenarioError;
use crate::dto::{PointDto, WorldDto};
use crate::error::{Location, Places, Problem, normalise};

/// The largest map side a scenario may ask for: one harmonic factorization
/// per map, so maps far larger than the paper's 50×50 are slow and memory
/// hungry.
const MAX_MAP_SIDE: usize = 1000;

/// Where a via-point or feature was declared.
#[derive(Clone, Debug)]
enum Origin {
    /// A line of the points file (1-based line and column of the name).
    PointsFile(Location),
    /// An inline list entry, by its path in the scenario.
    Inline(String),
    /// Placed by `auto_linkage`.
    Linkage,
}

#[derive(Clone, Debug)]
struct Decl {
    kind: ItemKind,
    name: String,
    cell: (usize, usize),
    origin: Origin,
}

/// The points of a world with where each was declared, in the order the
/// world receives them.
#[derive(Default)]
struct Declared {
    list: PointList,
    decls: Vec<Decl>,
}

impl Declared {
    fn push(&mut self, kind: ItemKind, spec: PointSpec, origin: Origin) {
        self.decls.push(Decl {
            kind,
            name: spec.name.clone(),
            cell: (spec.cell.row, spec.cell.col),
            origin,
        });
        match kind {
            ItemKind::ViaPoint => self.list.via_points.push(spec),
            _ => self.list.features.push(spec),
        }
    }

    fn of(&self, kind: ItemKind, name: &str) -> impl Iterator<Item = &Decl> {
        let name = name.to_string();
        self.decls
            .iter()
            .filter(move |d| d.kind == kind && d.name == name)
    }
}

/// The folder a scenario's relative file names start from.
pub(super) fn dir_of(path: &Path) -> PathBuf {
    path.parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// Builds the world of `dto`.
pub(super) fn build_world(dto: &WorldDto, places: &Places<'_>) -> Result<World, ScenarioError> {
    for path in file_names(dto) {
        refuse_if_uploaded(places, &path)?;
    }
    match dto {
        WorldDto::Maps { .. } => maps_world(dto, places),
        WorldDto::Split { .. } => split_world(dto, places),
        WorldDto::Grid { .. } => grid_world(dto, places),
    }
}

fn maps_world(dto: &WorldDto, places: &Places<'_>) -> Result<World, ScenarioError> {
    let WorldDto::Maps {
        layout,
        maps,
        points,
        via_points,
        features,
        sensing_radius,
        max_memory_gb,
    } = dto
    else {
        unreachable!("called on Maps only");
    };
    let dir = dir_of(places.file);
    super::finite(
        places,
        "world.sensing_radius",
        "sensing_radius",
        *sensing_radius,
    )?;
    let grids = maps
        .iter()
        .enumerate()
        .map(|(i, m)| {
            load_grid(
                places,
                &dir,
                m,
                &format!("world.maps[{i}]"),
                &LoadOptions::default(),
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    let first = grids.first().ok_or_else(|| {
        places.invalid(
            "world.maps",
            Problem::Missing,
            "no map files",
            "list the maps row-major, one per layout position",
        )
    })?;
    let (rows, cols) = (first.rows(), first.cols());
    let layout_error = |message: String| {
        places.invalid(
            "world.layout",
            Problem::OutOfRange,
            message,
            "layout is (maps down, maps across)",
        )
    };
    let total = layout
        .0
        .checked_mul(rows)
        .zip(layout.1.checked_mul(cols))
        .ok_or_else(|| {
            layout_error(format!(
                "the layout {layout:?} of {rows}×{cols} maps is too large"
            ))
        })?;
    let tiling =
        Tiling::new(total.0, total.1, rows, cols).map_err(|e| layout_error(e.to_string()))?;
    let declared = declare(places, &dir, points, via_points, features)?;
    let config = WorldConfig {
        sensing_radius: *sensing_radius,
    };
    let limits = limits(places, *max_memory_gb)?;
    World::new_within(
        &tiling,
        &grids,
        &declared.list.via_points,
        &declared.list.features,
        &config,
        &limits,
    )
    .map_err(|e| world_error(places, &declared, e))
}

fn split_world(dto: &WorldDto, places: &Places<'_>) -> Result<World, ScenarioError> {
    let WorldDto::Split {
        map,
        map_size,
        auto_linkage,
        points,
        via_points,
        features,
        sensing_radius,
        unknown_as_free,
        max_memory_gb,
    } = dto
    else {
        unreachable!("called on Split only");
    };
    let dir = dir_of(places.file);
    let split = Splitting {
        map_size: *map_size,
        auto_linkage: *auto_linkage,
        sensing_radius: *sensing_radius,
        max_memory_gb: *max_memory_gb,
    };
    split.check(places)?;
    let options = LoadOptions {
        unknown_as: if *unknown_as_free {
            UnknownAs::Free
        } else {
            UnknownAs::Obstacle
        },
        ..LoadOptions::default()
    };
    let grid = load_grid(places, &dir, map, "world.map", &options)?;
    let declared = declare(places, &dir, points, via_points, features)?;
    split.world(places, &grid, declared)
}

fn grid_world(dto: &WorldDto, places: &Places<'_>) -> Result<World, ScenarioError> {
    let WorldDto::Grid {
        rows,
        map_size,
        auto_linkage,
        via_points,
        features,
        sensing_radius,
        max_memory_gb,
    } = dto
    else {
        unreachable!("called on Grid only");
    };
    let split = Splitting {
        map_size: *map_size,
        auto_linkage: *auto_linkage,
        sensing_radius: *sensing_radius,
        max_memory_gb: *max_memory_gb,
    };
    split.check(places)?;
    let grid = grid_of_rows(places, rows)?;
    let declared = declare(places, Path::new("."), &None, via_points, features)?;
    split.world(places, &grid, declared)
}

/// The grid of a `Grid` world's text rows, each error at its row.
fn grid_of_rows(places: &Places<'_>, rows: &[String]) -> Result<Grid, ScenarioError> {
    let hint = "a row is one character per cell: '#' an obstacle, '.' free";
    let Some(first) = rows.first() else {
        return Err(places.invalid(
            "world.rows",
            Problem::Missing,
            "no rows: the grid is empty",
            hint,
        ));
    };
    let width = first.chars().count();
    for (i, row) in rows.iter().enumerate() {
        let at = format!("world.rows[{i}]");
        if let Some((j, c)) = row.chars().enumerate().find(|&(_, c)| c != '#' && c != '.') {
            return Err(places.invalid(
                &at,
                Problem::BadGrid,
                format!("row {i} has {c:?} at column {}: expected '#' or '.'", j + 1),
                hint,
            ));
        }
        let found = row.chars().count();
        if found == 0 {
            return Err(places.invalid(&at, Problem::BadGrid, format!("row {i} is empty"), hint));
        }
        if found != width {
            return Err(places.invalid(
                &at,
                Problem::BadGrid,
                format!("row {i} has {found} cells, but row 0 has {width}: every row has as many"),
                hint,
            ));
        }
    }
    // The text map format's own parser, on rows now known to be plain.
    Grid::parse_text(&rows.join("\n"))
        .map_err(|e| places.caused("world.rows", "the grid cannot be made", e))
}

/// How a `Split` or `Grid` world's one grid becomes maps.
struct Splitting {
    map_size: (usize, usize),
    auto_linkage: bool,
    sensing_radius: f64,
    max_memory_gb: Option<f64>,
}

impl Splitting {
    /// The sensing radius and the map size, before any grid is read.
    fn check(&self, places: &Places<'_>) -> Result<(), ScenarioError> {
        super::finite(
            places,
            "world.sensing_radius",
            "sensing_radius",
            self.sensing_radius,
        )?;
        let map_size = self.map_size;
        for (side, value) in [("rows", map_size.0), ("columns", map_size.1)] {
            if !(1..=MAX_MAP_SIDE).contains(&value) {
                return Err(places.invalid(
                    "world.map_size",
                    Problem::OutOfRange,
                    format!("map_size {map_size:?}: {side} must be 1 to {MAX_MAP_SIDE} cells"),
                    "map_size is (rows, columns) of each map; the paper's maps are (50, 50)",
                ));
            }
        }
        Ok(())
    }

    /// `grid` split into maps of `map_size` (padded with obstacles at the
    /// bottom and right), the declared points then the linkage points:
    /// [`World::lay_out`], the routine an advisor's drafts use too.
    fn world(
        &self,
        places: &Places<'_>,
        grid: &Grid,
        mut declared: Declared,
    ) -> Result<World, ScenarioError> {
        let layout = Layout {
            map_size: self.map_size,
            auto_linkage: self.auto_linkage,
            config: WorldConfig {
                sensing_radius: self.sensing_radius,
            },
            limits: limits(places, self.max_memory_gb)?,
        };
        let (vias, feats) = (&declared.list.via_points, &declared.list.features);
        let failed = match World::lay_out(grid, vias, feats, &layout) {
            Ok(laid) => return Ok(laid.world),
            Err(failed) => *failed,
        };
        if let TopoError::Grid(e) = failed.error {
            return Err(places.caused("world.map_size", "the map cannot be split", e));
        }
        for spec in failed.linkage {
            declared.push(ItemKind::ViaPoint, spec, Origin::Linkage);
        }
        Err(world_error(places, &declared, failed.error))
    }
}

/// The work limit: `world.max_memory_gb`, or [`WorkLimits::DEFAULT`].
fn limits(places: &Places<'_>, max_memory_gb: Option<f64>) -> Result<WorkLimits, ScenarioError> {
    let ceiling = places.ceiling;
    let default = ceiling.unwrap_or(WorkLimits::DEFAULT);
    match max_memory_gb {
        None => Ok(default),
        // A scenario from a client may lower the limit, never raise it: the
        // server's memory is not the client's to spend.
        // (The default written as 8.6 GB is 8 GiB = 8.59 GB: 1 % slack.)
        Some(gb) if ceiling.is_some_and(|c| gb * 1e9 > 1.01 * c.max_bytes as f64) => {
            let top = default.max_bytes as f64 / 1e9;
            Err(places.invalid(
                "world.max_memory_gb", Problem::Conflict,
                format!(
                    "max_memory_gb = {gb}: an uploaded scenario cannot raise the work limit above the server's {top:.1} GB"
                ),
                "leave max_memory_gb out, or run the scenario from a file with cargo xtask run",
            ))
        }
        Some(gb) if gb.is_finite() && gb > 0.0 => Ok(WorkLimits {
            max_bytes: ((gb * 1e9) as u64).min(ceiling.map_or(u64::MAX, |c| c.max_bytes)),
        }),
        Some(gb) => Err(places.invalid(
            "world.max_memory_gb",
            Problem::OutOfRange,
            format!("max_memory_gb = {gb}: expected a finite number of gigabytes > 0"),
            "the default is 8.6 (8 GiB); the estimate is printed when a world is refused",
        )),
    }
}

fn load_grid(
    places: &Places<'_>,
    dir: &Path,
    name: &str,
    path: &str,
    options: &LoadOptions,
) -> Result<Grid, ScenarioError> {
    refuse_if_uploaded(places, path)?;
    let file = normalise(&dir.join(name));
    load_map(&file, options).map(|m| m.grid).map_err(|e| {
        places.caused(
            path,
            format!("map file {} does not load", file.display()),
            e,
        )
    })
}

/// The paths of the file names a world section gives, in order.
fn file_names(dto: &WorldDto) -> Vec<String> {
    let (mut names, points) = match dto {
        WorldDto::Maps { maps, points, .. } => (
            (0..maps.len())
                .map(|i| format!("world.maps[{i}]"))
                .collect(),
            points,
        ),
        WorldDto::Split { points, .. } => (vec!["world.map".to_string()], points),
        WorldDto::Grid { .. } => return Vec::new(),
    };
    names.extend(points.as_ref().map(|_| "world.points.0".to_string()));
    names
}

/// A file name, written at `path`, in a scenario that may not read files.
fn refuse_if_uploaded(places: &Places<'_>, path: &str) -> Result<(), ScenarioError> {
    if places.reads_files {
        return Ok(());
    }
    Err(places.invalid(
        path,
        Problem::NamesAFile,
        "an uploaded scenario cannot name files: the advisor never reads a path given by a client",
        "embed the map as world: Grid(rows: [...], ...) — the advisor's Save writes such scenarios",
    ))
}

/// The points file, then the inline via-points and features, each with
/// where it was declared.
fn declare(
    places: &Places<'_>,
    dir: &Path,
    file: &Option<String>,
    via_points: &[PointDto],
    features: &[PointDto],
) -> Result<Declared, ScenarioError> {
    let mut declared = Declared::default();
    if let Some(name) = file {
        refuse_if_uploaded(places, "world.points.0")?;
        read_points_file(places, &normalise(&dir.join(name)), &mut declared)?;
    }
    for (list, kind, key) in [
        (via_points, ItemKind::ViaPoint, "via_points"),
        (features, ItemKind::Feature, "features"),
    ] {
        for (i, (name, row, col)) in list.iter().enumerate() {
            let origin = Origin::Inline(format!("world.{key}[{i}]"));
            declared.push(kind, PointSpec::new(name.clone(), *row, *col), origin);
        }
    }
    Ok(declared)
}

fn read_points_file(
    places: &Places<'_>,
    file: &Path,
    declared: &mut Declared,
) -> Result<(), ScenarioError> {
    let text = std::fs::read_to_string(file).map_err(|e| {
        places.caused(
            "world.points.0",
            format!("cannot read the points file {}", file.display()),
            e,
        )
    })?;
    let list = PointList::parse(&text, &file.display().to_string()).map_err(|e| match e {
        TopoError::Points { line, message, .. } => ScenarioError::Invalid {
            location: Location {
                file: file.to_path_buf(),
                line,
                column: 1,
            },
            problem: Box::new(Problem::Load),
            message,
            hint: "each line is `via NAME ROW COL` or `feature NAME ROW COL`; `#` starts a comment"
                .into(),
            source: None,
        },
        e => places.caused("world.points.0", "the points file does not parse", e),
    })?;
    // The same lines PointList::parse reads, for the place of each name.
    let mut lines = text.lines().enumerate().filter_map(|(i, raw)| {
        let trimmed = raw.trim();
        let mut fields = trimmed.split_whitespace();
        let (first, name) = (fields.next()?, fields.next()?);
        let after = raw.find(first).map_or(0, |b| b + first.len());
        let column = raw[after..]
            .find(name)
            .map_or(1, |b| raw[..after + b].chars().count() + 1);
        (!trimmed.starts_with('#')).then(|| (trimmed.starts_with("via"), i + 1, column))
    });
    let mut vias = list.via_points.into_iter();
    let mut feats = list.features.into_iter();
    for (is_via, line, column) in lines.by_ref() {
        let (kind, spec) = if is_via {
            (ItemKind::ViaPoint, vias.next())
        } else {
            (ItemKind::Feature, feats.next())
        };
        let origin = Origin::PointsFile(Location {
            file: file.to_path_buf(),
            line,
            column,
        });
        if let Some(spec) = spec {
            declared.push(kind, spec, origin);
        }
    }
    Ok(())
}

fn place(places: &Places<'_>, d: &Decl) -> Location {
    match &d.origin {
        Origin::PointsFile(at) => at.clone(),
        Origin::Inline(path) => places.location(path),
        Origin::Linkage => places.location("world.auto_linkage"),
    }
}

fn at(
    places: &Places<'_>,
    d: Option<&Decl>,
    problem: Problem,
    message: String,
    hint: String,
) -> ScenarioError {
    ScenarioError::Invalid {
        location: d.map_or_else(|| places.location("world"), |d| place(places, d)),
        problem: Box::new(problem),
        message,
        hint,
        source: None,
    }
}

/// A world's refusal, at the declaration or the value it is about.
fn world_error(places: &Places<'_>, declared: &Declared, e: TopoError) -> ScenarioError {
    let message = e.to_string();
    match &e {
        TopoError::TooLarge { .. } => places.invalid(
            "world", Problem::TooLarge,
            message,
            "use larger maps or fewer via-points, or raise world.max_memory_gb if the machine has the memory",
        ),
        TopoError::DuplicateName { kind, name } => {
            let mut found = declared.of(*kind, name);
            let (first, second) = (found.next(), found.next());
            let hint = first.map_or_else(String::new, |f| {
                format!("the first {name:?} is declared at {}", place(places, f))
            });
            at(places, second.or(first), Problem::Duplicate, message, hint)
        }
        TopoError::InvalidName { kind, name } => at(
            places,
            declared.of(*kind, name).next(),
            Problem::BadPoint,
            message,
            "a name is ASCII letters, digits, '_' and '-', with no spaces".into(),
        ),
        TopoError::OutsideWorld {
            kind, name, cell, ..
        }
        | TopoError::OnObstacle { kind, name, cell } => {
            let d = declared
                .of(*kind, name)
                .find(|d| d.cell == (cell.row, cell.col));
            let hint = "cells are (row, col) in the whole world, (0, 0) at the top left";
            at(places, d, Problem::BadPoint, message, hint.into())
        }
        TopoError::SharedCell { first, second, .. } => {
            let mut both: Vec<&Decl> = declared.of(ItemKind::ViaPoint, first).collect();
            both.extend(declared.of(ItemKind::ViaPoint, second));
            let (earlier, later) = (
                both.iter().min_by_key(|d| order(declared, d)),
                both.iter().max_by_key(|d| order(declared, d)),
            );
            let hint = earlier.map_or_else(String::new, |d| {
                format!("{:?} is declared at {}", d.name, place(places, d))
            });
            at(places, later.copied(), Problem::Duplicate, message, hint)
        }
        TopoError::MapCount { expected, .. } => places.invalid(
            "world.maps", Problem::OutOfRange,
            message,
            format!("list {expected} map files, row-major, one per layout position"),
        ),
        TopoError::MapSize { map, .. } => {
            places.invalid(&format!("world.maps[{map}]"), Problem::BadGrid, message, "")
        }
        TopoError::InvalidParameter { name, .. } => {
            places.invalid(&format!("world.{name}"), Problem::OutOfRange, message, "")
        }
        TopoError::Grid(_) => places.caused("world", "the maps cannot be laid out", e),
        _ => places.world(e),
    }
}

fn order(declared: &Declared, d: &Decl) -> usize {
    declared
        .decls
        .iter()
        .position(|x| std::ptr::eq(x, d))
        .unwrap_or(usize::MAX)
}
