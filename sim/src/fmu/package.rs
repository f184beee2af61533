//! The `.fmu` archive: `modelDescription.xml`, `binaries/<platform>/<id>.<ext>` and the
//! `sources/` the binary was compiled from, deflated, with fixed time stamps so that the
//! same files give the same archive.

use std::io::{Cursor, Write};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use super::build::Platform;

/// The bytes of the `.fmu` holding `description`, the shared `library` of model
/// `identifier` for `platform`, and the text files `sources` (paths inside the archive).
pub fn package(
    identifier: &str,
    description: &str,
    library: &[u8],
    platform: Platform,
    sources: &[(String, &str)],
) -> Result<Vec<u8>, super::FmuError> {
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644);
    let binary = format!(
        "binaries/{}/{identifier}.{}",
        platform.folder, platform.extension
    );
    let texts = sources
        .iter()
        .map(|(name, text)| (name.as_str(), text.as_bytes()));
    let files = [
        ("modelDescription.xml", description.as_bytes()),
        (binary.as_str(), library),
    ];
    for (name, bytes) in files.into_iter().chain(texts) {
        zip.start_file(name, options)
            .map_err(super::FmuError::Archive)?;
        zip.write_all(bytes)
            .map_err(super::FmuError::ArchiveWrite)?;
    }
    let cursor = zip.finish().map_err(super::FmuError::Archive)?;
    Ok(cursor.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_archive_holds_the_description_the_library_and_the_sources_and_is_reproducible() {
        let platform = Platform {
            folder: "linux64",
            cargo_prefix: "lib",
            extension: "so",
        };
        let sources = [("sources/src/lib.rs".to_string(), "//! m")];
        let a = package("m", "<xml/>", b"\x7fELF...", platform, &sources).unwrap();
        let b = package("m", "<xml/>", b"\x7fELF...", platform, &sources).unwrap();
        assert_eq!(a, b, "same files, same bytes");
        let mut archive = zip::ZipArchive::new(Cursor::new(a)).unwrap();
        let names: Vec<String> = archive
            .file_names()
            .map(|n| n.expect("a file name").into_owned())
            .collect();
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                "binaries/linux64/m.so",
                "sources/src/lib.rs"
            ]
        );
        let mut text = String::new();
        std::io::Read::read_to_string(
            &mut archive.by_name("modelDescription.xml").unwrap(),
            &mut text,
        )
        .unwrap();
        assert_eq!(text, "<xml/>");
    }
}
