//! Tells the tests which external tools this machine has, so that a browser or validator
//! check that cannot run is reported as `ignored` (with the install command) in
//! `cargo test`'s output instead of passing silently. With BOOMERANG_REQUIRE_TOOLS=1 (CI)
//! nothing is ignored: a missing tool fails its test.

fn on_path(name: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|paths| std::env::split_paths(&paths).any(|d| d.join(name).is_file()))
}

fn main() {
    println!("cargo::rustc-check-cfg=cfg(boomerang_has_chromium)");
    println!("cargo::rustc-check-cfg=cfg(boomerang_has_gltf_validator)");
    println!("cargo::rerun-if-env-changed=PATH");
    println!("cargo::rerun-if-env-changed=BOOMERANG_REQUIRE_TOOLS");
    println!("cargo::rerun-if-changed=tests/js/node_modules");
    println!("cargo::rerun-if-changed=build.rs");
    let required = std::env::var("BOOMERANG_REQUIRE_TOOLS").is_ok_and(|v| v == "1");
    if required || on_path("chromium") {
        println!("cargo::rustc-cfg=boomerang_has_chromium");
    }
    let validator = std::path::Path::new("tests/js/node_modules/gltf-validator").is_dir();
    if required || (on_path("node") && validator) {
        println!("cargo::rustc-cfg=boomerang_has_gltf_validator");
    }
}
