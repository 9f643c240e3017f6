//! Hess §5: the trim angle of incidence, where α̇ = 0 (5.2), its stability (5.3) and the
//! path radius (5.13), for any coefficient source.

use crate::smoothed::SmoothedModel;

#[derive(Debug, Clone, PartialEq)]
pub struct TrimPoint {
    pub alpha_rad: f64,
    /// d/dα (F1/(m v)) and d/dα (T_ξ/(I3 ω)) at the trim (5.3), 1/s per rad.
    pub slope_force: f64,
    pub slope_torque: f64,
    pub stable: bool,
    /// (5.13): R = m/(ρ a² F0ζ).
    pub radius_m: f64,
}

/// The flight condition at which a trim is sought (SI, radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimCondition {
    pub reduced_spin: f64,
    pub speed_m_s: f64,
    pub theta_rad: f64,
    pub psi_rad: f64,
    pub density_kg_m3: f64,
    pub gravity_m_s2: f64,
}

/// (F1/(m v), T_ξ/(I3 ω)) with F1 from (5.4); the two are equal at trim (5.2).
pub fn alpha_rate_balance(m: &SmoothedModel, c: &TrimCondition, alpha: f64) -> (f64, f64) {
    let TrimCondition {
        reduced_spin,
        speed_m_s: speed,
        theta_rad: theta,
        psi_rad: psi,
        density_kg_m3: rho,
        gravity_m_s2: g,
    } = *c;
    let k = m.coeffs(reduced_spin, alpha);
    let a = m.radius_m;
    let q = rho * speed * speed * a * a;
    let (ca, sa) = (alpha.cos(), alpha.sin());
    let f1 = q * k[2] * ca - q * k[0] * sa - m.mass_kg * g * theta.cos() * ca
        + m.mass_kg * g * theta.sin() * psi.sin() * sa;
    let omega = m.spin_sign * reduced_spin * speed / a;
    let t_xi = q * a * k[3];
    (f1 / (m.mass_kg * speed), t_xi / (m.i3_kg_m2 * omega))
}

/// T0ξ over the dimensionless normal force that (5.7) balances it against,
/// F1/(ρv²a²) = F0ζ cos α − F0ξ sin α − gravity terms. At a trim this equals λΩ exactly;
/// (5.8)'s T0ξ/F0ζ = λΩ is its small-α, gravity-free form, so T0ξ/F0ζ itself differs.
pub fn balanced_ratio(m: &SmoothedModel, c: &TrimCondition, alpha: f64) -> f64 {
    let (f1_over_mv, _) = alpha_rate_balance(m, c, alpha);
    let q = c.density_kg_m3 * c.speed_m_s * c.speed_m_s * m.radius_m * m.radius_m;
    let f1_over_q = f1_over_mv * m.mass_kg * c.speed_m_s / q;
    m.spin_sign * m.coeffs(c.reduced_spin, alpha)[3] / f1_over_q
}

/// All trims in α ∈ [−5°, 45°] (the table range), stable or not.
pub fn find_trims(m: &SmoothedModel, c: &TrimCondition) -> Vec<TrimPoint> {
    let h = |al: f64| {
        let (f, t) = alpha_rate_balance(m, c, al);
        f - t
    };
    let (lo, hi, n) = (-5f64.to_radians(), 45f64.to_radians(), 400);
    let mut out = Vec::new();
    let mut prev = (lo, h(lo));
    for k in 1..=n {
        let x = lo + (hi - lo) * k as f64 / n as f64;
        let hx = h(x);
        if prev.1 == 0.0 || prev.1.signum() != hx.signum() {
            let (mut a, mut b, mut ha) = (prev.0, x, prev.1);
            for _ in 0..100 {
                let c = 0.5 * (a + b);
                let hc = h(c);
                if hc.signum() == ha.signum() {
                    a = c;
                    ha = hc;
                } else {
                    b = c;
                }
            }
            let al = 0.5 * (a + b);
            let d = 1e-5;
            let (fp, tp) = alpha_rate_balance(m, c, al + d);
            let (fm, tm) = alpha_rate_balance(m, c, al - d);
            let (sf, st) = ((fp - fm) / (2.0 * d), (tp - tm) / (2.0 * d));
            let f0z = m.coeffs(c.reduced_spin, al)[2];
            out.push(TrimPoint {
                alpha_rad: al,
                slope_force: sf,
                slope_torque: st,
                stable: sf > st,
                radius_m: m.mass_kg / (c.density_kg_m3 * m.radius_m * m.radius_m * f0z),
            });
        }
        prev = (x, hx);
    }
    out
}
