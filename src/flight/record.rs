//! A flight's output: rows at output times plus the landing row, the CSV writer, and the
//! summary. Shared by every model so that their CSVs line up column for column.

use std::io::Write;

/// Why a flight stopped (a typed value, as diffsol/ode_solvers report it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StopReason {
    /// The boomerang reached the ground (z = 0 for the c.m. in the smoothed model, the
    /// lowest point of the body in the rigid model).
    Landed,
    TimeLimit,
    /// Rapier flight after landing: the body came to rest.
    AtRest,
    /// Rapier flight after landing: `after_landing_s` elapsed before the body rested.
    AfterLandingLimit,
    /// The smoothed theory's physics ended in the air ([`TheoryLimit`]): the flight is kept
    /// to the last state inside it, which is no landing.
    LeftTheory(TheoryLimit),
}

/// Where the smoothed theory stops being itself (the flight's last row shows the state).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TheoryLimit {
    /// The reduced spin far beyond the tables': the air no longer meets the disk edgewise.
    Hover,
    /// The reduced spin far below the tables': no longer a fast top (Hess's assumption).
    SlowSpin,
    /// The angle of incidence near ±90°: the air runs along the axis, where the direction
    /// of the in-plane flow (ξ) is undefined.
    AxialFlow,
    /// The flight reached a mesh cell of tables averaged over the real body's periodic
    /// motion where none was found (past the flip boundary, or where the solve fails).
    NoPeriodicMotion,
}

/// Where the smoothed theory stops being itself: the reduced spin Ω = |ω| a / v this
/// many times beyond the tables' largest (the top no longer moves through the air edgewise:
/// a hover), or this many times below their smallest (no longer a fast top).
pub const REDUCED_SPIN_REACH: f64 = 3.0;
/// The largest angle of incidence the smoothed loads are taken at (degrees): at 90° the
/// flow runs along the axis and ξ, the in-plane flow's direction, is undefined.
pub const MAX_INCIDENCE_DEG: f64 = 85.0;

impl TheoryLimit {
    /// What the limit is, in words, with its threshold.
    pub fn describe(self) -> String {
        match self {
            TheoryLimit::Hover => format!("the reduced spin passed {REDUCED_SPIN_REACH} × the tables' largest: the boomerang hovers, and a smoothed top needs the air to meet it edgewise"),
            TheoryLimit::SlowSpin => format!("the reduced spin fell below the tables' smallest / {REDUCED_SPIN_REACH}: too slow a spin for a fast top (Hess's assumption)"),
            TheoryLimit::AxialFlow => format!("the angle of incidence passed ±{MAX_INCIDENCE_DEG}°: the air runs along the axis, where the smoothed loads are not defined"),
            TheoryLimit::NoPeriodicMotion => "the flight reached a mesh cell of its periodic-motion tables where no periodic motion of the real body was found (past the flip boundary, or where the solve fails): nothing to average the loads over".into(),
        }
    }
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(match self {
            StopReason::Landed => "landed",
            StopReason::TimeLimit => "time limit",
            StopReason::AtRest => "at rest",
            StopReason::AfterLandingLimit => "after-landing time elapsed",
            StopReason::LeftTheory(TheoryLimit::Hover) => "left the theory (hover)",
            StopReason::LeftTheory(TheoryLimit::SlowSpin) => "left the theory (slow spin)",
            StopReason::LeftTheory(TheoryLimit::AxialFlow) => "left the theory (axial flow)",
            StopReason::LeftTheory(TheoryLimit::NoPeriodicMotion) => {
                "left the theory (no periodic motion)"
            }
        })
    }
}

/// Which point of the body ends a flight when it reaches z = 0: the same rule in every
/// model, the lowest point of the body; the smoothed models have no spin phase, so the
/// lowest point of their disk of radius a stands for it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LandingRule {
    /// The lowest point of the body (rigid models).
    #[default]
    BodyLowestPoint,
    /// The lowest point of the disk of radius a about the spin axis (smoothed models).
    DiskRim,
}

impl LandingRule {
    /// For CSV columns.
    pub fn key(self) -> &'static str {
        match self {
            LandingRule::BodyLowestPoint => "body",
            LandingRule::DiskRim => "disk-rim",
        }
    }
}

impl std::fmt::Display for LandingRule {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(match self {
            LandingRule::BodyLowestPoint => "the lowest point of the body reaches z = 0",
            LandingRule::DiskRim => "the lowest point of the disk (radius a) reaches z = 0",
        })
    }
}

/// One output row. Angles in degrees, spin in rev/s at this edge only.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Row {
    pub t_s: f64,
    pub pos_m: [f64; 3],
    pub speed_m_s: f64,
    pub spin_rev_s: f64,
    pub reduced_spin: f64,
    pub alpha_deg: f64,
    pub theta_deg: f64,
    pub phi_deg: f64,
    pub psi_deg: f64,
    pub range_m: f64,
    pub e_rot_j: f64,
    pub e_trans_j: f64,
    pub e_pot_j: f64,
    /// Hess's column 1: RHS evaluations in the last output interval (smoothed models).
    pub rhs_evals: Option<u64>,
    /// Rigid-body extras: body angular velocity, nutation, contact.
    pub rigid: Option<RigidExtras>,
    /// Height of the point the landing rule watches (the body's lowest point; the disk's
    /// for the smoothed models): 0 at the landing row.
    pub lowest_z_m: f64,
}

#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RigidExtras {
    pub omega_body_rad_s: [f64; 3],
    /// Attitude: the rotation from body (principal) axes to the world, as a unit
    /// quaternion [w, x, y, z] (for playback; not a CSV column).
    pub attitude_wxyz: [f64; 4],
    pub nutation_deg: f64,
    pub contact: bool,
}

impl Row {
    pub fn e_total_j(&self) -> f64 {
        self.e_rot_j + self.e_trans_j + self.e_pot_j
    }
}

/// Extremes over every integration step (rows alone sample the motion only at the output
/// interval, which can miss a peak or alias the nutation).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepExtremes {
    pub max_height_m: f64,
    pub max_range_m: f64,
    /// Largest nutation in the air (rigid models).
    pub max_nutation_deg: Option<f64>,
}

impl StepExtremes {
    pub fn see(&mut self, pos_m: &[f64; 3], start_m: &[f64; 3]) {
        self.max_height_m = self.max_height_m.max(pos_m[2]);
        self.max_range_m = self.max_range_m.max(horizontal_distance_m(pos_m, start_m));
    }
    pub fn see_nutation(&mut self, nutation_deg: f64) {
        self.max_nutation_deg = Some(
            self.max_nutation_deg
                .map_or(nutation_deg, |n| n.max(nutation_deg)),
        );
    }
}

#[derive(Debug, Clone)]
pub struct Flight {
    pub model: String,
    pub rows: Vec<Row>,
    pub stop: StopReason,
    pub rhs_evals_total: u64,
    /// Steps cut short where the right-hand side switched (an element's flow reversing in
    /// the reference integrator); each restarts the integrator.
    pub step_cuts: u64,
    pub start_m: [f64; 3],
    /// Ground contact record (Rapier model).
    pub impact: Option<Impact>,
    /// Maxima at every step end; the summary figures combine them with the rows.
    pub step_extremes: StepExtremes,
    /// Which point ended the flight.
    pub landing_rule: LandingRule,
}

/// What happened at and after the first ground contact (Rapier model).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Impact {
    /// Interpolated within the step from the lowest point of the body.
    pub first_contact_t_s: Option<f64>,
    pub first_contact_point_m: Option<[f64; 3]>,
    /// Centre of mass at the first contact.
    pub first_contact_cm_m: Option<[f64; 3]>,
    /// Separate contacts (bounces count again).
    pub contacts: u32,
    /// Deepest any point of the body went below z = 0.
    pub max_penetration_m: f64,
    pub rest_t_s: Option<f64>,
    pub rest_position_m: Option<[f64; 3]>,
    /// Largest kinetic-energy change of one contact impulse (J; ≤ 0: impacts only
    /// dissipate). With Rapier's native gyroscopic step only the translational part.
    pub max_energy_gain_in_contact_j: f64,
    /// Potential energy added by Rapier pushing penetrations out (moving the body without
    /// a velocity), summed over the flight (J).
    pub position_correction_j: f64,
    /// Physics steps taken.
    pub steps: u64,
}

/// Columns of [`Flight::catch_fields`]: the closest pass to the thrower after the farthest
/// point and its height, and the first contact (time, c.m., distance from the thrower).
/// Within arm's reach counts as a catch: a returning flight passes the thrower closer than
/// this (m) after its farthest point.
pub const CATCH_RADIUS_M: f64 = 1.0;

pub const CATCH_COLUMNS: &str = "closest_return_m,closest_return_height_m,first_contact_t_s,first_contact_x_m,first_contact_y_m,first_contact_distance_m";

/// One column of the flight CSV: its header (with unit) and values; `integer` columns
/// (counts, flags) are written without a fraction.
#[derive(Debug, Clone)]
pub struct Column {
    pub name: &'static str,
    pub integer: bool,
    pub values: Vec<f64>,
}

pub const CSV_COLUMNS: &str = "t_s,x_m,y_m,z_m,speed_m_s,spin_rev_s,reduced_spin,alpha_deg,theta_deg,phi_deg,psi_deg,range_m,e_rot_j,e_trans_j,e_pot_j,e_total_j";

impl Flight {
    pub fn landing(&self) -> &Row {
        self.rows.last().expect("a flight has rows")
    }
    /// Over every output row and every step end.
    pub fn max_range_m(&self) -> f64 {
        self.rows
            .iter()
            .map(|r| r.range_m)
            .fold(self.step_extremes.max_range_m, f64::max)
    }
    /// Over every output row and every step end.
    pub fn max_height_m(&self) -> f64 {
        self.rows
            .iter()
            .map(|r| r.pos_m[2])
            .fold(self.step_extremes.max_height_m, f64::max)
    }
    /// Horizontal distance of the last point from the launch point.
    pub fn distance_from_thrower_m(&self) -> f64 {
        self.horizontal_distance_m(&self.landing().pos_m)
    }

    /// Horizontal distance of a point from the launch point.
    pub fn horizontal_distance_m(&self, p: &[f64; 3]) -> f64 {
        horizontal_distance_m(p, &self.start_m)
    }

    /// Where and when the flight met the ground: Rapier's first contact if it has one, else
    /// the last row (the landing of the models that stop there).
    /// Where the flight first met the ground (time, c.m.), `None` when it ran out of time
    /// in the air.
    pub fn first_contact(&self) -> Option<(f64, [f64; 3])> {
        let on_ground = matches!(
            self.stop,
            StopReason::Landed | StopReason::AtRest | StopReason::AfterLandingLimit
        );
        (on_ground || self.impact.is_some()).then(|| self.touchdown())
    }

    pub fn touchdown(&self) -> (f64, [f64; 3]) {
        match self
            .impact
            .as_ref()
            .and_then(|i| i.first_contact_t_s.zip(i.first_contact_cm_m))
        {
            Some((t, p)) => (t, p),
            None => (self.landing().t_s, self.landing().pos_m),
        }
    }

    /// The rows up to the touchdown and the first row at or after it (Rapier goes on
    /// rolling on the ground after it; its first contact falls inside a step).
    pub fn airborne(&self) -> &[Row] {
        let t = self.touchdown().0;
        let n = self.rows.iter().take_while(|r| r.t_s < t).count() + 1;
        &self.rows[..n.min(self.rows.len())]
    }

    /// The largest nutation in the air (rigid models; `None` for the smoothed ones).
    /// Over the airborne rows and every airborne step end.
    pub fn max_nutation_deg(&self) -> Option<f64> {
        self.airborne()
            .iter()
            .filter_map(|r| r.rigid.map(|x| x.nutation_deg))
            .chain(self.step_extremes.max_nutation_deg)
            .reduce(f64::max)
    }

    /// Peak nutation over the first `t_obs` s and its growth rate ln(peak in the last 30 % /
    /// peak in the first 10 %) / (0.8 t_obs) (rigid models; zeros for the smoothed ones).
    pub fn nutation_growth(&self, t_obs: f64) -> (f64, f64) {
        let nut: Vec<(f64, f64)> = self
            .rows
            .iter()
            .filter_map(|r| r.rigid.map(|x| (r.t_s, x.nutation_deg)))
            .collect();
        let max_in = |a: f64, b: f64| {
            nut.iter()
                .filter(|x| x.0 >= a && x.0 <= b)
                .map(|x| x.1)
                .fold(0.0, f64::max)
        };
        let early = max_in(0.0, 0.1 * t_obs).max(1e-6);
        let late = max_in(0.7 * t_obs, t_obs).max(1e-6);
        let peak = nut.iter().map(|x| x.1).fold(0.0, f64::max);
        (peak, (late / early).ln() / (0.8 * t_obs))
    }

    /// The smallest θ (disk inclination, Hess's Euler angle) in the air: how far it lay over.
    pub fn min_theta_deg(&self) -> f64 {
        self.airborne()
            .iter()
            .map(|r| r.theta_deg)
            .fold(f64::INFINITY, f64::min)
    }

    /// The closest horizontal approach to the thrower after the farthest point of the
    /// flight: (time s, distance m, height m). Where a thrower would catch a returning
    /// boomerang.
    pub fn closest_return(&self) -> (f64, f64, f64) {
        let rows = self.airborne();
        let d: Vec<f64> = rows
            .iter()
            .map(|r| self.horizontal_distance_m(&r.pos_m))
            .collect();
        let far = d
            .iter()
            .enumerate()
            .fold(0, |best, (i, x)| if *x > d[best] { i } else { best });
        let (i, _) = d[far..]
            .iter()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |b, (i, x)| if *x < b.1 { (i, *x) } else { b },
            );
        let r = &rows[far + i];
        (r.t_s, d[far + i], r.pos_m[2])
    }

    /// The catch and first-contact figures as CSV fields (the columns of
    /// [`CATCH_COLUMNS`]); empty where there is no contact.
    pub fn catch_fields(&self) -> String {
        let (_, d, z) = self.closest_return();
        let contact = self.first_contact().map_or(",,,".to_string(), |(t, p)| {
            format!(
                "{t:.9e},{:.9e},{:.9e},{:.9e}",
                p[0],
                p[1],
                self.horizontal_distance_m(&p)
            )
        });
        format!("{d:.9e},{z:.9e},{contact}")
    }

    /// The flight CSV's columns in its order, each named with its unit: the one source of
    /// `write_csv` and of the Python bindings' arrays. `rhs_evals` (smoothed models) and
    /// the rigid columns appear only when the flight has them.
    pub fn columns(&self) -> Vec<Column> {
        let col = |name: &'static str, integer: bool, f: &dyn Fn(&Row) -> f64| Column {
            name,
            integer,
            values: self.rows.iter().map(f).collect(),
        };
        let mut out: Vec<Column> = vec![
            col("t_s", false, &|r| r.t_s),
            col("x_m", false, &|r| r.pos_m[0]),
            col("y_m", false, &|r| r.pos_m[1]),
            col("z_m", false, &|r| r.pos_m[2]),
            col("speed_m_s", false, &|r| r.speed_m_s),
            col("spin_rev_s", false, &|r| r.spin_rev_s),
            col("reduced_spin", false, &|r| r.reduced_spin),
            col("alpha_deg", false, &|r| r.alpha_deg),
            col("theta_deg", false, &|r| r.theta_deg),
            col("phi_deg", false, &|r| r.phi_deg),
            col("psi_deg", false, &|r| r.psi_deg),
            col("range_m", false, &|r| r.range_m),
            col("e_rot_j", false, &|r| r.e_rot_j),
            col("e_trans_j", false, &|r| r.e_trans_j),
            col("e_pot_j", false, &|r| r.e_pot_j),
            col("e_total_j", false, &|r| r.e_total_j()),
        ];
        if self.rows.iter().any(|r| r.rhs_evals.is_some()) {
            out.push(col("rhs_evals", true, &|r| r.rhs_evals.unwrap_or(0) as f64));
        }
        if self.rows.iter().any(|r| r.rigid.is_some()) {
            let rigid = |r: &Row| r.rigid.unwrap_or_default();
            out.push(col("omega1_rad_s", false, &|r| {
                rigid(r).omega_body_rad_s[0]
            }));
            out.push(col("omega2_rad_s", false, &|r| {
                rigid(r).omega_body_rad_s[1]
            }));
            out.push(col("omega3_rad_s", false, &|r| {
                rigid(r).omega_body_rad_s[2]
            }));
            out.push(col("nutation_deg", false, &|r| rigid(r).nutation_deg));
            out.push(col("contact", true, &|r| rigid(r).contact as u8 as f64));
        }
        out.push(col("lowest_point_z_m", false, &|r| r.lowest_z_m));
        out
    }

    /// CSV with units in every header; 12 significant digits (integers as integers).
    pub fn write_csv(&self, w: impl Write) -> std::io::Result<()> {
        let mut w = std::io::BufWriter::new(w);
        let columns = self.columns();
        let names: Vec<&str> = columns.iter().map(|c| c.name).collect();
        writeln!(w, "{}", names.join(","))?;
        for k in 0..self.rows.len() {
            for (i, c) in columns.iter().enumerate() {
                let sep = if i == 0 { "" } else { "," };
                if c.integer {
                    write!(w, "{sep}{}", c.values[k] as u64)?;
                } else {
                    write!(w, "{sep}{:.12e}", c.values[k])?;
                }
            }
            writeln!(w)?;
        }
        w.flush()
    }

    pub fn summary(&self) -> String {
        let l = self.landing();
        // Say what the last row is: a landing, the body at rest, or where the time ran out.
        let (time_label, point_label) = match (self.stop, &self.impact) {
            (StopReason::Landed, None) => ("flight time", "landing point"),
            (StopReason::Landed, Some(_)) => ("flight time", "first contact (c.m.)"),
            (StopReason::AtRest, _) => ("time simulated", "rest point (c.m.)"),
            (StopReason::AfterLandingLimit, _) => ("time simulated", "c.m. at the end, moving"),
            (StopReason::TimeLimit, _) => ("time limit reached", "c.m. at the time limit"),
            (StopReason::LeftTheory(_), _) => ("theory ended at", "c.m. where it ended"),
        };
        // What a thrower wants first: how close it came back, and how high.
        let (t_back, d_back, z_back) = self.closest_return();
        let mut out = format!(
            "closest return          {d_back:.3} m from the thrower at {z_back:.3} m height, t = {t_back:.3} s (after the farthest point)\n"
        );
        if d_back > CATCH_RADIUS_M {
            out += &format!(
                "                        not back within arm's reach ({} m): a return search from this launch finds one that comes back\n",
                CATCH_RADIUS_M
            );
        }
        if let Some((t, p)) = self.first_contact() {
            out += &format!(
                "first contact (c.m.)    {t:.4} s at ({:.3}, {:.3}, {:.3}) m, {:.3} m from the thrower\n",
                p[0],
                p[1],
                p[2],
                self.horizontal_distance_m(&p)
            );
        }
        out += &format!(
            "model                   {}\n{time_label:<24}{:.3} s\n{point_label:<24}({:.3}, {:.3}, {:.3}) m\ndistance from thrower   {:.3} m\nmaximum range           {:.3} m\nmaximum height          {:.3} m\nstopped because         {}\nlanding rule            {}\nequation evaluations    {}\n",
            self.model, l.t_s, l.pos_m[0], l.pos_m[1], l.pos_m[2], self.distance_from_thrower_m(), self.max_range_m(), self.max_height_m(), self.stop, self.landing_rule, self.rhs_evals_total
        );
        if let StopReason::LeftTheory(limit) = self.stop {
            out += &format!(
                "                        {} (the last row is the last state inside it; no landing)
",
                limit.describe()
            );
            if let (TheoryLimit::NoPeriodicMotion, Some(r)) = (limit, self.rows.last()) {
                out += &format!(
                    "                        there: Ω = {:.3}, α = {:.2}°\n",
                    r.reduced_spin, r.alpha_deg
                );
            }
        }
        if let Some(i) = &self.impact {
            let contact = match (i.first_contact_t_s, i.first_contact_point_m) {
                (Some(t), Some(p)) => {
                    format!("{t:.4} s at ({:.3}, {:.3}, {:.3}) m", p[0], p[1], p[2])
                }
                _ => "none (no contact with the ground)".into(),
            };
            let rest = match (i.rest_t_s, i.rest_position_m) {
                (Some(t), Some(p)) => {
                    format!("{t:.4} s at ({:.3}, {:.3}, {:.3}) m", p[0], p[1], p[2])
                }
                _ if i.first_contact_t_s.is_some() => {
                    "not yet (still moving when the run ended)".into()
                }
                _ => "— (never landed)".into(),
            };
            out += &format!(
                "first contact           {contact}\nseparate contacts       {}\nmax penetration         {:.3} mm\npush-out energy         {:.3e} J\nat rest                 {rest}\nphysics steps           {}\n",
                i.contacts,
                1e3 * i.max_penetration_m,
                i.position_correction_j,
                i.steps
            );
        }
        out
    }
}

/// When the step loops write output rows: every `dt` from the start. Dense-output models
/// write at the exact times (the n-th row after the first at n·dt, not accumulated);
/// fixed-step models at the first step end within half a step of each time.
#[derive(Debug, Clone, Copy)]
pub struct OutputClock {
    dt_s: f64,
    next_s: f64,
}

impl OutputClock {
    pub fn new(dt_s: f64) -> Self {
        OutputClock { dt_s, next_s: dt_s }
    }

    /// Appends `make(t, last row)` to `rows` for each output time t ≤ `t1` (a step's end)
    /// before `t_stop` (a landing inside the step), `rows` holding every row so far.
    pub fn dense_rows(
        &mut self,
        t1: f64,
        t_stop: f64,
        rows: &mut Vec<Row>,
        mut make: impl FnMut(f64, Option<&Row>) -> Row,
    ) {
        while self.next_s <= t1 + 1e-12 && self.next_s < t_stop {
            let r = make(self.next_s, rows.last());
            rows.push(r);
            self.next_s = (rows.len() as f64) * self.dt_s;
        }
    }

    /// Whether the fixed step of length `h` ending at `t1` is due for a row (and if so,
    /// on to the next output time after it).
    pub fn step_due(&mut self, t1: f64, h: f64) -> bool {
        if t1 + 0.5 * h < self.next_s {
            return false;
        }
        while self.next_s <= t1 + 0.5 * h {
            self.next_s += self.dt_s;
        }
        true
    }
}

/// Horizontal (x, y) distance between two points.
pub fn horizontal_distance_m(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Unwrap an angle (degrees) to be continuous with the previous value.
pub fn unwrap_deg(prev: Option<f64>, a: f64) -> f64 {
    match prev {
        None => a,
        Some(p) => a + 360.0 * ((p - a) / 360.0).round(),
    }
}
