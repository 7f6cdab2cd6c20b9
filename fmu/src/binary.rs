//! Checks on a built shared library before it is packaged: the object
//! format and machine of its platform, exactly the FMI functions of its
//! model and version (FMI 2.0's 34 of Co-Simulation, or those and the 10
//! of Model Exchange for a model that offers it; FMI 3.0's 75:
//! [`FmiVersion::exported_functions`](crate::FmiVersion::exported_functions))
//! plus what the platform forces ([`Platform::extra_exports`]) as its
//! dynamic symbols, and on Linux no glibc symbol version above
//! [`GLIBC_FLOOR`].
//!
//! The packager refuses to ship a library that fails any of them, so a
//! linker that exports more than it should, or a link against the build
//! machine's glibc, stops the build instead of reaching a user.

use object::elf::FileHeader64;
use object::read::elf::ElfFile;
use object::{BinaryFormat, Endianness, Object};

use crate::platforms::{GLIBC_FLOOR, Platform};

/// What a library holds that the checks look at.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Inspection {
    /// The dynamic symbols it exports, sorted.
    pub exports: Vec<String>,
    /// The highest `GLIBC_x.y` version it needs, if any.
    pub glibc: Option<(u32, u32)>,
}

/// Parses `GLIBC_2.17` as (2, 17).
pub fn glibc_version(name: &str) -> Option<(u32, u32)> {
    let v = name.strip_prefix("GLIBC_")?;
    let mut parts = v.split('.');
    let major = parts.next()?.parse().ok()?;
    let minor = parts.next().map_or(Some(0), |m| m.parse().ok())?;
    Some((major, minor))
}

/// The highest glibc version an ELF file needs (its `.gnu.version_r`).
fn elf_glibc(data: &[u8]) -> Result<Option<(u32, u32)>, String> {
    let elf = ElfFile::<FileHeader64<Endianness>>::parse(data).map_err(|e| e.to_string())?;
    let endian = elf.endian();
    let sections = elf.elf_section_table();
    let Some((mut needs, link)) = sections
        .gnu_verneed(endian, data)
        .map_err(|e| e.to_string())?
    else {
        return Ok(None);
    };
    let strings = sections
        .strings(endian, data, link)
        .map_err(|e| e.to_string())?;
    let mut highest = None;
    while let Some((_, mut aux)) = needs.next().map_err(|e| e.to_string())? {
        while let Some(a) = aux.next().map_err(|e| e.to_string())? {
            let name = a.name(endian, strings).map_err(|e| e.to_string())?;
            if let Some(v) = glibc_version(&String::from_utf8_lossy(name)) {
                highest = highest.max(Some(v));
            }
        }
    }
    Ok(highest)
}

/// Reads the exports and the glibc floor of a library.
pub fn inspect(data: &[u8]) -> Result<(object::File<'_>, Inspection), String> {
    let file = object::File::parse(data).map_err(|e| format!("not an object file: {e}"))?;
    let mut exports: Vec<String> = file
        .exports()
        .map_err(|e| format!("reading the exports: {e}"))?
        .iter()
        .map(|e| String::from_utf8_lossy(e.name()).into_owned())
        .collect();
    exports.sort();
    exports.dedup();
    let glibc = if file.format() == BinaryFormat::Elf && file.is_64() {
        elf_glibc(data)?
    } else {
        None
    };
    // A library without a dynamic symbol table would export nothing: say
    // so rather than report an empty list as a mismatch only.
    if file.format() == BinaryFormat::Elf && file.section_by_name(".dynsym").is_none() {
        return Err("no .dynsym section: not a shared library".into());
    }
    Ok((file, Inspection { exports, glibc }))
}

/// Every problem of `data` as the library of `platform` exporting exactly
/// `functions` (the `fmi2*` or `fmi3*` names) plus the platform's forced
/// extras; empty if none.
pub fn problems(platform: &Platform, functions: &[&str], data: &[u8]) -> Vec<String> {
    let (file, found) = match inspect(data) {
        Ok(x) => x,
        Err(e) => return vec![e],
    };
    let mut out = Vec::new();
    if file.format() != platform.format || file.architecture() != platform.architecture {
        out.push(format!(
            "is {:?} {:?}, but {} needs {:?} {:?}",
            file.format(),
            file.architecture(),
            platform.folder,
            platform.format,
            platform.architecture
        ));
    }
    let mut want: Vec<String> = functions
        .iter()
        .chain(platform.extra_exports)
        .map(|s| s.to_string())
        .collect();
    want.sort();
    let extra: Vec<&String> = found.exports.iter().filter(|e| !want.contains(e)).collect();
    let missing: Vec<&String> = want.iter().filter(|w| !found.exports.contains(w)).collect();
    if !extra.is_empty() {
        let shown: Vec<&str> = extra.iter().take(5).map(|s| s.as_str()).collect();
        out.push(format!(
            "exports {} symbols beyond the FMI functions ({}{})",
            extra.len(),
            shown.join(", "),
            if extra.len() > 5 { ", ..." } else { "" }
        ));
    }
    if !missing.is_empty() {
        out.push(format!("does not export {missing:?}"));
    }
    if platform.format == BinaryFormat::Elf
        && let Some(v) = found.glibc
        && v > GLIBC_FLOOR
    {
        out.push(format!(
            "needs GLIBC_{}.{}, above the floor GLIBC_{}.{}",
            v.0, v.1, GLIBC_FLOOR.0, GLIBC_FLOOR.1
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glibc_versions_parse_and_order() {
        assert_eq!(glibc_version("GLIBC_2.17"), Some((2, 17)));
        assert_eq!(glibc_version("GLIBC_2.2.5"), Some((2, 2)));
        assert_eq!(glibc_version("GLIBC_2"), Some((2, 0)));
        assert_eq!(glibc_version("GCC_3.0"), None);
        assert!(glibc_version("GLIBC_2.34") > Some(GLIBC_FLOOR));
        assert!(glibc_version("GLIBC_2.3.4") < Some(GLIBC_FLOOR));
    }

    #[test]
    fn garbage_is_not_a_library() {
        let p = crate::platforms::PLATFORMS[0];
        let problems = problems(&p, &["fmi2DoStep"], b"\x7fELF but not really");
        assert_eq!(problems.len(), 1, "{problems:?}");
    }

    #[test]
    fn the_running_test_executable_is_refused_for_every_platform() {
        // An executable of this host exports no fmi2 functions (and, for the
        // foreign platforms, has the wrong format or machine): each check
        // must say so.
        let exe = std::env::current_exe().expect("test executable");
        let data = std::fs::read(exe).expect("read");
        for p in crate::platforms::PLATFORMS {
            let found = problems(p, &["fmi2DoStep"], &data);
            assert!(
                found
                    .iter()
                    .any(|m| m.contains("does not export") || m.contains("not a shared library")),
                "{}: {found:?}",
                p.folder
            );
            if p.folder != "linux64" {
                assert!(
                    found.iter().any(|m| m.contains("needs")),
                    "{}: {found:?}",
                    p.folder
                );
            }
        }
    }
}
