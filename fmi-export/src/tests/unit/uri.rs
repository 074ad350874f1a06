//! Unit tests of `uri.rs`, kept out of the production file; a child module of it
//! (`#[path]`), so they reach its private items.

use super::*;

#[test]
fn accepts_the_spellings_importers_use() {
    for uri in [
        "file:///data/fmu/resources",
        "file:/data/fmu/resources",
        "file://localhost/data/fmu/resources",
        "FILE:///data/fmu/resources",
    ] {
        assert_eq!(
            resource_path(uri).unwrap(),
            PathBuf::from("/data/fmu/resources"),
            "{uri}"
        );
    }
}

#[cfg(unix)]
#[test]
fn decodes_percent_escapes() {
    assert_eq!(
        resource_path("file:///data/my%20fmu/r%C3%A9sources/").unwrap(),
        PathBuf::from("/data/my fmu/résources/")
    );
}

#[test]
fn refuses_what_it_cannot_map_to_a_local_path() {
    for uri in [
        "http://example.org/resources",
        "file://server/share/resources",
        "file:relative/path",
        "file:///data/bad%2",
        "file:///data/bad%zz",
        "/data/plain/path",
        "",
    ] {
        assert!(resource_path(uri).is_err(), "{uri}");
    }
}
