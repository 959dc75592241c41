//! Inline SVG line charts, the one renderer of the FMUs' documentation pages
//! (`modelDescription`) and the studies' figures (`studies`): panels stacked over a shared
//! time axis, each with its y label, round ticks, curves clipped to its range, and a
//! legend. Plain SVG 1.1 with no script, font files or external references, so a chart
//! renders offline in any browser, inline in a page or as a file, and is byte-reproducible
//! (coordinates rounded to 0.1 px).
//!
//! Ticks: about five round values covering `[lo, hi]`, a step `m · 10^⌊log₁₀((hi − lo)/5)⌋`
//! with `m` the first of 1, 2, 2.5, 5, 10 that reaches `(hi − lo)/5`. A point maps to
//! `x = left + (t − t0)/(t_end − t0) · width`, `y = top + (hi − y)/(hi − lo) · height`.

use std::fmt::Write;

/// `s` with the characters that XML text and attributes reserve escaped.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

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

/// Panels stacked over a shared time axis `[t0, t_end]` (`time`), `width` px wide; `id`
/// makes the clip paths unique on a page.
pub fn chart(id: &str, title: &str, panels: &[Panel], time: (f64, f64), width: f64) -> String {
    let (t0, t_end) = time;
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
        let sx = |t: f64| LEFT + (t - t0) / (t_end - t0) * plot_w;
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
        for t in ticks(t0, t_end) {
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
        let svg = chart("t", "title", &[panel], (0.0, 2.0), 400.0);
        assert_eq!(svg.matches("<polyline").count(), 1);
        assert!(svg.contains(">one</text>"));
        // 1e9 is drawn at the clip margin, not a billion pixels away.
        assert!(!svg.contains("e9") && !svg.contains("-1000"), "{svg}");
    }

    #[test]
    fn a_window_of_time_spans_the_plot_and_its_ticks_are_inside_it() {
        let panel = Panel {
            label: "F".into(),
            series: vec![Series {
                label: "rest".into(),
                color: "#000000",
                line: vec![(15.0, 1.0), (20.0, 2.0)],
                ..Series::default()
            }],
            range: None,
        };
        let svg = chart("w", "a & b", &[panel], (15.0, 20.0), 400.0);
        // The first sample at the left edge (70 px), the last at the right (400 − 12).
        assert!(svg.contains("points=\"70.0,"), "{svg}");
        assert!(svg.contains(" 388.0,"), "{svg}");
        assert!(
            svg.contains(">15</text>") && svg.contains(">20</text>"),
            "{svg}"
        );
        assert!(!svg.contains(">10</text>"), "{svg}");
        assert!(svg.contains("a &amp; b"));
    }
}
