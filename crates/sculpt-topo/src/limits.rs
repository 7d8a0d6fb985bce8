//! How much a world will cost before it is built, and the limit that
//! refuses a world too large to finish.
//!
//! The estimate counts, per map, the via-points whose cell lies in the
//! map's controller domain (the map and its one-cell halo): each has one
//! harmonic field of the domain (8 bytes a cell) and, for every other member,
//! one controller path (at most about `map_rows + map_cols` cells of 16
//! bytes in the estimate). It ignores obstacles, so it is an upper bound of
//! the dominant terms, not a prediction; the shared grid (1 byte a cell) is
//! added. The fields are counted as if all were kept, which is the most a
//! world can come to hold: a built world keeps none, and a simulator with
//! slips makes a map's fields when it first slips there
//! ([`World::memory`](crate::World::memory) says what is kept). A 5000×5000 map split into 50×50 maps with 26 000 linkage
//! via-points is estimated at about 1.4 GB; a free 1000×1000 map with a
//! via-point on every cell at about 22 TB.

use sculpt_grid::Tiling;

use crate::{PointSpec, TopoError};

/// Limits on the work a world may take, checked before it is built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WorkLimits {
    /// Refuse a world whose estimated memory exceeds this many bytes.
    pub max_bytes: u64,
}

impl WorkLimits {
    /// The default: 8 GiB (a third of this project's 24 GiB machines).
    pub const DEFAULT: WorkLimits = WorkLimits { max_bytes: 8 << 30 };

    /// No limit.
    pub const UNLIMITED: WorkLimits = WorkLimits {
        max_bytes: u64::MAX,
    };
}

impl Default for WorkLimits {
    fn default() -> Self {
        WorkLimits::DEFAULT
    }
}

/// What a world will cost.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WorkEstimate {
    /// Maps.
    pub maps: usize,
    /// Via-points.
    pub via_points: usize,
    /// Harmonic fields: (via-point, map) memberships.
    pub fields: u64,
    /// Controllers to trace, at most: `Σ_maps k (k − 1)`.
    pub pairs: u64,
    /// Estimated bytes of the built world.
    pub bytes: u64,
}

/// Estimates the work of a world of `tiling` with `via_points`, in
/// `O(maps + via-points)`.
pub fn estimate_work(tiling: &Tiling, via_points: &[PointSpec]) -> WorkEstimate {
    let (mr, mc) = (tiling.map_rows(), tiling.map_cols());
    let (down, across) = (tiling.maps_down(), tiling.maps_across());
    let mut members = vec![0u64; down * across];
    for p in via_points {
        let (r, c) = (p.cell.row, p.cell.col);
        let (mi, mj) = (r / mr.max(1), c / mc.max(1));
        // The map itself, and a neighbour whose halo takes in this cell (on
        // the facing border row or column, ring corners excluded).
        let mut add = |i: isize, j: isize| {
            if (0..down as isize).contains(&i) && (0..across as isize).contains(&j) {
                members[i as usize * across + j as usize] += 1;
            }
        };
        let (mi, mj) = (mi as isize, mj as isize);
        add(mi, mj);
        if r % mr == 0 {
            add(mi - 1, mj);
        }
        if r % mr == mr - 1 {
            add(mi + 1, mj);
        }
        if c % mc == 0 {
            add(mi, mj - 1);
        }
        if c % mc == mc - 1 {
            add(mi, mj + 1);
        }
    }
    let domain = ((mr + 2) * (mc + 2)) as u64;
    let path = (mr + mc) as u64;
    let fields: u64 = members.iter().sum();
    let pairs: u64 = members.iter().map(|&k| k * k.saturating_sub(1)).sum();
    let bytes = fields
        .saturating_mul(domain * 8)
        .saturating_add(pairs.saturating_mul(path * 16 + 48))
        .saturating_add(
            (tiling.grid_rows() * tiling.grid_cols()) as u64 + members.len() as u64 * domain,
        );
    WorkEstimate {
        maps: members.len(),
        via_points: via_points.len(),
        fields,
        pairs,
        bytes,
    }
}

impl WorkEstimate {
    /// `Ok` within `limits`, else [`TopoError::TooLarge`].
    pub fn check(&self, limits: &WorkLimits) -> Result<(), TopoError> {
        if self.bytes <= limits.max_bytes {
            Ok(())
        } else {
            Err(TopoError::TooLarge {
                estimate: *self,
                limit: limits.max_bytes,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_by_hand() {
        // 2×2 maps of 10×10; a via-point inside map 0, one on the border
        // between maps 0 and 1 (column 9: map 1's halo), one at map 0's
        // corner cell (9, 9): in maps 0, 1 and 2 (the ring corner of map 3
        // is excluded).
        let t = Tiling::new(20, 20, 10, 10).unwrap();
        let pts = [
            PointSpec::new("a", 3, 3),
            PointSpec::new("b", 4, 9),
            PointSpec::new("c", 9, 9),
        ];
        let e = estimate_work(&t, &pts);
        assert_eq!((e.maps, e.via_points, e.fields), (4, 3, 6));
        // Map 0 has 3 members (6 pairs), map 1 has 2 (2), map 2 has 1 (0).
        assert_eq!(e.pairs, 8);
        let domain = 12 * 12;
        assert_eq!(
            e.bytes,
            6 * domain * 8 + 8 * (20 * 16 + 48) + 400 + 4 * domain
        );
        assert!(e.check(&WorkLimits::DEFAULT).is_ok());
        assert!(matches!(
            e.check(&WorkLimits { max_bytes: 1000 }),
            Err(TopoError::TooLarge { limit: 1000, .. })
        ));
    }

    #[test]
    fn the_documented_scales() {
        // A free 1000×1000 map with a via-point on every cell: refused.
        let t = Tiling::new(1000, 1000, 50, 50).unwrap();
        let every: Vec<PointSpec> = (0..1000)
            .flat_map(|r| (0..1000).map(move |c| PointSpec::new("v", r, c)))
            .collect();
        let e = estimate_work(&t, &every);
        assert!(e.bytes > 1u64 << 40, "{e:?}");
        assert!(e.check(&WorkLimits::DEFAULT).is_err());
        // 5000×5000 in 50×50 maps with 26 000 via-points on the borders:
        // within the default.
        let t = Tiling::new(5000, 5000, 50, 50).unwrap();
        let border: Vec<PointSpec> = (0..26_000)
            .map(|k| {
                let (i, j) = (k / 100 % 100, k % 100);
                if k < 13_000 {
                    PointSpec::new("h", i * 50 + 49, j * 50 + 25)
                } else {
                    PointSpec::new("v", i * 50 + 25, j * 50 + 49)
                }
            })
            .collect();
        let e = estimate_work(&t, &border);
        assert!(e.check(&WorkLimits::DEFAULT).is_ok(), "{e:?}");
        assert!(e.bytes > 1 << 30 && e.bytes < 2 << 30, "{e:?}");
    }
}
