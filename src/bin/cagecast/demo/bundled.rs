//! The sample data the demo runs on, bundled into the binary (`include_str!` of
//! `data/makehuman/`, about 8 MB), so that an installed `cagecast demo` works in any folder.

/// The five bundled characters; the first is the template.
pub const CHARACTERS: [&str; 5] = ["template", "muscular", "fat", "chubby", "slim_female"];

/// The sample rig's natural end joints (wrists, ankles, head).
pub const END_JOINTS: [&str; 5] = ["hand_l", "hand_r", "foot_l", "foot_r", "head"];

const FILES: [(&str, &str); 11] = [
    (
        "template.obj",
        include_str!("../../../../data/makehuman/template.obj"),
    ),
    (
        "template.skeleton.json",
        include_str!("../../../../data/makehuman/template.skeleton.json"),
    ),
    (
        "muscular.obj",
        include_str!("../../../../data/makehuman/muscular.obj"),
    ),
    (
        "muscular.skeleton.json",
        include_str!("../../../../data/makehuman/muscular.skeleton.json"),
    ),
    (
        "fat.obj",
        include_str!("../../../../data/makehuman/fat.obj"),
    ),
    (
        "fat.skeleton.json",
        include_str!("../../../../data/makehuman/fat.skeleton.json"),
    ),
    (
        "chubby.obj",
        include_str!("../../../../data/makehuman/chubby.obj"),
    ),
    (
        "chubby.skeleton.json",
        include_str!("../../../../data/makehuman/chubby.skeleton.json"),
    ),
    (
        "slim_female.obj",
        include_str!("../../../../data/makehuman/slim_female.obj"),
    ),
    (
        "slim_female.skeleton.json",
        include_str!("../../../../data/makehuman/slim_female.skeleton.json"),
    ),
    (
        "template_muscles.obj",
        include_str!("../../../../data/makehuman/template_muscles.obj"),
    ),
];

/// The text of a bundled file, e.g. `"template.obj"`.
pub fn file(name: &str) -> Result<&'static str, String> {
    FILES
        .iter()
        .find(|(file, _)| *file == name)
        .map(|(_, text)| *text)
        .ok_or_else(|| format!("{name} is not bundled with the demo"))
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_character_and_the_muscles_are_bundled() {
        for name in super::CHARACTERS {
            assert!(super::file(&format!("{name}.obj"))
                .unwrap()
                .contains("\nf "));
            assert!(super::file(&format!("{name}.skeleton.json")).is_ok());
        }
        assert!(super::file("template_muscles.obj")
            .unwrap()
            .contains("\no "));
        assert!(super::file("missing.obj").is_err());
    }
}
