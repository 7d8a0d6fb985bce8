//! A world being laid out: a map split into 50×50 maps with automatic
//! linkage via-points, to which a person adds via-points before choosing a
//! start and a target.

use std::path::Path;

use sculpt_grid::{Cell, Grid, LoadOptions, load_map};
use sculpt_scenario::{NamedCheck, Scenario};
use sculpt_topo::{ExecutionModel, Layout, PointSpec, TopoError, WorkLimits, World, WorldConfig};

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
        let world = build(&grid, &[], &limits)?;
        let view = world_view(&world);
        Ok(Draft {
            name: name.to_string(),
            grid,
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
        let world = build(&self.grid, &placed, &self.limits)?;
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

    /// The scenario of this world with the task of reaching `target` from
    /// `start` (R = 1, P known, 0.995 per cell, one `Converge("initial")`
    /// expected to reach the target), self-contained (its world inline),
    /// built by [`sculpt_scenario::ScenarioBuilder`] within the draft's
    /// limits: no scenario text is written.
    ///
    /// # Errors
    /// An unknown via-point name, or a target equal to the start; the
    /// scenario's validation.
    pub fn scenario(&self, start: &str, target: &str) -> Result<Scenario, SessionError> {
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
        let mut builder = Scenario::builder(&self.name).grid(&self.grid, MAP_SIZE);
        for v in self.world.via_points() {
            builder = builder.via_point(&v.name, v.cell.row, v.cell.col);
        }
        Ok(builder
            .reach(start, target)
            .known(&ExecutionModel::LengthDecay { per_cell: 0.995 })
            .converge("initial")
            .expect("initial", NamedCheck::ReachesTarget)
            .within(self.limits)
            .build()?)
    }
}

/// The world of a draft: the placed via-points, then the linkage
/// via-points on the shared borders (avoiding the placed cells), laid out
/// by the routine scenario files use ([`World::lay_out`]).
fn build(grid: &Grid, placed: &[PointSpec], limits: &WorkLimits) -> Result<World, SessionError> {
    let layout = Layout {
        map_size: MAP_SIZE,
        auto_linkage: true,
        config: WorldConfig::PAPER,
        limits: *limits,
    };
    match World::lay_out(grid, placed, &[], &layout) {
        Ok(laid) => Ok(laid.world),
        Err(failed) => match failed.error {
            TopoError::Grid(e) => Err(InvalidEdit::Split(e).into()),
            e => Err(e.into()),
        },
    }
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
