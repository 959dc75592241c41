//! The FMU's icon `model.png` (FMI 2.0.5 §2.3: "optional image file of FMU icon"),
//! rasterised from the model crate's `doc/icon.svg`, so the picture has a readable
//! source in the repository and the PNG is made by this code, byte-reproducibly.
//!
//! The rasteriser reads a small subset of SVG 1.1 and refuses anything else by name
//! (an element or attribute it would draw wrongly must not be drawn silently):
//!
//! - `<svg width height>` (pixels; user units are pixels, no `viewBox` scaling);
//! - `<rect x y width height rx>`, `<circle cx cy r>`, `<line x1 y1 x2 y2>`,
//!   `<polygon points>`, `<polyline points>`, each with `fill` / `stroke` (`#rrggbb` or
//!   `none`), `stroke-width`, `stroke-linecap` (`butt`, `round`); `<g>` (no transform);
//!   `<title>`, `<desc>` (ignored).
//!
//! Each pixel is the mean of 4 × 4 sub-samples, each painted in document order (the
//! painter's algorithm), the default fill black as in SVG. Strokes are centred on the
//! outline; polylines and polygons are stroked with round joins and caps. The PNG is 8-bit RGBA, filter 0,
//! zlib-deflated (flate2) with fixed settings.

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};

type Rgba = [f64; 4];

/// Where a sample lies: inside a painted region or not.
#[derive(Clone, Debug)]
enum Region {
    /// Rounded rectangle: centre, half extents, corner radius.
    Rect {
        c: (f64, f64),
        half: (f64, f64),
        r: f64,
    },
    /// The band between two rounded rectangles (a rectangle's stroke).
    RectRing {
        c: (f64, f64),
        half: (f64, f64),
        r: f64,
        w: f64,
    },
    Disc {
        c: (f64, f64),
        r: f64,
    },
    Ring {
        c: (f64, f64),
        r: f64,
        w: f64,
    },
    Segment {
        a: (f64, f64),
        b: (f64, f64),
        w: f64,
        round: bool,
    },
    Polygon(Vec<(f64, f64)>),
}

fn in_rounded_rect(p: (f64, f64), c: (f64, f64), half: (f64, f64), r: f64) -> bool {
    let (dx, dy) = ((p.0 - c.0).abs(), (p.1 - c.1).abs());
    if dx > half.0 || dy > half.1 {
        return false;
    }
    let r = r.min(half.0).min(half.1).max(0.0);
    let (ex, ey) = ((dx - (half.0 - r)).max(0.0), (dy - (half.1 - r)).max(0.0));
    ex * ex + ey * ey <= r * r
}

impl Region {
    fn contains(&self, p: (f64, f64)) -> bool {
        match self {
            Region::Rect { c, half, r } => in_rounded_rect(p, *c, *half, *r),
            Region::RectRing { c, half, r, w } => {
                let h = w / 2.0;
                in_rounded_rect(p, *c, (half.0 + h, half.1 + h), r + h)
                    && !in_rounded_rect(p, *c, (half.0 - h, half.1 - h), (r - h).max(0.0))
            }
            Region::Disc { c, r } => (p.0 - c.0).hypot(p.1 - c.1) <= *r,
            Region::Ring { c, r, w } => ((p.0 - c.0).hypot(p.1 - c.1) - r).abs() <= w / 2.0,
            Region::Segment { a, b, w, round } => {
                let (dx, dy) = (b.0 - a.0, b.1 - a.1);
                let len2 = dx * dx + dy * dy;
                let u = if len2 > 0.0 {
                    ((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2
                } else {
                    0.0
                };
                if !round && !(0.0..=1.0).contains(&u) {
                    return false;
                }
                let u = u.clamp(0.0, 1.0);
                (p.0 - a.0 - u * dx).hypot(p.1 - a.1 - u * dy) <= w / 2.0
            }
            Region::Polygon(points) => {
                // Crossing number (even–odd); the icons' polygons are simple, where it
                // equals SVG's default nonzero rule.
                let mut inside = false;
                let mut j = points.len() - 1;
                for (i, &(xi, yi)) in points.iter().enumerate() {
                    let (xj, yj) = points[j];
                    if (yi > p.1) != (yj > p.1) && p.0 < (xj - xi) * (p.1 - yi) / (yj - yi) + xi {
                        inside = !inside;
                    }
                    j = i;
                }
                inside
            }
        }
    }
}

/// A picture: its size in pixels and its painted regions, in document order.
#[derive(Debug)]
pub struct Picture {
    width: u32,
    height: u32,
    layers: Vec<(Region, Rgba)>,
}

fn color(value: &str, what: &str) -> Result<Option<Rgba>, String> {
    if value == "none" {
        return Ok(None);
    }
    let hex = value
        .strip_prefix('#')
        .filter(|h| h.len() == 6)
        .ok_or(format!("{what} = {value:?}: only #rrggbb or none"))?;
    let byte = |i: usize| {
        u8::from_str_radix(&hex[i..i + 2], 16)
            .map(|b| f64::from(b) / 255.0)
            .map_err(|_| format!("{what} = {value:?} is not a colour"))
    };
    Ok(Some([byte(0)?, byte(2)?, byte(4)?, 1.0]))
}

fn number(value: &str, what: &str) -> Result<f64, String> {
    value
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or(format!("{what} = {value:?} is not a number"))
}

fn points(value: &str) -> Result<Vec<(f64, f64)>, String> {
    let numbers: Vec<f64> = value
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty())
        .map(|s| number(s, "points"))
        .collect::<Result<_, _>>()?;
    if numbers.len() < 4 || !numbers.len().is_multiple_of(2) {
        return Err(format!("points = {value:?}: need two or more x,y pairs"));
    }
    Ok(numbers.chunks(2).map(|p| (p[0], p[1])).collect())
}

/// The attributes of one element, each allowed name read once.
struct Attributes {
    element: String,
    pairs: Vec<(String, String)>,
}

impl Attributes {
    fn of(e: &BytesStart<'_>, allowed: &[&str]) -> Result<Self, String> {
        let element = e.name().as_ref().to_string();
        let mut pairs = Vec::new();
        for a in e.attributes() {
            let a = a.map_err(|err| format!("<{element}>: {err}"))?;
            let key = a.key.as_ref().to_string();
            let value = a
                .normalized_value(quick_xml::XmlVersion::Implicit1_0)
                .map_err(|err| format!("<{element} {key}>: {err}"))?
                .into_owned();
            if !allowed.contains(&key.as_str()) {
                return Err(format!(
                    "<{element}> attribute {key:?} is not drawn by the icon rasteriser \
                     (allowed: {allowed:?})"
                ));
            }
            pairs.push((key, value));
        }
        Ok(Self { element, pairs })
    }

    fn get(&self, key: &str) -> Option<&str> {
        self.pairs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    fn number(&self, key: &str, default: Option<f64>) -> Result<f64, String> {
        match (self.get(key), default) {
            (Some(v), _) => number(v, &format!("<{}> {key}", self.element)),
            (None, Some(d)) => Ok(d),
            (None, None) => Err(format!("<{}> needs {key}", self.element)),
        }
    }

    /// Fill and stroke paint, stroke width and whether caps are round.
    fn paint(
        &self,
        default_fill: Option<Rgba>,
    ) -> Result<(Option<Rgba>, Option<Rgba>, f64, bool), String> {
        let fill = match self.get("fill") {
            Some(v) => color(v, &format!("<{}> fill", self.element))?,
            None => default_fill,
        };
        let stroke = match self.get("stroke") {
            Some(v) => color(v, &format!("<{}> stroke", self.element))?,
            None => None,
        };
        let width = self.number("stroke-width", Some(1.0))?;
        let round = match self.get("stroke-linecap").unwrap_or("butt") {
            "butt" => false,
            "round" => true,
            other => return Err(format!("stroke-linecap = {other:?}: only butt or round")),
        };
        Ok((fill, stroke, width, round))
    }
}

const PAINT: [&str; 4] = ["fill", "stroke", "stroke-width", "stroke-linecap"];

fn allowed(geometry: &[&'static str]) -> Vec<&'static str> {
    geometry.iter().chain(PAINT.iter()).copied().collect()
}

impl Picture {
    /// Reads `svg` (the subset in the module's documentation).
    pub fn parse(svg: &str) -> Result<Self, String> {
        const BLACK: Option<Rgba> = Some([0.0, 0.0, 0.0, 1.0]);
        let mut reader = Reader::from_str(svg);
        let mut picture: Option<Picture> = None;
        let mut skip = 0usize;
        loop {
            let event = reader.read_event().map_err(|e| e.to_string())?;
            let (e, is_empty) = match &event {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(e) => {
                    if matches!(e.name().as_ref(), "title" | "desc") {
                        skip -= 1;
                    }
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let name = e.name();
            let name = name.as_ref();
            if skip > 0 {
                continue;
            }
            if name == "svg" {
                let a = Attributes::of(e, &["xmlns", "width", "height", "role", "aria-label"])?;
                let size = |k| {
                    let v = a.number(k, None)?;
                    if (1.0..=4096.0).contains(&v) && v.fract() == 0.0 {
                        Ok(v as u32)
                    } else {
                        Err(format!(
                            "<svg {k}> = {v}: a whole number of pixels in [1, 4096]"
                        ))
                    }
                };
                picture = Some(Picture {
                    width: size("width")?,
                    height: size("height")?,
                    layers: Vec::new(),
                });
                continue;
            }
            let p = picture.as_mut().ok_or("the icon must start with <svg>")?;
            let mut push = |region: Option<Region>, rgba: Option<Rgba>| {
                if let (Some(region), Some(rgba)) = (region, rgba) {
                    p.layers.push((region, rgba));
                }
            };
            match name {
                "title" | "desc" => skip += usize::from(!is_empty),
                "g" => {
                    Attributes::of(e, &[])?;
                }
                "rect" => {
                    let a = Attributes::of(e, &allowed(&["x", "y", "width", "height", "rx"]))?;
                    let (fill, stroke, w, _) = a.paint(BLACK)?;
                    let half = (
                        a.number("width", None)? / 2.0,
                        a.number("height", None)? / 2.0,
                    );
                    let c = (
                        a.number("x", Some(0.0))? + half.0,
                        a.number("y", Some(0.0))? + half.1,
                    );
                    let r = a.number("rx", Some(0.0))?;
                    push(Some(Region::Rect { c, half, r }), fill);
                    push(Some(Region::RectRing { c, half, r, w }), stroke);
                }
                "circle" => {
                    let a = Attributes::of(e, &allowed(&["cx", "cy", "r"]))?;
                    let (fill, stroke, w, _) = a.paint(BLACK)?;
                    let c = (a.number("cx", Some(0.0))?, a.number("cy", Some(0.0))?);
                    let r = a.number("r", None)?;
                    push(Some(Region::Disc { c, r }), fill);
                    push(Some(Region::Ring { c, r, w }), stroke);
                }
                "line" => {
                    let a = Attributes::of(e, &allowed(&["x1", "y1", "x2", "y2"]))?;
                    let (_, stroke, w, round) = a.paint(None)?;
                    let a_ = (a.number("x1", Some(0.0))?, a.number("y1", Some(0.0))?);
                    let b = (a.number("x2", Some(0.0))?, a.number("y2", Some(0.0))?);
                    push(Some(Region::Segment { a: a_, b, w, round }), stroke);
                }
                "polygon" | "polyline" => {
                    let a = Attributes::of(e, &allowed(&["points", "stroke-linejoin"]))?;
                    if let Some(join) = a.get("stroke-linejoin").filter(|j| *j != "round") {
                        return Err(format!("stroke-linejoin = {join:?}: only round"));
                    }
                    let (fill, stroke, w, _) = a.paint(BLACK)?;
                    let pts = points(
                        a.get("points")
                            .ok_or(format!("<{}> needs points", a.element))?,
                    )?;
                    push(Some(Region::Polygon(pts.clone())), fill);
                    let mut edges: Vec<((f64, f64), (f64, f64))> =
                        pts.windows(2).map(|s| (s[0], s[1])).collect();
                    if name == "polygon" {
                        edges.push((pts[pts.len() - 1], pts[0]));
                    }
                    for (a_, b) in edges {
                        push(
                            Some(Region::Segment {
                                a: a_,
                                b,
                                w,
                                round: true,
                            }),
                            stroke,
                        );
                    }
                }
                other => {
                    return Err(format!(
                        "<{}> is not drawn by the icon rasteriser (it draws svg, g, rect, \
                         circle, line, polygon, polyline)",
                        other
                    ));
                }
            }
        }
        let p = picture.ok_or("no <svg> element")?;
        if p.layers.is_empty() {
            return Err("the icon draws nothing".into());
        }
        Ok(p)
    }

    /// The RGBA pixels, row by row (straight alpha, 8 bits per channel).
    pub fn pixels(&self) -> Vec<u8> {
        const S: u32 = 4;
        let mut out = Vec::with_capacity((self.width * self.height * 4) as usize);
        for y in 0..self.height {
            for x in 0..self.width {
                let mut sum = [0.0; 4];
                for sy in 0..S {
                    for sx in 0..S {
                        let p = (
                            f64::from(x) + (f64::from(sx) + 0.5) / f64::from(S),
                            f64::from(y) + (f64::from(sy) + 0.5) / f64::from(S),
                        );
                        let mut c: Rgba = [0.0; 4];
                        for (region, rgba) in &self.layers {
                            if region.contains(p) {
                                c = *rgba;
                            }
                        }
                        for k in 0..3 {
                            sum[k] += c[k] * c[3];
                        }
                        sum[3] += c[3];
                    }
                }
                let alpha = sum[3] / f64::from(S * S);
                for k in 0..3 {
                    let straight = if sum[3] > 0.0 { sum[k] / sum[3] } else { 0.0 };
                    out.push((straight * 255.0).round() as u8);
                }
                out.push((alpha * 255.0).round() as u8);
            }
        }
        out
    }

    /// The picture as a PNG file.
    pub fn png(&self) -> Vec<u8> {
        use std::io::Write;
        let rgba = self.pixels();
        let mut raw = Vec::with_capacity(rgba.len() + self.height as usize);
        for row in rgba.chunks(self.width as usize * 4) {
            raw.push(0); // filter: none
            raw.extend_from_slice(row);
        }
        let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::best());
        z.write_all(&raw).expect("writing to memory");
        let idat = z.finish().expect("writing to memory");
        let mut ihdr = Vec::new();
        ihdr.extend_from_slice(&self.width.to_be_bytes());
        ihdr.extend_from_slice(&self.height.to_be_bytes());
        ihdr.extend_from_slice(&[8, 6, 0, 0, 0]); // 8 bits, RGBA, deflate, filter 0, no interlace
        let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
        for (kind, data) in [(b"IHDR", &ihdr), (b"IDAT", &idat), (b"IEND", &Vec::new())] {
            png.extend_from_slice(&(data.len() as u32).to_be_bytes());
            let mut crc = crc32fast::Hasher::new();
            crc.update(kind);
            crc.update(data);
            png.extend_from_slice(kind);
            png.extend_from_slice(data);
            png.extend_from_slice(&crc.finalize().to_be_bytes());
        }
        png
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coverage(svg: &str) -> f64 {
        let p = Picture::parse(svg).unwrap();
        p.pixels()
            .chunks(4)
            .map(|px| f64::from(px[3]) / 255.0)
            .sum()
    }

    #[test]
    fn shapes_cover_their_area() {
        let disc = coverage(
            r##"<svg width="40" height="40"><circle cx="20" cy="20" r="15" fill="#000000"/></svg>"##,
        );
        assert!(
            (disc - std::f64::consts::PI * 225.0).abs() < 2.0,
            "disc {disc}"
        );
        let rect = coverage(
            r##"<svg width="40" height="40"><rect x="5.5" y="10" width="20" height="7.25"/></svg>"##,
        );
        assert!((rect - 145.0).abs() < 0.5, "rect {rect}");
        let line = coverage(
            r##"<svg width="40" height="40"><line x1="5" y1="20" x2="35" y2="20" stroke="#102030" stroke-width="4"/></svg>"##,
        );
        assert!((line - 120.0).abs() < 0.5, "butt line {line}");
        let tri = coverage(
            r##"<svg width="40" height="40"><polygon points="0.3,0.3 30.3,0.3 0.3,30.3"/></svg>"##,
        );
        // A diagonal edge aligned with the 4 × 4 sample lattice errs by up to 1/8 px along it.
        assert!((tri - 450.0).abs() < 30.0 * 1.5 / 8.0, "triangle {tri}");
        let ring = coverage(
            r##"<svg width="40" height="40"><circle cx="20" cy="20" r="10" fill="none" stroke="#ffffff" stroke-width="2"/></svg>"##,
        );
        assert!(
            (ring - 2.0 * std::f64::consts::PI * 10.0 * 2.0).abs() < 2.0,
            "ring {ring}"
        );
    }

    #[test]
    fn later_shapes_paint_over_earlier_ones_in_their_colour() {
        let p = Picture::parse(
            r##"<svg width="4" height="4"><rect width="4" height="4" fill="#ff0000"/><rect x="2" width="2" height="4" fill="#0000ff"/></svg>"##,
        )
        .unwrap();
        let px = p.pixels();
        assert_eq!(&px[0..4], &[255, 0, 0, 255]);
        assert_eq!(&px[12..16], &[0, 0, 255, 255]);
    }

    #[test]
    fn the_png_has_its_signature_chunks_and_checksums() {
        let png = Picture::parse(
            r##"<svg width="3" height="2"><rect width="3" height="2" fill="#336699"/></svg>"##,
        )
        .unwrap()
        .png();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let mut at = 8;
        let mut kinds = Vec::new();
        while at < png.len() {
            let len = u32::from_be_bytes(png[at..at + 4].try_into().unwrap()) as usize;
            let body = &png[at + 4..at + 8 + len];
            let crc = u32::from_be_bytes(png[at + 8 + len..at + 12 + len].try_into().unwrap());
            assert_eq!(crc32fast::hash(body), crc);
            kinds.push(String::from_utf8_lossy(&body[..4]).into_owned());
            at += 12 + len;
        }
        assert_eq!(kinds, ["IHDR", "IDAT", "IEND"]);
        let mut raw = Vec::new();
        let idat_start = 8 + 12 + 13 + 8;
        std::io::Read::read_to_end(
            &mut flate2::read::ZlibDecoder::new(&png[idat_start..]),
            &mut raw,
        )
        .unwrap();
        assert_eq!(raw.len(), 2 * (1 + 3 * 4));
        assert_eq!(&raw[1..5], &[0x33, 0x66, 0x99, 255]);
    }

    #[test]
    fn what_it_cannot_draw_is_refused_by_name() {
        let e = Picture::parse(r#"<svg width="4" height="4"><path d="M0 0"/></svg>"#).unwrap_err();
        assert!(e.contains("<path>"), "{e}");
        let e = Picture::parse(r#"<svg width="4" height="4"><g transform="scale(2)"><rect width="1" height="1"/></g></svg>"#)
            .unwrap_err();
        assert!(e.contains("transform"), "{e}");
        let e = Picture::parse(
            r#"<svg width="4" height="4"><rect width="1" height="1" fill="red"/></svg>"#,
        )
        .unwrap_err();
        assert!(e.contains("#rrggbb"), "{e}");
        let e = Picture::parse(r#"<svg width="4" height="4"><title>x</title></svg>"#).unwrap_err();
        assert!(e.contains("draws nothing"), "{e}");
    }
}
