//! A larger generated world, for a study where exploration matters: 3×3
//! maps of 50×50 cells with random rectangular obstacles, linkage
//! via-points placed automatically on the shared borders, four random
//! via-points per map, and controllers that fail more the longer they run.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use sculpt_advice::Graph;
use sculpt_grid::{Cell, Grid, Occupancy, Tiling};
use sculpt_scenario::{NamedCheck, Scenario};
use sculpt_topo::{ExecutionModel, PointSpec, World, WorldConfig, auto_linkage};

use crate::ExperimentError;

/// The generated world and its named start and target.
pub struct Generated {
    /// The world.
    pub world: World,
    /// Its graph.
    pub graph: Graph,
    /// The start via-point's name.
    pub start: &'static str,
    /// The target via-point's name.
    pub target: &'static str,
    /// The true execution model: `0.99^length`.
    pub execution: ExecutionModel,
    /// The seed the layout was drawn with.
    pub seed: u64,
    /// Its occupancy grid (150×150 cells).
    pub grid: Grid,
    /// Every via-point, in the world's order (linkage ones last).
    pub points: Vec<PointSpec>,
}

const SIDE: usize = 150;

fn random_grid(rng: &mut Xoshiro256PlusPlus) -> Grid {
    let mut grid = Grid::new(SIDE, SIDE);
    for _ in 0..60 {
        let (h, w) = (rng.random_range(2..12), rng.random_range(2..12));
        let (r0, c0) = (rng.random_range(0..SIDE - h), rng.random_range(0..SIDE - w));
        for r in r0..r0 + h {
            for c in c0..c0 + w {
                grid.set(Cell::new(r, c), Occupancy::Obstacle);
            }
        }
    }
    // Keep the corners of the start and target free.
    for r in 0..6 {
        for c in 0..6 {
            grid.set(Cell::new(r, c), Occupancy::Free);
            grid.set(Cell::new(SIDE - 1 - r, SIDE - 1 - c), Occupancy::Free);
        }
    }
    grid
}

fn room_points(rng: &mut Xoshiro256PlusPlus, grid: &Grid, taken: &[PointSpec]) -> Vec<PointSpec> {
    let mut points = vec![
        PointSpec::new("start", 2, 2),
        PointSpec::new("target", SIDE - 3, SIDE - 3),
    ];
    for mr in 0..3 {
        for mc in 0..3 {
            let mut placed = 0;
            while placed < 4 {
                let cell = Cell::new(
                    mr * 50 + rng.random_range(3..47),
                    mc * 50 + rng.random_range(3..47),
                );
                let clash = points.iter().chain(taken).any(|p| p.cell == cell);
                if grid.is_free(cell) && !clash {
                    points.push(PointSpec::new(
                        format!("room-{mr}{mc}-{placed}"),
                        cell.row,
                        cell.col,
                    ));
                    placed += 1;
                }
            }
        }
    }
    points
}

/// The first layout from `seed` on whose graph the target can be reached
/// from the start.
pub fn generated(seed: u64) -> Result<Generated, ExperimentError> {
    for attempt in 0..64u64 {
        let seed = seed.wrapping_add(attempt);
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let grid = random_grid(&mut rng);
        let tiling = Tiling::new(SIDE, SIDE, 50, 50).expect("150 is a multiple of 50");
        let linkage = auto_linkage(&grid, &tiling);
        let mut points = room_points(&mut rng, &grid, &linkage);
        points.extend(linkage);
        let world = World::split(&grid, 50, 50, &points, &[], &WorldConfig::PAPER)?;
        let graph = sculpt_learn::graph_of(&world);
        let (s, t) = (world.via_point_id("start")?, world.via_point_id("target")?);
        if world.fewest_hops(s, t).is_some() {
            return Ok(Generated {
                world,
                graph,
                start: "start",
                target: "target",
                execution: ExecutionModel::LengthDecay { per_cell: 0.99 },
                seed,
                grid,
                points,
            });
        }
    }
    Err(ExperimentError::InvalidParameter {
        name: "seed",
        expected: "a seed whose layouts connect start and target within 64 attempts",
    })
}

impl Generated {
    /// The world as a scenario a user can replay (`scenarios/generated.ron`
    /// is `generated(1)?.scenario()?.to_ron(..)`): the grid inline, every
    /// via-point by name and cell (linkage ones too, automatic linkage
    /// off, so the world is built exactly as here), the task from start to
    /// target, the paper's learning parameters with P known as the true
    /// model, and one converged phase expected to reach the target
    /// loop-free.
    ///
    /// # Errors
    /// If the scenario does not build (it does for every layout
    /// [`generated`] returns).
    pub fn scenario(&self) -> Result<Scenario, ExperimentError> {
        let mut b = Scenario::builder(format!("generated-{}", self.seed))
            .description(format!(
                "The generated world of the speed-up study (seed {}): 3×3 maps of 50×50 cells, random rectangular obstacles, four random via-points per map, linkage via-points on the shared borders; P = 0.99^length",
                self.seed
            ))
            .grid(&self.grid, (50, 50))
            .auto_linkage(false);
        for p in &self.points {
            b = b.via_point(p.name.clone(), p.cell.row, p.cell.col);
        }
        Ok(b.reach(self.start, self.target)
            .learning(&sculpt_learn::LearnParams::PAPER)
            .known(&self.execution)
            .converge("plain")
            .expect("plain", NamedCheck::ReachesTarget)
            .expect("plain", NamedCheck::LoopFree)
            .expect("plain", NamedCheck::Converged)
            .build()?)
    }
}
