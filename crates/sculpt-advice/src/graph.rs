//! The state-action graph that advice and learning work on.

use std::collections::VecDeque;
use std::ops::Range;

use crate::AdviceError;

/// A state (a via-point).
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
#[repr(transparent)]
pub struct StateId(pub u32);

impl StateId {
    /// The index as a `usize`.
    #[inline]
    pub fn get(self) -> usize {
        self.0 as usize
    }
}

/// A state-action pair `(s, a^t)`: its index in the graph's CSR order (by
/// state, then target).
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
#[repr(transparent)]
pub struct PairId(pub u32);

impl PairId {
    /// The index as a `usize`.
    #[inline]
    pub fn get(self) -> usize {
        self.0 as usize
    }
}

/// States and the actions applicable at each, in a compact CSR layout. The
/// action `a^t` leads to state `t`; the actions at `s` are sorted by target,
/// so "lowest action index" means "lowest target".
///
/// This is all the structure the paper's bias and the learner need; it is
/// built from any adjacency (tests build graphs directly) or from a
/// topological world's CSR.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Graph {
    offsets: Vec<u32>,
    targets: Vec<u32>,
}

impl Graph {
    /// A graph from the successor list of each state (duplicates dropped,
    /// sorted).
    ///
    /// # Errors
    /// A target out of range, or an action from a state to itself.
    pub fn from_adjacency(successors: &[Vec<u32>]) -> Result<Graph, AdviceError> {
        let n = successors.len();
        let mut offsets = Vec::with_capacity(n + 1);
        let mut targets = Vec::new();
        offsets.push(0);
        for (s, list) in successors.iter().enumerate() {
            let mut list = list.clone();
            list.sort_unstable();
            list.dedup();
            for &t in &list {
                if t as usize >= n {
                    return Err(AdviceError::UnknownState {
                        state: t,
                        states: n,
                    });
                }
                if t as usize == s {
                    return Err(AdviceError::SelfLoop { state: s as u32 });
                }
            }
            targets.extend(list);
            offsets.push(
                u32::try_from(targets.len())
                    .map_err(|_| AdviceError::Malformed("too many pairs"))?,
            );
        }
        Ok(Graph { offsets, targets })
    }

    /// A graph from a CSR layout: the targets of state `s` are
    /// `targets[offsets[s]..offsets[s + 1]]`, strictly ascending.
    ///
    /// # Errors
    /// Offsets that do not start at 0, decrease, or end elsewhere than
    /// `targets.len()`; unsorted or duplicate targets; targets out of range;
    /// self-loops.
    pub fn from_csr(offsets: Vec<u32>, targets: Vec<u32>) -> Result<Graph, AdviceError> {
        if offsets.first() != Some(&0) || *offsets.last().unwrap_or(&1) as usize != targets.len() {
            return Err(AdviceError::Malformed(
                "offsets must start at 0 and end at the number of pairs",
            ));
        }
        let n = offsets.len() - 1;
        for s in 0..n {
            let (a, b) = (offsets[s] as usize, offsets[s + 1] as usize);
            if a > b {
                return Err(AdviceError::Malformed("offsets must not decrease"));
            }
            let row = &targets[a..b];
            if row.windows(2).any(|w| w[0] >= w[1]) {
                return Err(AdviceError::Malformed(
                    "targets of a state must be strictly ascending",
                ));
            }
            for &t in row {
                if t as usize >= n {
                    return Err(AdviceError::UnknownState {
                        state: t,
                        states: n,
                    });
                }
                if t as usize == s {
                    return Err(AdviceError::SelfLoop { state: s as u32 });
                }
            }
        }
        Ok(Graph { offsets, targets })
    }

    /// Number of states.
    #[inline]
    pub fn states(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Number of state-action pairs.
    #[inline]
    pub fn pair_count(&self) -> usize {
        self.targets.len()
    }

    /// The pair indices of state `s`.
    #[inline]
    pub fn pairs(&self, s: StateId) -> Range<usize> {
        self.offsets[s.get()] as usize..self.offsets[s.get() + 1] as usize
    }

    /// `n_s`: the number of actions applicable at `s`.
    #[inline]
    pub fn n_actions(&self, s: StateId) -> usize {
        self.pairs(s).len()
    }

    /// The target of pair `k` (the state its action leads to).
    #[inline]
    pub fn target(&self, k: PairId) -> StateId {
        StateId(self.targets[k.get()])
    }

    /// The targets of `s`'s actions, ascending.
    #[inline]
    pub fn targets(&self, s: StateId) -> &[u32] {
        &self.targets[self.pairs(s)]
    }

    /// The raw CSR arrays `(offsets, targets)`.
    pub fn csr(&self) -> (&[u32], &[u32]) {
        (&self.offsets, &self.targets)
    }

    /// The state whose row holds pair `k`.
    pub fn source(&self, k: PairId) -> StateId {
        let s = self.offsets.partition_point(|&o| o as usize <= k.get()) - 1;
        StateId(s as u32)
    }

    /// The pair `(s, a^t)`, if `a^t` is applicable at `s`.
    pub fn pair(&self, s: StateId, t: StateId) -> Option<PairId> {
        if s.get() >= self.states() {
            return None;
        }
        let range = self.pairs(s);
        let k = self.targets[range.clone()].binary_search(&t.0).ok()?;
        Some(PairId((range.start + k) as u32))
    }

    /// The pair `(s, a^t)` or an error naming both.
    pub fn applicable(&self, s: StateId, t: StateId) -> Result<PairId, AdviceError> {
        self.check(s)?;
        self.check(t)?;
        self.pair(s, t).ok_or(AdviceError::NotApplicable {
            state: s.0,
            target: t.0,
        })
    }

    /// Checks that `s` is a state of this graph.
    pub fn check(&self, s: StateId) -> Result<(), AdviceError> {
        if s.get() < self.states() {
            Ok(())
        } else {
            Err(AdviceError::UnknownState {
                state: s.0,
                states: self.states(),
            })
        }
    }

    /// A path with the fewest actions from `from` to `to`, as the pairs to
    /// take (empty when `from == to`); ties go to lower targets first.
    pub fn fewest_hops(&self, from: StateId, to: StateId) -> Result<Vec<PairId>, AdviceError> {
        self.check(from)?;
        self.check(to)?;
        let n = self.states();
        let mut via = vec![u32::MAX; n]; // the pair that first reached each state
        let mut seen = vec![false; n];
        seen[from.get()] = true;
        let mut queue = VecDeque::from([from]);
        while let Some(s) = queue.pop_front() {
            if s == to {
                break;
            }
            for k in self.pairs(s) {
                let t = self.targets[k] as usize;
                if !seen[t] {
                    seen[t] = true;
                    via[t] = k as u32;
                    queue.push_back(StateId(t as u32));
                }
            }
        }
        if !seen[to.get()] {
            return Err(AdviceError::NoPath {
                from: from.0,
                to: to.0,
            });
        }
        let mut path = Vec::new();
        let mut here = to;
        while here != from {
            let k = PairId(via[here.get()]);
            path.push(k);
            here = self.source(k);
        }
        path.reverse();
        Ok(path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csr_round_trip_and_lookups() {
        let g = Graph::from_adjacency(&[vec![2, 1], vec![0, 2], vec![], vec![1]]).unwrap();
        assert_eq!(g.csr(), (&[0, 2, 4, 4, 5][..], &[1, 2, 0, 2, 1][..]));
        assert_eq!(
            Graph::from_csr(vec![0, 2, 4, 4, 5], vec![1, 2, 0, 2, 1]).unwrap(),
            g
        );
        assert_eq!(g.n_actions(StateId(2)), 0);
        assert_eq!(g.pair(StateId(1), StateId(2)), Some(PairId(3)));
        assert_eq!(g.source(PairId(3)), StateId(1));
        assert_eq!(g.source(PairId(4)), StateId(3));
        assert_eq!(g.pair(StateId(2), StateId(0)), None);
        assert_eq!(
            g.fewest_hops(StateId(3), StateId(2)).unwrap(),
            [PairId(4), PairId(3)]
        );
        assert_eq!(
            g.fewest_hops(StateId(2), StateId(0)),
            Err(AdviceError::NoPath { from: 2, to: 0 })
        );
        assert_eq!(
            Graph::from_adjacency(&[vec![0]]),
            Err(AdviceError::SelfLoop { state: 0 })
        );
        assert!(Graph::from_csr(vec![0, 2], vec![1, 0]).is_err());
        assert!(Graph::from_csr(vec![1, 2], vec![1]).is_err());
    }
}
