//! Skeleton JSON (`"format": "skeleton/v1"`): joints listed with name, parent index (-1 for
//! the root) and rest position.

use glam::DVec3;
use serde::Deserialize;

/// Joints as read from a skeleton file, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct SkeletonFile {
    pub names: Vec<String>,
    /// Parent index per joint, `-1` for a root.
    pub parents: Vec<i64>,
    pub positions: Vec<DVec3>,
}

#[derive(Deserialize)]
struct RawFile {
    format: Option<String>,
    joints: Vec<RawJoint>,
}

#[derive(Deserialize)]
struct RawJoint {
    name: String,
    parent: i64,
    position: [f64; 3],
}

/// Parses skeleton JSON text (a leading UTF-8 byte order mark is allowed); errors say
/// which field is wrong.
pub fn parse_skeleton_json(text: &str) -> Result<SkeletonFile, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let raw: RawFile = serde_json::from_str(text).map_err(|e| format!("skeleton JSON: {e}"))?;
    if let Some(format) = &raw.format {
        if format != "skeleton/v1" {
            return Err(format!(
                "skeleton JSON: format '{format}' is not 'skeleton/v1'"
            ));
        }
    }
    Ok(SkeletonFile {
        names: raw.joints.iter().map(|j| j.name.clone()).collect(),
        parents: raw.joints.iter().map(|j| j.parent).collect(),
        positions: raw
            .joints
            .iter()
            .map(|j| DVec3::from_array(j.position))
            .collect(),
    })
}

/// Reads and parses a skeleton JSON file; errors name the file.
pub fn read_skeleton_json(path: &std::path::Path) -> Result<SkeletonFile, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    parse_skeleton_json(&text).map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_joints_in_order() {
        let text = r#"{"format":"skeleton/v1","joints":[
            {"name":"root","parent":-1,"position":[0,1,2]},
            {"name":"tip","parent":0,"position":[0,2,2]}]}"#;
        let file = parse_skeleton_json(text).unwrap();
        assert_eq!(file.names, vec!["root", "tip"]);
        assert_eq!(file.parents, vec![-1, 0]);
        assert_eq!(file.positions[1], DVec3::new(0.0, 2.0, 2.0));
    }

    #[test]
    fn a_utf8_byte_order_mark_is_accepted() {
        let text = "\u{feff}{\"joints\":[{\"name\":\"root\",\"parent\":-1,\"position\":[0,0,0]}]}";
        assert_eq!(parse_skeleton_json(text).unwrap().names, vec!["root"]);
    }

    #[test]
    fn rejects_other_formats_and_missing_fields() {
        assert!(parse_skeleton_json(r#"{"format":"bvh","joints":[]}"#)
            .unwrap_err()
            .contains("bvh"));
        assert!(
            parse_skeleton_json(r#"{"joints":[{"name":"a","position":[0,0,0]}]}"#)
                .unwrap_err()
                .contains("parent")
        );
    }

    #[test]
    fn reads_the_bundled_template_rig() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("data/makehuman/template.skeleton.json");
        let file = read_skeleton_json(&path).unwrap();
        assert_eq!(file.names.len(), 65);
        assert_eq!(file.names[0], "pelvis");
    }
}
