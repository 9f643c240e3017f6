//! Planform → convex pieces → mass properties. Parry (glam types) is used here only;
//! everything leaving this module is nalgebra.

use nalgebra::{Matrix3, Point2, Vector2, Vector3};
use parry3d_f64::mass_properties::MassProperties;
use parry3d_f64::math::Vector as PVec;
use parry3d_f64::shape::{ConvexPolyhedron, Shape};

/// One convex piece of material: a planform polygon extruded symmetrically about z = 0,
/// with a thickness per vertex (so tapered arms stay convex).
#[derive(Debug, Clone)]
pub struct Piece2d {
    pub polygon: Vec<Point2<f64>>,
    pub thickness_m: Vec<f64>,
}

impl Piece2d {
    pub fn vertices_3d(&self) -> Vec<Vector3<f64>> {
        let mut v = Vec::with_capacity(2 * self.polygon.len());
        for (p, t) in self.polygon.iter().zip(&self.thickness_m) {
            v.push(Vector3::new(p.x, p.y, 0.5 * t));
            v.push(Vector3::new(p.x, p.y, -0.5 * t));
        }
        v
    }
    pub fn area_m2(&self) -> f64 {
        polygon_area(&self.polygon).abs()
    }
}

/// Signed area (counter-clockwise positive).
pub fn polygon_area(p: &[Point2<f64>]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum::<f64>()
        * 0.5
}

/// Convex hull (Andrew's monotone chain), counter-clockwise, collinear points dropped.
pub fn convex_hull(points: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let mut pts: Vec<Point2<f64>> = points.to_vec();
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup_by(|a, b| (*a - *b).norm() < 1e-12);
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: Point2<f64>, a: Point2<f64>, b: Point2<f64>| {
        (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
    };
    let mut hull: Vec<Point2<f64>> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Point2<f64>>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 1e-15
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Do two convex polygons overlap with positive area (touching edges allowed)?
/// Separating-axis test with a tolerance of `tol_m`.
pub fn convex_overlap(a: &[Point2<f64>], b: &[Point2<f64>], tol_m: f64) -> bool {
    for poly in [a, b] {
        let n = poly.len();
        for i in 0..n {
            let e = poly[(i + 1) % n] - poly[i];
            let axis = Vector2::new(-e.y, e.x).normalize();
            let proj = |q: &[Point2<f64>]| {
                q.iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                        let d = p.coords.dot(&axis);
                        (lo.min(d), hi.max(d))
                    })
            };
            let (a0, a1) = proj(a);
            let (b0, b1) = proj(b);
            if a1 <= b0 + tol_m || b1 <= a0 + tol_m {
                return false;
            }
        }
    }
    true
}

/// A point-like added mass: a solid sphere centred in the mid-plane.
#[derive(Debug, Clone)]
pub struct Ballast {
    pub mass_kg: f64,
    pub position_m: Point2<f64>,
    pub radius_m: f64,
}

/// Mass properties of the pieces at a uniform density plus ballast:
/// (mass, c.m., inertia about the c.m.).
pub fn mass_properties(
    pieces: &[Piece2d],
    density_kg_m3: f64,
    ballast: &[Ballast],
) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let balls = ballast.iter().map(|b| {
        let volume = 4.0 / 3.0 * std::f64::consts::PI * b.radius_m.powi(3);
        let mut mp = MassProperties::from_ball(b.mass_kg / volume, b.radius_m);
        mp.local_com = PVec::new(b.position_m.x, b.position_m.y, 0.0);
        mp
    });
    let total: MassProperties = pieces
        .iter()
        .map(|p| {
            let pts: Vec<PVec> = p
                .vertices_3d()
                .iter()
                .map(|v| PVec::new(v.x, v.y, v.z))
                .collect();
            ConvexPolyhedron::from_convex_hull(&pts)
                .expect("validated pieces have positive volume")
                .mass_properties(density_kg_m3)
        })
        .chain(balls)
        .sum();
    let c = total.local_com;
    let m = total.reconstruct_inertia_matrix();
    let cols = m.to_cols_array();
    (
        total.mass(),
        Vector3::new(c.x, c.y, c.z),
        Matrix3::from_column_slice(&cols),
    )
}

/// Volume of the pieces (mass at unit density).
pub fn volume_m3(pieces: &[Piece2d]) -> f64 {
    mass_properties(pieces, 1.0, &[]).0
}

/// Principal moments sorted I1 ≤ I2 ≤ I3 and axes as columns (right-handed, 3-axis toward +z).
pub fn principal_axes(inertia: &Matrix3<f64>) -> (Vector3<f64>, Matrix3<f64>) {
    let eig = nalgebra::SymmetricEigen::new(*inertia);
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let moments = Vector3::new(
        eig.eigenvalues[idx[0]],
        eig.eigenvalues[idx[1]],
        eig.eigenvalues[idx[2]],
    );
    let mut e1: Vector3<f64> = eig.eigenvectors.column(idx[0]).into();
    let mut e3: Vector3<f64> = eig.eigenvectors.column(idx[2]).into();
    if e3.z < 0.0 {
        e3 = -e3;
    }
    // Deterministic sign for e1: along +x where it can be, else +y.
    if e1.x < -1e-9 || (e1.x.abs() <= 1e-9 && e1.y < 0.0) {
        e1 = -e1;
    }
    let e2 = e3.cross(&e1);
    (moments, Matrix3::from_columns(&[e1, e2, e3]))
}
