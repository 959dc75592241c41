//! Reproduces the paper's Tables 1 and 2 with the reference runner, for both
//! couplings, and measures what explains every gap (`studies::reproduction`).
//!
//! `cargo run --release -p studies --bin reproduce` prints the report and writes it to
//! `docs/reproduction.md`; `-- --check` only compares it with the committed file.

use std::path::PathBuf;

use studies::reproduction::report;

/// Where the report is committed: `docs/reproduction.md` (the path is the front end's
/// to know, not the library's).
fn committed_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../docs/reproduction.md")
}

fn main() {
    let text = report();
    let path = committed_path();
    if std::env::args().any(|a| a == "--check") {
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        if committed != text {
            eprintln!(
                "{} is stale: run `cargo run --release -p studies --bin reproduce`",
                path.display()
            );
            std::process::exit(1);
        }
        println!("{} is current", path.display());
        return;
    }
    print!("{text}");
    if let Err(e) = std::fs::write(&path, &text) {
        eprintln!("cannot write {}: {e}", path.display());
        std::process::exit(1);
    }
    eprintln!("wrote {}", path.display());
}
