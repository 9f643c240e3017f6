//! Real section data: polar files (XFOIL's polar save file, or CSV), extended to ±180° by
//! Viterna–Corrigan as AirfoilPrep does, interpolated C² in α (a cubic spline on a 0.25°
//! grid) and by a monotone cubic in ln Re between the files. Parsing and building are
//! pure (text in, tables out); `compile` reads the files.

use super::section_grid::{hermite_basis, GridPolar, GRID_STEP_DEG};
use super::section_lookup::SectionLookup;
use std::f64::consts::PI;

/// Data must span at least this many degrees of α (a narrower file cannot anchor the
/// extension: Viterna's model takes the slope and level at the data's last point).
pub const MIN_SPAN_DEG: f64 = 10.0;

/// One polar as read: angles in degrees, strictly increasing after sorting.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarData {
    pub alpha_deg: Vec<f64>,
    pub cl: Vec<f64>,
    pub cd: Vec<f64>,
    /// Pitching moment about the quarter chord (zero when the file has none).
    pub cm: Vec<f64>,
    /// Whether the file gives C_m.
    pub has_cm: bool,
    /// Reynolds number the file states (XFOIL's header), if any.
    pub reynolds: Option<f64>,
}

/// A problem in a polar file: the line (1-based; 0 for the file as a whole) and what was
/// expected there.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarFileError {
    pub line: usize,
    pub expected: String,
    pub got: String,
}

fn bad(line: usize, expected: &str, got: impl Into<String>) -> PolarFileError {
    PolarFileError {
        line,
        expected: expected.into(),
        got: got.into(),
    }
}

/// XFOIL's polar accumulation file (PACC): a header, a column line naming `alpha CL CD
/// CDp CM …`, a line of dashes, then one row per converged point in the order XFOIL ran
/// them. The Reynolds number is read from the header (`Re = 0.100 e 6`).
pub fn parse_xfoil(text: &str) -> Result<PolarData, PolarFileError> {
    let lines: Vec<&str> = text.lines().collect();
    let mut reynolds = None;
    let mut columns: Option<(usize, Vec<String>)> = None;
    for (k, l) in lines.iter().enumerate() {
        if let Some(i) = l.find("Re =") {
            // "Re =     0.100 e 6": mantissa, then an optional "e N".
            let rest: Vec<&str> = l[i + 4..].split_whitespace().collect();
            let mantissa = rest.first().and_then(|s| s.parse::<f64>().ok());
            let exponent = match (rest.get(1), rest.get(2)) {
                (Some(&"e"), Some(n)) => n.parse::<i32>().ok(),
                _ => Some(0),
            };
            match (mantissa, exponent) {
                (Some(m), Some(e)) => reynolds = Some(m * 10f64.powi(e)),
                _ => {
                    return Err(bad(
                        k + 1,
                        "a Reynolds number such as \"Re = 0.100 e 6\"",
                        l.trim(),
                    ))
                }
            }
        }
        let words: Vec<String> = l.split_whitespace().map(|w| w.to_lowercase()).collect();
        if words.first().map(String::as_str) == Some("alpha") && words.iter().any(|w| w == "cl") {
            columns = Some((k, words));
            break;
        }
    }
    let Some((header_line, names)) = columns else {
        return Err(bad(
            0,
            "XFOIL's column line \"alpha CL CD CDp CM …\"",
            "none",
        ));
    };
    let col = |name: &str| names.iter().position(|w| w == name);
    let (Some(ia), Some(il), Some(id)) = (col("alpha"), col("cl"), col("cd")) else {
        return Err(bad(
            header_line + 1,
            "columns alpha, CL and CD",
            lines[header_line].trim(),
        ));
    };
    let im = col("cm");
    let mut rows = Vec::new();
    for (k, l) in lines.iter().enumerate().skip(header_line + 1) {
        let t = l.trim();
        if t.is_empty() || t.chars().all(|c| c == '-' || c == ' ') {
            continue;
        }
        let cells: Vec<&str> = t.split_whitespace().collect();
        let get = |i: usize, what: &str| -> Result<f64, PolarFileError> {
            let s = cells
                .get(i)
                .ok_or_else(|| bad(k + 1, &format!("a number in column {what}"), t))?;
            s.parse::<f64>()
                .map_err(|_| bad(k + 1, &format!("a number in column {what}"), *s))
        };
        rows.push((
            k + 1,
            get(ia, "alpha")?,
            get(il, "CL")?,
            get(id, "CD")?,
            match im {
                Some(i) => get(i, "CM")?,
                None => 0.0,
            },
        ));
    }
    finish(rows, reynolds, im.is_some())
}

/// CSV with a header `alpha_deg,cl,cd` and optionally `cm` (any order, other columns
/// ignored).
pub fn parse_csv(text: &str) -> Result<PolarData, PolarFileError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((h, header)) = lines.next() else {
        return Err(bad(0, "a header alpha_deg,cl,cd[,cm]", "an empty file"));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = |n: &str| names.iter().position(|w| *w == n);
    let (Some(ia), Some(il), Some(id)) = (col("alpha_deg"), col("cl"), col("cd")) else {
        return Err(bad(
            h + 1,
            "a header naming alpha_deg, cl and cd (cm optional)",
            header,
        ));
    };
    let im = col("cm");
    let mut rows = Vec::new();
    for (k, l) in lines {
        let cells: Vec<&str> = l.split(',').map(str::trim).collect();
        let get = |i: usize, what: &str| -> Result<f64, PolarFileError> {
            let s = cells
                .get(i)
                .ok_or_else(|| bad(k + 1, &format!("a number in column {what}"), l))?;
            s.parse::<f64>()
                .map_err(|_| bad(k + 1, &format!("a number in column {what}"), *s))
        };
        rows.push((
            k + 1,
            get(ia, "alpha_deg")?,
            get(il, "cl")?,
            get(id, "cd")?,
            match im {
                Some(i) => get(i, "cm")?,
                None => 0.0,
            },
        ));
    }
    finish(rows, None, im.is_some())
}

/// Checks and sorts the rows (line, α, CL, CD, CM).
fn finish(
    mut rows: Vec<(usize, f64, f64, f64, f64)>,
    reynolds: Option<f64>,
    has_cm: bool,
) -> Result<PolarData, PolarFileError> {
    for r in &rows {
        for (v, what) in [(r.1, "alpha"), (r.2, "CL"), (r.3, "CD"), (r.4, "CM")] {
            if !v.is_finite() {
                return Err(bad(r.0, &format!("a finite {what}"), v.to_string()));
            }
        }
        if r.3 < 0.0 {
            return Err(bad(r.0, "a drag coefficient ≥ 0", r.3.to_string()));
        }
        if !(-180.0..=180.0).contains(&r.1) {
            return Err(bad(r.0, "an angle from −180 to 180°", r.1.to_string()));
        }
    }
    rows.sort_by(|a, b| a.1.total_cmp(&b.1));
    for w in rows.windows(2) {
        // Angles closer than a micro-degree are the same angle (5e-324 beside 0 was taken
        // as two, and the interpolant divides by their distance).
        if (w[1].1 - w[0].1).abs() < 1e-6 {
            return Err(bad(
                w[1].0.max(w[0].0),
                &format!(
                    "each angle once (α = {}° also on line {})",
                    w[0].1,
                    w[0].0.min(w[1].0)
                ),
                "a duplicate",
            ));
        }
    }
    let span = rows.last().map(|r| r.1).unwrap_or(0.0) - rows.first().map(|r| r.1).unwrap_or(0.0);
    if rows.len() < 3 || span < MIN_SPAN_DEG {
        return Err(bad(
            0,
            &format!("data spanning at least {MIN_SPAN_DEG}° of α in 3 or more points"),
            format!("{} points over {span}°", rows.len()),
        ));
    }
    if let Some(re) = reynolds {
        if !(re > 0.0 && re.is_finite()) {
            return Err(bad(0, "a Reynolds number > 0", re.to_string()));
        }
    }
    Ok(PolarData {
        alpha_deg: rows.iter().map(|r| r.1).collect(),
        cl: rows.iter().map(|r| r.2).collect(),
        cd: rows.iter().map(|r| r.3).collect(),
        cm: rows.iter().map(|r| r.4).collect(),
        has_cm,
        reynolds,
    })
}

/// Viterna–Corrigan's post-stall model anchored at (α_s, CL_s, CD_s) with CD,max:
/// CL = CDmax/2 sin 2α + A cos²α / sin α, CD = CDmax sin²α + B cos α.
struct Viterna {
    cd_max: f64,
    a: f64,
    b: f64,
}

impl Viterna {
    fn anchored(alpha_s: f64, cl_s: f64, cd_s: f64, cd_max: f64) -> Self {
        let (s, c) = alpha_s.sin_cos();
        Viterna {
            cd_max,
            a: (cl_s - cd_max * s * c) * s / (c * c),
            b: (cd_s - cd_max * s * s) / c,
        }
    }
    fn at(&self, alpha: f64) -> (f64, f64) {
        let alpha = alpha.max(1e-4);
        let (s, c) = alpha.sin_cos();
        (
            self.cd_max / 2.0 * (2.0 * alpha).sin() + self.a * c * c / s,
            self.cd_max * s * s + self.b * c,
        )
    }
}

/// AirfoilPrep's lift scaling on the far side (90°…180° − α_high and mirrored).
const CL_ADJ: f64 = 0.7;
/// The floor on drag after the extension (AirfoilPrep's `cdmin`).
const CD_FLOOR: f64 = 0.001;
/// Width beyond the data over which the extension's C_m is blended into the data's.
pub const BLEND_DEG: f64 = 5.0;

/// The polar over −180…180° (degrees, CL, CD, CM at the nodes): the data, and outside it
/// AirfoilPrep's extension (Viterna–Corrigan to ±90°, the far side at 0.7 × the mirrored
/// lift, linear to zero lift at ±180°; C_m from its centre-of-pressure model). Data that
/// reach past ±90° must cover the whole circle and are taken as they are.
/// Data that Viterna–Corrigan can extend: inside (−90°, 90°) and on both sides of 0°.
fn extendable(lo: f64, hi: f64) -> Result<(), PolarFileError> {
    if hi >= 90.0 || lo <= -90.0 {
        return Err(bad(
            0,
            "data inside (−90°, 90°) to be extended, or data over the whole circle −180…180°",
            format!("{lo}° … {hi}°"),
        ));
    }
    // Viterna–Corrigan starts from the data's last attached-flow points on either side.
    if !(lo < 0.0 && hi > 0.0) {
        return Err(bad(
            0,
            "data on both sides of α = 0° (the attached flow the extension starts from), or over the whole circle",
            format!("{lo}° … {hi}°"),
        ));
    }
    Ok(())
}

/// AirfoilPrep's C_m outside the data at α (rad) with C_L, C_D there: its centre-of-pressure
/// model (`cm0`, `cm_coef`), and its table near ±180°. None without C_m in the data (the
/// load point carries reversal then).
fn airfoilprep_cm(has_cm: bool, cm0: f64, cm_coef: f64, a: f64, cl: f64, cd: f64) -> f64 {
    if !has_cm {
        return 0.0;
    }
    let deg = a.to_degrees();
    if deg.abs() >= 165.0 {
        // AirfoilPrep's table near ±180°, interpolated; the negative side: −165 → 0.35,
        // −170 → 0.4, −175 → 0.2.
        let table = if deg < 0.0 {
            [(165.0, 0.35), (170.0, 0.4), (175.0, 0.2), (180.0, 0.0)]
        } else {
            [(165.0, -0.4), (170.0, -0.5), (175.0, -0.25), (180.0, 0.0)]
        };
        let x = deg.abs();
        let mut v = 0.0;
        for w in table.windows(2) {
            if x >= w[0].0 && x <= w[1].0 {
                v = w[0].1 + (x - w[0].0) / (w[1].0 - w[0].0) * (w[1].1 - w[0].1);
            }
        }
        v
    } else if a > 0.0 {
        let x = cm_coef * (a - PI / 2.0).tan() + 0.25;
        cm0 - x * (cl * a.cos() + cd * a.sin())
    } else {
        let x = cm_coef * (-a - PI / 2.0).tan() + 0.25;
        -(cm0 - x * (-cl * (-a).cos() + cd * (-a).sin()))
    }
}

/// The data's rows (α°, C_L, C_D, C_M), over the whole circle as they are.
fn whole_circle(d: &PolarData) -> Result<Vec<[f64; 4]>, PolarFileError> {
    let n = d.alpha_deg.len();
    let row = |k: usize| [d.alpha_deg[k], d.cl[k], d.cd[k], d.cm[k]];
    // −180° and 180° are the same flow: data over the whole circle must agree there
    // (a 3-point polar that jumped cost the reference integrator 18 s of chattering).
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1.0);
    let (first, last) = (row(0), row(n - 1));
    if !(1..4).all(|k| same(first[k], last[k])) {
        return Err(bad(
            0,
            "the same C_L, C_D and C_M at −180° and 180° (the same flow, from behind)",
            format!(
                "C_L {} and {}, C_D {} and {}, C_M {} and {}",
                first[1], last[1], first[2], last[2], first[3], last[3]
            ),
        ));
    }
    Ok((0..n).map(row).collect())
}

pub fn extend(d: &PolarData, cd_max_given: f64) -> Result<Vec<[f64; 4]>, PolarFileError> {
    let n = d.alpha_deg.len();
    let (lo, hi) = (d.alpha_deg[0], d.alpha_deg[n - 1]);
    let row = |k: usize| [d.alpha_deg[k], d.cl[k], d.cd[k], d.cm[k]];
    if lo <= -180.0 + 1e-9 && hi >= 180.0 - 1e-9 {
        return whole_circle(d);
    }
    extendable(lo, hi)?;
    let cd_max = cd_max_given.max(d.cd.iter().copied().fold(0.0, f64::max));
    let (a_hi, cl_hi, cd_hi, cm_hi) = (hi.to_radians(), d.cl[n - 1], d.cd[n - 1], d.cm[n - 1]);
    let (a_lo, cl_lo, cd_lo) = (lo.to_radians(), d.cl[0], d.cd[0]);
    let v = Viterna::anchored(a_hi, cl_hi, cd_hi, cd_max);
    // (α rad, CL, CD), outside the data. Samples about every degree (AirfoilPrep takes 15
    // per region; the formulas are smooth, so more samples only follow them better).
    let mut pts: Vec<(f64, f64, f64)> = Vec::new();
    let span = |a: f64, b: f64, _: usize| {
        let n = ((b - a).abs().to_degrees().ceil() as usize + 1).max(15);
        (1..n).map(move |k| a + (b - a) * k as f64 / (n - 1) as f64)
    };
    const N: usize = 15;
    // α_high … 90°
    for a in span(a_hi, PI / 2.0, N) {
        let (cl, cd) = v.at(a);
        pts.push((a, cl, cd));
    }
    // 90° … 180° − α_high: the mirrored lift, scaled
    for a in span(PI / 2.0, PI - a_hi, N) {
        let (cl, cd) = v.at(PI - a);
        pts.push((a, -CL_ADJ * cl, cd));
    }
    // 180° − α_high … 180°: lift linear to zero
    for a in span(PI - a_hi, PI, N) {
        let (_, cd) = v.at(PI - a);
        pts.push((a, (a - PI) / a_hi * cl_hi * CL_ADJ, cd));
    }
    let mut neg: Vec<(f64, f64, f64)> = Vec::new();
    // −180° … −180° + α_high: linear lift from zero
    for k in 0..N {
        let a = -PI + a_hi * k as f64 / (N - 1) as f64;
        let (_, cd) = v.at(a + PI);
        neg.push((a, (a + PI) / a_hi * cl_hi * CL_ADJ, cd));
    }
    // −180° + α_high … −90°
    for a in span(-PI + a_hi, -PI / 2.0, N) {
        let (cl, cd) = v.at(a + PI);
        neg.push((a, CL_ADJ * cl, cd));
    }
    // −90° … −α_high (or α_low when the data reach further down)
    let a5_max = if a_lo <= -a_hi { a_lo } else { -a_hi };
    for a in span(-PI / 2.0, a5_max, N) {
        let (cl, cd) = v.at(-a);
        neg.push((a, -CL_ADJ * cl, cd));
    }
    // −α_high … α_low: linear between the mirrored stall and the data's first point
    if a_lo > -a_hi {
        for a in span(-a_hi, a_lo, N) {
            if a >= a_lo - 1e-12 {
                break;
            }
            let cl = -cl_hi * CL_ADJ + (a + a_hi) / (a_lo + a_hi) * (cl_lo + cl_hi * CL_ADJ);
            let cd = cd_lo + (a - a_lo) / (-a_hi - a_lo) * (cd_hi - cd_lo);
            neg.push((a, cl, cd));
        }
    }
    neg.retain(|p| p.0 < a_lo - 1e-9);
    // C_m outside the data: AirfoilPrep's centre-of-pressure model.
    let cm0 = zero_lift_cm(d);
    let cm_coef = {
        let xm = (-cm_hi + cm0) / (cl_hi * a_hi.cos() + cd_hi * a_hi.sin());
        (xm - 0.25) / (a_hi - PI / 2.0).tan()
    };
    let cm_at = |a: f64, cl: f64, cd: f64| airfoilprep_cm(d.has_cm, cm0, cm_coef, a, cl, cd);
    // The blend: AirfoilPrep's C_m model does not meet the data at their edges (C_L and
    // C_D do, by construction); its offset there fades out over BLEND_DEG.
    let (off_lo, off_hi) = (
        d.cm[0] - cm_at(a_lo, cl_lo, cd_lo),
        cm_hi - cm_at(a_hi, cl_hi, cd_hi),
    );
    let fade = |from_edge_deg: f64| {
        let t = (from_edge_deg / BLEND_DEG).clamp(0.0, 1.0);
        1.0 - t * t * (3.0 - 2.0 * t)
    };
    let sample = |&(a, cl, cd): &(f64, f64, f64), offset: f64, edge: f64| {
        let deg = a.to_degrees();
        let cm = cm_at(a, cl, cd) + offset * fade((deg - edge).abs());
        [deg, cl, cd.max(CD_FLOOR), cm]
    };
    let mut out: Vec<[f64; 4]> = neg.iter().map(|p| sample(p, off_lo, lo)).collect();
    out.extend((0..n).map(row));
    out.extend(pts.iter().map(|p| sample(p, off_hi, hi)));
    Ok(out)
}

/// C_m at zero lift, from the data (AirfoilPrep's cm0).
fn zero_lift_cm(d: &PolarData) -> f64 {
    for k in 0..d.cl.len() - 1 {
        if d.alpha_deg[k].abs() < 20.0 && d.cl[k] <= 0.0 && d.cl[k + 1] >= 0.0 {
            let p = -d.cl[k] / (d.cl[k + 1] - d.cl[k]);
            return d.cm[k] + p * (d.cm[k + 1] - d.cm[k]);
        }
    }
    let p = -d.cl[0] / (d.cl[1] - d.cl[0]);
    d.cm[0] + p * (d.cm[1] - d.cm[0])
}

/// A section from polar files: one grid polar per Reynolds number (increasing),
/// interpolated in ln Re between them and held beyond the first and last.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionPolar {
    /// Private with the polars: the lookup is laid out from them once.
    reynolds: Vec<f64>,
    polars: Vec<GridPolar>,
    /// The files give C_m (then the load stays at the quarter chord in reversed flow).
    pub has_cm: bool,
    lookup: SectionLookup,
    /// Where the interpolation in ln Re has a kink in α (`limiter_kinks`), sorted.
    kinks_rad: Vec<f64>,
}

impl SectionPolar {
    /// `reynolds` increasing, one polar each.
    pub fn new(reynolds: Vec<f64>, polars: Vec<GridPolar>, has_cm: bool) -> Self {
        SectionPolar {
            lookup: SectionLookup::new(&reynolds, &polars),
            kinks_rad: limiter_kinks(&polars),
            reynolds,
            polars,
            has_cm,
        }
    }

    /// The angles of attack (radians, in ±π) where the coefficients have a kink in α at
    /// some Reynolds number between the files: Fritsch–Butland's slope at an inner file is
    /// zero where its two secants differ in sign, so it leaves zero with a nonzero
    /// derivative in α where a secant crosses zero (two files' curves cross). Between these
    /// the coefficients are C² in α (the grid's spline) and C¹ in ln Re.
    pub fn kink_angles(&self) -> &[f64] {
        &self.kinks_rad
    }

    /// The files' Reynolds numbers, increasing.
    pub fn reynolds(&self) -> &[f64] {
        &self.reynolds
    }

    /// The files' polars on the grid, one per Reynolds number.
    pub fn polars(&self) -> &[GridPolar] {
        &self.polars
    }

    /// (CL, CD, CM) at α and the element's Reynolds number: a monotone cubic in ln Re
    /// through the files' polars (C¹, flat at the first and last file and held beyond
    /// them), so that an element's coefficients have no kink where its Re crosses a file's.
    /// The definition is `reference_at` in the tests; this is its fast layout.
    #[inline]
    pub fn at(&self, alpha_rad: f64, reynolds: f64) -> (f64, f64, f64) {
        let [cl, cd, cm, _] = self.lookup.at(alpha_rad, reynolds).to_array();
        (cl, cd, cm)
    }
}

/// [`SectionPolar::kink_angles`]: for each inner file and coefficient, the zeros of the
/// secants to its neighbours, each the difference of two files' cubics on every grid cell
/// (found on the cell's monotone pieces).
fn limiter_kinks(polars: &[GridPolar]) -> Vec<f64> {
    let mut kinks = Vec::new();
    for i in 1..polars.len().saturating_sub(1) {
        for (a, b) in [(&polars[i - 1], &polars[i]), (&polars[i], &polars[i + 1])] {
            for c in 0..3 {
                secant_zeros(a, b, c, &mut kinks);
            }
        }
    }
    kinks.sort_by(f64::total_cmp);
    kinks.dedup_by(|x, y| (*x - *y).abs() < 1e-12);
    kinks
}

/// Below this slope (per radian) of a secant's zero its kink is not cut: the jump in the
/// coefficient's slope it makes is of that order, and round-off's sign changes are far
/// below it.
const KINK_SLOPE_PER_RAD: f64 = 1e-4;

/// The zeros (radians) of coefficient `c` of `b` minus `a`, a cubic Hermite on each cell
/// of the grid, where it changes sign.
fn secant_zeros(a: &GridPolar, b: &GridPolar, c: usize, out: &mut Vec<f64>) {
    let h = GRID_STEP_DEG.to_radians();
    let n = a.nodes.len();
    let diff = |k: usize| {
        let (x, y) = (&a.nodes[k], &b.nodes[k]);
        (y[2 * c] - x[2 * c], (y[2 * c + 1] - x[2 * c + 1]) * h)
    };
    for k in 0..n - 1 {
        let ((y0, m0), (y1, m1)) = (diff(k), diff(k + 1));
        let g = |t: f64| {
            let [h00, h10, h01, h11] = hermite_basis(t);
            h00 * y0 + h10 * m0 + h01 * y1 + h11 * m1
        };
        // g' = qa t² + qb t + qc: its zeros in (0, 1) split the cell into monotone pieces.
        let (qa, qb, qc) = (
            6.0 * y0 + 3.0 * m0 - 6.0 * y1 + 3.0 * m1,
            -6.0 * y0 - 4.0 * m0 + 6.0 * y1 - 2.0 * m1,
            m0,
        );
        let mut ends = vec![0.0, 1.0];
        let disc = qb * qb - 4.0 * qa * qc;
        if qa.abs() > 1e-300 && disc > 0.0 {
            let r = disc.sqrt();
            ends.extend([(-qb - r) / (2.0 * qa), (-qb + r) / (2.0 * qa)]);
        } else if qa.abs() <= 1e-300 && qb != 0.0 {
            ends.push(-qc / qb);
        }
        ends.retain(|t| (0.0..=1.0).contains(t));
        ends.sort_by(f64::total_cmp);
        for w in ends.windows(2) {
            let (mut lo, mut hi) = (w[0], w[1]);
            let (glo, ghi) = (g(lo), g(hi));
            // A zero at a cell's start is counted once, by the cell it starts.
            if !(glo * ghi < 0.0 || (glo == 0.0 && lo < 1.0 && ghi != 0.0)) {
                continue;
            }
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if (g(mid) < 0.0) == (glo < 0.0) && glo != 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            // Where the two files agree to round-off (the shared extension) a sign change
            // is noise and the kink it would make is nothing: kept only with a real slope.
            let t = 0.5 * (lo + hi);
            let slope_per_rad = (qa * t * t + qb * t + qc) / h;
            if slope_per_rad.abs() < KINK_SLOPE_PER_RAD {
                continue;
            }
            out.push(crate::math::angles::wrap_pi(-PI + h * (k as f64 + t)));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::section_grid::GridCell;
    use super::*;

    /// The lookup's definition, written plainly (the code the fast layout replaced).
    fn reference_at(s: &SectionPolar, alpha_rad: f64, reynolds: f64) -> (f64, f64, f64) {
        let n = s.reynolds.len();
        let cell = GridCell::of(alpha_rad);
        let held = |i: usize| {
            let v = s.polars[i].at_cell(&cell);
            (v[0], v[1], v[2])
        };
        if n == 1 || !(reynolds > s.reynolds[0]) {
            return held(0);
        }
        if reynolds >= s.reynolds[n - 1] {
            return held(n - 1);
        }
        let k = s
            .reynolds
            .partition_point(|r| *r <= reynolds)
            .clamp(1, n - 1)
            - 1;
        let ln: Vec<f64> = s.reynolds.iter().map(|r| r.ln()).collect();
        let value = |i: usize| s.polars[i].at_cell(&cell);
        let (y0, y1) = (value(k), value(k + 1));
        let before = (k > 0).then(|| value(k - 1));
        let after = (k + 2 < n).then(|| value(k + 2));
        let h = ln[k + 1] - ln[k];
        let [h00, h10, h01, h11] = hermite_basis((reynolds.ln() - ln[k]) / h);
        // Fritsch–Butland slope at an inner node from its two secants; 0 at the ends.
        let slope = |d0: f64, d1: f64, h0: f64, h1: f64| {
            if d0 * d1 <= 0.0 {
                0.0
            } else {
                let (w1, w2) = (2.0 * h1 + h0, h1 + 2.0 * h0);
                (w1 + w2) / (w1 / d0 + w2 / d1)
            }
        };
        let mut out = [0.0; 3];
        for c in 0..3 {
            let d = (y1[c] - y0[c]) / h;
            let m0 = before.map_or(0.0, |b| {
                let h0 = ln[k] - ln[k - 1];
                slope((y0[c] - b[c]) / h0, d, h0, h)
            });
            let m1 = after.map_or(0.0, |a| {
                let h1 = ln[k + 2] - ln[k + 1];
                slope(d, (a[c] - y1[c]) / h1, h, h1)
            });
            out[c] = h00 * y0[c] + h10 * h * m0 + h01 * y1[c] + h11 * h * m1;
        }
        (out[0], out[1], out[2])
    }

    const XFOIL: &str = "
 
       XFOIL         Version 6.99
 
 Calculated polar for: NACA 2410
 
 1 1 Reynolds number fixed          Mach number fixed         
 
 xtrf =   1.000 (top)        1.000 (bottom)  
 Mach =   0.000     Re =     0.100 e 6     Ncrit =   9.000
 
  alpha    CL        CD       CDp       CM     Top_Xtr  Bot_Xtr
 ------ -------- --------- --------- -------- -------- --------
   0.000   0.2500   0.01000   0.00400  -0.0500   0.6000   1.0000
   4.000   0.7000   0.01300   0.00500  -0.0520   0.4000   1.0000
   2.000   0.4700   0.01100   0.00450  -0.0510   0.5000   1.0000
  -4.000  -0.2000   0.01400   0.00600  -0.0480   0.9000   0.3000
   8.000   1.0500   0.02200   0.01000  -0.0500   0.1000   1.0000
";

    #[test]
    fn reads_xfoil_unsorted_with_its_reynolds_number() {
        let d = parse_xfoil(XFOIL).unwrap();
        assert_eq!(d.alpha_deg, vec![-4.0, 0.0, 2.0, 4.0, 8.0]);
        assert_eq!(d.cl[2], 0.47);
        assert_eq!(d.cm[0], -0.048);
        assert_eq!(d.reynolds, Some(1e5));
    }

    #[test]
    fn refuses_duplicates_nonfinite_and_narrow_data() {
        let dup = XFOIL.replace("   2.000   0.4700", "   4.000   0.4700");
        let e = parse_xfoil(&dup).unwrap_err();
        assert!(e.expected.contains("each angle once"), "{e:?}");
        let dup_line = dup
            .lines()
            .position(|l| l.contains("4.000   0.4700"))
            .unwrap()
            + 1;
        assert_eq!(e.line, dup_line);
        let nan = XFOIL.replace("0.4700", "NaN");
        assert!(parse_xfoil(&nan).unwrap_err().expected.contains("finite"));
        let e = parse_csv("alpha_deg,cl,cd\n0,0.1,0.01\n2,0.3,0.01\n4,0.5,0.02\n").unwrap_err();
        assert!(e.expected.contains("10°"), "{e:?}");
        let e = parse_csv("alpha,cl,cd\n").unwrap_err();
        assert_eq!(e.line, 1);
        let e = parse_csv("alpha_deg,cl,cd\n0,0.1,x\n").unwrap_err();
        assert_eq!((e.line, e.got.as_str()), (2, "x"));
    }

    /// The extension meets the data (C⁰ at its edges, C¹ after interpolation), lifts
    /// nothing at ±90° beyond Viterna's flat-plate value, and comes to zero lift at ±180°.
    #[test]
    fn viterna_extension_is_continuous_and_plate_like() {
        let d = parse_xfoil(XFOIL).unwrap();
        let pts = extend(&d, 2.0).unwrap();
        assert!((pts[0][0] + 180.0).abs() < 1e-9 && (pts[pts.len() - 1][0] - 180.0).abs() < 1e-9);
        assert!(
            pts.windows(2).all(|w| w[1][0] > w[0][0]),
            "strictly increasing"
        );
        let g = GridPolar::from_points(&pts);
        // At the data points, the grid reproduces the data.
        for k in 0..d.alpha_deg.len() {
            let (cl, cd, cm) = g.at(d.alpha_deg[k].to_radians());
            assert!(
                (cl - d.cl[k]).abs() < 1e-9
                    && (cd - d.cd[k]).abs() < 1e-9
                    && (cm - d.cm[k]).abs() < 1e-9
            );
        }
        // Continuous at the data's edges, C_m included (the blend).
        for edge in [d.alpha_deg[0], d.alpha_deg[d.alpha_deg.len() - 1]] {
            let (a, b) = (
                g.at(edge.to_radians()),
                g.at((edge + edge.signum() * 0.05).to_radians()),
            );
            assert!(
                (a.0 - b.0).abs() < 0.02 && (a.1 - b.1).abs() < 0.01 && (a.2 - b.2).abs() < 0.005,
                "{edge}: {a:?} {b:?}"
            );
        }
        // ±180°: no lift; 90°: drag CDmax, lift A/… → CDmax/2 sin 180° + 0 = 0.
        let (cl180, _, _) = g.at(PI);
        assert!(cl180.abs() < 1e-9);
        let (cl90, cd90, _) = g.at(PI / 2.0);
        assert!(cl90.abs() < 1e-6, "{cl90}");
        assert!((cd90 - 2.0).abs() < 1e-6, "{cd90}");
        // C¹: no jump in slope anywhere on the grid (finite differences agree).
        let h = 1e-6;
        for k in 0..3600 {
            let a = -PI + 1e-3 + k as f64 * (2.0 * PI - 2e-3) / 3600.0;
            let s1 = (g.at(a + h).0 - g.at(a).0) / h;
            let s0 = (g.at(a).0 - g.at(a - h).0) / h;
            assert!(
                (s1 - s0).abs() < 1e-2 * (1.0 + s0.abs()),
                "kink at {}°",
                a.to_degrees()
            );
        }
    }

    /// The fast layout equals the definition: three and four files (inner slopes on both
    /// sides, of either sign), one file, α round the circle and beyond, Re below, between
    /// and above the files.
    #[test]
    fn lookup_equals_its_definition_within_1e_12() {
        let d = parse_xfoil(XFOIL).unwrap();
        let grid = |dcl: f64, dcd: f64| {
            let mut e = d.clone();
            e.cl.iter_mut().for_each(|c| *c += dcl);
            e.cd.iter_mut().for_each(|c| *c *= dcd);
            GridPolar::from_points(&extend(&e, 2.0).unwrap())
        };
        let sections = [
            SectionPolar::new(vec![1e5], vec![grid(0.0, 1.0)], true),
            SectionPolar::new(
                vec![5e4, 1e5, 2e5],
                vec![grid(-0.1, 1.3), grid(0.0, 1.0), grid(0.05, 0.8)],
                true,
            ),
            SectionPolar::new(
                vec![3e4, 6e4, 1.5e5, 4e5],
                vec![
                    grid(0.1, 1.2),
                    grid(0.0, 1.0),
                    grid(0.08, 0.9),
                    grid(0.2, 0.7),
                ],
                false,
            ),
        ];
        let mut worst: f64 = 0.0;
        for s in &sections {
            for i in 0..4000 {
                let alpha = -4.0 + 8.0 * (i as f64 * 0.618_033_988_749_895).fract();
                let re = 1e4 * 100f64.powf((i as f64 * 0.414_213_562_373_095).fract());
                let (a, b) = (s.at(alpha, re), reference_at(s, alpha, re));
                for (x, y) in [(a.0, b.0), (a.1, b.1), (a.2, b.2)] {
                    worst = worst.max((x - y).abs());
                }
            }
        }
        assert!(worst <= 1e-12, "worst difference {worst:e}");
    }

    #[test]
    fn reynolds_interpolation_is_c1_in_ln_re_and_held_outside() {
        let d = parse_xfoil(XFOIL).unwrap();
        let g1 = GridPolar::from_points(&extend(&d, 2.0).unwrap());
        let mut d2 = d.clone();
        d2.cl.iter_mut().for_each(|c| *c += 0.1);
        let g2 = GridPolar::from_points(&extend(&d2, 2.0).unwrap());
        let s = SectionPolar::new(vec![1e5, 4e5], vec![g1, g2], true);
        let a = 2f64.to_radians();
        assert!(
            (s.at(a, 2e5).0 - (0.47 + 0.05)).abs() < 1e-9,
            "half way in ln Re"
        );
        // A smoothstep in ln Re between two files.
        let quarter = (1e5f64.ln() + 0.25 * (4e5f64.ln() - 1e5f64.ln())).exp();
        let smooth = 0.25f64 * 0.25 * (3.0 - 2.0 * 0.25);
        assert!((s.at(a, quarter).0 - (0.47 + 0.1 * smooth)).abs() < 1e-9);
        assert_eq!(s.at(a, 1e3), s.at(a, 1e5));
        assert_eq!(s.at(a, 1e7), s.at(a, 4e5));
    }
}
