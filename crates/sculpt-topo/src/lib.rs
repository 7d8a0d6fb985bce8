//! The topological world of sculpt: the paper's abstract state space.
//!
//! A [`World`] is a set of maps of one size (50×50 by default) tiling a
//! global grid, named **via-points** at global cells, and visual
//! **features**. Each via-point `t` has one harmonic controller `a^t`;
//! it is applicable at `s` when `s` and `t` share a map region (see
//! [`World`] for the exact rule, including the one-cell halo that lets a
//! **linkage** via-point on a shared border belong to both maps). The
//! applicable pairs, each with its geometric path, form the connectivity
//! graph, exposed both pair by pair ([`World::edge`]) and as a compact
//! CSR layout for learners ([`World::csr`]).
//!
//! - [`PointList::parse`] reads a small `via NAME ROW COL` /
//!   `feature NAME ROW COL` list (no I/O here: pass the text).
//! - [`auto_linkage`] places linkage via-points on the shared borders of a
//!   world split from one grid.
//! - [`line_of_sight`] and [`FeatureModel`]: which via-points see which
//!   features, as the robot discovers them.
//! - [`Simulator`]: seeded, documented execution models
//!   ([`ExecutionModel`]) to learn `P(t | s, a^t)` from, and a
//!   deterministic mode for exact reproductions.
//!
//! # Example
//! ```
//! use sculpt_grid::{Grid, Tiling};
//! use sculpt_topo::{ExecutionModel, PointSpec, Simulator, World, WorldConfig};
//!
//! // Two 4×4 maps side by side; a wall splits the right one.
//! let grid = Grid::parse_text("....#..#\n......##\n.....#..\n.......#\n")?;
//! let via = [PointSpec::new("a", 0, 0), PointSpec::new("door", 3, 3), PointSpec::new("b", 3, 6)];
//! let world = World::split(&grid, 4, 4, &via, &[], &WorldConfig::PAPER)?;
//! let (a, door, b) = (world.via_point_id("a")?, world.via_point_id("door")?, world.via_point_id("b")?);
//! assert!(world.via_point(door).is_linkage()); // on the border: in both maps
//! assert!(world.is_applicable(a, door.action()));
//! assert!(!world.is_applicable(a, b.action())); // no common map
//! assert_eq!(world.fewest_hops(a, b), Some(vec![a, door, b]));
//!
//! let mut sim = Simulator::new(&world, ExecutionModel::Deterministic, 7)?;
//! let outcome = sim.execute(a, door.action())?;
//! assert!(outcome.success && outcome.at == door);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod error;
mod layout;
mod limits;
mod points;
mod sim;
mod visibility;
mod world;

pub use crate::error::{ItemKind, TopoError};
pub use crate::layout::{LaidOut, Layout, LayoutError};
pub use crate::limits::{WorkEstimate, WorkLimits, estimate_work};
pub use crate::points::{PointList, PointSpec};
pub use crate::sim::{ExecutionModel, Outcome, Simulator};
pub use crate::visibility::{FeatureModel, line_of_sight};
pub use crate::world::{
    ActionId, Csr, Edge, Feature, FeatureId, HINTED_NAME_LEN, ViaPoint, ViaPointId, World,
    WorldConfig, WorldMemory, auto_linkage, auto_linkage_avoiding, closest_names,
};
