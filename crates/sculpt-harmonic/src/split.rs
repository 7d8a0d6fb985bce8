//! A large map factored in two halves at once.
//!
//! The nested-dissection order puts the map's middle line `S` (the top
//! separator) last, after the two halves `H₀` and `H₁` it separates, which
//! share no entry of `A`. The Cholesky factor of `A` in that order is
//!
//! ```text
//!     ⎡ L₀   0    0  ⎤
//! L = ⎢ 0    L₁   0  ⎥     Lᵢ Lᵢᵀ = A(Hᵢ, Hᵢ),   Mᵢ = A(S, Hᵢ) Lᵢ⁻ᵀ,
//!     ⎣ M₀   M₁   L_S⎦     L_S L_Sᵀ = A(S, S) − M₀ M₀ᵀ − M₁ M₁ᵀ.
//! ```
//!
//! Each half is factored together with `S` as the principal submatrix
//! `Bᵢ = A(Hᵢ ∪ S, Hᵢ ∪ S)` (the sub-rectangle of the map holding `Hᵢ` and
//! `S`, `S` last), both at once (rayon). `Bᵢ`'s factor holds `Lᵢ` and `Mᵢ`,
//! and its last block `Tᵢ = A(S, S) − Mᵢ Mᵢᵀ`; the Schur complement is
//! `T₀ + T₁ − A(S, S)`, factored densely. Solves run the halves' forward
//! and back substitutions at once too, with the dense `S` block between.
//!
//! The factor is the whole map's factor in the same elimination order,
//! with the `S` block summed in another order: values of ψ agree with the
//! single factorization's to rounding (tested componentwise).

use faer::linalg::matmul::matmul;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::prelude::{Reborrow, ReborrowMut};
use faer::sparse::linalg::cholesky::SymbolicCholeskyRaw;
use faer::sparse::linalg::cholesky::supernodal::SupernodalLltRef;
use faer::{Accum, Mat, MatMut, MatRef, Par, Side};
use sculpt_grid::{Cell, Grid};

use crate::HarmonicError;
use crate::direct::GridSymbolic;
use crate::ordering::dissect;

/// Maps of at least this many cells are factored in two halves at once:
/// below it the halves' own analyses and the dense separator cost more
/// than the second core saves.
pub(crate) const SPLIT_CELLS: usize = 250_000;

/// Where a cell of the map is in the split factor.
#[derive(Clone, Copy, Debug)]
enum Place {
    /// In half `0` or `1`, at this position of its elimination order.
    Half(u8, u32),
    /// On the separator, at this index.
    Separator(u32),
}

/// One half with the separator: `Bᵢ`'s analysis and factor.
#[derive(Debug)]
struct Part {
    symbolic: GridSymbolic,
    l_values: Vec<f64>,
    /// Positions `0..own` are the half's cells; `own..` the separator's.
    own: usize,
}

/// The two halves' factors and the separator's dense one (see the module
/// docs).
#[derive(Debug)]
pub(crate) struct SplitFactor {
    parts: [Part; 2],
    place: Vec<Place>,
    /// The dense Cholesky factor `L_S` of the Schur complement on `S`.
    l_s: Mat<f64>,
}

/// A sub-rectangle of the map, `rows × cols` from `origin`, and its local
/// elimination order (the half's cells by nested dissection, then the
/// separator's).
struct Rect {
    origin: (usize, usize),
    rows: usize,
    cols: usize,
    fwd: Vec<u32>,
}

impl Rect {
    fn global(&self, local: usize, map_cols: usize) -> usize {
        let (r, c) = (local / self.cols, local % self.cols);
        (self.origin.0 + r) * map_cols + self.origin.1 + c
    }
}

/// The two parts' rectangles and orders, and the separator's cells (in the
/// order both parts eliminate them), for a `rows × cols` map cut as the
/// nested dissection cuts it first.
fn cut(rows: usize, cols: usize) -> ([Rect; 2], Vec<usize>) {
    if rows >= cols {
        let m = rows / 2;
        let (r0, c0) = (m + 1, cols);
        let mut fwd0 = Vec::with_capacity(r0 * c0);
        dissect(&mut fwd0, c0, 0, m, 0, c0);
        fwd0.extend((0..c0).map(|c| (m * c0 + c) as u32));
        let r1 = rows - m;
        let mut fwd1 = Vec::with_capacity(r1 * cols);
        dissect(&mut fwd1, cols, 1, r1, 0, cols);
        fwd1.extend((0..cols).map(|c| c as u32));
        let separator = (0..cols).map(|c| m * cols + c).collect();
        let parts = [
            Rect {
                origin: (0, 0),
                rows: r0,
                cols: c0,
                fwd: fwd0,
            },
            Rect {
                origin: (m, 0),
                rows: r1,
                cols,
                fwd: fwd1,
            },
        ];
        (parts, separator)
    } else {
        let m = cols / 2;
        let c0 = m + 1;
        let mut fwd0 = Vec::with_capacity(rows * c0);
        dissect(&mut fwd0, c0, 0, rows, 0, m);
        fwd0.extend((0..rows).map(|r| (r * c0 + m) as u32));
        let c1 = cols - m;
        let mut fwd1 = Vec::with_capacity(rows * c1);
        dissect(&mut fwd1, c1, 0, rows, 1, c1);
        fwd1.extend((0..rows).map(|r| (r * c1) as u32));
        let separator = (0..rows).map(|r| r * cols + m).collect();
        let parts = [
            Rect {
                origin: (0, 0),
                rows,
                cols: c0,
                fwd: fwd0,
            },
            Rect {
                origin: (0, m),
                rows,
                cols: c1,
                fwd: fwd1,
            },
        ];
        (parts, separator)
    }
}

impl SplitFactor {
    /// Analyses and factors `grid` (at least 3 cells each way) in two
    /// halves at once.
    pub(crate) fn new(grid: &Grid) -> Result<SplitFactor, HarmonicError> {
        let (rows, cols) = (grid.rows(), grid.cols());
        let (rects, separator) = cut(rows, cols);
        let s = separator.len();
        let make = |rect: &Rect| -> Result<(Part, Mat<f64>), HarmonicError> {
            let sub = Grid::from_fn(rect.rows, rect.cols, |c| {
                let g = Cell::new(rect.origin.0 + c.row, rect.origin.1 + c.col);
                grid.get(g).expect("the rectangle is inside the map")
            });
            let symbolic = GridSymbolic::with_order(rect.rows, rect.cols, rect.fwd.clone())?;
            let l_values = symbolic.factor(&sub, Par::Seq)?;
            let part = Part {
                symbolic,
                l_values,
                own: rect.fwd.len() - s,
            };
            let l_ss = part.separator_block(s);
            let mut t = Mat::<f64>::zeros(s, s);
            matmul(
                t.as_mut(),
                Accum::Replace,
                l_ss.as_ref(),
                l_ss.transpose(),
                1.0,
                Par::Seq,
            );
            Ok((part, t))
        };
        let (a, b) = rayon::join(|| make(&rects[0]), || make(&rects[1]));
        let ((p0, t0), (p1, t1)) = (a?, b?);
        // The Schur complement T₀ + T₁ − A(S, S); A(S, S) is the
        // separator line's own 5-point block.
        let mask = grid.obstacle_mask();
        let mut schur = Mat::<f64>::from_fn(s, s, |i, j| t0[(i, j)] + t1[(i, j)]);
        for i in 0..s {
            let free = !mask[separator[i]];
            schur[(i, i)] -= if free { 4.0 } else { 1.0 };
            if i + 1 < s && free && !mask[separator[i + 1]] {
                schur[(i + 1, i)] += 1.0;
                schur[(i, i + 1)] += 1.0;
            }
        }
        let l_s = schur.llt(Side::Lower)?.L().to_owned();
        let mut place = vec![Place::Separator(0); rows * cols];
        for (i, (rect, part)) in rects.iter().zip([&p0, &p1]).enumerate() {
            let (_, inv) = part.symbolic.order();
            for local in 0..rect.rows * rect.cols {
                let pos = inv[local] as usize;
                if pos < part.own {
                    place[rect.global(local, cols)] = Place::Half(i as u8, pos as u32);
                }
            }
        }
        for (q, &g) in separator.iter().enumerate() {
            place[g] = Place::Separator(q as u32);
        }
        Ok(SplitFactor {
            parts: [p0, p1],
            place,
            l_s,
        })
    }

    /// The Green's functions `A⁻¹ e_g` of the row-major cells `goals`, one
    /// vector each in the map's row-major order.
    pub(crate) fn greens(&self, goals: &[usize]) -> Vec<Vec<f64>> {
        let k = goals.len();
        let s = self.l_s.nrows();
        let forward = |i: usize| {
            let part = &self.parts[i];
            let mut x = vec![0.0f64; (part.own + s) * k];
            for (j, &g) in goals.iter().enumerate() {
                if let Place::Half(h, pos) = self.place[g] {
                    if h as usize == i {
                        x[pos as usize * k + j] = 1.0;
                    }
                }
            }
            part.forward(&mut x, k);
            x
        };
        let (mut x0, mut x1) = rayon::join(|| forward(0), || forward(1));
        // The separator: its right-hand side less M₀ y₀ + M₁ y₁ (which the
        // halves' forward substitutions left in their separator rows), then
        // L_S L_Sᵀ.
        let (own0, own1) = (self.parts[0].own, self.parts[1].own);
        let mut xs =
            Mat::<f64>::from_fn(s, k, |q, j| x0[(own0 + q) * k + j] + x1[(own1 + q) * k + j]);
        for (j, &g) in goals.iter().enumerate() {
            if let Place::Separator(q) = self.place[g] {
                xs[(q as usize, j)] += 1.0;
            }
        }
        solve_lower_triangular_in_place(self.l_s.as_ref(), xs.as_mut(), Par::Seq);
        solve_upper_triangular_in_place(self.l_s.transpose(), xs.as_mut(), Par::Seq);
        for q in 0..s {
            for j in 0..k {
                x0[(own0 + q) * k + j] = xs[(q, j)];
                x1[(own1 + q) * k + j] = xs[(q, j)];
            }
        }
        rayon::join(
            || self.parts[0].back(&mut x0, k),
            || self.parts[1].back(&mut x1, k),
        );
        let halves = [&x0, &x1];
        (0..k)
            .map(|j| {
                self.place
                    .iter()
                    .map(|&p| match p {
                        Place::Half(h, pos) => halves[h as usize][pos as usize * k + j],
                        Place::Separator(q) => xs[(q as usize, j)],
                    })
                    .collect()
            })
            .collect()
    }
}

impl Part {
    fn factor(&self) -> SupernodalLltRef<'_, u32, f64> {
        let SymbolicCholeskyRaw::Supernodal(sn) = self.symbolic.cholesky().raw() else {
            unreachable!("the analysis forces a supernodal factor")
        };
        SupernodalLltRef::new(sn, &self.l_values)
    }

    /// The separator's block of `Bᵢ`'s factor (`s × s`, lower), whose
    /// `L Lᵀ` is `Tᵢ`: the factor's columns from `own` on, which hold rows
    /// from `own` on only.
    fn separator_block(&self, s: usize) -> Mat<f64> {
        let l = self.factor();
        let own = self.own;
        let mut block = Mat::<f64>::zeros(s, s);
        for sn in 0..l.symbolic().n_supernodes() {
            let node = l.supernode(sn);
            let (b, pattern, val) = (node.start(), node.pattern(), node.val());
            let e = b + val.ncols();
            for c in b.max(own)..e {
                let jc = c - b;
                for r in c..e {
                    block[(r - own, c - own)] = val[(r - b, jc)];
                }
                for (q, &row) in pattern.iter().enumerate() {
                    block[(row as usize - own, c - own)] = val[(e - b + q, jc)];
                }
            }
        }
        block
    }

    /// Supernode `sn`'s columns of the half (`None` when it holds none):
    /// from `b`, `c` of them, the triangle on them and the block below it.
    fn half_columns<'a>(
        &self,
        l: SupernodalLltRef<'a, u32, f64>,
        sn: usize,
    ) -> Option<HalfColumns<'a>> {
        let node = l.supernode(sn);
        let (b, pattern, val) = (node.start(), node.pattern(), node.val());
        if b >= self.own {
            return None;
        }
        let size = val.ncols();
        let c = (b + size).min(self.own) - b;
        Some(HalfColumns {
            b,
            c,
            top: val.submatrix(0, 0, c, c),
            below: val.submatrix(c, 0, val.nrows() - c, c),
            rest: b + c..b + size,
            pattern,
        })
    }

    /// Forward substitution with the half's columns of `Bᵢ`'s factor on
    /// `x` (row-major, `k` columns): the half's rows become `Lᵢ⁻¹ b`, the
    /// separator's rows lose `Mᵢ Lᵢ⁻¹ b`.
    fn forward(&self, x: &mut [f64], k: usize) {
        let l = self.factor();
        let n = x.len() / k.max(1);
        let mut tmp = Mat::<f64>::zeros(0, 0);
        for sn in 0..l.symbolic().n_supernodes() {
            let Some(h) = self.half_columns(l, sn) else {
                break;
            };
            let mut xm = MatMut::from_row_major_slice_mut(x, n, k);
            solve_lower_triangular_in_place(h.top, xm.rb_mut().subrows_mut(h.b, h.c), Par::Seq);
            if h.below.nrows() == 0 {
                continue;
            }
            tmp.resize_with(h.below.nrows(), k, |_, _| 0.0);
            matmul(
                tmp.as_mut(),
                Accum::Replace,
                h.below,
                xm.rb().subrows(h.b, h.c),
                1.0,
                Par::Seq,
            );
            for q in 0..h.below.nrows() {
                let row = h.row(q);
                for j in 0..k {
                    xm[(row, j)] -= tmp[(q, j)];
                }
            }
        }
    }

    /// Back substitution with the half's columns of `Bᵢ`'s factor on `x`,
    /// whose separator rows hold the separator's solution.
    fn back(&self, x: &mut [f64], k: usize) {
        let l = self.factor();
        let n = x.len() / k.max(1);
        let mut tmp = Mat::<f64>::zeros(0, 0);
        for sn in (0..l.symbolic().n_supernodes()).rev() {
            let Some(h) = self.half_columns(l, sn) else {
                continue;
            };
            let mut xm = MatMut::from_row_major_slice_mut(x, n, k);
            if h.below.nrows() > 0 {
                tmp.resize_with(h.below.nrows(), k, |_, _| 0.0);
                for q in 0..h.below.nrows() {
                    let row = h.row(q);
                    for j in 0..k {
                        tmp[(q, j)] = xm[(row, j)];
                    }
                }
                matmul(
                    xm.rb_mut().subrows_mut(h.b, h.c),
                    Accum::Add,
                    h.below.transpose(),
                    tmp.as_ref(),
                    -1.0,
                    Par::Seq,
                );
            }
            solve_upper_triangular_in_place(h.top.transpose(), xm.subrows_mut(h.b, h.c), Par::Seq);
        }
    }
}

/// A supernode's columns of a half (see `Part::half_columns`).
struct HalfColumns<'a> {
    b: usize,
    c: usize,
    top: MatRef<'a, f64>,
    below: MatRef<'a, f64>,
    /// The rows of the supernode's own block below the half's columns
    /// (separator rows, in a supernode that straddles both).
    rest: std::ops::Range<usize>,
    pattern: &'a [u32],
}

impl HalfColumns<'_> {
    /// The row of `below`'s `q`-th row: the rest of the supernode's own
    /// block, then its pattern.
    fn row(&self, q: usize) -> usize {
        match self.rest.len() {
            k if q < k => self.rest.start + q,
            k => self.pattern[q - k] as usize,
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use faer::Par;
    use sculpt_grid::{Cell, Grid, Occupancy};

    use super::SplitFactor;
    use crate::DirectSolver;
    use crate::direct::GridSymbolic;

    /// A seeded map: obstacles where a simple hash says so (`percent` of
    /// the cells), plus `extra` ones.
    fn map(rows: usize, cols: usize, percent: u64, extra: impl Fn(Cell) -> bool) -> Grid {
        Grid::from_fn(rows, cols, |c| {
            let h = (c.row as u64 * 7919 + c.col as u64 * 104_729 + 17)
                .wrapping_mul(0x9E37_79B9_7F4A_7C15);
            if (h >> 40) % 100 < percent || extra(c) {
                Occupancy::Obstacle
            } else {
                Occupancy::Free
            }
        })
    }

    /// The halves run on rayon's pool, but the bits do not depend on it:
    /// one thread or two give the same Green's functions.
    #[test]
    fn one_thread_or_two_give_the_same_bits() {
        let grid = map(61, 47, 20, |_| false);
        let goals: Vec<usize> = (0..grid.len())
            .filter(|&i| !grid.obstacle_mask()[i])
            .step_by(97)
            .collect();
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| SplitFactor::new(&grid).unwrap().greens(&goals))
        };
        let bits =
            |g: Vec<Vec<f64>>| -> Vec<u64> { g.into_iter().flatten().map(f64::to_bits).collect() };
        assert_eq!(bits(on(1)), bits(on(2)));
    }

    /// The split factor's Green's functions against the single
    /// factorization's, cell by cell: equal to 1e-12 relative where they
    /// are not zero, exactly 0 where they are (obstacles, and components
    /// the goal does not reach). Both cuts (a map taller than wide is cut
    /// across its rows, a wider one across its columns), goals in either
    /// half and on the separator, obstacles on the separator, and a map
    /// whose half is all obstacles.
    #[test]
    fn the_halves_give_the_single_factorizations_greens_functions() {
        let cases: Vec<(Grid, &str)> = vec![
            (map(61, 47, 20, |_| false), "61×47, 20 % obstacles"),
            (map(40, 73, 25, |_| false), "40×73, 25 % obstacles"),
            (map(36, 36, 0, |_| false), "36×36 free"),
            (map(37, 30, 10, |c| c.row < 18), "37×30, top half blocked"),
            (
                map(30, 31, 10, |c| c.col == 15 && c.row % 3 == 0),
                "30×31, separator holed",
            ),
        ];
        let mut smallest = f64::INFINITY;
        for (grid, what) in cases {
            let free: Vec<usize> = (0..grid.len())
                .filter(|&i| !grid.obstacle_mask()[i])
                .collect();
            // Goals spread over the map: first, last, middle and quarter
            // free cells, and every free cell of the middle row or column.
            let (r, c) = (grid.rows(), grid.cols());
            let mut goals: Vec<usize> = vec![
                free[0],
                free[free.len() - 1],
                free[free.len() / 2],
                free[free.len() / 4],
            ];
            let middle: Vec<usize> = if r >= c {
                (0..c).map(|j| (r / 2) * c + j).collect()
            } else {
                (0..r).map(|i| i * c + c / 2).collect()
            };
            goals.extend(
                middle
                    .into_iter()
                    .filter(|&i| !grid.obstacle_mask()[i])
                    .take(3),
            );
            let split = SplitFactor::new(&grid).unwrap();
            let whole = DirectSolver::with_symbolic(
                Arc::new(GridSymbolic::new(r, c).unwrap()),
                &grid,
                Par::Seq,
            )
            .unwrap();
            let cells: Vec<Cell> = goals.iter().map(|&i| Cell::new(i / c, i % c)).collect();
            let (a, b) = (split.greens(&goals), whole.greens(&cells));
            let mut worst = 0.0f64;
            for (ga, gb) in a.iter().zip(&b) {
                for (i, (&x, &y)) in ga.iter().zip(gb).enumerate() {
                    if y == 0.0 {
                        assert_eq!(x, 0.0, "{what}: cell {i} is {x:e}, not 0");
                    } else {
                        worst = worst.max(((x - y) / y).abs());
                    }
                }
            }
            assert!(worst <= 1e-12, "{what}: relative difference {worst:e}");
            smallest = b
                .iter()
                .flatten()
                .filter(|&&y| y > 0.0)
                .fold(smallest, |m, &y| m.min(y));
        }
        // The relative check reached values far below 1 (ψ's accuracy
        // matters most where it is tiny).
        assert!(smallest < 1e-8, "smallest value compared {smallest:e}");
    }
}
