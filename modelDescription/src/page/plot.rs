//! Inline SVG for the documentation pages: the block diagram of a system structure (the
//! line charts are the `charts` crate's, which the studies' figures share). Plain SVG 1.1
//! with no script, font files or external references, so a page renders offline in any
//! browser and packs byte-reproducibly (coordinates rounded to 0.1 px).

use super::html::escape;
use std::fmt::Write;

/// A connection of a system structure: `(from element, connector, to element, connector)`.
pub type Connection = (String, String, String, String);

/// The connections of an SSP system structure (`<ssd:Connection>` elements).
pub fn connections(ssd: &str) -> Result<Vec<Connection>, String> {
    let mut reader = quick_xml::Reader::from_str(ssd);
    let mut out = Vec::new();
    loop {
        match reader.read_event().map_err(|e| e.to_string())? {
            quick_xml::events::Event::Empty(e) | quick_xml::events::Event::Start(e)
                if e.local_name().as_ref() == "Connection" =>
            {
                let attr = |k: &str| {
                    e.try_get_attribute(k)
                        .ok()
                        .flatten()
                        .map(|a| a.value.into_owned())
                        .ok_or(format!("an ssd:Connection without {k}"))
                };
                out.push((
                    attr("startElement")?,
                    attr("startConnector")?,
                    attr("endElement")?,
                    attr("endConnector")?,
                ));
            }
            quick_xml::events::Event::Eof => break,
            _ => {}
        }
    }
    if out.is_empty() {
        return Err("the system structure has no connections".into());
    }
    Ok(out)
}

/// The block diagram of a two-element loop: `left` and `right` as blocks (each with a
/// line of `roles` inside), every connection an arrow labelled `output → input` (left
/// to right first, then right to left), the block `highlight` drawn bold, and
/// `external` inputs of `right` (not connected) as dashed arrows into it.
pub fn block_diagram(
    title: &str,
    connections: &[Connection],
    (left, right): (&str, &str),
    roles: (&str, &str),
    highlight: &str,
    external: &[&str],
) -> String {
    const W: f64 = 760.0;
    const ROW: f64 = 24.0;
    const BW: f64 = 140.0;
    let forward: Vec<&Connection> = connections.iter().filter(|c| c.0 == left).collect();
    let back: Vec<&Connection> = connections.iter().filter(|c| c.0 == right).collect();
    let rows = forward.len() + back.len() + external.len();
    let top = 36.0;
    let block_h = rows as f64 * ROW + 24.0;
    let height = top + block_h + 12.0;
    let (lx, rx) = (10.0, W - 10.0 - BW);
    let mut s = String::new();
    let _ = write!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"diagram\" role=\"img\" aria-label=\"{t}\" \
         viewBox=\"0 0 {W} {height}\" width=\"{W}\" height=\"{height}\" font-family=\"sans-serif\" font-size=\"13\">\n\
         <title>{t}</title>\n<text x=\"{cx}\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">{t}</text>\n",
        t = escape(title),
        cx = W / 2.0,
    );
    for (name, role, x) in [(left, roles.0, lx), (right, roles.1, rx)] {
        let bold = name == highlight;
        let _ = writeln!(
            s,
            "<rect x=\"{x}\" y=\"{top}\" width=\"{BW}\" height=\"{block_h}\" rx=\"10\" fill=\"{}\" stroke=\"#2b4a6f\" stroke-width=\"{}\"/>\
             <text x=\"{cx:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-weight=\"{}\" font-size=\"16\">{}</text>\
             <text x=\"{cx:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"11\" fill=\"#44505c\">{}</text>",
            if bold { "#dbe8f7" } else { "#f4f4f4" },
            if bold { 3 } else { 1 },
            top + block_h / 2.0 - 2.0,
            if bold { "bold" } else { "normal" },
            escape(name),
            top + block_h / 2.0 + 16.0,
            escape(role),
            cx = x + BW / 2.0,
        );
    }
    let arrow = |s: &mut String, y: f64, from_x: f64, to_x: f64, label: &str, dashed: bool| {
        let head = if to_x > from_x { -9.0 } else { 9.0 };
        let _ = writeln!(
            s,
            "<line x1=\"{from_x}\" y1=\"{y}\" x2=\"{:.1}\" y2=\"{y}\" stroke=\"#333333\" stroke-width=\"1.5\"{}/>\
             <polygon points=\"{to_x},{y} {:.1},{:.1} {:.1},{:.1}\" fill=\"#333333\"/>\
             <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
            to_x + head,
            if dashed {
                " stroke-dasharray=\"4 3\""
            } else {
                ""
            },
            to_x + head,
            y - 4.5,
            to_x + head,
            y + 4.5,
            (from_x + to_x) / 2.0,
            y - 5.0,
            escape(label)
        );
    };
    let mut y = top + 26.0;
    for c in forward.iter().chain(&back) {
        let (from, to) = if c.0 == left {
            (lx + BW, rx)
        } else {
            (rx, lx + BW)
        };
        arrow(
            &mut s,
            y,
            from,
            to,
            &format!("{}.{} → {}.{}", c.0, c.1, c.2, c.3),
            false,
        );
        y += ROW;
    }
    for name in external {
        arrow(
            &mut s,
            y,
            rx - 150.0,
            rx,
            &format!("{right}.{name} (external)"),
            true,
        );
        y += ROW;
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_diagram_names_every_connection_of_the_paper_loop() {
        let ssd = include_str!("../../SystemStructure.ssd");
        let c = connections(ssd).unwrap();
        assert_eq!(c.len(), 6);
        let svg = block_diagram(
            "loop",
            &c,
            ("controller", "plant"),
            ("", ""),
            "plant",
            &["d1_ext"],
        );
        for (a, b, c_, d) in &c {
            assert!(svg.contains(&format!("{a}.{b}")) && svg.contains(&format!("{c_}.{d}")));
        }
        assert!(svg.contains("plant.d1_ext (external)"));
        assert!(connections("<a/>").unwrap_err().contains("no connections"));
    }
}
