//! Sine and cosine of four phases at once, bit for bit `wide`'s `f64x4::sin_cos` on the
//! phases the tables' average uses, and cheaper on SSE2; and `wide`'s atan2, bit for bit,
//! always inlined (so that the kernel's AVX build compiles it with AVX too).
//!
//! `wide`'s version (Agner Fog's vector class library) converts the quadrant to a 64-bit
//! integer lane by lane and compares 64-bit integers, neither of which SSE2 has (with it
//! the `tables` command ran 6.7 % more instructions on hess-6402, by callgrind). Here the
//! quadrant's bits are read from the rounded float itself
//! (y + 2⁵² holds y in its low mantissa bits), which is exact while |x| < 2⁵¹. The float
//! operations are `wide`'s own, in its order, so the results are identical (the tests
//! check every bit over the phases' range and beyond); the overflow branch `wide` keeps
//! for |x| ≥ 2⁵⁵ is outside this domain.

// The constants as `wide` and Cephes print them (they round to the same f64s).
#![allow(clippy::excessive_precision)]

use super::lanes::Lanes;
use wide::bytemuck::cast;
use wide::{f64x4, u64x4};

/// Bound on |x| for [`sin_cos`]: the quadrant's bits are exact below it.
pub const SIN_COS_BOUND: f64 = 2_251_799_813_685_248.0; // 2⁵¹

/// (sin x, cos x) of each lane, for finite |x| < [`SIN_COS_BOUND`] (phases in radians).
#[inline(always)]
pub fn sin_cos(x: f64x4) -> (f64x4, f64x4) {
    debug_assert!(x.abs().simd_lt(f64x4::splat(SIN_COS_BOUND)).all());
    // Cephes' coefficients and Cody–Waite's three-part π/2, as in `wide` 1.7.
    const P_SIN: [f64; 6] = [
        -1.666_666_666_666_663_072_95E-1,
        8.333_333_333_322_118_588_78E-3,
        -1.984_126_982_958_953_859_96E-4,
        2.755_731_362_138_572_452_13E-6,
        -2.505_074_776_285_780_728_66E-8,
        1.589_623_015_765_465_680_60E-10,
    ];
    const P_COS: [f64; 6] = [
        4.166_666_666_666_659_292_18E-2,
        -1.388_888_888_887_305_641_16E-3,
        2.480_158_728_885_170_453_48E-5,
        -2.755_731_417_929_673_881_12E-7,
        2.087_570_084_197_473_167_78E-9,
        -1.135_853_652_138_768_173_00E-11,
    ];
    let dp1 = f64x4::splat(7.853_981_554_508_209_228_515_625E-1 * 2.0);
    let dp2 = f64x4::splat(7.946_627_356_147_928_367_14E-9 * 2.0);
    let dp3 = f64x4::splat(3.061_616_997_868_382_943_07E-17 * 2.0);
    let two_over_pi = f64x4::splat(2.0 / core::f64::consts::PI);

    let xa = x.abs();
    let y = (xa * two_over_pi).round_ties_even();
    // The quadrant's bits: 0 ≤ y < 2⁵⁰, so y + 2⁵² is exact and its mantissa is y.
    let q: u64x4 = cast(y + f64x4::splat(4_503_599_627_370_496.0));
    let r = y.mul_neg_add(dp3, y.mul_neg_add(dp2, y.mul_neg_add(dp1, xa)));
    let r2 = r * r;
    let s = (r * r2).mul_add(polynomial_5(r2, &P_SIN), r);
    let c = (r2 * r2).mul_add(
        polynomial_5(r2, &P_COS),
        r2.mul_neg_add(f64x4::splat(0.5), f64x4::ONE),
    );
    let one = u64x4::splat(1);
    let swap: f64x4 = cast((q & one).simd_eq(one));
    let sin_sign: f64x4 = cast((q << 62) ^ cast::<f64x4, u64x4>(x));
    let sin = swap.select(c, s).flip_signs(sin_sign);
    let cos_sign: f64x4 = cast(((q + one) & u64x4::splat(2)) << 62);
    let cos = swap.select(s, c) ^ cos_sign;
    (sin, cos)
}

/// `wide`'s `polynomial_5!`: c0 + c1 x + … + c5 x⁵ in its Estrin order.
#[inline(always)]
fn polynomial_5(x: f64x4, c: &[f64; 6]) -> f64x4 {
    let c = |k: usize| f64x4::splat(c[k]);
    let x2 = x * x;
    let x4 = x2 * x2;
    c(3).mul_add(x, c(2))
        .mul_add(x2, c(5).mul_add(x, c(4)).mul_add(x4, c(1).mul_add(x, c(0))))
}

/// atan2(y, x) of each lane: `wide`'s `f64x4::atan2` (Agner Fog's, the Cephes rational)
/// operation for operation, over either build's lanes (the kernel's AVX build too).
#[inline(always)]
pub fn atan2<L: Lanes>(y: L, x: L) -> L {
    use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    const MORE_BITS: f64 = 6.123233995736765886130E-17;
    const P: [f64; 5] = [
        -6.485021904942025371773E1,
        -1.228866684490136173410E2,
        -7.500855792314704667340E1,
        -1.615753718733365076637E1,
        -8.750608600031904122785E-1,
    ];
    const Q: [f64; 5] = [
        1.945506571482613964425E2,
        4.853903996359136964868E2,
        4.328810604912902668951E2,
        1.650270098316988542046E2,
        2.485846490142306297962E1,
    ];
    let c = L::splat;
    let one = c(1.0);
    // Into the first octant.
    let (x1, y1) = (x.abs(), y.abs());
    let swapxy = y1.simd_gt(x1);
    let mut x2 = swapxy.select(y1, x1);
    let mut y2 = swapxy.select(x1, y1);
    let both_infinite = x.is_inf() & y.is_inf();
    if both_infinite.any() {
        let minus_one = -one;
        x2 = both_infinite.select(x2 & minus_one, x2);
        y2 = both_infinite.select(y2 & minus_one, y2);
    }
    let t = y2 / x2;
    let notbig = t.simd_le(c(core::f64::consts::SQRT_2 + 1.0));
    let notsmal = t.simd_ge(c(0.66));
    let s = notsmal & notbig.select(c(FRAC_PI_4), c(FRAC_PI_2));
    let fac = notsmal & notbig.select(c(MORE_BITS * 0.5), c(MORE_BITS));
    // small: z = t / 1; medium: (t − 1) / (t + 1); big: −1 / t.
    let a = notbig & t;
    let a = notsmal.select(a - one, a);
    let b = notbig & one;
    let b = notsmal.select(b + t, b);
    let z = a / b;
    let zz = z * z;
    let px = polynomial_4(zz, &P);
    let qx = polynomial_5n(zz, &Q);
    let mut re = (px / qx).mul_add(z * zz, z);
    re += s + fac;
    // Back into place.
    re = swapxy.select(c(FRAC_PI_2) - re, re);
    re = ((x | y).simd_eq(L::zero())).select(L::zero(), re);
    re = (x.is_sign_negative()).select(c(PI) - re, re);
    (y.is_sign_negative()).select(-re, re)
}

/// `wide`'s `polynomial_4!` in its order.
#[inline(always)]
fn polynomial_4<L: Lanes>(x: L, c: &[f64; 5]) -> L {
    let c = |k: usize| L::splat(c[k]);
    let x2 = x * x;
    let x4 = x2 * x2;
    c(3).mul_add(x, c(2)).mul_add(x2, c(1).mul_add(x, c(0))) + c(4) * x4
}

/// `wide`'s `polynomial_5n!` (monic: c0 + … + c4 x⁴ + x⁵) in its order.
#[inline(always)]
fn polynomial_5n<L: Lanes>(x: L, c: &[f64; 5]) -> L {
    let c = |k: usize| L::splat(c[k]);
    let x2 = x * x;
    let x4 = x2 * x2;
    x2.mul_add(
        x.mul_add(c(3), c(2)),
        x4.mul_add(c(4) + x, x.mul_add(c(1), c(0))),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn same_bits(a: f64x4, b: f64x4) -> bool {
        a.to_array()
            .iter()
            .zip(b.to_array())
            .all(|(p, q)| p.to_bits() == q.to_bits())
    }

    #[test]
    fn it_is_wides_atan2_bit_for_bit() {
        // A dense circle of directions at many radii, the axes, ± zeros and infinities.
        let mut pts: Vec<(f64, f64)> = Vec::new();
        for k in 0..100_000 {
            let a = -4.0 + 8.0 * k as f64 / 100_000.0;
            let r = 10f64.powi(k % 13 - 6);
            pts.push((r * a.sin(), r * a.cos()));
        }
        let special = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            1e-300,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for y in special {
            for x in special {
                pts.push((y, x));
            }
        }
        for c in pts.chunks_exact(4) {
            let y = f64x4::new([c[0].0, c[1].0, c[2].0, c[3].0]);
            let x = f64x4::new([c[0].1, c[1].1, c[2].1, c[3].1]);
            let (ours, theirs) = (atan2(y, x), y.atan2(x));
            assert!(
                same_bits(ours, theirs),
                "{y:?}, {x:?}: {ours:?} against {theirs:?}"
            );
        }
    }

    #[test]
    fn it_is_wides_sin_cos_bit_for_bit() {
        // Every quadrant's edges, the phases' range [0, 2π] densely, ± zero, and large
        // arguments up to 1e12 (a deterministic sequence, no RNG crate needed).
        let mut xs: Vec<f64> = (0..200_000)
            .map(|k| -10.0 + 20.0 * k as f64 / 200_000.0)
            .collect();
        for k in 0..64 {
            let edge = k as f64 * core::f64::consts::FRAC_PI_4;
            xs.extend([edge, edge.next_up(), edge.next_down(), -edge]);
        }
        xs.extend([0.0, -0.0, 1e-300, -1e-300, 5e-324]);
        let mut u: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..100_000 {
            u ^= u << 13;
            u ^= u >> 7;
            u ^= u << 17;
            let unit = (u >> 11) as f64 / (1u64 << 53) as f64;
            xs.push((2.0 * unit - 1.0) * 10f64.powf(12.0 * unit));
        }
        for chunk in xs.chunks_exact(4) {
            let x = f64x4::new([chunk[0], chunk[1], chunk[2], chunk[3]]);
            let (s, c) = sin_cos(x);
            let (ws, wc) = x.sin_cos();
            assert!(
                same_bits(s, ws) && same_bits(c, wc),
                "x = {x:?}: ({s:?}, {c:?}) against wide's ({ws:?}, {wc:?})"
            );
        }
    }
}
