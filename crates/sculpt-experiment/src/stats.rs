//! Statistics for censored counts: learning runs that may not settle within
//! their budget. Every summary here treats a run that never settled as
//! *censored* at its budget (we know only that it would take longer), never
//! as a number to average: Kaplan–Meier survival curves, quantiles read off
//! them, the settled fraction with a Wilson interval, and two tests of "no
//! difference": the log-rank test on the whole curves and Fisher's exact
//! test on the settled fractions.
//!
//! Numerics: the Kaplan–Meier estimator and Fisher's test are exact (up to
//! rounding; Fisher's test sums hypergeometric probabilities in log space,
//! relative error about 1e-12). The log-rank p-value uses the χ²(1)
//! approximation through [`erfc`] (absolute error below 1e-12).

use serde::Serialize;

/// One run's outcome: settled after `time` (executions, sweeps), or still
/// unsettled when its budget ran out at `time` (censored).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Outcome {
    /// When it settled, or when it was last seen unsettled.
    pub time: f64,
    /// Whether it settled (`false`: censored at `time`).
    pub settled: bool,
}

impl Outcome {
    /// A run that settled at `time`.
    pub fn settled(time: f64) -> Outcome {
        Outcome {
            time,
            settled: true,
        }
    }

    /// A run censored at `time`.
    pub fn censored(time: f64) -> Outcome {
        Outcome {
            time,
            settled: false,
        }
    }
}

/// A Kaplan–Meier estimate of `S(t) = P(not yet settled after t)`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KaplanMeier {
    /// `(t, S(t))` just after each distinct settling time, ascending; `S` is
    /// 1 before the first.
    pub steps: Vec<(f64, f64)>,
    /// The censoring times (for tick marks on the curve).
    pub censored: Vec<f64>,
    /// Number of runs.
    pub n: usize,
}

impl KaplanMeier {
    /// The estimate from `outcomes` (any order). At a time where runs both
    /// settle and are censored, the settled ones count first (the usual
    /// convention).
    pub fn new(outcomes: &[Outcome]) -> KaplanMeier {
        let mut sorted = outcomes.to_vec();
        sorted.sort_by(|a, b| a.time.total_cmp(&b.time).then(b.settled.cmp(&a.settled)));
        let mut at_risk = sorted.len();
        let mut s = 1.0;
        let mut steps = Vec::new();
        let mut censored = Vec::new();
        let mut i = 0;
        while i < sorted.len() {
            let t = sorted[i].time;
            let (mut events, mut gone) = (0usize, 0usize);
            while i < sorted.len() && sorted[i].time == t {
                if sorted[i].settled {
                    events += 1;
                } else {
                    censored.push(t);
                }
                gone += 1;
                i += 1;
            }
            if events > 0 {
                s *= 1.0 - events as f64 / at_risk as f64;
                steps.push((t, s));
            }
            at_risk -= gone;
        }
        KaplanMeier {
            steps,
            censored,
            n: outcomes.len(),
        }
    }

    /// `S(t)`.
    pub fn survival(&self, t: f64) -> f64 {
        self.steps
            .iter()
            .take_while(|&&(ti, _)| ti <= t)
            .last()
            .map_or(1.0, |&(_, s)| s)
    }

    /// The `q`-quantile of the settling time, `q ∈ (0, 1)`: the first time
    /// at which `S(t) ≤ 1 − q`; `None` when the curve never gets that low
    /// (too many runs censored to know).
    pub fn quantile(&self, q: f64) -> Option<f64> {
        self.steps
            .iter()
            .find(|&&(_, s)| s <= 1.0 - q + 1e-12)
            .map(|&(t, _)| t)
    }
}

/// The summary of one condition's runs that a report prints.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CensoredSummary {
    /// Runs.
    pub n: usize,
    /// Runs that settled within their budget.
    pub settled: usize,
    /// Wilson 95 % interval of the settled fraction.
    pub settled_ci: (f64, f64),
    /// Kaplan–Meier quartiles of the settling time (`None`: not reached).
    pub q1: Option<f64>,
    /// The median.
    pub median: Option<f64>,
    /// The third quartile.
    pub q3: Option<f64>,
    /// The survival curve.
    pub curve: KaplanMeier,
}

impl CensoredSummary {
    /// Summarises `outcomes`.
    pub fn new(outcomes: &[Outcome]) -> CensoredSummary {
        let curve = KaplanMeier::new(outcomes);
        let settled = outcomes.iter().filter(|o| o.settled).count();
        CensoredSummary {
            n: outcomes.len(),
            settled,
            settled_ci: wilson(settled, outcomes.len()),
            q1: curve.quantile(0.25),
            median: curve.quantile(0.5),
            q3: curve.quantile(0.75),
            curve,
        }
    }
}

/// The Wilson score 95 % interval of a proportion `k / n` (`(0, 1)` for
/// `n = 0`).
pub fn wilson(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let z = 1.959_963_984_540_054;
    let (n, p) = (n as f64, k as f64 / n as f64);
    let denom = 1.0 + z * z / n;
    let centre = (p + z * z / (2.0 * n)) / denom;
    let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / denom;
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// The log-rank test of equal settling-time distributions in two groups:
/// `(χ², p)` with one degree of freedom. `p = 1` when no run settled.
pub fn log_rank(a: &[Outcome], b: &[Outcome]) -> (f64, f64) {
    let mut times: Vec<f64> = a
        .iter()
        .chain(b)
        .filter(|o| o.settled)
        .map(|o| o.time)
        .collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    let (mut observed_minus_expected, mut variance) = (0.0, 0.0);
    for &t in &times {
        let at_risk = |g: &[Outcome]| g.iter().filter(|o| o.time >= t).count() as f64;
        let events = |g: &[Outcome]| g.iter().filter(|o| o.settled && o.time == t).count() as f64;
        let (n1, n2) = (at_risk(a), at_risk(b));
        let (d1, d) = (events(a), events(a) + events(b));
        let n = n1 + n2;
        observed_minus_expected += d1 - d * n1 / n;
        if n > 1.0 {
            variance += d * (n1 / n) * (n2 / n) * (n - d) / (n - 1.0);
        }
    }
    if variance <= 0.0 {
        return (0.0, 1.0);
    }
    let chi2 = observed_minus_expected * observed_minus_expected / variance;
    (chi2, erfc((chi2 / 2.0).sqrt()))
}

/// Fisher's exact test (two-sided) of equal proportions `k1 / n1` and
/// `k2 / n2`: the probability, under the hypergeometric law with the
/// margins fixed, of a table at most as likely as the one observed.
pub fn fisher_exact(k1: usize, n1: usize, k2: usize, n2: usize) -> f64 {
    let (k, n) = (k1 + k2, n1 + n2);
    let lf = log_factorials(n);
    let log_p = |x: usize| -> f64 {
        // P(X = x): x successes in group 1.
        lf[k] + lf[n - k] + lf[n1] + lf[n2]
            - lf[x]
            - lf[k - x]
            - lf[n1 - x]
            - lf[n2 - (k - x)]
            - lf[n]
    };
    let lo = k.saturating_sub(n2);
    let hi = k.min(n1);
    let observed = log_p(k1);
    let total: f64 = (lo..=hi)
        .map(log_p)
        .filter(|&lp| lp <= observed + 1e-9)
        .map(f64::exp)
        .sum();
    total.min(1.0)
}

fn log_factorials(n: usize) -> Vec<f64> {
    let mut lf = vec![0.0; n + 1];
    for i in 1..=n {
        lf[i] = lf[i - 1] + (i as f64).ln();
    }
    lf
}

/// The complementary error function `erfc(x) = 1 − erf(x)`: the Maclaurin
/// series of `erf` for `|x| < 3`, and for larger `|x|` the continued
/// fraction `erfc(x) = e^(−x²)/√π · 1/(x + (1/2)/(x + 1/(x + (3/2)/(x + …))))`
/// evaluated bottom-up with 60 terms. Absolute error below 1e-12 (the
/// series loses a few digits to cancellation near 3).
pub fn erfc(x: f64) -> f64 {
    if x < 0.0 {
        return 2.0 - erfc(-x);
    }
    let sqrt_pi = std::f64::consts::PI.sqrt();
    if x < 3.0 {
        // erf(x) = 2/√π Σ (−1)^n x^(2n+1) / (n! (2n + 1)).
        let (mut term, mut sum) = (x, x);
        for n in 1..200 {
            term *= -x * x / n as f64;
            let add = term / (2 * n + 1) as f64;
            sum += add;
            if add.abs() < 1e-17 * sum.abs() {
                break;
            }
        }
        1.0 - 2.0 / sqrt_pi * sum
    } else {
        let mut f = x;
        for k in (1..=60).rev() {
            f = x + (k as f64 / 2.0) / f;
        }
        (-x * x).exp() / sqrt_pi / f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kaplan_meier_by_hand() {
        // Times 1, 2, 2 (settled), 3 (censored), 4 (settled), 5 (censored).
        let o = [
            Outcome::settled(2.0),
            Outcome::censored(3.0),
            Outcome::settled(1.0),
            Outcome::settled(4.0),
            Outcome::settled(2.0),
            Outcome::censored(5.0),
        ];
        let km = KaplanMeier::new(&o);
        // S(1) = 5/6; S(2) = 5/6 · 3/5 = 1/2; S(4) = 1/2 · 1/2 = 1/4.
        let expect = [(1.0, 5.0 / 6.0), (2.0, 0.5), (4.0, 0.25)];
        assert_eq!(km.steps.len(), 3);
        for ((t, s), (te, se)) in km.steps.iter().zip(expect) {
            assert_eq!(*t, te);
            assert!((s - se).abs() < 1e-15, "{s} vs {se}");
        }
        assert_eq!(km.censored, [3.0, 5.0]);
        assert_eq!(km.survival(0.5), 1.0);
        assert_eq!(km.survival(3.0), 0.5);
        assert_eq!(km.quantile(0.5), Some(2.0));
        assert_eq!(km.quantile(0.25), Some(2.0));
        assert_eq!(km.quantile(0.75), Some(4.0));
        assert_eq!(km.quantile(0.9), None);
    }

    #[test]
    fn censoring_ties_count_after_events() {
        let km = KaplanMeier::new(&[Outcome::censored(1.0), Outcome::settled(1.0)]);
        assert_eq!(km.steps, [(1.0, 0.5)]);
    }

    #[test]
    fn summary_of_all_censored() {
        let s = CensoredSummary::new(&[Outcome::censored(10.0); 4]);
        assert_eq!((s.n, s.settled, s.median), (4, 0, None));
        assert_eq!(s.settled_ci.0, 0.0);
        assert!(
            (s.settled_ci.1 - 0.489_891_2).abs() < 1e-6,
            "{:?}",
            s.settled_ci
        );
    }

    #[test]
    fn wilson_reference_values() {
        // 8 of 10: Wilson 95 % interval (0.4902, 0.9433).
        let (lo, hi) = wilson(8, 10);
        assert!(
            (lo - 0.490_162).abs() < 1e-5 && (hi - 0.943_318).abs() < 1e-5,
            "{lo} {hi}"
        );
    }

    #[test]
    fn erfc_reference_values() {
        for (x, e) in [
            (0.0, 1.0),
            (0.5, 0.479_500_122_186_953_5),
            (1.0, 0.157_299_207_050_285_1),
            (2.0, 0.004_677_734_981_047_266),
            (-1.0, 1.842_700_792_949_715),
            (3.5, 7.430_983_723_414_128e-7),
            (5.0, 1.537_459_794_428_035e-12),
        ] {
            assert!(
                (erfc(x) - e).abs() < 1e-12,
                "erfc({x}) = {} vs {e}",
                erfc(x)
            );
        }
    }

    #[test]
    fn fisher_reference_values() {
        // Lady tasting tea: 3 of 4 against 1 of 4, two-sided p = 0.4857.
        assert!((fisher_exact(3, 4, 1, 4) - 0.485_714_285_714).abs() < 1e-9);
        // 10/10 against 0/10: p = 2 / C(20, 10).
        assert!((fisher_exact(10, 10, 0, 10) - 2.0 / 184_756.0).abs() < 1e-15);
        assert!((fisher_exact(5, 10, 5, 10) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn log_rank_by_hand() {
        // Group a settles at 1 and 2, group b at 3 and 4 (no censoring).
        let a = [Outcome::settled(1.0), Outcome::settled(2.0)];
        let b = [Outcome::settled(3.0), Outcome::settled(4.0)];
        // t=1: n1 2, n 4, d 1: O−E = 1 − 1/2, V = 1·(1/2)(1/2)(3/3) = 1/4.
        // t=2: n1 1, n 3, d 1: O−E = 1 − 1/3, V = (1/3)(2/3) = 2/9.
        // t=3, 4: n1 = 0: O−E −0, V 0. χ² = (7/6)² / (17/36) = 49/17.
        let (chi2, p) = log_rank(&a, &b);
        assert!((chi2 - 49.0 / 17.0).abs() < 1e-12, "{chi2}");
        assert!((p - erfc((chi2 / 2.0).sqrt())).abs() < 1e-15);
        assert!(p > 0.05 && p < 0.1, "{p}");
        assert_eq!(
            log_rank(&[Outcome::censored(1.0)], &[Outcome::censored(2.0)]),
            (0.0, 1.0)
        );
    }
}
