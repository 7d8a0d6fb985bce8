//! The paper's bias function.

use crate::{AdviceError, Graph, PairId, StateId};

/// `bias_T(s, a)` for one task: an integer per state-action pair.
///
/// Recommending `(s, a)` adds `n_s − 1` to `bias(s, a)` and subtracts 1
/// from `bias(s, b)` for every other action `b` applicable at `s`, where
/// `n_s` is the number of actions applicable at `s`. So the biases at a
/// state always sum to zero, and recommending every action at `s` equally
/// often leaves them all zero (an advisor who recommends everything knows
/// nothing).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Bias {
    values: Vec<i64>,
}

impl Bias {
    /// All zero, for `graph`'s pairs.
    pub fn new(graph: &Graph) -> Bias {
        Bias {
            values: vec![0; graph.pair_count()],
        }
    }

    /// Records one recommendation of `(s, a^t)`.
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

    /// Records one recommendation of pair `k` (assumed to be of `graph`).
    pub fn recommend_pair(&mut self, graph: &Graph, k: PairId) {
        let s = graph.source(k);
        let n_s = graph.n_actions(s) as i64;
        for j in graph.pairs(s) {
            self.values[j] += if j == k.get() { n_s - 1 } else { -1 };
        }
    }

    /// `bias(k)`.
    #[inline]
    pub fn get(&self, k: PairId) -> i64 {
        self.values[k.get()]
    }

    /// All values, in pair order.
    pub fn values(&self) -> &[i64] {
        &self.values
    }

    /// Whether every bias is zero.
    pub fn is_zero(&self) -> bool {
        self.values.iter().all(|&b| b == 0)
    }

    /// `Σ_a bias(s, a)`: always 0.
    pub fn sum_at(&self, graph: &Graph, s: StateId) -> i64 {
        graph.pairs(s).map(|j| self.values[j]).sum()
    }
}
