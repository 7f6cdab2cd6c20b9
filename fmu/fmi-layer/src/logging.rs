//! Status codes and logging through the importer's callback.
//!
//! The layer writes nothing to stdout or stderr: every message goes to the
//! [`LogSink`] given at instantiation (in an FMU, the importer's
//! `fmi2CallbackLogger`, see [`fmi2::ffi`](crate::fmi2::ffi), or its FMI 3.0
//! `logMessage` callback, see [`fmi3::ffi`](crate::fmi3::ffi)). Categories
//! are the model's declared `LogCategories` (`ModelInfo::log_categories`).
//!
//! Which messages are sent:
//! - messages with a status of fmi2Warning or worse (the reasons for a
//!   warning, discard, error or fatal return) always: FMI 2.0 section 2.1.3
//!   expects the logger to have shown them to the user, so they are not
//!   "debug" logging;
//! - fmi2OK messages (the `logCalls` trace) only when debug logging is on for
//!   their category, or for the category `logAll` if the model declares it.
//!
//! Debug logging is switched on for every category by `loggingOn` at
//! fmi2Instantiate, and per category by fmi2SetDebugLogging (section 2.1.5:
//! with no categories, `loggingOn` applies to all of them).

use std::ffi::{CStr, CString};

use super::variables::LogCategory;

/// The status of a call, in FMI 2.0 and FMI 3.0 alike (`fmi2Status`
/// without fmi2Pending, which this layer never returns; `fmi3Status`). Each
/// side turns it into its C value: [`fmi2::ffi::to_fmi2`](crate::fmi2::ffi::to_fmi2),
/// [`fmi3::ffi::to_fmi3`](crate::fmi3::ffi::to_fmi3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    /// fmi2OK, fmi3OK
    Ok,
    /// fmi2Warning, fmi3Warning
    Warning,
    /// fmi2Discard, fmi3Discard
    Discard,
    /// fmi2Error, fmi3Error
    Error,
    /// fmi2Fatal, fmi3Fatal
    Fatal,
}

impl Status {
    /// The category a message with this status goes to (FMI 2.0 section
    /// 2.4.4 suggests these names; a model declares them with
    /// [`log_categories!`](crate::log_categories)).
    pub const fn category(self) -> &'static str {
        match self {
            Status::Ok => CALLS,
            Status::Warning => "logStatusWarning",
            Status::Discard => "logStatusDiscard",
            Status::Error => "logStatusError",
            Status::Fatal => "logStatusFatal",
        }
    }
}

/// The category of the call trace.
pub const CALLS: &str = "logCalls";

/// The category that, when enabled, enables every other one.
pub const ALL: &str = "logAll";

/// The categories this layer logs to: one per status other than fmi2OK,
/// [`ALL`] and the call trace [`CALLS`]. A model declares them after its
/// own with [`log_categories!`](crate::log_categories).
pub const LAYER_CATEGORIES: [LogCategory; 6] = [
    LogCategory {
        name: "logStatusWarning",
        description: "Calls that return fmi2Warning",
    },
    LogCategory {
        name: "logStatusDiscard",
        description: "Calls that return fmi2Discard",
    },
    LogCategory {
        name: "logStatusError",
        description: "Calls that return fmi2Error",
    },
    LogCategory {
        name: "logStatusFatal",
        description: "Calls that return fmi2Fatal",
    },
    LogCategory {
        name: ALL,
        description: "Every message",
    },
    LogCategory {
        name: CALLS,
        description: "A trace of every fmi2 call with its arguments",
    },
];

/// A model's `LogCategories`: its own categories (if any), then the
/// layer's [`LAYER_CATEGORIES`], as a `&'static [LogCategory]`.
///
/// ```
/// use fmi_layer::variables::LogCategory;
/// static CATEGORIES: &[LogCategory] = fmi_layer::log_categories![LogCategory {
///     name: "logEvents",
///     description: "Model events",
/// }];
/// assert_eq!(CATEGORIES.len(), 7);
/// assert_eq!(CATEGORIES[6].name, "logCalls");
/// ```
#[macro_export]
macro_rules! log_categories {
    ($($own:expr),* $(,)?) => {
        &[
            $($own,)*
            $crate::logging::LAYER_CATEGORIES[0],
            $crate::logging::LAYER_CATEGORIES[1],
            $crate::logging::LAYER_CATEGORIES[2],
            $crate::logging::LAYER_CATEGORIES[3],
            $crate::logging::LAYER_CATEGORIES[4],
            $crate::logging::LAYER_CATEGORIES[5],
        ]
    };
}

/// Where log messages go. The FMU's sink calls the importer's logger; tests
/// may record messages instead.
pub trait LogSink: Send {
    /// Delivers one message; `category` and `message` are never NULL.
    fn log(&self, instance_name: &CStr, status: Status, category: &CStr, message: &CStr);
}

/// Turns a message into a C string, replacing any interior NUL (a C string
/// cannot hold one) by U+FFFD.
pub fn c_string(text: &str) -> CString {
    match CString::new(text) {
        Ok(s) => s,
        Err(_) => CString::new(text.replace('\0', "\u{fffd}")).unwrap_or_default(),
    }
}

/// The logger of one instance: its name, the model's categories, which of
/// them have debug logging on, and the sink.
pub struct Logger {
    instance_name: CString,
    categories: &'static [LogCategory],
    /// The categories' names as C strings, in the order of `categories`.
    category_names: Vec<CString>,
    /// Debug logging on, per category.
    enabled: Vec<bool>,
    /// Index of `logAll` among the categories, if declared.
    all: Option<usize>,
    sink: Option<Box<dyn LogSink>>,
}

impl std::fmt::Debug for Logger {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Logger")
            .field("instance_name", &self.instance_name)
            .field("enabled", &self.enabled)
            .field("has_sink", &self.sink.is_some())
            .finish()
    }
}

impl Logger {
    /// A logger for `instance_name` with debug logging on or off for all of
    /// `categories`. Without a sink, messages are dropped.
    pub fn new(
        instance_name: &str,
        categories: &'static [LogCategory],
        sink: Option<Box<dyn LogSink>>,
        logging_on: bool,
    ) -> Self {
        Logger {
            instance_name: c_string(instance_name),
            categories,
            category_names: categories.iter().map(|c| c_string(c.name)).collect(),
            enabled: vec![logging_on; categories.len()],
            all: categories.iter().position(|c| c.name == ALL),
            sink,
        }
    }

    /// The instance name given at fmi2Instantiate.
    pub fn instance_name(&self) -> &CStr {
        &self.instance_name
    }

    fn index(&self, category: &str) -> Option<usize> {
        self.categories.iter().position(|c| c.name == category)
    }

    /// Whether an fmi2OK message of `category` would be sent (so that callers
    /// can skip formatting it).
    pub fn enabled(&self, category: &str) -> bool {
        if self.sink.is_none() {
            return false;
        }
        let on = |i: Option<usize>| i.is_some_and(|i| self.enabled[i]);
        on(self.index(category)) || on(self.all)
    }

    /// Whether debug logging is on for `category` (exactly that one).
    pub fn category_on(&self, category: &str) -> Option<bool> {
        self.index(category).map(|i| self.enabled[i])
    }

    /// Sends `message` with `status` under `category`, subject to the rules
    /// in the module documentation. A category the model does not declare
    /// is replaced by `logAll` if declared (never by NULL).
    pub fn log(&self, status: Status, category: &str, message: &str) {
        let Some(sink) = &self.sink else { return };
        if status == Status::Ok && !self.enabled(category) {
            return;
        }
        let declared = self.index(category).or(self.all);
        let owned;
        let category = match declared {
            Some(i) => self.category_names[i].as_c_str(),
            None => {
                owned = c_string(category);
                owned.as_c_str()
            }
        };
        sink.log(&self.instance_name, status, category, &c_string(message));
    }

    /// fmi2SetDebugLogging: sets debug logging to `on` for the named
    /// categories, or for all of them when `categories` is empty. An unknown
    /// name is an error naming it, and nothing changes.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        if categories.is_empty() {
            self.enabled.iter_mut().for_each(|e| *e = on);
            return Ok(());
        }
        let mut indices = Vec::with_capacity(categories.len());
        for name in categories {
            match self.index(name) {
                Some(i) => indices.push(i),
                None => {
                    let declared: Vec<&str> = self.categories.iter().map(|c| c.name).collect();
                    return Err(format!(
                        "unknown log category \"{name}\" (declared: {})",
                        declared.join(", ")
                    ));
                }
            }
        }
        for i in indices {
            self.enabled[i] = on;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    type Record = Vec<(Status, String, String)>;

    struct Rec(Arc<Mutex<Record>>);
    impl LogSink for Rec {
        fn log(&self, _: &CStr, status: Status, category: &CStr, message: &CStr) {
            let mut v = self.0.lock().unwrap_or_else(|e| e.into_inner());
            v.push((
                status,
                category.to_string_lossy().into_owned(),
                message.to_string_lossy().into_owned(),
            ));
        }
    }

    static CATS: &[LogCategory] = &[
        LogCategory {
            name: "logStatusError",
            description: "",
        },
        LogCategory {
            name: "logCalls",
            description: "",
        },
        LogCategory {
            name: "logAll",
            description: "",
        },
    ];

    fn logger(on: bool) -> (Logger, Arc<Mutex<Record>>) {
        let rec = Arc::new(Mutex::new(Vec::new()));
        let l = Logger::new("inst", CATS, Some(Box::new(Rec(rec.clone()))), on);
        (l, rec)
    }

    #[test]
    fn errors_always_reach_the_sink_traces_only_when_enabled() {
        let (mut l, rec) = logger(false);
        l.log(Status::Error, "logStatusError", "bad");
        l.log(Status::Ok, CALLS, "trace");
        assert_eq!(rec.lock().unwrap().len(), 1);
        l.set_debug_logging(true, &[CALLS]).unwrap();
        l.log(Status::Ok, CALLS, "trace");
        assert_eq!(rec.lock().unwrap().len(), 2);
        assert_eq!(rec.lock().unwrap()[1].1, CALLS);
    }

    #[test]
    fn log_all_enables_every_category() {
        let (mut l, rec) = logger(false);
        l.set_debug_logging(true, &[ALL]).unwrap();
        assert!(l.enabled(CALLS));
        l.log(Status::Ok, CALLS, "x");
        assert_eq!(rec.lock().unwrap().len(), 1);
    }

    #[test]
    fn undeclared_category_falls_back_to_log_all() {
        let (l, rec) = logger(true);
        l.log(Status::Discard, "logStatusDiscard", "d");
        assert_eq!(rec.lock().unwrap()[0].1, "logAll");
    }

    #[test]
    fn unknown_category_is_rejected_and_changes_nothing() {
        let (mut l, _) = logger(false);
        let e = l.set_debug_logging(true, &[CALLS, "nope"]).unwrap_err();
        assert!(e.contains("\"nope\""), "{e}");
        assert_eq!(l.category_on(CALLS), Some(false));
    }

    #[test]
    fn interior_nul_is_replaced() {
        assert_eq!(c_string("a\0b").to_str().unwrap(), "a\u{fffd}b");
    }
}
