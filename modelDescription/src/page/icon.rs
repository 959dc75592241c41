//! The FMU's icon `model.png` (FMI 2.0.5 §2.3: "optional image file of FMU icon"): the
//! model crate's `doc/icon.png`, committed beside its source `doc/icon.svg`.
//!
//! The PNG is resvg's rendering of the SVG at its own size, [`SIZE`] × [`SIZE`] pixels;
//! `modelDescription/tests/icon.rs` renders every `icon.svg` again with resvg (a
//! dev-dependency, so packing never builds it) and fails unless the committed PNG is
//! that rendering, byte for byte; `CRANE_RENDER_ICONS=1` on that test writes them.
//! Packing reads the committed file, so it stays byte-reproducible and builds no
//! renderer.

use std::path::Path;

/// The icon's width and height [px].
pub const SIZE: u32 = 128;

/// The PNG signature.
const SIGNATURE: &[u8; 8] = b"\x89PNG\r\n\x1a\n";

/// `doc_dir/icon.png`, checked to be a PNG of [`SIZE`] × [`SIZE`] pixels.
pub fn read(doc_dir: &Path) -> Result<Vec<u8>, String> {
    let path = doc_dir.join("icon.png");
    let bytes = std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    check(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(bytes)
}

/// Refuses bytes that are not a PNG of [`SIZE`] × [`SIZE`] pixels (its `IHDR` chunk,
/// which the format puts first).
pub fn check(png: &[u8]) -> Result<(), String> {
    if png.len() < 24 || &png[..8] != SIGNATURE || &png[12..16] != b"IHDR" {
        return Err("not a PNG".into());
    }
    let dimension =
        |at: usize| u32::from_be_bytes([png[at], png[at + 1], png[at + 2], png[at + 3]]);
    let (width, height) = (dimension(16), dimension(20));
    if (width, height) != (SIZE, SIZE) {
        return Err(format!("{width} × {height} pixels, not {SIZE} × {SIZE}"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_png_of_the_icon_size_passes() {
        let mut png = SIGNATURE.to_vec();
        png.extend([0, 0, 0, 13]);
        png.extend(b"IHDR");
        png.extend(SIZE.to_be_bytes());
        png.extend(SIZE.to_be_bytes());
        assert_eq!(check(&png), Ok(()));
        let mut wide = png.clone();
        wide[16..20].copy_from_slice(&256u32.to_be_bytes());
        assert_eq!(check(&wide), Err("256 × 128 pixels, not 128 × 128".into()));
        let mut tall = png.clone();
        tall[20..24].copy_from_slice(&64u32.to_be_bytes());
        assert!(check(&tall).is_err());
        let mut chunk = png.clone();
        chunk[12] = b'X';
        assert_eq!(check(&chunk), Err("not a PNG".into()));
        let mut signature = png.clone();
        signature[1] = b'Q';
        assert_eq!(check(&signature), Err("not a PNG".into()));
        assert_eq!(check(&png[..23]), Err("not a PNG".into()));
    }
}
