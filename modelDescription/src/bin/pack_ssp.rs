//! Packs the closed loop as an SSP: `cargo run --release -p model-description --bin
//! pack_ssp -- <out.ssp> <file>...`, the `.ssd` files at the root (one of them
//! `SystemStructure.ssd`), the FMUs and `.ssv` parameter sets under `resources/`.

use std::path::Path;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.as_slice() {
        [out, files @ ..] if !files.is_empty() => {
            let files: Vec<&Path> = files.iter().map(Path::new).collect();
            model_description::pack_ssp(Path::new(out), &files)
        }
        _ => Err("usage: pack_ssp <out.ssp> <file>...".into()),
    };
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
