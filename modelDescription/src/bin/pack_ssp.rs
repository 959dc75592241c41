//! Packs the closed loop as an SSP: `cargo run --release -p model-description --bin
//! pack_ssp -- <SystemStructure.ssd> <out.ssp> <fmu>...`.

use std::path::Path;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.as_slice() {
        [ssd, out, fmus @ ..] if !fmus.is_empty() => {
            let fmus: Vec<&Path> = fmus.iter().map(Path::new).collect();
            model_description::pack_ssp(Path::new(ssd), &fmus, Path::new(out))
        }
        _ => Err("usage: pack_ssp <SystemStructure.ssd> <out.ssp> <fmu>...".into()),
    };
    if let Err(e) = result {
        eprintln!("{e}");
        std::process::exit(1);
    }
}
