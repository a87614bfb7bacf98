//! The statistics the report states: Eq. 19's smoothing, SPEC §5's convergence reward and step,
//! and (`seeds`) the seed-level intervals, tests, probability of
//! improvement and power that decide the paper's claims with the training run as the sample.

pub mod seeds;

/// Eq. 19, s = 0.95.
pub const EMA_S: f64 = 0.95;

/// Eq. 19: y₁ = x₁, yₜ = s·yₜ₋₁ + (1 − s)·xₜ.
pub fn ema(xs: &[f64], s: f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(xs.len());
    for &x in xs {
        let y = match out.last() {
            None => x,
            Some(&prev) => s * prev + (1.0 - s) * x,
        };
        out.push(y);
    }
    out
}

/// SPEC §5's convergence of a training curve: `steps[i]` is the env step at which episode `i`
/// ended, `smoothed[i]` the EMA of the returns, `total` the run's budget in env steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Convergence {
    /// Mean of the smoothed curve over the last 10 % of the training steps.
    pub reward: f64,
    /// The first env step from which the smoothed curve stays within ±5 % of its range
    /// (max − min) around `reward` until the end: the end step of the first episode of the
    /// final stretch inside the band; `total` when the last point is outside it.
    pub step: u64,
    /// The curve entered its final band only in the last 10 % of the budget (`step` lies
    /// there): no convergence within the budget.
    pub entered_late: bool,
    /// The rule's parts, for `repro convergence` to say why: the smoothed curve's range
    /// (lowest, highest); the band's half-width, 5 % of it; the curve's mean over the 10 % of
    /// the budget before the last (`None` when no episode ended there); and the share of the
    /// points past half the budget that lie outside the band.
    pub range: (f64, f64),
    pub half_width: f64,
    pub before_mean: Option<f64>,
    pub late_outside: f64,
}

impl Convergence {
    /// Whether the run converged within its budget: it entered its final band before the last
    /// 10 % of the budget and is not still rising.
    pub fn converged(&self) -> bool {
        !self.entered_late && !self.rising()
    }

    /// The curve is still rising: its mean over the last 10 % of the steps exceeds its mean over
    /// the 10 % before by more than the band's half-width (5 % of the range).
    pub fn rising(&self) -> bool {
        self.before_mean
            .is_some_and(|m| self.reward - m > self.half_width)
    }

    /// `None` when no episode ended in the last 10 % of the budget.
    pub fn of(steps: &[u64], smoothed: &[f64], total: u64) -> Option<Self> {
        assert_eq!(steps.len(), smoothed.len(), "one step per point");
        let tail_from = total - total / 10;
        let tail: Vec<f64> = steps
            .iter()
            .zip(smoothed)
            .filter(|(&s, _)| s > tail_from)
            .map(|(_, &y)| y)
            .collect();
        if tail.is_empty() {
            return None;
        }
        let reward = tail.iter().sum::<f64>() / tail.len() as f64;
        let (lo, hi) = smoothed
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &y| {
                (lo.min(y), hi.max(y))
            });
        let half = 0.05 * (hi - lo);
        // Walk back from the end while the curve is inside the band.
        let mut first_inside = smoothed.len();
        while first_inside > 0 && (smoothed[first_inside - 1] - reward).abs() <= half {
            first_inside -= 1;
        }
        let step = steps.get(first_inside).copied().unwrap_or(total);
        let before: Vec<f64> = steps
            .iter()
            .zip(smoothed)
            .filter(|(&s, _)| s > tail_from.saturating_sub(total / 10) && s <= tail_from)
            .map(|(_, &y)| y)
            .collect();
        let before_mean =
            (!before.is_empty()).then(|| before.iter().sum::<f64>() / before.len() as f64);
        let late: Vec<bool> = steps
            .iter()
            .zip(smoothed)
            .filter(|(&s, _)| s > total / 2)
            .map(|(_, &y)| (y - reward).abs() > half)
            .collect();
        let late_outside = late.iter().filter(|&&out| out).count() as f64 / late.len() as f64;
        Some(Self {
            reward,
            step,
            entered_late: step > tail_from,
            range: (lo, hi),
            half_width: half,
            before_mean,
            late_outside,
        })
    }
}

/// A mean over seeds with a 95 % interval.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    pub mean: f64,
    pub low: f64,
    pub high: f64,
}

/// Resamples of the percentile bootstrap (`seeds::probability_of_improvement_interval`).
pub const BOOTSTRAP_RESAMPLES: usize = 10_000;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ema_matches_eq_19_by_hand() {
        let y = ema(&[10.0, 0.0, 20.0], 0.5);
        assert_eq!(y, vec![10.0, 5.0, 12.5]);
        assert!(ema(&[], 0.95).is_empty());
    }

    fn check_convergence(steps: &[u64], ys: &[f64], total: u64, want: Option<(f64, u64)>) {
        let got = Convergence::of(steps, ys, total).map(|c| (c.reward, c.step));
        assert_eq!(got, want, "steps {steps:?} ys {ys:?}");
    }

    fn converged(steps: &[u64], ys: &[f64], total: u64) -> bool {
        Convergence::of(steps, ys, total).unwrap().converged()
    }

    /// Issue 22: a step in the last 10 % of the budget, or a curve still rising, is no
    /// convergence.
    #[test]
    fn convergence_late_or_rising_is_not_converged() {
        // Flat from step 40 of 100: converged.
        assert!(converged(
            &[10, 20, 40, 60, 85, 100],
            &[0.0, 50.0, 100.0, 100.0, 100.0, 100.0],
            100
        ));
        // The band entered only at step 95 (the last 10 %).
        assert!(!converged(&[50, 95, 100], &[0.0, 10.0, 100.0], 100));
        // In the final band from step 88, but the tenth before the last (steps 81-90) has a
        // mean 10 below the last tenth's (range 200, half-width 10: "still rising" needs more
        // than 10); 11 below is rising.
        let steps = [10, 20, 82, 88, 95, 100];
        assert!(converged(
            &steps,
            &[-100.0, 100.0, 80.0, 100.0, 100.0, 100.0],
            100
        ));
        assert!(!converged(
            &steps,
            &[-100.0, 100.0, 78.0, 100.0, 100.0, 100.0],
            100
        ));
    }

    #[test]
    fn convergence_by_hand() {
        // Range 100, band ±5 around the tail mean 100 (the last point alone is in the tail):
        // the curve enters [95, 105] at the point of step 40 and stays.
        check_convergence(
            &[10, 20, 30, 40, 100],
            &[0.0, 50.0, 80.0, 97.0, 100.0],
            100,
            Some((100.0, 40)),
        );
        // Inside the band from the first point: converged at its step.
        check_convergence(&[50, 100], &[1.0, 1.0], 100, Some((1.0, 50)));
        // The last point leaves the band: never converged before the end.
        check_convergence(&[50, 95, 100], &[0.0, 10.0, 100.0], 100, Some((55.0, 100)));
        // No episode ended in the last 10 %.
        check_convergence(&[10, 20], &[1.0, 2.0], 100, None);
    }

    /// The parts `repro convergence` prints, by hand.
    #[test]
    fn convergence_parts_by_hand() {
        // Range 0..100, band ±5 around the tail mean 100; the tenth before the last (steps
        // 81-90) holds the point of step 85 (90.0); past half the budget (steps 60, 85, 100)
        // the point of step 85 lies outside the band: one of three.
        let c = Convergence::of(
            &[10, 20, 60, 85, 100],
            &[0.0, 50.0, 100.0, 90.0, 100.0],
            100,
        )
        .unwrap();
        assert_eq!(c.range, (0.0, 100.0));
        assert_eq!(c.half_width, 5.0);
        assert_eq!(c.before_mean, Some(90.0));
        assert_eq!(c.late_outside, 1.0 / 3.0);
        // In the band only from step 100, the last 10 %, and rising by 10 > 5: not converged.
        assert_eq!((c.step, c.entered_late, c.rising()), (100, true, true));
        assert!(!c.converged());
        let flat = Convergence::of(&[50, 100], &[1.0, 1.0], 100).unwrap();
        assert_eq!((flat.before_mean, flat.late_outside), (None, 0.0));
    }
}
