//! With `--features mujoco`: an rpath to the MuJoCo library (`MUJOCO_DYNAMIC_LINK_DIR`, set in
//! `.cargo/config.toml` to the folder `scripts/install-mujoco.sh` fills), so janus's binaries,
//! tests and benchmarks load it with no `LD_LIBRARY_PATH`. Nothing without the feature.

fn main() {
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
