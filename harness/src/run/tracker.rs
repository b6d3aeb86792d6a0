//! The block's impact window and lowest position, tracked after every step:
//! shared by `harness block` ([`crate::run::job`]) and the refined runs of
//! `harness converge` and `harness validate` ([`crate::run::validation`]).

use crate::casefile::BlockAnalysis;
use mps_core::cases::Built;
use mps_core::Solver;

/// Why the block's impact window closed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WindowEnd {
    /// The block stopped descending.
    StoppedDescending,
    /// The block came near the floor.
    NearFloor,
    /// The run ended first.
    EndOfRun,
}

impl WindowEnd {
    /// Words for reports.
    pub fn describe(&self) -> &'static str {
        match self {
            WindowEnd::StoppedDescending => "the block stopped descending",
            WindowEnd::NearFloor => {
                "the block's bottom came within floor_clearance_l0 of the floor"
            }
            WindowEnd::EndOfRun => "the run ended",
        }
    }
}

/// The body's lowest and highest particle, y (m).
pub(crate) fn body_extent<const N: usize, const M: usize>(
    s: &Solver<N, M>,
    body: usize,
) -> (f32, f32) {
    let b = s.bodies()[body];
    let p = s.particles();
    let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
    for i in b.start..b.start + b.count {
        lo = lo.min(p.y[i]);
        hi = hi.max(p.y[i]);
    }
    (lo, hi)
}

/// Block: the impact window and the lowest position (also used by the
/// refined runs of `harness converge`).
pub(crate) struct BlockTracker {
    pub(crate) analysis: BlockAnalysis,
    pub(crate) floor: f32,
    pub(crate) open: bool,
    pub(crate) descended: bool,
    pub(crate) peak: f32,
    pub(crate) peak_time: f32,
    pub(crate) end_time: f32,
    pub(crate) end: WindowEnd,
    pub(crate) min_bottom: f32,
    /// Largest |angle| of the block over the run (rad) and its time (s).
    pub(crate) max_tilt: (f32, f32),
}

impl BlockTracker {
    /// A tracker with its window open; `floor` is the innermost floor layer (m).
    pub(crate) fn new(analysis: BlockAnalysis, floor: f32) -> BlockTracker {
        BlockTracker {
            analysis,
            floor,
            open: true,
            descended: false,
            peak: 0.0,
            peak_time: 0.0,
            end_time: 0.0,
            end: WindowEnd::EndOfRun,
            min_bottom: f32::INFINITY,
            max_tilt: (0.0, 0.0),
        }
    }

    pub(crate) fn after_step<const N: usize, const M: usize>(
        &mut self,
        s: &Solver<N, M>,
        built: &Built,
    ) {
        let (lo, _) = body_extent(s, built.body);
        self.min_bottom = self.min_bottom.min(lo);
        let tilt = s.bodies()[built.body].angle.abs();
        if tilt > self.max_tilt.0 {
            self.max_tilt = (tilt, s.time());
        }
        if !self.open {
            return;
        }
        let g = s.gauges()[0].value;
        if g > self.peak {
            self.peak = g;
            self.peak_time = s.time();
        }
        let b = s.bodies()[built.body];
        if b.vy < 0.0 {
            self.descended = true;
        }
        let l0 = s.config().kernel.l0;
        let close = if lo - self.floor <= self.analysis.floor_clearance_l0 * l0 {
            Some(WindowEnd::NearFloor)
        } else if self.descended && b.vy >= 0.0 {
            Some(WindowEnd::StoppedDescending)
        } else {
            None
        };
        if let Some(why) = close {
            self.open = false;
            self.end = why;
            self.end_time = s.time();
        }
    }
}
