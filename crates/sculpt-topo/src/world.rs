//! The topological world: maps, via-points, controllers and the
//! connectivity graph.

use std::sync::{Arc, OnceLock};

use rayon::prelude::*;
use sculpt_grid::{Cell, Grid, MapId, Occupancy, Tiling};
use sculpt_harmonic::faer::Par;
use sculpt_harmonic::{DirectSolver, Field, GridSymbolic, HarmonicError};

use crate::points::valid_name;
use crate::visibility::line_of_sight;
use crate::{ItemKind, PointSpec, TopoError, WorkLimits};

/// A via-point: a state of the learner. Indices follow the order the
/// via-points were given in.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
#[repr(transparent)]
pub struct ViaPointId(pub u32);

/// The controller `a^t` whose goal is via-point `t`: one action per
/// via-point, so an action is named by its target's index.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
#[repr(transparent)]
pub struct ActionId(pub u32);

/// A visual feature.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
#[repr(transparent)]
pub struct FeatureId(pub u32);

impl ViaPointId {
    /// The index as a `usize`.
    pub fn get(self) -> usize {
        self.0 as usize
    }

    /// The action `a^self` that leads to this via-point.
    pub fn action(self) -> ActionId {
        ActionId(self.0)
    }
}

impl ActionId {
    /// The via-point `t` this controller `a^t` leads to.
    pub fn target(self) -> ViaPointId {
        ViaPointId(self.0)
    }
}

impl FeatureId {
    /// The index as a `usize`.
    pub fn get(self) -> usize {
        self.0 as usize
    }
}

/// Parameters of a world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldConfig {
    /// A feature is seen from a via-point within this Euclidean distance
    /// between cell centres, in cells (> 0), given a line of sight.
    pub sensing_radius: f64,
}

impl WorldConfig {
    /// The paper world's parameters: sensing radius 12 cells.
    pub const PAPER: WorldConfig = WorldConfig {
        sensing_radius: 12.0,
    };
}

/// A via-point of a built world.
#[derive(Clone, Debug, PartialEq)]
pub struct ViaPoint {
    /// Its name.
    pub name: String,
    /// Its global cell.
    pub cell: Cell,
    /// The maps it belongs to, ascending: one, or two (or more) for a
    /// linkage via-point on a shared border.
    pub maps: Vec<MapId>,
}

impl ViaPoint {
    /// Whether this is a linkage via-point (it belongs to more than one map).
    pub fn is_linkage(&self) -> bool {
        self.maps.len() > 1
    }
}

/// A visual feature of a built world.
#[derive(Clone, Debug, PartialEq)]
pub struct Feature {
    /// Its name.
    pub name: String,
    /// Its global cell.
    pub cell: Cell,
}

/// An applicable state-action pair `(s, a^t)` with its controller's
/// geometric path.
#[derive(Clone, Debug, PartialEq)]
pub struct Edge {
    /// The state `s`.
    pub from: ViaPointId,
    /// The target `t` of the action `a^t`.
    pub to: ViaPointId,
    /// The map whose controller runs (for two linkage via-points that share
    /// two maps, the one with the shorter path, the lower id on a tie).
    pub map: MapId,
    /// The cells of the controller's path, global, `s` first and `t` last.
    pub cells: Vec<Cell>,
    /// Its length in cells (1 per orthogonal step, √2 per diagonal one).
    pub length: f64,
}

/// What a [`World`]'s largest parts take on the heap ([`World::memory`]).
/// The rest (via-points, the CSR arrays, sightings) is small beside them on
/// large worlds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WorldMemory {
    /// The number of harmonic fields kept. The build traces every
    /// controller's path and keeps none; a simulator with slips
    /// ([`ExecutionModel::Slip`](crate::ExecutionModel::Slip)) makes a map's
    /// fields (one per via-point in its domain) when it first slips there.
    pub field_count: usize,
    /// Their ψ values: 8 bytes a cell of a map's domain (the map and its
    /// one-cell ring).
    pub fields: usize,
    /// The controllers' geometric paths ([`Edge::cells`]).
    pub paths: usize,
    /// The world's grid and every domain's grid (one byte a cell).
    pub grids: usize,
}

/// The compact adjacency of the connectivity graph, for learners that sweep
/// every state-action pair: the actions applicable at state `s` are
/// `actions[offsets[s]..offsets[s + 1]]`, ascending, and `lengths` holds
/// their path lengths in the same order.
#[derive(Clone, Copy, Debug)]
pub struct Csr<'a> {
    /// `len() == states + 1`; `offsets[0] == 0`.
    pub offsets: &'a [u32],
    /// The applicable actions, state by state.
    pub actions: &'a [ActionId],
    /// Path lengths of the pairs, parallel to `actions`.
    pub lengths: &'a [f64],
}

impl Csr<'_> {
    /// Number of states.
    pub fn states(&self) -> usize {
        self.offsets.len() - 1
    }

    /// The index range of state `s`'s pairs.
    pub fn range(&self, s: ViaPointId) -> std::ops::Range<usize> {
        self.offsets[s.get()] as usize..self.offsets[s.get() + 1] as usize
    }
}

/// One map's controller domain: the map plus a one-cell halo of its
/// neighbours' facing border cells.
#[derive(Debug)]
pub(crate) struct Domain {
    pub(crate) map: MapId,
    /// Global cell of the domain's cell (1, 1), i.e. the map's origin.
    origin: Cell,
    pub(crate) grid: Grid,
    /// Via-points in the domain, ascending.
    pub(crate) members: Vec<ViaPointId>,
    /// Their domain cells, parallel to `members`.
    locals: Vec<Cell>,
    /// The symbolic analysis shared by every map of the world.
    symbolic: Arc<GridSymbolic>,
    /// The harmonic field of each member, parallel to `members`: made when
    /// first asked for (the simulator's slips), not kept from the build,
    /// whose controllers' paths are all a world needs otherwise. The same
    /// factorization and solves as at the build, so the same values, bit
    /// for bit.
    fields: OnceLock<Vec<Field>>,
}

impl Domain {
    /// The domain cell of a global cell, if it is in the domain's rectangle.
    pub(crate) fn to_local(&self, global: Cell) -> Option<Cell> {
        let r = (global.row + 1).checked_sub(self.origin.row)?;
        let c = (global.col + 1).checked_sub(self.origin.col)?;
        let local = Cell::new(r, c);
        self.grid.contains(local).then_some(local)
    }

    /// The global cell of a domain cell that lies in the world.
    pub(crate) fn to_global(&self, local: Cell) -> Cell {
        Cell::new(
            self.origin.row + local.row - 1,
            self.origin.col + local.col - 1,
        )
    }

    /// The field of member `t` (`Ok(None)` if `t` is no member), made with
    /// every other member's on the first call.
    ///
    /// # Errors
    /// The harmonic solver's, which the build met first (it made the same
    /// fields), so a built world does not return them.
    pub(crate) fn field_of(&self, t: ViaPointId) -> Result<Option<&Field>, HarmonicError> {
        let Ok(k) = self.members.binary_search(&t) else {
            return Ok(None);
        };
        let fields = match self.fields.get() {
            Some(fields) => fields,
            None => {
                let made = self.solve()?;
                self.fields.get_or_init(|| made)
            }
        };
        Ok(Some(&fields[k]))
    }

    /// The fields of all members, in `members`' order, from one
    /// factorization.
    fn solve(&self) -> Result<Vec<Field>, HarmonicError> {
        let solver = DirectSolver::with_symbolic(Arc::clone(&self.symbolic), &self.grid, Par::Seq)?;
        solver.fields(&self.locals)
    }

    /// The fields made so far (none until the first [`Domain::field_of`]).
    fn kept_fields(&self) -> &[Field] {
        self.fields.get().map_or(&[], Vec::as_slice)
    }
}

/// The paper's abstract state space over a set of maps: via-points, one
/// controller per via-point, and the connectivity graph of applicable
/// state-action pairs with their geometric paths.
///
/// # Model
/// - Maps of one size tile the world without overlap ([`Tiling`]).
/// - A map's controller **domain** is the map plus a one-cell halo: the
///   cells just outside each of its four edges (its neighbours' facing
///   border cells; the four diagonal corner cells of the ring excluded;
///   cells outside the world are obstacles). This is how a linkage
///   via-point, which lies in one map's edge, can be a start and a goal in
///   both maps.
/// - A via-point **belongs** to every map whose domain holds its cell: its
///   own map, and the neighbour it faces if it lies on a shared border (a
///   **linkage** via-point).
/// - The controller `a^t` is **applicable** at `s` iff `s` and `t` belong to
///   a common map and lie in one 4-connected component of that map's domain
///   (decided exactly); its path is that map's harmonic controller path.
///   All fields of a map come from one factorization; all maps share one
///   symbolic analysis; maps are built in parallel (rayon).
///
/// Everything is ordered deterministically: via-points and features in the
/// order given, actions at a state ascending by target.
#[derive(Debug)]
pub struct World {
    tiling: Tiling,
    grid: Grid,
    via_points: Vec<ViaPoint>,
    features: Vec<Feature>,
    pub(crate) domains: Vec<Domain>,
    offsets: Vec<u32>,
    actions: Vec<ActionId>,
    lengths: Vec<f64>,
    edges: Vec<Edge>,
    sees: Vec<Vec<FeatureId>>,
    config: WorldConfig,
}

impl World {
    /// Builds a world from separate maps laid out by `tiling` (row-major by
    /// map: `maps[k]` is `MapId(k)`), with via-points and features at global
    /// cells.
    ///
    /// # Errors
    /// A wrong number of maps or a map of the wrong size; a via-point or
    /// feature with an invalid or duplicate name, outside every map, or on
    /// an obstacle; a non-positive or non-finite sensing radius; a
    /// controller that cannot reach its goal (f64 underflow).
    pub fn new(
        tiling: &Tiling,
        maps: &[Grid],
        via_points: &[PointSpec],
        features: &[PointSpec],
        config: &WorldConfig,
    ) -> Result<World, TopoError> {
        World::new_within(
            tiling,
            maps,
            via_points,
            features,
            config,
            &WorkLimits::DEFAULT,
        )
    }

    /// [`World::new`] with other work limits than [`WorkLimits::DEFAULT`].
    ///
    /// # Errors
    /// As [`World::new`], and [`TopoError::TooLarge`].
    pub fn new_within(
        tiling: &Tiling,
        maps: &[Grid],
        via_points: &[PointSpec],
        features: &[PointSpec],
        config: &WorldConfig,
        limits: &WorkLimits,
    ) -> Result<World, TopoError> {
        if maps.len() != tiling.len() {
            return Err(TopoError::MapCount {
                expected: tiling.len(),
                down: tiling.maps_down(),
                across: tiling.maps_across(),
                got: maps.len(),
            });
        }
        for (k, m) in maps.iter().enumerate() {
            if (m.rows(), m.cols()) != (tiling.map_rows(), tiling.map_cols()) {
                return Err(TopoError::MapSize {
                    map: k,
                    rows: tiling.map_rows(),
                    cols: tiling.map_cols(),
                    got_rows: m.rows(),
                    got_cols: m.cols(),
                });
            }
        }
        let grid = tiling.assemble(maps)?;
        World::build(*tiling, grid, via_points, features, config, limits)
    }

    /// Builds a world by splitting one large grid into maps of
    /// `map_rows × map_cols` cells (the paper's 50×50 by default elsewhere).
    /// A grid that is not a whole number of maps is padded at the bottom and
    /// right with obstacle cells.
    ///
    /// # Errors
    /// As [`World::new`].
    pub fn split(
        grid: &Grid,
        map_rows: usize,
        map_cols: usize,
        via_points: &[PointSpec],
        features: &[PointSpec],
        config: &WorldConfig,
    ) -> Result<World, TopoError> {
        let tiling = Tiling::covering(grid.rows(), grid.cols(), map_rows, map_cols)?;
        World::split_within(
            &tiling,
            grid,
            via_points,
            features,
            config,
            &WorkLimits::DEFAULT,
        )
    }

    /// [`World::split`] by a given tiling, refusing a world whose estimated
    /// work exceeds `limits` ([`crate::estimate_work`]) before building it.
    /// [`World::new`] and [`World::split`] apply [`WorkLimits::DEFAULT`].
    ///
    /// # Errors
    /// As [`World::new`], and [`TopoError::TooLarge`].
    pub fn split_within(
        tiling: &Tiling,
        grid: &Grid,
        via_points: &[PointSpec],
        features: &[PointSpec],
        config: &WorldConfig,
        limits: &WorkLimits,
    ) -> Result<World, TopoError> {
        let padded = tiling.pad(grid)?;
        World::build(*tiling, padded, via_points, features, config, limits)
    }

    pub(crate) fn build(
        tiling: Tiling,
        grid: Grid,
        via_specs: &[PointSpec],
        feature_specs: &[PointSpec],
        config: &WorldConfig,
        limits: &WorkLimits,
    ) -> Result<World, TopoError> {
        if !(config.sensing_radius > 0.0 && config.sensing_radius.is_finite()) {
            return Err(TopoError::InvalidParameter {
                name: "sensing_radius",
                value: config.sensing_radius,
                expected: "a finite number of cells > 0",
            });
        }
        validate_points(&grid, ItemKind::ViaPoint, via_specs)?;
        validate_points(&grid, ItemKind::Feature, feature_specs)?;
        crate::estimate_work(&tiling, via_specs).check(limits)?;

        let symbolic = Arc::new(
            GridSymbolic::new(tiling.map_rows() + 2, tiling.map_cols() + 2).map_err(|source| {
                TopoError::Harmonic {
                    map: MapId(0),
                    source,
                }
            })?,
        );
        let map_ids: Vec<MapId> = tiling.map_ids().collect();
        let near = via_points_near(&tiling, via_specs);
        let built: Vec<(Domain, Vec<Edge>)> = map_ids
            .par_iter()
            .map(|&map| build_domain(&tiling, &grid, map, via_specs, &near[map.get()], &symbolic))
            .collect::<Result<_, _>>()?;

        // Membership, and the best controller per pair over shared maps.
        let mut via_points: Vec<ViaPoint> = via_specs
            .iter()
            .map(|p| ViaPoint {
                name: p.name.clone(),
                cell: p.cell,
                maps: Vec::new(),
            })
            .collect();
        let mut candidates: Vec<Edge> = Vec::new();
        let mut domains = Vec::with_capacity(built.len());
        for (domain, edges) in built {
            for &v in &domain.members {
                via_points[v.get()].maps.push(domain.map);
            }
            candidates.extend(edges);
            domains.push(domain);
        }
        let (candidates, offsets) = best_controllers(candidates, via_points.len());
        let actions = candidates.iter().map(|e| e.to.action()).collect();
        let lengths = candidates.iter().map(|e| e.length).collect();

        let features: Vec<Feature> = feature_specs
            .iter()
            .map(|p| Feature {
                name: p.name.clone(),
                cell: p.cell,
            })
            .collect();
        let sees = sightings(&grid, &via_points, &features, config.sensing_radius);

        Ok(World {
            tiling,
            grid,
            via_points,
            features,
            domains,
            offsets,
            actions,
            lengths,
            edges: candidates,
            sees,
            config: *config,
        })
    }

    /// The tiling of the world into maps.
    pub fn tiling(&self) -> &Tiling {
        &self.tiling
    }

    /// The whole world as one grid (global cells).
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The parameters the world was built with.
    pub fn config(&self) -> &WorldConfig {
        &self.config
    }

    /// What the world's largest parts take on the heap, in bytes, counted
    /// from their lengths (not their allocators' rounding): see
    /// [`WorldMemory`].
    pub fn memory(&self) -> WorldMemory {
        let fields = self
            .domains
            .iter()
            .flat_map(|d| d.kept_fields())
            .map(|f| std::mem::size_of_val(f.psi_values()))
            .sum();
        let paths = self
            .edges
            .iter()
            .map(|e| std::mem::size_of_val(e.cells.as_slice()))
            .sum();
        let field_count = self.domains.iter().map(|d| d.kept_fields().len()).sum();
        let grids = self.grid.len() + self.domains.iter().map(|d| d.grid.len()).sum::<usize>();
        WorldMemory {
            field_count,
            fields,
            paths,
            grids,
        }
    }

    /// The via-points, indexed by [`ViaPointId`].
    pub fn via_points(&self) -> &[ViaPoint] {
        &self.via_points
    }

    /// One via-point.
    ///
    /// # Panics
    /// If `id` is not a via-point of this world.
    pub fn via_point(&self, id: ViaPointId) -> &ViaPoint {
        &self.via_points[id.get()]
    }

    /// Number of via-points (states).
    pub fn via_point_count(&self) -> usize {
        self.via_points.len()
    }

    /// All via-point ids, ascending.
    pub fn via_point_ids(&self) -> impl Iterator<Item = ViaPointId> + use<> {
        (0..self.via_points.len() as u32).map(ViaPointId)
    }

    /// The via-point called `name`, or an error naming the closest known
    /// names.
    pub fn via_point_id(&self, name: &str) -> Result<ViaPointId, TopoError> {
        self.via_points
            .iter()
            .position(|v| v.name == name)
            .map(|i| ViaPointId(i as u32))
            .ok_or_else(|| {
                unknown(
                    ItemKind::ViaPoint,
                    name,
                    self.via_points.iter().map(|v| v.name.as_str()),
                )
            })
    }

    /// The visual features, indexed by [`FeatureId`].
    pub fn features(&self) -> &[Feature] {
        &self.features
    }

    /// One feature.
    ///
    /// # Panics
    /// If `id` is not a feature of this world.
    pub fn feature(&self, id: FeatureId) -> &Feature {
        &self.features[id.get()]
    }

    /// The feature called `name`, or an error naming the known names.
    pub fn feature_id(&self, name: &str) -> Result<FeatureId, TopoError> {
        self.features
            .iter()
            .position(|f| f.name == name)
            .map(|i| FeatureId(i as u32))
            .ok_or_else(|| {
                unknown(
                    ItemKind::Feature,
                    name,
                    self.features.iter().map(|f| f.name.as_str()),
                )
            })
    }

    /// The actions applicable at `s`, ascending by target. Their number is
    /// the paper's `n_s`.
    pub fn actions(&self, s: ViaPointId) -> &[ActionId] {
        &self.actions[self.csr().range(s)]
    }

    /// Whether `a` is applicable at `s`.
    pub fn is_applicable(&self, s: ViaPointId, a: ActionId) -> bool {
        self.actions(s).binary_search(&a).is_ok()
    }

    /// The controller path of the pair `(s, a)`, if applicable.
    pub fn edge(&self, s: ViaPointId, a: ActionId) -> Option<&Edge> {
        let range = self.csr().range(s);
        let k = self.actions[range.clone()].binary_search(&a).ok()?;
        Some(&self.edges[range.start + k])
    }

    /// The pair `(s, a)`, or [`TopoError::NotApplicable`] naming both.
    pub fn applicable_edge(&self, s: ViaPointId, a: ActionId) -> Result<&Edge, TopoError> {
        self.edge(s, a).ok_or_else(|| TopoError::NotApplicable {
            from: self.via_point(s).name.clone(),
            to: self.via_point(a.target()).name.clone(),
        })
    }

    /// Every applicable pair, in CSR order (by state, then target).
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// Number of applicable state-action pairs (controllers built).
    pub fn controller_count(&self) -> usize {
        self.edges.len()
    }

    /// The via-points one controller away from `s`, ascending.
    pub fn neighbours(&self, s: ViaPointId) -> impl Iterator<Item = ViaPointId> + '_ {
        self.actions(s).iter().map(|a| a.target())
    }

    /// The compact adjacency, for learners.
    pub fn csr(&self) -> Csr<'_> {
        Csr {
            offsets: &self.offsets,
            actions: &self.actions,
            lengths: &self.lengths,
        }
    }

    /// A path with the fewest controller executions from `from` to `to`
    /// (breadth-first; among equally short paths, the one that is smallest
    /// when compared state by state from the goal back). `None` when `to`
    /// cannot be reached.
    pub fn fewest_hops(&self, from: ViaPointId, to: ViaPointId) -> Option<Vec<ViaPointId>> {
        let n = self.via_points.len();
        let mut parent = vec![u32::MAX; n];
        parent[from.get()] = from.0;
        let mut queue = std::collections::VecDeque::from([from]);
        while let Some(s) = queue.pop_front() {
            if s == to {
                break;
            }
            for t in self.neighbours(s) {
                if parent[t.get()] == u32::MAX {
                    parent[t.get()] = s.0;
                    queue.push_back(t);
                }
            }
        }
        if parent[to.get()] == u32::MAX {
            return None;
        }
        let mut path = vec![to];
        let mut here = to;
        while here != from {
            here = ViaPointId(parent[here.get()]);
            path.push(here);
        }
        path.reverse();
        Some(path)
    }

    /// Connected components of the connectivity graph (applicability is
    /// symmetric), as one label per via-point, numbered from 0 in order of
    /// their smallest via-point.
    pub fn components(&self) -> Vec<u32> {
        let n = self.via_points.len();
        let mut label = vec![u32::MAX; n];
        let mut next = 0;
        for start in 0..n {
            if label[start] != u32::MAX {
                continue;
            }
            label[start] = next;
            let mut stack = vec![ViaPointId(start as u32)];
            while let Some(s) = stack.pop() {
                for t in self.neighbours(s) {
                    if label[t.get()] == u32::MAX {
                        label[t.get()] = next;
                        stack.push(t);
                    }
                }
            }
            next += 1;
        }
        label
    }

    /// The features seen from via-point `v` (ground truth of the sensing
    /// model; a learner discovers them through a
    /// [`FeatureModel`](crate::FeatureModel)).
    pub fn sees(&self, v: ViaPointId) -> &[FeatureId] {
        &self.sees[v.get()]
    }

    /// Whether feature `f` is seen from cell `from`: within the sensing
    /// radius and in line of sight ([`line_of_sight`](crate::line_of_sight)).
    pub fn sees_from(&self, from: Cell, f: FeatureId) -> bool {
        let cell = self.feature(f).cell;
        let (dr, dc) = (from.row.abs_diff(cell.row), from.col.abs_diff(cell.col));
        let r = self.config.sensing_radius;
        ((dr * dr + dc * dc) as f64) <= r * r && line_of_sight(&self.grid, from, cell)
    }

    /// The domain (map + halo) of `map`.
    pub(crate) fn domain(&self, map: MapId) -> &Domain {
        &self.domains[map.0 as usize]
    }
}

/// Names longer than this are no typo of a known one: [`closest_names`]
/// gives them none (an edit distance over a long string costs too much for
/// a hint).
pub const HINTED_NAME_LEN: usize = 64;

/// Up to three of `known` close to `name`, for a "did you mean" hint:
/// containing it, contained in it, or within an edit distance of a third
/// of its length. Ranked by edit distance, ties by name (so the hint does
/// not depend on the order `known` comes in), each name once. None for a
/// name over [`HINTED_NAME_LEN`] characters.
pub fn closest_names<'a>(name: &str, known: impl IntoIterator<Item = &'a str>) -> Vec<&'a str> {
    if name.chars().count() > HINTED_NAME_LEN {
        return Vec::new();
    }
    let within = (name.len() / 3).max(1);
    let mut near: Vec<(usize, &str)> = known
        .into_iter()
        .filter_map(|k| {
            let d = edit_distance(k, name);
            (d <= within || k.contains(name) || name.contains(k)).then_some((d, k))
        })
        .collect();
    near.sort_unstable();
    near.dedup();
    near.into_iter().take(3).map(|(_, k)| k).collect()
}

fn unknown<'a>(kind: ItemKind, name: &str, known: impl Iterator<Item = &'a str>) -> TopoError {
    let known: Vec<&str> = known.collect();
    let close = closest_names(name, known.iter().copied());
    let hint = if !close.is_empty() {
        format!(
            ", did you mean {}?",
            close
                .iter()
                .map(|k| format!("{k:?}"))
                .collect::<Vec<_>>()
                .join(" or ")
        )
    } else if known.is_empty() {
        format!(": the world has no {kind}s")
    } else if known.len() <= 12 {
        format!(": known {kind}s are {}", known.join(", "))
    } else {
        format!(
            ": the world has {} {kind}s, e.g. {}",
            known.len(),
            known[..6].join(", ")
        )
    };
    TopoError::UnknownName {
        kind,
        name: name.to_string(),
        hint,
    }
}

/// Levenshtein distance between two names (in characters).
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

fn validate_points(grid: &Grid, kind: ItemKind, points: &[PointSpec]) -> Result<(), TopoError> {
    let mut names: Vec<&str> = Vec::with_capacity(points.len());
    for p in points {
        if !valid_name(&p.name) {
            return Err(TopoError::InvalidName {
                kind,
                name: p.name.clone(),
            });
        }
        if !grid.contains(p.cell) {
            return Err(TopoError::OutsideWorld {
                kind,
                name: p.name.clone(),
                cell: p.cell,
                rows: grid.rows(),
                cols: grid.cols(),
            });
        }
        if !grid.is_free(p.cell) {
            return Err(TopoError::OnObstacle {
                kind,
                name: p.name.clone(),
                cell: p.cell,
            });
        }
        names.push(&p.name);
    }
    names.sort_unstable();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        return Err(TopoError::DuplicateName {
            kind,
            name: w[0].to_string(),
        });
    }
    if kind == ItemKind::ViaPoint {
        let mut cells: Vec<(Cell, &str)> =
            points.iter().map(|p| (p.cell, p.name.as_str())).collect();
        cells.sort_unstable();
        if let Some(w) = cells.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(TopoError::SharedCell {
                first: w[0].1.to_string(),
                second: w[1].1.to_string(),
                cell: w[0].0,
            });
        }
    }
    Ok(())
}

/// The domain grid of `map`: the map and its one-cell halo (ring corners
/// and cells outside the world are obstacles).
fn domain_grid(tiling: &Tiling, grid: &Grid, map: MapId) -> (Cell, Grid) {
    let origin = tiling.map_origin(map);
    let (rows, cols) = (tiling.map_rows() + 2, tiling.map_cols() + 2);
    let domain = Grid::from_fn(rows, cols, |c| {
        let corner = (c.row == 0 || c.row == rows - 1) && (c.col == 0 || c.col == cols - 1);
        let global = (origin.row + c.row)
            .checked_sub(1)
            .zip((origin.col + c.col).checked_sub(1));
        match global {
            Some((r, col)) if !corner && grid.is_free(Cell::new(r, col)) => Occupancy::Free,
            _ => Occupancy::Obstacle,
        }
    });
    (origin, domain)
}

/// Per map, the via-points (indices into `via_points`, ascending) whose cell
/// is in the map or in the one-cell ring around it: the only ones that can
/// be in its domain. Each via-point is near at most 9 maps, so this is
/// `O(via-points)`, where asking every map about every via-point would be
/// `O(maps × via-points)` (4 × 10⁸ on a 5000×5000 world).
fn via_points_near(tiling: &Tiling, via_points: &[PointSpec]) -> Vec<Vec<u32>> {
    let (h, w) = (tiling.map_rows(), tiling.map_cols());
    let mut near = vec![Vec::new(); tiling.len()];
    for (k, p) in via_points.iter().enumerate() {
        let rows = p.cell.row.saturating_sub(1) / h..=(p.cell.row + 1) / h;
        for mr in rows {
            let cols = p.cell.col.saturating_sub(1) / w..=(p.cell.col + 1) / w;
            for mc in cols {
                if let Some(map) = tiling.map_id(mr, mc) {
                    near[map.get()].push(k as u32);
                }
            }
        }
    }
    near
}

fn build_domain(
    tiling: &Tiling,
    grid: &Grid,
    map: MapId,
    via_points: &[PointSpec],
    near: &[u32],
    symbolic: &Arc<GridSymbolic>,
) -> Result<(Domain, Vec<Edge>), TopoError> {
    let (origin, dgrid) = domain_grid(tiling, grid, map);
    let mut domain = Domain {
        map,
        origin,
        grid: dgrid,
        members: Vec::new(),
        locals: Vec::new(),
        symbolic: Arc::clone(symbolic),
        fields: OnceLock::new(),
    };
    for &k in near {
        let p = &via_points[k as usize];
        if let Some(local) = domain.to_local(p.cell).filter(|&l| domain.grid.is_free(l)) {
            domain.members.push(ViaPointId(k));
            domain.locals.push(local);
        }
    }
    let mut edges = Vec::new();
    if domain.members.is_empty() {
        return Ok((domain, edges));
    }
    let harmonic = |source: HarmonicError| TopoError::Harmonic { map, source };
    let solver = DirectSolver::with_symbolic(Arc::clone(symbolic), &domain.grid, Par::Seq)
        .map_err(harmonic)?;
    // The fields trace the controllers' paths and are dropped with the
    // solver: the simulator makes them again if it needs them
    // (`Domain::field_of`).
    let fields = solver.fields(&domain.locals).map_err(harmonic)?;
    let (locals, components) = (&domain.locals, solver.components());
    for (i, &s) in domain.members.iter().enumerate() {
        for (j, &t) in domain.members.iter().enumerate() {
            if i == j || !components.connected(locals[i], locals[j]) {
                continue;
            }
            let path =
                fields[j]
                    .descend(locals[i])
                    .map_err(|source| TopoError::ControllerFailed {
                        from: via_points[s.get()].name.clone(),
                        to: via_points[t.get()].name.clone(),
                        map,
                        source,
                    })?;
            edges.push(Edge {
                from: s,
                to: t,
                map,
                cells: path.cells.iter().map(|&c| domain.to_global(c)).collect(),
                length: path.length,
            });
        }
    }
    Ok((domain, edges))
}

/// The best controller per pair over shared maps (shortest, then the lower
/// map id), in CSR order, with the CSR offsets of `n` states.
fn best_controllers(mut candidates: Vec<Edge>, n: usize) -> (Vec<Edge>, Vec<u32>) {
    candidates.sort_by(|a, b| {
        (a.from, a.to)
            .cmp(&(b.from, b.to))
            .then(a.length.total_cmp(&b.length))
            .then(a.map.cmp(&b.map))
    });
    candidates.dedup_by(|later, first| (later.from, later.to) == (first.from, first.to));
    let mut offsets = vec![0u32; n + 1];
    for e in &candidates {
        offsets[e.from.get() + 1] += 1;
    }
    for s in 0..n {
        offsets[s + 1] += offsets[s];
    }
    (candidates, offsets)
}

/// Per via-point, the features within `radius` cells and in line of sight.
fn sightings(
    grid: &Grid,
    via_points: &[ViaPoint],
    features: &[Feature],
    radius: f64,
) -> Vec<Vec<FeatureId>> {
    let r2 = radius * radius;
    via_points
        .iter()
        .map(|v| {
            features
                .iter()
                .enumerate()
                .filter(|(_, f)| {
                    let (dr, dc) = (
                        v.cell.row.abs_diff(f.cell.row),
                        v.cell.col.abs_diff(f.cell.col),
                    );
                    ((dr * dr + dc * dc) as f64) <= r2 && line_of_sight(grid, v.cell, f.cell)
                })
                .map(|(k, _)| FeatureId(k as u32))
                .collect()
        })
        .collect()
}

/// Linkage via-points placed automatically on a world split from one grid:
/// one at the middle of each maximal run of facing free cell pairs along
/// every shared border, on the upper/left map's side. Named
/// `link-FIRST-SECOND-K` (map ids, then the run's index along the border).
///
/// Never two on one cell: a map's corner cell faces two borders, and two
/// runs of length 1 can meet there. A run whose middle is taken gets its
/// nearest free cell instead; a run with no cell left is skipped, since the
/// via-point already on its cell lies in both maps' domains and links them.
pub fn auto_linkage(grid: &Grid, tiling: &Tiling) -> Vec<PointSpec> {
    auto_linkage_avoiding(grid, tiling, &[])
}

/// [`auto_linkage`], also keeping off the cells in `taken` (the user's own
/// via-points).
pub fn auto_linkage_avoiding(grid: &Grid, tiling: &Tiling, taken: &[Cell]) -> Vec<PointSpec> {
    let mut used: std::collections::HashSet<Cell> = taken.iter().copied().collect();
    let mut out = Vec::new();
    for border in tiling.borders() {
        let mut runs: Vec<Vec<Cell>> = Vec::new();
        let mut current: Vec<Cell> = Vec::new();
        for &(a, b) in &border.cells {
            if grid.is_free(a) && grid.is_free(b) {
                current.push(a);
            } else if !current.is_empty() {
                runs.push(std::mem::take(&mut current));
            }
        }
        if !current.is_empty() {
            runs.push(current);
        }
        for (k, run) in runs.iter().enumerate() {
            let mid = (run.len() - 1) / 2;
            // The middle first, then outwards, the lower index first.
            let order = (0..2 * run.len()).map(|d| {
                if d % 2 == 0 {
                    mid + d.div_ceil(2)
                } else {
                    mid.wrapping_sub(d.div_ceil(2))
                }
            });
            if let Some(cell) = order
                .filter(|&i| i < run.len())
                .map(|i| run[i])
                .find(|c| !used.contains(c))
            {
                used.insert(cell);
                out.push(PointSpec {
                    name: format!("link-{}-{}-{}", border.first.0, border.second.0, k),
                    cell,
                });
            }
        }
    }
    out
}

/// The domain geometry worked out by hand on a 4×6 world of 2×3 maps
/// (ids 0 1 / 2 3): each domain is 4×5, the map at local rows 1..=2 and
/// columns 1..=3 with the halo around it; ring corners and cells outside
/// the world are obstacles.
#[cfg(test)]
mod tests {
    use super::*;

    /// `via_points_near` lists, for every map, exactly the via-points whose
    /// cell lies in the map's domain rectangle (the map and its one-cell
    /// ring), as asking every map about every cell would: maps of one row or
    /// column of cells, square and oblong maps, every cell of the world.
    #[test]
    fn via_points_near_are_those_in_each_domain_rectangle() {
        for (rows, cols, h, w) in [
            (6, 6, 1, 1),
            (8, 9, 2, 3),
            (10, 10, 5, 5),
            (12, 8, 4, 8),
            (9, 5, 3, 1),
        ] {
            let tiling = Tiling::new(rows, cols, h, w).unwrap();
            let specs: Vec<PointSpec> = (0..rows * cols)
                .map(|i| PointSpec {
                    name: format!("v{i}"),
                    cell: Cell::new(i / cols, i % cols),
                })
                .collect();
            let near = via_points_near(&tiling, &specs);
            for map in tiling.map_ids() {
                let o = tiling.map_origin(map);
                let brute: Vec<u32> = (0..specs.len() as u32)
                    .filter(|&k| {
                        let c = specs[k as usize].cell;
                        (o.row..=o.row + h + 1).contains(&(c.row + 1))
                            && (o.col..=o.col + w + 1).contains(&(c.col + 1))
                    })
                    .collect();
                assert_eq!(
                    near[map.get()],
                    brute,
                    "{rows}×{cols} in {h}×{w} maps, {map}"
                );
            }
        }
    }

    /// The world, with one obstacle at global (2, 1): in map 2, and in the
    /// bottom halo of map 0.
    fn world_grid() -> Grid {
        Grid::parse_text("......\n......\n.#....\n......\n").unwrap()
    }

    fn tiling() -> Tiling {
        Tiling::new(4, 6, 2, 3).unwrap()
    }

    fn rows(g: &Grid) -> Vec<String> {
        (0..g.rows())
            .map(|r| {
                (0..g.cols())
                    .map(|c| if g.is_free(Cell::new(r, c)) { '.' } else { '#' })
                    .collect()
            })
            .collect()
    }

    fn domain(map: u32) -> Domain {
        let (origin, grid) = domain_grid(&tiling(), &world_grid(), MapId(map));
        Domain {
            map: MapId(map),
            origin,
            grid,
            members: Vec::new(),
            locals: Vec::new(),
            symbolic: Arc::new(GridSymbolic::new(4, 5).unwrap()),
            fields: OnceLock::new(),
        }
    }

    #[test]
    fn domain_grids_are_the_map_and_its_halo_without_ring_corners() {
        let expected: [[&str; 4]; 4] = [
            // Map 0: the world's edge above and left; the free ring corner
            // (3, 4) = global (2, 3) is excluded; (3, 2) = global (2, 1).
            ["#####", "#....", "#....", "#.#.#"],
            // Map 1: corner (3, 0) = global (2, 2) excluded.
            ["#####", "....#", "....#", "#...#"],
            // Map 2: corner (0, 4) = global (1, 3) excluded.
            ["#...#", "#.#..", "#....", "#####"],
            // Map 3: corner (0, 0) = global (1, 2) excluded.
            ["#...#", "....#", "....#", "#####"],
        ];
        for (map, want) in expected.iter().enumerate() {
            let (origin, grid) = domain_grid(&tiling(), &world_grid(), MapId(map as u32));
            assert_eq!(origin, tiling().map_origin(MapId(map as u32)));
            assert_eq!(rows(&grid), want, "map {map}");
        }
    }

    #[test]
    fn local_and_global_cells_are_shifted_by_the_halo() {
        let d = domain(3); // origin (2, 3)
        assert_eq!(d.origin, Cell::new(2, 3));
        for (global, local) in [
            (Cell::new(2, 3), Cell::new(1, 1)),
            (Cell::new(1, 2), Cell::new(0, 0)),
            (Cell::new(3, 5), Cell::new(2, 3)),
            (Cell::new(2, 2), Cell::new(1, 0)),
            (Cell::new(1, 6), Cell::new(0, 4)),
            (Cell::new(4, 4), Cell::new(3, 2)),
        ] {
            assert_eq!(d.to_local(global), Some(local), "{global}");
            assert_eq!(d.to_global(local), global, "{local}");
        }
        // Left of, above, below and right of the rectangle.
        for global in [
            Cell::new(2, 1),
            Cell::new(0, 4),
            Cell::new(5, 4),
            Cell::new(3, 7),
        ] {
            assert_eq!(d.to_local(global), None, "{global}");
        }
        let d = domain(0); // origin (0, 0)
        assert_eq!(d.to_local(Cell::new(0, 0)), Some(Cell::new(1, 1)));
        assert_eq!(d.to_local(Cell::new(2, 3)), Some(Cell::new(3, 4)));
        assert_eq!(d.to_local(Cell::new(3, 2)), None);
        assert_eq!(d.to_local(Cell::new(1, 4)), None);
        assert_eq!(d.to_global(Cell::new(1, 1)), Cell::new(0, 0));
        assert_eq!(d.to_global(Cell::new(3, 4)), Cell::new(2, 3));
    }

    #[test]
    fn members_and_their_fields_per_domain() {
        let via = [
            PointSpec::new("a", 0, 0),
            PointSpec::new("b", 1, 2),
            PointSpec::new("c", 3, 5),
            PointSpec::new("d", 2, 3),
            // On the obstacle's side: global (1, 1) is in map 0 and in the
            // top halo of map 2.
            PointSpec::new("e", 1, 1),
        ];
        let w = World::new(
            &tiling(),
            &tiling().split(&world_grid()).unwrap(),
            &via,
            &[],
            &WorldConfig::PAPER,
        )
        .unwrap();
        let members =
            |m: u32| -> Vec<u32> { w.domain(MapId(m)).members.iter().map(|v| v.0).collect() };
        assert_eq!(members(0), [0, 1, 4]);
        assert_eq!(members(1), [1, 3]);
        assert_eq!(members(2), [1, 3, 4]);
        assert_eq!(members(3), [2, 3]);
        // Memory: no field is kept from the build; the world's 24 cells and
        // 4 domains of 20; 16 bytes a path cell.
        let m = w.memory();
        assert_eq!((m.field_count, m.fields, m.grids), (0, 0, 104));
        let cells: usize = w.edges().iter().map(|e| e.cells.len()).sum();
        assert!(cells > w.edges().len());
        assert_eq!(m.paths, 16 * cells);
        // Each member's field has its own local cell as the goal, made on
        // the first ask, for every member of the map at once.
        let d2 = w.domain(MapId(2));
        for (v, local) in [
            (1, Cell::new(0, 3)),
            (3, Cell::new(1, 4)),
            (4, Cell::new(0, 2)),
        ] {
            let f = d2.field_of(ViaPointId(v)).unwrap().unwrap();
            assert_eq!(f.goals().cells(), [local], "member {v}");
            assert_eq!(f.grid(), &d2.grid);
        }
        assert!(d2.field_of(ViaPointId(0)).unwrap().is_none());
        assert!(d2.field_of(ViaPointId(2)).unwrap().is_none());
        // 3 fields of 20 cells at 8 bytes.
        assert_eq!((w.memory().field_count, w.memory().fields), (3, 480));
        let d1 = w.domain(MapId(1));
        assert_eq!(
            d1.field_of(ViaPointId(3)).unwrap().unwrap().goals().cells(),
            [Cell::new(3, 1)]
        );
        assert_eq!((w.memory().field_count, w.memory().fields), (5, 800));
    }

    /// The fields the simulator makes after the build descend along exactly
    /// the paths the build traced with its own (dropped) fields: the same
    /// values, for every controller of a world with obstacles and shared
    /// borders.
    #[test]
    fn fields_made_later_trace_the_builds_paths() {
        let grid = Grid::parse_text(
            "..........\n..#.......\n..#..##...\n.......#..\n##.....#..\n....#.....\n",
        )
        .unwrap();
        let tiling = Tiling::new(6, 10, 3, 5).unwrap();
        let linkage = auto_linkage(&grid, &tiling);
        let w = World::split(&grid, 3, 5, &linkage, &[], &WorldConfig::PAPER).unwrap();
        assert!(w.edges().len() >= 8, "{} controllers", w.edges().len());
        for e in w.edges() {
            let d = w.domain(e.map);
            let field = d.field_of(e.to).unwrap().expect("a member");
            let start = d.to_local(e.cells[0]).unwrap();
            let path = field.descend(start).unwrap();
            let global: Vec<Cell> = path.cells.iter().map(|&c| d.to_global(c)).collect();
            assert_eq!(global, e.cells, "{:?} → {:?} in {}", e.from, e.to, e.map);
            assert_eq!(path.length, e.length);
        }
    }

    /// Hints are ranked by edit distance, ties by name, whatever order the
    /// known names come in (a `HashMap`'s keys, say).
    #[test]
    fn closest_names_are_ranked_and_independent_of_order() {
        let known = [
            "hall-w",
            "hall-n",
            "hall-e",
            "hal",
            "start",
            "hallway-x",
            "hall-x",
        ];
        // Exact first (0), then the distance-1 names by name, cut at three.
        assert_eq!(
            closest_names("hall-x", known),
            ["hall-x", "hall-e", "hall-n"]
        );
        assert_eq!(
            closest_names("hall-q", known),
            ["hall-e", "hall-n", "hall-w"]
        );
        // Containment counts even beyond the edit distance, ranked by it.
        assert_eq!(closest_names("hallway", known), ["hallway-x", "hal"]);
        assert_eq!(
            closest_names("door", ["door-east", "dor", "door-e"]),
            ["dor", "door-e", "door-east"]
        );
        assert!(closest_names("zzzzzz", known).is_empty());
        // Every rotation and the reverse of the input: the same hint.
        for r in 0..known.len() {
            let mut k = known.to_vec();
            k.rotate_left(r);
            assert_eq!(
                closest_names("hall-q", k.iter().copied()),
                ["hall-e", "hall-n", "hall-w"]
            );
            k.reverse();
            assert_eq!(
                closest_names("hall-q", k.iter().copied()),
                ["hall-e", "hall-n", "hall-w"]
            );
        }
        // A name repeated in the input is hinted once.
        assert_eq!(closest_names("hall-q", ["hall-n", "hall-n"]), ["hall-n"]);
        let long = "h".repeat(HINTED_NAME_LEN + 1);
        assert!(closest_names(&long, [long.as_str()]).is_empty());
    }
}
