//! The variable access of an [`Instance`]: fmi2Get* and fmi2Set* for the
//! four types, with the checks of every value.

use super::*;

/// A Real as the messages show it (`{:?}`: the shortest digits that read
/// back to it), formatted only when a message is made: a value within its
/// range costs no allocation.
struct Shown(f64);

impl std::fmt::Display for Shown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}", self.0)
    }
}

impl<S: Slave> Instance<S> {
    /// The table's value reference of the importer's `vr` (the two differ
    /// by the interface's base, 0 in FMI 2.0), or an error naming `vr`.
    pub(super) fn table_vr(&self, vr: ValueReference) -> Outcome<ValueReference> {
        vr.checked_sub(self.vr_base)
            .filter(|&k| (k as usize) < S::info().variables.len())
            .ok_or_else(|| Fault::error(format!("unknown value reference {vr}")))
    }

    /// The table's value reference and the variable of the importer's
    /// `vr`, which must be of `var_type`.
    pub(super) fn lookup(
        &self,
        vr: ValueReference,
        var_type: VarType,
    ) -> Outcome<(ValueReference, &'static Variable)> {
        let k = self.table_vr(vr)?;
        let v = &S::info().variables[k as usize];
        if v.var_type != var_type {
            return Err(Fault::error(format!(
                "variable \"{}\" (value reference {vr}) is of type {:?}, not {var_type:?}",
                v.name, v.var_type
            )));
        }
        Ok((k, v))
    }

    /// Whether `v` may be set in the current state (FMI 2.0 sections 4.2.4
    /// and 3.2.3, footnotes of the call tables on fmi2SetXXX).
    fn check_settable(&self, vr: ValueReference, v: &Variable) -> Outcome<()> {
        let input = v.causality == Causality::Input;
        let constant = v.variability == Variability::Constant;
        let ok = match self.state {
            State::Instantiated => {
                !constant && (input || matches!(v.initial, Some(Initial::Exact | Initial::Approx)))
            }
            State::InitializationMode => !constant && (input || v.initial == Some(Initial::Exact)),
            State::StepComplete | State::EventMode => {
                input
                    || (v.causality == Causality::Parameter
                        && v.variability == Variability::Tunable)
            }
            State::ContinuousTimeMode => input && v.variability == Variability::Continuous,
            _ => false,
        };
        if ok {
            return Ok(());
        }
        let name = v.name;
        let why = if constant {
            "it is a constant".to_string()
        } else if matches!(v.initial, Some(Initial::Calculated))
            || (matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter | Causality::Independent
            ) && self.state != State::Instantiated)
        {
            format!(
                "it is computed by the model (causality {:?}, initial {:?})",
                v.causality, v.initial
            )
        } else if v.causality == Causality::Parameter && v.variability == Variability::Fixed {
            "it is a fixed parameter, settable only before fmi2ExitInitializationMode".to_string()
        } else if self.state == State::ContinuousTimeMode {
            "only continuous inputs can be set in Continuous-time mode \
             (FMI 2.0.4 section 3.2.3); set it in Event mode"
                .to_string()
        } else {
            format!(
                "a {:?} {:?} variable cannot be set in state {:?}",
                v.variability, v.causality, self.state
            )
        };
        Err(Fault::error(format!(
            "cannot set \"{name}\" (value reference {vr}): {why}"
        )))
    }

    fn settable(
        &self,
        vr: ValueReference,
        var_type: VarType,
    ) -> Outcome<(ValueReference, &'static Variable)> {
        let (k, v) = self.lookup(vr, var_type)?;
        self.check_settable(vr, v)?;
        Ok((k, v))
    }

    fn check_range(
        v: &Variable,
        vr: ValueReference,
        x: f64,
        shown: &dyn std::fmt::Display,
    ) -> Outcome<()> {
        let below = v.min.is_some_and(|min| x < min);
        let above = v.max.is_some_and(|max| x > max);
        if below || above {
            let bound = |b: Option<f64>, inf: &str| b.map_or(inf.to_string(), |b| format!("{b:?}"));
            return Err(Fault::error(format!(
                "\"{}\" (value reference {vr}) = {shown} rejected: outside its range [{}, {}]; it keeps its value",
                v.name,
                bound(v.min, "-inf"),
                bound(v.max, "inf"),
            )));
        }
        Ok(())
    }

    /// Checks a Real value for the variable `v`, the table's `k` (the
    /// importer's `vr`, which the messages name).
    fn check_real_value(
        vr: ValueReference,
        k: ValueReference,
        v: &Variable,
        x: f64,
    ) -> Outcome<()> {
        if !x.is_finite() {
            return Err(Fault::error(format!(
                "\"{}\" (value reference {vr}) = {x:?} rejected: not a finite number; it keeps its value",
                v.name
            )));
        }
        Self::check_range(v, vr, x, &Shown(x))?;
        S::check_real(k, x).map_err(|e| {
            Fault::error(format!(
                "\"{}\" (value reference {vr}) = {x:?} rejected: {e}; it keeps its value",
                v.name
            ))
        })
    }

    /// Makes sure the values of calculated variables can be read: in
    /// Initialization mode, runs `S::initialize` on a copy (once per set);
    /// in Model Exchange once the model is built, the model's outputs at
    /// the current time, states and inputs (once per change).
    fn prepare_read(&mut self, vrs: &[ValueReference]) -> Outcome<()> {
        if self.interface == Interface::ModelExchange
            && self.state != State::InitializationMode
            && self.slave.is_some()
        {
            return self.refresh_derived();
        }
        if self.state != State::InitializationMode || self.init_cache.is_some() {
            return Ok(());
        }
        let calculated = vrs.iter().any(|&vr| {
            self.table_vr(vr).is_ok_and(|k| {
                let v = &S::info().variables[k as usize];
                matches!(v.initial, Some(Initial::Calculated | Initial::Approx))
            })
        });
        if !calculated {
            return Ok(());
        }
        let mut copy = self.values.clone();
        S::initialize(&mut copy, self.start_time).map_err(|e| {
            Fault::error(format!(
                "cannot compute the initial values of calculated variables: {e}"
            ))
        })?;
        self.init_cache = Some(copy);
        Ok(())
    }

    /// Where the value of `v` is read from.
    fn source(&self, v: &Variable) -> &Values {
        if self.derived_valid
            && let Some(derived) = &self.derived
        {
            return derived;
        }
        match &self.init_cache {
            Some(cache)
                if self.state == State::InitializationMode
                    && matches!(v.initial, Some(Initial::Calculated | Initial::Approx)) =>
            {
                cache
            }
            _ => &self.values,
        }
    }

    fn get<T>(
        &mut self,
        call: Call,
        vrs: &[ValueReference],
        out: &mut [T],
        var_type: VarType,
        read: impl Fn(&Values, ValueReference) -> T,
    ) -> Status {
        Self::status(self.run(call, |i| {
            same_len(call.name(), vrs.len(), out.len())?;
            i.prepare_read(vrs)?;
            // Every reference is checked before any value is written, so a
            // refused call leaves `out` as it was.
            for &vr in vrs {
                i.lookup(vr, var_type)?;
            }
            for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
                let (k, v) = i.lookup(vr, var_type)?;
                *o = read(i.source(v), k);
            }
            Ok(())
        }))
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vrs: &[ValueReference], out: &mut [f64]) -> Status {
        self.get(Call::GetReal, vrs, out, VarType::Real, Values::real)
    }

    /// fmi2GetInteger.
    pub fn get_integer(&mut self, vrs: &[ValueReference], out: &mut [i32]) -> Status {
        self.get(
            Call::GetInteger,
            vrs,
            out,
            VarType::Integer,
            Values::integer,
        )
    }

    /// fmi2GetBoolean.
    pub fn get_boolean(&mut self, vrs: &[ValueReference], out: &mut [bool]) -> Status {
        self.get_boolean_as(vrs, out, |b| b)
    }

    /// fmi2GetBoolean into any representation of a boolean (the C API's
    /// `fmi2Boolean`), converted by `to` value by value: no buffer.
    pub fn get_boolean_as<T>(
        &mut self,
        vrs: &[ValueReference],
        out: &mut [T],
        to: impl Fn(bool) -> T,
    ) -> Status {
        self.get(
            Call::GetBoolean,
            vrs,
            out,
            VarType::Boolean,
            |values, vr| to(values.boolean(vr)),
        )
    }

    /// fmi2GetString: the strings stay valid until the next fmi2GetString,
    /// fmi2Reset or fmi2FreeInstance on this instance.
    pub fn get_string(&mut self, vrs: &[ValueReference]) -> Result<&[CString], Status> {
        self.run(Call::GetString, |i| {
            i.prepare_read(vrs)?;
            let mut strings = Vec::with_capacity(vrs.len());
            for &vr in vrs {
                let (k, v) = i.lookup(vr, VarType::String)?;
                strings.push(c_string(i.source(v).string(k)));
            }
            i.strings = strings;
            Ok(())
        })?;
        Ok(&self.strings)
    }

    /// Validates every value with `check` (given the importer's value
    /// reference, the table's and the variable), then applies them all.
    fn set<T: Copy>(
        &mut self,
        call: Call,
        vrs: &[ValueReference],
        values: &[T],
        var_type: VarType,
        check: impl Fn(ValueReference, ValueReference, &Variable, T) -> Outcome<()>,
        write: impl Fn(&mut Values, ValueReference, T),
    ) -> Status {
        Self::status(self.run(call, |i| {
            same_len(call.name(), vrs.len(), values.len())?;
            for (&vr, &x) in vrs.iter().zip(values) {
                let (k, v) = i.settable(vr, var_type)?;
                check(vr, k, v, x)?;
            }
            for (&vr, &x) in vrs.iter().zip(values) {
                let (k, _) = i.lookup(vr, var_type)?;
                write(&mut i.values, k, x);
            }
            if !vrs.is_empty() {
                i.changed();
            }
            Ok(())
        }))
    }

    /// fmi2SetReal: rejects NaN and infinities, values outside [min, max]
    /// and what [`Slave::check_real`] refuses, naming the variable.
    pub fn set_real(&mut self, vrs: &[ValueReference], values: &[f64]) -> Status {
        self.set(
            Call::SetReal,
            vrs,
            values,
            VarType::Real,
            Self::check_real_value,
            Values::set_real,
        )
    }

    /// fmi2SetInteger: rejects values outside [min, max].
    pub fn set_integer(&mut self, vrs: &[ValueReference], values: &[i32]) -> Status {
        self.set(
            Call::SetInteger,
            vrs,
            values,
            VarType::Integer,
            |vr, _, v, x| Self::check_range(v, vr, f64::from(x), &x),
            Values::set_integer,
        )
    }

    /// fmi2SetBoolean.
    pub fn set_boolean(&mut self, vrs: &[ValueReference], values: &[bool]) -> Status {
        self.set_boolean_as(vrs, values, |b| b)
    }

    /// fmi2SetBoolean from any representation of a boolean (the C API's
    /// `fmi2Boolean`), converted by `from` value by value: no buffer.
    pub fn set_boolean_as<T: Copy>(
        &mut self,
        vrs: &[ValueReference],
        values: &[T],
        from: impl Fn(T) -> bool,
    ) -> Status {
        self.set(
            Call::SetBoolean,
            vrs,
            values,
            VarType::Boolean,
            |_, _, _, _| Ok(()),
            |v, vr, x| v.set_boolean(vr, from(x)),
        )
    }

    /// fmi2SetString.
    pub fn set_string(&mut self, vrs: &[ValueReference], values: &[&str]) -> Status {
        self.set(
            Call::SetString,
            vrs,
            values,
            VarType::String,
            |_, _, _, _| Ok(()),
            Values::set_string,
        )
    }
}
