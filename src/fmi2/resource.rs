//! The `fmuResourceLocation` argument of fmi2Instantiate.
#![forbid(unsafe_code)]

use std::path::PathBuf;

/// Turns a resource location URI into a directory path.
///
/// Importers disagree on the spelling of local file URIs: `file:///abs/path` (RFC 8089),
/// `file:/abs/path` (Java, some FMI tools) and `file://localhost/abs/path`. All three are
/// accepted, with %-escapes decoded. Anything else is an error message.
pub fn parse_resource_location(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file://localhost/")
        .or_else(|| uri.strip_prefix("file:///"))
        .or_else(|| uri.strip_prefix("file:/"))
        .ok_or_else(|| format!("resource location '{uri}' is not a local file:/ URI"))?;
    // `file:/` followed by a second '/' (file://host/...) names a remote host.
    if rest.starts_with('/') {
        return Err(format!(
            "resource location '{uri}' names a remote host; only local files are supported"
        ));
    }
    let decoded = percent_decode(rest)
        .ok_or_else(|| format!("resource location '{uri}' has an invalid %-escape"))?;
    Ok(PathBuf::from(format!("/{decoded}")))
}

fn percent_decode(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = text.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    // Expected paths follow RFC 8089 (file URI scheme) and RFC 3986 percent-encoding.
    #[test]
    fn accepts_the_three_local_spellings() {
        for uri in [
            "file:///tmp/fmu/resources",
            "file:/tmp/fmu/resources",
            "file://localhost/tmp/fmu/resources",
        ] {
            assert_eq!(
                parse_resource_location(uri).unwrap(),
                PathBuf::from("/tmp/fmu/resources"),
                "{uri}"
            );
        }
    }

    #[test]
    fn decodes_percent_escapes() {
        assert_eq!(
            parse_resource_location("file:///tmp/my%20fmu/r%C3%A9s").unwrap(),
            PathBuf::from("/tmp/my fmu/rés")
        );
    }

    #[test]
    fn rejects_other_schemes_hosts_and_bad_escapes() {
        for uri in [
            "http://example.org/resources",
            "file://server/share",
            "/tmp/plain/path",
            "file:///tmp/bad%zz",
            "file:///tmp/cut%2",
        ] {
            assert!(parse_resource_location(uri).is_err(), "{uri}");
        }
    }
}
