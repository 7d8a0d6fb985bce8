//! The TurtleBot3 world map (`scenarios/maps/turtlebot3_world`): loading,
//! occupancy counts cross-checked against an independent reading of the PGM,
//! and world coordinates on its metadata.

use std::path::PathBuf;

use nalgebra::{Isometry2, Point2, Vector2};
use sculpt_grid::{
    Cell, GrayImage, GridPoint, LoadOptions, MapFormat, MapMode, Occupancy, OccupancyRule,
    UnknownAs, WorldFrame, load_map, load_pgm, load_ros_yaml, read_pgm,
};

fn map_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/maps/turtlebot3_world")
}

// Counted independently of this crate, by a few lines of Python reading the
// raster bytes after the header of map.pgm: value 0 (p = 1) → occupied,
// 254 (p ≈ 0.004) → free, 205 (p ≈ 0.1961 ≥ 0.196) → unknown.
const FREE: usize = 7939;
const OCCUPIED: usize = 795;
const UNKNOWN: usize = 138_722;

#[test]
fn loads_with_the_yaml_metadata() {
    let map = load_ros_yaml(map_dir().join("map.yaml"), &LoadOptions::default()).unwrap();
    assert_eq!((map.grid.rows(), map.grid.cols()), (384, 384));
    assert_eq!(map.meta.resolution, 0.05);
    assert_eq!(map.meta.origin, [-10.0, -10.0, 0.0]);
    assert_eq!(map.meta.rule, OccupancyRule::default());
    assert_eq!(map.meta.rule.mode, MapMode::Trinary);
    assert_eq!(map.meta.image, map_dir().join("map.pgm"));
    assert_eq!(map.frame.resolution(), 0.05);
    assert_eq!((map.frame.rows(), map.frame.cols()), (384, 384));

    assert_eq!(map.grid.free_count(), FREE);
    assert_eq!(map.grid.len() - map.grid.free_count(), OCCUPIED + UNKNOWN);
    // Also from the Python reading: free cells span rows 132..=233 and
    // columns 143..=251, the first in row-major order is (132, 185), and they
    // form 4 components (7936 cells and three single cells).
    let free: Vec<Cell> = map.grid.free_cells().collect();
    assert_eq!(free[0], Cell::new(132, 185));
    assert_eq!(free.iter().map(|c| c.row).min(), Some(132));
    assert_eq!(free.iter().map(|c| c.row).max(), Some(233));
    assert_eq!(free.iter().map(|c| c.col).min(), Some(143));
    assert_eq!(free.iter().map(|c| c.col).max(), Some(251));
    let comps = map.grid.components();
    let mut sizes: Vec<usize> = (0..comps.count() as u32)
        .map(|i| comps.size(sculpt_grid::ComponentId(i)))
        .collect();
    sizes.sort_unstable();
    assert_eq!(sizes, [1, 1, 1, 7936]);
}

#[test]
fn unknown_as_free() {
    let options = LoadOptions {
        unknown_as: UnknownAs::Free,
        ..LoadOptions::default()
    };
    let map = load_ros_yaml(map_dir().join("map.yaml"), &options).unwrap();
    assert_eq!(map.grid.free_count(), FREE + UNKNOWN);
    assert_eq!(map.grid.get(Cell::new(183, 197)), Some(Occupancy::Obstacle));
}

#[test]
fn raw_image_values() {
    let img: GrayImage = read_pgm(map_dir().join("map.pgm")).unwrap();
    assert_eq!((img.width(), img.height(), img.maxval()), (384, 384, 255));
    let count = |v| img.pixels().iter().filter(|&&s| s == v).count();
    assert_eq!(
        (count(254), count(0), count(205)),
        (FREE, OCCUPIED, UNKNOWN)
    );
    assert_eq!(img.get(0, 0), Some(205));
    assert_eq!(img.get(200, 200), Some(254));
    assert_eq!(img.get(183, 197), Some(0));
}

#[test]
fn load_map_dispatches_on_the_extension() {
    let options = LoadOptions::default();
    let yaml = load_map(map_dir().join("map.yaml"), &options).unwrap();
    assert_eq!(yaml.format, MapFormat::RosYaml);
    let frame = yaml.frame.unwrap();
    assert_eq!(frame.resolution(), 0.05);
    assert_eq!(yaml.meta.unwrap().origin, [-10.0, -10.0, 0.0]);

    // The bare image, with the default rule, is the same grid without a frame.
    let pgm = load_map(map_dir().join("map.pgm"), &options).unwrap();
    assert_eq!(pgm.format, MapFormat::Pgm);
    assert!(pgm.frame.is_none() && pgm.meta.is_none());
    assert_eq!(pgm.grid, yaml.grid);
    assert_eq!(
        load_pgm(map_dir().join("map.pgm"), &options).unwrap(),
        yaml.grid
    );
}

#[test]
fn world_coordinates_on_its_metadata() {
    let map = load_ros_yaml(map_dir().join("map.yaml"), &LoadOptions::default()).unwrap();
    let f = map.frame;
    let close = |p: Point2<f64>, x: f64, y: f64| (p - Point2::new(x, y)).norm() < 1e-9;

    // The origin is the lower-left corner of the lower-left pixel; the map
    // is 384 × 0.05 = 19.2 m wide and high.
    assert!(close(
        f.grid_point_to_world(GridPoint {
            row: 384.0,
            col: 0.0
        }),
        -10.0,
        -10.0
    ));
    assert!(close(
        f.grid_point_to_world(GridPoint { row: 0.0, col: 0.0 }),
        -10.0,
        9.2
    ));
    assert!(close(
        f.grid_point_to_world(GridPoint {
            row: 0.0,
            col: 384.0
        }),
        9.2,
        9.2
    ));
    assert!(close(
        f.cell_center_to_world(Cell::new(383, 0)),
        -9.975,
        -9.975
    ));
    assert!(close(
        f.cell_center_to_world(Cell::new(0, 0)),
        -9.975,
        9.175
    ));
    assert!(close(
        f.cell_center_to_world(Cell::new(0, 383)),
        9.175,
        9.175
    ));
    // The world origin (0, 0) is 10 m = 200 cells right of and above the
    // corner: the lower-left corner of cell (183, 200).
    assert_eq!(
        f.world_to_cell(Point2::new(0.0, 0.0)),
        Some(Cell::new(183, 200))
    );
    assert_eq!(
        f.world_to_cell(Point2::new(-10.0, -10.0)),
        Some(Cell::new(383, 0))
    );
    assert_eq!(f.world_to_cell(Point2::new(-10.001, 0.0)), None);
    assert_eq!(f.world_to_cell(Point2::new(0.0, 9.21)), None);

    for cell in (0..384).flat_map(|r| (0..384).map(move |c| Cell::new(r, c))) {
        let p = f.cell_center_to_world(cell);
        assert_eq!(f.world_to_cell(p), Some(cell));
        let g = f.world_to_grid_point(p);
        assert!((g.row - (cell.row as f64 + 0.5)).abs() < 1e-9);
        assert!((g.col - (cell.col as f64 + 0.5)).abs() < 1e-9);
    }
}

#[test]
fn world_coordinates_with_yaw() {
    let yaw = 0.3_f64;
    let f = WorldFrame::from_ros(0.05, [-10.0, -10.0, yaw], 384, 384).unwrap();
    assert_eq!(
        *f.origin(),
        Isometry2::new(Vector2::new(-10.0, -10.0), yaw),
        "origin pose from [x, y, yaw]"
    );
    // The lower-left corner stays at the origin; the lower-right corner is
    // 19.2 m along the rotated x axis, the upper-left 19.2 m along rotated y.
    let (s, c) = yaw.sin_cos();
    let lower_right = f.grid_point_to_world(GridPoint {
        row: 384.0,
        col: 384.0,
    });
    assert!((lower_right - Point2::new(-10.0 + 19.2 * c, -10.0 + 19.2 * s)).norm() < 1e-9);
    let upper_left = f.grid_point_to_world(GridPoint { row: 0.0, col: 0.0 });
    assert!((upper_left - Point2::new(-10.0 - 19.2 * s, -10.0 + 19.2 * c)).norm() < 1e-9);
    // Unrotated, (0, 0) would be in the map; cell (383, 0) holds a point
    // just inside the corner, along the diagonal.
    let inside = Point2::new(-10.0 + 0.01 * (c - s), -10.0 + 0.01 * (s + c));
    assert_eq!(f.world_to_cell(inside), Some(Cell::new(383, 0)));
    assert_eq!(
        f.world_to_cell(Point2::new(-10.0 + 0.01, -10.0 - 0.01)),
        None
    );

    for cell in (0..384).flat_map(|r| (0..384).map(move |c| Cell::new(r, c))) {
        assert_eq!(f.world_to_cell(f.cell_center_to_world(cell)), Some(cell));
    }
}

#[test]
fn every_truncation_of_the_real_image_is_an_error() {
    use sculpt_grid::GridError;
    let bytes = std::fs::read(map_dir().join("map.pgm")).unwrap();
    let header = bytes.len() - 384 * 384;
    assert_eq!(header, 52);
    let cuts = (0..=header).chain((header + 1..bytes.len()).step_by(997));
    for cut in cuts {
        match GrayImage::parse_pgm(&bytes[..cut], "map.pgm") {
            Err(GridError::PgmTruncatedHeader { .. }) if cut <= header => {}
            Err(GridError::PgmTruncatedData {
                offset,
                expected,
                found,
                ..
            }) if cut >= header => {
                assert_eq!(
                    (offset, expected, found),
                    (header, 384 * 384, (cut - header) as u64)
                );
            }
            other => panic!("cut at {cut}: {other:?}"),
        }
    }
}
