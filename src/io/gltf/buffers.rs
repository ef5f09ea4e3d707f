//! The bytes of each glTF buffer: the GLB's BIN chunk, a base64 data URI, or a file beside
//! the `.gltf` (relative URI, percent-encoded).

use super::GltfError;
use base64::Engine as _;
use std::path::Path;

/// Loads every buffer of `document`; `base` is the folder of the file for relative URIs
/// (`None` when reading from memory, where external files are an error).
pub fn load_buffers(
    document: &gltf::Document,
    blob: Option<Vec<u8>>,
    base: Option<&Path>,
) -> Result<Vec<Vec<u8>>, GltfError> {
    let mut blob = blob;
    document
        .buffers()
        .map(|buffer| {
            let index = buffer.index();
            let missing = |message: String| GltfError::MissingBuffer {
                buffer: index,
                message,
            };
            let data = match buffer.source() {
                gltf::buffer::Source::Bin => blob
                    .take()
                    .ok_or_else(|| missing("the GLB has no BIN chunk for it".into()))?,
                gltf::buffer::Source::Uri(uri) => read_uri(uri, base).map_err(missing)?,
            };
            if data.len() < buffer.length() {
                return Err(missing(format!(
                    "holds {} bytes, the file declares byteLength {}",
                    data.len(),
                    buffer.length()
                )));
            }
            Ok(data)
        })
        .collect()
}

fn read_uri(uri: &str, base: Option<&Path>) -> Result<Vec<u8>, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (_, payload) = rest
            .split_once(";base64,")
            .ok_or_else(|| "a data URI that is not base64".to_string())?;
        return base64::engine::general_purpose::STANDARD
            .decode(payload)
            .map_err(|e| format!("its base64 data URI does not decode: {e}"));
    }
    if uri.contains("://") {
        return Err(format!("'{uri}' is not a local file"));
    }
    let base = base.ok_or_else(|| format!("'{uri}' is an external file"))?;
    let path = base.join(percent_decode(uri));
    std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))
}

/// `%20` and the like back to bytes; anything malformed is kept as written.
fn percent_decode(uri: &str) -> String {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = bytes
            .get(i + 1..i + 3)
            .and_then(|h| std::str::from_utf8(h).ok())
            .and_then(|h| u8::from_str_radix(h, 16).ok());
        match (bytes[i], hex) {
            (b'%', Some(value)) => {
                out.push(value);
                i += 3;
            }
            (byte, _) => {
                out.push(byte);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_decoding_turns_escapes_into_bytes() {
        assert_eq!(percent_decode("my%20body.bin"), "my body.bin");
        assert_eq!(percent_decode("100%"), "100%");
    }

    #[test]
    fn data_uris_decode_and_remote_uris_are_refused() {
        assert_eq!(
            read_uri("data:application/octet-stream;base64,AQID", None).unwrap(),
            vec![1, 2, 3]
        );
        assert!(read_uri("https://example.com/a.bin", None)
            .unwrap_err()
            .contains("not a local file"));
    }
}
