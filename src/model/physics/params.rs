//! Physical parameters of the robotic fish, in SI units.
//!
//! The defaults describe the seed paper's robot (74 cm, 4.5 kg, neutrally
//! buoyant, two tail links, HS-5646WP servos). Where the paper is silent the
//! value is a plausible choice, and its doc comment says why. The FMU's start
//! values are taken from [`Params::DEFAULT`], so the two cannot disagree.

use super::servo::ServoParams;

/// Every physical constant of the model. Plain data: validate with
/// [`Params::validate`] before building a [`Fish`](crate::model::Fish).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// Water density rho \[kg/m3\]. Default 1000 (fresh water, as in a test tank).
    pub water_density: f64,
    /// Gravitational acceleration g \[m/s2\]. Default 9.81.
    pub gravity: f64,
    /// Total mass of the fish at zero ballast \[kg\]. Default 4.5 (paper).
    /// The head's volume is sized so that the fish is neutrally buoyant.
    pub body_mass: f64,
    /// Length of the head, 2a of the prolate spheroid \[m\]. Default 0.44: the
    /// paper's 0.74 m body less the 0.30 m tail.
    pub head_length: f64,
    /// Distance BG of the centre of gravity below the centre of buoyancy \[m\].
    /// Default 0.015: the paper gives none; a battery low in the hull is the
    /// usual way to make a fish robot roll-stable (roll period about 0.7 s).
    pub cg_depth: f64,
    /// Linear roll damping K_p \[N m s/rad\]. Default 0.02 (damping ratio about
    /// 0.1 at the default BG): the paper gives none; fins and appendages damp
    /// roll, which the inviscid spheroid alone would not.
    pub roll_damping: f64,
    /// Linear pitch damping M_q \[N m s/rad\]. Default 0.02, as for roll.
    pub pitch_damping: f64,
    /// Linear damping of surge, sway and heave \[N s/m\]. Default 0: the
    /// quadratic terms dominate at swimming speeds, and a linear term would
    /// break the stride-length scaling of Lighthill theory.
    pub linear_damping: f64,
    /// Pressure-drag coefficient Cd of the head in surge, on the frontal area
    /// pi b^2 \[1\]. Default 0.35 (paper: 0.3 to 0.4 from CFD).
    pub drag_coefficient: f64,
    /// Cross-flow drag coefficient of the head's circular sections \[1\].
    /// Default 1.0 (a circular cylinder at subcritical Reynolds number).
    pub head_cross_flow_coefficient: f64,
    /// Cross-flow drag coefficient of the tail's flat sections \[1\]. Default
    /// 1.0: a flat plate normal to the flow has about 2, but the tail meets
    /// the flow at small incidence over most of the cycle.
    pub tail_drag_coefficient: f64,
    /// Length of tail link 1 (the peduncle) \[m\]. Default 0.15.
    pub link1_length: f64,
    /// Length of tail link 2 (carrying the caudal fin) \[m\]. Default 0.15: the
    /// trailing edge is 0.30 m behind the tail root, as in the notes' example.
    pub link2_length: f64,
    /// Mass of tail link 1 \[kg\]. Default 0.15: one HS-5646WP (61 g) and its
    /// frame.
    pub link1_mass: f64,
    /// Mass of tail link 2 \[kg\]. Default 0.10: the second servo's horn, the
    /// link and the fin.
    pub link2_mass: f64,
    /// Depth (vertical extent) of the tail at the peduncle \[m\]. Default 0.05.
    pub peduncle_depth: f64,
    /// Span (depth) s of the caudal fin at the trailing edge \[m\]. Default
    /// 0.05: the paper gives none. With the data-sheet servo (Kp 200 V/rad,
    /// J_r 0.003 kg m2) the model swims 16.0 cm/s at the paper's 1.1 Hz
    /// (paper: 17.3 cm/s) and peaks at 30.3 cm/s at 2.3 Hz (0.74 m, 6 V;
    /// docs/MODEL.md, section 13). A fit of fin span and rotor inertia to
    /// the paper's two stated speeds moves it to 0.073 m and still misses
    /// both (section 13); 0.05 is kept. A fin of 0.10 m (0.14 L, typical of
    /// fish) peaks at 43 cm/s.
    pub fin_span: f64,
    /// Lighthill's added-mass coefficient beta of the tail sections \[1\],
    /// m = (pi/4) rho s^2 beta. Default 1.0 (Lighthill 1970).
    pub added_mass_coefficient: f64,
    /// Envelope coefficient c1 of the body wave \[1\]. Default 0.002 (paper,
    /// read in SI per the notes).
    pub c1: f64,
    /// Envelope coefficient c2 of the body wave \[1/m\]. Default 0.835 (paper's
    /// 0.00835 1/cm in SI).
    pub c2: f64,
    /// The servos (identical for every joint).
    pub servo: ServoParams,
    /// Head held fixed in a uniform flow (flow tank with a force balance).
    /// Default false (free swimming).
    pub clamped: bool,
    /// Speed of the uniform flow coming from ahead in clamped mode \[m/s\].
    /// Default 0.
    pub flow_speed: f64,
    /// Joints follow their references exactly (prescribed kinematics); the
    /// servo torque reported is the one needed to do so. Default false.
    pub ideal_servo: bool,
    /// Internal integration step of RK4 \[s\] (with `tolerance` = 0).
    /// Default 0.001: the reference setting [`Params::RK4_REFERENCE`] (the
    /// servo loop is the stiffest part, docs/convergence.md).
    pub internal_step: f64,
    /// Relative tolerance of the adaptive integrator (Dormand-Prince 5(4),
    /// src/model/integration/adaptive.rs, its steps ended on the servos'
    /// switches and held within its damping range in the friction band); 0
    /// selects fixed-step RK4 on the grid of `internal_step`. Default 5e-5:
    /// the loosest tolerance measured that meets the accuracy budget at the
    /// five operating points of the step study and at random ones
    /// (BENCHMARKS.md; 1e-4 misses it at one of them).
    pub tolerance: f64,
    /// The largest step of the adaptive integrator \[s\] (unused by RK4).
    /// Default 0.01, a whole default communication step: in the friction
    /// band the step control keeps DOPRI5's steps within its damping range
    /// by the band's stiffness (src/model/equations/implicit.rs), so long
    /// steps need no cap of their own.
    pub max_step: f64,
    /// With `tolerance` > 0: integrate with the linearly implicit
    /// Rosenbrock-W method ROS34PW2 (src/model/integration/rosenbrock.rs), whose
    /// approximate Jacobian holds the servo torques' partial derivatives
    /// (the friction band's stiffness, src/model/equations/implicit.rs), instead of
    /// Dormand-Prince 5(4). It is stable in the friction band at any step,
    /// so `max_step` (which it also obeys) need not stay below DOPRI5's
    /// 3.1 ms limit. Unused when `tolerance` = 0. Default false.
    pub implicit_servos: bool,
    /// With `tolerance` > 0 (and `implicit_servos` false): integrate with
    /// the explicit Dormand-Prince 8(5,3) method DOP853
    /// (src/model/integration/dop853.rs), of order 8, instead of Dormand-Prince 5(4).
    /// Unused when `tolerance` = 0. Default false.
    pub high_order: bool,
}

impl Params {
    /// The seed paper's robot.
    pub const DEFAULT: Params = Params {
        water_density: 1000.0,
        gravity: 9.81,
        body_mass: 4.5,
        head_length: 0.44,
        cg_depth: 0.015,
        roll_damping: 0.02,
        pitch_damping: 0.02,
        linear_damping: 0.0,
        drag_coefficient: 0.35,
        head_cross_flow_coefficient: 1.0,
        tail_drag_coefficient: 1.0,
        link1_length: 0.15,
        link2_length: 0.15,
        link1_mass: 0.15,
        link2_mass: 0.10,
        peduncle_depth: 0.05,
        fin_span: 0.05,
        added_mass_coefficient: 1.0,
        c1: 0.002,
        c2: 0.835,
        servo: ServoParams::HS_5646WP,
        clamped: false,
        flow_speed: 0.0,
        ideal_servo: false,
        internal_step: 0.001,
        tolerance: 5e-5,
        max_step: 0.01,
        implicit_servos: false,
        high_order: false,
    };
}

impl Params {
    /// The reference setting: the default fish integrated by fixed-step
    /// RK4 at 1 ms (`tolerance` 0), the FMU's integrator before the
    /// accuracy budget: within it everywhere (at the servo limit by a
    /// factor of 1.04 only, BENCHMARKS.md), on a fixed grid, so that its
    /// results are the same however a master splits its time.
    pub const RK4_REFERENCE: Params = Params {
        tolerance: 0.0,
        ..Params::DEFAULT
    };
}

impl Default for Params {
    fn default() -> Self {
        Self::DEFAULT
    }
}
