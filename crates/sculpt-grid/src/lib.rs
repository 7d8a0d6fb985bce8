//! Occupancy grid maps for sculpt: the grid, its loaders, world coordinates
//! and the tiling of a large grid into maps.
//!
//! A [`Grid`] is a rectangle of free and obstacle cells addressed as
//! [`Cell`]`{ row, col }`, with `(0, 0)` the top-left cell, rows growing
//! downwards and columns to the right. Cells have typed row-major indices
//! ([`CellIndex`]), and [`Grid::components`] labels the 4-connected
//! components of the free cells, which is what decides exactly whether a
//! harmonic controller can reach a goal.
//!
//! - Loading: [`load_map`] reads any supported format, chosen by extension;
//!   [`Grid::parse_text`], [`load_text`], [`GrayImage::parse_pgm`],
//!   [`read_pgm`], [`load_pgm`], [`RosMapMeta::parse`] and [`load_ros_yaml`]
//!   read one format each. Every error is a [`GridError`] naming the source
//!   and the place in it.
//! - World coordinates: [`WorldFrame`] maps cells to metres and back.
//! - Tiling: [`Tiling`] cuts a grid into maps (50×50 by default,
//!   [`DEFAULT_MAP_SIZE`]) identified by [`MapId`], converts cells between
//!   global and map-local coordinates, and lists the facing cells of each
//!   shared [`Border`].
//!
//! # Coordinates
//!
//! In a grid and in an image, row 0 is the top. In the world (metres), x
//! grows along the columns and y *upwards*, so row 0 has the largest y. As in
//! ROS map_server, the `origin` `(x, y, yaw)` is the pose of the lower-left
//! corner of the lower-left pixel (cell `(rows - 1, 0)`); the map is rotated
//! by `yaw` about that corner. The centre of cell `(row, col)` is, in the
//! map frame, `((col + 0.5) · resolution, (rows − row − 0.5) · resolution)`,
//! then moved by the origin pose. [`GridPoint`] gives continuous grid
//! coordinates (`row`, `col` in cells from the top-left corner). Details:
//! [`WorldFrame`].
//!
//! # Formats
//!
//! ## Text maps
//!
//! One line per row, top row first: `#` is an obstacle, `.` is free. Every
//! row is as long as the first. A `\r` before the line end (CRLF files) is
//! ignored; a line starting with `;` is a comment; empty lines at the end
//! are ignored (an empty line before a row is an error). Anything else,
//! spaces included, is an error naming `line:column`. [`Grid`]'s `Display`
//! prints this format. Details: [`Grid::parse_text`].
//!
//! ## PGM images
//!
//! Netpbm graymaps, binary `P5` and plain `P2`, maxval 1 to 65535 (one byte
//! per `P5` sample below 256, else two, big-endian), comments anywhere in the
//! header. They load as a [`GrayImage`], row 0 at the top, and become a grid
//! through an [`OccupancyRule`]. Where the Netpbm specification is
//! ambiguous (a comment right after the maxval), this crate reads as
//! libnetpbm does: the comment's line end is the single whitespace before
//! the raster. Details: [`GrayImage::parse_pgm`].
//!
//! ## ROS map_server maps
//!
//! A YAML file with `image`, `resolution`, `origin`, `negate`,
//! `occupied_thresh`, `free_thresh` and optionally `mode`, read by a small
//! parser for the flat subset of YAML that map_server files use: one
//! `key: value` per line, `#` comments, optional quotes around strings, and
//! one-line flow sequences `[a, b, c]`. Unknown keys are ignored, with their
//! values. The image path is relative to the YAML file's folder unless
//! absolute. Pixels become occupancy by map_server's rule: `p = (maxval −
//! value) / maxval` (or `value / maxval` with `negate`); `p >
//! occupied_thresh` is an obstacle, `p < free_thresh` free, and anything
//! between unknown; see [`MapMode`] for `scale` and `raw`. Unknown cells are
//! obstacles unless [`LoadOptions::unknown_as`] says otherwise. Details:
//! [`RosMapMeta`].
//!
//! # Example
//!
//! ```
//! use sculpt_grid::{Cell, Grid, MapId, Tiling, WorldFrame};
//!
//! let grid = Grid::parse_text("....\n.##.\n....\n....\n")?;
//! assert_eq!(grid.free_count(), 14);
//!
//! // Four 2×2 maps; cell (1, 2) is cell (1, 0) of the top-right map.
//! let tiling = Tiling::new(grid.rows(), grid.cols(), 2, 2)?;
//! assert_eq!(tiling.to_local(Cell::new(1, 2)), Some((MapId(1), Cell::new(1, 0))));
//! let maps = tiling.split(&grid)?;
//! assert_eq!(maps[1].to_string(), "..\n#.\n");
//! assert_eq!(tiling.assemble(&maps)?, grid);
//!
//! // 5 cm cells, the lower-left corner at (-10 m, -10 m).
//! let frame = WorldFrame::from_ros(0.05, [-10.0, -10.0, 0.0], grid.rows(), grid.cols())?;
//! let p = frame.cell_center_to_world(Cell::new(3, 0));
//! assert!((p.x + 9.975).abs() < 1e-12 && (p.y + 9.975).abs() < 1e-12);
//! assert_eq!(frame.world_to_cell(p), Some(Cell::new(3, 0)));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Loading a ROS map:
//!
//! ```
//! use sculpt_grid::{LoadOptions, MapFormat, load_map};
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/maps/turtlebot3_world/map.yaml");
//! let map = load_map(path, &LoadOptions::default())?;
//! assert_eq!(map.format, MapFormat::RosYaml);
//! assert_eq!((map.grid.rows(), map.grid.cols()), (384, 384));
//! assert_eq!(map.frame.map(|f| f.resolution()), Some(0.05));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

#[cfg(feature = "proptest")]
pub mod arbitrary;
mod error;
mod grid;
mod load;
mod pgm;
mod ros;
mod text;
mod tiling;
mod world;

pub use crate::error::GridError;
pub use crate::grid::{Cell, CellIndex, ComponentId, Components, Grid, MAX_CELLS, Occupancy};
pub use crate::load::{LoadOptions, LoadedMap, MapFormat, load_map};
pub use crate::pgm::{GrayImage, read_pgm};
pub use crate::ros::{
    MapMode, OccupancyRule, PixelClass, RosMap, RosMapMeta, UnknownAs, load_pgm, load_ros_yaml,
};
pub use crate::text::{TEXT_SOURCE_NAME, load_text};
pub use crate::tiling::{Adjacency, Border, DEFAULT_MAP_SIZE, MapId, Tiling};
pub use crate::world::{GridPoint, WorldFrame};
