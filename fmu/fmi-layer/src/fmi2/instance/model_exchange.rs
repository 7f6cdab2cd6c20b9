//! The Model Exchange functions of an [`Instance`] (FMI 2.0.4, chapter 3):
//! the mode changes, the time, the continuous states, their derivatives
//! and nominals, the event indicators and the event iteration. They reach
//! the model through its [`ModelExchangeHooks`] ([`Slave::MODEL_EXCHANGE`]);
//! the call table lets them run only on a Model Exchange instance, which
//! only a model with hooks can create.

use super::*;

/// A model's evaluation error as a fault of the call: a discard keeps the
/// state (the importer may retry elsewhere), an error moves to Error.
fn model_fault(what: &str, t: f64, e: StepError) -> Fault {
    match e {
        StepError::Discard(m) => Fault::discard(format!("{what} at t = {t:?} discarded: {m}")),
        StepError::Error(m) => Fault::error(format!("{what} at t = {t:?} failed: {m}")),
    }
}

impl<S: Slave> Instance<S> {
    fn hooks() -> Outcome<ModelExchangeHooks<S>> {
        S::MODEL_EXCHANGE.ok_or_else(|| {
            Fault::error("internal error: a Model Exchange call on a model without Model Exchange")
        })
    }

    /// The state variable of x[k], for messages.
    fn state_name(k: usize) -> &'static str {
        crate::model_exchange::states(S::info())
            .nth(k)
            .and_then(|(_, state)| S::info().variables.get(state as usize))
            .map_or("?", |v| v.name)
    }

    fn check_nx(&self, what: &str, n: usize) -> Outcome<()> {
        if n == self.nx {
            Ok(())
        } else {
            Err(Fault::error(format!(
                "{what} = {n}, but the model has {} continuous state(s) \
                 (ModelStructure/Derivatives)",
                self.nx
            )))
        }
    }

    fn model(&self) -> Outcome<&S> {
        self.slave.as_ref().ok_or_else(|| {
            Fault::error("no model: the instance failed before fmi2ExitInitializationMode built it")
        })
    }

    /// The model and values to evaluate: in Initialization mode the ones
    /// [`Slave::initialize`] builds on a copy of the values (kept until the
    /// next change), else the instance's.
    fn evaluated(&mut self) -> Outcome<(&S, &Values)> {
        if self.state == State::InitializationMode {
            if self.init_model.is_none() {
                let mut copy = self.values.clone();
                let model = S::initialize(&mut copy, self.start_time)
                    .map_err(|e| Fault::error(format!("cannot compute the initial model: {e}")))?;
                self.init_cache = Some(copy);
                self.init_model = Some(Box::new(model));
            }
            if let (Some(m), Some(v)) = (&self.init_model, &self.init_cache) {
                return Ok((m, v));
            }
        }
        let model = self.slave.as_ref().ok_or_else(|| {
            Fault::error("no model: the instance failed before fmi2ExitInitializationMode built it")
        })?;
        Ok((model, &self.values))
    }

    /// Computes the model's outputs at the current time, states and inputs
    /// into `derived`, unless they are up to date.
    pub(super) fn refresh_derived(&mut self) -> Outcome<()> {
        if self.derived_valid {
            return Ok(());
        }
        let h = Self::hooks()?;
        let derived = self.derived.get_or_insert_with(|| self.values.clone());
        derived.assign(&self.values);
        let model = self
            .slave
            .as_mut()
            .ok_or_else(|| Fault::error("no model"))?;
        (h.outputs)(model, derived, self.time)
            .map_err(|e| model_fault("the outputs", self.time, e))?;
        self.derived_valid = true;
        Ok(())
    }

    /// fmi2EnterEventMode.
    pub fn enter_event_mode(&mut self) -> Status {
        Self::status(self.run(Call::EnterEventMode, |i| {
            i.state = State::EventMode;
            Ok(())
        }))
    }

    /// fmi2EnterContinuousTimeMode.
    pub fn enter_continuous_time_mode(&mut self) -> Status {
        Self::status(self.run(Call::EnterContinuousTimeMode, |i| {
            i.state = State::ContinuousTimeMode;
            Ok(())
        }))
    }

    /// fmi2NewDiscreteStates: one step of the event iteration, on copies of
    /// the model and the values that are kept only if the model's update
    /// succeeds and its answer is sound (a next event time finite and not
    /// in the past).
    pub fn new_discrete_states(&mut self) -> Result<EventUpdate, Status> {
        self.run(Call::NewDiscreteStates, |i| {
            let h = Self::hooks()?;
            let mut model = i.model()?.clone();
            let mut values = i.values.clone();
            let t = i.time;
            let update = (h.update_discrete_states)(&mut model, &mut values, t)
                .map_err(|m| Fault::error(format!("the event update at t = {t:?} failed: {m}")))?;
            if let Some(te) = update.next_event_time
                && !(te.is_finite() && te >= t)
            {
                return Err(Fault::error(format!(
                    "the model's next event time {te:?} is not a finite time from t = {t:?} on"
                )));
            }
            i.slave = Some(model);
            i.values = values;
            i.changed();
            Ok(update)
        })
    }

    /// fmi2CompletedIntegratorStep: the model's
    /// [`completed_integrator_step`](crate::model_exchange::ModelExchange::completed_integrator_step)
    /// at the current time, which becomes the last successful time.
    pub fn completed_integrator_step(
        &mut self,
        _no_set_fmu_state_prior: bool,
    ) -> Result<CompletedStep, Status> {
        self.run(Call::CompletedIntegratorStep, |i| {
            let h = Self::hooks()?;
            let t = i.time;
            let Some(model) = i.slave.as_mut() else {
                return Err(Fault::error(
                    "internal error: no model in Continuous-time mode",
                ));
            };
            let step = (h.completed_integrator_step)(model, &i.values, t).map_err(|m| {
                Fault::error(format!(
                    "the completed integrator step at t = {t:?} failed: {m}"
                ))
            })?;
            i.last_successful_time = t;
            Ok(step)
        })
    }

    /// fmi2SetTime: any finite time.
    pub fn set_time(&mut self, t: f64) -> Status {
        Self::status(self.run(Call::SetTime, |i| {
            if !t.is_finite() {
                return Err(Fault::error(format!(
                    "time = {t:?} rejected: not a finite number; the time stays {:?}",
                    i.time
                )));
            }
            if t.to_bits() != i.time.to_bits() {
                i.time = t;
                i.changed();
            }
            Ok(())
        }))
    }

    /// fmi2SetContinuousStates: exactly nx finite values, all or nothing.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        Self::status(self.run(Call::SetContinuousStates, |i| {
            i.check_nx("nx", x.len())?;
            if let Some(k) = x.iter().position(|xk| !xk.is_finite()) {
                return Err(Fault::error(format!(
                    "x[{k}] (state \"{}\") = {:?} rejected: not a finite number; \
                     the states keep their values",
                    Self::state_name(k),
                    x[k]
                )));
            }
            let h = Self::hooks()?;
            let Some(model) = i.slave.as_mut() else {
                return Err(Fault::error(
                    "internal error: no model in Continuous-time mode",
                ));
            };
            (h.set_continuous_states)(model, x);
            i.changed();
            Ok(())
        }))
    }

    /// Runs `eval` into the scratch vector of length `n`, checks that every
    /// value is finite (`what` names them), then copies it to `out`.
    fn vector(
        &mut self,
        call: Call,
        out: &mut [f64],
        (size, expected): (&str, usize),
        what: &'static str,
        eval: impl FnOnce(&mut Self, &mut Vec<f64>) -> Outcome<()>,
    ) -> Status {
        Self::status(self.run(call, |i| {
            if out.len() != expected {
                return Err(Fault::error(format!(
                    "{size} = {}, but the model has {expected} {what}",
                    out.len()
                )));
            }
            if expected == 0 {
                return Ok(());
            }
            let mut scratch = std::mem::take(&mut i.scratch);
            scratch.clear();
            scratch.resize(expected, 0.0);
            let result = eval(i, &mut scratch).and_then(|()| {
                match scratch.iter().position(|x| !x.is_finite()) {
                    Some(k) => Err(Fault::discard(format!(
                        "{what}[{k}] = {:?} at t = {:?} is not a finite number",
                        scratch[k], i.time
                    ))),
                    None => Ok(()),
                }
            });
            if result.is_ok() {
                out.copy_from_slice(&scratch);
            }
            i.scratch = scratch;
            result
        }))
    }

    /// fmi2GetDerivatives: dx/dt at the current time, states and inputs.
    pub fn get_derivatives(&mut self, out: &mut [f64]) -> Status {
        let nx = self.nx;
        self.vector(
            Call::GetDerivatives,
            out,
            ("nx", nx),
            "derivatives",
            |i, dx| {
                let h = Self::hooks()?;
                let t = i.time;
                let model = i.slave.as_mut().ok_or_else(|| {
                    Fault::error(
                        "no model: the instance failed before fmi2ExitInitializationMode built it",
                    )
                })?;
                (h.derivatives)(model, &i.values, t, dx)
                    .map_err(|e| model_fault("the derivatives", t, e))
            },
        )
    }

    /// fmi2GetEventIndicators.
    pub fn get_event_indicators(&mut self, out: &mut [f64]) -> Status {
        let Some(h) = S::MODEL_EXCHANGE else {
            return Self::status(self.run(Call::GetEventIndicators, |_| Self::hooks().map(|_| ())));
        };
        let ni = h.info.number_of_event_indicators;
        self.vector(
            Call::GetEventIndicators,
            out,
            ("ni", ni),
            "event indicators",
            |i, z| {
                let t = i.time;
                let (model, values) = i.evaluated()?;
                (h.event_indicators)(model, values, t, z)
                    .map_err(|e| model_fault("the event indicators", t, e))
            },
        )
    }

    /// fmi2GetContinuousStates.
    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> Status {
        let nx = self.nx;
        self.vector(
            Call::GetContinuousStates,
            out,
            ("nx", nx),
            "continuous states",
            |i, x| {
                let h = Self::hooks()?;
                let (model, _) = i.evaluated()?;
                (h.continuous_states)(model, x);
                Ok(())
            },
        )
    }

    /// fmi2GetNominalsOfContinuousStates: finite and positive, else an error.
    pub fn get_nominals_of_continuous_states(&mut self, out: &mut [f64]) -> Status {
        let nx = self.nx;
        self.vector(
            Call::GetNominalsOfContinuousStates,
            out,
            ("nx", nx),
            "nominals",
            |i, n| {
                let h = Self::hooks()?;
                (h.nominals)(&i.values, n);
                match n.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
                    Some(k) => Err(Fault::error(format!(
                        "the model's nominal of state \"{}\" is {:?}, not a positive number",
                        Self::state_name(k),
                        n[k]
                    ))),
                    None => Ok(()),
                }
            },
        )
    }
}
