//! Inline SVG for the documentation pages: line charts in stacked panels and the block
//! diagram of a system structure.
//! Plain SVG 1.1 with no script, font files or external references, so a page renders
//! offline in any browser and packs byte-reproducibly (coordinates rounded to 0.1 px).

use super::html::escape;
use std::fmt::Write;

/// One curve of a panel: samples `(t, y)`.
#[derive(Debug, Default)]
pub struct Series {
    /// Legend text (only the first panel's legend is drawn).
    pub label: String,
    /// `#rrggbb`.
    pub color: &'static str,
    /// The samples of the curve.
    pub line: Vec<(f64, f64)>,
    /// Dashed (e.g. a reference).
    pub dashed: bool,
}

/// A panel: its y label, its curves and, if given, its y range (curves are clipped to
/// it; `None` fits the curves).
#[derive(Debug, Default)]
pub struct Panel {
    /// The y axis label.
    pub label: String,
    /// The curves, drawn in order.
    pub series: Vec<Series>,
    /// A fixed y range.
    pub range: Option<(f64, f64)>,
}

/// About five round tick values covering `[lo, hi]`.
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let raw = (hi - lo) / 5.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * magnitude);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

fn tick_label(v: f64) -> String {
    let s = format!("{:.3}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// Panels stacked over a shared time axis `[0, t_end]`, `width` px wide; `id` makes the
/// clip paths unique on the page.
pub fn chart(id: &str, title: &str, panels: &[Panel], t_end: f64, width: f64) -> String {
    const LEFT: f64 = 70.0;
    const RIGHT: f64 = 12.0;
    const TOP: f64 = 30.0;
    const PANEL_H: f64 = 150.0;
    const GAP: f64 = 34.0;
    const LEGEND_ROW: f64 = 18.0;
    let legend = panels.first().map_or(0, |p| {
        p.series.iter().filter(|s| !s.label.is_empty()).count()
    });
    let plot_w = width - LEFT - RIGHT;
    let height = TOP + panels.len() as f64 * (PANEL_H + GAP) + legend as f64 * LEGEND_ROW + 10.0;
    let mut s = String::new();
    let _ = write!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart\" role=\"img\" \
         aria-label=\"{t}\" viewBox=\"0 0 {width} {height:.0}\" width=\"{width}\" height=\"{height:.0}\" \
         font-family=\"sans-serif\" font-size=\"12\">\n<title>{t}</title>\n\
         <text x=\"{cx:.1}\" y=\"18\" text-anchor=\"middle\" font-size=\"14\">{t}</text>\n",
        t = escape(title),
        cx = width / 2.0,
    );
    for (k, panel) in panels.iter().enumerate() {
        let top = TOP + k as f64 * (PANEL_H + GAP);
        let (lo, hi) = panel.range.unwrap_or_else(|| {
            let ys = panel.series.iter().flat_map(|s| s.line.iter().map(|p| p.1));
            let (lo, hi) = ys
                .filter(|y| y.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
                    (a.min(y), b.max(y))
                });
            let pad = ((hi - lo) * 0.06).max(1e-9);
            (lo - pad, hi + pad)
        });
        let sx = |t: f64| LEFT + t / t_end * plot_w;
        let sy = |y: f64| top + (hi - y) / (hi - lo) * PANEL_H;
        let clip = format!("{id}-clip{k}");
        let _ = write!(
            s,
            "<clipPath id=\"{clip}\"><rect x=\"{LEFT}\" y=\"{top}\" width=\"{plot_w}\" height=\"{PANEL_H}\"/></clipPath>\n\
             <rect x=\"{LEFT}\" y=\"{top}\" width=\"{plot_w}\" height=\"{PANEL_H}\" fill=\"#ffffff\" stroke=\"#999999\"/>\n"
        );
        for y in ticks(lo, hi) {
            let py = sy(y);
            let _ = writeln!(
                s,
                "<line x1=\"{LEFT}\" y1=\"{py:.1}\" x2=\"{:.1}\" y2=\"{py:.1}\" stroke=\"#e4e4e4\"/>\
                 <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>",
                LEFT + plot_w,
                LEFT - 4.0,
                py + 4.0,
                tick_label(y)
            );
        }
        for t in ticks(0.0, t_end) {
            let px = sx(t);
            let _ = writeln!(
                s,
                "<line x1=\"{px:.1}\" y1=\"{top}\" x2=\"{px:.1}\" y2=\"{:.1}\" stroke=\"#e4e4e4\"/>\
                 <text x=\"{px:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
                top + PANEL_H,
                top + PANEL_H + 14.0,
                tick_label(t)
            );
        }
        let _ = write!(
            s,
            "<text transform=\"translate(16 {:.1}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n\
             <g clip-path=\"url(#{clip})\">\n",
            top + PANEL_H / 2.0,
            escape(&panel.label)
        );
        for series in &panel.series {
            let mut points = String::new();
            for (t, y) in series.line.iter().filter(|p| p.1.is_finite()) {
                let _ = write!(
                    points,
                    "{:.1},{:.1} ",
                    sx(*t),
                    sy(y.clamp(lo * 2.0 - hi, hi * 2.0 - lo))
                );
            }
            let _ = writeln!(
                s,
                "<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\"{}/>",
                points.trim_end(),
                series.color,
                if series.dashed { "1" } else { "1.6" },
                if series.dashed {
                    " stroke-dasharray=\"5 3\""
                } else {
                    ""
                }
            );
        }
        s.push_str("</g>\n");
    }
    let bottom = TOP + panels.len() as f64 * (PANEL_H + GAP) - GAP + 30.0;
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">time t (s)</text>",
        LEFT + plot_w / 2.0,
        bottom
    );
    if let Some(first) = panels.first() {
        for (i, series) in first
            .series
            .iter()
            .filter(|s| !s.label.is_empty())
            .enumerate()
        {
            let y = bottom + 12.0 + i as f64 * LEGEND_ROW;
            let _ = writeln!(
                s,
                "<line x1=\"{LEFT}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"{}\" stroke-width=\"3\"/>\
                 <text x=\"{:.1}\" y=\"{:.1}\">{}</text>",
                LEFT + 24.0,
                series.color,
                LEFT + 30.0,
                y + 4.0,
                escape(&series.label)
            );
        }
    }
    s.push_str("</svg>\n");
    s
}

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
    fn ticks_are_round_and_inside() {
        assert_eq!(ticks(0.0, 20.0), [0.0, 5.0, 10.0, 15.0, 20.0]);
        let t = ticks(-0.13, 3.2);
        assert!(
            t.iter().all(|v| (-0.13..=3.2).contains(v)) && t.len() >= 4,
            "{t:?}"
        );
    }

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

    #[test]
    fn a_chart_draws_every_series_and_clips_to_its_range() {
        let panel = Panel {
            label: "y".into(),
            series: vec![Series {
                label: "one".into(),
                color: "#123456",
                line: vec![(0.0, 0.0), (1.0, 1e9), (2.0, 1.0)],
                ..Series::default()
            }],
            range: Some((0.0, 1.0)),
        };
        let svg = chart("t", "title", &[panel], 2.0, 400.0);
        assert_eq!(svg.matches("<polyline").count(), 1);
        assert!(svg.contains(">one</text>"));
        // 1e9 is drawn at the clip margin, not a billion pixels away.
        assert!(!svg.contains("e9") && !svg.contains("-1000"), "{svg}");
    }
}
