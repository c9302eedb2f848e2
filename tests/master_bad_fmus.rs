//! The master refuses damaged FMU files with an error that names the problem, and never
//! panics: random bytes, empty and truncated archives, no or invalid modelDescription.xml, a
//! GUID that does not match the binary, no binary for this platform, a binary that is not a
//! shared library. A refused instance's own reason (logged by the FMU) reaches the host's log.
//! Needs fmu-build/*.fmu built from the current source (`cargo xtask test` builds them first).

mod common;

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use lubejoint_cosim::master::{run, CoSimulationSetup, Coupling, MasterError, Slave};
use tempfile::TempDir;

const IDENTIFIERS: [&str; 2] = ["JournalBearing", "SliderCrank"];

/// The entries of the packaged `fmu-build/<identifier>.fmu` (built from the current source,
/// see `common::fmu_path`).
fn entries(identifier: &str) -> Vec<(String, Vec<u8>)> {
    let path = common::fmu_path(identifier);
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
    let entries = (0..archive.len())
        .map(|i| {
            let mut file = archive.by_index(i).unwrap();
            let mut data = Vec::new();
            file.read_to_end(&mut data).unwrap();
            (file.name().to_owned(), data)
        })
        .collect();
    entries
}

fn write_zip(dir: &TempDir, name: &str, entries: &[(String, Vec<u8>)]) -> PathBuf {
    let path = dir.path().join(name);
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    for (entry, data) in entries {
        zip.start_file(entry.as_str(), options).unwrap();
        zip.write_all(data).unwrap();
    }
    zip.finish().unwrap();
    path
}

fn write_bytes(dir: &TempDir, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// Slave::load must fail with FmuLoad; returns the whole message.
fn load_error(path: &Path, instance: &str) -> String {
    match Slave::load(path, instance) {
        Ok(_) => panic!("{} was accepted", path.display()),
        Err(error @ MasterError::FmuLoad { .. }) => error.to_string(),
        Err(other) => panic!("{}: not a load error: {other}", path.display()),
    }
}

fn assert_mentions(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(message.contains(part), "'{part}' not in: {message}");
    }
}

fn xml_of(entries: &[(String, Vec<u8>)]) -> String {
    let xml = &entries
        .iter()
        .find(|(name, _)| name == "modelDescription.xml")
        .unwrap()
        .1;
    String::from_utf8(xml.clone()).unwrap()
}

fn replace_xml(entries: &[(String, Vec<u8>)], xml: &str) -> Vec<(String, Vec<u8>)> {
    entries
        .iter()
        .map(|(name, data)| {
            let data = if name == "modelDescription.xml" {
                xml.as_bytes().to_vec()
            } else {
                data.clone()
            };
            (name.clone(), data)
        })
        .collect()
}

fn without(entries: &[(String, Vec<u8>)], prefix: &str) -> Vec<(String, Vec<u8>)> {
    entries
        .iter()
        .filter(|(name, _)| !name.starts_with(prefix))
        .cloned()
        .collect()
}

#[test]
fn the_packaged_fmus_load() {
    for identifier in IDENTIFIERS {
        Slave::load(&common::fmu_path(identifier), "good").unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn files_that_are_not_zip_archives_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read(common::fmu_path(common::FMU)).unwrap();
    // A fixed pseudo-random byte stream (xorshift), so failures reproduce.
    let mut x = 0x9e37_79b9_7f4a_7c15_u64;
    let noise: Vec<u8> = (0..4096)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x as u8
        })
        .collect();
    let cases: [(&str, &[u8]); 5] = [
        ("empty.fmu", &[]),
        ("noise.fmu", &noise),
        ("half.fmu", &good[..good.len() / 2]),
        ("tail-cut.fmu", &good[..good.len() - 10]),
        ("text.fmu", b"<fmiModelDescription/>"),
    ];
    for (name, bytes) in cases {
        let message = load_error(&write_bytes(&dir, name, bytes), "bad");
        assert_mentions(&message, &[name, "not a valid .fmu (zip) archive"]);
    }
    let message = load_error(Path::new("fmu-build/NoSuch.fmu"), "bad");
    assert_mentions(&message, &["NoSuch.fmu", "no such file"]);
}

#[test]
fn a_missing_or_invalid_model_description_is_named() {
    let dir = tempfile::tempdir().unwrap();
    for identifier in IDENTIFIERS {
        let entries = entries(identifier);
        let path = write_zip(
            &dir,
            &format!("{identifier}-no-xml.fmu"),
            &without(&entries, "modelDescription.xml"),
        );
        assert_mentions(
            &load_error(&path, "bad"),
            &["no readable modelDescription.xml"],
        );

        let xml = xml_of(&entries);
        let broken = replace_xml(&entries, &xml[..xml.len() / 2]);
        let path = write_zip(&dir, &format!("{identifier}-half-xml.fmu"), &broken);
        assert_mentions(
            &load_error(&path, "bad"),
            &["modelDescription.xml is invalid"],
        );

        let start = xml.find("<CoSimulation").unwrap();
        let end = start + xml[start..].find("/>").unwrap() + 2;
        let model_exchange = format!("<ModelExchange modelIdentifier=\"{identifier}\"/>");
        let no_cs = format!("{}{model_exchange}{}", &xml[..start], &xml[end..]);
        let path = write_zip(
            &dir,
            &format!("{identifier}-me.fmu"),
            &replace_xml(&entries, &no_cs),
        );
        assert_mentions(&load_error(&path, "bad"), &["no <CoSimulation> interface"]);
    }
}

#[test]
fn a_guid_that_does_not_match_the_binary_is_refused_with_the_fmus_reason() {
    let dir = tempfile::tempdir().unwrap();
    common::host_log::install();
    for identifier in IDENTIFIERS {
        let entries = entries(identifier);
        let xml = xml_of(&entries);
        let start = xml.find("guid=\"{").unwrap() + "guid=\"{".len();
        let guid = &xml[start..start + 36];
        let altered_guid = "00000000-1111-2222-3333-444444444444";
        let altered = replace_xml(&entries, &xml.replace(guid, altered_guid));
        let path = write_zip(&dir, &format!("{identifier}-guid.fmu"), &altered);
        let instance = format!("guid-{identifier}");
        let message = load_error(&path, &instance);
        assert_mentions(
            &message,
            &["fmi2Instantiate refused", altered_guid, "GUID mismatch"],
        );
        // The FMU's own words, through the importer's logger callback.
        let logged = common::host_log::records_of(&instance);
        let reason = logged
            .iter()
            .find(|(level, _, text)| *level == log::Level::Error && text.contains(altered_guid));
        let (_, _, reason) = reason.unwrap_or_else(|| panic!("no FMU log for {instance}"));
        assert_mentions(reason, &["does not match this binary", guid]);
    }
}

#[test]
fn a_missing_or_broken_binary_is_named() {
    let dir = tempfile::tempdir().unwrap();
    for identifier in IDENTIFIERS {
        let entries = entries(identifier);
        let expected = format!("binaries/linux64/{identifier}.so");
        let bare = without(&entries, "binaries/");
        let path = write_zip(&dir, &format!("{identifier}-no-binary.fmu"), &bare);
        assert_mentions(
            &load_error(&path, "bad"),
            &[&expected, "no binary", "binaries in the archive: none"],
        );

        let mut windows_only = bare.clone();
        windows_only.push((format!("binaries/win64/{identifier}.dll"), b"MZ".to_vec()));
        let path = write_zip(&dir, &format!("{identifier}-win64.fmu"), &windows_only);
        assert_mentions(
            &load_error(&path, "bad"),
            &[&expected, &format!("win64/{identifier}.dll")],
        );

        let mut garbage = bare;
        garbage.push((
            expected.clone(),
            b"\x7fELF but not really a library".to_vec(),
        ));
        let path = write_zip(&dir, &format!("{identifier}-garbage-binary.fmu"), &garbage);
        assert_mentions(
            &load_error(&path, "bad"),
            &["cannot load the binary", &expected],
        );
    }
}

#[test]
fn the_master_run_stops_at_a_bad_fmu_with_the_load_error() {
    let dir = tempfile::tempdir().unwrap();
    let bearing = entries(common::FMU);
    let path = write_zip(&dir, "run-no-binary.fmu", &without(&bearing, "binaries/"));
    let setup = CoSimulationSetup {
        bearing_fmu: path.clone(),
        crank_fmu: common::fmu_path(common::CRANK_FMU),
        bearing_parameters: vec![],
        crank_parameters: vec![],
        coupling: Coupling::linearized_default(),
        end_time_s: 1e-3,
        end_crank_angle_rad: 1.0,
        points_per_revolution: 360,
        record_coefficients: false,
    };
    match run(&setup, &mut |_| {}) {
        Err(MasterError::FmuLoad { path: p, reason }) => {
            assert_eq!(p, path);
            assert_mentions(&reason, &["no binary"]);
        }
        other => panic!("expected a load error, got {:?}", other.map(|r| r.stats)),
    }
}
