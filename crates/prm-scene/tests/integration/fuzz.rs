//! The loader never panics: random strings and random mutations of the shipped scene files
//! (byte flips, truncations, line deletions, value swaps) give `Ok` or `Err`.

use crate::common::shipped_scenes;
use prm_scene::Scene;
use proptest::prelude::*;
use std::sync::OnceLock;

fn sources() -> &'static Vec<String> {
    static SOURCES: OnceLock<Vec<String>> = OnceLock::new();
    SOURCES.get_or_init(|| {
        shipped_scenes()
            .iter()
            .map(|p| std::fs::read_to_string(p).unwrap())
            .collect()
    })
}

/// Loads `text` as TOML and, converted, as JSON; only panics count as failures.
fn load_both(text: &str) {
    let _ = Scene::from_toml_str(text, "fuzz.toml");
    let _ = Scene::from_json_str(text, "fuzz.json");
    // a scene that loads must also save and load again
    if let Ok(scene) = Scene::from_toml_str(text, "fuzz.toml") {
        if let Ok(saved) = scene.to_toml_string() {
            let back = Scene::from_toml_str(&saved, "saved.toml");
            assert_eq!(back.ok().as_ref(), Some(&scene), "{saved}");
        }
        let checker = scene.checker();
        if let Some(q) = scene.query() {
            use prm_scene::prm_core::LocalPlanner;
            let _ = checker.check_motion_prefix(&q.start, &q.goal);
        }
    }
}

const REPLACEMENTS: &[&str] = &[
    "-1.0",
    "0",
    "0.0",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "[]",
    "[[]]",
    "\"x\"",
    "true",
    "[1.0]",
    "[1.0, 2.0, 3.0]",
    "{}",
    "1e-320",
    "9999999999999999999999",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn random_strings_never_panic(text in "\\PC{0,200}") {
        load_both(&text);
    }

    #[test]
    fn random_toml_like_strings_never_panic(text in "(\\[robot\\]\n|kind = \"(point|planar-arm)\"\n|bounds = \\[\\[0.0, 1.0\\](, \\[0.0, 1.0\\]){0,3}\\]\n|links = \\[1.0(, 1.0){0,3}\\]\n|\\[\\[obstacles\\]\\]\n|shape = \"(box|circle|sphere|polygon)\"\n|(min|max|center|start|goal) = \\[0.5(, 0.5){0,3}\\]\n|radius = -?[0-9.]{1,4}\n|\\[query\\]\n|points = \\[\\[0.0, 0.0\\], \\[1.0, 0.0\\], \\[0.5, 1.0\\]\\]\n){0,12}") {
        load_both(&text);
    }

    #[test]
    fn byte_flips_never_panic(file in 0usize..16, flips in proptest::collection::vec((any::<usize>(), any::<u8>()), 1..6)) {
        let src = &sources()[file % sources().len()];
        let mut bytes = src.clone().into_bytes();
        for (at, byte) in flips {
            let i = at % bytes.len();
            bytes[i] = byte;
        }
        load_both(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn truncations_never_panic(file in 0usize..16, cut in any::<usize>()) {
        let src = &sources()[file % sources().len()];
        let mut cut = cut % (src.len() + 1);
        while !src.is_char_boundary(cut) {
            cut -= 1;
        }
        load_both(&src[..cut]);
    }

    #[test]
    fn line_deletions_and_value_swaps_never_panic(
        file in 0usize..16,
        deletions in proptest::collection::vec(any::<usize>(), 0..4),
        swaps in proptest::collection::vec((any::<usize>(), 0..REPLACEMENTS.len()), 0..4),
    ) {
        let src = &sources()[file % sources().len()];
        let mut lines: Vec<String> = src.lines().map(str::to_string).collect();
        for d in deletions {
            if !lines.is_empty() {
                let i = d % lines.len();
                lines.remove(i);
            }
        }
        for (at, r) in swaps {
            if lines.is_empty() {
                break;
            }
            let i = at % lines.len();
            if let Some(eq) = lines[i].find(" = ") {
                lines[i] = format!("{}{}", &lines[i][..eq + 3], REPLACEMENTS[r]);
            }
        }
        load_both(&lines.join("\n"));
    }
}
