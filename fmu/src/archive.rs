//! Writing an FMU archive: a deterministic zip of named entries.

use std::io::{Cursor, Write};
use std::path::Path;

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// One file of the archive.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Entry {
    /// Path inside the archive, with forward slashes (for example
    /// `binaries/linux64/fish.so`).
    pub name: String,
    /// The file's bytes.
    pub data: Vec<u8>,
    /// Unix mode 0755 instead of 0644 (the shared library).
    pub executable: bool,
}

impl Entry {
    /// A regular file (mode 0644).
    pub fn file(name: impl Into<String>, data: impl Into<Vec<u8>>) -> Self {
        Entry {
            name: name.into(),
            data: data.into(),
            executable: false,
        }
    }
}

/// Why an entry name is not allowed in an FMU, or `None` if it is.
///
/// FMI 2.0 (section 2.1.1) and the validators (fmpy validate, the
/// Compliance Checker) want relative paths with forward slashes: no leading
/// `/` or `./`, no backslash, no `..` and no empty segment.
pub fn bad_entry_name(name: &str) -> Option<&'static str> {
    if name.is_empty() {
        Some("empty name")
    } else if name.starts_with('/') {
        Some("leading \"/\"")
    } else if name.starts_with("./") {
        Some("leading \"./\"")
    } else if name.contains('\\') {
        Some("backslash")
    } else if name
        .split('/')
        .any(|s| s == ".." || s == "." || s.is_empty())
    {
        Some("empty, \".\" or \"..\" path segment")
    } else {
        None
    }
}

/// The zip bytes of `entries`, in the given order, deflated, every
/// timestamp 1980-01-01 00:00 (the zip epoch) so the same entries always
/// give the same bytes.
pub fn zip_bytes(entries: &[Entry]) -> Result<Vec<u8>, String> {
    let mut seen = std::collections::HashSet::new();
    for e in entries {
        if let Some(why) = bad_entry_name(&e.name) {
            return Err(format!("archive entry {:?}: {why}", e.name));
        }
        if !seen.insert(e.name.as_str()) {
            return Err(format!("archive entry {:?} given twice", e.name));
        }
    }
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    for e in entries {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(if e.executable { 0o755 } else { 0o644 });
        zip.start_file(e.name.as_str(), options)
            .map_err(|err| format!("zip entry {}: {err}", e.name))?;
        zip.write_all(&e.data)
            .map_err(|err| format!("zip entry {}: {err}", e.name))?;
    }
    let cursor = zip.finish().map_err(|err| format!("zip: {err}"))?;
    Ok(cursor.into_inner())
}

/// Writes `entries` as a zip archive at `path` (through a temporary file in
/// the same folder, renamed into place, so a failed run leaves no
/// half-written FMU).
pub fn write_zip(path: &Path, entries: &[Entry]) -> Result<(), String> {
    let bytes = zip_bytes(entries)?;
    let tmp = path.with_extension("fmu.partial");
    std::fs::write(&tmp, &bytes).map_err(|e| format!("writing {}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("renaming to {}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read;

    fn sample() -> Vec<Entry> {
        vec![
            Entry::file("modelDescription.xml", "<x/>"),
            Entry {
                name: "binaries/linux64/fish.so".into(),
                data: vec![0x7f, b'E', b'L', b'F', 0, 1, 2, 3],
                executable: true,
            },
            Entry::file("documentation/index.html", "<html></html>".repeat(100)),
        ]
    }

    #[test]
    fn round_trip_names_content_and_modes() {
        let entries = sample();
        let bytes = zip_bytes(&entries).expect("zip");
        let mut archive = zip::ZipArchive::new(Cursor::new(bytes)).expect("readable zip");
        assert_eq!(archive.len(), entries.len());
        for (i, e) in entries.iter().enumerate() {
            let mut f = archive.by_index(i).expect("entry");
            assert_eq!(f.name().expect("utf-8 name"), e.name.as_str());
            assert_eq!(f.compression(), CompressionMethod::Deflated);
            assert_eq!(
                f.unix_mode().map(|m| m & 0o777),
                Some(if e.executable { 0o755 } else { 0o644 })
            );
            assert_eq!(f.last_modified(), Some(DateTime::default()));
            let mut data = Vec::new();
            f.read_to_end(&mut data).expect("read");
            assert_eq!(data, e.data);
        }
    }

    #[test]
    fn deterministic() {
        assert_eq!(zip_bytes(&sample()), zip_bytes(&sample()));
    }

    #[test]
    fn rejects_bad_names() {
        for bad in [
            "/modelDescription.xml",
            "./modelDescription.xml",
            "binaries\\linux64\\fish.so",
            "../x",
            "a//b",
            "",
        ] {
            assert!(bad_entry_name(bad).is_some(), "{bad:?} accepted");
            assert!(
                zip_bytes(&[Entry::file(bad, "x")]).is_err(),
                "{bad:?} zipped"
            );
        }
        assert_eq!(bad_entry_name("extra/fish_ref.csv"), None);
        let twice = [Entry::file("a", "1"), Entry::file("a", "2")];
        assert!(zip_bytes(&twice).is_err());
    }

    #[test]
    fn write_zip_to_a_temp_dir() {
        let dir = std::env::temp_dir().join(format!("fmu-archive-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let path = dir.join("t.fmu");
        write_zip(&path, &sample()).expect("written");
        let bytes = std::fs::read(&path).expect("read back");
        assert_eq!(bytes, zip_bytes(&sample()).expect("zip"));
        assert!(!path.with_extension("fmu.partial").exists());
        std::fs::remove_dir_all(&dir).expect("cleanup");
    }
}
