//! The snapshot panels as SVG: particles coloured by pressure, walls and bodies, a colour bar.

use super::*;

pub(crate) fn hex((r, g, b): (u8, u8, u8)) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// One drawn instant of a panel: the frame and its caption.
pub struct Shown<'a> {
    /// The frame.
    pub frame: &'a Frame,
    /// Its caption (the time is added).
    pub caption: String,
}

/// Width of a panel's drawing (px).
pub(crate) const WIDTH: f32 = 960.0;

/// Margin around the drawing (px).
pub(crate) const MARGIN: f32 = 24.0;

/// The SVG of `shown` one under the other, under `title`: particles
/// coloured by pressure on `[0, p_top]` Pa (fluid; walls grey, bodies
/// dark), velocity arrows on a subsample of the fluid (the longest
/// `4 l0`), the bodies' outlines, the gauges, and a colour bar.
pub fn panel_svg(title: &str, shown: &[Shown<'_>], p_top: f32) -> String {
    // One box for every panel: the union of the frames' particles.
    let (mut x0, mut y0, mut x1, mut y1) = (
        f32::INFINITY,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NEG_INFINITY,
    );
    let mut l0 = 0.01f32;
    let mut v_top = 0.0f32;
    for s in shown {
        let b = s.frame.points.bounds();
        x0 = x0.min(b.0);
        y0 = y0.min(b.1);
        x1 = x1.max(b.2);
        y1 = y1.max(b.3);
        l0 = s.frame.l0;
        v_top = v_top.max(s.frame.points.speed_max());
    }
    if !(x1 > x0) {
        (x0, y0, x1, y1) = (0.0, 0.0, 1.0, 1.0);
    }
    let pad = 2.0 * l0;
    let (x0, y0, x1, y1) = (x0 - pad, y0 - pad, x1 + pad, y1 + pad);
    let k = WIDTH / (x1 - x0);
    let ph = (y1 - y0) * k;
    let head = 40.0;
    let cap = 22.0;
    let bar_h = 56.0;
    let total_h = head + shown.len() as f32 * (ph + cap + MARGIN) + bar_h;
    let total_w = WIDTH + 2.0 * MARGIN;
    let r = (0.5 * l0 * k).max(0.6);
    let mut o = String::with_capacity(64 * 12_000 * shown.len().max(1));
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{total_w:.0}" height="{total_h:.0}" viewBox="0 0 {total_w:.0} {total_h:.0}" font-family="sans-serif" font-size="14">"#
    );
    o.push_str("<style>");
    for (i, c) in PALETTE.iter().enumerate() {
        let _ = write!(o, ".c{i}{{fill:{}}}", hex(*c));
    }
    let _ = write!(o, ".w{{fill:{}}}.b{{fill:{}}}", hex(WALL), hex(BODY));
    o.push_str(".a{stroke:#000;stroke-width:0.8;fill:none}.o{stroke:#000;stroke-width:1.5;fill:none}</style>\n");
    o.push_str(r##"<rect width="100%" height="100%" fill="#fff"/>"##);
    o.push('\n');
    let _ = writeln!(
        o,
        r#"<text x="{MARGIN}" y="26" font-size="17">{}</text>"#,
        esc(title)
    );
    let arrow_len = 4.0 * l0;
    for (n, s) in shown.iter().enumerate() {
        let (f, q) = (s.frame, &s.frame.points);
        let top = head + n as f32 * (ph + cap + MARGIN);
        let px = |x: f32| MARGIN + (x - x0) * k;
        let py = |y: f32| top + cap + (y1 - y) * k;
        let _ = writeln!(
            o,
            r#"<text x="{MARGIN}" y="{:.1}">{} (t = {:.4} s, step {})</text>"#,
            top + 16.0,
            esc(&s.caption),
            f.time,
            f.step
        );
        let _ = writeln!(
            o,
            r#"<g class="particles" data-time="{}" data-particles="{}">"#,
            f.time,
            q.len()
        );
        for i in 0..q.len() {
            let class = match q.kind[i] {
                0 => format!("c{}", step_of(q.p[i], p_top)),
                3 => "b".to_string(),
                _ => "w".to_string(),
            };
            let _ = writeln!(
                o,
                r#"<circle cx="{:.1}" cy="{:.1}" r="{r:.2}" class="{class}"/>"#,
                px(q.x[i]),
                py(q.y[i])
            );
        }
        o.push_str("</g>\n<g class=\"bodies\">\n");
        for b in &f.bodies {
            let pts: Vec<String> = b
                .iter()
                .map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y)))
                .collect();
            let _ = writeln!(o, r#"<polygon class="o" points="{}"/>"#, pts.join(" "));
        }
        o.push_str("</g>\n<g class=\"arrows\">\n");
        if v_top > 0.0 {
            // One arrow per square of 5 l0: the first fluid particle (by
            // index) in it, if it moves faster than 5 % of the fastest.
            let cell = 5.0 * l0;
            let mut seen = std::collections::BTreeSet::new();
            for i in 0..q.len() {
                if q.kind[i] != 0 {
                    continue;
                }
                let key = (
                    ((q.x[i] - x0) / cell).floor() as i64,
                    ((q.y[i] - y0) / cell).floor() as i64,
                );
                if !seen.insert(key) {
                    continue;
                }
                let sp = q.u[i].hypot(q.v[i]);
                if sp < 0.05 * v_top {
                    continue;
                }
                let s_ = arrow_len / v_top;
                let (ax, ay) = (px(q.x[i]), py(q.y[i]));
                let (bx, by) = (px(q.x[i] + q.u[i] * s_), py(q.y[i] + q.v[i] * s_));
                // Arrow head: two strokes of 3 px at +-25 degrees.
                let (dx, dy) = (bx - ax, by - ay);
                let len = dx.hypot(dy).max(1e-6);
                let (ux, uy) = (dx / len, dy / len);
                let hl = 3.0f32.min(0.5 * len);
                let (c, sn) = (0.906f32, 0.423f32);
                let h1 = (bx - hl * (c * ux - sn * uy), by - hl * (sn * ux + c * uy));
                let h2 = (bx - hl * (c * ux + sn * uy), by - hl * (-sn * ux + c * uy));
                let _ = writeln!(
                    o,
                    r#"<path class="a" d="M{ax:.1} {ay:.1}L{bx:.1} {by:.1}M{:.1} {:.1}L{bx:.1} {by:.1}L{:.1} {:.1}"/>"#,
                    h1.0, h1.1, h2.0, h2.1
                );
            }
        }
        o.push_str("</g>\n<g class=\"gauges\">\n");
        for (g, &(gx, gy)) in f.gauges.iter().enumerate() {
            let (cx, cy) = (px(gx), py(gy));
            let _ = writeln!(
                o,
                r##"<path d="M{:.1} {:.1}l-5 9h10z" fill="#e00" stroke="#000" stroke-width="0.6"/><text x="{:.1}" y="{:.1}" font-size="11" fill="#e00">G{g}</text>"##,
                cx,
                cy,
                cx + 6.0,
                cy + 18.0
            );
        }
        o.push_str("</g>\n");
    }
    // Colour bar, with the arrow scale beside it.
    let by = total_h - bar_h + 8.0;
    let bw = 360.0 / PALETTE.len() as f32;
    o.push_str("<g class=\"colour-bar\">\n");
    for (i, c) in PALETTE.iter().enumerate() {
        let _ = writeln!(
            o,
            r#"<rect x="{:.1}" y="{by:.1}" width="{:.1}" height="14" fill="{}"/>"#,
            MARGIN + i as f32 * bw,
            bw + 0.2,
            hex(*c)
        );
    }
    // The top colour also holds what exceeds the scale (one-particle
    // spikes above a transducer's reading): say so at its tick.
    let over = shown.iter().any(|s| s.frame.p_max() > p_top);
    for (t, frac) in [(0.0f32, 0.0f32), (0.5, 0.5), (1.0, 1.0)] {
        let _ = writeln!(
            o,
            r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">{:.1}{}</text>"#,
            MARGIN + frac * 360.0,
            by + 30.0,
            t * p_top / 1000.0,
            if over && t == 1.0 { " and above" } else { "" }
        );
    }
    let _ = writeln!(
        o,
        r#"<text x="{:.1}" y="{:.1}" font-size="12">fluid pressure (kPa); walls grey, bodies dark; arrows: {:.2} m/s per {:.0} mm; red triangles: gauges</text>"#,
        MARGIN + 380.0,
        by + 12.0,
        v_top,
        arrow_len * 1000.0
    );
    o.push_str("</g>\n</svg>\n");
    o
}

/// Escapes `&`, `<` and `>` for SVG text.
pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
