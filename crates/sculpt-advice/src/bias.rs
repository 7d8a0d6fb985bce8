//! The paper's bias function.

use std::collections::BTreeMap;

use crate::{AdviceError, Graph, PairId, StateId};

/// `bias_T(s, a)` for one task: an integer per state-action pair.
///
/// Recommending `(s, a)` adds `n_s − 1` to `bias(s, a)` and subtracts 1
/// from `bias(s, b)` for every other action `b` applicable at `s`, where
/// `n_s` is the number of actions applicable at `s`. So the biases at a
/// state always sum to zero, and recommending every action at `s` equally
/// often leaves them all zero (an advisor who recommends everything knows
/// nothing).
///
/// Stored sparsely: only the rows of states that received advice, so a
/// graph of millions of pairs with a handful of recommendations costs
/// nothing per pair.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Bias {
    /// Pair index → bias, for every pair of every advised state.
    entries: BTreeMap<u32, i64>,
}

impl Bias {
    /// All zero.
    pub fn new() -> Bias {
        Bias::default()
    }

    /// Records one recommendation of `(s, a^t)`; returns its pair.
    ///
    /// # Errors
    /// [`AdviceError::NotApplicable`] (or an unknown state).
    pub fn recommend(
        &mut self,
        graph: &Graph,
        s: StateId,
        t: StateId,
    ) -> Result<PairId, AdviceError> {
        let k = graph.applicable(s, t)?;
        self.recommend_pair(graph, k);
        Ok(k)
    }

    /// Records one recommendation of pair `k`, which must be a pair of
    /// `graph`.
    ///
    /// # Panics
    /// If `k` is out of range for `graph`.
    pub fn recommend_pair(&mut self, graph: &Graph, k: PairId) {
        assert!(k.get() < graph.pair_count(), "pair {} out of range", k.0);
        let s = graph.source(k);
        let n_s = graph.n_actions(s) as i64;
        for j in graph.pairs(s) {
            *self.entries.entry(j as u32).or_insert(0) += if j == k.get() { n_s - 1 } else { -1 };
        }
    }

    /// `bias(k)`.
    #[inline]
    pub fn get(&self, k: PairId) -> i64 {
        self.entries.get(&k.0).copied().unwrap_or(0)
    }

    /// The pairs of the advised states with their bias (zeros included),
    /// ascending by pair.
    pub fn entries(&self) -> impl Iterator<Item = (PairId, i64)> + '_ {
        self.entries.iter().map(|(&k, &b)| (PairId(k), b))
    }

    /// The bias of every pair of `graph`, dense, in pair order.
    pub fn to_dense(&self, graph: &Graph) -> Vec<i64> {
        let mut v = vec![0; graph.pair_count()];
        for (&k, &b) in &self.entries {
            v[k as usize] = b;
        }
        v
    }

    /// Whether every bias is zero.
    pub fn is_zero(&self) -> bool {
        self.entries.values().all(|&b| b == 0)
    }

    /// `Σ_a bias(s, a)`: always 0.
    pub fn sum_at(&self, graph: &Graph, s: StateId) -> i64 {
        graph.pairs(s).map(|j| self.get(PairId(j as u32))).sum()
    }
}
