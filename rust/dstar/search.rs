//! The search of D* Lite (Koenig and Likhachev, 2002, the optimised version): goal
//! distances `g` and their one-step lookahead `rhs`, searched from the goal towards the
//! start with keys that stay valid as the start moves (`km`), and repaired vertex by
//! vertex when the cells' traversability changes.

use crate::bits::BitPlane;
use crate::costs::Costs;
use crate::error::Error;
use crate::lattice::Point;
use crate::moves::{moves, neighbours};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A priority: `[min(g, rhs) + h(start, s) + km, min(g, rhs)]`, compared in that order.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Key(f64, f64);

impl Key {
    fn less(self, other: Key) -> bool {
        self.0 < other.0 || (self.0 == other.0 && self.1 < other.1)
    }

    /// Whether the key is below `other` or within rounding of it: sums of irrational
    /// costs along equal paths differ in the last bits, and stopping at such a key
    /// could leave a start whose path just broke (expanding more is always safe).
    fn before(self, other: Key) -> bool {
        let tolerance = 1e-9 * other.0.abs().max(1.0);
        self.0 < other.0 + tolerance
            && (self.0 <= other.0 - tolerance || self.1 < other.1 + tolerance)
    }
}

/// A queue entry, lowest key first; stale once the cell's key changed or it left.
#[derive(PartialEq)]
struct Entry(Key, usize);

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        (other.0)
            .0
            .total_cmp(&(self.0).0)
            .then((other.0).1.total_cmp(&(self.0).1))
            .then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The state of one D* Lite search on a lattice of `width` × `height` cells.
pub(crate) struct Search {
    width: usize,
    height: usize,
    costs: Costs,
    corner_cutting: bool,
    goal: usize,
    start: usize,
    km: f64,
    g: Vec<f64>,
    rhs: Vec<f64>,
    /// The key each queued cell is queued with.
    keys: Vec<Key>,
    queued: Vec<bool>,
    heap: BinaryHeap<Entry>,
    /// Cells expanded by the last [`Search::compute`].
    pub(crate) expanded: usize,
}

impl Search {
    /// A search from `goal` to `start` with `costs`: only the goal queued.
    pub(crate) fn new(
        (width, height): (usize, usize),
        (costs, corner_cutting): (Costs, bool),
        start: Point,
        goal: Point,
    ) -> Search {
        let cells = width * height;
        let mut search = Search {
            width,
            height,
            costs,
            corner_cutting,
            goal: goal.1 * width + goal.0,
            start: start.1 * width + start.0,
            km: 0.0,
            g: vec![f64::INFINITY; cells],
            rhs: vec![f64::INFINITY; cells],
            keys: vec![Key(0.0, 0.0); cells],
            queued: vec![false; cells],
            heap: BinaryHeap::new(),
            expanded: 0,
        };
        search.rhs[search.goal] = 0.0;
        let key = search.key(search.goal);
        search.queue(search.goal, key);
        search
    }

    /// Bytes held.
    pub(crate) fn bytes(&self) -> usize {
        self.g.capacity() * 8
            + self.rhs.capacity() * 8
            + self.keys.capacity() * 16
            + self.queued.capacity()
            + self.heap.capacity() * size_of::<Entry>()
    }

    fn point(&self, cell: usize) -> Point {
        (cell % self.width, cell / self.width)
    }

    /// The admissible, consistent estimate of the cost between two cells.
    fn estimate(&self, a: usize, b: usize) -> f64 {
        let (a, b) = (self.point(a), self.point(b));
        self.costs.estimate(a.0.abs_diff(b.0), a.1.abs_diff(b.1))
    }

    fn key(&self, cell: usize) -> Key {
        let best = self.g[cell].min(self.rhs[cell]);
        Key(best + self.estimate(self.start, cell) + self.km, best)
    }

    fn queue(&mut self, cell: usize, key: Key) {
        self.keys[cell] = key;
        self.queued[cell] = true;
        self.heap.push(Entry(key, cell));
    }

    /// The lowest live entry, stale ones dropped.
    fn top(&mut self) -> Option<(Key, usize)> {
        while let Some(&Entry(key, cell)) = self.heap.peek() {
            if self.queued[cell] && self.keys[cell] == key {
                return Some((key, cell));
            }
            self.heap.pop();
        }
        None
    }

    /// The moves from `cell` the lattice allows, with their costs (none from a
    /// blocked cell).
    fn moves(&self, traversable: &BitPlane, cell: usize) -> impl Iterator<Item = (usize, f64)> {
        let costs = self.costs;
        let (x, y) = self.point(cell);
        let moves = moves(traversable, cell, self.corner_cutting);
        let from_open = traversable.get(x, y);
        moves
            .with(move |dir| costs.of(dir))
            .filter(move |_| from_open)
    }

    /// Queues `cell` when its g and rhs differ, takes it out when they agree.
    fn update_vertex(&mut self, cell: usize) {
        if self.g[cell] != self.rhs[cell] {
            let key = self.key(cell);
            self.queue(cell, key);
        } else {
            self.queued[cell] = false;
        }
    }

    /// rhs of `cell` from its neighbours' g (0 for the goal).
    fn lookahead(&self, traversable: &BitPlane, cell: usize) -> f64 {
        if cell == self.goal {
            return 0.0;
        }
        self.moves(traversable, cell)
            .map(|(neighbour, cost)| cost + self.g[neighbour])
            .fold(f64::INFINITY, f64::min)
    }

    /// Moves the start to `start`, keeping the queued keys valid (`km`).
    pub(crate) fn move_start(&mut self, start: Point) {
        let start = start.1 * self.width + start.0;
        self.km += self.estimate(self.start, start);
        self.start = start;
    }

    /// The cells `changed` turned blocked or traversable in `traversable`: the edges
    /// of them and of their neighbours (corners past them) changed cost.
    pub(crate) fn changed(&mut self, traversable: &BitPlane, changed: &[usize]) {
        for &cell in changed {
            let around = neighbours((self.width, self.height), cell).with(|_| ());
            for (neighbour, ()) in around.chain([(cell, ())]) {
                self.rhs[neighbour] = self.lookahead(traversable, neighbour);
                self.update_vertex(neighbour);
            }
        }
    }

    /// ComputeShortestPath: expands cells until the start's g is its goal distance.
    ///
    /// # Errors
    /// [`Error::Cancelled`] when the call is cancelled (looked at every 2^16
    /// expansions); the search can go on from where it stopped.
    pub(crate) fn compute(&mut self, traversable: &BitPlane) -> Result<(), Error> {
        self.expanded = 0;
        loop {
            if self.expanded % (1 << 16) == 0 {
                crate::cancel::check()?;
            }
            let start_key = self.key(self.start);
            let Some((key, cell)) = self.top() else {
                return Ok(());
            };
            if !(key.before(start_key) || self.rhs[self.start] != self.g[self.start]) {
                return Ok(());
            }
            self.expanded += 1;
            let fresh = self.key(cell);
            if key.less(fresh) {
                self.queue(cell, fresh);
            } else if self.g[cell] > self.rhs[cell] {
                self.g[cell] = self.rhs[cell];
                self.queued[cell] = false;
                for (neighbour, cost) in self.moves(traversable, cell) {
                    if neighbour != self.goal {
                        self.rhs[neighbour] = self.rhs[neighbour].min(cost + self.g[cell]);
                        self.update_vertex(neighbour);
                    }
                }
            } else {
                let old = std::mem::replace(&mut self.g[cell], f64::INFINITY);
                for (neighbour, cost) in self.moves(traversable, cell).chain([(cell, f64::NAN)]) {
                    let through = neighbour == cell || self.rhs[neighbour] == cost + old;
                    if through && neighbour != self.goal {
                        self.rhs[neighbour] = self.lookahead(traversable, neighbour);
                    }
                    self.update_vertex(neighbour);
                }
            }
        }
    }

    /// The route from the start down the g values, or `None` without one.
    pub(crate) fn route(&self, traversable: &BitPlane) -> Option<Vec<Point>> {
        if !self.g[self.start].is_finite() {
            return None;
        }
        let mut cells = vec![self.point(self.start)];
        let mut cell = self.start;
        while cell != self.goal {
            if cells.len() > self.width * self.height {
                return None;
            }
            let (next, cost) = self
                .moves(traversable, cell)
                .map(|(neighbour, cost)| (neighbour, cost + self.g[neighbour]))
                .min_by(|a, b| a.1.total_cmp(&b.1))?;
            if !cost.is_finite() {
                return None;
            }
            cell = next;
            cells.push(self.point(cell));
        }
        Some(cells)
    }
}
