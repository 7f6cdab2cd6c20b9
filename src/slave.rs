//! The fish behind the generic FMI layer: the adapter between the layer's
//! [`Values`] and the model's [`Params`](crate::model::Params), [`Inputs`] and outputs (through
//! the bindings of the table, [`crate::table`]), the step's errors as FMI
//! statuses, and the model's FMU state as bytes.

use crate::model::fish::clock::Clock;
use crate::model::fish::command::CommandHold;
use crate::model::{Fish, Inputs, ModelError};
use crate::table::{TailTable, links2};
use fmi_layer::interface::Interface;
use fmi_layer::model_exchange::{ModelExchange, ModelExchangeHooks, states};
use fmi_layer::slave::{Slave, StepError, Values};
use fmi_layer::variables::{Causality, ModelInfo, ValueReference};
use std::marker::PhantomData;

/// A fish behind the FMI layer: a [`Fish`] whose tail and variables are
/// those of the table `T` (one of [`crate::table`]'s `links<n>::Table`).
#[derive(Debug, Clone)]
pub struct FishSlaveOf<T: TailTable> {
    fish: Fish,
    table: PhantomData<T>,
}

/// fish.fmu's model: the fish with two tail links.
pub type FishSlave = FishSlaveOf<links2::Table>;

/// The cdylib's model: fish.fmu's, or the fish with the number of links
/// `FISH_TAIL_LINKS` named when it was built (build.rs; the packager's
/// `--links`).
#[cfg(feature = "fmi-exports")]
pub(crate) mod exported {
    include!(concat!(env!("OUT_DIR"), "/exported.rs"));
}

/// The inputs at the communication point and their rates (the input
/// derivatives, fmi2SetRealInputDerivatives).
fn inputs_from<T: TailTable>(values: &Values) -> (Inputs, Inputs) {
    let (mut inputs, mut rates) = (Inputs::DEFAULT, Inputs::CONSTANT);
    T::read_inputs(values, &mut inputs);
    T::read_input_derivatives(values, &mut rates);
    (inputs, rates)
}

/// The fish that the parameter values describe.
fn fish_from<T: TailTable>(values: &Values) -> Result<Fish, String> {
    let (params, links) = T::model_from(values);
    Fish::with_links(params, &links).map_err(|e| e.to_string())
}

impl<T: TailTable> FishSlaveOf<T> {
    /// The model inside (for tests and tools that want more than the outputs).
    pub fn fish(&self) -> &Fish {
        &self.fish
    }

    fn new(fish: Fish) -> Self {
        FishSlaveOf {
            fish,
            table: PhantomData,
        }
    }
}

/// A model error as the layer's step error, alike in Co-Simulation and
/// Model Exchange: invalid inputs or parameters are errors; everything
/// else (a non-finite state or derivative, the pitch singularity, a
/// singular mass matrix, a step too long) is a discard, after which the
/// importer may retry with a shorter step.
fn step_error(e: ModelError) -> StepError {
    match e {
        ModelError::InvalidInput(_) | ModelError::InvalidParameter(_) => {
            StepError::Error(e.to_string())
        }
        e => StepError::Discard(e.to_string()),
    }
}

/// Writes the continuous states of Model Exchange into their variables:
/// the state vector y in the order of the table's derivatives. In Model
/// Exchange a state variable is the importer's state, so this overrides
/// what the outputs report where the two differ: the joint angles with
/// ideal servos (the outputs give the references, the states follow them
/// to the integrator's tolerance) and the body velocities of a clamped
/// head (the outputs give zero, the states stay where they were set).
fn write_states<T: TailTable>(y: &[f64], values: &mut Values) {
    for ((_, state), &v) in states(T::info()).zip(y) {
        values.set_real(state, v);
    }
}

/// Bytes of the serialized model: a version, the clock (the time, its
/// carry and the grid origin), the state vector, the servos' held
/// command (a byte 0 for none, or 1, the index of its update instant and
/// one reference per joint) and the adaptive integrator's step proposal (a
/// byte 0 for none, or 1 and the step, finite and >= 0), little-endian
/// (the parameters travel in the Values). Version 2 added the held
/// command, version 3 the clock's carry (the compensated sum of the time,
/// module `model::clock`), version 4 the step proposal
/// ([`Fish::step_proposal`]: the step carried from one advance to the
/// next, without which a restored state would not continue bit for bit).
const SERIAL_VERSION: u32 = 4;

impl<T: TailTable> Slave for FishSlaveOf<T> {
    fn info() -> &'static ModelInfo {
        T::info()
    }

    const MODEL_EXCHANGE: Option<ModelExchangeHooks<Self>> = Some(ModelExchangeHooks::of());

    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;

    /// The model's exact directional derivative ([`Fish::directional_derivative`],
    /// forward-mode automatic differentiation) at the current state and
    /// the inputs in `values`, mapped to and from the variables by the
    /// table's bindings: the seeds on the states go to the state direction
    /// (in the order of the derivatives), those on the inputs to the input
    /// direction (every binding of an input is a plain copy of one field,
    /// so reading a copy of the values with the inputs replaced by their
    /// seeds gives the direction), and every unknown is the derivative
    /// part of its output binding applied to the model's outputs in dual
    /// numbers (so that a binding that rotates or multiplies outputs, such
    /// as the trailing edge's earth-frame position, is differentiated, not
    /// applied to the derivatives), in Model Exchange with the state
    /// variables' own direction, as [`ModelExchange::outputs`] writes the
    /// states. The
    /// time is not read (the dynamics are autonomous), and nothing of the
    /// model changes: the call is a pure query.
    fn directional_derivative(
        &mut self,
        interface: Interface,
        values: &Values,
        _t: f64,
        known: &[ValueReference],
        dv_known: &[f64],
        unknown: &[ValueReference],
        dv_unknown: &mut [f64],
    ) -> Result<(), StepError> {
        if interface == Interface::ModelExchange {
            check_model_exchange(&self.fish)?;
        }
        let (inputs, _) = inputs_from::<T>(values);
        let mut dy = vec![0.0; self.fish.state().len()];
        let mut seeds = values.clone();
        for (vr, v) in (0..).zip(T::info().variables) {
            if v.causality == Causality::Input {
                seeds.set_real(vr, 0.0);
            }
        }
        for (&vr, &d) in known.iter().zip(dv_known) {
            match states(T::info()).position(|(_, state)| state == vr) {
                Some(k) => dy[k] += d,
                None => seeds.set_real(vr, seeds.real(vr) + d),
            }
        }
        let mut du = Inputs::CONSTANT;
        T::read_inputs(&seeds, &mut du);
        let tangent = self
            .fish
            .directional_derivative(&inputs, &dy, &du)
            .map_err(step_error)?;
        let mut out = values.clone();
        T::write_outputs_as(&tangent.outputs, |v| v.eps, &mut out);
        if interface == Interface::ModelExchange {
            write_states::<T>(&dy, &mut out);
        }
        for (&vr, d) in unknown.iter().zip(dv_unknown) {
            *d = out.real(vr);
        }
        Ok(())
    }

    fn initialize(values: &mut Values, start_time: f64) -> Result<Self, String> {
        let mut fish = fish_from::<T>(values)?;
        fish.set_time(start_time);
        let (inputs, _) = inputs_from::<T>(values);
        if fish.params().ideal_servo {
            // The joint states start on the references (the dynamics and
            // the outputs use the references and ignore the joint states
            // with ideal servos, so nothing else changes; a Model Exchange
            // integrator then follows the references from the start).
            fish.place_tail_on_reference(&inputs)
        } else {
            fish.refresh_outputs(&inputs)
        }
        .map_err(|e| e.to_string())?;
        T::write_outputs(fish.outputs(), values);
        Ok(Self::new(fish))
    }

    fn do_step(&mut self, values: &mut Values, _t: f64, h: f64) -> Result<(), StepError> {
        // A step too long for one advance is the model's refusal
        // (ModelError::StepTooLong, before any work): a discard.
        let (inputs, rates) = inputs_from::<T>(values);
        self.fish
            .advance_interpolated(&inputs, &rates, h)
            .map_err(step_error)?;
        T::write_outputs(self.fish.outputs(), values);
        Ok(())
    }

    fn serialize(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&SERIAL_VERSION.to_le_bytes());
        let clock = self.fish.clock();
        out.extend_from_slice(&clock.time().to_le_bytes());
        out.extend_from_slice(&clock.carry().to_le_bytes());
        out.extend_from_slice(&clock.grid_origin().to_le_bytes());
        let y = self.fish.state();
        out.extend_from_slice(&(y.len() as u64).to_le_bytes());
        for v in y {
            out.extend_from_slice(&v.to_le_bytes());
        }
        match self.fish.command() {
            None => out.push(0),
            Some(hold) => {
                out.push(1);
                out.extend_from_slice(&hold.index.to_le_bytes());
                for v in &hold.references {
                    out.extend_from_slice(&v.to_le_bytes());
                }
            }
        }
        match self.fish.step_proposal() {
            None => out.push(0),
            Some(h) => {
                out.push(1);
                out.extend_from_slice(&h.to_le_bytes());
            }
        }
    }

    fn deserialize(bytes: &[u8], values: &Values) -> Result<Self, String> {
        let mut reader = Reader(bytes);
        let version = u32::from_le_bytes(reader.take()?);
        if version != SERIAL_VERSION {
            return Err(format!(
                "fish state version {version}, expected {SERIAL_VERSION}"
            ));
        }
        let time = f64::from_le_bytes(reader.take()?);
        let carry = f64::from_le_bytes(reader.take()?);
        let grid_origin = f64::from_le_bytes(reader.take()?);
        let len = u64::from_le_bytes(reader.take()?);
        let mut fish = fish_from::<T>(values)?;
        if len != fish.state().len() as u64 {
            return Err(format!(
                "fish state of {len} values, expected {}",
                fish.state().len()
            ));
        }
        let mut y = Vec::with_capacity(fish.state().len());
        for _ in 0..len {
            y.push(f64::from_le_bytes(reader.take()?));
        }
        let hold = match reader.take::<1>()?[0] {
            0 => None,
            1 => {
                let index = i64::from_le_bytes(reader.take()?);
                let mut references = Vec::with_capacity(fish.links());
                for _ in 0..fish.links() {
                    references.push(f64::from_le_bytes(reader.take()?));
                }
                Some(CommandHold { index, references })
            }
            other => return Err(format!("held-command flag {other}, expected 0 or 1")),
        };
        let proposal = match reader.take::<1>()?[0] {
            0 => None,
            1 => Some(f64::from_le_bytes(reader.take()?)),
            other => return Err(format!("step-proposal flag {other}, expected 0 or 1")),
        };
        if !reader.0.is_empty() {
            return Err(format!(
                "{} unexpected bytes after the fish state",
                reader.0.len()
            ));
        }
        let clock = Clock::restored(time, carry, grid_origin).ok_or_else(|| {
            format!(
                "the fish state's clock (time {time} s, carry {carry} s, grid origin \
                 {grid_origin} s) is not finite or its carry exceeds an ulp of the time"
            )
        })?;
        fish.restore_clock(clock);
        fish.restore_command(hold).map_err(|e| e.to_string())?;
        fish.restore_step_proposal(proposal)
            .map_err(|e| e.to_string())?;
        let (inputs, _) = inputs_from::<T>(values);
        fish.set_state(&y, &inputs).map_err(|e| e.to_string())?;
        Ok(Self::new(fish))
    }
}

/// Model Exchange: the continuous states are the model's state vector y =
/// \[eta(6), nu(6), theta(2), dtheta(2), phase\] as it is (docs/MODEL.md,
/// section 9.1), the derivatives its right-hand side at the importer's
/// time, states and inputs.
/// Model Exchange integrates the continuous state only: the servos' held
/// command (`servo_command_period` > 0, a discrete state updated at time
/// events) is not offered there, and is refused with a clear error rather
/// than silently replaced by the continuous command.
fn check_model_exchange(fish: &Fish) -> Result<(), StepError> {
    let period = fish.params().servo.command_period;
    if period > 0.0 {
        return Err(StepError::Error(format!(
            "servo_command_period = {period} s holds the servo command between time events, \
             which fish.fmu's Model Exchange does not offer: use Co-Simulation, or \
             servo_command_period = 0"
        )));
    }
    Ok(())
}

impl<T: TailTable> ModelExchange for FishSlaveOf<T> {
    fn continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(self.fish.state());
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        self.fish.set_state_unchecked(x);
    }

    fn derivatives(&mut self, values: &Values, t: f64, dx: &mut [f64]) -> Result<(), StepError> {
        check_model_exchange(&self.fish)?;
        let (inputs, _) = inputs_from::<T>(values);
        self.fish
            .at_time(t, |fish| fish.derivative(&inputs, dx))
            .map_err(step_error)
    }

    fn outputs(&mut self, values: &mut Values, t: f64) -> Result<(), StepError> {
        check_model_exchange(&self.fish)?;
        let (inputs, _) = inputs_from::<T>(values);
        self.fish
            .at_time(t, |fish| fish.evaluate(&inputs))
            .map_err(step_error)?;
        T::write_outputs(self.fish.outputs(), values);
        write_states::<T>(self.fish.state(), values);
        Ok(())
    }
}

/// Reads fixed-size fields from a byte slice, failing on truncation.
struct Reader<'a>(&'a [u8]);

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], String> {
        if self.0.len() < N {
            return Err("truncated fish state".into());
        }
        let (head, rest) = self.0.split_at(N);
        self.0 = rest;
        let mut out = [0u8; N];
        out.copy_from_slice(head);
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Params;
    use crate::model::physics::tail::Link;
    use crate::table::{MODEL_INFO, Var};
    use fmi_layer::variables::Causality;

    fn me_fish(ideal: bool, clamped: bool) -> (FishSlave, Values, Vec<f64>) {
        let mut values = Values::at_start(&MODEL_INFO);
        values.set_boolean(Var::IdealServo.vr(), ideal);
        values.set_boolean(Var::Clamped.vr(), clamped);
        values.set_real(Var::TailOffset.vr(), 0.1);
        values.set_real(Var::Ballast.vr(), 0.02);
        let mut slave = FishSlave::initialize(&mut values, 0.0).expect("valid");
        // The state of a free swimmer, also for the clamped head (whose
        // states stay where an importer sets them; their derivatives are 0).
        let mut swimmer = Fish::new(Params {
            ideal_servo: ideal,
            ..Params::DEFAULT
        })
        .expect("valid");
        let (inputs, _) = inputs_from::<links2::Table>(&values);
        swimmer.advance(&inputs, 0.7).expect("swims");
        let mut y = swimmer.state().to_vec();
        y[3] += 0.05;
        y[4] -= 0.04;
        slave.set_continuous_states(&y);
        (slave, values, y)
    }

    #[test]
    fn model_exchange_queries_leave_the_serialized_state_as_it_was() {
        // The derivatives and outputs at a time other than the fish's
        // clock (fmi2SetTime then fmi2GetDerivatives or fmi2GetReal) are
        // queries: the serialized FMU state is byte-identical after them.
        let (mut slave, mut values, _) = me_fish(false, false);
        let mut before = Vec::new();
        slave.serialize(&mut before);
        let mut dx = vec![0.0; slave.fish.state().len()];
        slave
            .derivatives(&values, 1.25, &mut dx)
            .expect("evaluates");
        slave.outputs(&mut values, 1.5).expect("evaluates");
        let mut after = Vec::new();
        slave.serialize(&mut after);
        assert_eq!(before, after);
        assert!(dx.iter().any(|&d| d != 0.0));
    }

    #[test]
    fn a_held_servo_command_is_refused_in_model_exchange() {
        let mut values = Values::at_start(&MODEL_INFO);
        values.set_real(Var::ServoCommandPeriod.vr(), 0.02);
        let mut slave = FishSlave::initialize(&mut values, 0.0).expect("valid in CS");
        let mut dx = vec![0.0; slave.fish.state().len()];
        let err = slave
            .derivatives(&values, 0.0, &mut dx)
            .expect_err("refused");
        assert!(
            matches!(&err, StepError::Error(m) if m.contains("servo_command_period")),
            "{err:?}"
        );
        assert!(slave.outputs(&mut values, 0.0).is_err());
    }

    #[test]
    fn the_state_vector_is_the_models_and_each_derivative_its_rate() {
        // States in the order of the derivatives: der(name) of each state,
        // the model's y as it is, and the derivative variables (written
        // from the outputs in CS and ME) its dy/dt component by component.
        let (mut slave, mut values, y) = me_fish(false, false);
        let pairs: Vec<_> = states(&MODEL_INFO).collect();
        assert_eq!(pairs.len(), y.len());
        for &(der, state) in &pairs {
            let (d, s) = (
                &MODEL_INFO.variables[der as usize],
                &MODEL_INFO.variables[state as usize],
            );
            assert_eq!(d.name, format!("der({})", s.name));
        }
        let names: Vec<_> = pairs
            .iter()
            .map(|&(_, s)| MODEL_INFO.variables[s as usize].name)
            .collect();
        assert_eq!(
            names,
            [
                "x", "y", "z", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r", "theta1",
                "theta2", "dtheta1", "dtheta2", "phase"
            ]
        );
        let mut x = vec![0.0; y.len()];
        slave.continuous_states(&mut x);
        assert_eq!(x, y);
        let mut dx = vec![0.0; y.len()];
        slave.derivatives(&values, 0.7, &mut dx).expect("evaluates");
        slave.outputs(&mut values, 0.7).expect("evaluates");
        for (k, &(der, state)) in pairs.iter().enumerate() {
            assert_eq!(values.real(der).to_bits(), dx[k].to_bits(), "der {k}");
            assert_eq!(values.real(state).to_bits(), y[k].to_bits(), "state {k}");
        }
        // The phase advances at 2 pi tbf.
        assert_eq!(dx[16], 2.0 * std::f64::consts::PI * Inputs::DEFAULT.tbf);
        // In Co-Simulation the derivative variables are dy/dt at the end of
        // the step, as the outputs are.
        let mut cs_values = Values::at_start(&MODEL_INFO);
        let mut cs = FishSlave::initialize(&mut cs_values, 0.0).expect("valid");
        cs.do_step(&mut cs_values, 0.0, 0.05).expect("steps");
        let (mut me, _, _) = me_fish(false, false);
        let (inputs, _) = inputs_from::<links2::Table>(&cs_values);
        me.fish.set_state_unchecked(cs.fish.state());
        let mut dy = vec![0.0; y.len()];
        me.fish.derivative(&inputs, &mut dy).expect("evaluates");
        for (k, &(der, _)) in pairs.iter().enumerate() {
            assert_eq!(cs_values.real(der).to_bits(), dy[k].to_bits(), "CS der {k}");
        }
    }

    #[test]
    fn clamped_heads_and_ideal_servos_are_states_with_prescribed_rates() {
        // A clamped head: zero derivatives for eta and nu. Ideal servos:
        // der(theta) the reference's rate, der(dtheta) its acceleration,
        // whatever the joint states are (the references do not read them).
        let (mut slave, values, y) = me_fish(true, true);
        let mut dx = vec![0.0; y.len()];
        slave.derivatives(&values, 0.7, &mut dx).expect("evaluates");
        assert!(dx[..12].iter().all(|&d| d == 0.0), "{dx:?}");
        let mut moved = y.clone();
        for v in &mut moved[12..16] {
            *v += 0.3;
        }
        slave.set_continuous_states(&moved);
        let mut dx_moved = vec![0.0; y.len()];
        slave
            .derivatives(&values, 0.7, &mut dx_moved)
            .expect("evaluates");
        assert_eq!(dx, dx_moved);
        let mut values = values;
        slave.outputs(&mut values, 0.7).expect("evaluates");
        // The reference's rate is the output joint rate, here the derivative.
        let o = slave.fish.outputs();
        assert_eq!(dx[12], o.joint(0).dtheta);
        assert_eq!(dx[13], o.joint(1).dtheta);
        assert!(dx[12] != 0.0 && dx[13] != 0.0);
    }

    #[test]
    fn the_declared_dependencies_cover_every_state_and_input_that_matters() {
        // For every derivative and output with a dependency list: moving a
        // state or an input outside its list leaves it bit for bit as it
        // was, in every mode of the head and the servos.
        use fmi_layer::variables::Dependencies;
        let inputs = [
            (Var::Tbf, 1.2),
            (Var::Wavelength, 0.8),
            (Var::ServoVoltage, 6.5),
            (Var::AmplitudeScale, 1.1),
            (Var::TailOffset, 0.15),
            (Var::Ballast, 0.03),
        ];
        let pairs: Vec<_> = states(&MODEL_INFO).collect();
        for (ideal, clamped) in [(false, false), (true, false), (false, true), (true, true)] {
            let (mut slave, values, y) = me_fish(ideal, clamped);
            // Everything the model computes at (y, values).
            let evaluate = |slave: &mut FishSlave, y: &[f64], values: &Values| {
                slave.set_continuous_states(y);
                let mut dx = vec![0.0; y.len()];
                slave.derivatives(values, 0.7, &mut dx).expect("evaluates");
                let mut out = values.clone();
                slave.outputs(&mut out, 0.7).expect("evaluates");
                (dx, out)
            };
            let (dx0, out0) = evaluate(&mut slave, &y, &values);
            let mut checked = 0;
            for (vr, v) in (0u32..).zip(MODEL_INFO.variables) {
                let Dependencies::On(list) = v.depends_on else {
                    continue;
                };
                let is_derivative = v.derivative.is_some();
                if !(is_derivative || v.causality == Causality::Output) {
                    continue;
                }
                let read = |dx: &[f64], out: &Values| match pairs.iter().position(|&(d, _)| d == vr)
                {
                    Some(k) => dx[k],
                    None => out.real(vr),
                };
                let base = read(&dx0, &out0);
                for (k, &(_, state)) in pairs.iter().enumerate() {
                    if list.contains(&state) {
                        continue;
                    }
                    let mut moved = y.clone();
                    moved[k] += 0.01 * (1.0 + moved[k].abs());
                    let (dx, out) = evaluate(&mut slave, &moved, &values);
                    assert_eq!(
                        read(&dx, &out).to_bits(),
                        base.to_bits(),
                        "{} depends on state {} (ideal {ideal}, clamped {clamped})",
                        v.name,
                        MODEL_INFO.variables[state as usize].name
                    );
                    checked += 1;
                }
                for &(input, value) in &inputs {
                    if list.contains(&input.vr()) {
                        continue;
                    }
                    let mut moved = values.clone();
                    moved.set_real(input.vr(), value);
                    let (dx, out) = evaluate(&mut slave, &y, &moved);
                    assert_eq!(
                        read(&dx, &out).to_bits(),
                        base.to_bits(),
                        "{} depends on input {} (ideal {ideal}, clamped {clamped})",
                        v.name,
                        input.variable().name
                    );
                    checked += 1;
                }
            }
            assert!(checked > 300, "{checked}");
        }
    }

    #[test]
    fn model_exchange_evaluations_fail_as_co_simulation_steps_do() {
        // The pitch singularity and a non-finite derivative are discards
        // (the integrator may retry elsewhere); an invalid input is an
        // error; a failed evaluation leaves the outputs as they were.
        let (mut slave, mut values, y) = me_fish(false, false);
        let mut dx = vec![0.0; y.len()];
        let mut pitched = y.clone();
        pitched[4] = std::f64::consts::FRAC_PI_2;
        slave.set_continuous_states(&pitched);
        let e = slave.derivatives(&values, 1.0, &mut dx).unwrap_err();
        assert!(
            matches!(e, StepError::Discard(ref m) if m.contains("pitch")),
            "{e:?}"
        );
        let before = slave.fish.outputs().clone();
        assert!(matches!(
            slave.outputs(&mut values, 1.0),
            Err(StepError::Discard(_))
        ));
        assert_eq!(*slave.fish.outputs(), before);
        let mut fast = y.clone();
        fast[6] = 1e200;
        slave.set_continuous_states(&fast);
        assert!(matches!(
            slave.derivatives(&values, 1.0, &mut dx),
            Err(StepError::Discard(_))
        ));
        slave.set_continuous_states(&y);
        let mut bad = values.clone();
        bad.set_real(Var::Wavelength.vr(), -1.0);
        assert!(matches!(
            slave.derivatives(&bad, 1.0, &mut dx),
            Err(StepError::Error(ref m)) if m.contains("wavelength")
        ));
        slave
            .derivatives(&values, 1.0, &mut dx)
            .expect("valid again");
    }

    #[test]
    fn a_serialized_state_carries_the_held_servo_command() {
        // Saved between two update instants (T_u = 20 ms, saved at 30 ms),
        // the state restores the held command: both runs go on bit for bit.
        let mut values = Values::at_start(&MODEL_INFO);
        values.set_real(Var::ServoCommandPeriod.vr(), 0.02);
        values.set_real(Var::Tbf.vr(), 2.0);
        let mut a = FishSlave::initialize(&mut values, 0.0).unwrap();
        for k in 0..3 {
            a.do_step(&mut values, 0.01 * k as f64, 0.01).unwrap();
        }
        let mut bytes = vec![];
        a.serialize(&mut bytes);
        let mut b = FishSlave::deserialize(&bytes, &values).unwrap();
        assert_eq!(a.fish.command(), b.fish.command());
        assert!(a.fish.command().is_some());
        let mut vb = values.clone();
        for k in 3..6 {
            a.do_step(&mut values, 0.01 * k as f64, 0.01).unwrap();
            b.do_step(&mut vb, 0.01 * k as f64, 0.01).unwrap();
        }
        assert_eq!(a.fish.state(), b.fish.state());
        // A flag other than 0 or 1 is refused.
        let mut bad = vec![];
        FishSlave::initialize(&mut Values::at_start(&MODEL_INFO), 0.0)
            .unwrap()
            .serialize(&mut bad);
        let last = bad.len() - 1;
        bad[last] = 2;
        assert!(FishSlave::deserialize(&bad, &values).is_err());
    }

    #[test]
    fn start_values_are_the_models_defaults() {
        let values = Values::at_start(&MODEL_INFO);
        let p = Params::DEFAULT;
        assert_eq!(
            links2::Table::model_from(&values),
            (p, Link::two_link_tail(&p).to_vec())
        );
        let (inputs, rates) = inputs_from::<links2::Table>(&values);
        assert_eq!(inputs, Inputs::DEFAULT);
        assert_eq!(rates, Inputs::CONSTANT);
    }
}
