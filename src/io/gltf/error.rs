//! What is wrong with a glTF file, naming the element the way the file does
//! (`meshes[0] 'Body' primitives[1]`, `accessors[3]`; glTF's own indices are 0-based).

/// A glTF file that cannot be read as a skinned character. Every variant has its own status
/// code in 20-29 ([`GltfError::status`]), the range reserved for glTF and file input.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum GltfError {
    /// The file could not be read from disk.
    Io { message: String },
    /// The bytes are not glTF 2.0 (JSON or GLB), or the JSON breaks the schema.
    NotGltf { message: String },
    /// A buffer's data is missing: a file that is not there, a GLB without its BIN chunk, a
    /// bad data URI, or fewer bytes than the buffer declares.
    MissingBuffer { buffer: usize, message: String },
    /// No node has both a mesh and a skin, or the mesh chosen by name has no skin.
    NoSkin { message: String },
    /// The skin lists no joints.
    SkinWithoutJoints { skin: String },
    /// A primitive is not a triangle list, or has no positions.
    NotTriangles { primitive: String, message: String },
    /// An accessor holds a NaN or infinite number, or its data does not fit its buffer view.
    BadAccessor { accessor: usize, message: String },
    /// A vertex or joint index is past the end of what it indexes.
    IndexOutOfRange { accessor: usize, message: String },
    /// `--mesh NAME` names no mesh or node of the file.
    UnknownMesh {
        name: String,
        available: Vec<String>,
    },
    /// The reader of the `gltf` crate failed on a structure it does not check.
    Malformed { message: String },
}

impl GltfError {
    /// The status code of this error, in the glTF/file input range 20-29.
    pub fn status(&self) -> u8 {
        match self {
            GltfError::Io { .. } => 20,
            GltfError::NotGltf { .. } => 21,
            GltfError::MissingBuffer { .. } => 22,
            GltfError::NoSkin { .. } => 23,
            GltfError::SkinWithoutJoints { .. } => 24,
            GltfError::NotTriangles { .. } => 25,
            GltfError::BadAccessor { .. } => 26,
            GltfError::IndexOutOfRange { .. } => 27,
            GltfError::UnknownMesh { .. } => 28,
            GltfError::Malformed { .. } => 29,
        }
    }
}

impl std::fmt::Display for GltfError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GltfError::Io { message } => f.write_str(message),
            GltfError::NotGltf { message } => write!(f, "not a glTF 2.0 file: {message}"),
            GltfError::MissingBuffer { buffer, message } => {
                write!(f, "buffers[{buffer}]: {message}")
            }
            GltfError::NoSkin { message } => f.write_str(message),
            GltfError::SkinWithoutJoints { skin } => {
                write!(f, "{skin} has no joints; a skeleton needs at least one")
            }
            GltfError::NotTriangles { primitive, message } => write!(f, "{primitive}: {message}"),
            GltfError::BadAccessor { accessor, message } => {
                write!(f, "accessors[{accessor}]: {message}")
            }
            GltfError::IndexOutOfRange { accessor, message } => {
                write!(f, "accessors[{accessor}]: {message}")
            }
            GltfError::UnknownMesh { name, available } => write!(
                f,
                "--mesh '{name}' is not a mesh or node of the file; its meshes are: {}",
                available.join(", ")
            ),
            GltfError::Malformed { message } => write!(f, "malformed glTF: {message}"),
        }
    }
}

impl std::error::Error for GltfError {}

impl From<gltf::Error> for GltfError {
    fn from(e: gltf::Error) -> Self {
        match e {
            gltf::Error::Validation(errors) => GltfError::NotGltf {
                message: errors
                    .iter()
                    .take(5)
                    .map(|(path, error)| format!("{path}: {error}"))
                    .collect::<Vec<_>>()
                    .join("; "),
            },
            other => GltfError::NotGltf {
                message: other.to_string(),
            },
        }
    }
}
