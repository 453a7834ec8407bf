//! The `trackvib` binary: see `trackvib::cli`.
#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    trackvib::cli::main()
}

#[cfg(target_arch = "wasm32")]
fn main() {}
