//! The serialized FMU state's format is versioned (src/fmi2/state.rs `WIRE_FORMAT`). postcard
//! reads a struct by the reader's field list, so a state written by another layout would be
//! misread, not refused: the version must change with every change of a serialized field.
//!
//! The fixtures in tests/fixtures/ are states serialized by this release through the real
//! FMUs. This test fails when the bytes a known state serializes to change without a new
//! format (the layout changed), and checks that a state of another format is refused with a
//! message that says "version mismatch". After a deliberate layout change: bump WIRE_FORMAT,
//! then regenerate the fixtures with
//!
//! ```sh
//! cargo xtask fmu && LUBEJOINT_WRITE_STATE_FIXTURES=1 cargo test --release --test fmi_state_format
//! ```

mod common;

use common::raw::status_name;
use common::session::Session;
use common::*;
use std::path::PathBuf;

const REGENERATE: &str = "bump WIRE_FORMAT (src/fmi2/state.rs) and regenerate the fixture with \
    `cargo xtask fmu && LUBEJOINT_WRITE_STATE_FIXTURES=1 cargo test --release --test fmi_state_format`";

/// Where the first header byte after the 4-byte magic sits: postcard writes `[u8; 4]` raw and
/// the u16 format as a varint, one byte below 128.
const FORMAT_BYTE: usize = 4;

fn fixture_path(identifier: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("tests/fixtures/{identifier}.state"))
}

/// A bearing whose every parameter and input differs from its start value and from each
/// other, so that two fields swapped in the layout change the bytes. The Finite model with the
/// paper's mesh is built at initialization (its serialized options and warm-start vectors are
/// part of the bytes) but not evaluated, so the bytes hold no solver result.
fn known_bearing(s: &Session) {
    s.initialize(|s| {
        for (name, value) in [
            ("D", 0.031),
            ("L", 0.017),
            ("c", 37e-6),
            ("mu", 0.0291),
            ("accuracy", 0.0033),
            ("supply_pressure", 12345.0),
            ("groove_angle", 0.25),
            ("groove_width", 0.3),
            ("ambient_pressure", 2345.0),
            ("initial_fill", 0.75),
        ] {
            s.set_real(name, value);
        }
        for (name, value) in [
            ("model", 4),
            ("quadrature", 2),
            ("quadrature_points", 77),
            ("n_theta", 12),
            ("n_z", 6),
            ("cavitation", 3),
            ("mesh", 3),
            ("supply", 3),
            ("groove_count", 3),
        ] {
            s.set_integer(name, value);
        }
    });
    for (name, value) in [
        ("e_x", 3e-6),
        ("e_y", -4e-6),
        ("v_x", 1e-4),
        ("v_y", -2e-4),
        ("omega", 123.5),
    ] {
        s.set_real(name, value);
    }
}

/// The crank at its start values, initialized: its state holds the initial mechanism state
/// computed from them.
fn known_crank(s: &Session) {
    s.initialize(|s| s.set_real("crank_speed_0", 211.0));
}

/// Compares the state `make` leaves with the fixture (or writes the fixture), then checks the
/// fixture restores into a fresh instance with the values `make` set.
fn check_fixture(identifier: &str, make: fn(&Session), restored: fn(&Session)) {
    let s = Session::new(identifier);
    make(&s);
    let bytes = s.serialize();
    let path = fixture_path(identifier);
    if std::env::var_os("LUBEJOINT_WRITE_STATE_FIXTURES").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &bytes).unwrap();
        eprintln!("wrote {}", path.display());
    }
    let fixture =
        std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}; {REGENERATE}", path.display()));
    assert_eq!(
        bytes[FORMAT_BYTE], fixture[FORMAT_BYTE],
        "{identifier}: WIRE_FORMAT is now {}, the fixture has format {}: regenerate the \
         fixture for the new format with `cargo xtask fmu && LUBEJOINT_WRITE_STATE_FIXTURES=1 \
         cargo test --release --test fmi_state_format`",
        bytes[FORMAT_BYTE], fixture[FORMAT_BYTE]
    );
    assert!(
        bytes == fixture,
        "{identifier}: serialized layout changed ({} bytes now, {} in {}): {REGENERATE}",
        bytes.len(),
        fixture.len(),
        path.display()
    );

    // (a) The fixture deserializes in a fresh instance and gives back what was set.
    let fresh = Session::new(identifier);
    fresh.initialize(|_| {});
    let (status, errors) = fresh.restore(&fixture);
    fresh.ok(status, &format!("deserialize the fixture ({errors:?})"));
    restored(&fresh);
    // (b) What was restored serializes to the fixture again: nothing was dropped or misread.
    assert!(
        fresh.serialize() == fixture,
        "{identifier}: the restored fixture re-serializes differently"
    );
}

#[test]
fn bearing_state_matches_the_fixture_of_this_format() {
    check_fixture(FMU, known_bearing, |s| {
        // The values known_bearing set, read back from the restored fixture.
        assert_eq!(s.real("c"), 37e-6);
        assert_eq!(s.real("groove_width"), 0.3);
        assert_eq!(s.integer("n_theta"), 12);
        assert_eq!(s.integer("groove_count"), 3);
        assert_eq!(s.real("e_y"), -4e-6);
        assert_eq!(s.real("omega"), 123.5);
        assert_eq!(s.real("ambient_pressure"), 2345.0);
        assert_eq!(s.real("initial_fill"), 0.75);
        assert_eq!(s.integer("cavitation"), 3);
    });
}

#[test]
fn crank_state_matches_the_fixture_of_this_format() {
    check_fixture(CRANK_FMU, known_crank, |s| {
        // Top dead centre at the start (docs/theory.md): q = 0, q̇ = crank_speed_0.
        assert_eq!(s.real("crank_speed_0"), 211.0);
        assert_eq!(s.real("q"), 0.0);
        assert_eq!(s.real("q_dot"), 211.0);
    });
}

#[test]
fn a_state_of_another_format_is_refused_with_a_version_mismatch() {
    let s = Session::new(FMU);
    known_bearing(&s);
    let mut bytes = s.serialize();
    let current = bytes[FORMAT_BYTE];
    assert!(current > 1 && current < 128, "one-byte varint format");
    bytes[FORMAT_BYTE] = current - 1;
    let fresh = Session::new(FMU);
    fresh.initialize(|_| {});
    let (status, errors) = fresh.restore(&bytes);
    assert_eq!(status_name(status), "fmi2Error");
    let expected = format!("format {}, expected {current}", current - 1);
    assert!(
        errors
            .iter()
            .any(|m| m.contains("version mismatch") && m.contains(&expected)),
        "the refusal names both versions: {errors:?}"
    );
}
