//! A run's key, its stable hash and its shard.

use std::cmp::Ordering;

use serde::{Deserialize, Serialize};

/// One run of a sweep: a scenario (its file name without `.ron`), a seed,
/// a final reward R and an advice schedule (its name).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Key {
    /// The scenario: its file name without `.ron`.
    pub scenario: String,
    /// The run's seed.
    pub seed: u64,
    /// The task's final reward R.
    pub final_reward: f64,
    /// The advice schedule's name.
    pub schedule: String,
}

impl Eq for Key {}

impl Ord for Key {
    /// By scenario, then seed, then R, then schedule: the order of the
    /// merged file.
    fn cmp(&self, other: &Self) -> Ordering {
        self.scenario
            .cmp(&other.scenario)
            .then(self.seed.cmp(&other.seed))
            .then(self.final_reward.total_cmp(&other.final_reward))
            .then(self.schedule.cmp(&other.schedule))
    }
}

impl PartialOrd for Key {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl std::fmt::Display for Key {
    /// `scenario seed=S R=R schedule`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} seed={} R={} {}",
            self.scenario,
            self.seed,
            number(self.final_reward),
            self.schedule
        )
    }
}

/// R as JSON writes it (shortest round-trip form, `1.0`, `0.25`).
pub(crate) fn number(x: f64) -> String {
    serde_json::to_string(&x).expect("a finite number")
}

impl Key {
    /// The text that is hashed: scenario, seed, R (as JSON writes it) and
    /// schedule, joined by U+001F (the unit separator).
    pub fn text(&self) -> String {
        format!(
            "{}\u{1f}{}\u{1f}{}\u{1f}{}",
            self.scenario,
            self.seed,
            number(self.final_reward),
            self.schedule
        )
    }

    /// The key's stable hash: 64-bit FNV-1a of [`Key::text`]'s UTF-8
    /// bytes. The same on every machine, build and language (it is
    /// documented in docs/sweeps.md, with test vectors).
    pub fn hash(&self) -> u64 {
        fnv1a64(self.text().as_bytes())
    }

    /// The 1-based shard of `count` that runs this key:
    /// `hash mod count + 1`.
    ///
    /// # Panics
    /// If `count` is 0.
    pub fn shard(&self, count: usize) -> usize {
        assert!(count > 0, "a sweep has at least one shard");
        (self.hash() % count as u64) as usize + 1
    }

    /// The record's file name: the key, readable (characters other than
    /// ASCII letters, digits, `-` and `_` as `_`), then the hash, so that
    /// two keys never share a file.
    pub fn file_name(&self) -> String {
        let clean = |s: &str| -> String {
            s.chars()
                .map(|c| {
                    if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                        c
                    } else {
                        '_'
                    }
                })
                .collect()
        };
        format!(
            "{}-s{}-R{}-{}-{:016x}.json",
            clean(&self.scenario),
            self.seed,
            clean(&number(self.final_reward)),
            clean(&self.schedule),
            self.hash()
        )
    }
}

/// 64-bit FNV-1a.
pub(crate) fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(scenario: &str, seed: u64, r: f64, schedule: &str) -> Key {
        Key {
            scenario: scenario.into(),
            seed,
            final_reward: r,
            schedule: schedule.into(),
        }
    }

    #[test]
    fn fnv1a64_matches_the_published_vectors() {
        // From the FNV reference (draft-eastlake-fnv): "", "a", "foobar".
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn key_text_hash_shard_and_file_name_are_pinned() {
        let k = key("paper", 17, 10.0, "none");
        assert_eq!(k.text(), "paper\u{1f}17\u{1f}10.0\u{1f}none");
        assert_eq!(
            k.hash(),
            fnv1a64("paper\u{1f}17\u{1f}10.0\u{1f}none".as_bytes())
        );
        assert_eq!(k.shard(1), 1);
        assert_eq!(k.shard(3), (k.hash() % 3) as usize + 1);
        assert_eq!(
            k.file_name(),
            format!("paper-s17-R10_0-none-{:016x}.json", k.hash())
        );
        assert_eq!(
            key("a b/c", 0, 0.5, "x.y").file_name()[..16],
            *"a_b_c-s0-R0_5-x_"
        );
        assert_eq!(k.to_string(), "paper seed=17 R=10.0 none");
    }

    #[test]
    fn shards_partition_the_keys_and_are_roughly_even() {
        let keys: Vec<Key> = (0..3000)
            .map(|s| key("w", s, 1.0, if s % 2 == 0 { "a" } else { "b" }))
            .collect();
        for n in [1, 2, 3, 7] {
            let mut sizes = vec![0usize; n];
            for k in &keys {
                let i = k.shard(n);
                assert!((1..=n).contains(&i));
                sizes[i - 1] += 1;
            }
            let expected = keys.len() / n;
            for &s in &sizes {
                assert!(s.abs_diff(expected) < expected / 5 + 10, "{n}: {sizes:?}");
            }
        }
    }

    #[test]
    fn keys_sort_by_scenario_seed_reward_schedule() {
        let mut v = [
            key("b", 0, 1.0, "a"),
            key("a", 2, 1.0, "a"),
            key("a", 1, 10.0, "a"),
            key("a", 1, 1.0, "z"),
            key("a", 1, 1.0, "b"),
        ];
        v.sort();
        let got: Vec<String> = v.iter().map(Key::to_string).collect();
        assert_eq!(
            got,
            [
                "a seed=1 R=1.0 b",
                "a seed=1 R=1.0 z",
                "a seed=1 R=10.0 a",
                "a seed=2 R=1.0 a",
                "b seed=0 R=1.0 a"
            ]
        );
    }
}
