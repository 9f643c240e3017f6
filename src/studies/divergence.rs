//! How far apart two flights are over the whole flight, and the full body's release-phase
//! scatter as the unit to measure it in.
//!
//! Two flights are compared time-aligned over the longer one: at each time the distance
//! between their centres of mass, the shorter flight held at its touchdown point once it
//! has landed (so a flight that ends early is not forgiven the rest of the other's).
//! Positions between output rows are interpolated linearly; the rows must be dense
//! (≤ 0.01 s apart keeps the interpolation under a millimetre on a 10-m loop).

use crate::flight::record::{horizontal_distance_m, Flight};

/// Time step of the comparison (s).
pub const SAMPLE_S: f64 = 0.01;

/// The whole-flight difference between two flights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathDivergence {
    /// RMS of the time-aligned c.m. distance over the longer flight (m).
    pub rms_m: f64,
    /// Its largest value (m).
    pub max_m: f64,
    /// Horizontal distance between the touchdown points (m).
    pub landing_m: f64,
    /// Flight time of the first over the second.
    pub time_ratio: f64,
}

/// The c.m. at time `t` of the airborne part of `f`, held at the touchdown point after it.
pub fn position_at(f: &Flight, t: f64) -> [f64; 3] {
    let (t_end, p_end) = f.touchdown();
    if t >= t_end {
        return p_end;
    }
    let rows = f.airborne();
    let i = rows.partition_point(|r| r.t_s <= t);
    if i == 0 {
        return rows[0].pos_m;
    }
    if i >= rows.len() {
        return p_end;
    }
    let (a, b) = (&rows[i - 1], &rows[i]);
    // The touchdown may fall inside the last row interval (Rapier's first contact).
    let (tb, pb) = if b.t_s > t_end {
        (t_end, p_end)
    } else {
        (b.t_s, b.pos_m)
    };
    let s = if tb > a.t_s {
        (t - a.t_s) / (tb - a.t_s)
    } else {
        1.0
    };
    [0, 1, 2].map(|k| a.pos_m[k] + s * (pb[k] - a.pos_m[k]))
}

/// Time-aligned divergence of `a` from `b`.
pub fn path_divergence(a: &Flight, b: &Flight) -> PathDivergence {
    let (ta, pa) = a.touchdown();
    let (tb, pb) = b.touchdown();
    let t_end = ta.max(tb);
    let n = (t_end / SAMPLE_S).ceil().max(1.0) as usize;
    let (mut sum2, mut max) = (0.0, 0.0f64);
    // Trapezoidal in time over [0, t_end].
    for k in 0..=n {
        let t = (k as f64 * SAMPLE_S).min(t_end);
        let (x, y) = (position_at(a, t), position_at(b, t));
        let d2 = (0..3).map(|i| (x[i] - y[i]).powi(2)).sum::<f64>();
        let w = if k == 0 || k == n { 0.5 } else { 1.0 };
        sum2 += w * d2;
        max = max.max(d2.sqrt());
    }
    PathDivergence {
        rms_m: (sum2 / n as f64).sqrt(),
        max_m: max,
        landing_m: horizontal_distance_m(&pa, &pb),
        time_ratio: ta / tb,
    }
}

/// The median of a non-empty list (NaN if empty).
pub fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// A flight measured against an ensemble of flights (the full body at its release phases).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AgainstEnsemble {
    /// Median over the members of the RMS path divergence (m).
    pub path_m: f64,
    /// The ensemble's own spread: median over pairs of members of the same (m).
    pub spread_m: f64,
    /// `path_m / spread_m`: ≤ 1 means the flight is as close to the ensemble as its own
    /// members are to each other, indistinguishable from the release-phase scatter.
    pub divergence_over_spread: f64,
    /// Horizontal distance of the touchdown from the members' touchdown centroid (m).
    pub landing_from_centroid_m: f64,
    /// The cloud's radius: the largest member's distance from the centroid (m).
    pub cloud_radius_m: f64,
}

impl AgainstEnsemble {
    pub fn landing_inside(&self) -> bool {
        self.landing_from_centroid_m <= self.cloud_radius_m
    }
    pub fn path_inside(&self) -> bool {
        self.divergence_over_spread <= 1.0
    }
}

/// Median pairwise RMS path divergence among `members` (NaN for fewer than two).
pub fn path_spread_m(members: &[Flight]) -> f64 {
    let mut d = Vec::new();
    for i in 0..members.len() {
        for j in i + 1..members.len() {
            d.push(path_divergence(&members[i], &members[j]).rms_m);
        }
    }
    median(d)
}

/// The members' touchdown centroid (x, y) and the cloud's radius about it.
pub fn landing_centroid(members: &[Flight]) -> ([f64; 2], f64) {
    let n = members.len() as f64;
    let c = members.iter().fold([0.0, 0.0], |c, f| {
        let p = f.touchdown().1;
        [c[0] + p[0] / n, c[1] + p[1] / n]
    });
    let r = members
        .iter()
        .map(|f| {
            let p = f.touchdown().1;
            (p[0] - c[0]).hypot(p[1] - c[1])
        })
        .fold(0.0, f64::max);
    (c, r)
}

/// `f` against the ensemble `members` (whose pairwise spread is `spread_m`, from
/// [`path_spread_m`]).
pub fn against_ensemble(f: &Flight, members: &[Flight], spread_m: f64) -> AgainstEnsemble {
    let path_m = median(
        members
            .iter()
            .map(|m| path_divergence(f, m).rms_m)
            .collect(),
    );
    let (c, r) = landing_centroid(members);
    let p = f.touchdown().1;
    AgainstEnsemble {
        path_m,
        spread_m,
        divergence_over_spread: path_m / spread_m,
        landing_from_centroid_m: (p[0] - c[0]).hypot(p[1] - c[1]),
        cloud_radius_m: r,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flight::record::{Row, StopReason};

    /// A straight flight at `v` m/s along x for `t_end` s, rows every `dt`.
    fn line(v: f64, t_end: f64, dt: f64) -> Flight {
        let n = (t_end / dt).round() as usize;
        let rows = (0..=n)
            .map(|k| {
                let t = k as f64 * dt;
                Row {
                    t_s: t,
                    pos_m: [v * t, 0.0, 1.0],
                    ..Default::default()
                }
            })
            .collect();
        Flight {
            model: "line".into(),
            rows,
            stop: StopReason::Landed,
            rhs_evals_total: 0,
            step_cuts: 0,
            start_m: [0.0, 0.0, 1.0],
            impact: None,
            step_extremes: Default::default(),
            landing_rule: Default::default(),
        }
    }

    /// Closed forms: two lines at speeds 1 and 2 for 1 s differ by t (RMS 1/√3, max 1);
    /// a flight that stops at 1 s against one going on to 2 s at the same speed is held
    /// at x = 1: the distance is t − 1 over the second half (RMS √(1/6)).
    #[test]
    fn divergence_of_lines_has_its_closed_form() {
        let d = path_divergence(&line(1.0, 1.0, 0.001), &line(2.0, 1.0, 0.001));
        assert!((d.rms_m - (1.0f64 / 3.0).sqrt()).abs() < 1e-4, "{d:?}");
        assert!((d.max_m - 1.0).abs() < 1e-9);
        assert!((d.landing_m - 1.0).abs() < 1e-12);
        let d = path_divergence(&line(1.0, 1.0, 0.01), &line(1.0, 2.0, 0.01));
        assert!((d.rms_m - (1.0f64 / 6.0).sqrt()).abs() < 1e-4, "{d:?}");
        assert!((d.time_ratio - 0.5).abs() < 1e-12);
        // Interpolation between sparse rows of a straight line is exact.
        let d = path_divergence(&line(1.0, 1.0, 0.1), &line(1.0, 1.0, 0.001));
        assert!(d.max_m < 1e-12, "{d:?}");
    }

    /// A member of an ensemble of evenly spaced parallel lines is as close to the others
    /// as they are to each other: divergence over spread ≈ 1; a far line is ≫ 1.
    #[test]
    fn a_member_is_inside_its_own_ensemble() {
        let members: Vec<Flight> = (0..9)
            .map(|k| line(1.0 + 0.01 * k as f64, 1.0, 0.01))
            .collect();
        let spread = path_spread_m(&members);
        let mid = against_ensemble(&members[4], &members, spread);
        assert!(mid.divergence_over_spread < 1.0, "{mid:?}");
        assert!(mid.landing_inside());
        let far = against_ensemble(&line(2.0, 1.0, 0.01), &members, spread);
        assert!(far.divergence_over_spread > 10.0, "{far:?}");
        assert!(!far.landing_inside() && !far.path_inside());
    }
}
