//! Per-cycle timing statistics without allocation: 1 µs histograms of the wake-up lateness
//! (jitter) and of the cycle's work, with percentiles; the loop's [`Schedule`] of absolute
//! deadlines and [`measure_jitter`], the schedule alone (`slipwalk-can jitter`).

use crate::clock::Clock;

const BINS: usize = 4096;

/// A histogram of microsecond values; values ≥ 4095 µs land in the last bin.
#[derive(Clone)]
pub struct Histogram {
    bins: [u32; BINS],
    count: u64,
    max_ns: u64,
    sum_ns: u64,
}

impl Default for Histogram {
    fn default() -> Self {
        Self {
            bins: [0; BINS],
            count: 0,
            max_ns: 0,
            sum_ns: 0,
        }
    }
}

impl std::fmt::Debug for Histogram {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "n={} mean={:.1}µs p50={}µs p99={}µs max={:.1}µs",
            self.count,
            self.mean_us(),
            self.percentile_us(0.5),
            self.percentile_us(0.99),
            self.max_us()
        )
    }
}

impl Histogram {
    pub fn record(&mut self, ns: u64) {
        let bin = ((ns / 1000) as usize).min(BINS - 1);
        self.bins[bin] += 1;
        self.count += 1;
        self.max_ns = self.max_ns.max(ns);
        self.sum_ns += ns;
    }

    pub fn count(&self) -> u64 {
        self.count
    }

    /// The upper edge (µs) of the bin holding the `q` quantile; 0 when empty.
    pub fn percentile_us(&self, q: f64) -> u64 {
        let target = (q * self.count as f64).ceil().max(1.0) as u64;
        let mut seen = 0;
        for (i, &n) in self.bins.iter().enumerate() {
            seen += u64::from(n);
            if seen >= target {
                return i as u64 + 1;
            }
        }
        0
    }

    pub fn max_us(&self) -> f64 {
        self.max_ns as f64 / 1000.0
    }

    pub fn mean_us(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            self.sum_ns as f64 / self.count as f64 / 1000.0
        }
    }
}

/// The loop's statistics.
#[derive(Debug, Clone, Default)]
pub struct CycleStats {
    /// Wake-up time minus deadline.
    pub lateness: Histogram,
    /// Work from wake-up to the RPDOs sent.
    pub work: Histogram,
}

/// Absolute deadlines `t0 + k·T`: cycle k sleeps to its deadline, never to "now + T", so
/// lateness does not accumulate.
#[derive(Debug, Clone, Copy)]
pub struct Schedule {
    pub t0: u64,
    pub period: u64,
}

impl Schedule {
    /// Deadlines from one period after now.
    pub fn start(clock: &mut impl Clock, period_ns: u64) -> Self {
        Self {
            t0: clock.now_ns() + period_ns,
            period: period_ns,
        }
    }

    pub fn deadline(&self, cycle: u64) -> u64 {
        self.t0 + cycle * self.period
    }

    /// Sleep to cycle `cycle`'s deadline; the wake-up time and its lateness (ns).
    pub fn wait(&self, clock: &mut impl Clock, cycle: u64) -> (u64, u64) {
        let deadline = self.deadline(cycle);
        clock.sleep_until(deadline);
        let woke = clock.now_ns();
        (woke, woke.saturating_sub(deadline))
    }
}

/// The loop's schedule alone, without a bus or a controller: the wake-up lateness of `cycles`
/// absolute-deadline sleeps of `period_ns` on `clock`.
pub fn measure_jitter(clock: &mut impl Clock, period_ns: u64, cycles: u64) -> Histogram {
    let schedule = Schedule::start(clock, period_ns);
    let mut lateness = Histogram::default();
    for k in 0..cycles {
        lateness.record(schedule.wait(clock, k).1);
    }
    lateness
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_of_a_known_distribution() {
        let mut h = Histogram::default();
        for us in 0..100u64 {
            h.record(us * 1000 + 500);
        }
        assert_eq!(h.count(), 100);
        assert_eq!(h.percentile_us(0.5), 50);
        assert_eq!(h.percentile_us(0.99), 99);
        assert!((h.max_us() - 99.5).abs() < 1e-9);
        assert_eq!(Histogram::default().percentile_us(0.99), 0);
    }

    /// A clock that oversleeps each deadline by 3 µs.
    struct Late(u64);
    impl Clock for Late {
        fn now_ns(&mut self) -> u64 {
            self.0
        }
        fn sleep_until(&mut self, t: u64) {
            self.0 = self.0.max(t) + 3_000;
        }
    }

    #[test]
    fn the_schedule_keeps_absolute_deadlines_so_lateness_does_not_accumulate() {
        let h = measure_jitter(&mut Late(1_000), 2_000_000, 100);
        assert_eq!(h.count(), 100);
        assert_eq!((h.percentile_us(0.99), h.max_us()), (4, 3.0));
        let mut clock = Late(0);
        let s = Schedule::start(&mut clock, 2_000_000);
        assert_eq!(s.wait(&mut clock, 10), (22_003_000, 3_000));
    }
}
