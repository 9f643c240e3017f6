//! The Rapier model (`--model rapier`): the boomerang as a `rapier3d-f64` rigid body above a
//! halfspace ground. The only module that imports Rapier (its math types are glam; the
//! conversions live at the bottom of this file).
//!
//! Scheme (default, `GyroMode::Accurate`): Rapier's gyroscopic step is off and no torque is
//! given to it. Each step we evaluate the blade-element wrench at the current state and
//! kick Rapier's velocity with the force (Rapier's symplectic Euler is then leapfrog: its
//! `linvel` is the half-step velocity); Rapier moves the c.m. and solves the contacts with
//! the true angular velocity. Afterwards the change Rapier made to `angvel` (a contact
//! impulse) is applied to the body angular velocity, and attitude and angular velocity are
//! carried over the step by classical RK4 on Euler's equations (the wrench recomputed at
//! every stage); the RK4 attitude replaces Rapier's. Impulse first, then free rotation:
//! contacts stay dissipative. (rapier-notes.md's variant, which sets a secant angular
//! velocity instead, let contacts see the wrong angular velocity and gain energy.)
//! `GyroMode::Native` leaves rotation to Rapier (gyroscopic forces on), to show its artefact.

use crate::aero::inflow::InflowState;
use crate::aero::{element_wrench_in, Wrench};
use crate::body::contact_patch::{friction_impulse, Patch};
use crate::body::equations::{
    aero_eval, air_velocity_body, element_conditions, initial_inflow, initial_state, nutation_rad,
    omega_dot, physical_launch, quaternion_dot, row, AeroEval, BodyState, Environment,
    RigidBoomerang,
};
use crate::error::SimError;
use crate::flight::launch::Launch;
use crate::flight::record::{Flight, Impact, OutputClock, StepExtremes, StopReason};
use crate::model::settings::InflowModel;
use crate::model::Boomerang;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use rapier3d_f64::glamx::{DQuat, DVec3};
use rapier3d_f64::prelude::{
    ActiveHooks, Collider, ColliderBuilder, ColliderHandle, ContactModificationContext,
    FrictionModel, MassProperties, PhysicsHooks, PhysicsWorld, Pose, RigidBodyBuilder,
    RigidBodyHandle,
};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GyroMode {
    /// Rotation integrated accurately outside Rapier (RK4), fed to Rapier each step.
    Accurate,
    /// Rapier's own gyroscopic step (shows its drift).
    Native,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceApplication {
    /// The summed force at the c.m. (and, in native mode, the summed torque).
    Summed,
    /// One `add_force_at_point` per blade element. In accurate mode the torque this puts
    /// into Rapier is cancelled with `add_torque`, since rotation is integrated here.
    PerElement,
}

/// How friction on the ground is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GroundFriction {
    /// One friction budget per contact patch (the default). A face of a piece lying on the
    /// ground (all its corners within [`FACE_ON_GROUND_M`]) takes the normal impulse Rapier
    /// solves for it, spread uniformly over the faces lying there, and its friction from
    /// the patch's limit surface (`body::contact_patch`: force and twist from one budget,
    /// implicit in the step); every other contact (an edge, a corner, a ballast sphere) has
    /// Rapier's Coulomb model, one friction cone per contact point. Why this is Coulomb's
    /// law: every element of a bearing face resists its own slip with μ p dA, so the
    /// face's force and twist moment are one integral of one budget μN (Contensou 1963;
    /// Farkas, Bartels, Unger & Wolf 2003); Rapier's default instead bounds sliding by μN
    /// and twist by μN times the points' levers separately, and a plate spinning flat spun
    /// down 2.11 times as fast as the integral allows (1.50 times with its Coulomb model).
    Patch,
    /// Rapier's Coulomb model everywhere: one friction cone per contact point (on a face,
    /// the points are its first four corners, carrying the loads Rapier's contact
    /// softness gives them).
    RapierCoulomb,
    /// Rapier's default ("simplified") model: per manifold one friction constraint at its
    /// centre bounded by μN plus a twist constraint bounded by μN times the points'
    /// distances from that centre: sliding and twisting each get the full budget.
    RapierSimplified,
}

#[derive(Debug, Clone, Copy)]
pub struct RapierOptions {
    pub dt_s: f64,
    pub gyro: GyroMode,
    pub force_application: ForceApplication,
    /// Flight time allowed after the first contact (0: stop at first contact).
    pub after_landing_s: f64,
    pub friction: f64,
    pub restitution: f64,
    /// Rapier's relaxation (stabilisation) iterations per step, where its friction is
    /// solved; see [`DEFAULT_CONTACT_ITERATIONS`].
    pub contact_iterations: usize,
    pub ccd: bool,
    /// Take the (massless) contact shapes out of the world while the body is far above
    /// the ground.
    /// The flight to first contact is the same to the bit; after it, Rapier meets the
    /// contact pairs in another order, which moves the slide (see the ground-impact
    /// experiment).
    pub cull_contact_shapes: bool,
    /// Far from the ground (contact shapes out of the world, before the first contact),
    /// step the full equations by RK4 here instead of in Rapier (fourth order instead of
    /// the leapfrog's second; Rapier takes the body over near the ground).
    pub free_flight_rk4: bool,
    pub ground_friction: GroundFriction,
    /// A touchdown after a step without contact is located within the step (free flight
    /// carried to it by RK4), so that Rapier's impact starts from the touching pose
    /// whatever the phase of the touch within a step (accurate mode only).
    pub locate_touchdown: bool,
}

/// Chosen by measurement on Hess's θ = 90°, ψ = −20° launch of hess-6402 (c.m. at first
/// contact against the reference integrator): 15.7 mm at 1e-3 s, 8.8 mm at 5e-4 s, 3.5 mm
/// at 2.5e-4 s, 2.6 mm at 1.25e-4 s. 2.5e-4 s keeps a factor 3 inside the 1 cm goal.
pub const DEFAULT_DT_S: f64 = 2.5e-4;
/// Chosen by measurement against closed forms (the validation experiment `contact`): with
/// the touchdown located and the impact solved from the touching pose, a thin rod falling
/// onto one end without slip leaves with +353 % of the closed form's spin at 1 iteration,
/// +56 % at 2, +7.0 % at 4, −0.03 % at 6 and −0.013 % at 8, 12 and 16 (dt 2.5e-4 s); the
/// sliding plate and the restitution drop move by < 0.3 % from 2 on. The iterations run
/// only while something touches.
pub const DEFAULT_CONTACT_ITERATIONS: usize = 8;
/// Off by default: the ground is a halfspace, which cannot be tunnelled through, and CCD
/// doubled the cost of a step (measured 12 → 5 µs without aerodynamics).
const CCD_DEFAULT: bool = false;

impl Default for RapierOptions {
    fn default() -> Self {
        RapierOptions {
            dt_s: DEFAULT_DT_S,
            gyro: GyroMode::Accurate,
            force_application: ForceApplication::Summed,
            after_landing_s: 3.0,
            friction: 0.5,
            restitution: 0.0,
            contact_iterations: DEFAULT_CONTACT_ITERATIONS,
            ccd: CCD_DEFAULT,
            cull_contact_shapes: true,
            free_flight_rk4: false,
            ground_friction: GroundFriction::Patch,
            locate_touchdown: true,
        }
    }
}

/// The step and contact values a front end may set (`None`: the default), each checked
/// against its range by [`RapierOptions::with_values`].
#[derive(Debug, Clone, Copy, Default)]
pub struct RapierValues {
    pub dt_s: Option<f64>,
    pub after_landing_s: Option<f64>,
    pub friction: Option<f64>,
    pub restitution: Option<f64>,
    pub contact_iterations: Option<usize>,
}

impl RapierOptions {
    /// These options with `v`'s values, each within its range: a step from 1e-6 to 0.01 s
    /// (the flight's step count is bounded separately), a time after landing ≥ 0, friction
    /// ≥ 0, restitution in [0, 1], 1 to 64 contact iterations.
    pub fn with_values(mut self, v: &RapierValues) -> Result<Self, crate::InputError> {
        use crate::error::{number, Setting};
        let bad = |s: Setting, expected: &str, got: String| {
            Err(crate::InputError::setting(s, expected, got))
        };
        if let Some(dt) = v.dt_s {
            if !(dt.is_finite() && (1e-6..=0.01).contains(&dt)) {
                return bad(Setting::DtS, "a time step from 1e-6 to 0.01 s", number(dt));
            }
            self.dt_s = dt;
        }
        if let Some(t) = v.after_landing_s {
            if !(t.is_finite() && t >= 0.0) {
                return bad(Setting::AfterLandingS, "a time ≥ 0 s", number(t));
            }
            self.after_landing_s = t;
        }
        if let Some(f) = v.friction {
            if !(f.is_finite() && f >= 0.0) {
                return bad(Setting::Friction, "a coefficient ≥ 0", number(f));
            }
            self.friction = f;
        }
        if let Some(r) = v.restitution {
            if !(0.0..=1.0).contains(&r) {
                return bad(Setting::Restitution, "a coefficient in [0, 1]", number(r));
            }
            self.restitution = r;
        }
        if let Some(n) = v.contact_iterations {
            if !(1..=64).contains(&n) {
                return bad(
                    Setting::ContactIterations,
                    "a count from 1 to 64",
                    n.to_string(),
                );
            }
            self.contact_iterations = n;
        }
        Ok(self)
    }
}

/// The gap a located touchdown leaves (m): far below anything measured, and positive.
const TOUCH_GAP_M: f64 = 1e-9;

/// Below these for `REST_WINDOW_S` after landing the body is at rest.
const REST_SPEED_M_S: f64 = 5e-3;
const REST_OMEGA_RAD_S: f64 = 5e-2;
const REST_WINDOW_S: f64 = 0.1;

/// Far from the ground the contact shapes are switched off: the body's bounding sphere
/// must be this far above it plus four steps of its fastest point's travel (Rapier's
/// prediction distance is 2 cm).
const CONTACT_SHAPES_MARGIN_M: f64 = 0.05;

/// The boomerang in a Rapier world.
pub struct RapierWorld {
    world: PhysicsWorld,
    body: RigidBodyHandle,
    /// The body's colliders while they are out of the world.
    stored_shapes: Vec<Collider>,
    contact_shapes_on: bool,
    /// The body's colliders in the world, the pieces' first and the ballast's after.
    shapes: Vec<ColliderHandle>,
    ground: ColliderHandle,
    /// Each piece's two flat faces (body frame, corners in planform order).
    faces: Vec<[Vec<Vector3<f64>>; 2]>,
    ground_friction: GroundFriction,
    friction: f64,
    /// Poisson's restitution applied here (Rapier's colliders then have none).
    restitution: Option<f64>,
    /// The patch friction's normal impulse of the step before is this many times what
    /// Rapier gave (1 + e after an impact whose restitution was added here).
    normal_impulse_scale: f64,
    /// The next step is the impact of a touch located within the step before.
    impact_pending: bool,
    /// Touchdowns are located within a step (accurate mode only).
    locate_touchdown: bool,
    mass_kg: f64,
    inertia_body_kg_m2: Vector3<f64>,
}

/// A face lies on the ground when every corner is within this height of it (1 mm: grass
/// and soil give by more than that under a boomerang, so the whole face bears, which is
/// the uniform pressure the limit surface assumes; Hess's tapered arms lift their tips
/// 0.4 mm).
pub const FACE_ON_GROUND_M: f64 = 1e-3;

/// Rapier's own restitution is a pass after its solve that drives each contact point to
/// −e times its approach velocity one point after the other; on a flat face that loses or
/// adds bounce with the number of points (measured: a plate dropped flat on one box
/// rebounds at 0.34 of its impact speed with e = 0.5, on two pieces at 0.60). With the
/// patch friction and located touchdowns Rapier solves the impact inelastically from the
/// touching pose and the adapter adds Poisson's restitution (`add_restitution`): e times
/// the compression's normal impulse with Coulomb friction acting on through it, Routh's and
/// Keller's Poisson hypothesis (`contact_closed_form::routh_impact`; the contact
/// experiment's corner impacts, sliding and sticking).
fn poisson_restitution(opts: &RapierOptions) -> Option<f64> {
    (opts.ground_friction == GroundFriction::Patch
        && opts.locate_touchdown
        && opts.gyro == GyroMode::Accurate)
        .then_some(opts.restitution)
}

/// Rapier's hook that takes friction off the manifolds of the faces lying on the ground
/// (their friction is the patch's, applied after the step).
struct FrictionlessFaces<'a> {
    colliders: &'a [ColliderHandle],
}

impl PhysicsHooks for FrictionlessFaces<'_> {
    fn modify_solver_contacts(&self, ctx: &mut ContactModificationContext) {
        let on_face =
            self.colliders.contains(&ctx.collider1) || self.colliders.contains(&ctx.collider2);
        if let (true, Some(m)) = (on_face, ctx.rigid_mut()) {
            *m.friction = 0.0;
        }
    }
}

impl RapierWorld {
    /// Body from the foundation's convex pieces and ballast spheres (the contact shapes).
    /// The colliders are massless and the model's mass properties are given explicitly in
    /// the body (= principal) frame: Rapier sums collider mass properties with parry, whose
    /// inertia tensors we measured to be unreliable (model/geometry.rs), and a mass
    /// override has to be explicit anyway. Rapier's mass and inertia then equal the model's.
    pub fn new(b: &Boomerang, s: &BodyState, gravity_m_s2: f64, opts: &RapierOptions) -> Self {
        let mut world = PhysicsWorld::new();
        world.gravity = DVec3::new(0.0, 0.0, -gravity_m_s2);
        let ip = &mut world.integration_parameters;
        ip.dt = opts.dt_s;
        ip.num_solver_iterations = 1; // one substep: forces are recomputed every step
        ip.num_internal_stabilization_iterations = opts.contact_iterations;
        ip.num_internal_pgs_iterations = opts.contact_iterations;
        ip.max_ccd_substeps = if opts.ccd { 1 } else { 0 };
        ip.normalized_max_linear_velocity = 1e6;
        ip.friction_model = match opts.ground_friction {
            GroundFriction::RapierSimplified => FrictionModel::Simplified,
            _ => FrictionModel::Coulomb,
        };
        let mut builder = RigidBodyBuilder::dynamic()
            .pose(Pose::from_parts(to_glam(&s.pos_m), to_glam_q(&s.attitude)))
            .linvel(to_glam(&s.vel_m_s))
            .angvel(to_glam(&s.attitude.transform_vector(&s.omega_body_rad_s)))
            .linear_damping(0.0)
            .angular_damping(0.0)
            .can_sleep(false)
            .allow_fast_rotation(true)
            .ccd_enabled(opts.ccd)
            .gyroscopic_forces_enabled(opts.gyro == GyroMode::Native);
        let i = b.inertia_principal_kg_m2;
        builder = builder.additional_mass_properties(MassProperties::new(
            DVec3::ZERO,
            b.mass_kg,
            DVec3::new(i.x, i.y, i.z),
        ));
        let body = world.bodies.insert(builder.build());
        // Massless contact shapes: the pieces' hulls and the ballast spheres.
        let hulls = b.pieces.iter().map(|p| {
            let pts: Vec<DVec3> = p.vertices_body_m.iter().map(to_glam).collect();
            ColliderBuilder::convex_hull(&pts).expect("validated pieces have positive volume")
        });
        let balls = b
            .ballast_body
            .iter()
            .map(|&(pos, radius, _mass)| ColliderBuilder::ball(radius).translation(to_glam(&pos)));
        let hooks = match opts.ground_friction {
            GroundFriction::Patch => ActiveHooks::MODIFY_SOLVER_CONTACTS,
            _ => ActiveHooks::empty(),
        };
        let restitution = poisson_restitution(opts);
        let rapier_restitution = if restitution.is_some() {
            0.0
        } else {
            opts.restitution
        };
        let shapes = hulls
            .chain(balls)
            .map(|shape| {
                let c = shape
                    .density(0.0)
                    .friction(opts.friction)
                    .restitution(rapier_restitution)
                    .active_hooks(hooks)
                    .build();
                world
                    .colliders
                    .insert_with_parent(c, body, &mut world.bodies)
            })
            .collect();
        let bodies = &mut world.bodies;
        bodies[body].recompute_mass_properties_from_colliders(&world.colliders);
        let ground = world.colliders.insert(
            ColliderBuilder::halfspace(rapier3d_f64::na::Unit::new_unchecked(DVec3::Z))
                .friction(opts.friction)
                .restitution(rapier_restitution)
                .build(),
        );
        // vertices_3d lists each planform corner's top, then its bottom.
        let faces = b
            .pieces
            .iter()
            .map(|p| {
                let v = &p.vertices_body_m;
                [0, 1].map(|k| v.iter().skip(k).step_by(2).copied().collect())
            })
            .collect();
        RapierWorld {
            world,
            body,
            stored_shapes: Vec::new(),
            contact_shapes_on: true,
            shapes,
            ground,
            faces,
            ground_friction: opts.ground_friction,
            friction: opts.friction,
            restitution,
            normal_impulse_scale: 1.0,
            impact_pending: false,
            locate_touchdown: opts.locate_touchdown && opts.gyro == GyroMode::Accurate,
            mass_kg: b.mass_kg,
            inertia_body_kg_m2: b.inertia_principal_kg_m2,
        }
    }

    /// The halfspace pairs are in Rapier's narrow phase at every step, however high the
    /// body: 4.5 µs a step with the shapes, 2.1 µs with them disabled (measured in flight).
    /// They are taken out of the world rather than disabled: Rapier treats a disabled
    /// collider of a moved body as removed again at every step (an allocation a step).
    /// They carry no mass, so this changes nothing until they touch.
    pub fn set_contact_shapes(&mut self, on: bool) {
        if on == self.contact_shapes_on {
            return;
        }
        let w = &mut self.world;
        if on {
            self.shapes = self
                .stored_shapes
                .drain(..)
                .map(|c| w.colliders.insert_with_parent(c, self.body, &mut w.bodies))
                .collect();
        } else {
            for h in self.shapes.drain(..) {
                if let Some(c) = w.remove_collider(h) {
                    self.stored_shapes.push(c);
                }
            }
        }
        self.contact_shapes_on = on;
    }

    /// Rapier's inertia tensor about its c.m., body frame (row-major 3×3).
    pub fn inertia_tensor_body(&self) -> [[f64; 3]; 3] {
        let rb = &self.world.bodies[self.body];
        let m = rb
            .mass_properties()
            .local_mprops
            .reconstruct_inertia_matrix();
        let c = m.to_cols_array_2d();
        [
            [c[0][0], c[1][0], c[2][0]],
            [c[0][1], c[1][1], c[2][1]],
            [c[0][2], c[1][2], c[2][2]],
        ]
    }

    /// Rapier's mass and principal moments (sorted), for checking against the model.
    pub fn mass_properties(&self) -> (f64, Vector3<f64>) {
        let rb = &self.world.bodies[self.body];
        let mp = &rb.mass_properties().local_mprops;
        let i = mp.principal_inertia();
        let mut m = [i.x, i.y, i.z];
        m.sort_by(f64::total_cmp);
        (mp.mass(), Vector3::new(m[0], m[1], m[2]))
    }

    /// One Rapier step with whatever forces are set (for benchmarks).
    pub fn step(&mut self) {
        self.world.step();
    }

    /// Rapier quietly disables ("quarantines") a body whose pose or velocity went
    /// non-finite: turn that into an error with the time.
    fn check_enabled(&self, t_s: f64) -> Result<(), SimError> {
        if self.world.bodies[self.body].is_enabled() {
            Ok(())
        } else {
            Err(SimError::Quarantined {
                t_s,
                what: "Rapier disabled the body (a non-finite pose or velocity)".into(),
            })
        }
    }

    /// Put the body at a state (its origin is the c.m.: the mass properties are local).
    fn place(&mut self, s: &BodyState) {
        let rb = &mut self.world.bodies[self.body];
        rb.set_position(
            Pose::from_parts(to_glam(&s.pos_m), to_glam_q(&s.attitude)),
            true,
        );
        rb.set_linvel(to_glam(&s.vel_m_s), true);
        rb.set_angvel(
            to_glam(&s.attitude.transform_vector(&s.omega_body_rad_s)),
            true,
        );
    }

    fn pose(&self) -> (Vector3<f64>, UnitQuaternion<f64>) {
        let rb = &self.world.bodies[self.body];
        (from_glam(&rb.center_of_mass()), from_glam_q(rb.rotation()))
    }
}

/// Ground friction of the faces lying on the ground (see [`GroundFriction::Patch`]).
impl RapierWorld {
    /// The (piece, face) pairs lying on the ground at the body's pose.
    fn faces_on_ground(&self) -> Vec<(usize, usize)> {
        let (pos, att) = self.pose();
        let mut out = Vec::new();
        for (piece, faces) in self.faces.iter().enumerate() {
            for (k, face) in faces.iter().enumerate() {
                let z = |v: &Vector3<f64>| pos.z + att.transform_vector(v).z;
                if face.iter().all(|v| z(v) <= FACE_ON_GROUND_M) {
                    out.push((piece, k));
                }
            }
        }
        out
    }

    /// Rapier's step; with patch friction the faces lying on the ground are given the
    /// patch's friction impulse first and then solved by Rapier without friction. (Friction
    /// after Rapier's normal solve fed back unstably into it: its pitching moment about the
    /// c.m. is balanced by the normal forces only if Rapier sees it.)
    fn step_world(&mut self) {
        let faces = match (self.ground_friction, self.contact_shapes_on) {
            (GroundFriction::Patch, true) => self.faces_on_ground(),
            _ => Vec::new(),
        };
        if faces.is_empty() {
            self.world.step();
            return;
        }
        let colliders: Vec<ColliderHandle> = faces.iter().map(|f| self.shapes[f.0]).collect();
        self.patch_friction(&faces, &colliders);
        let hooks = FrictionlessFaces {
            colliders: &colliders,
        };
        self.world.step_with_events(&hooks, &());
    }

    /// Where within the coming steps a located touchdown falls (`touchdown_within`): only
    /// in accurate mode with touchdowns located, from a step without contact and not
    /// already carried to one.
    fn touch_ahead(
        &self,
        model: &RigidBoomerang,
        s: &BodyState,
        acc: &Vector3<f64>,
        h: f64,
        was_in_contact: bool,
    ) -> Option<f64> {
        (self.locate_touchdown && !was_in_contact && !self.impact_pending)
            .then(|| touchdown_within(model, s, acc, h))
            .flatten()
    }

    /// The free flight carried `delta` by RK4 to a located touch, left just clear of the
    /// ground (Rapier solves a separated, speculative contact rigidly, a penetrating one
    /// softly over several steps) and placed in Rapier; the next step is the impact.
    fn carry_to_touch(
        &mut self,
        model: &RigidBoomerang,
        env: &Environment,
        (s, inflow): (&mut BodyState, &mut InflowState),
        e1: &AeroEval,
        delta: f64,
        evals: &mut u64,
    ) {
        let (mut s1, inflow1) = free_flight_rk4(model, env, s, inflow, e1, delta, evals);
        s1.pos_m.z += (TOUCH_GAP_M - model.lowest_point(&s1.pos_m, &s1.attitude).z).max(0.0);
        (*s, *inflow) = (s1, inflow1);
        self.place(s);
        self.impact_pending = true;
    }

    /// Poisson's restitution after an impact step solved inelastically (the compression):
    /// a normal impulse e P_n at the compression impulse's point, with Coulomb friction of
    /// budget μ e P_n that stops the contact point's slip if it can and else slides against
    /// it (an implicit step: Routh's end state when the slip keeps its direction or stops,
    /// not when it reverses). The compression impulse P and its point come from the change
    /// of Rapier's velocities (against `linvel_expected` and the angular velocity
    /// `angvel_set` it was given): P = m Δv, r × P = I Δω with r on the ground.
    fn add_restitution(
        &mut self,
        e: f64,
        linvel_expected: &Vector3<f64>,
        angvel_set: &Vector3<f64>,
    ) {
        self.normal_impulse_scale = 1.0 + e;
        let (pos, att) = self.pose();
        let rb = &mut self.world.bodies[self.body];
        let (v, w) = (from_glam(&rb.linvel()), from_glam(&rb.angvel()));
        let rot = att.to_rotation_matrix();
        let inertia = rot.matrix()
            * Matrix3::from_diagonal(&self.inertia_body_kg_m2)
            * rot.matrix().transpose();
        let inv_i = rot.matrix()
            * Matrix3::from_diagonal(&self.inertia_body_kg_m2.map(|i| 1.0 / i))
            * rot.matrix().transpose();
        let p = (v - linvel_expected) * self.mass_kg;
        let a = inertia * (w - angvel_set);
        // (A NaN impulse is no impact either.)
        let pressed = p.z > 0.0;
        if !pressed || e == 0.0 {
            return;
        }
        // The point on the ground (z = 0) of the line through which P acts.
        let foot = p.cross(&a) / p.norm_squared();
        let r = foot + p * ((-pos.z - foot.z) / p.z);
        let cross = r.cross_matrix();
        let mobility = Matrix3::identity() / self.mass_kg - cross * inv_i * cross;
        let normal = e * p.z;
        let slip = v + w.cross(&r) + mobility.column(2) * normal;
        let k_tt = mobility.fixed_view::<2, 2>(0, 0).into_owned();
        let Some(k_inv) = k_tt.try_inverse() else {
            return;
        };
        let stick = -(k_inv * slip.xy());
        let budget = self.friction * normal;
        let friction = if stick.norm() <= budget {
            stick
        } else {
            stick * (budget / stick.norm())
        };
        let j = Vector3::new(friction.x, friction.y, normal);
        rb.set_linvel(to_glam(&(v + j / self.mass_kg)), true);
        rb.set_angvel(to_glam(&(w + inv_i * r.cross(&j))), true);
    }

    /// The friction impulse of the faces `faces` (Rapier's `colliders`) at the step's
    /// start: the normal impulse Rapier gave them in the step before spread uniformly over
    /// them, the slip state of the body at the ground, the implicit Coulomb step of
    /// `contact_patch`.
    fn patch_friction(&mut self, faces: &[(usize, usize)], colliders: &[ColliderHandle]) {
        let normal_impulse: f64 = colliders
            .iter()
            .filter_map(|c| self.world.contact_pair(*c, self.ground))
            .flat_map(|p| p.solver_manifolds())
            .flat_map(|m| m.points.iter())
            .map(|p| p.data.impulse)
            .sum::<f64>()
            * std::mem::replace(&mut self.normal_impulse_scale, 1.0);
        if !(normal_impulse > 0.0) {
            return;
        }
        let (pos, att) = self.pose();
        let polygons = faces.iter().map(|&(piece, k)| {
            ground_polygon(self.faces[piece][k].iter().map(|v| att.transform_vector(v)))
        });
        let patch = Patch {
            polygons: polygons.collect(),
        };
        let rot = att.to_rotation_matrix();
        let inv_i = rot.matrix()
            * Matrix3::from_diagonal(&self.inertia_body_kg_m2.map(|i| 1.0 / i))
            * rot.matrix().transpose();
        let (m, height) = (self.mass_kg, pos.z);
        // The wrench of an impulse (F_x, F_y, M_z) at the ground below the c.m.
        let kick = |p: &Vector3<f64>| {
            let dv = Vector3::new(p.x, p.y, 0.0) / m;
            (dv, inv_i * Vector3::new(height * p.y, -height * p.x, p.z))
        };
        // The slip state: the velocity of the body's point below the c.m. at the ground
        // and the spin about the vertical.
        let slip = |v: &Vector3<f64>, w: &Vector3<f64>| {
            Vector3::new(v.x - height * w.y, v.y + height * w.x, w.z)
        };
        let mobility = Matrix3::from_columns(&[0, 1, 2].map(|k| {
            let (dv, dw) = kick(&Vector3::ith(k, 1.0));
            slip(&dv, &dw)
        }));
        let rb = &mut self.world.bodies[self.body];
        let (v, w) = (from_glam(&rb.linvel()), from_glam(&rb.angvel()));
        let (p, _) = friction_impulse(
            &patch,
            &mobility,
            &slip(&v, &w),
            self.friction * normal_impulse,
        );
        let (dv, dw) = kick(&p);
        rb.set_linvel(to_glam(&(v + dv)), true);
        rb.set_angvel(to_glam(&(w + dw)), true);
    }
}

/// A face's corners (relative to the c.m., world frame) projected on the ground,
/// counter-clockwise seen from above.
fn ground_polygon(corners: impl Iterator<Item = Vector3<f64>>) -> Vec<nalgebra::Vector2<f64>> {
    let mut p: Vec<_> = corners.map(|v| nalgebra::Vector2::new(v.x, v.y)).collect();
    let twice_area: f64 = (0..p.len()).map(|i| p[i].perp(&p[(i + 1) % p.len()])).sum();
    if twice_area < 0.0 {
        p.reverse();
    }
    p
}

/// RK4 over one step for attitude, body angular velocity and the dynamic inflow states,
/// the translation advanced along v + a s meanwhile. Returns the new attitude, body
/// angular velocity and inflow states.
#[allow(clippy::too_many_arguments)]
fn rotate_rk4(
    b: &RigidBoomerang,
    env: &Environment,
    s: &BodyState,
    e1: &AeroEval,
    inflow0: &InflowState,
    acc_world: &Vector3<f64>,
    h: f64,
    evals: &mut u64,
) -> (UnitQuaternion<f64>, Vector3<f64>, InflowState) {
    let i = &b.inertia_kg_m2;
    let q0 = *s.attitude.quaternion();
    let w0 = s.omega_body_rad_s;
    let l0 = Vector3::from(inflow0.to_array());
    let stage = |q: Quaternion<f64>, w: Vector3<f64>, l: Vector3<f64>, dt: f64, evals: &mut u64| {
        let st = BodyState {
            pos_m: s.pos_m + s.vel_m_s * dt + 0.5 * acc_world * dt * dt,
            vel_m_s: s.vel_m_s + acc_world * dt,
            attitude: UnitQuaternion::from_quaternion(q),
            omega_body_rad_s: w,
        };
        *evals += 1;
        let e = aero_eval(b, &st, env, None, Some(&InflowState::from_array(l.into())));
        (
            quaternion_dot(&q, &w),
            omega_dot(i, &w, &e.wrench.torque_nm),
            Vector3::from(e.inflow_rate.to_array()),
        )
    };
    let k1 = (
        quaternion_dot(&q0, &w0),
        omega_dot(i, &w0, &e1.wrench.torque_nm),
        Vector3::from(e1.inflow_rate.to_array()),
    );
    let half = 0.5 * h;
    let k2 = stage(
        q0 + k1.0 * half,
        w0 + k1.1 * half,
        l0 + k1.2 * half,
        half,
        evals,
    );
    let k3 = stage(
        q0 + k2.0 * half,
        w0 + k2.1 * half,
        l0 + k2.2 * half,
        half,
        evals,
    );
    let k4 = stage(q0 + k3.0 * h, w0 + k3.1 * h, l0 + k3.2 * h, h, evals);
    let q = q0 + (k1.0 + k2.0 * 2.0 + k3.0 * 2.0 + k4.0) * (h / 6.0);
    let w = w0 + (k1.1 + k2.1 * 2.0 + k3.1 * 2.0 + k4.1) * (h / 6.0);
    let l = l0 + (k1.2 + k2.2 * 2.0 + k3.2 * 2.0 + k4.2) * (h / 6.0);
    (
        UnitQuaternion::from_quaternion(q),
        w,
        InflowState::from_array(l.into()),
    )
}

/// The loads at a step start must be finite; with a quasi-steady inflow a non-finite load
/// is the momentum balance failing (as `rigid` reports it), not the step.
fn check_loads(t_s: f64, env: &Environment, w: &Wrench) -> Result<(), SimError> {
    let finite = w
        .force_n
        .iter()
        .chain(w.torque_nm.iter())
        .all(|x| x.is_finite());
    if !finite && crate::body::equations::quasi_steady_inflow(env) {
        return Err(crate::body::equations::balance_error(
            env,
            t_s,
            "the aerodynamic load non-finite",
        ));
    }
    check_finite(t_s, "the aerodynamic force", &w.force_n)?;
    check_finite(t_s, "the aerodynamic torque", &w.torque_nm)
}

/// The angular velocity after the rotation's RK4 stages: with a quasi-steady inflow a
/// non-finite one is, almost always, a stage where the momentum balance failed.
fn check_omega(t_s: f64, env: &Environment, v: &Vector3<f64>) -> Result<(), SimError> {
    if !v.iter().all(|x| x.is_finite()) && crate::body::equations::quasi_steady_inflow(env) {
        return Err(crate::body::equations::balance_error(
            env,
            t_s,
            "the body angular velocity non-finite after the step's RK4 stages; if the balance holds at every state, the step was too long: try a smaller `dt_s`",
        ));
    }
    check_finite(t_s, "the body angular velocity", v)
}

fn check_finite(t_s: f64, what: &str, v: &Vector3<f64>) -> Result<(), SimError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(SimError::NonFinite {
            t_s,
            what: format!("{what} is [{}, {}, {}] (a fixed step too long for this spin and loads goes unstable: try a smaller `dt_s`; with a quasi-steady inflow, the momentum balance may have no solution here, as the `model` rigid names)", v.x, v.y, v.z),
        })
    }
}

/// Fly a launch in Rapier until the body rests after landing, `after_landing_s` has passed
/// since the first contact, or t_max.
pub fn fly(
    b: &Boomerang,
    launch: &Launch,
    env: &Environment,
    opts: &RapierOptions,
) -> Result<Flight, SimError> {
    fly_compiled(&RigidBoomerang::new(b), b, launch, env, opts)
}

/// As [`fly`] with the rigid-body model already built (`model` must be `b`'s).
pub fn fly_compiled(
    model: &RigidBoomerang,
    b: &Boomerang,
    launch: &Launch,
    env: &Environment,
    opts: &RapierOptions,
) -> Result<Flight, SimError> {
    let _warm = crate::aero::inflow::WarmScope::open();
    let l = physical_launch(model, launch);
    let (h, mut evals) = (opts.dt_s, 1u64);
    // State at step start. In accurate mode `s.vel_m_s` is the full-step velocity estimate
    // and Rapier holds the half-step one.
    let (mut rw, mut s, mut inflow, e0) = start_flight(model, b, &l, env, opts)?;
    let mut rec = Recorder::new(model, env, &l, &s);
    let mut impact = Impact::default();
    let (mut rest_since, mut step_end_t): (Option<f64>, Option<f64>) = (None, None);
    let (mut step, mut was_in_contact, mut in_free_flight, mut handed_over) =
        (0u64, false, false, false);
    let mut t = 0.0;
    let stop = loop {
        crate::interrupt::check(t)?;
        let t1 = t + h;
        let s_before = s;
        // Wrench at the step start (the first RK4 stage).
        let (e1, acc) = step_loads(model, env, (&s, &inflow), step, e0, &mut evals, t)?;
        // Free flight by RK4 until a step would end within CONTACT_SHAPES_MARGIN_M of the
        // ground; from that step on (a step or two before the first contact) Rapier's
        // leapfrog steps the body, so its second-order error acts over those steps only.
        let candidate = (opts.free_flight_rk4 && !handed_over)
            .then(|| free_flight_rk4(model, env, &s, &inflow, &e1, h, &mut evals))
            .filter(|(s1, _)| clear_of_ground(model, s1));
        handed_over |= opts.free_flight_rk4 && candidate.is_none();
        if let Some((s1, inflow1)) = candidate {
            // Nothing can touch within the step: Rapier's body takes RK4's result.
            (s, inflow, in_free_flight, t) = (s1, inflow1, true, t1);
            step += 1;
            if rec.free_step(&mut rw, &s, t1, h)? >= l.t_max_s - 0.5 * h {
                break StopReason::TimeLimit;
            }
            continue;
        }
        step += 1;
        if let Some(delta) = rw.touch_ahead(model, &s, &acc, h, was_in_contact) {
            // Carry the free flight to the touch; the next step is Rapier's impact.
            rw.carry_to_touch(model, env, (&mut s, &mut inflow), &e1, delta, &mut evals);
            (in_free_flight, t) = (true, t + delta);
            if book_touch(&mut impact, &mut rec, model, &s, t) && opts.after_landing_s == 0.0 {
                step_end_t = Some(t);
                break StopReason::Landed;
            }
            continue;
        }
        let mut rotation = Rotation {
            model,
            env,
            s: &mut s,
            s_before: &s_before,
            e1: &e1,
            inflow: &mut inflow,
            acc: &acc,
            h,
            evals: &mut evals,
        };
        let (linvel, linvel_expected, omega_after_impulse) =
            rw.step_from(&mut rotation, opts, &mut in_free_flight, &impact, t1)?;
        // In contact = a contact impulse acted in this step (the velocity is not the free
        // kick); Rapier's pairs alone would say so up to 2 cm before touching.
        let contact = (linvel - linvel_expected).norm() > 1e-9 * (1.0 + linvel.norm());
        let touched = touchdown(&mut impact, model, &s, &s_before, &acc, (t, h), contact);
        let motion = StepMotion {
            s: &s,
            s_before: &s_before,
            linvel: &linvel,
            linvel_expected: &linvel_expected,
            omega_after_impulse: &omega_after_impulse,
            h,
        };
        rec.see(&s, impact.first_contact_t_s.is_none());
        if let Some((t_land, s_land)) = touched {
            rec.push(t_land, &s_land, true);
            if opts.after_landing_s == 0.0 {
                (s, step_end_t) = (s_land, Some(t_land));
                break StopReason::Landed;
            }
        }
        book_contact(&mut impact, model, env, &motion, contact, was_in_contact);
        was_in_contact = contact;
        rec.row_if_due(t1, h, &s, contact);
        t = t1;
        let time_limit = (t1 >= l.t_max_s - 0.5 * h).then_some(StopReason::TimeLimit);
        if let Some(why) = after_landing(&mut impact, &mut rest_since, &s, t1, opts).or(time_limit)
        {
            break why;
        }
    };
    rec.end_at(step_end_t.unwrap_or(t), &s, was_in_contact);
    impact.steps = step;
    Ok(rec.flight(opts, stop, evals, impact))
}

/// The loads at a step's start, counted as one more evaluation.
fn eval_counted(
    evals: &mut u64,
    model: &RigidBoomerang,
    s: &BodyState,
    env: &Environment,
    inflow: &InflowState,
) -> AeroEval {
    *evals += 1;
    aero_eval(model, s, env, None, Some(inflow))
}

/// Whether a state is far enough from the ground for RK4's free flight (no contact shape
/// can touch within the step).
fn clear_of_ground(model: &RigidBoomerang, s: &BodyState) -> bool {
    model.lowest_point(&s.pos_m, &s.attitude).z > CONTACT_SHAPES_MARGIN_M
}

/// What a Rapier flight records as it steps: its rows (on the output clock) and extremes.
struct Recorder<'a> {
    model: &'a RigidBoomerang,
    env: &'a Environment,
    start: [f64; 3],
    rows: Vec<crate::flight::record::Row>,
    clock: OutputClock,
    extremes: StepExtremes,
}

impl<'a> Recorder<'a> {
    fn new(model: &'a RigidBoomerang, env: &'a Environment, l: &Launch, s0: &BodyState) -> Self {
        let start = l.position_m;
        Recorder {
            model,
            env,
            start,
            rows: vec![row(model, 0.0, s0, env, &start, None, false)],
            clock: OutputClock::new(l.output_interval_for(true)),
            extremes: StepExtremes::default(),
        }
    }

    /// The flight recorded.
    fn flight(self, opts: &RapierOptions, stop: StopReason, evals: u64, impact: Impact) -> Flight {
        Flight {
            model: flight_name(opts).into(),
            rows: self.rows,
            stop,
            rhs_evals_total: evals,
            step_cuts: 0,
            start_m: self.start,
            impact: Some(impact),
            step_extremes: self.extremes,
            landing_rule: Default::default(),
        }
    }

    /// The state's height and range, and with `nutation` its nutation, into the extremes.
    fn see(&mut self, s: &BodyState, nutation: bool) {
        self.extremes.see(&s.pos_m.into(), &self.start);
        if nutation {
            let n = nutation_rad(self.model, &s.omega_body_rad_s);
            self.extremes.see_nutation(n.to_degrees());
        }
    }

    fn push(&mut self, t_s: f64, s: &BodyState, contact: bool) {
        let r = row(
            self.model,
            t_s,
            s,
            self.env,
            &self.start,
            self.rows.last(),
            contact,
        );
        self.rows.push(r);
    }

    /// A step of RK4's free flight ending at `t1`: checked, handed to Rapier's body and
    /// recorded. Returns `t1`.
    fn free_step(
        &mut self,
        rw: &mut RapierWorld,
        s: &BodyState,
        t1: f64,
        h: f64,
    ) -> Result<f64, SimError> {
        check_finite(t1, "the position", &s.pos_m)?;
        check_omega(t1, self.env, &s.omega_body_rad_s)?;
        rw.place(s);
        self.see(s, true);
        self.row_if_due(t1, h, s, false);
        Ok(t1)
    }

    /// The last row at `t_end`, unless the clock already wrote it.
    fn end_at(&mut self, t_end: f64, s: &BodyState, contact: bool) {
        if self.rows.last().map(|r| r.t_s) != Some(t_end) {
            self.push(t_end, s, contact);
        }
    }

    /// A row at the step's end `t1` if the output clock is due.
    fn row_if_due(&mut self, t1: f64, h: f64, s: &BodyState, contact: bool) {
        if self.clock.step_due(t1, h) {
            self.push(t1, s, contact);
        }
    }
}

fn flight_name(opts: &RapierOptions) -> &'static str {
    match opts.gyro {
        GyroMode::Accurate => "rapier",
        GyroMode::Native => "rapier-native",
    }
}

/// Penetration and the first contact: where the undisturbed flight from the step start
/// first touches (its time and state), the first time the body touches or a contact
/// impulse acts. `(t, h)`: the step's start and length.
fn touchdown(
    impact: &mut Impact,
    model: &RigidBoomerang,
    s: &BodyState,
    s_before: &BodyState,
    acc: &Vector3<f64>,
    (t, h): (f64, f64),
    contact: bool,
) -> Option<(f64, BodyState)> {
    // Only near the ground is the lowest point needed (and worth its cost).
    let lowest_z = if s.pos_m.z > model.bound_radius_m {
        f64::INFINITY
    } else {
        model.lowest_point(&s.pos_m, &s.attitude).z
    };
    impact.max_penetration_m = impact.max_penetration_m.max(-lowest_z);
    if impact.first_contact_t_s.is_some() || !(contact || lowest_z <= 0.0) {
        return None;
    }
    let (delta, s_land, p) = first_contact(model, s_before, acc, h);
    impact.first_contact_t_s = Some(t + delta);
    impact.first_contact_point_m = Some([p.x, p.y, 0.0]);
    impact.first_contact_cm_m = Some([s_land.pos_m.x, s_land.pos_m.y, s_land.pos_m.z]);
    Some((t + delta, s_land))
}

/// The motion over one Rapier step, as the contact bookkeeping reads it.
struct StepMotion<'a> {
    s: &'a BodyState,
    s_before: &'a BodyState,
    linvel: &'a Vector3<f64>,
    linvel_expected: &'a Vector3<f64>,
    omega_after_impulse: &'a Vector3<f64>,
    h: f64,
}

/// Count separate contacts, the energy Rapier's push-out adds and the largest energy a
/// contact impulse added.
fn book_contact(
    impact: &mut Impact,
    model: &RigidBoomerang,
    env: &Environment,
    m: &StepMotion,
    contact: bool,
    was_in_contact: bool,
) {
    if contact && !was_in_contact {
        impact.contacts += 1;
    }
    // Rapier pushes penetrations out by moving the body, not through its velocity: the
    // displacement not explained by the velocity. Its potential energy is booked apart.
    let push = (m.s.pos_m - m.s_before.pos_m) - m.h * m.linvel;
    if push.z > 0.0 {
        impact.position_correction_j += model.mass_kg * env.gravity_m_s2 * push.z;
    }
    if contact {
        let gain = contact_energy_gain(
            model,
            m.linvel,
            m.omega_after_impulse,
            m.linvel_expected,
            &m.s_before.omega_body_rad_s,
        );
        impact.max_energy_gain_in_contact_j = impact.max_energy_gain_in_contact_j.max(gain);
    }
}

/// After the first contact: the body at rest for `REST_WINDOW_S`, or `after_landing_s`
/// elapsed, ends the flight.
fn after_landing(
    impact: &mut Impact,
    rest_since: &mut Option<f64>,
    s: &BodyState,
    t1: f64,
    opts: &RapierOptions,
) -> Option<StopReason> {
    let tl = impact.first_contact_t_s?;
    let at_rest = s.vel_m_s.norm() < REST_SPEED_M_S && s.omega_body_rad_s.norm() < REST_OMEGA_RAD_S;
    *rest_since = if at_rest {
        rest_since.or(Some(t1))
    } else {
        None
    };
    if let Some(tr) = rest_since.filter(|tr| t1 - tr >= REST_WINDOW_S) {
        impact.rest_t_s = Some(tr);
        impact.rest_position_m = Some([s.pos_m.x, s.pos_m.y, s.pos_m.z]);
        return Some(StopReason::AtRest);
    }
    (t1 - tl >= opts.after_landing_s).then_some(StopReason::AfterLandingLimit)
}

/// The world, the state at release, the dynamic inflow states (zero and unused for the
/// other inflow models), the first wrench and the acceleration; in accurate mode Rapier is
/// given the half-step velocity.
fn start_flight(
    model: &RigidBoomerang,
    b: &Boomerang,
    l: &Launch,
    env: &Environment,
    opts: &RapierOptions,
) -> Result<(RapierWorld, BodyState, InflowState, AeroEval), SimError> {
    let s = initial_state(model, l);
    let mut rw = RapierWorld::new(b, &s, env.gravity_m_s2, opts);
    let inflow = if env.settings.inflow == InflowModel::PittPetersDynamic {
        initial_inflow(model, &s, env)
    } else {
        InflowState::default()
    };
    let e0 = aero_eval(model, &s, env, None, Some(&inflow));
    check_loads(0.0, env, &e0.wrench)?;
    let gravity = Vector3::new(0.0, 0.0, -env.gravity_m_s2);
    let acc = s.attitude.transform_vector(&e0.wrench.force_n) / model.mass_kg + gravity;
    if opts.gyro == GyroMode::Accurate {
        let rb = &mut rw.world.bodies[rw.body];
        rb.set_linvel(to_glam(&(s.vel_m_s - 0.5 * opts.dt_s * acc)), true);
    }
    Ok((rw, s, inflow, e0))
}

/// Whether the body may touch the ground within the next few steps (its contact shapes
/// must then be in the world).
fn near_ground(model: &RigidBoomerang, s: &BodyState, h: f64) -> bool {
    s.pos_m.z - model.bound_radius_m
        < CONTACT_SHAPES_MARGIN_M
            + 4.0 * h * (s.vel_m_s.norm() + s.omega_body_rad_s.norm() * model.bound_radius_m)
}

/// The first contact is where the undisturbed flight from the last contact-free state
/// first reaches z = 0 (t + δ, by bisection on its lowest point): the reference
/// integrator's landing event, independent of how early Rapier's contact acts. Returns δ,
/// the state there and the touching point.
fn first_contact(
    model: &RigidBoomerang,
    s_before: &BodyState,
    acc: &Vector3<f64>,
    h: f64,
) -> (f64, BodyState, Vector3<f64>) {
    let gap = |d: f64| {
        let f = free_flight(s_before, acc, d);
        model.lowest_point(&f.pos_m, &f.attitude)
    };
    // Rapier's contact can act up to about a step before the touch: search the undisturbed
    // flight up to four steps ahead.
    let reach = 4.0 * h;
    let delta = if gap(reach).z > 0.0 {
        h
    } else {
        let (mut lo, mut hi) = (0.0, reach);
        for _ in 0..50 {
            let mid = 0.5 * (lo + hi);
            if gap(mid).z > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        hi
    };
    (delta, free_flight(s_before, acc, delta), gap(delta))
}

/// The loads at the start of step `step` (the flight's first, `e0`, already evaluated;
/// checked finite) and the c.m. acceleration they and gravity give.
fn step_loads(
    model: &RigidBoomerang,
    env: &Environment,
    (s, inflow): (&BodyState, &InflowState),
    step: u64,
    e0: AeroEval,
    evals: &mut u64,
    t: f64,
) -> Result<(AeroEval, Vector3<f64>), SimError> {
    let e1 = match step {
        0 => e0,
        _ => eval_counted(evals, model, s, env, inflow),
    };
    check_loads(t, env, &e1.wrench)?;
    let acc = s.attitude.transform_vector(&e1.wrench.force_n) / model.mass_kg
        + Vector3::new(0.0, 0.0, -env.gravity_m_s2);
    Ok((e1, acc))
}

/// A located touch at `t` seen by the recorder and, if no contact is booked yet, booked as
/// the first (time, point, c.m.) and recorded. Returns whether it was booked.
fn book_touch(
    impact: &mut Impact,
    rec: &mut Recorder,
    model: &RigidBoomerang,
    s: &BodyState,
    t: f64,
) -> bool {
    rec.see(s, impact.first_contact_t_s.is_none());
    if impact.first_contact_t_s.is_some() {
        return false;
    }
    let p = model.lowest_point(&s.pos_m, &s.attitude);
    impact.first_contact_t_s = Some(t);
    impact.first_contact_point_m = Some([p.x, p.y, 0.0]);
    impact.first_contact_cm_m = Some(s.pos_m.into());
    rec.push(t, s, true);
    true
}

/// Where within a step of length `h` the undisturbed flight from `s` (contact-free, its
/// lowest point above the ground) first touches: δ by bisection on the lowest point, or
/// None if it stays clear.
fn touchdown_within(
    model: &RigidBoomerang,
    s: &BodyState,
    acc: &Vector3<f64>,
    h: f64,
) -> Option<f64> {
    let gap = |d: f64| {
        let f = free_flight(s, acc, d);
        model.lowest_point(&f.pos_m, &f.attitude).z
    };
    // Rapier's speculative contact acts in the step before a touch (it brakes the body
    // to close only part of the gap): look two steps ahead.
    let ahead = 2.0 * h;
    let reach = ahead * (1.0 + s.vel_m_s.norm() + s.omega_body_rad_s.norm() * model.bound_radius_m);
    if s.pos_m.z - model.bound_radius_m > reach || gap(0.0) <= 0.0 || gap(ahead) > 0.0 {
        return None;
    }
    let (mut lo, mut hi) = (0.0, ahead);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if gap(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(hi)
}

/// The kinetic energy a contact impulse added: it acts on the velocities Rapier saw (its
/// half-step velocity after the force kick, and the angular velocity at the step start),
/// at a fixed pose.
fn contact_energy_gain(
    model: &RigidBoomerang,
    linvel: &Vector3<f64>,
    omega_after_impulse: &Vector3<f64>,
    linvel_expected: &Vector3<f64>,
    omega_before: &Vector3<f64>,
) -> f64 {
    let e_rot = |w: &Vector3<f64>| 0.5 * w.dot(&model.inertia_kg_m2.component_mul(w));
    let kinetic = |v: &Vector3<f64>| 0.5 * model.mass_kg * v.norm_squared();
    kinetic(linvel) + e_rot(omega_after_impulse) - kinetic(linvel_expected) - e_rot(omega_before)
}

/// What the rotation update after a Rapier step reads and writes.
struct Rotation<'a> {
    model: &'a RigidBoomerang,
    env: &'a Environment,
    /// The state being advanced (pose from Rapier, rotation from RK4).
    s: &'a mut BodyState,
    s_before: &'a BodyState,
    e1: &'a AeroEval,
    inflow: &'a mut InflowState,
    acc: &'a Vector3<f64>,
    h: f64,
    evals: &'a mut u64,
}

/// Each blade element's force (body frame) at its point, and the torque about the c.m.
/// (body frame) those forces leave out of the elements' wrenches: the pitching moments and
/// the offset of the reversed-flow load point. Applied together they carry the summed
/// wrench of `rigid::aero_eval` at the same state. Pure.
pub fn element_loads(
    model: &RigidBoomerang,
    s: &BodyState,
    env: &Environment,
    inflow: &InflowState,
) -> (Vec<(Vector3<f64>, Vector3<f64>)>, Vector3<f64>) {
    let mut residual_body = Vector3::zeros();
    if !env.aero {
        return (Vec::new(), residual_body);
    }
    let vel_air = air_velocity_body(s, env);
    let conditions = element_conditions(model, s, env, inflow);
    let forces = model
        .aero
        .elements
        .iter()
        .map(|el| {
            let we = element_wrench_in(
                el,
                &model.aero.profiles,
                &vel_air,
                &s.omega_body_rad_s,
                env.density_kg_m3,
                &conditions,
            );
            residual_body += we.torque_nm - el.pos_body_m.cross(&we.force_n);
            (we.force_n, el.pos_body_m)
        })
        .collect();
    (forces, residual_body)
}

impl RapierWorld {
    /// Sets this step's forces on the body (summed, or element by element) and, in
    /// accurate mode, the true angular velocity (returned, world frame) for the contacts.
    fn apply_wrench(
        &mut self,
        model: &RigidBoomerang,
        env: &Environment,
        opts: &RapierOptions,
        s: &BodyState,
        w1: &Wrench,
        inflow: &InflowState,
    ) -> Option<Vector3<f64>> {
        let r = s.attitude;
        let force_world = r.transform_vector(&w1.force_n);
        let rb = &mut self.world.bodies[self.body];
        rb.reset_forces(true);
        rb.reset_torques(true);
        match opts.force_application {
            ForceApplication::Summed => {
                rb.add_force(to_glam(&force_world), true);
                if opts.gyro == GyroMode::Native {
                    rb.add_torque(to_glam(&r.transform_vector(&w1.torque_nm)), true);
                }
            }
            ForceApplication::PerElement => {
                let (forces, residual_body) = element_loads(model, s, env, inflow);
                for (force_body, point_body) in &forces {
                    let p = s.pos_m + r.transform_vector(point_body);
                    rb.add_force_at_point(
                        to_glam(&r.transform_vector(force_body)),
                        to_glam(&p),
                        true,
                    );
                }
                rb.add_torque(to_glam(&r.transform_vector(&residual_body)), true);
                let extra = env.extra_torque_world.map(|f| f(s)).unwrap_or_default();
                if opts.gyro == GyroMode::Accurate {
                    // Rotation is integrated here: take the element torques back out.
                    let aero_torque = r.transform_vector(&w1.torque_nm) - extra;
                    rb.add_torque(to_glam(&(-aero_torque)), true);
                } else {
                    rb.add_torque(to_glam(&extra), true);
                }
            }
        }
        match opts.gyro {
            GyroMode::Accurate => {
                // Rapier sees the true angular velocity (for contacts); the attitude it
                // computes is replaced after the step.
                let set = r.transform_vector(&s.omega_body_rad_s);
                rb.set_angvel(to_glam(&set), true);
                Some(set)
            }
            GyroMode::Native => None,
        }
    }

    /// One step of Rapier's from `st.s` under the step-start wrench `st.e1` (Rapier's
    /// velocity first put half a step behind if the step before was RK4's free flight),
    /// then the rotation. Returns Rapier's linear velocity, the one expected without a
    /// contact (the free kick), and the angular velocity after any contact impulse.
    fn step_from(
        &mut self,
        st: &mut Rotation,
        opts: &RapierOptions,
        in_free_flight: &mut bool,
        impact: &Impact,
        t1: f64,
    ) -> Result<(Vector3<f64>, Vector3<f64>, Vector3<f64>), SimError> {
        let (model, env, h, acc) = (st.model, st.env, st.h, *st.acc);
        let from_free_flight = std::mem::take(in_free_flight);
        let touched_before = impact.first_contact_t_s.is_some();
        if from_free_flight {
            // Back to Rapier's leapfrog: it holds the velocity half a step behind.
            let rb = &mut self.world.bodies[self.body];
            rb.set_linvel(to_glam(&(st.s.vel_m_s - 0.5 * h * acc)), true);
        }
        let angvel_set = self.apply_wrench(model, env, opts, st.s, &st.e1.wrench, st.inflow);
        self.set_contact_shapes(
            !opts.cull_contact_shapes || touched_before || near_ground(model, st.s, h),
        );
        let linvel_expected = from_glam(&self.world.bodies[self.body].linvel()) + acc * h;
        self.step_world();
        let impact_step = std::mem::take(&mut self.impact_pending);
        if let (true, Some(e), Some(set)) = (impact_step, self.restitution, angvel_set) {
            self.add_restitution(e, &linvel_expected, &set);
        }
        let (linvel, omega_after_impulse) = self.advance_rotation(st, t1, angvel_set)?;
        Ok((linvel, linvel_expected, omega_after_impulse))
    }

    /// After Rapier's step: the pose from Rapier and, in accurate mode, the rotation by
    /// RK4 from the step start with any contact impulse applied first (a splitting that
    /// keeps contacts dissipative). Returns Rapier's linear velocity and the angular
    /// velocity after the impulse.
    fn advance_rotation(
        &mut self,
        st: &mut Rotation,
        t1: f64,
        angvel_set: Option<Vector3<f64>>,
    ) -> Result<(Vector3<f64>, Vector3<f64>), SimError> {
        self.check_enabled(t1)?;
        let rb = &self.world.bodies[self.body];
        let (pos, att) = self.pose();
        let linvel = from_glam(&rb.linvel());
        let angvel = from_glam(&rb.angvel());
        check_finite(t1, "the Rapier position", &pos)?;
        check_finite(t1, "the Rapier velocity", &linvel)?;
        st.s.pos_m = pos;
        st.s.attitude = att;
        let mut omega_after_impulse = st.s_before.omega_body_rad_s;
        match angvel_set {
            Some(set) => {
                // Contact impulses changed Rapier's angular velocity by (angvel − set) at
                // the step start; RK4 carries the result over the step.
                let kick = angvel - set;
                let mut start_state = *st.s_before;
                let mut e_start = *st.e1;
                if kick.norm() > 1e-12 * (1.0 + set.norm()) {
                    start_state.omega_body_rad_s +=
                        st.s_before.attitude.inverse_transform_vector(&kick);
                    omega_after_impulse = start_state.omega_body_rad_s;
                    *st.evals += 1;
                    e_start = aero_eval(st.model, &start_state, st.env, None, Some(st.inflow));
                }
                let (q1, w_next, inflow_next) = rotate_rk4(
                    st.model,
                    st.env,
                    &start_state,
                    &e_start,
                    st.inflow,
                    st.acc,
                    st.h,
                    st.evals,
                );
                *st.inflow = inflow_next;
                self.world.bodies[self.body].set_rotation(to_glam_q(&q1), true);
                st.s.attitude = q1;
                st.s.omega_body_rad_s = w_next;
                st.s.vel_m_s = linvel + 0.5 * st.h * st.acc;
            }
            None => {
                st.s.omega_body_rad_s = att.inverse_transform_vector(&angvel);
                st.s.vel_m_s = linvel;
            }
        }
        check_omega(t1, st.env, &st.s.omega_body_rad_s)?;
        Ok((linvel, omega_after_impulse))
    }
}

/// One RK4 step of the full equations (13 states, or 16 with the dynamic inflow) from `s`
/// with its aerodynamics `e1`: the adapter's free flight far from the ground.
fn free_flight_rk4(
    model: &RigidBoomerang,
    env: &Environment,
    s: &BodyState,
    inflow: &InflowState,
    e1: &AeroEval,
    h: f64,
    evals: &mut u64,
) -> (BodyState, InflowState) {
    let y0: [f64; 16] = crate::body::equations::pack_n(s, inflow);
    let dynamic = env.settings.inflow == InflowModel::PittPetersDynamic;
    let f = |y: &[f64; 16], evals: &mut u64| -> [f64; 16] {
        *evals += 1;
        let st = crate::body::equations::unpack(y);
        let inf = InflowState::from_array([y[13], y[14], y[15]]);
        let e = aero_eval(model, &st, env, None, Some(&inf));
        crate::body::equations::rhs_from_eval(model, y, env, &e)
    };
    let add = |y: &[f64; 16], k: &[f64; 16], c: f64| -> [f64; 16] {
        let mut out = *y;
        for i in 0..16 {
            out[i] += c * k[i];
        }
        out
    };
    let k1 = crate::body::equations::rhs_from_eval(model, &y0, env, e1);
    let k2 = f(&add(&y0, &k1, 0.5 * h), evals);
    let k3 = f(&add(&y0, &k2, 0.5 * h), evals);
    let k4 = f(&add(&y0, &k3, h), evals);
    let mut y1 = y0;
    for i in 0..16 {
        y1[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    let s1 = crate::body::equations::unpack(&y1);
    let inflow1 = if dynamic {
        InflowState::from_array([y1[13], y1[14], y1[15]])
    } else {
        *inflow
    };
    (s1, inflow1)
}

/// The state `dt` after `s` in free flight: constant acceleration, rotation at the current
/// angular velocity (used only inside one step, to place the first contact).
fn free_flight(s: &BodyState, acc: &Vector3<f64>, dt: f64) -> BodyState {
    BodyState {
        pos_m: s.pos_m + s.vel_m_s * dt + 0.5 * acc * dt * dt,
        vel_m_s: s.vel_m_s + acc * dt,
        attitude: s.attitude * UnitQuaternion::from_scaled_axis(s.omega_body_rad_s * dt),
        omega_body_rad_s: s.omega_body_rad_s,
    }
}

// ---- glam ↔ nalgebra, in one place ----

fn to_glam(v: &Vector3<f64>) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}
fn from_glam(v: &DVec3) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}
fn to_glam_q(q: &UnitQuaternion<f64>) -> DQuat {
    DQuat::from_xyzw(q.i, q.j, q.k, q.w)
}
fn from_glam_q(q: &DQuat) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q.w, q.x, q.y, q.z))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flight::launch::{hess_default, Launch};

    /// A non-finite velocity handed to Rapier gets the body quarantined; the check the
    /// flight loop runs after every step reports it with the time.
    #[test]
    fn a_quarantined_body_is_reported() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("boomerangs/hess-6402.toml");
        let b = Boomerang::load(&path).unwrap();
        let l = Launch::resolve(&hess_default(), std::path::Path::new("test")).unwrap();
        let s = initial_state(&RigidBoomerang::new(&b), &l);
        let mut rw = RapierWorld::new(&b, &s, 9.8, &RapierOptions::default());
        rw.world.step();
        assert!(rw.check_enabled(0.1).is_ok());
        rw.world.bodies[rw.body].set_linvel(DVec3::new(f64::NAN, 0.0, 0.0), true);
        rw.world.step();
        match rw.check_enabled(0.2) {
            Err(SimError::Quarantined { t_s, .. }) => assert_eq!(t_s, 0.2),
            other => panic!("expected a quarantine error, got {other:?}"),
        }
    }

    /// Per-element application carries the summed wrench: every inflow model and
    /// reversed-flow load point, on a Hess-profile body and a polar body with pitching
    /// moments, at a low spin ratio where the retreating blade meets reversed flow.
    #[test]
    fn element_loads_carry_the_summed_wrench() {
        use crate::model::settings::{AeroSettings, ReversedLoad};
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut lf = hess_default();
        lf.spin_rev_s = Some(6.0);
        lf.alpha_deg = Some(8.0);
        let l = Launch::resolve(&lf, std::path::Path::new("test")).unwrap();
        for file in [
            "boomerangs/hess-6402.toml",
            "boomerangs/naca4410-xfoil.toml",
        ] {
            let boomerang = Boomerang::load(&root.join(file)).unwrap();
            let model = RigidBoomerang::new(&boomerang);
            // `pitt-peters-averaged` reads the tables' balance.
            let tables = crate::smoothed::tables::AeroTables::default_mesh_with(
                &boomerang,
                &AeroSettings {
                    inflow: InflowModel::PittPeters,
                    reversed_load: ReversedLoad::Upstream,
                },
            )
            .unwrap();
            let averaged: std::sync::Arc<dyn crate::aero::inflow::AveragedInflow> =
                std::sync::Arc::new(tables);
            let mut s = initial_state(&model, &l);
            s.omega_body_rad_s += Vector3::new(3.0, -2.0, 0.0);
            for inflow_model in InflowModel::ALL {
                for reversed_load in [ReversedLoad::Leading, ReversedLoad::Upstream] {
                    let env = Environment {
                        settings: AeroSettings {
                            inflow: inflow_model,
                            reversed_load,
                        },
                        averaged_inflow: Some(averaged.clone()),
                        ..Environment::from_launch(&l, true)
                    };
                    let inflow = crate::body::equations::initial_inflow(&model, &s, &env);
                    let summed = aero_eval(&model, &s, &env, None, Some(&inflow)).wrench;
                    let (forces, residual) = element_loads(&model, &s, &env, &inflow);
                    let force: Vector3<f64> = forces.iter().map(|(f, _)| f).sum();
                    let torque =
                        residual + forces.iter().map(|(f, p)| p.cross(f)).sum::<Vector3<f64>>();
                    let what = format!("{file}, {inflow_model:?}, {reversed_load:?}");
                    let tol = 1e-12 * (1.0 + summed.force_n.norm());
                    assert!((force - summed.force_n).norm() < tol, "{what}: force");
                    let tol = 1e-12 * (1.0 + summed.torque_nm.norm());
                    assert!((torque - summed.torque_nm).norm() < tol, "{what}: torque");
                }
            }
        }
    }
}
