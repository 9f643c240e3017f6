//! Four f64 lanes as the packed kernel uses them, on two builds: `wide::f64x4` (portable:
//! two SSE2 halves on x86_64) and [`Avx4`] (one 256-bit AVX register, x86_64 only). Every
//! operation is the same IEEE operation per lane on both (`max`/`min` with `wide`'s NaN
//! rule, masks all bits set or none), so a kernel written once over [`Lanes`] gives the
//! same bits on either.

use std::fmt::Debug;
use std::ops::{Add, AddAssign, BitAnd, BitOr, Div, Mul, Neg, Sub, SubAssign};
use wide::f64x4;

/// What the packed kernel does with four lanes. Comparisons return masks (all bits set
/// where true); `select` reads a mask.
pub trait Lanes:
    Copy
    + PartialEq
    + Debug
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + BitAnd<Output = Self>
    + BitOr<Output = Self>
{
    fn splat(x: f64) -> Self;
    fn from_wide(x: f64x4) -> Self;
    fn to_array(self) -> [f64; 4];
    fn sqrt(self) -> Self;
    fn abs(self) -> Self;
    /// `wide`'s: `rhs` NaN gives `self`, else the larger (x86's `maxpd`).
    fn max(self, rhs: Self) -> Self;
    fn min(self, rhs: Self) -> Self;
    fn simd_lt(self, rhs: Self) -> Self;
    fn simd_le(self, rhs: Self) -> Self;
    fn simd_gt(self, rhs: Self) -> Self;
    fn simd_ge(self, rhs: Self) -> Self;
    fn simd_eq(self, rhs: Self) -> Self;
    /// `if_true` where the mask `self` is set, else `if_false`.
    fn select(self, if_true: Self, if_false: Self) -> Self;
    fn any(self) -> bool;
    fn is_inf(self) -> Self;
    fn is_sign_negative(self) -> Self;
    /// self × a + b, rounded twice (no FMA on either build).
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }
    #[inline(always)]
    fn zero() -> Self {
        Self::splat(0.0)
    }
}

impl Lanes for f64x4 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        f64x4::splat(x)
    }
    #[inline(always)]
    fn from_wide(x: f64x4) -> Self {
        x
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 4] {
        f64x4::to_array(self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64x4::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64x4::abs(self)
    }
    #[inline(always)]
    fn max(self, rhs: Self) -> Self {
        f64x4::max(self, rhs)
    }
    #[inline(always)]
    fn min(self, rhs: Self) -> Self {
        f64x4::min(self, rhs)
    }
    #[inline(always)]
    fn simd_lt(self, rhs: Self) -> Self {
        f64x4::simd_lt(self, rhs)
    }
    #[inline(always)]
    fn simd_le(self, rhs: Self) -> Self {
        f64x4::simd_le(self, rhs)
    }
    #[inline(always)]
    fn simd_gt(self, rhs: Self) -> Self {
        f64x4::simd_gt(self, rhs)
    }
    #[inline(always)]
    fn simd_ge(self, rhs: Self) -> Self {
        f64x4::simd_ge(self, rhs)
    }
    #[inline(always)]
    fn simd_eq(self, rhs: Self) -> Self {
        f64x4::simd_eq(self, rhs)
    }
    #[inline(always)]
    fn select(self, if_true: Self, if_false: Self) -> Self {
        f64x4::select(self, if_true, if_false)
    }
    #[inline(always)]
    fn any(self) -> bool {
        f64x4::any(self)
    }
    #[inline(always)]
    fn is_inf(self) -> Self {
        f64x4::is_inf(self)
    }
    #[inline(always)]
    fn is_sign_negative(self) -> Self {
        f64x4::is_sign_negative(self)
    }
}

/// The sum of the four lanes, (0 + 1) + (2 + 3) on every path and build (`wide`'s AVX
/// `reduce_add` would sum (0 + 2) + (1 + 3)).
#[inline(always)]
pub fn lane_sum<L: Lanes>(x: L) -> f64 {
    let a = x.to_array();
    (a[0] + a[1]) + (a[2] + a[3])
}

#[cfg(target_arch = "x86_64")]
pub(crate) use avx::Avx4;

/// Only reached inside functions compiled with AVX, after the CPU was checked
/// (`kernel_path`): each intrinsic is then one AVX instruction.
#[cfg(target_arch = "x86_64")]
mod avx {
    use super::*;
    use std::arch::x86_64::*;

    /// Four lanes in one AVX register. Use only where the CPU has AVX, inside a
    /// `#[target_feature(enable = "avx")]` function.
    #[derive(Clone, Copy, Debug)]
    pub struct Avx4(__m256d);

    impl PartialEq for Avx4 {
        fn eq(&self, other: &Self) -> bool {
            self.to_array() == other.to_array()
        }
    }

    macro_rules! binary {
        ($tr:ident, $f:ident, $intr:ident) => {
            impl $tr for Avx4 {
                type Output = Avx4;
                #[inline(always)]
                fn $f(self, rhs: Avx4) -> Avx4 {
                    // SAFETY: reached only where the CPU has AVX (module doc).
                    Avx4(unsafe { $intr(self.0, rhs.0) })
                }
            }
        };
    }
    binary!(Add, add, _mm256_add_pd);
    binary!(Sub, sub, _mm256_sub_pd);
    binary!(Mul, mul, _mm256_mul_pd);
    binary!(Div, div, _mm256_div_pd);
    binary!(BitAnd, bitand, _mm256_and_pd);
    binary!(BitOr, bitor, _mm256_or_pd);

    impl AddAssign for Avx4 {
        #[inline(always)]
        fn add_assign(&mut self, rhs: Avx4) {
            *self = *self + rhs;
        }
    }
    impl SubAssign for Avx4 {
        #[inline(always)]
        fn sub_assign(&mut self, rhs: Avx4) {
            *self = *self - rhs;
        }
    }
    impl Neg for Avx4 {
        type Output = Avx4;
        /// As `wide`: the sign bit flipped.
        #[inline(always)]
        fn neg(self) -> Avx4 {
            // SAFETY: as above.
            Avx4(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
        }
    }

    /// A comparison as a mask (ordered, quiet: false where either is NaN, as SSE2's).
    #[inline(always)]
    fn cmp<const OP: i32>(a: Avx4, b: Avx4) -> Avx4 {
        // SAFETY: as above.
        Avx4(unsafe { _mm256_cmp_pd::<OP>(a.0, b.0) })
    }

    impl Lanes for Avx4 {
        #[inline(always)]
        fn splat(x: f64) -> Self {
            // SAFETY: as above.
            Avx4(unsafe { _mm256_set1_pd(x) })
        }
        #[inline(always)]
        fn from_wide(x: f64x4) -> Self {
            let a = x.to_array();
            // SAFETY: as above; `a` holds four f64s.
            Avx4(unsafe { _mm256_loadu_pd(a.as_ptr()) })
        }
        #[inline(always)]
        fn to_array(self) -> [f64; 4] {
            let mut a = [0.0; 4];
            // SAFETY: as above; `a` holds four f64s.
            unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) };
            a
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            // SAFETY: as above.
            Avx4(unsafe { _mm256_sqrt_pd(self.0) })
        }
        #[inline(always)]
        fn abs(self) -> Self {
            self & Avx4::splat(f64::from_bits(i64::MAX as u64))
        }
        #[inline(always)]
        fn max(self, rhs: Self) -> Self {
            // SAFETY: as above.
            let m = Avx4(unsafe { _mm256_max_pd(self.0, rhs.0) });
            cmp::<_CMP_UNORD_Q>(rhs, rhs).select(self, m)
        }
        #[inline(always)]
        fn min(self, rhs: Self) -> Self {
            // SAFETY: as above.
            let m = Avx4(unsafe { _mm256_min_pd(self.0, rhs.0) });
            cmp::<_CMP_UNORD_Q>(rhs, rhs).select(self, m)
        }
        #[inline(always)]
        fn simd_lt(self, rhs: Self) -> Self {
            cmp::<_CMP_LT_OQ>(self, rhs)
        }
        #[inline(always)]
        fn simd_le(self, rhs: Self) -> Self {
            cmp::<_CMP_LE_OQ>(self, rhs)
        }
        #[inline(always)]
        fn simd_gt(self, rhs: Self) -> Self {
            cmp::<_CMP_GT_OQ>(self, rhs)
        }
        #[inline(always)]
        fn simd_ge(self, rhs: Self) -> Self {
            cmp::<_CMP_GE_OQ>(self, rhs)
        }
        #[inline(always)]
        fn simd_eq(self, rhs: Self) -> Self {
            cmp::<_CMP_EQ_OQ>(self, rhs)
        }
        #[inline(always)]
        fn select(self, if_true: Self, if_false: Self) -> Self {
            // SAFETY: as above. Masks have every bit or none, so the sign bit decides.
            Avx4(unsafe { _mm256_blendv_pd(if_false.0, if_true.0, self.0) })
        }
        #[inline(always)]
        fn any(self) -> bool {
            // SAFETY: as above.
            unsafe { _mm256_movemask_pd(self.0) != 0 }
        }
        #[inline(always)]
        fn is_inf(self) -> Self {
            cmp::<_CMP_EQ_OQ>(self.abs(), Avx4::splat(f64::INFINITY))
        }
        #[inline(always)]
        fn is_sign_negative(self) -> Self {
            let all = Avx4::splat(f64::from_bits(u64::MAX));
            // The sign bit picks every bit or none.
            self.select(all, Avx4::zero())
        }
    }
}
