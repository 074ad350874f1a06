//! fmuResourceLocation → a path. FMI 2.0 passes a URI (RFC 3986); importers write the file
//! scheme as `file:///abs/path`, `file:/abs/path` or `file://localhost/abs/path`, and
//! percent-encode what is not allowed in a URI (spaces, non-ASCII).

use std::path::PathBuf;

pub(crate) fn resource_path(uri: &str) -> Result<PathBuf, String> {
    let rest = uri
        .get(..5)
        .filter(|scheme| scheme.eq_ignore_ascii_case("file:"))
        .map(|_| &uri[5..])
        .ok_or_else(|| format!("resource location \"{uri}\" is not a file: URI"))?;
    let path = if let Some(after_slashes) = rest.strip_prefix("//") {
        // An authority follows; only the local host is meaningful for a file URI.
        let slash = after_slashes.find('/').unwrap_or(after_slashes.len());
        let host = &after_slashes[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!(
                "resource location \"{uri}\" names the remote host \"{host}\""
            ));
        }
        &after_slashes[slash..]
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("resource location \"{uri}\" has no absolute path"));
    }
    let path = path.split(['?', '#']).next().unwrap_or(path);
    let bytes = percent_decode(path)
        .ok_or_else(|| format!("resource location \"{uri}\" has a malformed percent-encoding"))?;
    to_path(bytes, uri)
}

fn percent_decode(s: &str) -> Option<Vec<u8>> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes.get(i + 1..i + 3)?;
            let text = std::str::from_utf8(hex).ok()?;
            out.push(u8::from_str_radix(text, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Some(out)
}

#[cfg(unix)]
fn to_path(bytes: Vec<u8>, _uri: &str) -> Result<PathBuf, String> {
    use std::os::unix::ffi::OsStringExt;
    Ok(PathBuf::from(std::ffi::OsString::from_vec(bytes)))
}

#[cfg(not(unix))]
fn to_path(bytes: Vec<u8>, uri: &str) -> Result<PathBuf, String> {
    let text = String::from_utf8(bytes)
        .map_err(|_| format!("resource location \"{uri}\" is not UTF-8 after decoding"))?;
    // file:///C:/dir → "/C:/dir": the drive letter must not keep the leading slash.
    let trimmed = match text.as_bytes() {
        [b'/', drive, b':', ..] if drive.is_ascii_alphabetic() => text[1..].to_string(),
        _ => text,
    };
    Ok(PathBuf::from(trimmed))
}

#[cfg(test)]
#[path = "tests/unit/uri.rs"]
mod tests;
