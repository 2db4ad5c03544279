//! `fmuResourceLocation`: a `file:` URI (`file:///abs/path`, `file:/abs/path`,
//! `file://localhost/abs/path`), percent-decoded to a local path.

use std::path::PathBuf;

pub fn resource_path(uri: &str) -> Result<PathBuf, String> {
    let rest = uri.strip_prefix("file:").ok_or_else(|| format!("'{uri}' is not a file: URI"))?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        // An authority: empty or localhost.
        let slash = after.find('/').ok_or_else(|| format!("'{uri}' has no path"))?;
        let host = &after[..slash];
        if !host.is_empty() && host != "localhost" {
            return Err(format!("'{uri}' names host '{host}': only local files are supported"));
        }
        &after[slash..]
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("'{uri}' is not an absolute file URI"));
    }
    let path = percent_decode(path)?;
    // On Windows `file:///C:/dir` is the path `C:/dir`, not `/C:/dir`.
    match drive_path(&path) {
        Some(drive) if cfg!(windows) => Ok(PathBuf::from(drive)),
        _ => Ok(PathBuf::from(path)),
    }
}

/// `C:/dir` of a URI path `/C:/dir` (a drive letter after the leading slash).
fn drive_path(path: &str) -> Option<&str> {
    let b = path.as_bytes();
    (b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && b[2] == b':').then(|| &path[1..])
}

fn percent_decode(s: &str) -> Result<String, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes.get(i + 1..i + 3).and_then(|h| std::str::from_utf8(h).ok()).and_then(|h| u8::from_str_radix(h, 16).ok());
            out.push(hex.ok_or_else(|| format!("'{s}' has a bad percent escape at byte {i}"))?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| format!("'{s}' does not decode to UTF-8"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_the_standard_forms_and_decodes() {
        assert_eq!(resource_path("file:///tmp/a%20b/resources").unwrap(), PathBuf::from("/tmp/a b/resources"));
        assert_eq!(resource_path("file:/tmp/x").unwrap(), PathBuf::from("/tmp/x"));
        assert_eq!(resource_path("file://localhost/tmp/x").unwrap(), PathBuf::from("/tmp/x"));
    }

    #[test]
    fn refuses_remote_and_malformed() {
        assert!(resource_path("http://x/y").is_err());
        assert!(resource_path("file://server/share").is_err());
        assert!(resource_path("file:///bad%zz").is_err());
        assert!(resource_path("file:relative").is_err());
        assert_eq!(drive_path("/C:/Users/me/resources"), Some("C:/Users/me/resources"));
        assert_eq!(drive_path("/tmp/x"), None);
    }
}
