//! The exact directional derivatives (`Fish::directional_derivative`,
//! forward-mode automatic differentiation of the model's own evaluation)
//! against central differences of the same model, column by column of the
//! Jacobian of dy/dt and of the outputs, against every state and every
//! input, at states of steady swimming, of turning (tail_offset != 0) and
//! with a servo at its voltage limit; and the value parts of the dual
//! evaluation against the f64 evaluation (equal to rounding: num-dual
//! divides by multiplying with the reciprocal, one rounding more than f64's
//! division, so the last bits may differ).
//!
//! # How close central differences can come
//! For a smooth f, D_h = (f(x + h) - f(x - h)) / (2 h) = f'(x) + h^2 f'''(x)
//! / 6 + O(h^4) (truncation), and each evaluation carries a rounding error
//! of at most r = kappa eps F, F the size of the terms that make up f and
//! kappa the growth of rounding through the evaluation (the Cholesky solve
//! adds a factor of about cond(M)); the difference quotient then errs by at
//! most r / h more. The truncation term is measured rather than guessed:
//! D_2h - D_h = h^2 f''' / 2 + O(h^4), three times D_h's own truncation
//! error, so |D_2h - D_h| bounds it with a margin of 3 (the O(h^4) terms are
//! smaller still at these h). The exact derivative must therefore lie within
//!
//! ```text
//! tol = |D_2h - D_h| + kappa eps F / h
//! ```
//!
//! of D_h. Here F is the largest |f| of that unknown at the four points
//! plus the largest |f| of its group (the rates, the forces, ... an unknown
//! that is a small difference of big terms rounds like the big terms), and
//! kappa = 16 cond(M), cond(M) the 2-norm condition number of the mass
//! matrix at the point (computed; 2.4e3 at these states of the default fish,
//! whose reflected rotor inertia J_r = 0.003 kg m2 is small against the
//! head), the growth of relative rounding in the solve (Higham, *Accuracy
//! and Stability of Numerical Algorithms*, 2nd ed., theorem 10.4) with a
//! factor 16 for the operations before and after it. h = 1e-5 max(|x|, 1):
//! near the optimum (3 eps / |f'''|)^(1/3) of a function of unit scale, so
//! both terms are small (the scatter of D_h over h from 3e-6 to 3e-5 was
//! measured to be of the rounding term's size, and D_h to converge to the
//! exact value as h^2 above that).

mod common;

use fish::model::physics::tail::Link;
use fish::model::{Fish, Inputs, Outputs, Params};

/// Every scalar an unknown can be: dy/dt, then the outputs, in groups of
/// one physical kind (each group shares its rounding scale, see the module
/// doc).
fn unknowns(o: &Outputs) -> Vec<Vec<f64>> {
    let mut joints = vec![];
    let mut servo = vec![];
    for j in &o.joints {
        joints.extend([j.theta, j.dtheta, j.theta_ref]);
        let s = &j.servo;
        servo.extend([s.voltage, s.current, s.torque]);
        servo.extend([
            s.electrical_power,
            s.copper_loss,
            s.gear_loss,
            s.friction_loss,
            s.shaft_power,
        ]);
    }
    vec![
        o.state_rate.clone(),
        o.eta
            .iter()
            .chain(o.nu.iter())
            .copied()
            .chain([o.speed])
            .collect(),
        o.reactive.iter().copied().chain([o.drag]).collect(),
        vec![
            o.drag_power,
            o.shed_power,
            o.shaft_power,
            o.electrical_power,
        ],
        o.tail_tip
            .iter()
            .chain(o.tail_tip_velocity.iter())
            .chain(o.last_link_direction.iter())
            .copied()
            .collect(),
        joints,
        servo,
    ]
}

/// The unknowns at state `y` and `inputs`, by an f64 evaluation.
fn eval(fish: &mut Fish, y: &[f64], inputs: &Inputs) -> Vec<Vec<f64>> {
    fish.set_state_unchecked(y);
    fish.evaluate(inputs).expect("evaluates");
    unknowns(fish.outputs())
}

/// The number of states plus the six inputs: the knowns.
fn knowns(fish: &Fish) -> usize {
    fish.state().len() + Inputs::NAMES.len()
}

/// The point moved by `d` along known `k` (a state, then an input).
fn moved(y: &[f64], inputs: &Inputs, k: usize, d: f64) -> (Vec<f64>, Inputs) {
    let (mut y, mut u) = (y.to_vec(), inputs.to_array());
    if k < y.len() {
        y[k] += d;
    } else {
        u[k - y.len()] += d;
    }
    (y, Inputs::from_array(u))
}

/// The value of known `k` at the point.
fn known_value(y: &[f64], inputs: &Inputs, k: usize) -> f64 {
    if k < y.len() {
        y[k]
    } else {
        inputs.to_array()[k - y.len()]
    }
}

/// Checks every column of the Jacobian at the fish's state for `inputs`;
/// returns the largest error / tolerance seen (<= 1 when it passes).
fn check_columns(fish: &mut Fish, inputs: &Inputs, label: &str) -> f64 {
    let y = fish.state().to_vec();
    let eigenvalues = fish
        .mass_matrix(inputs)
        .expect("assembles")
        .symmetric_eigenvalues();
    let cond = eigenvalues.max() / eigenvalues.min();
    assert!(cond > 1.0 && cond < 1e5, "{label}: cond(M) = {cond:e}");
    let kappa = 16.0 * cond;
    fish.evaluate(inputs).expect("evaluates");
    let f64_values = unknowns(fish.outputs());
    let mut worst: f64 = 0.0;
    for k in 0..knowns(fish) {
        // The exact column: the seed e_k.
        let (dy, du) = moved(&vec![0.0; y.len()], &Inputs::CONSTANT, k, 1.0);
        fish.set_state_unchecked(&y);
        let t = fish
            .directional_derivative(inputs, &dy, &du)
            .expect("differentiates");
        // The value parts are the f64 evaluation, to rounding.
        for (g, (dual, plain)) in unknowns(&t.value()).iter().zip(&f64_values).enumerate() {
            let scale = plain.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for (a, b) in dual.iter().zip(plain) {
                assert!(
                    (a - b).abs() <= kappa * f64::EPSILON * scale,
                    "{label}: value {a} of group {g} from the duals, {b} in f64"
                );
            }
        }
        let exact = unknowns(&t.derivative());
        let h = 1e-5 * known_value(&y, inputs, k).abs().max(1.0);
        let at = |d: f64, fish: &mut Fish| {
            let (y, u) = moved(&y, inputs, k, d);
            eval(fish, &y, &u)
        };
        let (p1, m1, p2, m2) = (
            at(h, fish),
            at(-h, fish),
            at(2.0 * h, fish),
            at(-2.0 * h, fish),
        );
        for g in 0..exact.len() {
            let group_scale = [&p1[g], &m1[g], &p2[g], &m2[g]]
                .iter()
                .flat_map(|v| v.iter())
                .fold(0.0f64, |a, v| a.max(v.abs()));
            for i in 0..exact[g].len() {
                let d_h = (p1[g][i] - m1[g][i]) / (2.0 * h);
                let d_2h = (p2[g][i] - m2[g][i]) / (4.0 * h);
                let f = [p1[g][i], m1[g][i], p2[g][i], m2[g][i]]
                    .iter()
                    .fold(0.0f64, |a, v| a.max(v.abs()));
                let tol = (d_2h - d_h).abs() + kappa * f64::EPSILON * (f + group_scale) / h;
                let err = (exact[g][i] - d_h).abs();
                let ratio = err / tol;
                worst = worst.max(ratio);
                assert!(
                    err <= tol,
                    "{label}: d(unknown {g}.{i})/d(known {k}) = {} exact, {d_h} by central \
                     differences (h = {h:e}; |D_2h - D_h| = {:e}, tol {tol:e})",
                    exact[g][i],
                    (d_2h - d_h).abs()
                );
            }
        }
    }
    fish.set_state_unchecked(&y);
    eprintln!("{label}: cond(M) = {cond:.3e}, largest error / tolerance {worst:.3}");
    worst
}

/// Inputs away from the data-sheet voltages (the servo constants are
/// interpolated between 6.0 and 7.4 V and held outside, a kink at each
/// end, where the exact derivative is one-sided and a central difference
/// the mean of both sides).
fn swimming_inputs() -> Inputs {
    Inputs {
        servo_voltage: 6.5,
        ..Inputs::DEFAULT
    }
}

/// A fish after `t` seconds of swimming with `inputs`, tilted in roll and
/// pitch so that no state is zero.
fn swimmer(inputs: &Inputs, t: f64) -> Fish {
    swimmer_with(Fish::new(Params::DEFAULT).expect("valid"), inputs, t)
}

/// `fish` after `t` seconds of swimming with `inputs`, tilted as [`swimmer`].
fn swimmer_with(mut fish: Fish, inputs: &Inputs, t: f64) -> Fish {
    fish.advance(inputs, t).expect("swims");
    let mut y = fish.state().to_vec();
    y[3] += 0.05;
    y[4] -= 0.04;
    fish.set_state(&y, inputs).expect("valid state");
    fish
}

#[test]
fn the_jacobian_of_steady_swimming_is_the_central_differences() {
    let inputs = swimming_inputs();
    let mut fish = swimmer(&inputs, 3.0);
    assert!(check_columns(&mut fish, &inputs, "swimming") <= 1.0);
}

#[test]
fn the_jacobian_of_a_three_link_tail_is_the_central_differences() {
    // The three-link fish of fish3links.fmu (the paper's tail shared
    // equally), whose cond(M) bounds the rounding term that
    // python/tests/test_directional_derivatives.py allows for that archive.
    let inputs = swimming_inputs();
    let links = Link::uniform_tail(&Params::DEFAULT, 3);
    let fish = Fish::with_links(Params::DEFAULT, &links).expect("valid");
    let mut fish = swimmer_with(fish, &inputs, 3.0);
    assert!(check_columns(&mut fish, &inputs, "three links") <= 1.0);
}

#[test]
fn the_jacobian_while_turning_is_the_central_differences() {
    let inputs = Inputs {
        tail_offset: 0.15,
        ballast: 0.01,
        ..swimming_inputs()
    };
    let mut fish = swimmer(&inputs, 2.0);
    assert!(check_columns(&mut fish, &inputs, "turning") <= 1.0);
}

#[test]
fn the_jacobian_at_the_servo_voltage_limit_is_the_central_differences() {
    // Servo 1 pushed 0.2 rad off its reference: Kp e = 200 V/rad * 0.2 rad
    // = 40 V against a 6.5 V supply, deep in saturation (h moves the error
    // by at most 2e-5 rad, the loop voltage by 4e-3 V), so both central
    // difference points are on the saturated branch, where dV/dtheta = 0
    // and dV/dsupply = +-1.
    let inputs = swimming_inputs();
    let mut fish = swimmer(&inputs, 1.0);
    let mut y = fish.state().to_vec();
    fish.evaluate(&inputs).unwrap();
    y[12] = fish.outputs().joint(0).theta_ref + 0.2;
    fish.set_state(&y, &inputs).expect("valid state");
    let v = fish.outputs().joint(0).servo.voltage;
    assert_eq!(v, -inputs.servo_voltage, "servo 1 saturated");
    let (dy, du) = moved(&vec![0.0; y.len()], &Inputs::CONSTANT, y.len() + 2, 1.0);
    let t = fish.directional_derivative(&inputs, &dy, &du).unwrap();
    assert_eq!(t.derivative().joint(0).servo.voltage, -1.0, "dV/dsupply");
    let (dy, du) = moved(&vec![0.0; y.len()], &Inputs::CONSTANT, 12, 1.0);
    let t = fish.directional_derivative(&inputs, &dy, &du).unwrap();
    assert_eq!(t.derivative().joint(0).servo.voltage, 0.0, "dV/dtheta1");
    assert!(check_columns(&mut fish, &inputs, "saturated") <= 1.0);
}

/// Through the C ABI (the layer's test importer) with ideal servos and a
/// clamped head, where a state variable's value differs by interface: in
/// Model Exchange `theta1` is the importer's state (its own derivative
/// against itself is 1, and the reference's does not read it), in
/// Co-Simulation the output of the reference, which follows `tail_offset`
/// with the steering sign -1 (exactly: the offset is added to the fitted
/// angle). The clamped head's rates are 0 whatever the state.
#[test]
fn state_variables_follow_the_interface_with_ideal_servos() {
    use fish::slave::FishSlave;
    use fish::table::Var;
    use fmi_layer::testing::importer::Inst;
    use fmi_sys::fmi2::fmi2Status_fmi2OK as OK;

    let vrs = |vars: &[Var]| vars.iter().map(|v| v.vr()).collect::<Vec<_>>();
    let modes = [Var::IdealServo.vr(), Var::Clamped.vr()];
    let me = Inst::<FishSlave>::new_me("dd-ideal-me");
    assert_eq!(me.set_boolean(&modes, &[1, 1]), OK);
    me.init_me(0.0);
    let unknowns = vrs(&[Var::Theta1, Var::Theta1Ref, Var::DerU]);
    let (s, d) = me.directional_derivative(&unknowns, &[Var::Theta1.vr()], &[1.0]);
    assert_eq!(s, OK, "{:?}", me.messages());
    assert_eq!(d, [1.0, 0.0, 0.0]);
    let cs = Inst::<FishSlave>::new("dd-ideal-cs");
    assert_eq!(cs.set_boolean(&modes, &[1, 1]), OK);
    cs.init(0.0);
    assert_eq!(cs.step(0.0, 0.1), OK);
    let (s, d) = cs.directional_derivative(&unknowns, &[Var::TailOffset.vr()], &[1.0]);
    assert_eq!(s, OK, "{:?}", cs.messages());
    assert_eq!(d, [-1.0, -1.0, 0.0]);
}
