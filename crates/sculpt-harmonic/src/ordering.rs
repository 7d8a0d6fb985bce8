//! A geometric nested-dissection ordering of a rectangular grid.
//!
//! The 5-point Laplacian of an `r × c` grid has a well-known good
//! elimination order: cut the rectangle in two along its shorter middle line,
//! order each half recursively, and put the separator line last. With the
//! separators last, the Cholesky factor of an `n`-cell square grid has
//! `O(n log n)` entries and costs `O(n^{3/2})` flops, which is optimal for
//! 2-D grids (George 1973). It is computed in `O(n)` time, which is far
//! cheaper than a general minimum-degree ordering.

/// Rectangles of at most this many cells are ordered row-major, not cut
/// further: below this size a separator saves nothing.
const LEAF_CELLS: usize = 48;

/// The nested-dissection order of the cells of a `rows × cols` grid.
///
/// Returns `order` with `order[k]` = the row-major index of the cell
/// eliminated `k`-th (faer's "forward" permutation).
pub(crate) fn nested_dissection(rows: usize, cols: usize) -> Vec<u32> {
    let mut order = Vec::with_capacity(rows * cols);
    dissect(&mut order, cols, 0, rows, 0, cols);
    debug_assert_eq!(order.len(), rows * cols);
    order
}

/// Orders the rectangle `[r0, r1) × [c0, c1)` of a grid with `cols` columns,
/// appending to `order`.
pub(crate) fn dissect(
    order: &mut Vec<u32>,
    cols: usize,
    r0: usize,
    r1: usize,
    c0: usize,
    c1: usize,
) {
    let (h, w) = (r1 - r0, c1 - c0);
    if h == 0 || w == 0 {
        return;
    }
    if h * w <= LEAF_CELLS || h < 3 && w < 3 {
        for r in r0..r1 {
            for c in c0..c1 {
                order.push((r * cols + c) as u32);
            }
        }
        return;
    }
    if h >= w {
        let m = r0 + h / 2;
        dissect(order, cols, r0, m, c0, c1);
        dissect(order, cols, m + 1, r1, c0, c1);
        for c in c0..c1 {
            order.push((m * cols + c) as u32);
        }
    } else {
        let m = c0 + w / 2;
        dissect(order, cols, r0, r1, c0, m);
        dissect(order, cols, r0, r1, m + 1, c1);
        for r in r0..r1 {
            order.push((r * cols + m) as u32);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn is_a_permutation() {
        for (r, c) in [
            (1, 1),
            (1, 7),
            (7, 1),
            (2, 2),
            (5, 9),
            (50, 50),
            (52, 52),
            (33, 100),
        ] {
            let mut o = nested_dissection(r, c);
            o.sort_unstable();
            assert!(
                o.iter().enumerate().all(|(i, &x)| i == x as usize),
                "{r}×{c}"
            );
        }
    }
}
