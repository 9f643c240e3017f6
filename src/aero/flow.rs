//! The local flow at a blade element: the one definition that the kernels (scalar and
//! four wide), the tables' cut placement and the reference integrator's flow-reversal
//! switching all use.
//!
//! u = v + ω × r is the element's velocity relative to the air (body frame); u_c = u·ĉ
//! its chordwise part (ĉ toward the leading edge), u_n = u_z (+ the induced velocity v_i,
//! which moves the air against the thrust, so it adds to u_n) its normal part. The
//! spanwise part is dropped (independence principle).

use super::inflow::InflowField;
use nalgebra::Vector3;
use std::ops::{Add, Mul, Sub};

/// (u_c, u_n) of an element at `pos` with chord direction `chord`, for c.m. velocity `v`
/// relative to the air and body angular velocity `w`. Generic so that the scalar kernel
/// (f64) and the packed kernel (f64x4) share it.
#[inline(always)]
pub fn chord_normal<T>(pos: &[T; 3], chord: &[T; 3], v: &[T; 3], w: &[T; 3]) -> (T, T)
where
    T: Copy + Add<Output = T> + Sub<Output = T> + Mul<Output = T>,
{
    let [rx, ry, rz] = *pos;
    let [cx, cy, cz] = *chord;
    let ux = v[0] + w[1] * rz - w[2] * ry;
    let uy = v[1] + w[2] * rx - w[0] * rz;
    let uz = v[2] + w[0] * ry - w[1] * rx;
    (ux * cx + uy * cy + uz * cz, uz)
}

/// An element's flow over one revolution of the tables' phase average (frame rates
/// neglected, Hess (4.3)): u_c(φ) = a_c cos φ + b_c sin φ + c_c and
/// u_n(φ) = a_n cos φ + b_n sin φ + c_n, both sinusoids in the spin phase φ. Inflow with a
/// gradient makes u_n a sinusoid; without it a_n = b_n = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseFlow {
    pub chordwise: Sinusoid,
    pub normal: Sinusoid,
    /// β: the chord direction's angle in the body plane (u_c = v_ξ cos(φ + β) + c).
    pub chord_angle_rad: f64,
}

impl PhaseFlow {
    /// The flow of the element at `pos` with chord `chord` while the body turns under a
    /// frame velocity (v_ξ, 0, v_ζ) at body rate `omega_body`, with an inflow field held in
    /// the frame: u_n(φ) = v_ζ + v0 + g·R(φ) r (body → frame is R(φ)).
    pub fn of_element(
        pos: &Vector3<f64>,
        chord: &Vector3<f64>,
        v_xi: f64,
        v_zeta: f64,
        omega_body: &Vector3<f64>,
        field_frame: Option<&InflowField>,
    ) -> Self {
        let angle = ChordAngle::of(chord);
        Self::of_element_at(pos, chord, &angle, v_xi, v_zeta, omega_body, field_frame)
    }

    /// [`PhaseFlow::of_element`] with the chord's angle given (it is the element's, whatever
    /// the motion: a phase average's balance computes it once).
    pub fn of_element_at(
        pos: &Vector3<f64>,
        chord: &Vector3<f64>,
        angle: &ChordAngle,
        v_xi: f64,
        v_zeta: f64,
        omega_body: &Vector3<f64>,
        field_frame: Option<&InflowField>,
    ) -> Self {
        let beta = angle.rad;
        let b = chord_normal(
            &(*pos).into(),
            &(*chord).into(),
            &[0.0; 3],
            &(*omega_body).into(),
        )
        .0;
        let normal = match field_frame {
            None => Sinusoid {
                a: 0.0,
                b: 0.0,
                c: v_zeta,
            },
            Some(f) => {
                let g = f.gradient_per_s;
                Sinusoid {
                    a: g.x * pos.x + g.y * pos.y,
                    b: g.y * pos.x - g.x * pos.y,
                    c: v_zeta + f.v0_m_s + g.z * pos.z,
                }
            }
        };
        PhaseFlow {
            chordwise: Sinusoid {
                a: v_xi * angle.cos,
                b: -v_xi * angle.sin,
                c: b,
            },
            normal,
            chord_angle_rad: beta,
        }
    }
}

/// β, the chord direction's angle in the body plane, with its cosine and sine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChordAngle {
    pub rad: f64,
    pub cos: f64,
    pub sin: f64,
}

impl ChordAngle {
    pub fn of(chord: &Vector3<f64>) -> Self {
        let rad = chord.y.atan2(chord.x);
        ChordAngle {
            rad,
            cos: rad.cos(),
            sin: rad.sin(),
        }
    }
}

/// a cos φ + b sin φ + c.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sinusoid {
    pub a: f64,
    pub b: f64,
    pub c: f64,
}

impl Sinusoid {
    #[inline]
    pub fn at(&self, phi: f64) -> f64 {
        let (s, c) = phi.sin_cos();
        self.a * c + self.b * s + self.c
    }

    /// The phases in [0, 2π) where the sinusoid is zero (none, or two; one tangent root is
    /// reported twice).
    pub fn roots(&self) -> Option<[f64; 2]> {
        let amp = self.a.hypot(self.b);
        if amp == 0.0 {
            return None;
        }
        let cosv = -self.c / amp;
        if cosv.abs() > 1.0 {
            return None;
        }
        // a cos φ + b sin φ = amp cos(φ − δ), δ = atan2(b, a).
        let delta = self.b.atan2(self.a);
        let x = cosv.acos();
        let two_pi = 2.0 * std::f64::consts::PI;
        Some([
            (delta + x).rem_euclid(two_pi),
            (delta - x).rem_euclid(two_pi),
        ])
    }

    pub fn plus(&self, o: &Sinusoid, k: f64) -> Sinusoid {
        Sinusoid {
            a: self.a + k * o.a,
            b: self.b + k * o.b,
            c: self.c + k * o.c,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sinusoid_roots_are_zeros() {
        for (a, b, c) in [(1.0, 0.0, 0.3), (0.3, -2.0, 1.1), (-1.0, 1.0, 0.0)] {
            let s = Sinusoid { a, b, c };
            let r = s.roots().unwrap();
            for p in r {
                assert!(s.at(p).abs() < 1e-12, "{s:?} at {p}: {}", s.at(p));
            }
        }
        assert!(Sinusoid {
            a: 1.0,
            b: 0.0,
            c: 2.0
        }
        .roots()
        .is_none());
    }
}
