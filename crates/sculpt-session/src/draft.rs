//! A world being laid out: a map split into 50×50 maps with automatic
//! linkage via-points, to which a person adds via-points before choosing a
//! start and a target.

use std::fmt::Write as _;
use std::path::Path;

use sculpt_grid::{Cell, Grid, LoadOptions, Tiling, load_map};
use sculpt_topo::{PointSpec, WorkLimits, World, WorldConfig, auto_linkage_avoiding};

use crate::view::*;
use crate::{InvalidEdit, SessionError};

/// The size of the maps a draft's grid is split into (the paper's).
const MAP_SIZE: (usize, usize) = (50, 50);

/// A map without a task yet: the automatic linkage via-points and the
/// via-points a person placed.
#[derive(Debug)]
pub struct Draft {
    name: String,
    grid: Grid,
    tiling: Tiling,
    placed: Vec<PointSpec>,
    world: World,
    view: WorldView,
    revision: u64,
    limits: WorkLimits,
}

impl Draft {
    /// A draft on the map file at `path` (text, PGM or ROS map_server
    /// YAML; unknown cells are obstacles), read by the server itself: never
    /// call this with a path a client sent.
    ///
    /// # Errors
    /// The map not loading, or a world above the default work limits.
    pub fn from_map_file(path: &Path) -> Result<Draft, SessionError> {
        let loaded =
            load_map(path, &LoadOptions::default()).map_err(|cause| InvalidEdit::MapFile {
                path: path.to_path_buf(),
                cause,
            })?;
        // `maps/turtlebot3_world/map.yaml` is called after its folder.
        let stem = path.file_stem().and_then(|s| s.to_str());
        let folder = path
            .parent()
            .and_then(|p| p.file_name())
            .and_then(|s| s.to_str());
        let name = match (stem, folder) {
            (Some("map"), Some(folder)) => sanitise(folder),
            (Some(stem), _) => sanitise(stem),
            (None, _) => "map".into(),
        };
        Draft::from_grid(&name, loaded.grid, WorkLimits::DEFAULT)
    }

    /// A draft on a text map (`#` obstacle, `.` free, one line per row), as
    /// a client uploads it.
    ///
    /// # Errors
    /// The text not being a map, or a world above the default work limits.
    pub fn from_map_text(name: &str, text: &str) -> Result<Draft, SessionError> {
        Draft::from_map_text_within(name, text, &WorkLimits::DEFAULT)
    }

    /// [`Draft::from_map_text`], refusing worlds above `limits` (now and as
    /// via-points are added): a server's ceiling per session.
    ///
    /// # Errors
    /// As [`Draft::from_map_text`].
    pub fn from_map_text_within(
        name: &str,
        text: &str,
        limits: &WorkLimits,
    ) -> Result<Draft, SessionError> {
        let grid = Grid::parse_text(text).map_err(InvalidEdit::MapText)?;
        Draft::from_grid(&sanitise(name), grid, *limits)
    }

    fn from_grid(name: &str, grid: Grid, limits: WorkLimits) -> Result<Draft, SessionError> {
        let tiling = Tiling::covering(grid.rows(), grid.cols(), MAP_SIZE.0, MAP_SIZE.1)
            .map_err(InvalidEdit::Split)?;
        let world = build(&tiling, &grid, &[], &limits)?;
        let view = world_view(&world);
        Ok(Draft {
            name: name.to_string(),
            grid,
            tiling,
            placed: Vec::new(),
            world,
            view,
            revision: 0,
            limits,
        })
    }

    /// Places a via-point named `name` at global cell `[row, col]` (free,
    /// inside the map); the linkage via-points are placed again around it.
    ///
    /// # Errors
    /// A name already used or not of letters, digits, `_` and `-`; a cell
    /// outside the map or on an obstacle.
    pub fn add_via_point(&mut self, name: &str, cell: [usize; 2]) -> Result<(), SessionError> {
        if name.is_empty()
            || !name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(InvalidEdit::BadName(name.to_string()).into());
        }
        if self.world.via_points().iter().any(|v| v.name == name) {
            return Err(InvalidEdit::NameTaken(name.to_string()).into());
        }
        let at = Cell {
            row: cell[0],
            col: cell[1],
        };
        if !self.grid.contains(at) {
            return Err(InvalidEdit::Outside {
                cell,
                rows: self.grid.rows(),
                cols: self.grid.cols(),
            }
            .into());
        }
        if !self.grid.is_free(at) {
            return Err(InvalidEdit::Obstacle(cell).into());
        }
        let mut placed = self.placed.clone();
        placed.push(PointSpec {
            name: name.to_string(),
            cell: at,
        });
        let world = build(&self.tiling, &self.grid, &placed, &self.limits)?;
        self.view = world_view(&world);
        self.world = world;
        self.placed = placed;
        self.revision += 1;
        Ok(())
    }

    /// The work limits its world is built within (and its scenario should
    /// be parsed within: `Scenario::parse_uploaded_within`).
    pub fn limits(&self) -> WorkLimits {
        self.limits
    }

    /// The revision: 0 when opened, one more per via-point placed.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// The draft as a snapshot: the world (if `with_world`), no task,
    /// nothing learnt.
    pub fn snapshot(&self, with_world: bool) -> Snapshot {
        Snapshot {
            revision: self.revision,
            scenario: ScenarioView {
                name: self.name.clone(),
                description:
                    "a map being laid out: place via-points, then choose a start and a target"
                        .into(),
            },
            world: with_world.then(|| self.view.clone()),
            world_revision: self.revision,
            task: None,
            learning: None,
            timeline: TimelineView {
                steps: Vec::new(),
                redo: Vec::new(),
                can_undo: false,
            },
        }
    }

    /// The world as the snapshots draw it; it changes with every edit
    /// (its revision is the draft's).
    pub fn world_view(&self) -> &WorldView {
        &self.view
    }

    /// A self-contained scenario of this world with the task of reaching
    /// `target` from `start` (R = 1, P known, 0.995 per cell), to open with
    /// `sculpt_scenario::Scenario::parse_uploaded`.
    ///
    /// # Errors
    /// An unknown via-point name, or a target equal to the start.
    pub fn scenario_ron(&self, start: &str, target: &str) -> Result<String, SessionError> {
        for name in [start, target] {
            if self.world.via_point_id(name).is_err() {
                return Err(crate::session::unknown(
                    name,
                    self.world.via_points().iter().map(|v| &v.name),
                ));
            }
        }
        if start == target {
            return Err(InvalidEdit::TargetIsStart(target.to_string()).into());
        }
        let mut ron = String::new();
        let _ = writeln!(ron, "Scenario(\n    name: {:?},", self.name);
        ron.push_str("    world: Grid(\n        rows: [\n");
        for line in &self.view.grid {
            let _ = writeln!(ron, "            \"{line}\",");
        }
        let _ = writeln!(
            ron,
            "        ],\n        map_size: ({}, {}),\n        auto_linkage: false,\n        via_points: [",
            MAP_SIZE.0, MAP_SIZE.1
        );
        for v in self.world.via_points() {
            let _ = writeln!(
                ron,
                "            ({:?}, {}, {}),",
                v.name, v.cell.row, v.cell.col
            );
        }
        ron.push_str("        ],\n    ),\n");
        let _ = writeln!(
            ron,
            "    task: Task(start: {start:?}, target: ViaPoint({target:?})),\n    learning: Learning(probabilities: Known(LengthDecay(per_cell: 0.995))),\n    timeline: [Converge(\"initial\")],\n    expect: [(\"initial\", ReachesTarget)],\n)"
        );
        Ok(ron)
    }
}

/// The world of a draft: the placed via-points, then the linkage
/// via-points on the shared borders (avoiding the placed cells).
fn build(
    tiling: &Tiling,
    grid: &Grid,
    placed: &[PointSpec],
    limits: &WorkLimits,
) -> Result<World, SessionError> {
    // The padded grid alone is counted by the estimate: refuse before
    // padding a map too large for the limits (a 1 × 4 000 000 text map
    // pads to 50 × 4 000 000 cells).
    sculpt_topo::estimate_work(tiling, placed).check(limits)?;
    let taken: Vec<Cell> = placed.iter().map(|p| p.cell).collect();
    let padded = tiling.pad(grid).map_err(InvalidEdit::Split)?;
    let mut points = placed.to_vec();
    points.extend(auto_linkage_avoiding(&padded, tiling, &taken));
    Ok(World::split_within(
        tiling,
        grid,
        &points,
        &[],
        &WorldConfig::PAPER,
        limits,
    )?)
}

/// A file stem made into a scenario name.
fn sanitise(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '-'
            }
        })
        .collect();
    if s.is_empty() { "map".into() } else { s }
}

/// The world as the page draws it.
pub(crate) fn world_view(world: &World) -> WorldView {
    let grid = world.grid();
    let tiling = world.tiling();
    let rows = (0..grid.rows())
        .map(|r| {
            (0..grid.cols())
                .map(|c| {
                    if grid.is_free(Cell { row: r, col: c }) {
                        '.'
                    } else {
                        '#'
                    }
                })
                .collect()
        })
        .collect();
    let cell = |c: Cell| [c.row, c.col];
    WorldView {
        rows: grid.rows(),
        cols: grid.cols(),
        grid: rows,
        maps: tiling
            .map_ids()
            .map(|m| MapView {
                index: m.0 as usize,
                origin: cell(tiling.map_origin(m)),
                size: [tiling.map_rows(), tiling.map_cols()],
            })
            .collect(),
        via_points: world
            .via_points()
            .iter()
            .map(|v| ViaPointView {
                name: v.name.clone(),
                cell: cell(v.cell),
                linkage: v.is_linkage(),
                maps: v.maps.iter().map(|m| m.0 as usize).collect(),
            })
            .collect(),
        features: world
            .features()
            .iter()
            .map(|f| FeatureView {
                name: f.name.clone(),
                cell: cell(f.cell),
            })
            .collect(),
        pairs: world
            .edges()
            .iter()
            .map(|e| PairPathView {
                from: world.via_point(e.from).name.clone(),
                to: world.via_point(e.to).name.clone(),
                cells: e.cells.iter().map(|&c| cell(c)).collect(),
                length: e.length,
            })
            .collect(),
    }
}
