//! The GUID of an FMU, derived from its interface.
//!
//! FMI 2.0 (section 2.2.1) asks for a `guid` that changes whenever the
//! modelDescription.xml and the binary stop matching; the importer passes it
//! to fmi2Instantiate, which rejects a stranger. Deriving it from the
//! [`ModelInfo`] means any change to the table (a variable added, a unit,
//! start, range, description or dependency changed, a new version) gives a
//! new GUID, and the XML and the binary, built from the same table, always
//! agree. FMI 3.0 archives carry the same value as their
//! `instantiationToken`.
//!
//! The GUID is the SHA-256 (FIPS 180-4) of a canonical, length-prefixed
//! encoding of every field of the [`ModelInfo`], truncated to 128 bits and
//! formatted as an RFC 9562 UUID of version 8 (custom) in braces, as the
//! Reference FMUs write theirs.
//!
//! Model Exchange: the `derivative` of every variable that has one, and
//! for a model that offers Model Exchange its
//! [`ModelExchangeInfo`](crate::model_exchange::ModelExchangeInfo), and a
//! tag when it provides directional derivatives ([`Capabilities`]), are
//! hashed after every other field, and only when present, so a
//! Co-Simulation table without derivatives keeps the GUID it had before
//! they existed. Use [`guid_of`] for a model (it sees its Model Exchange
//! interface); [`guid`] is the GUID of a table without one.

use sha2::{Digest, Sha256};

use super::slave::{Capabilities, Slave};
use super::variables::{Initial, ModelInfo, Start, ValueReference, Variable};

/// Feeds fields into the hash without ambiguity: every string is length
/// prefixed, every optional field tagged, every float hashed by its bits.
struct Feed(Sha256);

impl Feed {
    fn bytes(&mut self, b: &[u8]) {
        self.0.update((b.len() as u64).to_le_bytes());
        self.0.update(b);
    }
    fn str(&mut self, s: &str) {
        self.bytes(s.as_bytes());
    }
    fn u64(&mut self, x: u64) {
        self.0.update(x.to_le_bytes());
    }
    fn i32(&mut self, x: i32) {
        self.0.update(x.to_le_bytes());
    }
    fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }
    fn bool(&mut self, x: bool) {
        self.0.update([u8::from(x)]);
    }
    fn opt_str(&mut self, s: Option<&str>) {
        self.bool(s.is_some());
        if let Some(s) = s {
            self.str(s);
        }
    }
    fn opt_f64(&mut self, x: Option<f64>) {
        self.bool(x.is_some());
        if let Some(x) = x {
            self.f64(x);
        }
    }
    /// The names of the variables `refs` in value-reference order, the
    /// order of the XML's dependency lists, so that the GUID changes with
    /// what the XML says and not with how the table composes a list (a
    /// value reference out of the table by its number).
    fn names(&mut self, refs: &[ValueReference], table: &[Variable]) {
        let mut refs = refs.to_vec();
        refs.sort_unstable();
        self.u64(refs.len() as u64);
        for vr in refs {
            match table.get(vr as usize) {
                Some(v) => self.str(v.name),
                None => self.str(&format!("#{vr}")),
            }
        }
    }

    fn variable(&mut self, v: &Variable, table: &[Variable]) {
        self.str(v.name);
        self.str(v.var_type.element_name());
        self.str(v.causality.keyword());
        self.str(v.variability.keyword());
        self.opt_str(v.initial.map(Initial::keyword));
        match v.start {
            None => self.str("none"),
            Some(Start::Real(x)) => {
                self.str("real");
                self.f64(x);
            }
            Some(Start::Integer(x)) => {
                self.str("integer");
                self.i32(x);
            }
            Some(Start::Boolean(x)) => {
                self.str("boolean");
                self.bool(x);
            }
            Some(Start::String(x)) => {
                self.str("string");
                self.str(x);
            }
        }
        self.opt_str(v.unit);
        self.opt_str(v.display_unit);
        self.opt_f64(v.min);
        self.opt_f64(v.max);
        self.str(v.description);
        self.names(&v.step_dependencies(table), table);
        self.names(&v.initial_dependencies(table), table);
    }
}

/// The 16 bytes of the GUID: SHA-256 of every field of `info` (and of
/// the `capabilities` a model has), truncated, with the RFC 9562 version (8)
/// and variant (binary 10) bits set.
pub fn guid_bytes_with(info: &ModelInfo, capabilities: &Capabilities) -> [u8; 16] {
    let mut f = Feed(Sha256::new());
    f.str("fmi-layer guid v1");
    f.str(info.model_name);
    f.str(info.model_identifier);
    f.str(info.description);
    f.str(info.version);
    f.u64(info.variables.len() as u64);
    for v in info.variables {
        f.variable(v, info.variables);
    }
    f.u64(info.units.len() as u64);
    for u in info.units {
        f.str(u.name);
        let b = u.base;
        for e in [b.kg, b.m, b.s, b.a, b.k, b.mol, b.cd, b.rad] {
            f.i32(e);
        }
        f.u64(u.display_units.len() as u64);
        for d in u.display_units {
            f.str(d.name);
            f.f64(d.factor);
            f.f64(d.offset);
        }
    }
    f.u64(info.log_categories.len() as u64);
    for c in info.log_categories {
        f.str(c.name);
        f.str(c.description);
    }
    let de = info.default_experiment;
    f.f64(de.start_time);
    f.f64(de.stop_time);
    f.f64(de.step_size);
    f.bool(info.can_interpolate_inputs);
    f.u64(u64::from(info.max_output_derivative_order));
    // Everything above is self-delimiting (lengths and counts first), so
    // these optional sections, each opened by its own tag, cannot be
    // confused with it or with each other.
    let derivatives: Vec<(u64, u32)> = (0u64..)
        .zip(info.variables)
        .filter_map(|(i, v)| v.derivative.map(|state| (i, state)))
        .collect();
    if !derivatives.is_empty() {
        f.str("derivatives");
        f.u64(derivatives.len() as u64);
        for (i, state) in derivatives {
            f.u64(i);
            f.u64(u64::from(state));
        }
    }
    if let Some(me) = capabilities.model_exchange {
        f.str("model exchange");
        f.u64(me.number_of_event_indicators as u64);
    }
    if capabilities.provides_directional_derivative {
        f.str("directional derivative");
    }

    let digest = f.0.finalize();
    let mut out = [0u8; 16];
    out.copy_from_slice(&digest[..16]);
    out[6] = (out[6] & 0x0f) | 0x80; // version 8
    out[8] = (out[8] & 0x3f) | 0x80; // variant 10
    out
}

/// [`guid_bytes_with`] for a table without Model Exchange.
pub fn guid_bytes(info: &ModelInfo) -> [u8; 16] {
    guid_bytes_with(info, &Capabilities::CO_SIMULATION)
}

/// The GUID of the Co-Simulation FMU described by `info` (a model without
/// Model Exchange), as `{xxxxxxxx-xxxx-8xxx-yxxx-xxxxxxxxxxxx}`
/// (lower-case hex, braces).
pub fn guid(info: &ModelInfo) -> String {
    guid_with(info, &Capabilities::CO_SIMULATION)
}

/// The GUID of model `S`: of its table and, if it offers one, of its Model
/// Exchange interface. What its fmi2Instantiate checks.
pub fn guid_of<S: Slave>() -> String {
    guid_with(S::info(), &Capabilities::of::<S>())
}

/// The GUID of the FMU described by `info` and `capabilities`.
pub fn guid_with(info: &ModelInfo, capabilities: &Capabilities) -> String {
    let b = guid_bytes_with(info, capabilities);
    let hex: String = b.iter().map(|x| format!("{x:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::LAG_INFO as MODEL_INFO;
    use crate::variables::{Dependencies, Initial, ModelInfo, Variable};

    /// `MODEL_INFO` with variable `i` replaced by `f(variable)`.
    fn with_variable(i: usize, f: impl FnOnce(&mut Variable)) -> ModelInfo {
        let mut vars = MODEL_INFO.variables.to_vec();
        f(&mut vars[i]);
        ModelInfo {
            variables: Vec::leak(vars),
            ..MODEL_INFO
        }
    }

    #[test]
    fn same_table_same_guid() {
        let a = guid(&MODEL_INFO);
        let copy = ModelInfo {
            variables: Vec::leak(MODEL_INFO.variables.to_vec()),
            ..MODEL_INFO
        };
        assert_eq!(a, guid(&copy));
        assert_eq!(a, guid(&MODEL_INFO));
    }

    #[test]
    fn format_is_a_braced_version_8_uuid() {
        let g = guid(&MODEL_INFO);
        assert_eq!(g.len(), 38, "{g}");
        let inner = &g[1..37];
        assert!(g.starts_with('{') && g.ends_with('}'));
        let groups: Vec<&str> = inner.split('-').collect();
        assert_eq!(
            groups.iter().map(|s| s.len()).collect::<Vec<_>>(),
            [8, 4, 4, 4, 12]
        );
        assert!(inner.chars().all(|c| c == '-' || c.is_ascii_hexdigit()));
        assert_eq!(&groups[2][..1], "8", "version nibble");
        assert!("89ab".contains(&groups[3][..1]), "variant bits");
    }

    #[test]
    fn any_variable_attribute_changes_the_guid() {
        let base = guid(&MODEL_INFO);
        // Variable 0 is an input with a range; the last one an integer
        // output; change each field of each in turn.
        let last = MODEL_INFO.variables.len() - 1;
        let changes: Vec<(&str, ModelInfo)> = vec![
            ("name", with_variable(0, |v| v.name = "u2")),
            (
                "start",
                with_variable(0, |v| {
                    v.start = Some(Start::Real(f64::from_bits(1.0f64.to_bits() + 1)))
                }),
            ),
            ("unit", with_variable(0, |v| v.unit = Some("rad"))),
            (
                "display unit",
                with_variable(0, |v| v.display_unit = Some("deg")),
            ),
            ("min", with_variable(0, |v| v.min = Some(0.5))),
            ("max", with_variable(0, |v| v.max = None)),
            ("description", with_variable(0, |v| v.description = "other")),
            (
                "depends_on",
                with_variable(last, |v| v.depends_on = Dependencies::On(&[0])),
            ),
            (
                "derivative",
                with_variable(last - 1, |v| v.derivative = Some(1)),
            ),
            (
                "initial_depends_on",
                with_variable(last, |v| v.initial_depends_on = Dependencies::On(&[0])),
            ),
            (
                "causality",
                with_variable(last, |v| {
                    v.causality = crate::variables::Causality::CalculatedParameter
                }),
            ),
            (
                "variability",
                with_variable(last, |v| {
                    v.variability = crate::variables::Variability::Tunable
                }),
            ),
            (
                "initial",
                with_variable(last, |v| v.initial = Some(Initial::Approx)),
            ),
            (
                "type",
                with_variable(last, |v| v.var_type = crate::variables::VarType::Boolean),
            ),
            (
                "identifier",
                ModelInfo {
                    model_identifier: "lag2",
                    ..MODEL_INFO
                },
            ),
            (
                "version",
                ModelInfo {
                    version: "0.0.0-other",
                    ..MODEL_INFO
                },
            ),
            (
                "units",
                ModelInfo {
                    units: &MODEL_INFO.units[1..],
                    ..MODEL_INFO
                },
            ),
            ("order", {
                let mut vars = MODEL_INFO.variables.to_vec();
                vars.swap(0, 1);
                ModelInfo {
                    variables: Vec::leak(vars),
                    ..MODEL_INFO
                }
            }),
        ];
        let mut seen = std::collections::HashSet::new();
        seen.insert(base.clone());
        for (what, info) in &changes {
            let g = guid(info);
            assert_ne!(g, base, "changing the {what} must change the GUID");
            assert!(
                seen.insert(g),
                "changing the {what} collides with another change"
            );
        }
    }
}
