//! How many cells each CA step of phases 1 and 2 changed: a plan reports the number of
//! steps that changed a cell (docs/model.md §7), which is the last step with a count.

/// Cells changed at each step, step 1 first.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct StepCounts {
    cells: Vec<i64>,
}

impl StepCounts {
    /// The counts `cells[k]` of step `k + 1`.
    pub(crate) fn of(cells: &[usize]) -> StepCounts {
        StepCounts {
            cells: cells.iter().map(|&count| count as i64).collect(),
        }
    }

    /// Replaces the counts `before` of a window by `after`, its counts once changed.
    pub(crate) fn replace(&mut self, before: &[usize], after: &[usize]) {
        let steps = before.len().max(after.len());
        if self.cells.len() < steps {
            self.cells.resize(steps, 0);
        }
        for (step, cells) in self.cells.iter_mut().enumerate().take(steps) {
            let (old, new) = (before.get(step), after.get(step));
            *cells += new.copied().unwrap_or(0) as i64 - old.copied().unwrap_or(0) as i64;
        }
        debug_assert!(self.cells.iter().all(|&cells| cells >= 0));
    }

    /// The steps up to the last one that changed a cell.
    pub(crate) fn steps(&self) -> usize {
        self.cells
            .iter()
            .rposition(|&cells| cells > 0)
            .map_or(0, |last| last + 1)
    }

    /// The cells changed by all steps.
    pub(crate) fn cells(&self) -> usize {
        self.cells.iter().sum::<i64>().max(0) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replacing_a_window_keeps_the_totals() {
        let mut counts = StepCounts::of(&[4, 2, 1]);
        counts.replace(&[1, 0, 1], &[2, 3]);
        assert_eq!((counts.steps(), counts.cells()), (2, 10));
    }
}
