//! Per-scenario cost statistics in fixed memory.

/// Steps recorded per scenario. Longer scenarios keep the first `MAX_STEPS` costs for the
/// percentiles and still count every step in `max` and `steps` (and say so in the output).
pub const MAX_STEPS: usize = 4096;

/// Costs of the steps of one scenario, in ticks.
pub struct Costs {
    ticks: heapless::Vec<u32, MAX_STEPS>,
    steps: u32,
    max: u32,
    dropped: u32,
}

impl Costs {
    /// No steps yet.
    pub const fn new() -> Self {
        Self {
            ticks: heapless::Vec::new(),
            steps: 0,
            max: 0,
            dropped: 0,
        }
    }

    /// Records one step.
    pub fn push(&mut self, ticks: u32) {
        self.steps += 1;
        self.max = self.max.max(ticks);
        if self.ticks.push(ticks).is_err() {
            self.dropped += 1;
        }
    }

    /// The recorded costs, in step order until [`Costs::p50`] sorts them.
    pub fn recorded(&self) -> &[u32] {
        &self.ticks
    }

    /// Steps recorded.
    pub fn steps(&self) -> u32 {
        self.steps
    }

    /// The largest cost.
    pub fn max(&self) -> u32 {
        self.max
    }

    /// Steps left out of the percentile because the buffer was full.
    pub fn dropped(&self) -> u32 {
        self.dropped
    }

    /// The lower median (element ⌊(n−1)/2⌋ of the sorted costs), 0 when empty. Sorts in place.
    pub fn p50(&mut self) -> u32 {
        if self.ticks.is_empty() {
            return 0;
        }
        self.ticks.sort_unstable();
        self.ticks[(self.ticks.len() - 1) / 2]
    }
}
