//! The sweep file (RON) and its validated form.

use std::path::{Path, PathBuf};

use sculpt_experiment::{Budget, Schedule as EpsilonSchedule, WINDOW};
use sculpt_scenario::{Edit, Fragment};
use serde::{Deserialize, Serialize};

use crate::SweepError;
use crate::key::{Key, fnv1a64, number};

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "Sweep")]
struct SweepDto {
    name: String,
    #[serde(default)]
    description: String,
    scenarios: Vec<String>,
    seeds: SeedsDto,
    #[serde(default = "one")]
    final_rewards: Vec<f64>,
    schedules: Vec<ScheduleDto>,
    #[serde(default)]
    baseline: String,
    #[serde(default)]
    record: RecordDto,
}

fn one() -> Vec<f64> {
    vec![1.0]
}

#[derive(Deserialize)]
enum SeedsDto {
    Range(u64, u64),
    List(Vec<u64>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename = "Schedule")]
struct ScheduleDto {
    name: String,
    #[serde(default)]
    edit: Edit,
    #[serde(default)]
    steps: Fragment,
    #[serde(default)]
    along_optimal_route: bool,
    #[serde(default)]
    only: Vec<String>,
    #[serde(default)]
    claim: Claim,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
enum RecordDto {
    Speed {
        #[serde(default = "episodes")]
        episodes: usize,
        #[serde(default = "epsilon")]
        epsilon: f64,
        #[serde(default = "max_steps")]
        max_steps: usize,
        #[serde(default)]
        half_life: Option<f64>,
    },
    Report,
}

fn episodes() -> usize {
    Budget::DEFAULT.episodes
}
fn epsilon() -> f64 {
    Budget::DEFAULT.epsilon
}
fn max_steps() -> usize {
    Budget::DEFAULT.max_steps
}

impl Default for RecordDto {
    fn default() -> Self {
        RecordDto::Speed {
            episodes: episodes(),
            epsilon: epsilon(),
            max_steps: max_steps(),
            half_life: None,
        }
    }
}

/// The direction a schedule is claimed to move cumulative regret against
/// the baseline: the claim its comparison's verdict is about.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Claim {
    /// Advice lowers regret: a speed-up (the default).
    #[default]
    Lower,
    /// Advice raises regret: tuning away from the optimum costs time.
    Higher,
}

/// What each run records.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum RecordKind {
    /// The learning-speed measures of one P-learnt run (cumulative regret,
    /// time to the reference route, the final route), with this budget
    /// (its `seeds` unused: the sweep's seeds are the runs).
    Speed {
        /// Episodes of exploration.
        episodes: usize,
        /// ε of the ε-greedy exploration.
        epsilon: f64,
        /// Executions per episode at most.
        max_steps: usize,
        /// ε halves every this many episodes; `None`: fixed.
        half_life: Option<f64>,
    },
    /// The scenario's replay report, as `cargo xtask run --json` writes one.
    Report,
}

impl RecordKind {
    /// The budget of a `Speed` record.
    pub fn budget(&self) -> Option<Budget> {
        match *self {
            RecordKind::Speed {
                episodes,
                epsilon,
                max_steps,
                half_life,
            } => Some(Budget {
                seeds: 1,
                episodes,
                epsilon,
                max_steps,
                schedule: half_life.map_or(EpsilonSchedule::Fixed, |half_life| {
                    EpsilonSchedule::Decaying { half_life }
                }),
            }),
            RecordKind::Report => None,
        }
    }
}

/// An advice schedule: what each run of it is advised.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScheduleSpec {
    /// Its name (part of the key).
    pub name: String,
    /// How `steps` meet the scenario's timeline.
    pub edit: Edit,
    /// The steps, by names, as RON (a scenario's timeline syntax).
    pub steps: String,
    /// Advice along the route the learner converges to with P known and no
    /// advice (one `Pair` per step), before `steps`.
    pub along_optimal_route: bool,
    /// The scenarios it applies to (empty: all).
    pub only: Vec<String>,
    /// The claim of its comparison with the baseline.
    pub claim: Claim,
}

impl ScheduleSpec {
    /// Whether it applies to `scenario`.
    pub fn applies_to(&self, scenario: &str) -> bool {
        self.only.is_empty() || self.only.iter().any(|s| s == scenario)
    }

    pub(crate) fn fragment(&self) -> Fragment {
        ron::from_str(&self.steps).expect("steps written by the manifest read back")
    }
}

/// A scenario of the sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScenarioSpec {
    /// Its key: the file name without `.ron`.
    pub name: String,
    /// The path as the sweep file writes it.
    pub path: String,
    /// FNV-1a 64 of the file's bytes when the sweep was opened (hex), so
    /// that records of an edited scenario are not mixed with others.
    pub fnv: String,
}

/// Everything that defines a sweep's keys and runs: what `sweep.json` in
/// a records folder holds, and all that `merge` needs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The format, 1.
    pub format: u32,
    /// The sweep's name.
    pub name: String,
    /// FNV-1a 64 (hex) of this manifest as JSON with this field empty.
    pub fingerprint: String,
    /// The scenarios.
    pub scenarios: Vec<ScenarioSpec>,
    /// The seeds, in the file's order (after `--seeds N`).
    pub seeds: Vec<u64>,
    /// The final rewards.
    pub final_rewards: Vec<f64>,
    /// The advice schedules.
    pub schedules: Vec<ScheduleSpec>,
    /// The schedule every other is compared with.
    pub baseline: String,
    /// What each run records.
    pub record: RecordKind,
}

impl Manifest {
    /// Every key of the sweep, in the order of the file (scenario, R,
    /// schedule, seed).
    pub fn keys(&self) -> Vec<Key> {
        let mut keys = Vec::new();
        for s in &self.scenarios {
            for &r in &self.final_rewards {
                for h in self.schedules.iter().filter(|h| h.applies_to(&s.name)) {
                    for &seed in &self.seeds {
                        keys.push(Key {
                            scenario: s.name.clone(),
                            seed,
                            final_reward: r,
                            schedule: h.name.clone(),
                        });
                    }
                }
            }
        }
        keys
    }

    fn fingerprinted(mut self) -> Manifest {
        self.fingerprint = String::new();
        let text = serde_json::to_string(&self).expect("a manifest is JSON");
        self.fingerprint = format!("{:016x}", fnv1a64(text.as_bytes()));
        self
    }

    /// `name (fingerprint)`.
    pub fn label(&self) -> String {
        format!("{} ({})", self.name, self.fingerprint)
    }
}

/// A validated sweep file.
#[derive(Clone, Debug)]
pub struct Sweep {
    file: PathBuf,
    description: String,
    paths: Vec<PathBuf>,
    manifest: Manifest,
}

impl Sweep {
    /// Reads and validates the sweep file at `path`. Scenario paths are
    /// relative to its folder; the scenarios are loaded when runs need them
    /// (a scenario that does not load gives failure records, not an error
    /// here).
    ///
    /// # Errors
    /// An unreadable file; RON syntax; and the rules of docs/sweeps.md,
    /// each located at `file:line:column` with a hint.
    pub fn load(path: impl AsRef<Path>) -> Result<Sweep, SweepError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| SweepError::Read {
            file: path.to_path_buf(),
            source,
        })?;
        Sweep::parse(&text, path)
    }

    /// Validates sweep `text` as if read from `path`.
    ///
    /// # Errors
    /// As [`Sweep::load`].
    pub fn parse(text: &str, path: &Path) -> Result<Sweep, SweepError> {
        let at = Places { file: path, text };
        let dto: SweepDto = ron::from_str(text).map_err(|e| SweepError::Invalid {
            file: path.to_path_buf(),
            line: e.span.start.line,
            column: e.span.start.col,
            message: e.code.to_string(),
            hint: "a sweep is `Sweep(name: ..., scenarios: [...], seeds: Range(0, 100), final_rewards: [1.0], schedules: [Schedule(name: \"none\")], record: Speed())`; see docs/sweeps.md".into(),
        })?;
        let dir = path.parent().unwrap_or(Path::new(""));
        let (specs, paths) = scenarios(&dto, dir, &at)?;
        let seeds = seeds(&dto.seeds, &at)?;
        final_rewards(&dto.final_rewards, &at)?;
        let record = record(&dto.record, &at)?;
        let schedules = schedules(&dto, &specs, &record, &at)?;
        let baseline = match dto.baseline.as_str() {
            "" => schedules[0].name.clone(),
            b => {
                let found = schedules.iter().find(|h| h.name == b).ok_or_else(|| {
                    at.invalid(
                        &format!("{b:?}"),
                        format!("baseline {b:?} is not a schedule"),
                        format!("one of {}", names(schedules.iter().map(|h| &h.name))),
                    )
                })?;
                found.name.clone()
            }
        };
        if let Some(h) = schedules
            .iter()
            .find(|h| h.name == baseline && !h.only.is_empty())
        {
            return Err(at.invalid(
                "only",
                format!(
                    "the baseline schedule {:?} must apply to every scenario",
                    h.name
                ),
                "remove its `only`, or choose another baseline",
            ));
        }
        if dto.name.trim().is_empty() {
            return Err(at.invalid("name", "the sweep's name is empty", "name: \"my-sweep\""));
        }
        let manifest = Manifest {
            format: 1,
            name: dto.name,
            fingerprint: String::new(),
            scenarios: specs,
            seeds,
            final_rewards: dto.final_rewards,
            schedules,
            baseline,
            record,
        }
        .fingerprinted();
        Ok(Sweep {
            file: path.to_path_buf(),
            description: dto.description,
            paths,
            manifest,
        })
    }

    /// Keeps the first `n` seeds of the file (a quick look); the records
    /// of a sweep cut so are a sweep of their own (another fingerprint).
    pub fn with_seeds(mut self, n: usize) -> Sweep {
        let mut m = self.manifest.clone();
        m.seeds.truncate(n);
        self.manifest = m.fingerprinted();
        self
    }

    /// The file it was read from.
    pub fn file(&self) -> &Path {
        &self.file
    }

    /// Its free text.
    pub fn description(&self) -> &str {
        &self.description
    }

    /// Its manifest: name, fingerprint, scenarios, seeds, rewards,
    /// schedules, baseline, record kind.
    pub fn manifest(&self) -> &Manifest {
        &self.manifest
    }

    /// The resolved path of each scenario, in the manifest's order.
    pub fn scenario_paths(&self) -> &[PathBuf] {
        &self.paths
    }

    /// Every key (see [`Manifest::keys`]).
    pub fn keys(&self) -> Vec<Key> {
        self.manifest.keys()
    }
}

struct Places<'a> {
    file: &'a Path,
    text: &'a str,
}

impl Places<'_> {
    /// An error at the first occurrence of `needle` in the text (1:1 if
    /// absent).
    fn invalid(
        &self,
        needle: &str,
        message: impl Into<String>,
        hint: impl Into<String>,
    ) -> SweepError {
        let offset = self.text.find(needle).unwrap_or(0);
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let column = before.rfind('\n').map_or(offset, |i| offset - i - 1) + 1;
        SweepError::Invalid {
            file: self.file.to_path_buf(),
            line,
            column,
            message: message.into(),
            hint: hint.into(),
        }
    }
}

fn names<'a>(it: impl Iterator<Item = &'a String>) -> String {
    it.map(|s| format!("{s:?}")).collect::<Vec<_>>().join(", ")
}

fn scenarios(
    dto: &SweepDto,
    dir: &Path,
    at: &Places<'_>,
) -> Result<(Vec<ScenarioSpec>, Vec<PathBuf>), SweepError> {
    if dto.scenarios.is_empty() {
        return Err(at.invalid(
            "scenarios",
            "no scenarios",
            "scenarios: [\"../paper.ron\"] (paths relative to the sweep file)",
        ));
    }
    let mut specs: Vec<ScenarioSpec> = Vec::new();
    let mut paths = Vec::new();
    for p in &dto.scenarios {
        let path = dir.join(p);
        let name = Path::new(p)
            .file_name()
            .map(|f| f.to_string_lossy().trim_end_matches(".ron").to_string())
            .unwrap_or_default();
        if name.is_empty() {
            return Err(at.invalid(
                &format!("{p:?}"),
                format!("{p:?} names no file"),
                "a path to a .ron scenario",
            ));
        }
        if let Some(other) = specs.iter().find(|s| s.name == name) {
            return Err(at.invalid(
                &format!("{p:?}"),
                format!(
                    "{p:?} and {:?} have the same file name {name:?}, which is a run's key",
                    other.path
                ),
                "rename one of the files",
            ));
        }
        let fnv = std::fs::read(&path)
            .map_or_else(|_| "unreadable".into(), |b| format!("{:016x}", fnv1a64(&b)));
        specs.push(ScenarioSpec {
            name,
            path: p.clone(),
            fnv,
        });
        paths.push(path);
    }
    Ok((specs, paths))
}

fn seeds(dto: &SeedsDto, at: &Places<'_>) -> Result<Vec<u64>, SweepError> {
    match dto {
        SeedsDto::Range(a, b) => {
            if a >= b {
                return Err(at.invalid(
                    "Range",
                    format!("seeds Range({a}, {b}) is empty"),
                    "Range(START, END) runs START..END, END excluded: Range(0, 100)",
                ));
            }
            Ok((*a..*b).collect())
        }
        SeedsDto::List(v) => {
            if v.is_empty() {
                return Err(at.invalid("List", "no seeds", "List([0, 1, 2]) or Range(0, 100)"));
            }
            let mut sorted = v.clone();
            sorted.sort_unstable();
            if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
                return Err(at.invalid(
                    "List",
                    format!("seed {} is listed twice", w[0]),
                    "list each seed once",
                ));
            }
            Ok(v.clone())
        }
    }
}

fn final_rewards(rs: &[f64], at: &Places<'_>) -> Result<(), SweepError> {
    if rs.is_empty() {
        return Err(at.invalid("final_rewards", "no final rewards", "final_rewards: [1.0]"));
    }
    for (i, &r) in rs.iter().enumerate() {
        if !(r.is_finite() && r > 0.0) {
            return Err(at.invalid(
                "final_rewards",
                format!("final_rewards[{i}] is {r}: R must be a finite number > 0"),
                "final_rewards: [1.0, 10.0]",
            ));
        }
        if rs[..i].contains(&r) {
            return Err(at.invalid(
                "final_rewards",
                format!("R = {} is listed twice", number(r)),
                "list each final reward once",
            ));
        }
    }
    Ok(())
}

fn record(dto: &RecordDto, at: &Places<'_>) -> Result<RecordKind, SweepError> {
    Ok(match *dto {
        RecordDto::Report => RecordKind::Report,
        RecordDto::Speed {
            episodes,
            epsilon,
            max_steps,
            half_life,
        } => {
            if episodes <= WINDOW {
                return Err(at.invalid(
                    "episodes",
                    format!(
                        "{episodes} episodes: a Speed record needs more than the window of {WINDOW}"
                    ),
                    "episodes: 150",
                ));
            }
            if !(0.0..=1.0).contains(&epsilon) {
                return Err(at.invalid(
                    "epsilon",
                    format!("epsilon {epsilon} is not a probability"),
                    "epsilon: 0.2",
                ));
            }
            if max_steps == 0 {
                return Err(at.invalid(
                    "max_steps",
                    "max_steps is 0: no execution would run",
                    "max_steps: 40",
                ));
            }
            if let Some(h) = half_life
                && !(h.is_finite() && h > 0.0)
            {
                return Err(at.invalid(
                    "half_life",
                    format!("half_life {h} must be a finite number of episodes > 0"),
                    "half_life: Some(50.0), or leave it out for a fixed ε",
                ));
            }
            RecordKind::Speed {
                episodes,
                epsilon,
                max_steps,
                half_life,
            }
        }
    })
}

fn schedules(
    dto: &SweepDto,
    specs: &[ScenarioSpec],
    record: &RecordKind,
    at: &Places<'_>,
) -> Result<Vec<ScheduleSpec>, SweepError> {
    if dto.schedules.is_empty() {
        return Err(at.invalid(
            "schedules",
            "no advice schedules",
            "schedules: [Schedule(name: \"none\")]",
        ));
    }
    let mut out: Vec<ScheduleSpec> = Vec::new();
    for h in &dto.schedules {
        let quoted = format!("{:?}", h.name);
        if h.name.trim().is_empty() {
            return Err(at.invalid(
                "Schedule",
                "a schedule with an empty name",
                "Schedule(name: \"none\")",
            ));
        }
        if out.iter().any(|o| o.name == h.name) {
            return Err(at.invalid(
                &quoted,
                format!("schedule {quoted} is given twice"),
                "give each schedule its own name",
            ));
        }
        for s in &h.only {
            if !specs.iter().any(|x| &x.name == s) {
                return Err(at.invalid(
                    &format!("{s:?}"),
                    format!(
                        "schedule {quoted} is only for {s:?}, which is not a scenario of the sweep"
                    ),
                    format!(
                        "scenarios are named by their file name without .ron: {}",
                        names(specs.iter().map(|x| &x.name))
                    ),
                ));
            }
        }
        if matches!(record, RecordKind::Speed { .. }) && !h.steps.only_advice() {
            return Err(at.invalid(
                &quoted,
                format!("schedule {quoted} has steps other than Advise: a Speed record gives all its advice before learning, and its budget does the learning"),
                "keep only Advise(...) steps, or record: Report",
            ));
        }
        out.push(ScheduleSpec {
            name: h.name.clone(),
            edit: h.edit,
            steps: h.steps.to_ron(),
            along_optimal_route: h.along_optimal_route,
            only: h.only.clone(),
            claim: h.claim,
        });
    }
    Ok(out)
}
