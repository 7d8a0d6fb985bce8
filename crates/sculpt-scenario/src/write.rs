//! Writing a scenario back as RON: one self-contained file, its world
//! inline.

use sculpt_advice::Advice;

use crate::dto::{CheckDto, ExpectDto, PointDto, RecommendDto, ScenarioDto, StepDto, WorldDto};
use crate::{Check, Expectation, Scenario, ScenarioError, Step};

impl Scenario {
    /// This scenario as RON text that [`Scenario::parse`] and
    /// [`Scenario::parse_uploaded`] accept, with `timeline` and `expect`
    /// in place of its own (pass `&self.timeline, &self.expect` to keep
    /// them): the advisor's Save.
    ///
    /// The text names no file. Its world is a `Grid` world: the whole grid
    /// ([`sculpt_topo::World::grid`], padded to whole maps) as rows, the
    /// world's map size, every via-point (linkage ones included, so
    /// `auto_linkage: false`) and every feature in the world's own order at
    /// its global cell, the sensing radius and `max_memory_gb` kept; it
    /// builds the same world, so ties break the same way and the timeline
    /// replays to the same phases. The task, learning and rewards sections
    /// are written as they were read (numbers in their shortest form that
    /// reads back exactly; defaults spelt out), and via-points by name.
    pub fn to_ron(&self, timeline: &[Step], expect: &[Expectation]) -> String {
        text_of(&self.saved_dto(timeline, expect))
    }

    /// This scenario with `timeline` and `expect` in place of its own, its
    /// world inline (as [`Scenario::to_ron`] writes it), validated by the
    /// same code that validates a file — without writing text and parsing
    /// it back. What an advisor's Save checks before it writes.
    ///
    /// # Errors
    /// As [`Scenario::parse_uploaded`]: a timeline or expectation that a
    /// scenario may not hold (an `Explore` step with P known, an
    /// expectation naming no phase, …), located at `<NAME> (saved):1:1`
    /// with the value named in the message.
    pub fn with_timeline(
        &self,
        timeline: &[Step],
        expect: &[Expectation],
    ) -> Result<Scenario, ScenarioError> {
        let file = std::path::PathBuf::from(format!("{} (saved)", self.name));
        // A scenario loaded from a file may have raised its work limit:
        // the saved one keeps it.
        let anything = sculpt_topo::WorkLimits {
            max_bytes: u64::MAX,
        };
        crate::builder::lower(self.saved_dto(timeline, expect), &file, anything)
    }

    pub(crate) fn saved_dto(&self, timeline: &[Step], expect: &[Expectation]) -> ScenarioDto {
        ScenarioDto {
            name: self.name.clone(),
            description: self.description.clone(),
            world: self.grid_world(),
            task: self.dto.task.clone(),
            learning: self.dto.learning.clone(),
            rewards: self.dto.rewards.clone(),
            timeline: timeline.iter().map(|s| self.step_dto(s)).collect(),
            expect: expect.iter().map(|e| self.expect_dto(e)).collect(),
        }
    }
}

/// A scenario DTO as the RON text every writer produces.
pub(crate) fn text_of(dto: &ScenarioDto) -> String {
    let config = ron::ser::PrettyConfig::new()
        .struct_names(true)
        .new_line("\n".to_string());
    let text = ron::ser::to_string_pretty(dto, config)
        .expect("a scenario's names, numbers and lists are RON");
    format!(
        "// Saved by sculpt (Scenario::to_ron): the world's grid is inline, so this\n\
         // file reads no other file.\n{text}\n"
    )
}

impl Scenario {
    /// The world as a `Grid` world section.
    fn grid_world(&self) -> WorldDto {
        let world = &self.world;
        let point = |name: &str, cell: sculpt_grid::Cell| -> PointDto {
            (name.to_string(), cell.row, cell.col)
        };
        let max_memory_gb = match self.dto.world {
            WorldDto::Maps { max_memory_gb, .. }
            | WorldDto::Split { max_memory_gb, .. }
            | WorldDto::Grid { max_memory_gb, .. } => max_memory_gb,
        };
        WorldDto::Grid {
            rows: world.grid().to_string().lines().map(String::from).collect(),
            map_size: (world.tiling().map_rows(), world.tiling().map_cols()),
            auto_linkage: false,
            via_points: world
                .via_points()
                .iter()
                .map(|v| point(&v.name, v.cell))
                .collect(),
            features: world
                .features()
                .iter()
                .map(|f| point(&f.name, f.cell))
                .collect(),
            sensing_radius: world.config().sensing_radius,
            max_memory_gb,
        }
    }

    fn step_dto(&self, step: &Step) -> StepDto {
        match step {
            Step::Converge(label) => StepDto::Converge(label.clone()),
            Step::Sweeps(n) => StepDto::Sweeps(*n),
            Step::Explore(n, label) => StepDto::Explore(*n, label.clone()),
            Step::Advise(a) => StepDto::Advise(self.recommend_dto(a)),
        }
    }

    fn recommend_dto(&self, a: &Advice) -> RecommendDto {
        let name = |s| self.state_name(s).to_string();
        match *a {
            Advice::Pair { state, target } => RecommendDto::Pair(name(state), name(target)),
            Advice::State { state, from: None } => RecommendDto::State(name(state)),
            Advice::State {
                state,
                from: Some(from),
            } => RecommendDto::StateFrom(name(state), name(from)),
        }
    }

    fn expect_dto(&self, e: &Expectation) -> ExpectDto {
        let name = |s| self.state_name(s).to_string();
        let check = match &e.check {
            Check::GreedyPath(path) => {
                CheckDto::GreedyPath(path.iter().map(|&s| name(s)).collect())
            }
            Check::PassesThrough(s) => CheckDto::PassesThrough(name(*s)),
            Check::Avoids(s) => CheckDto::Avoids(name(*s)),
            Check::LoopFree => CheckDto::LoopFree,
            Check::Loops => CheckDto::Loops,
            Check::ReachesTarget => CheckDto::ReachesTarget,
            Check::WithinBounds => CheckDto::WithinBounds,
            Check::Converged => CheckDto::Converged,
            Check::SpeedupAtLeast(x) => CheckDto::SpeedupAtLeast(*x),
        };
        (e.phase.clone(), check)
    }
}
