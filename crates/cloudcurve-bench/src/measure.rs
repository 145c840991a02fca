//! Wall clock, CPU time of the whole process and the resident-set high-water mark.

use serde::{Deserialize, Serialize};
use std::time::Instant;

/// User + system CPU time of every thread of this process so far, in seconds
/// (`getrusage(RUSAGE_SELF)`, microsecond resolution). Rayon's workers are threads of this
/// process, so their time is included.
pub fn cpu_seconds() -> f64 {
    let mut usage = std::mem::MaybeUninit::<libc::rusage>::zeroed();
    // SAFETY: `usage` is a valid, writable `rusage`; `getrusage` only writes into it and
    // cannot fail for RUSAGE_SELF with a valid pointer.
    #[allow(unsafe_code)]
    let usage = unsafe {
        libc::getrusage(libc::RUSAGE_SELF, usage.as_mut_ptr());
        usage.assume_init()
    };
    let tv = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    tv(usage.ru_utime) + tv(usage.ru_stime)
}

/// Peak resident set size of this process so far (`VmHWM` in `/proc/self/status`), in bytes;
/// `None` where that file is missing (not Linux).
pub fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    status.lines().find_map(|line| {
        let rest = line.strip_prefix("VmHWM:")?;
        let kb: u64 = rest.trim().strip_suffix("kB")?.trim().parse().ok()?;
        Some(kb * 1024)
    })
}

/// Wall and CPU time of one measured piece of work, in milliseconds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Cost {
    /// Wall-clock time.
    pub wall_ms: f64,
    /// User + system CPU time of all threads.
    pub cpu_ms: f64,
}

impl Cost {
    /// `self − earlier`, each field clamped at 0 (differences of two noisy runs).
    pub fn minus(self, earlier: Cost) -> Cost {
        Cost {
            wall_ms: (self.wall_ms - earlier.wall_ms).max(0.0),
            cpu_ms: (self.cpu_ms - earlier.cpu_ms).max(0.0),
        }
    }

    /// The field-wise sum.
    pub fn plus(self, other: Cost) -> Cost {
        Cost {
            wall_ms: self.wall_ms + other.wall_ms,
            cpu_ms: self.cpu_ms + other.cpu_ms,
        }
    }
}

/// Runs `f` once and returns its result with its wall and CPU cost.
pub fn timed<R>(f: impl FnOnce() -> R) -> (R, Cost) {
    let cpu = cpu_seconds();
    let t = Instant::now();
    let r = f();
    let wall_ms = t.elapsed().as_secs_f64() * 1e3;
    let cpu_ms = (cpu_seconds() - cpu) * 1e3;
    (r, Cost { wall_ms, cpu_ms })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cpu_time_grows_with_work() {
        let ((), c) = timed(|| {
            let mut x = 0u64;
            for i in 0..20_000_000u64 {
                x = x.wrapping_mul(31).wrapping_add(i);
            }
            std::hint::black_box(x);
        });
        assert!(c.cpu_ms > 0.0 && c.wall_ms > 0.0);
    }

    #[test]
    fn peak_rss_is_read_on_linux() {
        if cfg!(target_os = "linux") {
            assert!(peak_rss_bytes().unwrap() > 1024 * 1024);
        }
    }

    #[test]
    fn cost_differences_clamp_at_zero() {
        let a = Cost {
            wall_ms: 1.0,
            cpu_ms: 5.0,
        };
        let b = Cost {
            wall_ms: 2.0,
            cpu_ms: 3.0,
        };
        assert_eq!(
            a.minus(b),
            Cost {
                wall_ms: 0.0,
                cpu_ms: 2.0
            }
        );
        assert_eq!(a.plus(b).wall_ms, 3.0);
    }
}
