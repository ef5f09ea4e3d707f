//! Skeleton JSON and rig validation on arbitrary bytes: never a panic; an accepted rig has
//! one root, parents in range and unique names.
#![no_main]
use cagecast::io::skeleton_json::parse_skeleton_json;
use cagecast::skeleton::Skeleton;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let Ok(file) = parse_skeleton_json(&text) else {
        return;
    };
    let Ok(rig) = Skeleton::new(&file.positions, &file.parents, file.names.clone()) else {
        return;
    };
    assert_eq!(
        (0..rig.len()).filter(|&j| rig.parent(j).is_none()).count(),
        1
    );
    for j in 0..rig.len() {
        assert_eq!(rig.find(rig.name(j)), Some(j));
    }
});
