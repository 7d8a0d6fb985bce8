//! Property tests: parsers never panic, formats round-trip, tiling and world
//! coordinates are consistent.

use nalgebra::Point2;
use proptest::prelude::*;
use sculpt_grid::{Adjacency, Cell, GrayImage, Grid, Occupancy, RosMapMeta, Tiling, WorldFrame};

fn arb_grid(max_rows: usize, max_cols: usize) -> impl Strategy<Value = Grid> {
    (1..=max_rows, 1..=max_cols).prop_flat_map(|(rows, cols)| {
        proptest::collection::vec(any::<bool>(), rows * cols).prop_map(move |cells| {
            Grid::from_fn(rows, cols, |c| {
                if cells[c.row * cols + c.col] {
                    Occupancy::Obstacle
                } else {
                    Occupancy::Free
                }
            })
        })
    })
}

fn arb_image() -> impl Strategy<Value = GrayImage> {
    (
        1..=12usize,
        1..=12usize,
        prop_oneof![1..=255u16, 256..=u16::MAX, Just(255u16)],
    )
        .prop_flat_map(|(w, h, maxval)| {
            proptest::collection::vec(0..=maxval, w * h)
                .prop_map(move |px| GrayImage::new(w, h, maxval, px).unwrap())
        })
}

/// A tiling (maps_down, maps_across, map_rows, map_cols) and a grid for it.
fn arb_tiled() -> impl Strategy<Value = (Tiling, Grid)> {
    (1..=4usize, 1..=4usize, 1..=7usize, 1..=7usize).prop_flat_map(|(down, across, mr, mc)| {
        let t = Tiling::new(down * mr, across * mc, mr, mc).unwrap();
        proptest::collection::vec(any::<bool>(), down * mr * across * mc).prop_map(move |cells| {
            let g = Grid::from_fn(t.grid_rows(), t.grid_cols(), |c| {
                if cells[c.row * t.grid_cols() + c.col] {
                    Occupancy::Obstacle
                } else {
                    Occupancy::Free
                }
            });
            (t, g)
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    // ---- PGM: no panics -------------------------------------------------

    #[test]
    fn pgm_arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..64)) {
        let _ = GrayImage::parse_pgm(&bytes, "<bytes>");
    }

    #[test]
    fn pgm_arbitrary_bytes_after_a_magic_never_panic(
        magic in prop_oneof![Just(&b"P5"[..]), Just(&b"P2"[..])],
        tail in proptest::collection::vec(
            prop_oneof![
                Just(b' '), Just(b'\n'), Just(b'#'), Just(b'\r'), Just(b'\t'), b'0'..=b'9', any::<u8>()
            ],
            0..64,
        ),
    ) {
        let mut bytes = magic.to_vec();
        bytes.extend(tail);
        let _ = GrayImage::parse_pgm(&bytes, "<bytes>");
    }

    #[test]
    fn pgm_truncations_fail_cleanly(img in arb_image(), plain in any::<bool>(), cut in any::<prop::sample::Index>()) {
        let bytes = if plain { img.to_p2() } else { img.to_p5() };
        let cut = cut.index(bytes.len());
        // A P2 file cut just after the last digit's whitespace still parses
        // (and the final digit may be cut short into a smaller number), so
        // only assert that it never panics and that P5 always fails.
        let result = GrayImage::parse_pgm(&bytes[..cut], "<bytes>");
        if !plain {
            prop_assert!(result.is_err());
        }
    }

    #[test]
    fn pgm_mutations_never_panic(img in arb_image(), plain in any::<bool>(), at in any::<prop::sample::Index>(), byte in any::<u8>()) {
        let mut bytes = if plain { img.to_p2() } else { img.to_p5() };
        let i = at.index(bytes.len());
        bytes[i] = byte;
        let _ = GrayImage::parse_pgm(&bytes, "<bytes>");
    }

    #[test]
    fn pgm_round_trips(img in arb_image()) {
        prop_assert_eq!(GrayImage::parse_pgm(&img.to_p5(), "<p5>").unwrap(), img.clone());
        prop_assert_eq!(GrayImage::parse_pgm(&img.to_p2(), "<p2>").unwrap(), img);
    }

    // ---- text and YAML: no panics, round trip ---------------------------

    #[test]
    fn text_round_trips(grid in arb_grid(12, 12)) {
        prop_assert_eq!(Grid::parse_text(&grid.to_string()).unwrap(), grid.clone());
        let crlf = grid.to_string().replace('\n', "\r\n") + "\r\n\n";
        prop_assert_eq!(Grid::parse_text(&crlf).unwrap(), grid);
    }

    #[test]
    fn text_arbitrary_input_never_panics(src in "[#.;\r\n a]{0,40}|\\PC{0,40}") {
        let _ = Grid::parse_text(&src);
    }

    #[test]
    fn yaml_arbitrary_input_never_panics(
        lines in proptest::collection::vec(
            "(image|resolution|origin|negate|occupied_thresh|free_thresh|mode|x| |  )[: ]{0,2}[\\[\\]'\" ,#a-z0-9.\\\\-]{0,12}",
            0..10,
        ),
        junk in "\\PC{0,30}",
    ) {
        let _ = RosMapMeta::parse(&lines.join("\n"), "<yaml>");
        let _ = RosMapMeta::parse(&junk, "<yaml>");
    }

    // ---- tiling ----------------------------------------------------------

    #[test]
    fn global_local_global_round_trips((t, _) in arb_tiled(), r in any::<prop::sample::Index>(), c in any::<prop::sample::Index>()) {
        let global = Cell::new(r.index(t.grid_rows()), c.index(t.grid_cols()));
        let (id, local) = t.to_local(global).unwrap();
        prop_assert!(t.contains(id));
        prop_assert!(local.row < t.map_rows() && local.col < t.map_cols());
        prop_assert_eq!(t.to_global(id, local), Some(global));
        let (mr, mc) = t.map_at(id);
        prop_assert_eq!(t.map_id(mr, mc), Some(id));
    }

    #[test]
    fn split_then_assemble_is_the_identity((t, grid) in arb_tiled()) {
        let maps = t.split(&grid).unwrap();
        prop_assert_eq!(maps.len(), t.len());
        for (id, map) in t.map_ids().zip(&maps) {
            let origin = t.map_origin(id);
            prop_assert_eq!(map, &grid.window(origin, t.map_rows(), t.map_cols()));
        }
        prop_assert_eq!(t.assemble(&maps).unwrap(), grid);
    }

    #[test]
    fn borders_pair_facing_cells((t, _) in arb_tiled()) {
        let borders: Vec<_> = t.borders().collect();
        let (down, across) = (t.maps_down(), t.maps_across());
        prop_assert_eq!(borders.len(), down * (across - 1) + (down - 1) * across);
        for b in &borders {
            prop_assert!(b.first < b.second);
            prop_assert_eq!(t.border_between(b.second, b.first), Some(b.clone()));
            prop_assert!(t.neighbors4(b.first).any(|n| n == b.second));
            let len = match b.adjacency {
                Adjacency::Right => t.map_rows(),
                Adjacency::Below => t.map_cols(),
            };
            prop_assert_eq!(b.cells.len(), len);
            for &(a, c) in &b.cells {
                prop_assert_eq!(t.to_local(a).map(|x| x.0), Some(b.first));
                prop_assert_eq!(t.to_local(c).map(|x| x.0), Some(b.second));
                prop_assert_eq!(a.row.abs_diff(c.row) + a.col.abs_diff(c.col), 1);
            }
        }
        // Every 4-adjacent pair of cells in different maps is on a border.
        let on_borders: usize = borders.iter().map(|b| b.cells.len()).sum();
        let mut crossing = 0;
        for row in 0..t.grid_rows() {
            for col in 0..t.grid_cols() {
                let here = t.to_local(Cell::new(row, col)).unwrap().0;
                for n in [Cell::new(row, col + 1), Cell::new(row + 1, col)] {
                    if let Some((id, _)) = t.to_local(n) {
                        crossing += usize::from(id != here);
                    }
                }
            }
        }
        prop_assert_eq!(on_borders, crossing);
    }

    #[test]
    fn padding_keeps_the_grid_and_blocks_the_rest(grid in arb_grid(9, 9), mr in 1..=4usize, mc in 1..=4usize) {
        let t = Tiling::covering(grid.rows(), grid.cols(), mr, mc).unwrap();
        prop_assert_eq!(t.grid_rows() % mr, 0);
        prop_assert!(t.grid_rows() >= grid.rows() && t.grid_rows() < grid.rows() + mr);
        let padded = t.pad(&grid).unwrap();
        prop_assert_eq!(padded.window(Cell::new(0, 0), grid.rows(), grid.cols()), grid.clone());
        prop_assert_eq!(padded.free_count(), grid.free_count());
        prop_assert_eq!(t.split(&padded).unwrap().len(), t.len());
    }

    // ---- world coordinates ----------------------------------------------

    #[test]
    fn world_round_trips(
        res in 0.001f64..10.0,
        x in -1e3f64..1e3,
        y in -1e3f64..1e3,
        yaw in -7.0f64..7.0,
        rows in 1usize..300,
        cols in 1usize..300,
        r in any::<prop::sample::Index>(),
        c in any::<prop::sample::Index>(),
    ) {
        let f = WorldFrame::from_ros(res, [x, y, yaw], rows, cols).unwrap();
        let cell = Cell::new(r.index(rows), c.index(cols));
        let p = f.cell_center_to_world(cell);
        prop_assert_eq!(f.world_to_cell(p), Some(cell));
        let g = f.world_to_grid_point(p);
        prop_assert!((g.row - cell.row as f64 - 0.5).abs() < 1e-6);
        prop_assert!((g.col - cell.col as f64 - 0.5).abs() < 1e-6);
        // A point beyond the lower-left corner, diagonally, is outside.
        let corner = f.origin().transform_point(&Point2::new(-0.5 * res, -0.5 * res));
        prop_assert_eq!(f.world_to_cell(corner), None);
    }
}
