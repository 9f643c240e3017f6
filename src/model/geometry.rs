//! Planform → convex pieces → mass properties (by exact tetrahedral integration; see
//! `mass_properties` for why not parry's).

use nalgebra::{Matrix3, Point2, Vector2, Vector3};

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
///
/// Written here rather than taken from parry: parry3d-f64 0.31.1's
/// `ConvexPolyhedron::mass_properties` returned correct principal moments but a wrong
/// inertia tensor for a box turned 0.1 rad about z (9 % off) when its corners came in
/// another order (the tests below keep the measurement); sums of pieces inherit that.
pub fn mass_properties(
    pieces: &[Piece2d],
    density_kg_m3: f64,
    ballast: &[Ballast],
) -> (f64, Vector3<f64>, Matrix3<f64>) {
    // Σ mass, Σ first moments, Σ second moments ∫ x xᵀ dm about the origin.
    let mut mass = 0.0;
    let mut first = Vector3::zeros();
    let mut second = Matrix3::zeros();
    for p in pieces {
        let (v, f, s) = piece_moments(p);
        mass += density_kg_m3 * v;
        first += density_kg_m3 * f;
        second += density_kg_m3 * s;
    }
    for b in ballast {
        let c = Vector3::new(b.position_m.x, b.position_m.y, 0.0);
        mass += b.mass_kg;
        first += b.mass_kg * c;
        // Solid sphere: ∫ x xᵀ dm = m c cᵀ + (m r²/5) 1.
        second += b.mass_kg * (c * c.transpose())
            + Matrix3::identity() * (0.2 * b.mass_kg * b.radius_m * b.radius_m);
    }
    let com = first / mass;
    let second_com = second - mass * (com * com.transpose());
    let inertia = Matrix3::identity() * second_com.trace() - second_com;
    (mass, com, inertia)
}

/// Volume, first moment and second moment ∫ x xᵀ dV of one piece, by signed tetrahedra
/// from the origin over its closed triangulated surface (top and bottom fans, side quads).
pub fn piece_moments(p: &Piece2d) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let n = p.polygon.len();
    let ccw = polygon_area(&p.polygon) > 0.0;
    let idx = |i: usize| if ccw { i % n } else { (n - i % n) % n };
    let top = |i: usize| {
        let k = idx(i);
        Vector3::new(p.polygon[k].x, p.polygon[k].y, 0.5 * p.thickness_m[k])
    };
    let bot = |i: usize| {
        let k = idx(i);
        Vector3::new(p.polygon[k].x, p.polygon[k].y, -0.5 * p.thickness_m[k])
    };
    let mut vol = 0.0;
    let mut first = Vector3::zeros();
    let mut second = Matrix3::zeros();
    let mut tet = |a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>| {
        let v = a.dot(&b.cross(&c)) / 6.0;
        let sum = a + b + c;
        vol += v;
        first += v * sum / 4.0;
        second += (v / 20.0)
            * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
    };
    for i in 1..n - 1 {
        tet(top(0), top(i), top(i + 1));
        tet(bot(0), bot(i + 1), bot(i));
    }
    for i in 0..n {
        let j = i + 1;
        tet(bot(i), bot(j), top(j));
        tet(bot(i), top(j), top(i));
    }
    (vol, first, second)
}

/// Volume of the pieces (mass at unit density).
pub fn volume_m3(pieces: &[Piece2d]) -> f64 {
    mass_properties(pieces, 1.0, &[]).0
}

/// Principal moments sorted I1 ≤ I2 ≤ I3 and axes as columns (right-handed, 3-axis toward +z).
/// `mirrored`: the drawing is a mirror image (y → −y); the sign of the 1-axis is then chosen
/// so that the body frame is the mirror of the twin's (body coordinates differ by y → −y).
pub fn principal_axes(inertia: &Matrix3<f64>, mirrored: bool) -> (Vector3<f64>, Matrix3<f64>) {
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
    // Deterministic sign for e1: along +x where it can be, else +y (−y when mirrored).
    let y_sign = if mirrored { -1.0 } else { 1.0 };
    if e1.x < -1e-9 || (e1.x.abs() <= 1e-9 && y_sign * e1.y < 0.0) {
        e1 = -e1;
    }
    let e2 = e3.cross(&e1);
    (moments, Matrix3::from_columns(&[e1, e2, e3]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    fn turned_box(a: f64, b: f64, t: f64, angle: f64) -> (Piece2d, Matrix3<f64>) {
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), angle);
        let polygon = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .iter()
            .map(|(sx, sy)| {
                let v = r * Vector3::new(sx * a / 2.0, sy * b / 2.0, 0.0);
                Point2::new(v.x + 0.3, v.y - 0.1)
            })
            .collect();
        let m = a * b * t;
        let d = Matrix3::from_diagonal(&Vector3::new(
            m * (b * b + t * t) / 12.0,
            m * (a * a + t * t) / 12.0,
            m * (a * a + b * b) / 12.0,
        ));
        let piece = Piece2d {
            polygon,
            thickness_m: vec![t; 4],
        };
        (piece, r.matrix() * d * r.matrix().transpose())
    }

    #[test]
    fn turned_box_matches_the_rotated_closed_form() {
        for angle in [0.0, 0.1, 0.68, 1.2, -2.0] {
            let (p, exact) = turned_box(0.3, 0.05, 0.01, angle);
            let (m, c, i) = mass_properties(std::slice::from_ref(&p), 1.0, &[]);
            assert!((m - 0.3 * 0.05 * 0.01).abs() < 1e-18);
            assert!((c - Vector3::new(0.3, -0.1, 0.0)).norm() < 1e-15);
            let err = (i - exact).abs().max() / exact.abs().max();
            assert!(err < 1e-12, "angle {angle}: relative error {err:e}");
        }
    }

    #[test]
    fn clockwise_polygon_gives_the_same_moments() {
        let (mut p, exact) = turned_box(0.2, 0.04, 0.008, 0.4);
        p.polygon.reverse();
        let (_, _, i) = mass_properties(&[p], 1.0, &[]);
        assert!((i - exact).abs().max() / exact.abs().max() < 1e-12);
    }

    /// Parry as an independent implementation: its principal moments of a tapered, turned
    /// piece agree with ours.
    #[test]
    fn parry_principal_moments_agree() {
        use parry3d_f64::math::Vector as PVec;
        use parry3d_f64::shape::{ConvexPolyhedron, Shape};
        let (mut p, _) = turned_box(0.3, 0.05, 0.01, 0.5);
        p.thickness_m = vec![0.010, 0.009, 0.009, 0.010];
        let (_, _, i) = mass_properties(std::slice::from_ref(&p), 700.0, &[]);
        let (ours, _) = principal_axes(&i, false);
        let pts: Vec<PVec> = p
            .vertices_3d()
            .iter()
            .map(|v| PVec::new(v.x, v.y, v.z))
            .collect();
        let mp = ConvexPolyhedron::from_convex_hull(&pts)
            .unwrap()
            .mass_properties(700.0);
        let mut theirs = mp.principal_inertia().to_array();
        theirs.sort_by(f64::total_cmp);
        for k in 0..3 {
            let (a, b) = (ours[k], theirs[k]);
            assert!((a - b).abs() < 1e-12 * ours[2], "moment {k}: {a} vs {b}");
        }
    }

    /// The measurement behind not using parry's tensor: the same turned box given as its
    /// eight corners in another order comes back with a wrong tensor (right eigenvalues).
    /// If this starts failing, parry has been fixed.
    #[test]
    fn parry_tensor_of_a_turned_box_depends_on_point_order() {
        use parry3d_f64::math::Vector as PVec;
        use parry3d_f64::shape::{ConvexPolyhedron, Shape};
        let (a, b, t, angle) = (0.3, 0.05, 0.01, 0.1);
        let (_, exact) = turned_box(a, b, t, angle);
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), angle);
        let mut pts = Vec::new();
        for sx in [-1.0, 1.0] {
            for sy in [-1.0, 1.0] {
                for sz in [-1.0, 1.0] {
                    let v = r * Vector3::new(sx * a / 2.0, sy * b / 2.0, sz * t / 2.0);
                    pts.push(PVec::new(v.x, v.y, v.z));
                }
            }
        }
        let mp = ConvexPolyhedron::from_convex_hull(&pts)
            .unwrap()
            .mass_properties(1.0);
        let got = Matrix3::from_column_slice(&mp.reconstruct_inertia_matrix().to_cols_array());
        let err = (got - exact).abs().max() / exact.abs().max();
        assert!(err > 0.01, "parry's tensor now agrees to {err:e}");
    }
}
