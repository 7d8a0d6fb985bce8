//! The direct solver: one sparse Cholesky factorization per map, then two
//! triangular solves per goal.
//!
//! # The system
//!
//! Every cell of an `r × c` map is an unknown, in one fixed 5-point pattern:
//! a free cell has diagonal 4 and coupling −1 to each free orthogonal
//! neighbour; an obstacle cell keeps its place in the pattern as a decoupled
//! unknown (diagonal 1, couplings 0). Cells outside the map are Dirichlet 0
//! and drop out. The matrix `A` is then a symmetric M-matrix whose pattern
//! depends only on the map's shape, so all maps of one shape share one
//! symbolic factorization ([`GridSymbolic`]) and each map costs one numeric
//! factorization.
//!
//! # One goal, from the Green's function
//!
//! For a goal cell `g`, let `G_g = A⁻¹ e_g`. Then `(A G_g)(c) = 0` at every
//! cell but `g`, so `ψ = G_g / G_g(g)` is harmonic off the goal, 1 on it and 0
//! on obstacles: exactly the field wanted. The goal is not eliminated from the
//! system, which is why one factorization serves every goal.
//!
//! # A goal set
//!
//! `ψ = Σⱼ wⱼ G_{gⱼ}` with weights solving the small dense system
//! `Σⱼ wⱼ G_{gⱼ}(gₖ) = 1` for every goal `gₖ` (a principal submatrix of
//! `A⁻¹`, so symmetric positive definite).
//!
//! # Large maps
//!
//! A map of at least 250,000 cells is factored in two halves at once
//! (`DirectSolver::new` and `with_par`; `split.rs`): the two halves
//! that the nested dissection's first separator divides, each with the
//! separator, on two rayon threads, and the separator's Schur complement
//! densely. It is the same factor in the same elimination order, its
//! separator block summed in another order: ψ equals the single
//! factorization's to 1e-14 relative, cell by cell (tested on a 560×450 map
//! down to ψ ≈ 1e-55). Worlds' 50×50 maps and `with_symbolic` always use
//! one factorization.
//!
//! # Accuracy
//!
//! The Cholesky factor `L` of an M-matrix has non-positive off-diagonal
//! entries, and `e_g` is non-negative, so every term that forward and back
//! substitution add is non-negative: no cancellation happens, and values of ψ
//! far below 1e-16 keep (nearly) full relative accuracy down to f64's
//! underflow near 1e-308. Tests check a normwise relative residual below
//! 1e-12 (typically 1e-16) and a componentwise one below 1e-12.

use std::sync::{Arc, OnceLock};

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltParams;
use faer::linalg::matmul::matmul;
use faer::linalg::solvers::Solve;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::prelude::{Reborrow, ReborrowMut};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::supernodal::SupernodalLltRef;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
    factorize_symbolic_cholesky,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Accum, Conj, Mat, MatMut, Par, Side, Spec};
use rayon::prelude::*;
use sculpt_grid::{Cell, Components, Grid};

use crate::ordering::nested_dissection;
use crate::split::{SPLIT_CELLS, SplitFactor};
use crate::{Field, GoalSet, HarmonicError, HarmonicSolver};

/// The symbolic Cholesky factorization of the 5-point pattern of one map
/// shape (`rows × cols`), with a geometric nested-dissection ordering.
///
/// Build it once per shape and share it (it is `Send + Sync`) between the
/// [`DirectSolver`]s of all maps of that shape.
#[derive(Debug)]
pub struct GridSymbolic {
    rows: usize,
    cols: usize,
    /// The lower-triangular CSC pattern of `P A Pᵀ`, already in the
    /// elimination order (so that faer neither permutes nor transposes the
    /// matrix at each factorization): column `k` holds the diagonal, then the
    /// later neighbours of cell `fwd[k]`, rows ascending.
    col_ptr: Vec<u32>,
    row_idx: Vec<u32>,
    /// For each stored entry, the row-major cells `(i, j)` it couples
    /// (`i == j` on the diagonal).
    entry_cells: Vec<(u32, u32)>,
    /// The elimination order: `fwd[k]` is the row-major cell eliminated
    /// `k`-th, `inv` its inverse.
    fwd: Vec<u32>,
    inv: Vec<u32>,
    symbolic: SymbolicCholesky<u32>,
    /// For each position of the permuted order, its supernode.
    super_of: Vec<u32>,
}

impl GridSymbolic {
    /// Analyses the pattern of a `rows × cols` map.
    pub fn new(rows: usize, cols: usize) -> Result<GridSymbolic, HarmonicError> {
        GridSymbolic::check_shape(rows, cols)?;
        GridSymbolic::with_order(rows, cols, nested_dissection(rows, cols))
    }

    /// Whether a `rows × cols` map can be analysed: at least one cell, and
    /// few enough for the factor's indices.
    pub(crate) fn check_shape(rows: usize, cols: usize) -> Result<(), HarmonicError> {
        rows.checked_mul(cols)
            .filter(|&n| n > 0 && n < (i32::MAX as usize) / 4)
            .map(drop)
            .ok_or(HarmonicError::TooLarge {
                cells: rows.saturating_mul(cols),
            })
    }

    /// Analyses the pattern of a `rows × cols` map eliminated in the order
    /// `fwd` (`fwd[k]`: the row-major cell eliminated `k`-th; a
    /// permutation of the cells, which the caller guarantees).
    pub(crate) fn with_order(
        rows: usize,
        cols: usize,
        fwd: Vec<u32>,
    ) -> Result<GridSymbolic, HarmonicError> {
        let n = fwd.len();
        debug_assert_eq!(n, rows * cols);
        let mut inv = vec![0u32; n];
        for (k, &i) in fwd.iter().enumerate() {
            inv[i as usize] = k as u32;
        }
        let (col_ptr, row_idx, entry_cells) = permuted_lower_pattern(rows, cols, &fwd, &inv);
        // faer analyses an identity-ordered pattern as its upper triangle
        // (whatever the side it is told), and factors the lower one without
        // transposing it: the analysis gets the transpose.
        let (up_ptr, up_idx) = transpose_pattern(&col_ptr, &row_idx);
        let pattern = SymbolicSparseColMatRef::new_checked(n, n, &up_ptr, None, &up_idx);
        let symbolic = factorize_symbolic_cholesky(
            pattern,
            Side::Upper,
            SymmetricOrdering::Identity,
            CholeskySymbolicParams {
                // The dense kernels of the supernodal factorization beat the
                // simplicial one on these patterns from 50×50 up (measured:
                // 0.57 ms against 0.9 ms for a 50×50 map).
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                ..CholeskySymbolicParams::default()
            },
        )?;
        let super_of = match symbolic.raw() {
            SymbolicCholeskyRaw::Supernodal(sn) => {
                let mut super_of = vec![0u32; n];
                for s in 0..sn.n_supernodes() {
                    let (b, e) = (
                        sn.supernode_begin()[s] as usize,
                        sn.supernode_end()[s] as usize,
                    );
                    super_of[b..e].fill(s as u32);
                }
                super_of
            }
            SymbolicCholeskyRaw::Simplicial(_) => Vec::new(),
        };
        Ok(GridSymbolic {
            rows,
            cols,
            col_ptr,
            row_idx,
            entry_cells,
            fwd,
            inv,
            symbolic,
            super_of,
        })
    }

    /// The map shape this analysis is for, `(rows, cols)`.
    pub fn shape(&self) -> (usize, usize) {
        (self.rows, self.cols)
    }

    /// Number of stored entries of the Cholesky factor (its fill).
    pub fn factor_len(&self) -> usize {
        self.symbolic.len_val()
    }

    /// The floating-point operations of one numeric factorization (a
    /// multiply and an add count as two), as the supernodal kernels do
    /// them: every entry of a supernode's dense block, explicit zeros of
    /// relaxed supernodes included. For a column with `η` entries below the
    /// diagonal in its supernode's block, `η` divisions and `η²` multiply-
    /// adds of the update; for `P A Pᵀ = L Lᵀ` of a 50×50 map 5.5 × 10⁶
    /// (measured and compared with the machine's dense rate by
    /// `cargo xtask bench-compare`).
    pub fn factor_flops(&self) -> f64 {
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Supernodal(sn) => (0..sn.n_supernodes())
                .map(|s| {
                    let (b, e) = (
                        sn.supernode_begin()[s] as usize,
                        sn.supernode_end()[s] as usize,
                    );
                    let (c, r) = (
                        e - b,
                        sn.col_ptr_for_row_idx()[s + 1] as usize
                            - sn.col_ptr_for_row_idx()[s] as usize,
                    );
                    (0..c)
                        .map(|i| {
                            let eta = (c - i - 1 + r) as f64;
                            eta + 2.0 * eta * eta
                        })
                        .sum::<f64>()
                })
                .sum(),
            SymbolicCholeskyRaw::Simplicial(_) => f64::NAN,
        }
    }

    /// The lower-triangular CSC pattern `(col_ptr, row_idx)` of `P A Pᵀ`,
    /// in the elimination order.
    pub(crate) fn pattern(&self) -> (&[u32], &[u32]) {
        (&self.col_ptr, &self.row_idx)
    }

    /// The elimination order `(fwd, inv)`: `fwd[k]` is the row-major cell
    /// eliminated `k`-th, `inv[fwd[k]] == k`. faer's factorization is of
    /// `P A Pᵀ` with the identity ordering: vectors go into this order
    /// before a solve with it and come back after.
    pub(crate) fn order(&self) -> (&[u32], &[u32]) {
        (&self.fwd, &self.inv)
    }

    /// faer's symbolic factorization of `P A Pᵀ` (identity ordering).
    pub(crate) fn cholesky(&self) -> &SymbolicCholesky<u32> {
        &self.symbolic
    }

    /// The numeric factorization `P A Pᵀ = L Lᵀ` of `grid` (of this
    /// analysis' shape): `L`'s values, using `par` inside faer.
    pub(crate) fn factor(&self, grid: &Grid, par: Par) -> Result<Vec<f64>, HarmonicError> {
        let n = grid.len();
        let values = self.values(grid);
        let pattern =
            SymbolicSparseColMatRef::new_checked(n, n, &self.col_ptr, None, &self.row_idx);
        let a = SparseColMatRef::new(pattern, &values);
        let mut l_values = vec![0.0f64; self.symbolic.len_val()];
        let params: Spec<LltParams, f64> = Default::default();
        let mut mem = MemBuffer::new(
            self.symbolic
                .factorize_numeric_llt_scratch::<f64>(par, params),
        );
        self.symbolic.factorize_numeric_llt(
            &mut l_values,
            a,
            Side::Lower,
            Default::default(),
            par,
            MemStack::new(&mut mem),
            params,
        )?;
        Ok(l_values)
    }

    /// The values of `P A Pᵀ` for `grid`, in the shared pattern: 4 on a free
    /// cell's diagonal and −1 to each free orthogonal neighbour; 1 on an
    /// obstacle's diagonal and 0 to its neighbours.
    pub(crate) fn values(&self, grid: &Grid) -> Vec<f64> {
        let mask = grid.obstacle_mask();
        self.entry_cells
            .iter()
            .map(|&(i, j)| {
                let (free_i, free_j) = (!mask[i as usize], !mask[j as usize]);
                match (i == j, free_i) {
                    (true, true) => 4.0,
                    (true, false) => 1.0,
                    (false, _) if free_i && free_j => -1.0,
                    (false, _) => 0.0,
                }
            })
            .collect()
    }
}

/// The transpose of an `n × n` CSC pattern, rows ascending in each column.
fn transpose_pattern(col_ptr: &[u32], row_idx: &[u32]) -> (Vec<u32>, Vec<u32>) {
    let n = col_ptr.len() - 1;
    let mut t_ptr = vec![0u32; n + 1];
    for &r in row_idx {
        t_ptr[r as usize + 1] += 1;
    }
    for k in 0..n {
        t_ptr[k + 1] += t_ptr[k];
    }
    let mut next = t_ptr.clone();
    let mut t_idx = vec![0u32; row_idx.len()];
    for j in 0..n {
        for &r in &row_idx[col_ptr[j] as usize..col_ptr[j + 1] as usize] {
            t_idx[next[r as usize] as usize] = j as u32;
            next[r as usize] += 1;
        }
    }
    (t_ptr, t_idx)
}

/// The lower-triangular CSC pattern of the 5-point matrix of a
/// `rows × cols` grid in the elimination order `fwd` (`inv` its inverse):
/// `(col_ptr, row_idx, entry_cells)`, column `k` holding the diagonal and
/// then the neighbours of cell `fwd[k]` eliminated after it, rows ascending,
/// and `entry_cells` the row-major cells each entry couples.
fn permuted_lower_pattern(
    rows: usize,
    cols: usize,
    fwd: &[u32],
    inv: &[u32],
) -> (Vec<u32>, Vec<u32>, Vec<(u32, u32)>) {
    let n = fwd.len();
    let mut col_ptr = Vec::with_capacity(n + 1);
    let mut row_idx = Vec::with_capacity(3 * n);
    let mut entry_cells = Vec::with_capacity(3 * n);
    col_ptr.push(0u32);
    let mut later: Vec<(u32, u32)> = Vec::with_capacity(4);
    for (k, &i) in fwd.iter().enumerate() {
        let i = i as usize;
        let (r, c) = (i / cols, i % cols);
        later.clear();
        let neighbours = [
            (r > 0).then(|| i - cols),
            (c > 0).then(|| i - 1),
            (c + 1 < cols).then(|| i + 1),
            (r + 1 < rows).then(|| i + cols),
        ];
        for j in neighbours.into_iter().flatten() {
            if inv[j] as usize > k {
                later.push((inv[j], j as u32));
            }
        }
        later.sort_unstable();
        row_idx.push(k as u32);
        entry_cells.push((i as u32, i as u32));
        for &(row, j) in &later {
            row_idx.push(row);
            entry_cells.push((i as u32, j));
        }
        col_ptr.push(row_idx.len() as u32);
    }
    (col_ptr, row_idx, entry_cells)
}

/// The harmonic fields of one map, from one sparse Cholesky factorization
/// (faer), with triangular solves only per goal.
///
/// # Examples
/// ```
/// use sculpt_grid::{Cell, Grid};
/// use sculpt_harmonic::DirectSolver;
///
/// let grid = Grid::parse_text("......\n.####.\n......\n")?;
/// let solver = DirectSolver::new(&grid)?;
/// let field = solver.field(&[Cell::new(0, 0)])?;
/// let path = field.descend(Cell::new(2, 5))?;
/// assert_eq!(path.cells.first(), Some(&Cell::new(2, 5)));
/// assert_eq!(path.cells.last(), Some(&Cell::new(0, 0)));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct DirectSolver {
    grid: Arc<Grid>,
    components: Arc<OnceLock<Components>>,
    factor: Factor,
    par: Par,
}

/// A map's Cholesky factor: one (sharing an analysis of its shape), or a
/// large map's two halves factored at once (`split.rs`).
#[derive(Debug)]
enum Factor {
    Whole {
        symbolic: Arc<GridSymbolic>,
        l_values: Vec<f64>,
    },
    Split(Box<SplitFactor>),
}

impl DirectSolver {
    /// Analyses and factors `grid`, sequentially (`Par::Seq`) but for a
    /// large map's two halves (see [`DirectSolver::with_par`]).
    ///
    /// Complexity: `O(n log n)` memory and `O(n^{3/2})` flops for an
    /// `n`-cell map.
    pub fn new(grid: &Grid) -> Result<DirectSolver, HarmonicError> {
        DirectSolver::with_par(grid, Par::Seq)
    }

    /// Analyses and factors `grid` using `par` inside faer. `Par::Seq` is
    /// the default and, on the 2-core machines this crate is benchmarked on,
    /// also the fastest (faer's `Par::rayon(2)` splits each dense block, not
    /// the elimination tree: measured no faster at 1000×1000 cells);
    /// parallelise across maps instead ([`DirectSolver::factor_all`]).
    ///
    /// A map of at least 250,000 cells (and 3 each way) is factored in two
    /// halves at once on rayon's pool whatever `par` is (the module docs,
    /// "Large maps"): 1.85 s → 1.19 s for 1000×1000 cells on 2 cores. The
    /// result does not depend on the number of threads.
    pub fn with_par(grid: &Grid, par: Par) -> Result<DirectSolver, HarmonicError> {
        GridSymbolic::check_shape(grid.rows(), grid.cols())?;
        if grid.len() >= SPLIT_CELLS && grid.rows().min(grid.cols()) >= 3 {
            return Ok(DirectSolver {
                grid: Arc::new(grid.clone()),
                components: Arc::new(OnceLock::new()),
                factor: Factor::Split(Box::new(SplitFactor::new(grid)?)),
                par,
            });
        }
        let symbolic = Arc::new(GridSymbolic::new(grid.rows(), grid.cols())?);
        DirectSolver::with_symbolic(symbolic, grid, par)
    }

    /// Factors `grid` with a shared symbolic analysis of its shape, using
    /// `par` inside faer (see [`DirectSolver::with_par`]).
    ///
    /// # Panics
    /// If `symbolic` was made for another shape than `grid`'s.
    pub fn with_symbolic(
        symbolic: Arc<GridSymbolic>,
        grid: &Grid,
        par: Par,
    ) -> Result<DirectSolver, HarmonicError> {
        assert_eq!(
            symbolic.shape(),
            (grid.rows(), grid.cols()),
            "GridSymbolic made for another map shape"
        );
        let l_values = symbolic.factor(grid, par);
        Ok(DirectSolver {
            grid: Arc::new(grid.clone()),
            // Labelled when a controller first asks for reachability.
            components: Arc::new(OnceLock::new()),
            factor: Factor::Whole {
                symbolic,
                l_values: l_values?,
            },
            par,
        })
    }

    /// Factors many maps in parallel (rayon), sharing one symbolic analysis
    /// per distinct shape. Results are in the order of `grids`.
    pub fn factor_all(grids: &[Grid]) -> Vec<Result<DirectSolver, HarmonicError>> {
        let mut shapes: Vec<(usize, usize)> = grids.iter().map(|g| (g.rows(), g.cols())).collect();
        shapes.sort_unstable();
        shapes.dedup();
        let symbolics: Vec<_> = shapes
            .par_iter()
            .map(|&(r, c)| GridSymbolic::new(r, c).map(Arc::new))
            .collect();
        grids
            .par_iter()
            .map(|g| {
                let k = shapes
                    .binary_search(&(g.rows(), g.cols()))
                    .expect("every shape was collected");
                match &symbolics[k] {
                    Ok(s) => DirectSolver::with_symbolic(Arc::clone(s), g, Par::Seq),
                    Err(e) => Err(e.clone()),
                }
            })
            .collect()
    }

    /// The map.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The connected components of the map's free cells.
    pub fn components(&self) -> &Components {
        self.components.get_or_init(|| self.grid.components())
    }

    /// The Green's functions `G_g = A⁻¹ e_g` of `goals`, one column each.
    ///
    /// With the supernodal factor `P A Pᵀ = L Lᵀ`, the forward solve
    /// `L y = P e_g` only touches the supernodes on the path from `g`'s
    /// supernode to the root of the supernodal elimination tree (`O(√n)`
    /// entries for a grid), so it is done column by column along that path;
    /// the back solve `Lᵀ x = y` covers every supernode, for all goals at once.
    ///
    /// Returns one vector per goal, in the map's row-major cell order.
    pub(crate) fn greens(&self, goals: &[Cell]) -> Vec<Vec<f64>> {
        let (symbolic, l_values) = match &self.factor {
            Factor::Whole { symbolic, l_values } => (symbolic, l_values),
            Factor::Split(split) => {
                let cells: Vec<usize> = goals
                    .iter()
                    .map(|&g| self.grid.index(g).expect("goals are validated").get())
                    .collect();
                return split.greens(&cells);
            }
        };
        let n = self.grid.len();
        let k = goals.len();
        let sym = &symbolic.symbolic;
        let SymbolicCholeskyRaw::Supernodal(sn) = sym.raw() else {
            // Not reached (the analysis forces a supernodal factor), but a
            // plain solve is always correct.
            return self.greens_plain(symbolic, l_values, goals);
        };
        let inv = &symbolic.inv;
        let l = SupernodalLltRef::new(sn, l_values);
        // x in the permuted order, row-major (n × k): measured faster than
        // column-major for the many small supernodes of a 50×50 map.
        let mut x = vec![0.0f64; n * k];
        let mut tmp = Mat::<f64>::zeros(0, 0);
        for (j, &g) in goals.iter().enumerate() {
            let p = inv[self.grid.index(g).expect("goals are validated").get()] as usize;
            x[p * k + j] = 1.0;
            self.forward_path(symbolic, l, &mut x, k, j, p, &mut tmp);
        }
        self.back_solve(l, &mut x, k, &mut tmp);
        // Back to the map's row-major cell order, one vector per goal.
        (0..k)
            .map(|c| inv.iter().map(|&p| x[p as usize * k + c]).collect())
            .collect()
    }

    /// [`DirectSolver::greens`] with faer's solve of the whole factor, for a
    /// simplicial factor.
    fn greens_plain(
        &self,
        symbolic: &GridSymbolic,
        l_values: &[f64],
        goals: &[Cell],
    ) -> Vec<Vec<f64>> {
        let n = self.grid.len();
        let k = goals.len();
        let sym = &symbolic.symbolic;
        let (_, inv) = symbolic.order();
        let mut rhs = Mat::<f64>::zeros(n, k);
        for (j, &g) in goals.iter().enumerate() {
            let i = self.grid.index(g).expect("goals are validated").get();
            rhs[(inv[i] as usize, j)] = 1.0;
        }
        let llt = LltRef::new(sym, l_values);
        let mut mem = MemBuffer::new(sym.solve_in_place_scratch::<f64>(k, self.par));
        llt.solve_in_place_with_conj(Conj::No, rhs.as_mut(), self.par, MemStack::new(&mut mem));
        (0..k)
            .map(|j| (0..n).map(|i| rhs[(inv[i] as usize, j)]).collect())
            .collect()
    }

    /// The forward solve `L y = e_p` of column `j` of `x` (row-major, `k`
    /// columns, in the permuted order), which holds `e_p`: supernode by
    /// supernode along the path from `p`'s supernode to the root. `tmp` is
    /// scratch.
    #[allow(clippy::too_many_arguments)]
    fn forward_path(
        &self,
        symbolic: &GridSymbolic,
        l: SupernodalLltRef<'_, u32, f64>,
        x: &mut [f64],
        k: usize,
        j: usize,
        p: usize,
        tmp: &mut Mat<f64>,
    ) {
        let n = self.grid.len();
        let par = self.par;
        let mut s = symbolic.super_of[p] as usize;
        loop {
            let node = l.supernode(s);
            let (start, pattern, val) = (node.start(), node.pattern(), node.val());
            let size = val.ncols();
            let mut xm = MatMut::from_row_major_slice_mut(x, n, k);
            let (top, bot) = val.split_at_row(size);
            solve_lower_triangular_in_place(
                top,
                xm.rb_mut().subcols_mut(j, 1).subrows_mut(start, size),
                par,
            );
            if !pattern.is_empty() {
                tmp.resize_with(pattern.len(), 1, |_, _| 0.0);
                let x_top = xm.rb().subcols(j, 1).subrows(start, size);
                matmul(tmp.as_mut(), Accum::Replace, bot, x_top, 1.0, par);
                for (q, &i) in pattern.iter().enumerate() {
                    xm[(i as usize, j)] -= tmp[(q, 0)];
                }
            }
            match pattern.first() {
                Some(&parent_row) => s = symbolic.super_of[parent_row as usize] as usize,
                None => break,
            }
        }
    }

    /// The back solve `Lᵀ x = y` of all `k` columns of `x` (row-major, in
    /// the permuted order), in place, supernode by supernode from the root.
    /// `tmp` is scratch.
    fn back_solve(
        &self,
        l: SupernodalLltRef<'_, u32, f64>,
        x: &mut [f64],
        k: usize,
        tmp: &mut Mat<f64>,
    ) {
        let n = self.grid.len();
        let par = self.par;
        for s in (0..l.symbolic().n_supernodes()).rev() {
            let node = l.supernode(s);
            let (start, pattern, val) = (node.start(), node.pattern(), node.val());
            let size = val.ncols();
            let mut xm = MatMut::from_row_major_slice_mut(x, n, k);
            let (top, bot) = val.split_at_row(size);
            if !pattern.is_empty() {
                tmp.resize_with(pattern.len(), k, |_, _| 0.0);
                for c in 0..k {
                    for (q, &i) in pattern.iter().enumerate() {
                        tmp[(q, c)] = xm[(i as usize, c)];
                    }
                }
                matmul(
                    xm.rb_mut().subrows_mut(start, size),
                    Accum::Add,
                    bot.transpose(),
                    tmp.as_ref(),
                    -1.0,
                    par,
                );
            }
            solve_upper_triangular_in_place(top.transpose(), xm.subrows_mut(start, size), par);
        }
    }

    fn field_from_column(&self, goals: GoalSet, psi: Vec<f64>) -> Field {
        Field {
            grid: Arc::clone(&self.grid),
            components: Arc::clone(&self.components),
            goals,
            psi,
        }
    }

    /// The field of each single goal in `goals` (one field per goal), from one
    /// multi-right-hand-side solve.
    pub fn fields(&self, goals: &[Cell]) -> Result<Vec<Field>, HarmonicError> {
        let sets: Vec<GoalSet> = goals
            .iter()
            .map(|&g| GoalSet::new(&self.grid, &[g]))
            .collect::<Result<_, _>>()?;
        if goals.is_empty() {
            return Ok(Vec::new());
        }
        let greens = self.greens(goals);
        let mask = self.grid.obstacle_mask();
        Ok(sets
            .into_iter()
            .zip(greens)
            .map(|(set, mut psi)| {
                let gi = self.grid.index(set.cells()[0]).expect("validated").get();
                let scale = psi[gi];
                for (v, &obstacle) in psi.iter_mut().zip(mask) {
                    *v = if obstacle { 0.0 } else { *v / scale };
                }
                psi[gi] = 1.0;
                self.field_from_column(set, psi)
            })
            .collect())
    }

    /// The field of the goal set `goals`: [`DirectSolver::fields`] for one
    /// goal, [`DirectSolver::field_of_set`] for several.
    pub fn field(&self, goals: &[Cell]) -> Result<Field, HarmonicError> {
        if goals.len() == 1 {
            let mut v = self.fields(goals)?;
            Ok(v.pop().expect("one goal, one field"))
        } else {
            self.field_of_set(goals)
        }
    }

    /// The field whose goal is the whole set `goals` (ψ = 1 on every goal),
    /// clamped to at most 1 elsewhere (rounding of the weighted sum can
    /// otherwise leave it an ulp above 1 beside the goals).
    pub fn field_of_set(&self, goals: &[Cell]) -> Result<Field, HarmonicError> {
        let set = GoalSet::new(&self.grid, goals)?;
        let cells = set.cells().to_vec();
        let g = self.greens(&cells);
        let k = cells.len();
        let idx: Vec<usize> = cells
            .iter()
            .map(|&c| self.grid.index(c).expect("validated").get())
            .collect();
        // Weights: the k×k system G(g_i, g_j) w = 1. Components do not
        // interact (their block is zero), which the dense solve handles.
        let gram = Mat::<f64>::from_fn(k, k, |i, j| g[j][idx[i]]);
        let ones = Mat::<f64>::from_fn(k, 1, |_, _| 1.0);
        let w = gram.llt(Side::Lower).map(|llt| llt.solve(&ones));
        let w = match w {
            Ok(w) => w,
            // Cannot happen for a principal submatrix of an SPD inverse; if
            // rounding makes it so, fall back to a pivoted LU.
            Err(_) => gram.partial_piv_lu().solve(&ones),
        };
        let mask = self.grid.obstacle_mask();
        let mut psi = vec![0.0; self.grid.len()];
        for (j, _) in cells.iter().enumerate() {
            // A goal shielded by the others has weight 0 in exact arithmetic;
            // clamp rounding noise so that every added term stays non-negative.
            let wj = w[(j, 0)].max(0.0);
            if wj == 0.0 {
                continue;
            }
            for ((v, &gv), &obstacle) in psi.iter_mut().zip(&g[j]).zip(mask) {
                if !obstacle {
                    *v += wj * gv;
                }
            }
        }
        // The exact ψ lies in [0, 1]; the sum of weighted columns can round
        // an ulp above 1 beside the goals, which would make a non-goal cell
        // higher than every goal: clamp it back.
        for v in &mut psi {
            *v = v.min(1.0);
        }
        for &i in &idx {
            psi[i] = 1.0;
        }
        Ok(self.field_from_column(set, psi))
    }
}

impl HarmonicSolver for DirectSolver {
    fn grid(&self) -> &Grid {
        &self.grid
    }

    fn field(&self, goals: &[Cell]) -> Result<Field, HarmonicError> {
        DirectSolver::field(self, goals)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stored lower triangle is `P A Pᵀ` entry for entry, against `A`
    /// written out densely from its definition (4 / −1 between free cells, a
    /// decoupled 1 on obstacles), every entry of its lower triangle present,
    /// rows ascending; and the analysis' transpose is its upper triangle.
    #[test]
    fn the_stored_pattern_is_the_permuted_matrix() {
        let grid = Grid::parse_text(".#.....\n.....#.\n..##...\n.......\n#......\n").unwrap();
        let (rows, cols) = (grid.rows(), grid.cols());
        let n = rows * cols;
        let sym = GridSymbolic::new(rows, cols).unwrap();
        let mask = grid.obstacle_mask();
        let mut dense = vec![vec![0.0f64; n]; n];
        for i in 0..n {
            dense[i][i] = if mask[i] { 1.0 } else { 4.0 };
            let (r, c) = (i / cols, i % cols);
            for j in [
                (r > 0).then(|| i - cols),
                (c > 0).then(|| i - 1),
                (c + 1 < cols).then(|| i + 1),
                (r + 1 < rows).then(|| i + cols),
            ]
            .into_iter()
            .flatten()
            {
                if !mask[i] && !mask[j] {
                    dense[i][j] = -1.0;
                }
            }
        }
        let (fwd, inv) = sym.order();
        assert!((0..n).all(|i| fwd[inv[i] as usize] as usize == i));
        let (col_ptr, row_idx) = sym.pattern();
        let values = sym.values(&grid);
        let mut stored = vec![vec![None; n]; n];
        for k in 0..n {
            let col = &row_idx[col_ptr[k] as usize..col_ptr[k + 1] as usize];
            assert_eq!(
                col.first(),
                Some(&(k as u32)),
                "column {k} starts at its diagonal"
            );
            assert!(col.windows(2).all(|w| w[0] < w[1]), "column {k} ascending");
            for (q, &r) in col.iter().enumerate() {
                stored[r as usize][k] = Some(values[col_ptr[k] as usize + q]);
            }
        }
        for r in 0..n {
            for k in 0..=r {
                let want = dense[fwd[r] as usize][fwd[k] as usize];
                match stored[r][k] {
                    Some(v) => assert_eq!(v, want, "({r}, {k})"),
                    None => assert_eq!(want, 0.0, "({r}, {k}) missing"),
                }
            }
        }
        let (up_ptr, up_idx) = transpose_pattern(col_ptr, row_idx);
        for j in 0..n {
            for &r in &up_idx[up_ptr[j] as usize..up_ptr[j + 1] as usize] {
                assert!(stored[j][r as usize].is_some() && r as usize <= j);
            }
        }
        assert_eq!(up_idx.len(), row_idx.len());
    }
}
