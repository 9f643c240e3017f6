//! docs/boomerang-file.md is complete: every key the boomerang file parser accepts is
//! documented there (the keys are asked of the parser itself, from its error for an
//! unknown key in each table), and the page's worked example compiles.

use boomerang::model::file::BoomerangFile;
use std::path::Path;

fn page() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/boomerang-file.md"))
        .unwrap()
}

/// The keys serde lists when `text` has an unknown one (`expected one of `a`, `b``).
fn accepted_keys(text: &str) -> Vec<String> {
    let err = BoomerangFile::parse(text, Path::new("probe.toml"))
        .unwrap_err()
        .to_string();
    let list = err
        .split("expected one of ")
        .nth(1)
        .or_else(|| err.split("expected ").nth(1))
        .unwrap_or_else(|| panic!("no key list in {err}"));
    let list = list.lines().next().unwrap();
    list.split('`')
        .skip(1)
        .step_by(2)
        .map(String::from)
        .collect()
}

#[test]
fn every_key_the_parser_accepts_is_documented() {
    let top = "name = \"x\"\nthickness_m = 0.01\n";
    let profile = "[profiles.p]\n";
    let probes = [
        format!("{top}zzz_unknown = 1\n"),
        format!("{top}[v_shape]\nzzz_unknown = 1\n"),
        format!("{top}[[arms]]\nzzz_unknown = 1\n"),
        format!("{top}[[ballast]]\nzzz_unknown = 1\n"),
        format!("{top}[mass_override]\nzzz_unknown = 1\n"),
        format!("{top}[aero]\nzzz_unknown = 1\n"),
        format!("{top}{profile}kind = \"hess\"\nzzz_unknown = 1\n"),
        format!("{top}{profile}kind = \"polar\"\nzzz_unknown = 1\n"),
        format!("{top}{profile}kind = \"polar-file\"\nzzz_unknown = 1\n"),
        format!("{top}{profile}kind = \"zzz_unknown\"\n"),
    ];
    let doc = page();
    let mut seen = 0;
    for probe in &probes {
        let keys = accepted_keys(probe);
        assert!(!keys.is_empty(), "{probe}");
        for k in keys {
            seen += 1;
            assert!(
                doc.contains(&format!("`{k}`")) || doc.contains(&format!("\"{k}\"")),
                "docs/boomerang-file.md does not document `{k}` (from {probe:?})"
            );
        }
    }
    assert!(seen > 40, "{seen} keys");
}

#[test]
fn the_worked_example_compiles() {
    let doc = page();
    let example = doc
        .split("```toml\n")
        .nth(1)
        .and_then(|s| s.split("```").next())
        .unwrap();
    let b =
        boomerang::Boomerang::from_toml_str(example, Path::new("docs/boomerang-file.md")).unwrap();
    assert_eq!(b.name, "my-first");
    assert!(b.inertia_principal_kg_m2.x < b.inertia_principal_kg_m2.y);
}
