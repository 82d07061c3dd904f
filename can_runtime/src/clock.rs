//! Time for the loop: a [`Clock`] tells monotonic time and sleeps to an absolute deadline.
//! [`MonotonicClock`] is `CLOCK_MONOTONIC` with `clock_nanosleep(TIMER_ABSTIME)`; tests
//! inject a simulated clock so runs are deterministic and faster than real time.
//! [`realtime`] asks for SCHED_FIFO and locked memory.

/// Monotonic nanoseconds and absolute sleeps.
pub trait Clock {
    fn now_ns(&mut self) -> u64;
    /// Return at or after `t_ns` (never before).
    fn sleep_until(&mut self, t_ns: u64);
}

/// The machine's monotonic clock.
#[derive(Debug, Default, Clone, Copy)]
pub struct MonotonicClock;

fn timespec(t_ns: u64) -> libc::timespec {
    libc::timespec {
        tv_sec: (t_ns / 1_000_000_000) as libc::time_t,
        tv_nsec: (t_ns % 1_000_000_000) as libc::c_long,
    }
}

impl Clock for MonotonicClock {
    fn now_ns(&mut self) -> u64 {
        let mut ts = timespec(0);
        // SAFETY: `ts` is a valid, writable timespec.
        unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
        ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
    }

    fn sleep_until(&mut self, t_ns: u64) {
        let ts = timespec(t_ns);
        loop {
            // SAFETY: `ts` is valid; the remaining-time pointer may be null with TIMER_ABSTIME.
            let r = unsafe {
                libc::clock_nanosleep(
                    libc::CLOCK_MONOTONIC,
                    libc::TIMER_ABSTIME,
                    &ts,
                    std::ptr::null_mut(),
                )
            };
            if r != libc::EINTR {
                break;
            }
        }
    }
}

/// What [`realtime`] obtained; each `Err` holds the OS error text.
#[derive(Debug)]
pub struct RealtimeStatus {
    pub fifo: Result<(), String>,
    pub mlock: Result<(), String>,
}

/// Ask for SCHED_FIFO at `priority` and lock all memory (current and future pages).
pub fn realtime(priority: i32) -> RealtimeStatus {
    let param = libc::sched_param {
        sched_priority: priority,
    };
    // SAFETY: plain syscalls on the calling thread/process with valid arguments.
    let fifo = unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) };
    let mlock = unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) };
    let status = |r: i32| {
        if r == 0 {
            Ok(())
        } else {
            Err(std::io::Error::last_os_error().to_string())
        }
    };
    RealtimeStatus {
        fifo: status(fifo),
        mlock: status(mlock),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn monotonic_sleep_returns_at_or_after_the_deadline() {
        let mut c = MonotonicClock;
        let t = c.now_ns() + 200_000;
        c.sleep_until(t);
        assert!(c.now_ns() >= t);
    }
}
