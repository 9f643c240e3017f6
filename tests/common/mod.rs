//! Helpers shared by the integration tests.
#![allow(dead_code)]

use boomerang::launch::{hess_default, Launch, LaunchFile};
use boomerang::Boomerang;
use std::path::Path;

/// A boomerang shipped in boomerangs/.
pub fn shipped(name: &str) -> Boomerang {
    Boomerang::load(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("boomerangs")
            .join(name),
    )
    .unwrap()
}

/// Hess's default launch with the given keys replaced.
pub fn launch(f: LaunchFile) -> Launch {
    Launch::resolve(&hess_default().overridden_by(&f), Path::new("test")).unwrap()
}
