//! The FMU-state functions of an [`Instance`]: get, set, free, serialize
//! and deserialize.

use super::*;

impl<S: Slave> Instance<S> {
    fn snapshot(&self) -> Snapshot<S> {
        Snapshot {
            state: self.state,
            last_step_status: self.last_step_status,
            time: self.time,
            start_time: self.start_time,
            last_successful_time: self.last_successful_time,
            tolerance: self.tolerance,
            stop_time: self.stop_time,
            values: self.values.clone(),
            slave: self.slave.clone(),
        }
    }

    /// fmi2GetFMUstate.
    pub fn get_fmu_state(&mut self) -> Result<Snapshot<S>, Status> {
        self.run(Call::GetFMUstate, |i| Ok(i.snapshot()))
    }

    /// fmi2SetFMUstate: restores everything saved, the state-machine state
    /// included (in Model Exchange the time and, with the model, the
    /// continuous states). A state in a state-machine state of the other
    /// interface (StepComplete for a Model Exchange instance, Event mode for
    /// a Co-Simulation one) is refused.
    pub fn set_fmu_state(&mut self, snapshot: &Snapshot<S>) -> Status {
        Self::status(self.run(Call::SetFMUstate, |i| {
            if !snapshot.state.belongs_to(i.interface) {
                return Err(Fault::error(format!(
                    "the FMU state is in state {:?}, which a {} instance never enters",
                    snapshot.state,
                    i.interface.name()
                )));
            }
            let s = snapshot.clone();
            i.state = s.state;
            i.last_step_status = s.last_step_status;
            i.time = s.time;
            i.start_time = s.start_time;
            i.last_successful_time = s.last_successful_time;
            i.tolerance = s.tolerance;
            i.stop_time = s.stop_time;
            i.values = s.values;
            i.slave = s.slave;
            i.derivatives_set = true;
            i.changed();
            Ok(())
        }))
    }

    /// fmi2FreeFMUstate: only the call check; the caller drops the state.
    pub fn free_fmu_state(&mut self) -> Status {
        Self::status(self.run(Call::FreeFMUstate, |_| Ok(())))
    }

    /// fmi2SerializedFMUstateSize.
    pub fn serialized_fmu_state_size(&mut self, snapshot: &Snapshot<S>) -> Result<usize, Status> {
        self.run(Call::SerializedFMUstateSize, |i| {
            Ok(snapshot.to_bytes(i.guid_hash).len())
        })
    }

    /// fmi2SerializeFMUstate into `out`, which must hold at least
    /// [`Instance::serialized_fmu_state_size`] bytes.
    pub fn serialize_fmu_state(&mut self, snapshot: &Snapshot<S>, out: &mut [u8]) -> Status {
        Self::status(self.run(Call::SerializeFMUstate, |i| {
            let bytes = snapshot.to_bytes(i.guid_hash);
            let Some(dest) = out.get_mut(..bytes.len()) else {
                return Err(Fault::error(format!(
                    "buffer of {} bytes is too small for the state's {} bytes \
                     (ask fmi2SerializedFMUstateSize)",
                    out.len(),
                    bytes.len()
                )));
            };
            dest.copy_from_slice(&bytes);
            Ok(())
        }))
    }

    /// fmi2DeSerializeFMUstate.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<Snapshot<S>, Status> {
        self.run(Call::DeSerializeFMUstate, |i| {
            Snapshot::from_bytes(bytes, i.guid_hash).map_err(Fault::error)
        })
    }
}
