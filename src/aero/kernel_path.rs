//! Which build of the packed kernel (and of the tables' four-phase sums built on it) runs:
//! the portable one (`wide::f64x4`, SSE2 on x86_64) or the same source over 256-bit lanes
//! (`lanes::Avx4`) in a function compiled for AVX, chosen once per process: AVX where the
//! CPU has it, unless `BOOMERANG_KERNEL=portable`.
//!
//! The two give the same bits: IEEE add, mul, div and sqrt are exact per lane, both do the
//! same operations in the same order (the kernel is written once over `lanes::Lanes`,
//! atan2 included), FMA stays off (it rounds once where the portable path rounds twice),
//! and lanes are summed by `lanes::lane_sum` in one fixed order. A whole-program AVX build
//! differed because `wide`'s AVX `reduce_add` sums lanes (0 + 2) + (1 + 3), its SSE2 one
//! (0 + 1) + (2 + 3). Tested in tests/kernel_paths.rs.

use std::cell::Cell;
use std::sync::OnceLock;

/// A build of the four-wide kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KernelPath {
    /// As the binary was compiled (SSE2 on x86_64).
    Portable,
    /// Compiled again with AVX enabled (no FMA), for x86_64 CPUs that have it.
    Avx,
}

impl KernelPath {
    pub fn name(self) -> &'static str {
        match self {
            KernelPath::Portable => "portable",
            KernelPath::Avx => "avx",
        }
    }

    /// Whether this CPU can run it.
    pub fn available(self) -> bool {
        match self {
            KernelPath::Portable => true,
            #[cfg(target_arch = "x86_64")]
            KernelPath::Avx => std::arch::is_x86_feature_detected!("avx"),
            #[cfg(not(target_arch = "x86_64"))]
            KernelPath::Avx => false,
        }
    }
}

/// The name of the environment variable that forces the portable path.
pub const ENV: &str = "BOOMERANG_KERNEL";

static CHOSEN: OnceLock<KernelPath> = OnceLock::new();

thread_local! {
    /// [`with_path`]'s override on this thread, for the comparisons of the two paths.
    static SCOPED: Cell<Option<KernelPath>> = const { Cell::new(None) };
}

/// The process's path: AVX where the CPU has it, unless `BOOMERANG_KERNEL=portable`
/// (read once).
pub fn chosen() -> KernelPath {
    *CHOSEN.get_or_init(|| {
        let forced = std::env::var(ENV).is_ok_and(|v| v.eq_ignore_ascii_case("portable"));
        if !forced && KernelPath::Avx.available() {
            KernelPath::Avx
        } else {
            KernelPath::Portable
        }
    })
}

/// The path the kernel takes on this thread now.
#[inline]
pub fn current() -> KernelPath {
    SCOPED.with(Cell::get).unwrap_or_else(chosen)
}

/// `f()` with the kernel on `path` on this thread (not on threads `f` starts).
///
/// # Panics
/// If this CPU cannot run `path`.
pub fn with_path<R>(path: KernelPath, f: impl FnOnce() -> R) -> R {
    assert!(
        path.available(),
        "this CPU cannot run the {} kernel",
        path.name()
    );
    struct Restore(Option<KernelPath>);
    impl Drop for Restore {
        fn drop(&mut self) {
            SCOPED.with(|s| s.set(self.0));
        }
    }
    let _restore = Restore(SCOPED.with(|s| s.replace(Some(path))));
    f()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::lanes::lane_sum;
    use wide::f64x4;

    #[test]
    fn a_scoped_path_holds_inside_and_is_undone_after() {
        let before = current();
        with_path(KernelPath::Portable, || {
            assert_eq!(current(), KernelPath::Portable);
        });
        assert_eq!(current(), before);
        let _ = std::panic::catch_unwind(|| with_path(KernelPath::Portable, || panic!("x")));
        assert_eq!(current(), before);
    }

    #[test]
    fn lanes_sum_pairwise_in_order() {
        // (1 + 1) + (2⁵³ − 2⁵³) = 2; the order (0 + 2) + (1 + 3) loses a 1 to rounding.
        let big = 9_007_199_254_740_992.0;
        let x = f64x4::new([1.0, 1.0, big, -big]);
        assert_eq!(lane_sum(x), 2.0);
        assert_eq!((1.0 + big) + (1.0 - big), 1.0);
    }
}
