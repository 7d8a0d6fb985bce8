//! The RON scenario format, as plain serde data. Converted into the
//! validated core types by [`crate::Scenario::load`]; nothing here is
//! trusted. Serialized back by [`crate::Scenario::to_ron`].

use serde::{Deserialize, Serialize};

/// A whole scenario file: `Scenario(...)`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Scenario")]
pub(crate) struct ScenarioDto {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub world: WorldDto,
    pub task: TaskDto,
    #[serde(default)]
    pub learning: LearningDto,
    #[serde(default)]
    pub rewards: RewardsDto,
    #[serde(default)]
    pub timeline: Vec<StepDto>,
    #[serde(default)]
    pub expect: Vec<ExpectDto>,
}

/// `(NAME, ROW, COL)`.
pub(crate) type PointDto = (String, usize, usize);

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) enum WorldDto {
    /// Separate map files laid out row-major.
    Maps {
        /// Maps down × across.
        layout: (usize, usize),
        maps: Vec<String>,
        #[serde(default)]
        points: Option<String>,
        #[serde(default)]
        via_points: Vec<PointDto>,
        #[serde(default)]
        features: Vec<PointDto>,
        #[serde(default = "default_radius")]
        sensing_radius: f64,
        #[serde(default)]
        max_memory_gb: Option<f64>,
    },
    /// One map file split into maps.
    Split {
        map: String,
        #[serde(default = "default_map_size")]
        map_size: (usize, usize),
        #[serde(default)]
        auto_linkage: bool,
        #[serde(default)]
        points: Option<String>,
        #[serde(default)]
        via_points: Vec<PointDto>,
        #[serde(default)]
        features: Vec<PointDto>,
        #[serde(default = "default_radius")]
        sensing_radius: f64,
        #[serde(default)]
        unknown_as_free: bool,
        #[serde(default)]
        max_memory_gb: Option<f64>,
    },
    /// The whole occupancy grid inline, one text row per grid row (`#`
    /// obstacle, `.` free), split into maps as `Split` does; reads no file.
    Grid {
        rows: Vec<String>,
        #[serde(default = "default_map_size")]
        map_size: (usize, usize),
        #[serde(default)]
        auto_linkage: bool,
        #[serde(default)]
        via_points: Vec<PointDto>,
        #[serde(default)]
        features: Vec<PointDto>,
        #[serde(default = "default_radius")]
        sensing_radius: f64,
        #[serde(default)]
        max_memory_gb: Option<f64>,
    },
}

fn default_radius() -> f64 {
    12.0
}

fn default_map_size() -> (usize, usize) {
    (50, 50)
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) enum TargetDto {
    ViaPoint(String),
    Feature(String),
    /// No goal (a patrol task).
    Nothing,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Task")]
pub(crate) struct TaskDto {
    pub start: String,
    pub target: TargetDto,
    #[serde(default = "default_final_reward")]
    pub final_reward: f64,
    #[serde(default)]
    pub avoid: Vec<(String, f64)>,
    #[serde(default)]
    pub intermediate: Vec<(String, String, f64)>,
}

fn default_final_reward() -> f64 {
    1.0
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) enum ExecutionDto {
    Deterministic,
    LengthDecay { per_cell: f64 },
    Slip { p_slip: f64, budget_factor: f64 },
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) enum ProbabilitiesDto {
    /// P stated by the model (the slip model is estimated by Monte Carlo).
    Known(ExecutionDto),
    /// P learnt from executions in the simulator.
    Learnt {
        model: ExecutionDto,
        #[serde(default = "default_prior")]
        prior: (f64, f64),
        #[serde(default = "default_epsilon")]
        epsilon: f64,
        #[serde(default = "default_max_steps")]
        max_steps: usize,
        #[serde(default = "default_sweeps_per_step")]
        sweeps_per_step: usize,
    },
}

fn default_prior() -> (f64, f64) {
    (1.0, 1.0)
}
fn default_epsilon() -> f64 {
    0.2
}
fn default_max_steps() -> usize {
    50
}
fn default_sweeps_per_step() -> usize {
    1
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize)]
pub(crate) enum UpdateDto {
    Synchronous,
    InPlace,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, rename = "Learning")]
pub(crate) struct LearningDto {
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    #[serde(default = "default_alpha")]
    pub alpha_v: f64,
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    #[serde(default = "default_max_sweeps")]
    pub max_sweeps: usize,
    #[serde(default = "default_update")]
    pub update: UpdateDto,
    #[serde(default = "default_probabilities")]
    pub probabilities: ProbabilitiesDto,
    #[serde(default)]
    pub seed: u64,
}

fn default_gamma() -> f64 {
    0.9
}
fn default_alpha() -> f64 {
    0.1
}
fn default_tolerance() -> f64 {
    1e-10
}
fn default_max_sweeps() -> usize {
    100_000
}
fn default_update() -> UpdateDto {
    UpdateDto::Synchronous
}
fn default_probabilities() -> ProbabilitiesDto {
    ProbabilitiesDto::Known(ExecutionDto::Deterministic)
}

impl Default for LearningDto {
    fn default() -> Self {
        LearningDto {
            gamma: default_gamma(),
            alpha_v: default_alpha(),
            tolerance: default_tolerance(),
            max_sweeps: default_max_sweeps(),
            update: default_update(),
            probabilities: default_probabilities(),
            seed: 0,
        }
    }
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) enum RewardsDto {
    #[default]
    Paper,
    Generic {
        k: f64,
    },
    Unbounded {
        k: f64,
    },
    Potential {
        k: f64,
    },
}

#[derive(Clone, Debug, Deserialize, Serialize)]
pub(crate) enum RecommendDto {
    Pair(String, String),
    State(String),
    StateFrom(String, String),
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) enum StepDto {
    /// Sweep to convergence (or the budget); a labelled snapshot.
    Converge(String),
    /// Exactly this many sweeps.
    Sweeps(usize),
    /// Explore this many episodes (learnt P); a labelled snapshot.
    Explore(usize, String),
    /// Give advice.
    Advise(RecommendDto),
}

#[derive(Clone, Debug, Deserialize, Serialize)]
pub(crate) enum CheckDto {
    GreedyPath(Vec<String>),
    PassesThrough(String),
    Avoids(String),
    LoopFree,
    Loops,
    ReachesTarget,
    WithinBounds,
    Converged,
    SpeedupAtLeast(f64),
}

/// `(PHASE, CHECK)`.
pub(crate) type ExpectDto = (String, CheckDto);
