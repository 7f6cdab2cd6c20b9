//! What the FMI 3.0 side of the layer ([`crate::fmi3`]) needs of an
//! [`Instance`] besides its FMI 2.0 methods: a constructor that takes the
//! interface and the resource path as they are, a refusal that logs under
//! an FMI 3.0 function's name, and the last successful time of fmi3DoStep.

use super::*;

impl<S: Slave> Instance<S> {
    /// An instance of `interface` whose instantiation arguments the caller
    /// has checked (the FMI 3.0 instantiate functions check the
    /// instantiation token and the interface themselves); `None` when the
    /// model does not offer Model Exchange and `interface` asks for it.
    pub fn for_fmi3(
        instance_name: &str,
        resource_path: Option<&str>,
        interface: Interface,
        sink: Option<Box<dyn LogSink>>,
        logging_on: bool,
    ) -> Option<Self> {
        if interface == Interface::ModelExchange && S::MODEL_EXCHANGE.is_none() {
            return None;
        }
        let info = S::info();
        let logger = Logger::new(instance_name, info.log_categories, sink, logging_on);
        let mut instance =
            Instance::new_unchecked(logger, resource_path, &guid_of::<S>(), interface);
        instance.vr_base = crate::fmi3::VR_BASE;
        Some(instance)
    }

    /// Refuses a call of `function` (a function the FMI 2.0 state table
    /// does not know, or an argument it cannot take): logs `message` under
    /// the function's name and returns `status`; fmi3Error moves the
    /// instance to the Error state (never out of Fatal).
    pub fn refuse(&mut self, function: &str, status: Status, message: &str) -> Status {
        self.logger
            .log(status, status.category(), &format!("{function}: {message}"));
        match status {
            Status::Error if self.state != State::Fatal => self.state = State::Error,
            Status::Fatal => self.state = State::Fatal,
            _ => {}
        }
        status
    }

    /// Enters the Fatal state after a panic was caught in `function`.
    pub fn fatal_in(&mut self, function: &str, message: &str) {
        self.state = State::Fatal;
        self.logger.log(
            Status::Fatal,
            Status::Fatal.category(),
            &format!("{function}: {message}"),
        );
    }

    /// The time up to which the last step was computed: the end of the
    /// last successful fmi2DoStep (or fmi3DoStep), the start time before
    /// any.
    pub fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }

    /// Whether debug logging of `category` is on.
    pub fn logging(&self, category: &str) -> bool {
        self.logger.enabled(category)
    }
}
