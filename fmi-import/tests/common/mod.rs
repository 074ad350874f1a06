//! Builds the stand-in FMU libraries from C and packs them into FMU archives.

#![allow(dead_code)] // each test binary uses a different part

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use zip::write::SimpleFileOptions;

pub const STUB_GUID: &str = "{stub-0000-guid}";

/// Value references of the stub FMU (see fixtures/stub_fmu.c).
pub mod vr {
    pub const X: u32 = 0;
    pub const U: u32 = 1;
    pub const COUNTER: u32 = 2;
    pub const FLAG: u32 = 3;
    pub const LABEL: u32 = 4;
    pub const RESOURCE_LOCATION: u32 = 5;
    pub const TIME: u32 = 6;
    pub const LIVE_STATES: u32 = 7;
    pub const INSTANCES_IN_PROCESS: u32 = 8;
}

pub const STUB_MODEL_DESCRIPTION: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="stub" guid="{stub-0000-guid}">
  <CoSimulation modelIdentifier="stub" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <LogCategories><Category name="logEvents"/><Category name="logLong"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="counter" valueReference="2"><Integer/></ScalarVariable>
    <ScalarVariable name="flag" valueReference="3"><Boolean/></ScalarVariable>
    <ScalarVariable name="label" valueReference="4"><String/></ScalarVariable>
    <ScalarVariable name="resourceLocation" valueReference="5"><String/></ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>
"#;

/// Compiles `fixtures/<source>` into a shared library once per test process.
fn compile(source: &str, cell: &'static OnceLock<PathBuf>) -> &'static Path {
    cell.get_or_init(|| {
        let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
        let out_dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fmi-import-fixtures");
        std::fs::create_dir_all(&out_dir).unwrap();
        let stem = source.trim_end_matches(".c");
        // Test binaries run concurrently: build under a private name, then
        // rename, which replaces the file atomically.
        let tmp = out_dir.join(format!("{stem}.{}.so.tmp", std::process::id()));
        let out = out_dir.join(format!("{stem}.so"));
        let status = Command::new(env!("FMI_IMPORT_TEST_CC"))
            .args(["-shared", "-fPIC", "-O1", "-Wall", "-Wextra", "-o"])
            .arg(&tmp)
            .arg(fixtures.join(source))
            .status()
            .expect("C compiler runs");
        assert!(status.success(), "compiling {source} failed");
        std::fs::rename(&tmp, &out).unwrap();
        out
    })
}

/// The stand-in FMU's shared library.
pub fn stub_library() -> &'static Path {
    static CELL: OnceLock<PathBuf> = OnceLock::new();
    compile("stub_fmu.c", &CELL)
}

/// A shared library exporting only `fmi2GetVersion`.
pub fn only_version_library() -> &'static Path {
    static CELL: OnceLock<PathBuf> = OnceLock::new();
    compile("only_version.c", &CELL)
}

/// Writes a zip archive with the given `(name, contents)` entries; names
/// ending in `/` become directory entries.
pub fn write_zip(path: &Path, entries: &[(&str, &[u8])]) {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    let options = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for (name, contents) in entries {
        if let Some(dir) = name.strip_suffix('/') {
            zip.add_directory(dir, options).unwrap();
        } else {
            zip.start_file(*name, options).unwrap();
            zip.write_all(contents).unwrap();
        }
    }
    zip.finish().unwrap();
}

/// A fresh path for a test's scratch file.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fmi-import-scratch");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(format!("{}-{name}", std::process::id()))
}
