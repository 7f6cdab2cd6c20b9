//! Build script of fish-fmu:
//! - generates the variable table of the fish for every number of tail
//!   links from 1 to [`MAX_LINKS`] from one template
//!   (`src/table/template.rs.in`, see [`expand`]), and names the one the
//!   cdylib exports (`FISH_TAIL_LINKS`, 2 unless set: fish.fmu);
//! - restricts the cdylib's dynamic symbols to the FMI 2.0 API on Linux.
//!
//! rustc exports every `#[no_mangle]` item of every crate linked into a
//! cdylib. fmi-sys carries one (`callback_log`, a helper for importers), so
//! rustc's own version script lists it beside the `fmi2*` functions. The
//! second version script `fmu/exports.map` names it local. Two version
//! scripts are merged by LLVM's lld (explicit `local` wins) and the last one
//! is taken by zig's linker (the map is complete on its own), but GNU ld
//! refuses two anonymous scripts, so the link names lld instead of taking
//! whichever linker the toolchain defaults to (rustup's rustc defaults to
//! its bundled rust-lld, Debian's to GNU ld). fish.so then exports the
//! `fmi2*` functions of `fmi_layer::fmi2::FMI2_FUNCTIONS` and `FMI2_ME_FUNCTIONS`
//! (Co-Simulation and Model Exchange) and nothing else (checked on the
//! shipped binaries by the packager and tests/platforms.rs).
//!
//! On Windows rustc writes a `.def` file of the exports and the MinGW linker
//! takes no version script: fish.dll also exports `callback_log`.

use std::path::Path;

/// The largest tail the packager offers as an FMU of its own.
const MAX_LINKS: usize = 8;
/// The template of the variable table.
const TEMPLATE: &str = "src/table/template.rs.in";

fn main() {
    println!("cargo:rerun-if-changed=fmu/exports.map");
    println!("cargo:rerun-if-changed={TEMPLATE}");
    println!("cargo:rerun-if-env-changed=FISH_TAIL_LINKS");
    // FISH_FMI=3 makes the cdylib export FMI 3.0 (the `fmi3*` functions,
    // cfg `fish_fmi3`) instead of FMI 2.0: fish_fmi3.fmu's library.
    println!("cargo:rerun-if-changed=fmu/exports_fmi3.map");
    println!("cargo:rerun-if-env-changed=FISH_FMI");
    println!("cargo::rustc-check-cfg=cfg(fish_fmi3)");
    let fmi3 = match std::env::var("FISH_FMI").as_deref() {
        Err(_) | Ok("2") => false,
        Ok("3") => true,
        Ok(other) => panic!("FISH_FMI = {other:?}: 2 (the default) or 3"),
    };
    if fmi3 {
        println!("cargo:rustc-cfg=fish_fmi3");
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = std::path::PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));

    let template = std::fs::read_to_string(root.join(TEMPLATE)).expect("the table's template");
    for n in 1..=MAX_LINKS {
        let table = expand(&template, n).unwrap_or_else(|e| panic!("{TEMPLATE}: {e}"));
        std::fs::write(out.join(format!("table_{n}_links.rs")), table).expect("writes the table");
    }
    let exported = match std::env::var("FISH_TAIL_LINKS") {
        Err(_) => 2,
        Ok(s) => match s.parse::<usize>() {
            Ok(n) if (1..=MAX_LINKS).contains(&n) => n,
            _ => panic!("FISH_TAIL_LINKS = {s:?}: a number of tail links from 1 to {MAX_LINKS}"),
        },
    };
    std::fs::write(
        out.join("exported.rs"),
        format!(
            "/// The model the cdylib exports: the fish with {exported} tail link(s).\n\
             pub type Exported = crate::slave::FishSlaveOf<crate::table::links{exported}::Table>;\n"
        ),
    )
    .expect("writes the exported model");

    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        let map = root.join(if fmi3 {
            "fmu/exports_fmi3.map"
        } else {
            "fmu/exports.map"
        });
        println!("cargo:rustc-cdylib-link-arg=-fuse-ld=lld");
        println!(
            "cargo:rustc-cdylib-link-arg=-Wl,--version-script={}",
            map.display()
        );
    }
}

/// The table for `n` links from the template. Lines between `//@ each
/// joint` and `//@ end` are written once per joint j = 1..n; `<<item>>`
/// is the item once per joint, comma-separated. Placeholders:
/// - per joint: `{j}` (1-based), `{i}` (0-based), `{parent}` (the body
///   before the joint: head or link j-1), `{JOINT}`, `{WAVE}`,
///   `{REFERENCE}` (joint 1's dependency lists carry the steering offset:
///   `..._1` for j = 1), `{reference_note}`, `{fin_note}` (the last link
///   carries the fin);
/// - everywhere: `{n}`, `{identifier}` (`fish` for two links, the paper's
///   robot, `fish<n>links` otherwise), `{all_servos}`,
///   `{all_servo_shafts}`.
///
/// An unknown placeholder is an error.
fn expand(template: &str, n: usize) -> Result<String, String> {
    let identifier = if n == 2 {
        "fish".to_string()
    } else {
        format!("fish{n}links")
    };
    let (all_servos, all_servo_shafts) = match n {
        1 => (
            "the servo".to_string(),
            "the servo's output shaft".to_string(),
        ),
        2 => ("both servos".into(), "both servo output shafts".into()),
        n => (
            format!("all {n} servos"),
            format!("all {n} servo output shafts"),
        ),
    };
    let global = |name: &str| -> Option<String> {
        Some(match name {
            "n" => n.to_string(),
            "identifier" => identifier.clone(),
            "all_servos" => all_servos.clone(),
            "all_servo_shafts" => all_servo_shafts.clone(),
            _ => return None,
        })
    };
    let joint = |name: &str, j: usize| -> Option<String> {
        let first = j == 1;
        Some(match name {
            "j" => j.to_string(),
            "i" => (j - 1).to_string(),
            "parent" if first => "head".into(),
            "parent" => format!("link{}", j - 1),
            "JOINT" => if first { "JOINT_1" } else { "JOINT" }.into(),
            "WAVE" => if first { "WAVE_1" } else { "WAVE" }.into(),
            "REFERENCE" => if first { "REFERENCE_1" } else { "REFERENCE" }.into(),
            "reference_note" if first => "fitted body wave plus tail_offset".into(),
            "reference_note" => "fitted body wave".into(),
            "fin_note" if j == n => " (carrying the caudal fin)".into(),
            "fin_note" => String::new(),
            other => return global(other),
        })
    };

    let mut out = String::new();
    let mut block: Option<Vec<&str>> = None;
    for (k, line) in template.lines().enumerate() {
        let at = |e: String| format!("line {}: {e}", k + 1);
        match (line.trim(), &mut block) {
            ("//@ each joint", None) => block = Some(Vec::new()),
            ("//@ end", Some(lines)) => {
                for j in 1..=n {
                    for l in lines.iter() {
                        out += &substitute(l, &|name| joint(name, j)).map_err(at)?;
                        out.push('\n');
                    }
                }
                block = None;
            }
            (marker, _) if marker.starts_with("//@") => {
                return Err(at(format!("misplaced {marker:?}")));
            }
            (_, Some(lines)) => lines.push(line),
            (_, None) => {
                let listed = list_per_joint(line, n, &joint).map_err(at)?;
                out += &substitute(&listed, &global).map_err(at)?;
                out.push('\n');
            }
        }
    }
    match block {
        Some(_) => Err("a `//@ each joint` block without its `//@ end`".into()),
        None => Ok(out),
    }
}

/// Replaces each `<<item>>` of `line` by the item for joints 1..n,
/// comma-separated.
fn list_per_joint(
    line: &str,
    n: usize,
    joint: &dyn Fn(&str, usize) -> Option<String>,
) -> Result<String, String> {
    let mut out = String::new();
    let mut rest = line;
    while let Some(start) = rest.find("<<") {
        let end = rest[start..].find(">>").ok_or("a `<<` without its `>>`")? + start;
        out += &rest[..start];
        let item = &rest[start + 2..end];
        let items: Result<Vec<String>, String> = (1..=n)
            .map(|j| substitute(item, &|name| joint(name, j)))
            .collect();
        out += &items?.join(", ");
        rest = &rest[end + 2..];
    }
    out += rest;
    Ok(out)
}

/// Replaces each `{name}` (letters and `_` between braces, nothing else:
/// Rust's own braces have spaces or other characters) by `value(name)`.
fn substitute(line: &str, value: &dyn Fn(&str) -> Option<String>) -> Result<String, String> {
    let mut out = String::new();
    let mut rest = line;
    while let Some(start) = rest.find('{') {
        out += &rest[..start];
        let after = &rest[start + 1..];
        let name_len = after
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(after.len());
        let name = &after[..name_len];
        if name_len > 0 && after[name_len..].starts_with('}') {
            out += &value(name).ok_or_else(|| format!("unknown placeholder {{{name}}}"))?;
            rest = &after[name_len + 1..];
        } else {
            out.push('{');
            rest = after;
        }
    }
    out += rest;
    Ok(out)
}
