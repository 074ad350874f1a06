//! Unpacking FMU archives made here with the zip crate.

mod common;

use std::fs;

use common::{scratch, stub_library, vr, write_zip, STUB_MODEL_DESCRIPTION};
use fmi_import::{Error, Fmu, Status, VarType, PLATFORM};

fn stub_fmu(name: &str) -> std::path::PathBuf {
    let path = scratch(name);
    let binary = fs::read(stub_library()).unwrap();
    let binary_entry = format!("binaries/{PLATFORM}/stub.so");
    write_zip(
        &path,
        &[
            ("modelDescription.xml", STUB_MODEL_DESCRIPTION.as_bytes()),
            ("binaries/", b""),
            (&binary_entry, &binary),
            ("resources/", b""),
            ("resources/tables/gait.csv", b"t,q\n0,0\n"),
            ("./documentation/index.html", b"<html/>"),
        ],
    );
    path
}

#[test]
fn unpacks_entries_where_they_belong() {
    let fmu = Fmu::unpack(stub_fmu("layout.fmu")).unwrap();
    let dir = fmu.dir().to_path_buf();
    assert!(dir.starts_with(std::env::temp_dir()));
    assert_eq!(
        fs::read_to_string(dir.join("modelDescription.xml")).unwrap(),
        STUB_MODEL_DESCRIPTION
    );
    assert_eq!(
        fs::read(dir.join("resources/tables/gait.csv")).unwrap(),
        b"t,q\n0,0\n"
    );
    assert!(dir.join("documentation/index.html").is_file());
    assert_eq!(
        fmu.binary_path(),
        dir.join(format!("binaries/{PLATFORM}/stub.so"))
    );
    assert!(fmu.binary_path().is_file());
    assert_eq!(fmu.resources_dir(), dir.join("resources"));

    let md = fmu.model_description();
    assert_eq!(md.model_identifier, "stub");
    assert_eq!(md.vr("u"), Some((vr::U, VarType::Real)));
    assert_eq!(md.vr("label"), Some((vr::LABEL, VarType::String)));
    assert_eq!(md.log_categories, ["logEvents", "logLong"]);
    assert_eq!(md.default_experiment.unwrap().step_size, Some(0.1));

    drop(fmu);
    assert!(!dir.exists(), "the temporary directory is removed on drop");
}

#[test]
fn unpacked_fmu_runs_with_its_resources() {
    let fmu = Fmu::unpack(stub_fmu("run.fmu")).unwrap();
    let dir = fmu.dir().to_path_buf();
    let uri = fmu.resource_uri();
    assert_eq!(uri, format!("file://{}/resources", dir.display()));
    let md = fmu.model_description().clone();
    let lib = fmu.load().unwrap();
    drop(fmu);
    assert!(dir.exists(), "the library keeps the files alive");

    let inst = lib.instantiate("s", &md.guid, Some(&uri), true).unwrap();
    drop(lib);
    let mut location = [None];
    assert_eq!(
        inst.get_string(&[vr::RESOURCE_LOCATION], &mut location),
        Status::Ok
    );
    assert_eq!(location[0].as_deref(), Some(uri.as_str()));
    assert_eq!(
        inst.take_log()[0].message,
        format!("instantiated s (resources: {uri})")
    );
    let (u, _) = md.vr("u").unwrap();
    assert_eq!(inst.set_real(&[u], &[3.0]), Status::Ok);
    assert_eq!(inst.do_step(0.0, 1.0, true), Status::Ok);
    let mut x = [0.0];
    assert_eq!(inst.get_real(&[md.vr("x").unwrap().0], &mut x), Status::Ok);
    assert_eq!(x, [4.0]);
    drop(inst);
    assert!(!dir.exists(), "removed once the last instance is gone");
}

#[test]
fn entries_escaping_the_directory_are_refused() {
    for bad in [
        "../escape.txt",
        "resources/../../escape.txt",
        "/tmp/absolute.txt",
    ] {
        let path = scratch("evil.fmu");
        write_zip(
            &path,
            &[
                ("modelDescription.xml", STUB_MODEL_DESCRIPTION.as_bytes()),
                (bad, b"gotcha"),
            ],
        );
        match Fmu::unpack(&path) {
            Err(Error::UnsafeZipEntry(name)) => assert_eq!(name, bad),
            other => panic!("{bad}: expected UnsafeZipEntry, got {other:?}"),
        }
    }
}

#[test]
fn duplicate_entries_are_refused() {
    let path = scratch("dup.fmu");
    // The zip writer refuses the same name twice, but not two spellings of
    // one path.
    write_zip(
        &path,
        &[
            ("modelDescription.xml", STUB_MODEL_DESCRIPTION.as_bytes()),
            ("resources/a", b"1"),
            ("resources//a", b"2"),
        ],
    );
    match Fmu::unpack(&path) {
        Err(Error::Io { context, .. }) => assert!(context.contains("resources"), "{context}"),
        other => panic!("expected an I/O error for the second copy, got {other:?}"),
    }
}

#[test]
fn broken_archives_are_errors() {
    let not_zip = scratch("not-zip.fmu");
    fs::write(&not_zip, b"definitely not a zip").unwrap();
    assert!(matches!(Fmu::unpack(&not_zip), Err(Error::Zip(_))));

    assert!(matches!(
        Fmu::unpack(scratch("does-not-exist.fmu")),
        Err(Error::Io { .. })
    ));

    let no_md = scratch("no-md.fmu");
    write_zip(&no_md, &[("resources/x", b"")]);
    match Fmu::unpack(&no_md) {
        Err(Error::Io { context, .. }) => assert!(context.contains("modelDescription.xml")),
        other => panic!("expected an I/O error, got {other:?}"),
    }

    let bad_md = scratch("bad-md.fmu");
    write_zip(
        &bad_md,
        &[("modelDescription.xml", b"<fmiModelDescription")],
    );
    assert!(matches!(
        Fmu::unpack(&bad_md),
        Err(Error::ModelDescription(_))
    ));
}

#[test]
fn missing_binary_is_reported_on_load() {
    let path = scratch("source-only.fmu");
    write_zip(
        &path,
        &[("modelDescription.xml", STUB_MODEL_DESCRIPTION.as_bytes())],
    );
    let fmu = Fmu::unpack(&path).unwrap();
    match fmu.load() {
        Err(Error::MissingBinary(p)) => assert_eq!(p, fmu.binary_path()),
        other => panic!("expected MissingBinary, got {other:?}"),
    }
}

#[test]
fn separate_unpacks_do_not_share_globals() {
    let count = |inst: &fmi_import::Instance| {
        let mut n = [0];
        assert_eq!(
            inst.get_integer(&[vr::INSTANCES_IN_PROCESS], &mut n),
            Status::Ok
        );
        n[0]
    };
    let path = stub_fmu("twice.fmu");
    let (a, b) = (Fmu::unpack(&path).unwrap(), Fmu::unpack(&path).unwrap());
    let guid = &a.model_description().guid;
    let a1 = a
        .load()
        .unwrap()
        .instantiate("a1", guid, None, false)
        .unwrap();
    let a2 = a
        .load()
        .unwrap()
        .instantiate("a2", guid, None, false)
        .unwrap();
    let b1 = b
        .load()
        .unwrap()
        .instantiate("b1", guid, None, false)
        .unwrap();
    assert_eq!((count(&a1), count(&a2)), (2, 2), "one copy, loaded twice");
    assert_eq!(count(&b1), 1, "the other copy has its own globals");
    drop(a2);
    assert_eq!(count(&a1), 1);
}
