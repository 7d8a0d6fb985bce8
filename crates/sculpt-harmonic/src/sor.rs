//! Red-black successive over-relaxation (SOR), the classical iterative
//! method for harmonic potentials (Connolly & Grupen).
//!
//! It solves the same discrete problem as [`DirectSolver`](crate::DirectSolver)
//! on the reduced system (goals fixed at 1, obstacles at 0), sweeping first
//! the cells with even `row + col`, then the odd ones. It stops when the
//! normwise relative residual ([`Residual::relative`](crate::Residual)) is at
//! most the tolerance. Relaxation controls the residual, not the relative
//! error of tiny values: where ψ is far below the tolerance its value is only
//! an approximation (it starts at 0 and creeps up), so prefer the direct
//! solver to steer, and SOR to update a field after a small map change from a
//! warm start (a door that opens or closes).

use std::sync::{Arc, OnceLock};

use sculpt_grid::{Cell, Components, Grid};

use crate::{Field, GoalSet, HarmonicError, HarmonicSolver};

/// Parameters of [`SorSolver`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SorParams {
    /// Relaxation factor in (0, 2). `None`: the optimum for the obstacle-free
    /// rectangle, `2 / (1 + √(1 − ρ²))` with Jacobi radius
    /// `ρ = (cos(π/(rows+1)) + cos(π/(cols+1))) / 2`.
    pub omega: Option<f64>,
    /// Stop when the normwise relative residual is at most this (> 0).
    pub tolerance: f64,
    /// Give up after this many red-black sweeps.
    pub max_iterations: usize,
    /// Compute the residual every this many sweeps (≥ 1).
    pub check_every: usize,
}

impl SorParams {
    /// The defaults: optimal ω, tolerance 1e-12, at most 1 000 000 sweeps, a
    /// residual check every 16 sweeps.
    pub const DEFAULT: SorParams = SorParams {
        omega: None,
        tolerance: 1e-12,
        max_iterations: 1_000_000,
        check_every: 16,
    };

    fn validate(&self) -> Result<(), HarmonicError> {
        if let Some(w) = self.omega {
            if !(w > 0.0 && w < 2.0) {
                return Err(HarmonicError::InvalidParameter {
                    name: "omega",
                    value: w,
                    expected: "a number strictly between 0 and 2",
                });
            }
        }
        if !(self.tolerance > 0.0 && self.tolerance.is_finite()) {
            return Err(HarmonicError::InvalidParameter {
                name: "tolerance",
                value: self.tolerance,
                expected: "a finite number > 0",
            });
        }
        if self.check_every == 0 {
            return Err(HarmonicError::InvalidParameter {
                name: "check_every",
                value: 0.0,
                expected: "an integer >= 1",
            });
        }
        Ok(())
    }
}

/// What a relaxation run did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SorReport {
    /// Red-black sweeps run.
    pub iterations: usize,
    /// Normwise relative residual at the end.
    pub residual: f64,
    /// The relaxation factor used.
    pub omega: f64,
}

/// Red-black SOR on one map.
///
/// # Examples
/// ```
/// use sculpt_grid::{Cell, Grid};
/// use sculpt_harmonic::{SorParams, SorSolver};
///
/// let grid = Grid::parse_text("....\n.#..\n....\n")?;
/// let sor = SorSolver::new(&grid, SorParams::DEFAULT)?;
/// let (field, report) = sor.solve(&[Cell::new(0, 3)], None)?;
/// assert!(report.residual <= 1e-12);
/// assert!(field.psi(Cell::new(2, 0)) > 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct SorSolver {
    grid: Arc<Grid>,
    components: Arc<OnceLock<Components>>,
    params: SorParams,
}

impl SorSolver {
    /// A solver for `grid` with `params` (checked).
    pub fn new(grid: &Grid, params: SorParams) -> Result<SorSolver, HarmonicError> {
        params.validate()?;
        Ok(SorSolver {
            grid: Arc::new(grid.clone()),
            components: Arc::new(OnceLock::new()),
            params,
        })
    }

    /// The relaxation factor this solver uses.
    pub fn omega(&self) -> f64 {
        self.params.omega.unwrap_or_else(|| {
            let (r, c) = (self.grid.rows() as f64, self.grid.cols() as f64);
            let pi = std::f64::consts::PI;
            let rho = ((pi / (r + 1.0)).cos() + (pi / (c + 1.0)).cos()) / 2.0;
            2.0 / (1.0 + (1.0 - rho * rho).sqrt())
        })
    }

    /// The field of `goals`, relaxed from ψ = 0.
    pub fn field(&self, goals: &[Cell]) -> Result<Field, HarmonicError> {
        self.solve(goals, None).map(|(f, _)| f)
    }

    /// Relaxes the field of `goals`, from `warm` when given (a field of a map
    /// of the same shape, e.g. before a door closed) or from ψ = 0 otherwise.
    /// Warm values on cells that are now obstacles are dropped; goals are set
    /// to 1.
    pub fn solve(
        &self,
        goals: &[Cell],
        warm: Option<&Field>,
    ) -> Result<(Field, SorReport), HarmonicError> {
        let grid = &*self.grid;
        let set = GoalSet::new(grid, goals)?;
        let (rows, cols) = (grid.rows(), grid.cols());
        if let Some(w) = warm {
            if (w.grid.rows(), w.grid.cols()) != (rows, cols) {
                return Err(HarmonicError::ShapeMismatch {
                    rows,
                    cols,
                    got_rows: w.grid.rows(),
                    got_cols: w.grid.cols(),
                });
            }
        }
        let mut iterate = Padded::new(grid, &set, warm);
        let omega = self.omega();
        let (iterations, residual) = self.relax(&mut iterate, omega)?;
        let field = Field {
            grid: Arc::clone(&self.grid),
            components: Arc::clone(&self.components),
            goals: set,
            psi: iterate.psi(),
        };
        Ok((
            field,
            SorReport {
                iterations,
                residual,
                omega,
            },
        ))
    }

    /// Sweeps `iterate` with relaxation factor `omega` until its residual is
    /// at most the tolerance, checking it every `check_every` sweeps.
    /// Returns the sweeps run and the final residual.
    fn relax(&self, iterate: &mut Padded, omega: f64) -> Result<(usize, f64), HarmonicError> {
        let params = &self.params;
        let mut iterations = 0;
        let mut residual = iterate.residual();
        while residual > params.tolerance {
            if iterations >= params.max_iterations {
                return Err(HarmonicError::NotConverged {
                    iterations,
                    residual,
                    tolerance: params.tolerance,
                });
            }
            let batch = params.check_every.min(params.max_iterations - iterations);
            for _ in 0..batch {
                iterate.sweep(omega);
            }
            iterations += batch;
            residual = iterate.residual();
        }
        Ok((iterations, residual))
    }
}

/// The iterate on the map padded with a ring of zero cells, which stands
/// for "outside the map".
struct Padded {
    rows: usize,
    cols: usize,
    /// ψ on the `(rows + 2) × (cols + 2)` padded cells, row-major.
    u: Vec<f64>,
    /// Whether each padded cell is an unknown (false: fixed, an obstacle, a
    /// goal or the ring).
    active: Vec<bool>,
}

impl Padded {
    /// The starting iterate: `warm`'s ψ (0 where not finite, clamped to
    /// `[0, 1]`) on the free cells, or 0 without it; 1 on the goals; 0 on
    /// obstacles and the ring.
    fn new(grid: &Grid, set: &GoalSet, warm: Option<&Field>) -> Padded {
        let (rows, cols) = (grid.rows(), grid.cols());
        let pc = cols + 2;
        let mut u = vec![0.0f64; (rows + 2) * pc];
        let mut active = vec![false; (rows + 2) * pc];
        let mask = grid.obstacle_mask();
        for r in 0..rows {
            for c in 0..cols {
                let i = r * cols + c;
                let p = (r + 1) * pc + c + 1;
                if !mask[i] {
                    active[p] = true;
                    if let Some(w) = warm {
                        let v = w.psi[i];
                        u[p] = if v.is_finite() {
                            v.clamp(0.0, 1.0)
                        } else {
                            0.0
                        };
                    }
                }
            }
        }
        for g in set.cells() {
            let p = (g.row + 1) * pc + g.col + 1;
            active[p] = false;
            u[p] = 1.0;
        }
        Padded {
            rows,
            cols,
            u,
            active,
        }
    }

    /// One red-black sweep: the unknowns with even `row + col`, then the odd
    /// ones, each row left to right.
    fn sweep(&mut self, omega: f64) {
        let (rows, cols, pc) = (self.rows, self.cols, self.cols + 2);
        let (u, active) = (&mut self.u, &self.active);
        for colour in 0..2 {
            for r in 1..=rows {
                let start = 1 + (r + 1 + colour) % 2;
                let row = r * pc;
                let mut c = start;
                while c <= cols {
                    let p = row + c;
                    if active[p] {
                        let avg = 0.25 * (u[p - pc] + u[p + pc] + u[p - 1] + u[p + 1]);
                        u[p] += omega * (avg - u[p]);
                    }
                    c += 2;
                }
            }
        }
    }

    /// The normwise relative residual of the iterate (as
    /// [`Field::residual`]'s `relative`).
    fn residual(&self) -> f64 {
        let (rows, cols, pc) = (self.rows, self.cols, self.cols + 2);
        let (u, active) = (&self.u, &self.active);
        let mut max_r = 0.0f64;
        let mut max_scale = 0.0f64;
        for r in 1..=rows {
            for c in 1..=cols {
                let p = r * pc + c;
                if active[p] {
                    let sum = u[p - pc] + u[p + pc] + u[p - 1] + u[p + 1];
                    let centre = 4.0 * u[p];
                    max_r = max_r.max((centre - sum).abs());
                    max_scale = max_scale.max(centre.abs() + sum.abs());
                }
            }
        }
        if max_scale > 0.0 {
            max_r / max_scale
        } else {
            0.0
        }
    }

    /// ψ on the map's cells, row-major, negative rounding clamped to 0.
    fn psi(&self) -> Vec<f64> {
        let (rows, cols, pc) = (self.rows, self.cols, self.cols + 2);
        let mut psi = vec![0.0; rows * cols];
        for r in 0..rows {
            for c in 0..cols {
                psi[r * cols + c] = self.u[(r + 1) * pc + c + 1].max(0.0);
            }
        }
        psi
    }
}

impl HarmonicSolver for SorSolver {
    fn grid(&self) -> &Grid {
        &self.grid
    }

    fn field(&self, goals: &[Cell]) -> Result<Field, HarmonicError> {
        SorSolver::field(self, goals)
    }
}
