//! A bucket queue of cells in tick order: the repairs of the goal distance settle
//! cells tick after tick, as the full wave does, but only the cells they touch.

/// Buckets of the ring: more ticks than the longest step (`MAX_TICKS`, 32), so a push
/// never lands in the bucket being emptied.
const RING: usize = 64;

/// Cells in tick order: seeds at any tick, sorted once, and pushes at most a step
/// (fewer than [`RING`] ticks) after the tick being popped.
pub(crate) struct TickQueue {
    ring: Vec<Vec<usize>>,
    queued: usize,
    seeds: Vec<(u32, usize)>,
    next_seed: usize,
    now: u32,
}

impl TickQueue {
    /// A queue holding `seeds` (tick, cell).
    pub(crate) fn new(mut seeds: Vec<(u32, usize)>) -> TickQueue {
        seeds.sort_unstable();
        let now = seeds.first().map_or(0, |&(tick, _)| tick);
        TickQueue {
            ring: (0..RING).map(|_| Vec::new()).collect(),
            queued: 0,
            seeds,
            next_seed: 0,
            now,
        }
    }

    /// Queues `cell` at `tick`, later than the tick popped last and less than a ring
    /// of ticks after it.
    #[inline]
    pub(crate) fn push(&mut self, tick: u32, cell: usize) {
        debug_assert!(tick > self.now && ((tick - self.now) as usize) < RING);
        self.ring[tick as usize % RING].push(cell);
        self.queued += 1;
    }

    /// The next cell and its tick, lowest tick first.
    pub(crate) fn pop(&mut self) -> Option<(u32, usize)> {
        loop {
            let bucket = self.now as usize % RING;
            if let Some(cell) = self.ring[bucket].pop() {
                self.queued -= 1;
                return Some((self.now, cell));
            }
            if let Some(&(tick, cell)) = self.seeds.get(self.next_seed) {
                if tick == self.now {
                    self.next_seed += 1;
                    return Some((tick, cell));
                }
            }
            if self.queued == 0 {
                // Nothing in the ring: on to the next seed's tick, if any.
                let &(tick, _) = self.seeds.get(self.next_seed)?;
                self.now = tick;
            } else {
                self.now += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_come_out_in_tick_order() {
        let mut queue = TickQueue::new(vec![(7, 1), (3, 2), (40, 3), (3, 4)]);
        let mut order = Vec::new();
        while let Some((tick, cell)) = queue.pop() {
            order.push((tick, cell));
            if cell == 2 {
                queue.push(5, 10);
                queue.push(35, 11);
            }
        }
        let ticks: Vec<u32> = order.iter().map(|&(tick, _)| tick).collect();
        assert_eq!(ticks, [3, 3, 5, 7, 35, 40]);
        assert_eq!(order.len(), 6);
    }
}
