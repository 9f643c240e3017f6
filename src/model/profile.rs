//! Section profiles: Hess's piecewise profile (9.4)/(9.5) and polar tables.
//! Both are functions of the effective angle α_e = (flow angle) + (local zero-lift angle).

use crate::math::angles::wrap_pi;

/// Hess (9.4)/(9.5), slopes converted to per radian.
#[derive(Debug, Clone, PartialEq)]
pub struct HessProfile {
    pub lift_slope_per_rad: f64,
    pub cl1: f64,
    pub cl2: f64,
    pub cl3: f64,
    pub cl4: f64,
    pub cd_min: f64,
    pub drag_slope_per_rad: f64,
}

/// CL, CD over α = −π…π, linear between nodes (JSBSim habit: the edge policy is stated:
/// the table covers the whole circle, so there is no extrapolation).
#[derive(Debug, Clone, PartialEq)]
pub struct PolarTable {
    pub alpha_rad: Vec<f64>,
    pub cl: Vec<f64>,
    pub cd: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Profile {
    Hess(HessProfile),
    Polar(PolarTable),
    /// Section data from polar files, over ±180° and the Reynolds number, with C_m.
    Section(super::section::SectionPolar),
}

impl HessProfile {
    /// `alpha_e_rad` = α* + α0. Beyond the linear range CL holds at CL1/CL2 (C-10: the form
    /// beyond stall is uncertain in the source; constant is the reading taken).
    #[inline]
    pub fn coefficients(&self, alpha_e_rad: f64) -> (f64, f64) {
        let cl = (alpha_e_rad * self.lift_slope_per_rad).clamp(self.cl1, self.cl2);
        let a3 = self.cl3 / self.lift_slope_per_rad;
        let a4 = self.cl4 / self.lift_slope_per_rad;
        let excess = (alpha_e_rad - a4).max(a3 - alpha_e_rad).max(0.0);
        (cl, self.cd_min + self.drag_slope_per_rad * excess)
    }

    fn kinks(&self) -> [f64; 4] {
        let s = self.lift_slope_per_rad;
        [self.cl1 / s, self.cl2 / s, self.cl3 / s, self.cl4 / s]
    }
}

impl PolarTable {
    #[inline]
    pub fn coefficients(&self, alpha_rad: f64) -> (f64, f64) {
        let a = wrap_pi(alpha_rad);
        let n = self.alpha_rad.len();
        // Binary search for the interval: the tables are short and this is allocation-free.
        let i = match self
            .alpha_rad
            .binary_search_by(|x| x.partial_cmp(&a).unwrap_or(std::cmp::Ordering::Less))
        {
            Ok(i) => i.min(n - 2),
            Err(i) => i.clamp(1, n - 1) - 1,
        };
        let (x0, x1) = (self.alpha_rad[i], self.alpha_rad[i + 1]);
        let w = (a - x0) / (x1 - x0);
        (
            self.cl[i] + w * (self.cl[i + 1] - self.cl[i]),
            self.cd[i] + w * (self.cd[i + 1] - self.cd[i]),
        )
    }
}

impl Profile {
    #[inline]
    pub fn coefficients(&self, alpha_e_rad: f64) -> (f64, f64) {
        match self {
            Profile::Hess(p) => p.coefficients(alpha_e_rad),
            Profile::Polar(p) => p.coefficients(alpha_e_rad),
            Profile::Section(p) => {
                let (cl, cd, _) = p.at(alpha_e_rad, p.reynolds()[0]);
                (cl, cd)
            }
        }
    }

    /// (CL, CD, CM about the quarter chord) at the element's Reynolds number (only section
    /// data depend on it, and only they carry a C_m).
    #[inline]
    pub fn coefficients_at(&self, alpha_e_rad: f64, reynolds: f64) -> (f64, f64, f64) {
        match self {
            Profile::Section(p) => p.at(alpha_e_rad, reynolds),
            other => {
                let (cl, cd) = other.coefficients(alpha_e_rad);
                (cl, cd, 0.0)
            }
        }
    }

    /// Whether the profile carries its own pitching moment over ±180° (section data): its
    /// load stays at the leading-edge quarter chord, since the C_m already holds the
    /// centre of pressure's move in reversed flow.
    pub fn carries_moment(&self) -> bool {
        matches!(self, Profile::Section(p) if p.has_cm)
    }

    /// Effective angles at which CL or CD has a kink (for exact phase averaging).
    pub fn kink_angles(&self, out: &mut Vec<f64>) {
        match self {
            Profile::Hess(p) => out.extend_from_slice(&p.kinks()),
            Profile::Polar(p) => out.extend_from_slice(&p.alpha_rad),
            // C² in α but at the ln Re limiter's kinks (`SectionPolar::kink_angles`), which
            // are not cut yet (docs/modelling.md, "Section data's kinks").
            Profile::Section(_) => {}
        }
    }

    /// A table over the whole circle (no separate reversed-flow profile).
    pub fn is_polar(&self) -> bool {
        matches!(self, Profile::Polar(_) | Profile::Section(_))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;
    fn hess() -> HessProfile {
        HessProfile {
            lift_slope_per_rad: 0.1 * 180.0 / PI,
            cl1: -1.0,
            cl2: 1.9,
            cl3: -0.5,
            cl4: 1.0,
            cd_min: 0.06,
            drag_slope_per_rad: 0.03 * 180.0 / PI,
        }
    }
    #[test]
    fn hess_profile_branches() {
        let p = hess();
        let d = PI / 180.0;
        // linear range: CL = 0.1/deg × α
        assert!((p.coefficients(5.0 * d).0 - 0.5).abs() < 1e-12);
        // stall: held at CL2 and CL1
        assert_eq!(p.coefficients(40.0 * d).0, 1.9);
        assert_eq!(p.coefficients(-30.0 * d).0, -1.0);
        // drag: minimum between α3 = −5° and α4 = 10°, slope 0.03/deg outside
        assert!((p.coefficients(0.0).1 - 0.06).abs() < 1e-12);
        assert!((p.coefficients(12.0 * d).1 - (0.06 + 0.06)).abs() < 1e-12);
        assert!((p.coefficients(-7.0 * d).1 - (0.06 + 0.06)).abs() < 1e-12);
    }
    #[test]
    fn polar_interpolates_and_wraps() {
        let p = PolarTable {
            alpha_rad: vec![-PI, 0.0, PI],
            cl: vec![0.0, 1.0, 0.0],
            cd: vec![1.0, 0.0, 1.0],
        };
        let (cl, cd) = p.coefficients(PI / 2.0);
        assert!((cl - 0.5).abs() < 1e-12 && (cd - 0.5).abs() < 1e-12);
        let (cl2, _) = p.coefficients(PI / 2.0 + 2.0 * PI);
        assert!((cl2 - 0.5).abs() < 1e-12);
        assert!((wrap_pi(3.5 * PI) + 0.5 * PI).abs() < 1e-12);
    }
}
