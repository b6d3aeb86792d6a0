//! Snapshot figures of the particles (the paper's figs. 6-7 for the block,
//! 12-13 for the plate): SVG panels written by every run, and a small PNG
//! of one instant for pages that want a picture.
//!
//! A [`Frame`] is a copy of the active particles at one instant (positions,
//! velocities, pressures, kinds), with the bodies' outlines and the gauge
//! positions. [`panel_svg`] draws frames one under the other, fluid
//! coloured by pressure on one scale with a colour bar, walls grey, bodies
//! dark, velocity arrows on a subsample of the fluid and the gauges marked.
//! Every active particle is one `<circle>` (and nothing else is), so a
//! figure can be checked against the particle count.

use super::vtk::Points;
use mps_core::Solver;
use std::fmt::Write as _;

mod svg;

pub use svg::*;

/// The active particles of one instant, with what the figures draw.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Simulated time (s).
    pub time: f32,
    /// Step count.
    pub step: u32,
    /// Particle spacing (m).
    pub l0: f32,
    /// The particles.
    pub points: Points,
    /// Each body's outline (corners, counter-clockwise, m).
    pub bodies: Vec<Vec<(f32, f32)>>,
    /// Each gauge's position (m).
    pub gauges: Vec<(f32, f32)>,
}

impl Frame {
    /// The solver's state now.
    pub fn of<const N: usize, const M: usize>(s: &Solver<N, M>) -> Frame {
        let l0 = s.config().kernel.l0;
        let bodies = s
            .bodies()
            .iter()
            .map(|b| {
                let (sa, ca) = (b.angle.sin(), b.angle.cos());
                let at = |lx: f32, ly: f32| (b.cx + ca * lx - sa * ly, b.cy + sa * lx + ca * ly);
                match b.spec.shape {
                    mps_core::Shape::Rectangle => {
                        // Half a spacing beyond the outermost particle centres.
                        let hx = (b.spec.nx as f32 - 1.0) * 0.5 * l0 + 0.5 * l0;
                        let hy = (b.spec.ny as f32 - 1.0) * 0.5 * l0 + 0.5 * l0;
                        vec![at(-hx, -hy), at(hx, -hy), at(hx, hy), at(-hx, hy)]
                    }
                    mps_core::Shape::Wedge { deadrise } => {
                        // The outer faces from the keel (the reference point)
                        // to the chines, the walls' inner faces `ny l0` in.
                        let (sb, cb) = (deadrise.sin(), deadrise.cos());
                        let len = b.spec.nx as f32 * l0 + 0.5 * l0 * sb / cb;
                        let t = b.spec.ny as f32 * l0;
                        let (ox, oy) = (len * cb, len * sb);
                        // The inner faces meet on the centre line t / cos above the keel.
                        let ix = ox - t * sb;
                        let iy = oy + t * cb;
                        vec![
                            at(0.0, 0.0),
                            at(ox, oy),
                            at(ix, iy),
                            at(0.0, t / cb),
                            at(-ix, iy),
                            at(-ox, oy),
                        ]
                    }
                }
            })
            .collect();
        let gauges = s
            .gauges()
            .iter()
            .filter_map(|g| {
                let b = s.bodies().get(g.body)?;
                let (sa, ca) = (b.angle.sin(), b.angle.cos());
                Some((
                    b.cx + ca * g.local_x - sa * g.local_y,
                    b.cy + sa * g.local_x + ca * g.local_y,
                ))
            })
            .collect();
        Frame {
            time: s.time(),
            step: s.steps(),
            l0,
            points: Points::of(s),
            bodies,
            gauges,
        }
    }

    /// Largest fluid pressure (Pa; 0 when none is positive).
    pub fn p_max(&self) -> f32 {
        self.points.p_max()
    }
}

/// Frames of a run: one every `every` seconds of simulated time (the first
/// at the start), and one at the first step at or after each of `at`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FrameLog {
    every: f64,
    next: f64,
    at: Vec<f64>,
    /// The frames, in time order.
    pub frames: Vec<Frame>,
}

impl FrameLog {
    /// A log taking a frame every `every` s (none if `every <= 0`) and at
    /// the times `at` (s).
    pub fn new(every: f64, mut at: Vec<f64>) -> FrameLog {
        at.sort_by(f64::total_cmp);
        FrameLog {
            every,
            next: 0.0,
            at,
            frames: Vec::new(),
        }
    }

    /// Records a frame of `s` if its time has reached the next mark.
    pub fn record<const N: usize, const M: usize>(&mut self, s: &Solver<N, M>) {
        let t = s.time() as f64;
        // Half a microsecond of slack: the clock is f32.
        let reached = |mark: f64| t + 5e-7 >= mark;
        let mut take = false;
        if self.every > 0.0 && reached(self.next) {
            take = true;
            while reached(self.next) {
                self.next += self.every;
            }
        }
        while self.at.first().is_some_and(|&m| reached(m)) {
            self.at.remove(0);
            take = true;
        }
        if take {
            self.frames.push(Frame::of(s));
        }
    }

    /// The recorded frame nearest to `t` (s).
    pub fn nearest(&self, t: f64) -> Option<&Frame> {
        self.frames.iter().min_by(|a, b| {
            ((a.time as f64) - t)
                .abs()
                .total_cmp(&((b.time as f64) - t).abs())
        })
    }

    /// `n` frames evenly spread over the recorded ones (first and last
    /// included).
    pub fn spread(&self, n: usize) -> Vec<&Frame> {
        let m = self.frames.len();
        if m == 0 || n == 0 {
            return Vec::new();
        }
        if m <= n {
            return self.frames.iter().collect();
        }
        let mut idx: Vec<usize> = (0..n).map(|k| k * (m - 1) / (n - 1).max(1)).collect();
        idx.dedup();
        idx.into_iter().map(|k| &self.frames[k]).collect()
    }
}

/// Colours of the pressure scale, low to high (a perceptual blue-green-
/// yellow-red map, 12 steps), as `0xRRGGBB`.
pub const PALETTE: [(u8, u8, u8); 12] = rgb([
    0x30123b, 0x4145ab, 0x4675ed, 0x39a2fc, 0x1bcfd4, 0x24eca6, 0x61fc6c, 0xa4fc3b, 0xd1e834,
    0xf3c63a, 0xfe9b2d, 0xd93806,
]);

/// `0xRRGGBB` colours as `(r, g, b)`.
const fn rgb<const K: usize>(hex: [u32; K]) -> [(u8, u8, u8); K] {
    let mut out = [(0, 0, 0); K];
    let mut k = 0;
    while k < K {
        let c = hex[k];
        out[k] = ((c >> 16) as u8, (c >> 8) as u8, c as u8);
        k += 1;
    }
    out
}

/// Wall and dummy particles.
pub const WALL: (u8, u8, u8) = (176, 176, 176);
/// Body particles.
pub const BODY: (u8, u8, u8) = (64, 64, 64);

/// The palette step of pressure `p` on the scale `[0, p_top]`.
pub fn step_of(p: f32, p_top: f32) -> usize {
    if !(p_top > 0.0) || !(p > 0.0) {
        return 0;
    }
    let k = (p / p_top * PALETTE.len() as f32) as usize;
    k.min(PALETTE.len() - 1)
}

/// A PNG of one frame, `width` px wide: particles as discs coloured as in
/// [`panel_svg`], the bodies' outlines and the gauges in black, and the
/// colour bar along the bottom (no text: the caption goes beside it).
pub fn frame_png(f: &Frame, p_top: f32, width: u32) -> Result<Vec<u8>, String> {
    let q = &f.points;
    let (x0, y0, x1, y1) = q.bounds();
    let pad = 2.0 * f.l0;
    let (x0, y0, x1, y1) = (x0 - pad, y0 - pad, x1 + pad, y1 + pad);
    let k = width as f32 / (x1 - x0);
    let plot_h = ((y1 - y0) * k).ceil() as u32;
    let bar = 14u32;
    let (w, h) = (width, plot_h + bar + 6);
    let mut img = vec![255u8; (w * h * 3) as usize];
    let put = |img: &mut Vec<u8>, px: i64, py: i64, c: (u8, u8, u8)| {
        if px >= 0 && py >= 0 && (px as u32) < w && (py as u32) < h {
            let o = ((py as u32 * w + px as u32) * 3) as usize;
            img[o] = c.0;
            img[o + 1] = c.1;
            img[o + 2] = c.2;
        }
    };
    let r = (0.5 * f.l0 * k).max(0.7);
    for i in 0..q.len() {
        let c = match q.kind[i] {
            0 => PALETTE[step_of(q.p[i], p_top)],
            3 => BODY,
            _ => WALL,
        };
        let (cx, cy) = ((q.x[i] - x0) * k, (y1 - q.y[i]) * k);
        let (lo_x, hi_x) = ((cx - r).floor() as i64, (cx + r).ceil() as i64);
        let (lo_y, hi_y) = ((cy - r).floor() as i64, (cy + r).ceil() as i64);
        for py in lo_y..=hi_y {
            for px in lo_x..=hi_x {
                let (dx, dy) = (px as f32 + 0.5 - cx, py as f32 + 0.5 - cy);
                if dx * dx + dy * dy <= r * r {
                    put(&mut img, px, py, c);
                }
            }
        }
    }
    let line = |img: &mut Vec<u8>, a: (f32, f32), b: (f32, f32)| {
        let n = ((b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as i64).max(1);
        for s in 0..=n {
            let t = s as f32 / n as f32;
            let (px, py) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            put(img, px as i64, py as i64, (0, 0, 0));
        }
    };
    let to_px = |(x, y): (f32, f32)| ((x - x0) * k, (y1 - y) * k);
    for b in &f.bodies {
        for e in 0..b.len() {
            line(&mut img, to_px(b[e]), to_px(b[(e + 1) % b.len()]));
        }
    }
    for &g in &f.gauges {
        let (gx, gy) = to_px(g);
        for dy in -2..=2 {
            for dx in -2..=2 {
                put(&mut img, gx as i64 + dx, gy as i64 + dy, (224, 0, 0));
            }
        }
    }
    for px in 0..w {
        let c = PALETTE[(px as usize * PALETTE.len() / w as usize).min(PALETTE.len() - 1)];
        for py in plot_h + 6..h {
            put(&mut img, px as i64, py as i64, c);
        }
    }
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut wr = enc.write_header().map_err(|e| e.to_string())?;
        wr.write_image_data(&img).map_err(|e| e.to_string())?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> Frame {
        Frame {
            time: 0.5,
            step: 10,
            l0: 0.01,
            points: Points {
                x: vec![0.0, 0.01, 0.02, 0.0],
                y: vec![0.0, 0.0, 0.0, -0.01],
                u: vec![0.0, 1.0, 0.0, 0.0],
                v: vec![0.0, 0.0, 0.5, 0.0],
                p: vec![0.0, 500.0, 1000.0, 0.0],
                kind: vec![0, 0, 3, 1],
            },
            bodies: vec![vec![(0.0, 0.0), (0.1, 0.0), (0.1, 0.1), (0.0, 0.1)]],
            gauges: vec![(0.02, 0.0)],
        }
    }

    #[test]
    fn one_circle_per_particle_and_the_classes_by_kind_and_pressure() {
        let f = frame();
        let svg = panel_svg(
            "t",
            &[
                Shown {
                    frame: &f,
                    caption: "a".into(),
                },
                Shown {
                    frame: &f,
                    caption: "b".into(),
                },
            ],
            1000.0,
        );
        assert_eq!(svg.matches("<circle").count(), 2 * f.points.len());
        // Fluid at 0 Pa: step 0; at 500 of 1000 Pa: step 6; the body and the wall.
        assert!(svg.contains(r#"class="c0"/>"#));
        assert!(svg.contains(r#"class="c6"/>"#));
        assert!(svg.contains(r#"class="b"/>"#) && svg.contains(r#"class="w"/>"#));
        assert_eq!(svg.matches("data-particles=\"4\"").count(), 2);
    }

    #[test]
    fn pressure_steps_clip_to_the_scale() {
        assert_eq!(step_of(-5.0, 100.0), 0);
        assert_eq!(step_of(f32::NAN, 100.0), 0);
        assert_eq!(step_of(100.0, 100.0), PALETTE.len() - 1);
        assert_eq!(step_of(1e9, 100.0), PALETTE.len() - 1);
        assert_eq!(step_of(50.0, 0.0), 0);
    }

    #[test]
    fn the_png_decodes_with_its_size_and_the_colour_bar() {
        let f = frame();
        let png = frame_png(&f, 1000.0, 200).unwrap();
        let dec = png::Decoder::new(std::io::Cursor::new(png));
        let mut r = dec.read_info().unwrap();
        let mut buf = vec![0; r.output_buffer_size().unwrap()];
        let info = r.next_frame(&mut buf).unwrap();
        assert_eq!(info.width, 200);
        // The bottom-left pixel is the palette's lowest colour.
        let o = ((info.height - 1) * info.width * 3) as usize;
        assert_eq!((buf[o], buf[o + 1], buf[o + 2]), PALETTE[0]);
    }

    #[test]
    fn the_log_takes_frames_at_its_interval_and_times() {
        let mut log = FrameLog::new(0.0, vec![]);
        assert!(log.spread(3).is_empty());
        log.frames = (0..10)
            .map(|k| Frame {
                time: k as f32,
                ..frame()
            })
            .collect();
        let s: Vec<f32> = log.spread(4).iter().map(|f| f.time).collect();
        assert_eq!(s, vec![0.0, 3.0, 6.0, 9.0]);
        assert_eq!(log.nearest(4.4).unwrap().time, 4.0);
    }
}
