//! The blade-element kernel: one pure, allocation-free function used by every model.
//!
//! Per element: velocity relative to the air u = v_cm + ω × r; its chordwise part u_c
//! (along the leading-edge direction) and normal part u_n (body 3-axis). The spanwise part
//! is dropped (independence principle: a yawed section is loaded by the flow in its
//! chord-normal plane only). Hess §9: α* = atan(−u_n/|u_c|); flow arriving trailing edge
//! first (u_c < 0) uses the reversed profile. Lift is perpendicular to the local flow in the
//! chord-normal plane, drag along it; both act at the quarter-chord point.

use crate::model::boomerang::{AeroModel, BladeElement};
use crate::model::Profile;
use nalgebra::Vector3;

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    pub force_n: Vector3<f64>,
    /// About the c.m.
    pub torque_nm: Vector3<f64>,
}

/// Force and torque of one element, in body coordinates.
#[inline]
pub fn element_wrench(
    el: &BladeElement,
    profiles: &[Profile],
    vel_air_body_m_s: &Vector3<f64>,
    omega_body_rad_s: &Vector3<f64>,
    rho_kg_m3: f64,
) -> Wrench {
    let u = vel_air_body_m_s + omega_body_rad_s.cross(&el.pos_body_m);
    let u_c = u.dot(&el.chord_dir_body);
    let u_n = u.z;
    let q2 = u_c * u_c + u_n * u_n;
    if q2 == 0.0 {
        return Wrench::default();
    }
    let q = q2.sqrt();
    let normal_profile = &profiles[el.profile];
    // (cl, cd, sign of the lift direction relative to the polar convention)
    let (cl, cd, lift_sign) = if normal_profile.is_polar() {
        let alpha_flow = (-u_n).atan2(u_c);
        let (cl, cd) = normal_profile.coefficients(alpha_flow + el.zero_lift_rad);
        (cl, cd, 1.0)
    } else {
        let alpha_star = (-u_n).atan2(u_c.abs());
        if u_c >= 0.0 {
            let (cl, cd) = normal_profile.coefficients(alpha_star + el.zero_lift_rad);
            (cl, cd, 1.0)
        } else {
            let (cl, cd) =
                profiles[el.reversed_profile].coefficients(alpha_star + el.reversed_zero_lift_rad);
            (cl, cd, -1.0)
        }
    };
    // Air velocity direction a = −u/q in the (chord, normal) plane; lift = a turned by +90°.
    let (lift_c, lift_n) = (-u_n / q * lift_sign, u_c / q * lift_sign);
    let (drag_c, drag_n) = (-u_c / q, -u_n / q);
    let dyn_area = 0.5 * rho_kg_m3 * q2 * el.chord_m * el.span_m;
    let f_c = dyn_area * (cl * lift_c + cd * drag_c);
    let f_n = dyn_area * (cl * lift_n + cd * drag_n);
    let force = el.chord_dir_body * f_c + Vector3::new(0.0, 0.0, f_n);
    Wrench {
        force_n: force,
        torque_nm: el.pos_body_m.cross(&force),
    }
}

/// Total aerodynamic force and torque (about the c.m.), body coordinates. The wind is
/// taken at the c.m. (its gradient across 0.3 m is negligible): pass v_cm − w.
#[inline]
pub fn blade_element_wrench(
    aero: &AeroModel,
    vel_air_body_m_s: &Vector3<f64>,
    omega_body_rad_s: &Vector3<f64>,
    rho_kg_m3: f64,
) -> Wrench {
    let mut total = Wrench::default();
    for el in &aero.elements {
        let w = element_wrench(
            el,
            &aero.profiles,
            vel_air_body_m_s,
            omega_body_rad_s,
            rho_kg_m3,
        );
        total.force_n += w.force_n;
        total.torque_nm += w.torque_nm;
    }
    total
}
