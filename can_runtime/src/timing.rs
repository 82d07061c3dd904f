//! Per-cycle timing statistics without allocation: 1 µs histograms of the wake-up lateness
//! (jitter) and of the cycle's work, with percentiles.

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
}
