//! - Each engine crate's version as Cargo.lock resolved it, for reports to name the release a
//!   result belongs to: `JANUS_VERSION_<CRATE>` (rapier3d-f64 -> `JANUS_VERSION_RAPIER3D_F64`).
//! - With `--features mujoco`: an rpath to the MuJoCo library (`MUJOCO_DYNAMIC_LINK_DIR`, set in
//!   `.cargo/config.toml` to the folder `scripts/install-mujoco.sh` fills), so janus's binaries,
//!   tests and benchmarks load it with no `LD_LIBRARY_PATH`. Nothing without the feature.

/// The engines' crates whose versions the reports name.
const ENGINE_CRATES: [&str; 4] = ["rapier3d-f64", "rapier3d", "avian3d", "mujoco-rs"];

fn main() {
    println!("cargo::rerun-if-changed=Cargo.lock");
    let lock = std::fs::read_to_string("Cargo.lock").expect("Cargo.lock beside Cargo.toml");
    for name in ENGINE_CRATES {
        // A [[package]] entry: name = "...", then version = "..." on the next line.
        let version = lock
            .split("[[package]]")
            .find_map(|entry| {
                let mut lines = entry.lines().map(str::trim).filter(|l| !l.is_empty());
                (lines.next()? == format!("name = \"{name}\""))
                    .then(|| {
                        lines.next()?.strip_prefix("version = \"")?.strip_suffix('"').map(str::to_string)
                    })
                    .flatten()
            })
            .unwrap_or_else(|| "unknown".into());
        let key = name.to_uppercase().replace('-', "_");
        println!("cargo::rustc-env=JANUS_VERSION_{key}={version}");
    }
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    if std::env::var_os("CARGO_FEATURE_MUJOCO").is_none() {
        return;
    }
    let dir =
        std::env::var("MUJOCO_DYNAMIC_LINK_DIR").expect(".cargo/config.toml sets MUJOCO_DYNAMIC_LINK_DIR");
    if !std::path::Path::new(&dir).join("libmujoco.so").exists() {
        panic!("no libmujoco.so in {dir}: run `bash scripts/install-mujoco.sh`, then build again");
    }
    println!("cargo::rustc-link-arg=-Wl,-rpath,{dir}");
}
