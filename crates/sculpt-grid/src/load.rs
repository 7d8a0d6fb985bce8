//! One entry point for every map format: [`load_map`] dispatches on the file
//! extension.

use std::path::Path;

use crate::error::GridError;
use crate::grid::Grid;
use crate::ros::{OccupancyRule, RosMapMeta, UnknownAs, load_pgm, load_ros_yaml};
use crate::text::load_text;
use crate::world::WorldFrame;

/// How maps are read.
#[derive(Clone, Copy, PartialEq, Debug, Default)]
pub struct LoadOptions {
    /// What cells that are neither free nor occupied become. By default,
    /// obstacles.
    pub unknown_as: UnknownAs,
    /// How a PGM file without YAML metadata is read. By default, map_server's
    /// trinary rule, not negated, with thresholds 0.65 and 0.196. A ROS YAML
    /// file brings its own rule.
    pub pgm_rule: OccupancyRule,
}

/// A map file format, known from the file extension.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum MapFormat {
    /// `.txt`, `.map`, no extension, or any other: the text format.
    Text,
    /// `.pgm`: a PGM image, read with [`LoadOptions::pgm_rule`].
    Pgm,
    /// `.yaml` or `.yml`: ROS map_server metadata naming a PGM image.
    RosYaml,
}

impl MapFormat {
    /// The format of `path`, by its extension (ignoring case).
    pub fn of_path(path: impl AsRef<Path>) -> MapFormat {
        let ext = path
            .as_ref()
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("yaml" | "yml") => MapFormat::RosYaml,
            Some("pgm") => MapFormat::Pgm,
            _ => MapFormat::Text,
        }
    }
}

/// A map loaded by [`load_map`].
#[derive(Clone, Debug)]
pub struct LoadedMap {
    /// The occupancy grid.
    pub grid: Grid,
    /// The format it was read as.
    pub format: MapFormat,
    /// World coordinates of its cells, when the file gives them (ROS YAML).
    /// Use [`WorldFrame::unit`] otherwise.
    pub frame: Option<WorldFrame>,
    /// The ROS metadata, for ROS YAML.
    pub meta: Option<RosMapMeta>,
}

/// Loads a map of any supported format, chosen by [`MapFormat::of_path`]:
/// `.yaml`/`.yml` as ROS map_server metadata ([`load_ros_yaml`]), `.pgm` as
/// an image ([`load_pgm`]), anything else as a text map ([`load_text`]).
///
/// # Errors
/// Those of the loader used.
pub fn load_map(path: impl AsRef<Path>, options: &LoadOptions) -> Result<LoadedMap, GridError> {
    let path = path.as_ref();
    let format = MapFormat::of_path(path);
    Ok(match format {
        MapFormat::Text => LoadedMap {
            grid: load_text(path)?,
            format,
            frame: None,
            meta: None,
        },
        MapFormat::Pgm => LoadedMap {
            grid: load_pgm(path, options)?,
            format,
            frame: None,
            meta: None,
        },
        MapFormat::RosYaml => {
            let ros = load_ros_yaml(path, options)?;
            LoadedMap {
                grid: ros.grid,
                format,
                frame: Some(ros.frame),
                meta: Some(ros.meta),
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_from_extension() {
        assert_eq!(MapFormat::of_path("a/map.yaml"), MapFormat::RosYaml);
        assert_eq!(MapFormat::of_path("MAP.YML"), MapFormat::RosYaml);
        assert_eq!(MapFormat::of_path("map.Pgm"), MapFormat::Pgm);
        assert_eq!(MapFormat::of_path("map.txt"), MapFormat::Text);
        assert_eq!(MapFormat::of_path("map.map"), MapFormat::Text);
        assert_eq!(MapFormat::of_path("map"), MapFormat::Text);
        assert_eq!(MapFormat::of_path("dir.yaml/map"), MapFormat::Text);
    }
}
