//! For the record: why sculpt steers on ψ = 1 − φ and not on φ.
//!
//! This module solves the classical formulation directly: φ = 0 on the goals,
//! φ = 1 on obstacles and outside the map, harmonic elsewhere; and descends
//! it. The solve itself is as accurate as the ψ solve in the absolute sense
//! (about 1e-16), but φ lies within 1e-16 of 1 once a cell is a few dozen
//! cells of corridor away from the goal, where f64 rounds it to exactly 1.0.
//! The field goes flat and the descent stalls
//! ([`HarmonicError::Stalled`]). Tests keep this failure on record; use
//! [`DirectSolver`](crate::DirectSolver) for real work.

use std::sync::Arc;

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::LltRef;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, Mat, Par, Side};
use sculpt_grid::{Cell, Components, Grid, Occupancy};

use crate::descent::{check_start, climb};
use crate::direct::GridSymbolic;
use crate::{GoalSet, GridPath, HarmonicError};

/// The classical potential φ of one map and goal set, solved directly.
#[derive(Clone, Debug)]
pub struct PhiField {
    grid: Grid,
    components: Components,
    goals: GoalSet,
    phi: Vec<f64>,
}

impl PhiField {
    /// φ at `cell` (1 on obstacles and outside).
    pub fn phi(&self, cell: Cell) -> f64 {
        self.grid.index(cell).map_or(1.0, |i| self.phi[i.get()])
    }

    /// φ for every cell, row-major.
    pub fn values(&self) -> &[f64] {
        &self.phi
    }

    /// Steepest descent of φ from `start`, by the same rules as
    /// [`Field::descend`](crate::Field::descend). Expected to stall far from
    /// the goal: see the module docs.
    pub fn descend(&self, start: Cell) -> Result<GridPath, HarmonicError> {
        check_start(&self.grid, &self.components, self.goals.cells(), start)?;
        let phi = &self.phi;
        climb(&self.grid, self.goals.cells(), start, |i| -phi[i])
    }
}

/// φ solved directly (goals Dirichlet 0, obstacles and outside Dirichlet 1).
pub fn solve_phi(grid: &Grid, goals: &[Cell]) -> Result<PhiField, HarmonicError> {
    let set = GoalSet::new(grid, goals)?;
    // Goals become decoupled unknowns (like obstacles) with value 0.
    let mut reduced = grid.clone();
    for &g in set.cells() {
        reduced.set(g, Occupancy::Obstacle);
    }
    let symbolic = Arc::new(GridSymbolic::new(grid.rows(), grid.cols())?);
    let (n, rows, cols) = (grid.len(), grid.rows(), grid.cols());
    let values = symbolic.values(&reduced);
    let (col_ptr, row_idx) = symbolic.pattern();
    let pattern = SymbolicSparseColMatRef::new_checked(n, n, col_ptr, None, row_idx);
    let a = SparseColMatRef::new(pattern, &values);
    let sym = symbolic.cholesky();
    let mut l = vec![0.0; sym.len_val()];
    let par = Par::Seq;
    let mut mem = MemBuffer::new(sym.factorize_numeric_llt_scratch::<f64>(par, Default::default()));
    sym.factorize_numeric_llt(
        &mut l,
        a,
        Side::Lower,
        Default::default(),
        par,
        MemStack::new(&mut mem),
        Default::default(),
    )?;
    // Right-hand side: each free non-goal cell gets 1 per neighbour fixed at
    // φ = 1 (obstacle or outside); obstacle rows carry their value 1.
    let mask = grid.obstacle_mask();
    let goal = |i: usize| {
        set.cells()
            .binary_search(&Cell::new(i / cols, i % cols))
            .is_ok()
    };
    // In the factor's elimination order: cell i is row inv[i].
    let (_, inv) = symbolic.order();
    let mut rhs = Mat::<f64>::zeros(n, 1);
    for i in 0..n {
        let row = inv[i] as usize;
        let (r, c) = (i / cols, i % cols);
        if mask[i] {
            rhs[(row, 0)] = 1.0;
        } else if !goal(i) {
            let blocked = |nr: Option<usize>, nc: Option<usize>| match (nr, nc) {
                (Some(nr), Some(nc)) if nr < rows && nc < cols => mask[nr * cols + nc],
                _ => true,
            };
            let k = [
                blocked(r.checked_sub(1), Some(c)),
                blocked(Some(r + 1), Some(c)),
                blocked(Some(r), c.checked_sub(1)),
                blocked(Some(r), Some(c + 1)),
            ]
            .iter()
            .filter(|&&b| b)
            .count();
            rhs[(row, 0)] = k as f64;
        }
    }
    let llt = LltRef::new(sym, &l);
    let mut mem = MemBuffer::new(sym.solve_in_place_scratch::<f64>(1, par));
    llt.solve_in_place_with_conj(Conj::No, rhs.as_mut(), par, MemStack::new(&mut mem));
    let phi = (0..n).map(|i| rhs[(inv[i] as usize, 0)]).collect();
    Ok(PhiField {
        grid: grid.clone(),
        components: grid.components(),
        goals: set,
        phi,
    })
}
