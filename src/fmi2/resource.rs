//! The `fmuResourceLocation` argument of fmi2Instantiate.
#![forbid(unsafe_code)]

use percent_encoding::percent_decode_str;
use std::path::PathBuf;

/// Turns a resource location URI into a directory path.
///
/// Importers disagree on the spelling of a local file URI, and all of these name the same
/// directory `/abs/path`:
///
/// * `file:///abs/path`: RFC 8089 with an empty authority (fmpy, FMI Library);
/// * `file:/abs/path`: no authority at all (Java's `File.toURI`, some FMI tools);
/// * `file://localhost/abs/path`: the host that RFC 8089 says means "this machine";
/// * `file:////abs/path`: `file:///` glued to an absolute path (OMSimulator). The authority is
///   empty and the path `//abs/path`, which POSIX resolves like `/abs/path`.
///
/// %-escapes are decoded to bytes, so any local path (spaces, non-ASCII UTF-8, even bytes that
/// are not UTF-8) can be named. `?` and `#` are kept as part of the path: importers that build
/// the URI by concatenation do not escape them, and an FMU location never has a query.
///
/// Anything else (another scheme, a relative path, a bad %-escape, a host other than
/// `localhost`) is an error message naming the URI.
pub fn parse_resource_location(uri: &str) -> Result<PathBuf, String> {
    let rest = strip_prefix_ignore_case(uri, "file:")
        .ok_or_else(|| format!("resource location '{uri}' is not a file: URI"))?;
    let path = match rest.strip_prefix("//") {
        // `file://authority/path`: the authority ends at the next '/'.
        Some(after) => {
            let (host, path) = after.split_at(after.find('/').unwrap_or(after.len()));
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return Err(format!(
                    "resource location '{uri}' names the remote host '{host}'; only local \
                     files are supported"
                ));
            }
            path
        }
        None => rest,
    };
    if !path.starts_with('/') {
        return Err(format!(
            "resource location '{uri}' is not an absolute file: URI"
        ));
    }
    if let Some(at) = invalid_escape(path) {
        return Err(format!(
            "resource location '{uri}' has an invalid %-escape '{}'",
            &path[at..(at + 3).min(path.len())]
        ));
    }
    let bytes: Vec<u8> = percent_decode_str(path).collect();
    // One leading '/' for any number: `//p` means `/p` on Linux, and a path that prints the
    // way the user wrote it is easier to recognise in the log.
    let start = bytes.iter().position(|&b| b != b'/').unwrap_or(bytes.len());
    let mut normalised = vec![b'/'];
    normalised.extend_from_slice(&bytes[start..]);
    path_from_bytes(normalised, uri)
}

/// `percent_decode_str` keeps a malformed escape literally; in a URI it is a mistake worth
/// reporting, so the first one's byte offset is returned.
fn invalid_escape(text: &str) -> Option<usize> {
    let bytes = text.as_bytes();
    bytes.iter().enumerate().find_map(|(i, &b)| {
        let hex = |k: usize| bytes.get(i + k).is_some_and(u8::is_ascii_hexdigit);
        (b == b'%' && !(hex(1) && hex(2))).then_some(i)
    })
}

fn strip_prefix_ignore_case<'a>(text: &'a str, prefix: &str) -> Option<&'a str> {
    let head = text.get(..prefix.len())?;
    head.eq_ignore_ascii_case(prefix)
        .then(|| &text[prefix.len()..])
}

#[cfg(unix)]
fn path_from_bytes(bytes: Vec<u8>, _uri: &str) -> Result<PathBuf, String> {
    use std::os::unix::ffi::OsStringExt;
    Ok(PathBuf::from(std::ffi::OsString::from_vec(bytes)))
}

#[cfg(not(unix))]
fn path_from_bytes(bytes: Vec<u8>, uri: &str) -> Result<PathBuf, String> {
    String::from_utf8(bytes)
        .map(PathBuf::from)
        .map_err(|_| format!("resource location '{uri}' does not decode to UTF-8"))
}

#[cfg(test)]
mod tests {
    use super::*;

    // Expected paths follow RFC 8089 (file URI scheme: empty authority or "localhost" is the
    // local machine, Appendix B `file:/path`) and RFC 3986 section 2.1 percent-encoding.
    #[test]
    fn accepts_every_local_spelling() {
        for uri in [
            "file:///tmp/fmu/resources",
            "file:/tmp/fmu/resources",
            "file:////tmp/fmu/resources",
            "file://localhost/tmp/fmu/resources",
            "file://LocalHost/tmp/fmu/resources",
            "FILE:///tmp/fmu/resources",
        ] {
            assert_eq!(
                parse_resource_location(uri),
                Ok(PathBuf::from("/tmp/fmu/resources")),
                "{uri}"
            );
        }
    }

    #[test]
    fn decodes_percent_escapes() {
        // "é" is U+00E9, UTF-8 C3 A9; "%25" is a literal '%'.
        assert_eq!(
            parse_resource_location("file:////tmp/my%20fmu/r%C3%A9s%25"),
            Ok(PathBuf::from("/tmp/my fmu/rés%"))
        );
        assert_eq!(
            parse_resource_location("file:///tmp/a#b?c"),
            Ok(PathBuf::from("/tmp/a#b?c"))
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_path_need_not_be_utf8() {
        use std::os::unix::ffi::OsStrExt;
        let path = parse_resource_location("file:///tmp/x%FF").unwrap();
        assert_eq!(path.as_os_str().as_bytes(), b"/tmp/x\xff");
    }

    #[test]
    fn rejects_other_schemes_hosts_and_bad_escapes() {
        for (uri, says) in [
            ("http://example.org/resources", "not a file: URI"),
            ("file://server/share", "remote host 'server'"),
            ("file://server", "remote host 'server'"),
            ("file:relative/path", "not an absolute"),
            ("file://", "not an absolute"),
            ("/tmp/plain/path", "not a file: URI"),
            ("file:///tmp/bad%zz", "invalid %-escape '%zz'"),
            ("file:///tmp/cut%2", "invalid %-escape '%2'"),
        ] {
            let message = parse_resource_location(uri).unwrap_err();
            assert!(
                message.contains(says) && message.contains(uri),
                "{uri}: {message}"
            );
        }
    }
}
