//! Every model's committed `doc/icon.png` is resvg's rendering of its `doc/icon.svg`
//! (`model_description::page::icon`). `CRANE_RENDER_ICONS=1 cargo test -p
//! model-description --test icon` writes the renderings.

use model_description::page::icon::{SIZE, check};
use std::path::{Path, PathBuf};

/// The `doc/` folders of the workspace's model crates.
fn doc_dirs() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    ["fmu-plant", "fmu-controller", "tests/fmu-panic"]
        .iter()
        .map(|crate_dir| root.join(crate_dir).join("doc"))
        .collect()
}

/// resvg's PNG of `svg` at its own size.
fn render(svg: &str) -> Vec<u8> {
    let tree = resvg::usvg::Tree::from_str(
        svg,
        &resvg::usvg::Options::default(),
        &resvg::usvg::Resolvers::default(),
    )
    .expect("icon.svg parses");
    let size = tree.size().to_int_size();
    assert_eq!(
        (size.width(), size.height()),
        (SIZE, SIZE),
        "icon.svg's size"
    );
    let mut pixmap = resvg::tiny_skia::Pixmap::new(SIZE, SIZE).expect("a pixmap");
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::identity(),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().expect("PNG encoding")
}

#[test]
fn each_committed_icon_png_is_the_resvg_rendering_of_its_svg() {
    let write = std::env::var_os("CRANE_RENDER_ICONS").is_some_and(|v| v == "1");
    for dir in doc_dirs() {
        let svg = std::fs::read_to_string(dir.join("icon.svg")).expect("icon.svg");
        let png = render(&svg);
        check(&png).expect("the rendering is a 128 × 128 PNG");
        let committed = dir.join("icon.png");
        if write {
            std::fs::write(&committed, &png).expect("write icon.png");
            println!("wrote {}", committed.display());
            continue;
        }
        let stored = std::fs::read(&committed).unwrap_or_default();
        assert!(
            stored == png,
            "{} is not resvg's rendering of icon.svg beside it: rerun with \
             CRANE_RENDER_ICONS=1 cargo test -p model-description --test icon",
            committed.display()
        );
    }
}
