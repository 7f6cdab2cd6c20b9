//! The Co-Simulation functions of an [`Instance`]: the input and output
//! derivatives, fmi2DoStep and the status queries.

use super::*;

impl<S: Slave> Instance<S> {
    /// Whether `v` (value reference `vr`) may be an unknown of
    /// fmi2GetDirectionalDerivative in the current state (FMI 2.0.4,
    /// section 2.1.9): a Real output (continuous, or discrete outside
    /// Continuous-time mode) or a state derivative
    /// (ModelStructure/Derivatives).
    fn check_unknown(&self, vr: ValueReference) -> Outcome<ValueReference> {
        let (k, v) = self.lookup(vr, VarType::Real)?;
        let output = v.causality == Causality::Output
            && match v.variability {
                Variability::Continuous => true,
                Variability::Discrete => self.state != State::ContinuousTimeMode,
                _ => false,
            };
        if output || v.derivative.is_some() {
            return Ok(k);
        }
        Err(Fault::error(format!(
            "\"{}\" (value reference {vr}) cannot be an unknown: only Real outputs \
             (ModelStructure/Outputs; discrete ones not in Continuous-time mode) and state \
             derivatives (ModelStructure/Derivatives) can (FMI 2.0.4 section 2.1.9)",
            v.name
        )))
    }

    /// Whether value reference `vr` may be a known of
    /// fmi2GetDirectionalDerivative in the current state (FMI 2.0.4,
    /// section 2.1.9): a Real input, and in Model Exchange also a
    /// continuous state.
    fn check_known(&self, vr: ValueReference) -> Outcome<ValueReference> {
        let (k, v) = self.lookup(vr, VarType::Real)?;
        if v.causality == Causality::Input {
            return Ok(k);
        }
        let model_exchange = self.interface == Interface::ModelExchange;
        if model_exchange && crate::model_exchange::states(S::info()).any(|(_, x)| x == k) {
            return Ok(k);
        }
        let allowed = if model_exchange {
            "Real inputs and continuous states"
        } else {
            "Real inputs (the states are internal in Co-Simulation)"
        };
        Err(Fault::error(format!(
            "\"{}\" (value reference {vr}) cannot be a known: only {allowed} can \
             (FMI 2.0.4 section 2.1.9)",
            v.name
        )))
    }

    /// fmi2GetDirectionalDerivative: `dv_unknown = J dv_known`, J the
    /// partial derivatives of the unknowns (Real outputs and state
    /// derivatives) against the knowns (Real inputs, and in Model Exchange
    /// the continuous states) at the current time, states and inputs, from
    /// the model's [`Slave::directional_derivative`]. In Co-Simulation the
    /// state is the one of the last communication point and the inputs the
    /// ones set now: J is the feedthrough of the inputs to the outputs (and
    /// derivatives) there. Not in Initialization mode (its unknowns are
    /// the InitialUnknowns, its knowns the exact parameters too, which no
    /// model of this layer differentiates): an error saying so. The seeds
    /// must be finite; a non-finite result is a discard; `dv_unknown` is
    /// written only on success.
    pub fn get_directional_derivative(
        &mut self,
        unknown: &[ValueReference],
        known: &[ValueReference],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Status {
        Self::status(self.run(Call::GetDirectionalDerivative, |i| {
            if !S::PROVIDES_DIRECTIONAL_DERIVATIVE {
                return Err(Fault::error(
                    "directional derivatives are not provided by this FMU \
                     (providesDirectionalDerivative is false in modelDescription.xml)",
                ));
            }
            same_len("dvKnown", known.len(), dv_known.len())?;
            same_len("dvUnknown", unknown.len(), dv_unknown.len())?;
            if i.state == State::InitializationMode {
                return Err(Fault::error(
                    "directional derivatives are not provided in Initialization mode \
                     (of the InitialUnknowns against the parameters); \
                     call it after fmi2ExitInitializationMode",
                ));
            }
            // The table's value references (the importer's in FMI 2.0).
            let unknown: Vec<ValueReference> = unknown
                .iter()
                .map(|&vr| i.check_unknown(vr))
                .collect::<Outcome<_>>()?;
            let known: Vec<ValueReference> = known
                .iter()
                .map(|&vr| i.check_known(vr))
                .collect::<Outcome<_>>()?;
            if let Some(k) = dv_known.iter().position(|x| !x.is_finite()) {
                return Err(Fault::error(format!(
                    "dvKnown[{k}] = {:?} rejected: not a finite number",
                    dv_known[k]
                )));
            }
            if unknown.is_empty() {
                return Ok(());
            }
            let (t, interface) = (i.time, i.interface);
            let model = i.slave.as_mut().ok_or_else(|| {
                Fault::error(
                    "no model: the instance failed before fmi2ExitInitializationMode built it",
                )
            })?;
            let mut scratch = std::mem::take(&mut i.scratch);
            scratch.clear();
            scratch.resize(unknown.len(), 0.0);
            let result = model
                .directional_derivative(
                    interface,
                    &i.values,
                    t,
                    &known,
                    dv_known,
                    &unknown,
                    &mut scratch,
                )
                .map_err(|e| match e {
                    StepError::Discard(m) => Fault::discard(format!(
                        "the directional derivative at t = {t:?} discarded: {m}"
                    )),
                    StepError::Error(m) => Fault::error(format!(
                        "the directional derivative at t = {t:?} failed: {m}"
                    )),
                })
                .and_then(|()| match scratch.iter().position(|x| !x.is_finite()) {
                    Some(k) => Err(Fault::discard(format!(
                        "dvUnknown[{k}] = {:?} at t = {t:?} is not a finite number",
                        scratch[k]
                    ))),
                    None => Ok(()),
                });
            if result.is_ok() {
                dv_unknown.copy_from_slice(&scratch);
            }
            i.scratch = scratch;
            result
        }))
    }

    /// fmi2SetRealInputDerivatives: first derivatives of Real inputs only,
    /// and only if the model declares canInterpolateInputs.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[ValueReference],
        orders: &[i32],
        values: &[f64],
    ) -> Status {
        Self::status(self.run(Call::SetRealInputDerivatives, |i| {
            same_len("order[]", vrs.len(), orders.len())?;
            same_len("value[]", vrs.len(), values.len())?;
            if !S::info().can_interpolate_inputs {
                return Err(Fault::error(
                    "input derivatives are not used by this FMU (canInterpolateInputs is false)",
                ));
            }
            for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
                let (_, v) = i.lookup(vr, VarType::Real)?;
                if v.causality != Causality::Input {
                    return Err(Fault::error(format!(
                        "\"{}\" (value reference {vr}) is not an input",
                        v.name
                    )));
                }
                if order != 1 {
                    return Err(Fault::error(format!(
                        "derivative of order {order} given for \"{}\": only order 1 is supported \
                         (inputs are extrapolated linearly over a step)",
                        v.name
                    )));
                }
                if !x.is_finite() {
                    return Err(Fault::error(format!(
                        "derivative of \"{}\" = {x:?} rejected: not a finite number",
                        v.name
                    )));
                }
            }
            for (&vr, &x) in vrs.iter().zip(values) {
                let k = i.table_vr(vr)?;
                i.values.set_real_derivative(k, x);
            }
            if !vrs.is_empty() {
                i.derivatives_set = true;
                i.init_cache = None;
            }
            Ok(())
        }))
    }

    /// fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder
    /// is 0 in the XML); logs why and fails.
    pub fn get_real_output_derivatives(&mut self) -> Status {
        Self::status(self.run(Call::GetRealOutputDerivatives, |_| {
            Err(Fault::error(format!(
                "output derivatives are not provided by this FMU \
                 (maxOutputDerivativeOrder is {} in modelDescription.xml)",
                S::info().max_output_derivative_order
            )))
        }))
    }

    // ---- stepping --------------------------------------------------------

    /// fmi2DoStep: checks the communication point, the step size and the
    /// stop time, then calls [`Slave::do_step`]. On [`StepError::Discard`]
    /// the model is unchanged (the step is atomic), the state becomes
    /// StepFailed and fmi2Discard is returned.
    pub fn do_step(&mut self, t: f64, h: f64, _no_set_fmu_state_prior: bool) -> Status {
        Self::status(self.run(Call::DoStep, |i| {
            if !t.is_finite() {
                return Err(Fault::error(format!(
                    "currentCommunicationPoint must be finite, got {t:?}"
                )));
            }
            if !(h.is_finite() && h > 0.0) {
                return Err(Fault::error(format!(
                    "communicationStepSize must be finite and > 0, got {h:?}"
                )));
            }
            let scale = i.time.abs().max(t.abs()).max(i.start_time.abs()).max(h);
            let tol = TIME_TOLERANCE_ULPS * f64::EPSILON * scale;
            if (t - i.time).abs() > tol {
                return Err(Fault::error(format!(
                    "currentCommunicationPoint {t:?} is not the instance's time {:?}",
                    i.time
                )));
            }
            let end = t + h;
            if let Some(stop) = i.stop_time
                && end > stop + tol
            {
                return Err(Fault::error(format!(
                    "the step from {t:?} by {h:?} would end at {end:?}, after the stop time {stop:?}"
                )));
            }
            let Some(slave) = i.slave.as_mut() else {
                return Err(Fault::error("internal error: no model in state StepComplete"));
            };
            match slave.do_step(&mut i.values, t, h) {
                Ok(()) => {
                    i.time = end;
                    i.last_successful_time = end;
                    i.last_step_status = Status::Ok;
                    i.clear_input_derivatives();
                    Ok(())
                }
                Err(StepError::Discard(m)) => {
                    i.state = State::StepFailed;
                    i.last_step_status = Status::Discard;
                    Err(Fault::discard(format!(
                        "step from {t:?} by {h:?} discarded, the last good state at {:?} is kept: {m}",
                        i.last_successful_time
                    )))
                }
                Err(StepError::Error(m)) => Err(Fault::error(format!(
                    "step from {t:?} by {h:?} failed: {m}"
                ))),
            }
        }))
    }

    fn clear_input_derivatives(&mut self) {
        if !self.derivatives_set {
            return;
        }
        for (vr, v) in (0u32..).zip(S::info().variables) {
            if v.var_type == VarType::Real && v.causality == Causality::Input {
                self.values.set_real_derivative(vr, 0.0);
            }
        }
        self.derivatives_set = false;
    }

    /// fmi2CancelStep: always an illegal call (no step is ever pending).
    pub fn cancel_step(&mut self) -> Status {
        Self::status(self.run(Call::CancelStep, |_| Ok(())))
    }

    fn not_provided(kind: fmi2StatusKind, what: &str) -> Fault {
        Fault::discard(format!("status kind {kind} is not provided: {what}"))
    }

    /// fmi2GetStatus: fmi2DoStepStatus only.
    pub fn get_status(&mut self, kind: fmi2StatusKind) -> Result<Status, Status> {
        self.run(Call::GetStatus, |i| {
            if kind == fmi2StatusKind_fmi2DoStepStatus {
                Ok(i.last_step_status)
            } else {
                Err(Self::not_provided(
                    kind,
                    "only fmi2DoStepStatus is an fmi2Status",
                ))
            }
        })
    }

    /// fmi2GetRealStatus: fmi2LastSuccessfulTime only.
    pub fn get_real_status(&mut self, kind: fmi2StatusKind) -> Result<f64, Status> {
        self.run(Call::GetRealStatus, |i| {
            if kind == fmi2StatusKind_fmi2LastSuccessfulTime {
                Ok(i.last_successful_time)
            } else {
                Err(Self::not_provided(
                    kind,
                    "only fmi2LastSuccessfulTime is a Real",
                ))
            }
        })
    }

    /// fmi2GetIntegerStatus: FMI 2.0 defines no Integer status.
    pub fn get_integer_status(&mut self, kind: fmi2StatusKind) -> Result<i32, Status> {
        self.run(Call::GetIntegerStatus, |_| {
            Err(Self::not_provided(
                kind,
                "FMI 2.0 defines no Integer status",
            ))
        })
    }

    /// fmi2GetBooleanStatus: fmi2Terminated only, always false.
    pub fn get_boolean_status(&mut self, kind: fmi2StatusKind) -> Result<bool, Status> {
        self.run(Call::GetBooleanStatus, |_| {
            if kind == fmi2StatusKind_fmi2Terminated {
                Ok(false)
            } else {
                Err(Self::not_provided(kind, "only fmi2Terminated is a Boolean"))
            }
        })
    }

    /// fmi2GetStringStatus: fmi2PendingStatus only, a fixed text.
    pub fn get_string_status(&mut self, kind: fmi2StatusKind) -> Result<&'static CStr, Status> {
        self.run(Call::GetStringStatus, |_| {
            if kind == fmi2StatusKind_fmi2PendingStatus {
                Ok(PENDING_STATUS)
            } else {
                Err(Self::not_provided(
                    kind,
                    "only fmi2PendingStatus is a String",
                ))
            }
        })
    }
}
