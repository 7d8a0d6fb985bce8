//! Simulated execution of the controllers, to learn `P(t | s, a^t)`.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use sculpt_harmonic::HarmonicError;

use crate::{ActionId, Edge, FeatureId, TopoError, ViaPointId, World};

/// How a controller execution can fail.
#[derive(Clone, Debug, PartialEq)]
pub enum ExecutionModel {
    /// Every controller reaches its goal: `P = 1`.
    Deterministic,
    /// `P(t | s, a^t) = per_cell^length`, with `length` the controller path's
    /// length in cells: longer paths fail more often. `per_cell` in (0, 1].
    LengthDecay {
        /// Success probability per cell of path.
        per_cell: f64,
    },
    /// A success probability per applicable pair, given by the caller, in CSR
    /// order ([`World::edges`]); each in [0, 1].
    PerPair(Vec<f64>),
    /// The robot follows the controller cell by cell; at each step it slips,
    /// with probability `p_slip`, to a uniformly chosen legal 8-neighbour
    /// (free, no corner cutting) instead, and the controller resumes from
    /// there. The run fails when the goal is not reached within
    /// `budget_factor × (cells of the controller path)` steps. The success
    /// probability is whatever this process gives: estimate it by running.
    Slip {
        /// Probability of a slip per step, in [0, 1].
        p_slip: f64,
        /// Step budget relative to the controller path (≥ 1).
        budget_factor: f64,
    },
}

impl ExecutionModel {
    /// Checks the parameters against `world`.
    pub fn validate(&self, world: &World) -> Result<(), TopoError> {
        let unit = |name: &'static str, v: f64| {
            if (0.0..=1.0).contains(&v) {
                Ok(())
            } else {
                Err(TopoError::InvalidParameter {
                    name,
                    value: v,
                    expected: "a probability in [0, 1]",
                })
            }
        };
        match self {
            ExecutionModel::Deterministic => Ok(()),
            ExecutionModel::LengthDecay { per_cell } => {
                if *per_cell > 0.0 && *per_cell <= 1.0 {
                    Ok(())
                } else {
                    Err(TopoError::InvalidParameter {
                        name: "per_cell",
                        value: *per_cell,
                        expected: "a probability in (0, 1]",
                    })
                }
            }
            ExecutionModel::PerPair(p) => {
                if p.len() != world.controller_count() {
                    return Err(TopoError::InvalidParameter {
                        name: "per_pair.len",
                        value: p.len() as f64,
                        expected: "one probability per applicable pair (World::controller_count)",
                    });
                }
                p.iter().try_for_each(|&v| unit("per_pair", v))
            }
            ExecutionModel::Slip {
                p_slip,
                budget_factor,
            } => {
                unit("p_slip", *p_slip)?;
                if *budget_factor >= 1.0 && budget_factor.is_finite() {
                    Ok(())
                } else {
                    Err(TopoError::InvalidParameter {
                        name: "budget_factor",
                        value: *budget_factor,
                        expected: "a finite number >= 1",
                    })
                }
            }
        }
    }

    /// The success probability of `(s, a)` when the model states it
    /// (`None` for [`ExecutionModel::Slip`], or for a pair that is not
    /// applicable).
    pub fn success_probability(&self, world: &World, s: ViaPointId, a: ActionId) -> Option<f64> {
        let edge = world.edge(s, a)?;
        match self {
            ExecutionModel::Deterministic => Some(1.0),
            ExecutionModel::LengthDecay { per_cell } => Some(per_cell.powf(edge.length)),
            ExecutionModel::PerPair(p) => {
                let range = world.csr().range(s);
                let k = world.actions(s).binary_search(&a).ok()?;
                Some(p[range.start + k])
            }
            ExecutionModel::Slip { .. } => None,
        }
    }
}

/// What one execution of a controller did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Outcome {
    /// Whether the robot reached the controller's goal.
    pub success: bool,
    /// Where the robot is now: the goal `t` on success, the start `s` on a
    /// failure (a failed controller leaves the robot at `s`).
    pub at: ViaPointId,
    /// Cells moved (0 for models that do not move cell by cell).
    pub steps: usize,
    /// The features seen from `at` (the robot looks where it arrives).
    pub detected: Vec<FeatureId>,
}

/// Executes controllers in a world under an [`ExecutionModel`], with its own
/// seeded random number generator (xoshiro256++): the same seed gives the
/// same run.
#[derive(Clone, Debug)]
pub struct Simulator<'w> {
    world: &'w World,
    model: ExecutionModel,
    rng: Xoshiro256PlusPlus,
    executions: u64,
}

impl<'w> Simulator<'w> {
    /// A simulator for `world` (the model is checked against it).
    pub fn new(
        world: &'w World,
        model: ExecutionModel,
        seed: u64,
    ) -> Result<Simulator<'w>, TopoError> {
        model.validate(world)?;
        Ok(Simulator {
            world,
            model,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            executions: 0,
        })
    }

    /// The world.
    pub fn world(&self) -> &'w World {
        self.world
    }

    /// The model.
    pub fn model(&self) -> &ExecutionModel {
        &self.model
    }

    /// Number of controller executions so far.
    pub fn executions(&self) -> u64 {
        self.executions
    }

    /// Runs controller `a` from via-point `s`.
    ///
    /// # Errors
    /// [`TopoError::NotApplicable`] when `a` is not applicable at `s`.
    pub fn execute(&mut self, s: ViaPointId, a: ActionId) -> Result<Outcome, TopoError> {
        let world = self.world;
        let edge = world.applicable_edge(s, a)?;
        self.executions += 1;
        let (success, steps) = match &self.model {
            ExecutionModel::Slip {
                p_slip,
                budget_factor,
            } => {
                let (p_slip, budget_factor) = (*p_slip, *budget_factor);
                self.slip_run(edge, p_slip, budget_factor)?
            }
            model => {
                let p = model
                    .success_probability(world, s, a)
                    .expect("applicable, stated model");
                (p >= 1.0 || self.rng.random_bool(p.max(0.0)), 0)
            }
        };
        let at = if success { a.target() } else { s };
        Ok(Outcome {
            success,
            at,
            steps,
            detected: world.sees(at).to_vec(),
        })
    }

    fn slip_run(
        &mut self,
        edge: &Edge,
        p_slip: f64,
        budget_factor: f64,
    ) -> Result<(bool, usize), TopoError> {
        let world = self.world;
        let domain = world.domain(edge.map);
        let field = domain
            .field_of(edge.to)
            .map_err(|source| TopoError::Harmonic {
                map: edge.map,
                source,
            })?
            .expect("the goal is a member of the edge's map");
        let mut here = domain
            .to_local(edge.cells[0])
            .expect("the start is in the domain");
        let budget = (budget_factor * edge.cells.len() as f64).ceil() as usize;
        let controller_error = |source| TopoError::ControllerFailed {
            from: world.via_point(edge.from).name.clone(),
            to: world.via_point(edge.to).name.clone(),
            map: edge.map,
            source,
        };
        let mut moves = Vec::with_capacity(8);
        for step in 0..=budget {
            // A slip can land where the field is numerically flat; the
            // controller then fails like any other run that does not arrive.
            let next = match field.ascent_step(here) {
                Ok(next) => next,
                Err(HarmonicError::Underflow { .. } | HarmonicError::Stalled { .. }) => {
                    return Ok((false, step));
                }
                Err(e) => return Err(controller_error(e)),
            };
            let Some(next) = next else {
                return Ok((true, step));
            };
            if step == budget {
                break;
            }
            here = if p_slip > 0.0 && self.rng.random_bool(p_slip) {
                moves.clear();
                moves.extend(domain.grid.moves(here).map(|(c, _)| c));
                moves[self.rng.random_range(0..moves.len())]
            } else {
                next
            };
        }
        Ok((false, budget))
    }
}
