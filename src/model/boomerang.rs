//! Validation of a `BoomerangFile` and compilation into the immutable `Boomerang`.

use super::file::{AeroFile, ArmFile, BoomerangFile, MassOverrideFile, ProfileFile, SectionFile};
use super::geometry::{self, Piece2d};
use super::profile::{HessProfile, PolarTable, Profile};
use crate::error::{number, InputError};
use crate::model::settings::{AeroSettings, InflowModel, ReversedLoad};
use nalgebra::{Matrix3, Point2, Vector2, Vector3};
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

const DEG: f64 = PI / 180.0;
pub const DEFAULT_ELEMENTS_PER_ARM: usize = 24;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Handedness {
    Right,
    Left,
}

impl Handedness {
    /// Sign of the working spin about the body 3-axis (the lift side): + for right-handed.
    pub fn spin_sign(self) -> f64 {
        match self {
            Handedness::Right => 1.0,
            Handedness::Left => -1.0,
        }
    }
}

/// One blade element, in principal-axis body coordinates relative to the c.m.
#[derive(Debug, Clone, PartialEq)]
pub struct BladeElement {
    /// Quarter-chord point at mid-span of the element.
    pub pos_body_m: Vector3<f64>,
    /// Unit vector along the arm, root to tip.
    pub span_dir_body: Vector3<f64>,
    /// Unit vector in the plane toward the leading edge (direction of motion in working spin).
    pub chord_dir_body: Vector3<f64>,
    pub chord_m: f64,
    pub span_m: f64,
    pub zero_lift_rad: f64,
    pub reversed_zero_lift_rad: f64,
    pub profile: usize,
    pub reversed_profile: usize,
    pub arm: usize,
    /// The dynamic pressure from the full relative velocity, the spanwise part included
    /// (`[aero] dynamic_pressure = "full"`, a reading of Azuma et al. 2004's Eq. (11));
    /// else from the chord-normal part alone (the independence principle).
    pub spanwise_in_dynamic_pressure: bool,
}

/// The aerodynamic description used by the blade-element kernel.
#[derive(Debug, Clone, PartialEq)]
pub struct AeroModel {
    pub elements: Vec<BladeElement>,
    pub profiles: Vec<Profile>,
}

/// A convex piece of material in body coordinates (for colliders and ground contact).
#[derive(Debug, Clone)]
pub struct BodyPiece {
    pub vertices_body_m: Vec<Vector3<f64>>,
}

#[derive(Debug, Clone)]
pub struct Boomerang {
    pub name: String,
    pub source: Option<String>,
    pub file: PathBuf,
    pub handedness: Handedness,
    pub arm_count: usize,
    pub mass_kg: f64,
    /// Density of the material (uniform), as used for the pieces.
    pub density_kg_m3: f64,
    /// c.m. in the file's drawing coordinates.
    pub com_drawing_m: Vector3<f64>,
    /// I1 ≤ I2 ≤ I3 about the c.m.
    pub inertia_principal_kg_m2: Vector3<f64>,
    /// Columns: body axes 1, 2, 3 in drawing coordinates.
    pub principal_axes_drawing: Matrix3<f64>,
    /// Hess's a: largest in-plane distance of material from the c.m.
    pub radius_m: f64,
    pub area_m2: f64,
    /// True when `[mass_override]` replaced the computed mass properties.
    pub mass_overridden: bool,
    pub pieces: Vec<BodyPiece>,
    /// Ballast spheres: (centre in body coordinates, radius, mass).
    pub ballast_body: Vec<(Vector3<f64>, f64, f64)>,
    pub aero: AeroModel,
    /// The name of each of `aero.profiles` in the file.
    pub profile_names: Vec<String>,
    /// The file's `[aero]` defaults, else the project's (`settings::DEFAULT_SETTINGS`).
    pub aero_defaults: AeroSettings,
    /// The elbow angle of a `[v_shape]` boomerang (degrees, as in the file).
    pub elbow_angle_deg: Option<f64>,
    /// The files read besides the boomerang file itself (polar files), by content.
    pub inputs: Vec<InputFile>,
}

impl Boomerang {
    /// The aerodynamic settings a flight of this boomerang uses: each option a caller
    /// chose (a flag, a keyword argument, an experiment's key), else the file's `[aero]`,
    /// else the project default. The one place the file's defaults meet the choices.
    pub fn aero_settings(
        &self,
        inflow: Option<InflowModel>,
        reversed_load: Option<ReversedLoad>,
    ) -> AeroSettings {
        AeroSettings {
            inflow: inflow.unwrap_or(self.aero_defaults.inflow),
            reversed_load: reversed_load.unwrap_or(self.aero_defaults.reversed_load),
        }
    }

    /// The disk the arms sweep, πa² (the inflow's disk; Azuma's S).
    pub fn disk_area_m2(&self) -> f64 {
        PI * self.radius_m * self.radius_m
    }
    /// Hess's λ = I3/(m a²).
    pub fn lambda(&self) -> f64 {
        self.inertia_principal_kg_m2.z / (self.mass_kg * self.radius_m * self.radius_m)
    }
    /// This boomerang with its in-plane gap I2 − I1 scaled by `factor`, I1 + I2 and I3 kept,
    /// as a mass override would (× 0: I1 = I2, their mean).
    pub fn with_in_plane_gap_scaled(&self, factor: f64) -> Boomerang {
        let mut b = self.clone();
        let i = b.inertia_principal_kg_m2;
        let (mean, half) = (0.5 * (i.x + i.y), 0.5 * (i.y - i.x) * factor);
        b.inertia_principal_kg_m2 = nalgebra::Vector3::new(mean - half, mean + half, i.z);
        b
    }
    /// (I3 − I2)/I3: how far the body is from the I2 = I3 limit of obtuse arms.
    pub fn inertia_gap(&self) -> f64 {
        let i = self.inertia_principal_kg_m2;
        (i.z - i.y) / i.z
    }
    pub fn i3(&self) -> f64 {
        self.inertia_principal_kg_m2.z
    }

    /// Read, validate and compile a boomerang file.
    pub fn load(path: &Path) -> Result<Boomerang, InputError> {
        let text =
            crate::files::read::read_text(path).map_err(|reason| InputError::Unreadable {
                file: path.to_path_buf(),
                reason,
            })?;
        Self::from_toml_str(&text, path)
    }

    pub fn from_toml_str(text: &str, path: &Path) -> Result<Boomerang, InputError> {
        compile(&BoomerangFile::parse(text, path)?, path)
    }
}

/// Bounds of what the models are for: lengths (chords, thicknesses, arms, ballast radii),
/// masses and densities of boomerangs, with room on both sides (foam to tungsten; a
/// 1-mm model to a 5-m one). Beyond them the geometry's own arithmetic overflows.
const LENGTH_M: (f64, f64) = (1e-4, 5.0);
const MASS_KG: (f64, f64) = (1e-6, 100.0);
const DENSITY_KG_M3: (f64, f64) = (1.0, 3e4);
/// The largest section coefficient in size a profile may give: no section's C_L exceeds
/// about 4 (multi-element high-lift wings) nor its C_D about 2 (a flat plate across the
/// flow: 2.01 by Viterna & Corrigan's C_D,max at AR 50), and a lift slope is 0.11 per
/// degree (2π per radian); 10 leaves room for any measured table. At 1000 the balance and
/// the full body still failed mid-flight (C_L 950: the reference integrator ran to its
/// 2e7-evaluation bound, Rapier went non-finite), and at 1e300 without naming the field.
const MAX_COEFFICIENT: f64 = 10.0;
/// Hess's λ = I3/(m a²) of a `[mass_override]`: at most 1, since no material lies farther
/// than a from the c.m. in the plane (I3 = ∫ r² dm ≤ m a²); at least 0.01, where nearly
/// all the mass would sit at the centre (Hess's boomerangs have 0.24–0.36, a uniform disk
/// 0.5). `i3_kg_m2 = 1e-300` used to load and fail at t = 0 with a step underflow.
const LAMBDA_RANGE: (f64, f64) = (0.01, 1.0);
/// A blade's aspect ratio (span²/area) for Viterna & Corrigan's C_D,max: boomerang arms
/// are 3–10; their fit runs to 50 and is held there beyond, so 100 is as long as a blade
/// gets here and 0.5 (twice as wide as long) as short (1e300 and 1e-300 used to load).
const ASPECT_RATIO_RANGE: (f64, f64) = (0.5, 100.0);
/// A section's drag at 90° (`cd_max`): 1.1–2.0 from Viterna & Corrigan's 1.11 + 0.018 AR;
/// 0.1–10 leaves room for any measured section.
const CD_MAX_RANGE: (f64, f64) = (0.1, 10.0);
/// Directions in the drawing's plane (degrees): one turn either way reaches every one.
const TURN_DEG: (f64, f64) = (-360.0, 360.0);

struct Check<'a> {
    file: &'a Path,
    /// Every other file read while compiling (polar files), with its content fingerprint.
    inputs: std::cell::RefCell<Vec<InputFile>>,
}

/// A file a boomerang was compiled from besides its own (a polar file): where, and a
/// fingerprint of its content (`input::fingerprint`), so that results can record it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InputFile {
    pub path: PathBuf,
    pub fingerprint: u64,
}

impl Check<'_> {
    fn err(&self, field: &str, expected: &str, got: impl std::fmt::Display) -> InputError {
        InputError::field(self.file, field, expected, got)
    }
    fn positive(&self, field: &str, x: f64) -> Result<f64, InputError> {
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(self.err(field, "a positive finite number", number(x)))
        }
    }
    /// A length of a boomerang's size (the models know nothing of others).
    fn length(&self, field: &str, x: f64) -> Result<f64, InputError> {
        self.within(field, x, LENGTH_M, "a length in metres")
    }
    /// A positive number in the closed range `range`.
    fn within(
        &self,
        field: &str,
        x: f64,
        range: (f64, f64),
        what: &str,
    ) -> Result<f64, InputError> {
        if x.is_finite() && x >= range.0 && x <= range.1 {
            Ok(x)
        } else {
            Err(self.err(
                field,
                &format!(
                    "{what} from {} to {} (the range the models are for)",
                    number(range.0),
                    number(range.1)
                ),
                number(x),
            ))
        }
    }
    fn finite(&self, field: &str, x: f64) -> Result<f64, InputError> {
        if x.is_finite() {
            Ok(x)
        } else {
            Err(self.err(field, "a finite number", number(x)))
        }
    }
    /// A section coefficient (or its slope per degree): finite and below
    /// `MAX_COEFFICIENT` in size, as the polar files' extended coefficients must be.
    fn coefficient(&self, field: &str, x: f64) -> Result<f64, InputError> {
        if x.is_finite() && x.abs() <= MAX_COEFFICIENT {
            Ok(x)
        } else {
            Err(self.err(
                field,
                &format!("a finite coefficient of at most {MAX_COEFFICIENT} in size (no section's is larger)"),
                number(x),
            ))
        }
    }
    fn non_negative(&self, field: &str, x: f64) -> Result<f64, InputError> {
        if x.is_finite() && x >= 0.0 {
            Ok(x)
        } else {
            Err(self.err(field, "a finite number ≥ 0", number(x)))
        }
    }
    fn angle(&self, field: &str, deg: f64) -> Result<f64, InputError> {
        if deg.is_finite() && deg.abs() < 90.0 {
            Ok(deg * DEG)
        } else {
            Err(self.err(field, "an angle in degrees with |angle| < 90", deg))
        }
    }
}

fn compile_profile(c: &Check, name: &str, p: &ProfileFile) -> Result<Profile, InputError> {
    let f = |k: &str| format!("profiles.{name}.{k}");
    match p {
        ProfileFile::Hess {
            lift_slope_per_deg,
            cl1,
            cl2,
            cl3,
            cl4,
            cd_min,
            drag_slope_per_deg,
        } => {
            let slope = c.positive(&f("lift_slope_per_deg"), *lift_slope_per_deg)?;
            c.coefficient(&f("lift_slope_per_deg"), slope)?;
            for (k, v) in [
                ("cl1", cl1),
                ("cl2", cl2),
                ("cl3", cl3),
                ("cl4", cl4),
                ("cd_min", cd_min),
                ("drag_slope_per_deg", drag_slope_per_deg),
            ] {
                c.coefficient(&f(k), *v)?;
            }
            if cl1 >= cl2 {
                return Err(c.err(&f("cl2"), "CL2 (maximum lift) greater than CL1", cl2));
            }
            if cl3 > cl4 {
                return Err(c.err(&f("cl4"), "CL4 ≥ CL3", cl4));
            }
            Ok(Profile::Hess(HessProfile {
                lift_slope_per_rad: slope / DEG,
                cl1: *cl1,
                cl2: *cl2,
                cl3: *cl3,
                cl4: *cl4,
                cd_min: c.non_negative(&f("cd_min"), *cd_min)?,
                drag_slope_per_rad: c
                    .non_negative(&f("drag_slope_per_deg"), *drag_slope_per_deg)?
                    / DEG,
            }))
        }
        ProfileFile::Polar { alpha_deg, cl, cd } => compile_polar_table(c, &f, alpha_deg, cl, cd),
        ProfileFile::PolarFile {
            path,
            reynolds,
            aspect_ratio,
            cd_max,
        } => compile_polar_files(
            c,
            name,
            &path.paths(),
            reynolds.as_deref(),
            *aspect_ratio,
            *cd_max,
        ),
    }
}

/// An inline polar table (`kind = "polar"`): checked over the whole circle, in radians.
fn compile_polar_table(
    c: &Check,
    f: &dyn Fn(&str) -> String,
    alpha_deg: &[f64],
    cl: &[f64],
    cd: &[f64],
) -> Result<Profile, InputError> {
    if alpha_deg.len() < 2 {
        return Err(c.err(&f("alpha_deg"), "at least two angles", alpha_deg.len()));
    }
    if cl.len() != alpha_deg.len() || cd.len() != alpha_deg.len() {
        return Err(c.err(
            &f("cl"),
            &format!(
                "cl and cd with {} values each, like alpha_deg",
                alpha_deg.len()
            ),
            format!("{} and {}", cl.len(), cd.len()),
        ));
    }
    for (i, a) in alpha_deg.iter().enumerate() {
        c.finite(&format!("{}[{i}]", f("alpha_deg")), *a)?;
        // As a polar file's coefficients once extended: finite and of a sane size.
        c.coefficient(&format!("{}[{i}]", f("cl")), cl[i])?;
        c.coefficient(&format!("{}[{i}]", f("cd")), cd[i])?;
        c.non_negative(&format!("{}[{i}]", f("cd")), cd[i])?;
        if i > 0 && *a <= alpha_deg[i - 1] {
            return Err(c.err(
                &format!("{}[{i}]", f("alpha_deg")),
                "strictly increasing angles",
                format!("{a} after {}", alpha_deg[i - 1]),
            ));
        }
    }
    let (first, last) = (alpha_deg[0], *alpha_deg.last().unwrap());
    if (first + 180.0).abs() > 1e-9 || (last - 180.0).abs() > 1e-9 {
        return Err(c.err(
            &f("alpha_deg"),
            "angles covering −180° … 180° (first −180, last 180)",
            format!("{first} … {last}"),
        ));
    }
    // −180° and 180° are the same flow: a table over the whole circle must agree
    // there (one that jumps cost the reference integrator 18 s of chattering).
    if !same_flow(cl[0], *cl.last().unwrap()) || !same_flow(cd[0], *cd.last().unwrap()) {
        return Err(c.err(
            &f("cl"),
            "the same cl and cd at −180° and 180° (the same flow, from behind)",
            format!(
                "cl {} and {}, cd {} and {}",
                cl[0],
                cl.last().unwrap(),
                cd[0],
                cd.last().unwrap()
            ),
        ));
    }
    Ok(Profile::Polar(PolarTable {
        alpha_rad: alpha_deg.iter().map(|a| a * DEG).collect(),
        cl: cl.to_vec(),
        cd: cd.to_vec(),
    }))
}

/// Section data from polar files: each read, checked, extended to ±180° and put on the
/// grid; sorted by Reynolds number.
fn compile_polar_files(
    c: &Check,
    name: &str,
    paths: &[String],
    reynolds: Option<&[f64]>,
    aspect_ratio: Option<f64>,
    cd_max: Option<f64>,
) -> Result<Profile, InputError> {
    use super::section::{extend, parse_csv, parse_xfoil, SectionPolar};
    use super::section_grid::GridPolar;
    let f = |k: &str| format!("profiles.{name}.{k}");
    if paths.is_empty() {
        return Err(c.err(
            &f("path"),
            "a polar file, or a list of them",
            "an empty list",
        ));
    }
    check_reynolds_list(c, &f("reynolds"), reynolds, paths.len())?;
    let cd_max = polar_cd_max(c, &f, aspect_ratio, cd_max)?;
    let dir = c.file.parent().unwrap_or(Path::new("."));
    let mut polars = Vec::new();
    let mut with_cm = Vec::new();
    for (k, p) in paths.iter().enumerate() {
        let file = dir.join(p);
        let referrer = format!("{}, field `{}`", c.file.display(), f("path"));
        let data_err = |line: usize, expected: String, got: String| InputError::Data {
            file: file.clone(),
            line,
            expected,
            got,
            referrer: referrer.clone(),
        };
        let text = crate::files::read::read_text(&file)
            .map_err(|e| data_err(0, "a readable polar file".into(), e))?;
        c.inputs.borrow_mut().push(InputFile {
            path: file.clone(),
            fingerprint: crate::files::read::fingerprint(text.as_bytes()),
        });
        let parsed = if file
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("csv"))
        {
            parse_csv(&text)
        } else {
            parse_xfoil(&text)
        };
        let d = parsed.map_err(|e| data_err(e.line, e.expected, e.got))?;
        let re = polar_reynolds(
            c,
            &f("reynolds"),
            k,
            reynolds.map(|r| r[k]),
            &d,
            paths.len(),
            &file,
        )?;
        let full_circle =
            d.alpha_deg[0] <= -180.0 + 1e-9 && *d.alpha_deg.last().unwrap_or(&0.0) >= 180.0 - 1e-9;
        if cd_max.is_nan() && !full_circle {
            return Err(c.err(
                &f("aspect_ratio"),
                "aspect_ratio (C_D,max = 1.11 + 0.018 AR) or cd_max for the Viterna–Corrigan extension beyond the data",
                "neither",
            ));
        }
        with_cm.push(d.has_cm);
        let points = extend(&d, cd_max).map_err(|e| data_err(e.line, e.expected, e.got))?;
        check_extended(&points, &data_err)?;
        polars.push((re, GridPolar::from_points(&points)));
    }
    if with_cm.iter().any(|h| *h != with_cm[0]) {
        return Err(c.err(
            &f("path"),
            "files that all give C_m, or none of them",
            "a mixture",
        ));
    }
    polars.sort_by(|a, b| a.0.total_cmp(&b.0));
    for w in polars.windows(2) {
        if w[0].0 == w[1].0 {
            return Err(c.err(
                &f("reynolds"),
                "a different Reynolds number for each file",
                format!("{:e} twice", w[0].0),
            ));
        }
    }
    Ok(Profile::Section(SectionPolar::new(
        polars.iter().map(|p| p.0).collect(),
        polars.into_iter().map(|p| p.1).collect(),
        with_cm[0],
    )))
}

/// Two values of a coefficient at −180° and 180° (the same flow): equal to the digits a
/// table is written with.
fn same_flow(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1.0)
}

/// `reynolds`, when given: one positive number per file.
fn check_reynolds_list(
    c: &Check,
    field: &str,
    reynolds: Option<&[f64]>,
    n_files: usize,
) -> Result<(), InputError> {
    if let Some(r) = reynolds {
        if r.len() != n_files {
            return Err(c.err(
                field,
                &format!("one Reynolds number per file ({} files)", n_files),
                format!("{} numbers", r.len()),
            ));
        }
        for (k, re) in r.iter().enumerate() {
            c.positive(&format!("{}[{k}]", field), *re)?;
        }
    }
    Ok(())
}

/// C_D,max for the Viterna–Corrigan extension, from the blade's aspect ratio or as given
/// (NaN: neither, allowed for data over the whole circle).
fn polar_cd_max(
    c: &Check,
    f: &dyn Fn(&str) -> String,
    aspect_ratio: Option<f64>,
    cd_max: Option<f64>,
) -> Result<f64, InputError> {
    Ok(match (aspect_ratio, cd_max) {
        (Some(_), Some(_)) => {
            return Err(c.err(
                &f("cd_max"),
                "either aspect_ratio or cd_max, not both",
                "both",
            ))
        }
        // Viterna & Corrigan (1982): C_D,max = 1.11 + 0.018 AR, for AR up to 50.
        (Some(ar), None) => {
            let ar = c.within(
                &f("aspect_ratio"),
                ar,
                ASPECT_RATIO_RANGE,
                "an aspect ratio",
            )?;
            1.11 + 0.018 * ar.min(50.0)
        }
        (None, Some(cd)) => c.within(&f("cd_max"), cd, CD_MAX_RANGE, "a drag coefficient")?,
        (None, None) => f64::NAN,
    })
}

/// A polar file's Reynolds number: the one given for it (which must agree with what an
/// XFOIL file states), else the stated one; one file alone may have none.
fn polar_reynolds(
    c: &Check,
    field: &str,
    k: usize,
    given: Option<f64>,
    d: &super::section::PolarData,
    n_files: usize,
    file: &Path,
) -> Result<f64, InputError> {
    Ok(match (given, d.reynolds) {
        (Some(given), Some(stated)) if (given - stated).abs() > 0.01 * stated => {
            return Err(c.err(
                &format!("{field}[{k}]"),
                &format!("the Reynolds number {} states ({stated:e})", file.display()),
                crate::error::number(given),
            ))
        }
        (Some(given), _) => given,
        (None, Some(stated)) => stated,
        (None, None) if n_files == 1 => 1.0,
        (None, None) => {
            return Err(c.err(
                field,
                "one Reynolds number per file (a CSV file states none)",
                "none",
            ))
        }
    })
}

/// Section data must describe a wing: finite coefficients of a sane size everywhere once
/// extended to ±180°.
fn check_extended(
    points: &[[f64; 4]],
    data_err: &dyn Fn(usize, String, String) -> InputError,
) -> Result<(), InputError> {
    // p = [α°, C_L, C_D, C_M]: the angle is no coefficient.
    match points.iter().find(|p| {
        !p[0].is_finite()
            || p[1..]
                .iter()
                .any(|x| !x.is_finite() || x.abs() > MAX_COEFFICIENT)
    }) {
        Some(p) => Err(data_err(
            0,
            format!("coefficients that are finite and at most {MAX_COEFFICIENT} in size once extended to ±180° (no section's are larger)"),
            format!(
                "CL {}, CD {}, CM {} at {}°",
                number(p[1]),
                number(p[2]),
                number(p[3]),
                number(p[0])
            ),
        )),
        None => Ok(()),
    }
}

/// One arm in the drawing frame, before mirroring.
struct ArmGeom {
    root: Point2<f64>,
    dir: Vector2<f64>,
    length_m: f64,
    chord_root_m: f64,
    chord_tip_m: f64,
    t_root_m: f64,
    t_tip_m: f64,
    zero_lift: (f64, f64),
    reversed_zero_lift: (f64, f64),
    profile: usize,
    reversed_profile: usize,
    /// Planform when it is not the plain trapezoid (a mitred V arm).
    polygon: Option<Vec<Point2<f64>>>,
}

impl ArmGeom {
    /// An arm along `dir` from `root` (its quarter-chord line), with the section's chords,
    /// thicknesses, zero-lift angles and profiles.
    fn of_section(
        root: Point2<f64>,
        dir: Vector2<f64>,
        length_m: f64,
        s: &Section,
        polygon: Option<Vec<Point2<f64>>>,
    ) -> Self {
        ArmGeom {
            root,
            dir,
            length_m,
            chord_root_m: s.chord.0,
            chord_tip_m: s.chord.1,
            t_root_m: s.thickness.0,
            t_tip_m: s.thickness.1,
            zero_lift: s.zero_lift,
            reversed_zero_lift: s.reversed_zero_lift,
            profile: s.profile,
            reversed_profile: s.reversed_profile,
            polygon,
        }
    }

    fn lead_normal(&self) -> Vector2<f64> {
        Vector2::new(-self.dir.y, self.dir.x)
    }
    /// Corners: root LE, tip LE, tip TE, root TE (counter-clockwise for a right-handed arm).
    fn corners(&self) -> [Point2<f64>; 4] {
        let n = self.lead_normal();
        let tip = self.root + self.dir * self.length_m;
        [
            self.root + n * (0.25 * self.chord_root_m),
            tip + n * (0.25 * self.chord_tip_m),
            tip - n * (0.75 * self.chord_tip_m),
            self.root - n * (0.75 * self.chord_root_m),
        ]
    }
    /// Planform polygon, counter-clockwise, with the thickness at each vertex.
    fn planform(&self) -> (Vec<Point2<f64>>, Vec<f64>) {
        match &self.polygon {
            Some(p) => {
                let t = p
                    .iter()
                    .map(|q| {
                        let x = ((q - self.root).dot(&self.dir) / self.length_m).clamp(0.0, 1.0);
                        self.t_root_m + (self.t_tip_m - self.t_root_m) * x
                    })
                    .collect();
                (p.clone(), t)
            }
            None => (
                self.corners().to_vec(),
                vec![self.t_root_m, self.t_tip_m, self.t_tip_m, self.t_root_m],
            ),
        }
    }
    fn root_edge(&self) -> (Point2<f64>, Point2<f64>) {
        let c = self.corners();
        (c[0], c[3])
    }
}

struct Section {
    chord: (f64, f64),
    thickness: (f64, f64),
    zero_lift: (f64, f64),
    reversed_zero_lift: (f64, f64),
    profile: usize,
    reversed_profile: usize,
}

fn compile_section(
    c: &Check,
    prefix: &str,
    s: &SectionFile,
    default_thickness: f64,
    names: &BTreeMap<String, usize>,
    profiles: &[Profile],
) -> Result<Section, InputError> {
    let f = |k: &str| format!("{prefix}.{k}");
    let chord = (
        c.length(&f("root_chord_m"), s.root_chord_m)?,
        c.length(&f("tip_chord_m"), s.tip_chord_m)?,
    );
    let thickness = (
        c.length(
            &f("root_thickness_m"),
            s.root_thickness_m.unwrap_or(default_thickness),
        )?,
        c.length(
            &f("tip_thickness_m"),
            s.tip_thickness_m.unwrap_or(default_thickness),
        )?,
    );
    let zero_lift = (
        c.angle(&f("root_zero_lift_deg"), s.root_zero_lift_deg)?,
        c.angle(&f("tip_zero_lift_deg"), s.tip_zero_lift_deg)?,
    );
    let lookup = |field: &str, name: &str| {
        names.get(name).copied().ok_or_else(|| {
            c.err(
                &f(field),
                &format!(
                    "the name of a profile under [profiles] ({})",
                    names.keys().cloned().collect::<Vec<_>>().join(", ")
                ),
                format!("\"{name}\""),
            )
        })
    };
    let profile = lookup("profile", &s.profile)?;
    let (reversed_profile, reversed_zero_lift) = if profiles[profile].is_polar() {
        no_reversed_fields(c, &f, s)?;
        (profile, zero_lift)
    } else {
        let need = |k: &str, v: Option<f64>| {
            v.ok_or_else(|| c.err(&f(k), "a value (required with a Hess profile)", "nothing"))
        };
        let name = s.reversed_profile.as_deref().ok_or_else(|| {
            c.err(
                &f("reversed_profile"),
                "a profile name (required with a Hess profile)",
                "nothing",
            )
        })?;
        let rp = lookup("reversed_profile", name)?;
        if profiles[rp].is_polar() {
            return Err(c.err(
                &f("reversed_profile"),
                "a Hess profile",
                format!("polar \"{name}\""),
            ));
        }
        (
            rp,
            (
                c.angle(
                    &f("reversed_root_zero_lift_deg"),
                    need("reversed_root_zero_lift_deg", s.reversed_root_zero_lift_deg)?,
                )?,
                c.angle(
                    &f("reversed_tip_zero_lift_deg"),
                    need("reversed_tip_zero_lift_deg", s.reversed_tip_zero_lift_deg)?,
                )?,
            ),
        )
    };
    Ok(Section {
        chord,
        thickness,
        zero_lift,
        reversed_zero_lift,
        profile,
        reversed_profile,
    })
}

fn lerp(a: (f64, f64), t: f64) -> f64 {
    a.0 + (a.1 - a.0) * t
}

static COMPILATIONS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// How many boomerangs this process has compiled (sweeps report it: each boomerang once).
pub fn compilations() -> usize {
    COMPILATIONS.load(std::sync::atomic::Ordering::Relaxed)
}

/// The boomerang of a `[v_shape]` file with its elbow angle replaced (everything else as
/// the file says), compiled through the file type; an error names the file when it has no
/// `[v_shape]`.
pub fn with_elbow_angle(
    bf: &BoomerangFile,
    path: &Path,
    elbow_angle_deg: f64,
) -> Result<Boomerang, InputError> {
    let mut f = bf.clone();
    match f.v_shape.as_mut() {
        Some(v) => v.elbow_angle_deg = elbow_angle_deg,
        None => {
            return Err(InputError::field(
                path,
                "v_shape",
                "a [v_shape] table (only its elbow angle can be varied)",
                "no [v_shape] table",
            ))
        }
    }
    compile(&f, path)
}

/// Validate a parsed file and build the model (`path` names the file in errors). Public so
/// that a sweep can vary a geometry parameter through the file type, not through text.
pub fn compile(bf: &BoomerangFile, path: &Path) -> Result<Boomerang, InputError> {
    COMPILATIONS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let c = Check {
        file: path,
        inputs: Default::default(),
    };
    if bf.name.trim().is_empty() {
        return Err(c.err("name", "a non-empty name", "\"\""));
    }
    let handedness = match bf.handedness.as_deref().unwrap_or("right") {
        "right" => Handedness::Right,
        "left" => Handedness::Left,
        other => {
            return Err(c.err(
                "handedness",
                "\"right\" or \"left\"",
                format!("\"{other}\""),
            ))
        }
    };
    let thickness = c.length("thickness_m", bf.thickness_m)?;
    let n_elem = bf.elements_per_arm.unwrap_or(DEFAULT_ELEMENTS_PER_ARM);
    if n_elem == 0 || n_elem > 10_000 {
        return Err(c.err("elements_per_arm", "a whole number from 1 to 10000", n_elem));
    }
    if bf.profiles.is_empty() {
        return Err(c.err("profiles", "at least one named profile", "none"));
    }
    let mut names = BTreeMap::new();
    let mut profiles = Vec::new();
    let mut profile_names = Vec::new();
    for (name, p) in &bf.profiles {
        names.insert(name.clone(), profiles.len());
        profile_names.push(name.clone());
        profiles.push(compile_profile(&c, name, p)?);
    }

    // Arms in the drawing frame (right-handed sense; mirrored at the end for left-handed).
    let (arms, hub_override) = compile_arms(&c, bf, thickness, &names, &profiles)?;
    let hub = match hub_override {
        Some(h) => h,
        None => hub_polygon(&c, &arms)?,
    };
    let mirror = handedness == Handedness::Left;
    let m2 = |p: Point2<f64>| if mirror { Point2::new(p.x, -p.y) } else { p };
    let pieces2d = planform_pieces(&arms, &hub, thickness, mirror);

    // Mass properties from the pieces and the ballast.
    let ballast = compile_ballast(&c, bf, thickness, &m2)?;
    let m = compile_mass(&c, bf, &pieces2d, &ballast, mirror)?;
    let (density, com, axes, moments, radius) = (m.density, m.com, m.axes, m.moments, m.radius);
    let mass_final = m.mass_kg;
    let to_body = |p: Vector3<f64>| axes.transpose() * (p - com);
    let dir_body = |d: Vector3<f64>| axes.transpose() * d;
    let area: f64 = pieces2d.iter().map(|p| p.area_m2()).sum();

    // Blade elements: equal spans along each arm's quarter-chord line.
    let stations = element_stations(&c, bf, n_elem)?;
    let mut elements = blade_elements(
        &arms,
        n_elem,
        stations.as_deref(),
        mirror,
        &to_body,
        &dir_body,
    );
    let spanwise = spanwise_in_dynamic_pressure(&c, bf)?;
    for e in &mut elements {
        e.spanwise_in_dynamic_pressure = spanwise;
    }
    let pieces = pieces2d
        .iter()
        .map(|p| BodyPiece {
            vertices_body_m: p.vertices_3d().into_iter().map(to_body).collect(),
        })
        .collect();
    Ok(Boomerang {
        profile_names,
        name: bf.name.clone(),
        source: bf.source.clone(),
        file: path.to_path_buf(),
        handedness,
        arm_count: arms.len(),
        mass_kg: mass_final,
        density_kg_m3: density,
        com_drawing_m: com,
        inertia_principal_kg_m2: moments,
        principal_axes_drawing: axes,
        radius_m: radius,
        area_m2: area,
        mass_overridden: bf.mass_override.is_some(),
        pieces,
        ballast_body: ballast_in_body(&ballast, &to_body),
        aero: AeroModel { elements, profiles },
        aero_defaults: compile_aero(&c, bf.aero.as_ref())?,
        elbow_angle_deg: bf.v_shape.as_ref().map(|v| v.elbow_angle_deg),
        inputs: c.inputs.take(),
    })
}

/// Ballast spheres in body coordinates: (centre, radius, mass).
fn ballast_in_body(
    ballast: &[geometry::Ballast],
    to_body: &dyn Fn(Vector3<f64>) -> Vector3<f64>,
) -> Vec<(Vector3<f64>, f64, f64)> {
    ballast
        .iter()
        .map(|bl| {
            (
                to_body(Vector3::new(bl.position_m.x, bl.position_m.y, 0.0)),
                bl.radius_m,
                bl.mass_kg,
            )
        })
        .collect()
}

/// A polar profile covers ±180° itself: reversed-flow fields are refused beside it.
fn no_reversed_fields(
    c: &Check,
    f: &dyn Fn(&str) -> String,
    s: &SectionFile,
) -> Result<(), InputError> {
    for (k, present) in [
        ("reversed_profile", s.reversed_profile.is_some()),
        (
            "reversed_root_zero_lift_deg",
            s.reversed_root_zero_lift_deg.is_some(),
        ),
        (
            "reversed_tip_zero_lift_deg",
            s.reversed_tip_zero_lift_deg.is_some(),
        ),
    ] {
        if present {
            return Err(c.err(
                &f(k),
                "no reversed-flow fields with a polar profile (the polar covers ±180°)",
                "a value",
            ));
        }
    }
    Ok(())
}

/// A boomerang's mass properties as compiled (a `[mass_override]` applied).
struct MassProperties {
    density: f64,
    mass_kg: f64,
    com: Vector3<f64>,
    axes: Matrix3<f64>,
    moments: Vector3<f64>,
    /// Hess's a: the farthest material from the c.m. in the plane (or the override's).
    radius: f64,
}

/// Density, mass, c.m., principal axes and moments of the pieces and the ballast, and the
/// radius a; checked finite, then replaced where `[mass_override]` says.
fn compile_mass(
    c: &Check,
    bf: &BoomerangFile,
    pieces2d: &[Piece2d],
    ballast: &[geometry::Ballast],
    mirror: bool,
) -> Result<MassProperties, InputError> {
    let ballast_kg: f64 = ballast.iter().map(|b| b.mass_kg).sum();
    let density = compile_density(c, bf, ballast_kg, geometry::volume_m3(pieces2d))?;
    let (mass, com, inertia) = geometry::mass_properties(pieces2d, density, ballast);
    if !(mass.is_finite() && mass > 0.0 && inertia.iter().all(|x| x.is_finite())) {
        return Err(c.err(
            "thickness_m",
            "a geometry whose mass properties are finite (lengths, thicknesses and ballast of a boomerang's size)",
            format!("mass {} kg", number(mass)),
        ));
    }
    let (moments, axes) = geometry::principal_axes(&inertia, mirror);
    let radius = pieces2d
        .iter()
        .flat_map(|p| p.polygon.iter())
        .map(|p| (Vector2::new(p.x, p.y) - com.xy()).norm())
        .fold(0.0, f64::max);
    let mut m = MassProperties {
        density,
        mass_kg: mass,
        com,
        axes,
        moments,
        radius,
    };
    if let Some(o) = &bf.mass_override {
        let (mass, r, i) = compile_override(c, o, moments)?;
        m.mass_kg = mass;
        m.moments = i;
        if let Some([x, y]) = o.com_drawing_m {
            let at = |k: usize, v: f64| c.finite(&format!("mass_override.com_drawing_m[{k}]"), v);
            m.com = Vector3::new(at(0, x)?, at(1, y)?, com.z);
            if (m.com - com).xy().norm() > radius {
                return Err(c.err(
                    "mass_override.com_drawing_m",
                    "a c.m. within the boomerang's radius of the geometry's",
                    format!("[{x}, {y}]"),
                ));
            }
        }
        // Hess's a about the c.m. the boomerang has.
        let about = m.com.xy();
        let geometric_radius = pieces2d
            .iter()
            .flat_map(|p| p.polygon.iter())
            .map(|p| (Vector2::new(p.x, p.y) - about).norm())
            .fold(0.0, f64::max);
        m.radius = r.unwrap_or(geometric_radius);
        check_lambda(c, o, &m)?;
    }
    Ok(m)
}

/// `[aero] dynamic_pressure`: "chord-normal" (default; the independence principle) or
/// "full" (w² with the spanwise part, a reading of Azuma et al. 2004's Eq. (11)).
fn spanwise_in_dynamic_pressure(c: &Check, bf: &BoomerangFile) -> Result<bool, InputError> {
    match bf.aero.as_ref().and_then(|a| a.dynamic_pressure.as_deref()) {
        None | Some("chord-normal") => Ok(false),
        Some("full") => Ok(true),
        Some(other) => Err(c.err(
            "aero.dynamic_pressure",
            "\"chord-normal\" or \"full\"",
            format!("\"{other}\""),
        )),
    }
}

/// Where the elements sit along an arm: `None` for equal strips, else Gauss–Legendre
/// stations.
fn element_stations(
    c: &Check,
    bf: &BoomerangFile,
    n_elem: usize,
) -> Result<Option<Vec<(f64, f64)>>, InputError> {
    match bf.element_stations.as_deref() {
        None | Some("equal") => Ok(None),
        Some("gauss-legendre") => Ok(Some(gauss_legendre_stations(n_elem))),
        Some(other) => Err(c.err(
            "element_stations",
            "\"equal\" or \"gauss-legendre\"",
            format!("\"{other}\""),
        )),
    }
}

/// The arms of a `[v_shape]` or of `[[arms]]`, in the drawing frame, and the centre piece
/// of a V (`None`: built from the arm roots).
type Arms = (Vec<ArmGeom>, Option<Vec<Point2<f64>>>);

fn compile_arms(
    c: &Check,
    bf: &BoomerangFile,
    thickness: f64,
    names: &BTreeMap<String, usize>,
    profiles: &[Profile],
) -> Result<Arms, InputError> {
    let mut arms: Vec<ArmGeom> = Vec::new();
    let mut hub_override: Option<Vec<Point2<f64>>> = None;
    match (&bf.v_shape, bf.arms.is_empty()) {
        (Some(_), false) => {
            return Err(c.err("v_shape", "either [v_shape] or [[arms]], not both", "both"))
        }
        (None, true) => {
            return Err(c.err("arms", "at least two [[arms]] (or a [v_shape])", "none"))
        }
        (Some(v), true) => {
            let s = compile_section(c, "v_shape", &v.section(), thickness, names, profiles)?;
            let length = c.length("v_shape.arm_length_m", v.arm_length_m)?;
            let elbow = v.elbow_angle_deg;
            if !(elbow.is_finite() && (30.0..=180.0).contains(&elbow)) {
                return Err(c.err(
                    "v_shape.elbow_angle_deg",
                    "an angle from 30 to 180 degrees",
                    elbow,
                ));
            }
            let on_centre = match v.element_line.as_deref() {
                None | Some("quarter-chord") => false,
                Some("centre") => true,
                Some(other) => {
                    return Err(c.err(
                        "v_shape.element_line",
                        "\"quarter-chord\" or \"centre\"",
                        format!("\"{other}\""),
                    ))
                }
            };
            let (arm_a, arm_b, hub) =
                v_arms(length, elbow * DEG, &s, on_centre).ok_or_else(|| {
                    c.err(
                        "v_shape.root_chord_m",
                        "chords small enough for arms that meet at the elbow",
                        s.chord.0,
                    )
                })?;
            arms.push(arm_a);
            arms.push(arm_b);
            hub_override = Some(hub);
        }
        (None, false) => {
            if bf.arms.len() < 2 {
                return Err(c.err("arms", "at least two [[arms]]", bf.arms.len()));
            }
            for (i, a) in bf.arms.iter().enumerate() {
                arms.push(compile_arm(c, i, a, thickness, names, profiles)?);
            }
        }
    }

    Ok((arms, hub_override))
}

/// One `[[arms]]` entry: its quarter-chord line from Hess's eccentricity, a root point or a
/// root radius.
fn compile_arm(
    c: &Check,
    i: usize,
    a: &ArmFile,
    thickness: f64,
    names: &BTreeMap<String, usize>,
    profiles: &[Profile],
) -> Result<ArmGeom, InputError> {
    let p = format!("arms[{i}]");
    let s = compile_section(c, &p, &a.section(), thickness, names, profiles)?;
    let dir_deg = c.within(
        &format!("{p}.direction_deg"),
        a.direction_deg,
        TURN_DEG,
        "an angle in degrees",
    )?;
    let dir = Vector2::new((dir_deg * DEG).cos(), (dir_deg * DEG).sin());
    let lead = Vector2::new(-dir.y, dir.x);
    let forms = [
        a.eccentricity_m.is_some(),
        a.root_m.is_some(),
        a.root_radius_m.is_some(),
    ];
    if forms.iter().filter(|x| **x).count() != 1 {
        return Err(c.err(
            &p,
            "exactly one of eccentricity_m, root_m, root_radius_m",
            format!("{} of them", forms.iter().filter(|x| **x).count()),
        ));
    }
    let root = if let Some(e) = a.eccentricity_m {
        // Hess: the line passes at signed distance e from the c.m.; the arm
        // starts at the foot of the perpendicular.
        Point2::from(
            -lead
                * c.within(
                    &format!("{p}.eccentricity_m"),
                    e,
                    (-LENGTH_M.1, LENGTH_M.1),
                    "a distance in metres",
                )?,
        )
    } else if let Some(r) = a.root_m {
        Point2::new(
            c.within(
                &format!("{p}.root_m[0]"),
                r[0],
                (-LENGTH_M.1, LENGTH_M.1),
                "a coordinate in metres",
            )?,
            c.within(
                &format!("{p}.root_m[1]"),
                r[1],
                (-LENGTH_M.1, LENGTH_M.1),
                "a coordinate in metres",
            )?,
        )
    } else {
        let r0 = c.non_negative(&format!("{p}.root_radius_m"), a.root_radius_m.unwrap())?;
        c.within(
            &format!("{p}.root_radius_m"),
            r0,
            (0.0, LENGTH_M.1),
            "a radius in metres",
        )?;
        Point2::from(dir * r0)
    };
    let length = c.length(&format!("{p}.length_m"), a.length_m)?;
    Ok(ArmGeom::of_section(root, dir, length, &s, None))
}

/// The convex pieces of the planform (arms, then the centre piece), mirrored for a
/// left-handed boomerang.
fn planform_pieces(
    arms: &[ArmGeom],
    hub: &[Point2<f64>],
    thickness: f64,
    mirror: bool,
) -> Vec<Piece2d> {
    let m2 = |p: Point2<f64>| if mirror { Point2::new(p.x, -p.y) } else { p };
    let mut pieces2d = Vec::new();
    for a in arms {
        let (k, mut t) = a.planform();
        let mut poly: Vec<Point2<f64>> = k.iter().map(|p| m2(*p)).collect();
        if mirror {
            poly.reverse();
            t.reverse();
        }
        pieces2d.push(Piece2d {
            polygon: poly,
            thickness_m: t,
        });
    }
    if geometry::polygon_area(hub).abs() > 1e-12 {
        let mut poly: Vec<Point2<f64>> = hub.iter().map(|p| m2(*p)).collect();
        if mirror {
            poly.reverse();
        }
        // The centre piece has the boomerang's default thickness.
        let t_hub = thickness;
        pieces2d.push(Piece2d {
            thickness_m: vec![t_hub; poly.len()],
            polygon: poly,
        });
    }

    pieces2d
}

fn compile_ballast(
    c: &Check,
    bf: &BoomerangFile,
    thickness: f64,
    m2: &dyn Fn(Point2<f64>) -> Point2<f64>,
) -> Result<Vec<geometry::Ballast>, InputError> {
    let mut ballast = Vec::new();
    for (i, bl) in bf.ballast.iter().enumerate() {
        let f = |k: &str| format!("ballast[{i}].{k}");
        let p = Point2::new(
            c.within(
                &f("position_m[0]"),
                bl.position_m[0],
                (-LENGTH_M.1, LENGTH_M.1),
                "a coordinate in metres",
            )?,
            c.within(
                &f("position_m[1]"),
                bl.position_m[1],
                (-LENGTH_M.1, LENGTH_M.1),
                "a coordinate in metres",
            )?,
        );
        ballast.push(geometry::Ballast {
            mass_kg: c.within(&f("mass_kg"), bl.mass_kg, MASS_KG, "a mass in kg")?,
            position_m: m2(p),
            radius_m: c.length(&f("radius_m"), bl.radius_m.unwrap_or(0.5 * thickness))?,
        });
    }
    Ok(ballast)
}

/// The material density: from the total mass (less the ballast) or as given.
fn compile_density(
    c: &Check,
    bf: &BoomerangFile,
    ballast_kg: f64,
    volume: f64,
) -> Result<f64, InputError> {
    let density = match (bf.mass_kg, bf.density_kg_m3) {
        (Some(m), None) => {
            let m = c.within("mass_kg", m, MASS_KG, "a mass in kg")?;
            if m <= ballast_kg {
                return Err(c.err(
                    "mass_kg",
                    "a total mass greater than the ballast",
                    number(m),
                ));
            }
            (m - ballast_kg) / volume
        }
        (None, Some(d)) => c.within("density_kg_m3", d, DENSITY_KG_M3, "a density in kg/m³")?,
        (Some(_), Some(_)) => {
            return Err(c.err(
                "mass_kg",
                "either mass_kg or density_kg_m3, not both",
                "both",
            ))
        }
        (None, None) => return Err(c.err("mass_kg", "mass_kg or density_kg_m3", "neither")),
    };
    // A mass given for too small or too large a volume gives an absurd material.
    c.within(
        if bf.mass_kg.is_some() {
            "mass_kg"
        } else {
            "density_kg_m3"
        },
        density,
        DENSITY_KG_M3,
        "a mass that, less the ballast, gives the material a density in kg/m³",
    )
}

/// Equal spans along each arm's quarter-chord line, in body coordinates.
/// Gauss–Legendre stations on (0, 1): nodes and weights of the n-point rule (Newton on
/// the Legendre polynomial from Tricomi's first guess; by hand, as a crate would bring
/// far more than these twenty lines). Exact for spanwise loads polynomial to degree 2n − 1.
pub fn gauss_legendre_stations(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 1..=n {
        let mut x = (PI * (i as f64 - 0.25) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            // P_n(x) and P_n'(x) by the three-term recurrence.
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let p = if n == 1 { x } else { p1 };
            let pm1 = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (x * p - pm1) / (x * x - 1.0);
            let dx = p / dp;
            x -= dx;
            if dx.abs() < 1e-15 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        out.push((0.5 * (1.0 - x), 0.5 * w));
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// Elements along each arm: `n` equal strips, or at `stations` (t, span fraction).
fn blade_elements(
    arms: &[ArmGeom],
    n: usize,
    stations: Option<&[(f64, f64)]>,
    mirror: bool,
    to_body: &dyn Fn(Vector3<f64>) -> Vector3<f64>,
    dir_body: &dyn Fn(Vector3<f64>) -> Vector3<f64>,
) -> Vec<BladeElement> {
    let m2 = |p: Point2<f64>| if mirror { Point2::new(p.x, -p.y) } else { p };
    let mut elements = Vec::with_capacity(arms.len() * n);
    for (ia, a) in arms.iter().enumerate() {
        let lead = a.lead_normal();
        for k in 0..n {
            // Equal strips as before stations existed (the same bits).
            let (t, span_m) = match stations {
                Some(st) => (st[k].0, a.length_m * st[k].1),
                None => ((k as f64 + 0.5) / n as f64, a.length_m / n as f64),
            };
            let p = m2(a.root + a.dir * (t * a.length_m));
            let (dir, lead) = if mirror {
                (
                    Vector2::new(a.dir.x, -a.dir.y),
                    Vector2::new(lead.x, -lead.y),
                )
            } else {
                (a.dir, lead)
            };
            elements.push(BladeElement {
                pos_body_m: to_body(Vector3::new(p.x, p.y, 0.0)),
                span_dir_body: dir_body(Vector3::new(dir.x, dir.y, 0.0)),
                chord_dir_body: dir_body(Vector3::new(lead.x, lead.y, 0.0)),
                chord_m: a.chord_root_m + (a.chord_tip_m - a.chord_root_m) * t,
                span_m,
                zero_lift_rad: lerp(a.zero_lift, t),
                reversed_zero_lift_rad: lerp(a.reversed_zero_lift, t),
                profile: a.profile,
                reversed_profile: a.reversed_profile,
                arm: ia,
                spanwise_in_dynamic_pressure: false,
            });
        }
    }
    elements
}

fn compile_aero(c: &Check, a: Option<&AeroFile>) -> Result<AeroSettings, InputError> {
    let mut s = crate::model::settings::DEFAULT_SETTINGS;
    if let Some(a) = a {
        if let Some(i) = &a.inflow {
            s.inflow = i
                .parse::<InflowModel>()
                .map_err(|e| c.err("aero.inflow", &e, format!("\"{i}\"")))?;
        }
        if let Some(r) = &a.reversed_load {
            s.reversed_load = r
                .parse::<ReversedLoad>()
                .map_err(|e| c.err("aero.reversed_load", &e, format!("\"{r}\"")))?;
        }
    }
    Ok(s)
}

/// A `[mass_override]`'s I3 against its mass and radius: Hess's λ within `LAMBDA_RANGE`.
fn check_lambda(c: &Check, o: &MassOverrideFile, m: &MassProperties) -> Result<(), InputError> {
    let lambda = m.moments.z / (m.mass_kg * m.radius * m.radius);
    if (LAMBDA_RANGE.0..=LAMBDA_RANGE.1).contains(&lambda) {
        return Ok(());
    }
    Err(c.err(
        if o.i3_kg_m2.is_some() {
            "mass_override.i3_kg_m2"
        } else {
            "mass_override.inertia_principal_kg_m2"
        },
        &format!(
            "an I3 with Hess's λ = I3/(m a²) from {} to {} (no material lies farther than a from the c.m.; at 0.01 nearly all of it would sit at the centre)",
            LAMBDA_RANGE.0, LAMBDA_RANGE.1
        ),
        format!(
            "I3 = {} kg m² (λ = {}, m = {} kg, a = {} m)",
            number(m.moments.z),
            crate::error::number_short(lambda),
            number(m.mass_kg),
            number(m.radius)
        ),
    ))
}

fn compile_override(
    c: &Check,
    o: &MassOverrideFile,
    geometric: Vector3<f64>,
) -> Result<(f64, Option<f64>, Vector3<f64>), InputError> {
    let m = c.within("mass_override.mass_kg", o.mass_kg, MASS_KG, "a mass in kg")?;
    let r = match o.radius_m {
        Some(r) => Some(c.length("mass_override.radius_m", r)?),
        None => None,
    };
    let i = match (o.inertia_principal_kg_m2, o.i3_kg_m2) {
        (Some(i), None) => {
            for (k, v) in i.iter().enumerate() {
                c.positive(&format!("mass_override.inertia_principal_kg_m2[{k}]"), *v)?;
            }
            Vector3::new(i[0], i[1], i[2])
        }
        (None, Some(i3)) => geometric * (c.positive("mass_override.i3_kg_m2", i3)? / geometric.z),
        _ => {
            return Err(c.err(
                "mass_override",
                "exactly one of inertia_principal_kg_m2 and i3_kg_m2",
                "both or neither",
            ))
        }
    };
    if !(i.x <= i.y && i.y <= i.z) {
        return Err(c.err(
            "mass_override.inertia_principal_kg_m2",
            "I1 ≤ I2 ≤ I3",
            format!("[{}, {}, {}]", i.x, i.y, i.z),
        ));
    }
    if i.x + i.y < i.z * (1.0 - 1e-12) {
        return Err(c.err(
            "mass_override.inertia_principal_kg_m2",
            "I1 + I2 ≥ I3 (the triangle inequality of a real body)",
            format!("I1 + I2 = {} < I3 = {}", i.x + i.y, i.z),
        ));
    }
    Ok((m, r, i))
}

/// Two arms of a V, mitred: centre lines from the elbow (origin) at ±elbow/2 about +x,
/// chords symmetric about them, both arms cut on the bisector (no centre piece). The
/// blade elements run along each arm's quarter-chord line from the elbow to the tip, or
/// (`on_centre`) along its centre line, so that both arms' element lines meet at the elbow.
fn v_arms(
    length: f64,
    elbow: f64,
    s: &Section,
    on_centre: bool,
) -> Option<(ArmGeom, ArmGeom, Vec<Point2<f64>>)> {
    let half = elbow / 2.0;
    let k = (s.chord.1 - s.chord.0) / length;
    // Where the inner (+) and outer (−) edges cross the bisector, as distances along the
    // centre line: s sin(E/2) = ±c(s)/2 cos(E/2), with c(s) = c_r + k s.
    let (sn, cs) = (half.sin(), half.cos());
    let s_inner = 0.5 * s.chord.0 * cs / (sn - 0.5 * k * cs);
    let s_outer = -0.5 * s.chord.0 * cs / (sn + 0.5 * k * cs);
    if !(s_inner.is_finite()
        && s_outer.is_finite()
        && s_inner.abs() < 0.5 * length
        && s_outer.abs() < 0.5 * length)
    {
        return None;
    }
    let make = |d: Vector2<f64>, n_inner: Vector2<f64>| {
        let lead = Vector2::new(-d.y, d.x);
        let chord_at = |x: f64| s.chord.0 + k * x;
        let inner = Point2::from(d * s_inner + n_inner * (0.5 * chord_at(s_inner)));
        let outer = Point2::from(d * s_outer - n_inner * (0.5 * chord_at(s_outer)));
        let tip = Point2::from(d * length);
        let tip_in = tip + n_inner * (0.5 * s.chord.1);
        let tip_out = tip - n_inner * (0.5 * s.chord.1);
        // Counter-clockwise order.
        let mut poly = vec![inner, outer, tip_out, tip_in];
        if geometry::polygon_area(&poly) < 0.0 {
            poly.reverse();
        }
        let root = if on_centre {
            Point2::origin()
        } else {
            Point2::origin() + lead * (0.25 * s.chord.0)
        };
        ArmGeom::of_section(root, d, length, s, Some(poly))
    };
    let d_a = Vector2::new(half.cos(), -half.sin());
    let d_b = Vector2::new(half.cos(), half.sin());
    // Inner sides face the bisector (+x axis).
    let a = make(d_a, Vector2::new(half.sin(), half.cos()));
    let b = make(d_b, Vector2::new(half.sin(), -half.cos()));
    Some((a, b, Vec::new()))
}

/// The centre piece joining the arm roots: the convex hull of the root edges. Each root
/// edge must be an edge of it, arms must not overlap, and roots must be close (arms meet).
fn hub_polygon(c: &Check, arms: &[ArmGeom]) -> Result<Vec<Point2<f64>>, InputError> {
    let pts: Vec<Point2<f64>> = arms
        .iter()
        .flat_map(|a| {
            let (p, q) = a.root_edge();
            [p, q]
        })
        .collect();
    let hull = geometry::convex_hull(&pts);
    let max_chord = arms.iter().map(|a| a.chord_root_m).fold(0.0, f64::max);
    let on_hull = |p: Point2<f64>| hull.iter().position(|h| (h - p).norm() < 1e-9);
    for (i, a) in arms.iter().enumerate() {
        let (p, q) = a.root_edge();
        let (ip, iq) = (on_hull(p), on_hull(q));
        let adjacent = match (ip, iq) {
            (Some(x), Some(y)) => (x + 1) % hull.len() == y || (y + 1) % hull.len() == x,
            _ => false,
        };
        // The arm must lie outside the centre piece.
        let outside = hull.iter().all(|h| (h - p).dot(&a.dir) <= 1e-9);
        if !adjacent || !outside {
            return Err(c.err(
                &format!("arms[{i}]"),
                "arms whose roots lie on the outline of the centre piece (arms must not cross or overlap)",
                "an arm root inside the centre or overlapping another arm",
            ));
        }
    }
    for i in 0..arms.len() {
        for j in i + 1..arms.len() {
            if geometry::convex_overlap(&arms[i].corners(), &arms[j].corners(), 1e-9) {
                return Err(c.err(
                    &format!("arms[{j}]"),
                    &format!("an arm that does not overlap arms[{i}]"),
                    "overlapping arms",
                ));
            }
        }
    }
    // Arms meet: every edge of the centre piece that is not a root edge is at most two
    // root chords long; a longer one would be a plate joining separate bodies.
    let n = hull.len();
    for k in 0..n {
        let (p, q) = (hull[k], hull[(k + 1) % n]);
        let is_root = arms.iter().any(|a| {
            let (r, s) = a.root_edge();
            ((r - p).norm() < 1e-9 && (s - q).norm() < 1e-9)
                || ((r - q).norm() < 1e-9 && (s - p).norm() < 1e-9)
        });
        let gap = (q - p).norm();
        if !is_root && gap > 2.0 * max_chord {
            return Err(c.err(
                "arms",
                &format!(
                    "arms that meet: roots at most two root chords ({:.4} m) apart",
                    2.0 * max_chord
                ),
                format!("a gap of {gap:.4} m between arm roots"),
            ));
        }
    }
    Ok(hull)
}
