//! The block drop's run for `validate` and `converge`: the impact peak and the lowest position.

use super::*;

/// A block run: the impact peak at the bottom centre.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockRun {
    /// The case.
    pub case: BlockCase,
    /// Impact peak of gauge 0 in the entry window (Pa).
    pub impact_peak: f32,
    /// Its time (s).
    pub impact_time: f32,
    /// Why the window closed.
    pub window_end: WindowEnd,
    /// Run statistics.
    pub stats: RunStats,
}

/// The block's probe: [`BlockTracker`]'s impact window.
pub(crate) struct BlockProbe {
    case: BlockCase,
    tracker: BlockTracker,
}

impl Probe for BlockProbe {
    type Output = BlockRun;
    fn after_step<const N: usize, const M: usize>(&mut self, step: Step<N, M>) {
        self.tracker.after_step(step.solver, step.built)
    }
    fn finish<const N: usize, const M: usize>(
        self,
        end: End<N, M>,
    ) -> Result<BlockRun, HarnessError> {
        let t = self.tracker;
        let window_end = if t.open { WindowEnd::EndOfRun } else { t.end };
        Ok(BlockRun {
            case: self.case,
            impact_peak: t.peak,
            impact_time: t.peak_time,
            window_end,
            stats: end.stats,
        })
    }
}

/// Runs a block case (large-stack thread), without VTK output.
pub fn run_block(
    case: BlockCase,
    analysis: BlockAnalysis,
    end: f64,
    name: &str,
    slot: &Slot,
) -> Result<BlockRun, HarnessError> {
    let probe = BlockProbe {
        case,
        tracker: BlockTracker::new(analysis, case.floor()),
    };
    run_case(&case, probe, name, end, slot, None)
}
