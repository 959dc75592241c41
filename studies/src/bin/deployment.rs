//! The deployment study (`studies::deployment`): the controllers on a rig, over the load
//! map. `cargo run --release -p studies --bin deployment` writes `docs/deployment.md`, its
//! figures and `docs/deployment/map.csv`; `-- --check` only compares them with the
//! committed files.

use std::path::PathBuf;

fn main() {
    let (text, files) = studies::deployment::report::report();
    let docs = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../docs");
    let mut all = vec![(docs.join("deployment.md"), text)];
    all.extend(
        files
            .into_iter()
            .map(|(name, body)| (docs.join("deployment").join(name), body)),
    );
    if std::env::args().any(|a| a == "--check") {
        let stale: Vec<String> = all
            .iter()
            .filter(|(path, body)| std::fs::read_to_string(path).ok().as_deref() != Some(body))
            .map(|(path, _)| path.display().to_string())
            .collect();
        if !stale.is_empty() {
            eprintln!(
                "stale: {}: run `cargo run --release -p studies --bin deployment`",
                stale.join(", ")
            );
            std::process::exit(1);
        }
        println!("docs/deployment.md and its files are current");
        return;
    }
    for (path, body) in &all {
        let written = path
            .parent()
            .map_or(Ok(()), std::fs::create_dir_all)
            .and_then(|()| std::fs::write(path, body));
        if let Err(e) = written {
            eprintln!("cannot write {}: {e}", path.display());
            std::process::exit(1);
        }
        eprintln!("wrote {}", path.display());
    }
}
