//! An intention: a stack of frames over one stack of variable cells.
//!
//! A frame is a plan instance: which plan, which step, and its base, the first of its cells.
//! A subgoal's plan goes on top of its caller with its cells above the caller's, and a
//! trigger's variable bound to an unbound argument of the goal points at the caller's cell:
//! what the subgoal binds, the caller sees, with nothing copied back when it ends.
//!
//! When a frame leaves, its cells go. Two things may still refer to them: a caller's cell
//! bound to a term that holds one of them (an *escape*, logged when bound), and, after a tail
//! call, the cells of the frame that replaces it, which move down into its place.
//! [`Intention::release`] fixes both: a reference to a cell that goes becomes that cell's
//! value, or, when it is unbound, a fresh cell.

use std::collections::VecDeque;

use crate::term::Term;
use crate::unify::{Bindings, deref_at};

/// One plan instance on an intention's stack.
#[derive(Debug)]
pub(super) struct Frame {
    pub plan: u32,
    pub pc: u32,
    /// The frame's first cell: slot `v` of its plan is cell `base + v`.
    pub base: u32,
    /// Loops entered and not yet left, innermost last; out of line, since few plans have
    /// loops.
    #[allow(clippy::box_collection)]
    pub loops: Option<Box<Vec<Loop>>>,
}

/// A loop under way in a frame (`while`, `for`).
#[derive(Debug)]
pub(super) struct Loop {
    /// How many cells the intention had when the loop was entered.
    pub cells: u32,
    /// The trail's length then: each iteration starts by undoing what was bound since.
    pub trail: u32,
    /// A `for`'s solutions not yet run: each the cells it needs and what it binds.
    pub solutions: VecDeque<Solution>,
}

/// One solution of a `for` condition.
#[derive(Debug)]
pub(super) struct Solution {
    pub cells: u32,
    pub bindings: Vec<(u32, Term)>,
}

/// What an intention is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum State {
    Runnable,
    /// Waiting for the event it posted (`!g`, `?g`, a belief change) to be handled.
    AwaitingPlan,
    /// Waiting for a durative action.
    AwaitingAction(u64),
    /// Waiting (`.wait(ms)`) until the clock reads this many milliseconds.
    AwaitingTime(u64),
    /// Waiting for an event (`.wait({+b})`; see `wait.rs`).
    AwaitingEvent,
}

/// An intention's variable cells, and the record of what was bound in them.
#[derive(Debug, Default)]
pub(super) struct Stack {
    pub cells: Bindings,
    /// Every binding made in `cells`, kept only while a loop runs (each iteration undoes
    /// its own) and during a search.
    pub trail: Vec<u32>,
}

/// An intention: frames over cells.
#[derive(Debug)]
pub(super) struct Intention {
    /// Its id, as traces show it.
    pub id: u64,
    pub frames: Vec<Frame>,
    /// Taken out while a search or selection runs on it (`std::mem::take`), then put back.
    pub stack: Stack,
    /// Loops under way in all frames.
    pub loops: u32,
    /// Cells bound to a term holding a younger frame's cell ([`Intention::release`]).
    pub escapes: Vec<u32>,
    /// Atomic plans (`@l[atomic]`) on the stack.
    pub atomic: u32,
    /// Set when it has finished, failed or been dropped: it leaves the table when it is put
    /// back ([`Intentions::put`]).
    pub ended: bool,
    pub state: State,
}

impl Intention {
    /// A new intention whose first `locals` cells are its event's own variables.
    pub fn new(id: u64, locals: u32) -> Intention {
        Intention {
            id,
            frames: Vec::new(),
            stack: Stack { cells: vec![None; locals as usize], trail: Vec::new() },
            loops: 0,
            escapes: Vec::new(),
            atomic: 0,
            ended: false,
            state: State::Runnable,
        }
    }

    /// The top frame.
    #[inline]
    pub fn top(&self) -> &Frame {
        self.frames.last().expect("an intention with a plan")
    }

    /// The top frame, to change.
    #[inline]
    pub fn top_mut(&mut self) -> &mut Frame {
        self.frames.last_mut().expect("an intention with a plan")
    }

    /// Settles what a step or search bound since trail `mark`, for code whose frame's
    /// cells start at `base`: cells below it bound to a term that may hold a younger cell
    /// are logged as escapes, and the trail is kept only while a loop needs it.
    #[inline]
    pub fn commit(&mut self, mark: usize, base: u32) {
        for &cell in &self.stack.trail[mark..] {
            if cell < base
                && let Some(Some(value)) = self.stack.cells.get(cell as usize)
                && !value.is_constant()
                && !value.meta().ground
            {
                self.escapes.push(cell);
            }
        }
        if self.loops == 0 {
            self.stack.trail.truncate(mark);
        }
    }

    /// Removes cells `from..to`: cells from `to` on move down into their place, and every
    /// reference to a cell at or above `from` is fixed (see the module documentation).
    pub fn release(&mut self, from: u32, to: u32) {
        self.release_with(from, to, &mut []);
    }

    /// [`Intention::release`], fixing the references in `extra` too (terms held outside the
    /// cells, such as the goal of a failure being unwound).
    pub fn release_with(&mut self, from: u32, to: u32, extra: &mut [Term]) {
        let len = self.stack.cells.len() as u32;
        debug_assert!(from <= to && to <= len);
        if from == to {
            return;
        }
        let shift = to - from;
        let moved = to..len;
        // The usual case: nothing refers to the cells that go, and the cells that move hold
        // nothing that needs renumbering.
        let plain = |t: &Option<Term>| match t {
            None => true,
            Some(Term::Var(k)) => *k < from,
            Some(t) => t.meta().ground,
        };
        let escapes = self.escapes.iter().any(|&c| c < from) || !extra.is_empty();
        if !escapes && self.stack.cells[moved.start as usize..].iter().all(plain) {
            self.stack.cells.drain(from as usize..to as usize);
            self.forget_cells(from, to, shift);
            return;
        }
        self.relocate(from, to, extra);
    }

    /// [`Intention::release`] when references need fixing.
    #[cold]
    fn relocate(&mut self, from: u32, to: u32, extra: &mut [Term]) {
        let len = self.stack.cells.len() as u32;
        let shift = to - from;
        let kept = len - shift;
        // Each unbound cell that goes and is still referred to gets a fresh cell at the end.
        let mut fresh: Vec<u32> = Vec::new();
        let cells = &self.stack.cells;
        let mut fix = |term: &Term| -> Term {
            let resolved = resolve(term, from, to, cells);
            crate::unify::renumber(&resolved, &mut |k| {
                if k < from {
                    k
                } else if k >= to {
                    k - shift
                } else {
                    let at = fresh.iter().position(|f| *f == k).unwrap_or_else(|| {
                        fresh.push(k);
                        fresh.len() - 1
                    });
                    kept + at as u32
                }
            })
        };
        let moved: Vec<Option<Term>> =
            self.stack.cells[to as usize..].iter().map(|c| c.as_ref().map(&mut fix)).collect();
        let escapes: Vec<(u32, Term)> = self
            .escapes
            .iter()
            .filter(|&&c| c < from)
            .filter_map(|&c| Some((c, fix(self.stack.cells[c as usize].as_ref()?))))
            .collect();
        for term in extra.iter_mut() {
            *term = fix(term);
        }
        self.stack.cells.truncate(from as usize);
        self.stack.cells.extend(moved);
        self.stack.cells.resize(kept as usize + fresh.len(), None);
        for (cell, value) in escapes {
            self.stack.cells[cell as usize] = Some(value);
        }
        self.forget_cells(from, to, shift);
    }

    /// Drops the trail and escape entries for cells `from..to` and renumbers those above.
    fn forget_cells(&mut self, from: u32, to: u32, shift: u32) {
        let keep = |c: &mut u32| {
            if *c >= to {
                *c -= shift;
                true
            } else {
                *c < from
            }
        };
        if !self.stack.trail.is_empty() {
            self.stack.trail.retain_mut(keep);
        }
        if !self.escapes.is_empty() {
            self.escapes.retain_mut(keep);
        }
    }
}

/// `term` with every reference to a bound cell in `from..to` replaced by its value (itself
/// resolved), bottom-up with an explicit stack; arithmetic is left as it is.
fn resolve(term: &Term, from: u32, to: u32, cells: &Bindings) -> Term {
    let mut depth_guard = 0usize;
    let mut current = term.clone();
    // Each pass replaces one level of bound references; values are finite, so passes end
    // (bounded anyway by the number of cells that go).
    loop {
        let mut changed = false;
        let next = crate::term::rebuild(&current, &mut |t| match t {
            Term::Var(k) if (from..to).contains(k) => {
                let (value, at) = deref_at(t, 0, cells);
                match value {
                    Term::Var(v) => Some(Term::Var(at + v)),
                    value => {
                        changed = true;
                        Some(value.clone())
                    }
                }
            }
            Term::Var(_) => Some(t.clone()),
            t if t.meta().ground => Some(t.clone()),
            _ => None,
        });
        current = next;
        depth_guard += 1;
        if !changed || depth_guard > (to - from) as usize + 1 {
            return current;
        }
    }
}

/// The live intentions by id. Ids only grow, so a vector kept in id order finds one where its
/// id says when ids are consecutive, by binary search otherwise; an ended intention leaves a
/// gap, swept away once gaps outnumber the live ones.
///
/// The intention a step runs on is taken out ([`Intentions::take`]) while it runs, so that
/// the step changes it and the rest of the agent at once, and put back after; meanwhile its
/// slot counts as live but holds nothing.
#[derive(Debug, Default)]
pub(super) struct Intentions {
    slots: Vec<(u64, Slot)>,
    live: usize,
}

#[derive(Debug)]
enum Slot {
    Here(Box<Intention>),
    Out,
    Gone,
}

impl Intentions {
    /// Adds `intention`, which must be newer than every other.
    pub fn insert(&mut self, intention: Intention) {
        let id = intention.id;
        debug_assert!(self.slots.last().is_none_or(|(last, _)| *last < id), "ids only grow");
        self.slots.push((id, Slot::Here(Box::new(intention))));
        self.live += 1;
    }

    #[inline]
    fn slot(&self, id: u64) -> Option<usize> {
        // Ids are mostly consecutive (only action tickets take ids in between) and an ended
        // intention keeps its slot until a sweep: first look where `id` would be with no gap.
        let guess = id.wrapping_sub(self.slots.first()?.0) as usize;
        if self.slots.get(guess).is_some_and(|(k, _)| *k == id) {
            return Some(guess);
        }
        self.slots.binary_search_by_key(&id, |(k, _)| *k).ok()
    }

    /// Intention `id`, if it is live and in its place.
    #[inline]
    pub fn get(&self, id: u64) -> Option<&Intention> {
        match &self.slots[self.slot(id)?].1 {
            Slot::Here(intention) => Some(intention),
            _ => None,
        }
    }

    /// Intention `id`, if it is live and in its place.
    #[inline]
    pub fn get_mut(&mut self, id: u64) -> Option<&mut Intention> {
        let slot = self.slot(id)?;
        match &mut self.slots[slot].1 {
            Slot::Here(intention) => Some(intention),
            _ => None,
        }
    }

    /// Takes intention `id` out to run a step on it, if it is live and in its place.
    #[inline]
    pub fn take(&mut self, id: u64) -> Option<Box<Intention>> {
        let slot = self.slot(id)?;
        match std::mem::replace(&mut self.slots[slot].1, Slot::Out) {
            Slot::Here(intention) => Some(intention),
            other => {
                self.slots[slot].1 = other;
                None
            }
        }
    }

    /// Puts back an intention taken out; it leaves the table if it has ended.
    #[inline]
    pub fn put(&mut self, intention: Box<Intention>) {
        let id = intention.id;
        let slot = self.slot(id).expect("taken from here");
        if intention.ended {
            self.slots[slot].1 = Slot::Gone;
            self.forget_one();
        } else {
            self.slots[slot].1 = Slot::Here(intention);
        }
    }

    fn forget_one(&mut self) {
        self.live -= 1;
        if self.slots.len() > 2 * self.live + 8 {
            self.slots.retain(|(_, i)| !matches!(i, Slot::Gone));
        }
    }

    /// How many intentions are live (one taken out included).
    pub fn len(&self) -> usize {
        self.live
    }

    /// Whether no intention is live.
    pub fn is_empty(&self) -> bool {
        self.live == 0
    }

    /// The live intentions in their places, in id order.
    pub fn iter(&self) -> impl Iterator<Item = (u64, &Intention)> {
        self.slots.iter().filter_map(|(id, i)| match i {
            Slot::Here(intention) => Some((*id, &**intention)),
            _ => None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbol::Symbols;

    #[test]
    fn ended_intentions_are_gone_and_the_rest_stay_in_id_order() {
        let mut table = Intentions::default();
        for id in (1..=40).map(|i| i * 3) {
            table.insert(Intention::new(id, 0));
        }
        for id in (1..=40).map(|i| i * 3).filter(|id| id % 2 == 0) {
            let mut gone = table.take(id).expect("live");
            gone.ended = true;
            table.put(gone);
            assert!(table.take(id).is_none(), "gone once ended");
        }
        assert_eq!(table.len(), 20);
        assert!(table.get(3).is_some() && table.get(6).is_none() && table.get(4).is_none());
        let ids: Vec<u64> = table.iter().map(|(id, _)| id).collect();
        let odd: Vec<u64> = (1..=40).map(|i| i * 3).filter(|id| id % 2 == 1).collect();
        assert_eq!(ids, odd);
        // Taken out, an intention is live but not in its place; put back ended, it is gone.
        let mut out = table.take(3).expect("live");
        assert!(table.get(3).is_none() && table.take(3).is_none());
        assert_eq!(table.len(), 20);
        out.ended = true;
        table.put(out);
        assert_eq!(table.len(), 19);
        assert!(table.take(3).is_none() && table.iter().all(|(id, _)| id != 3));
    }

    /// Cells that go leave behind no reference to themselves: a caller's cell bound to a term
    /// holding one gets its value, or a fresh cell when it is unbound; the cells above move
    /// down, renumbered.
    #[test]
    fn released_cells_leave_no_dangling_reference() {
        let mut symbols = Symbols::default();
        let f = symbols.intern("f");
        let mut i = Intention::new(1, 0);
        // Cell 0: the caller's, bound to f(Var 2, Var 3). Cells 1-3 go: 2 bound to 7, 3
        // unbound. Cells 4-5 stay: 4 bound to f(Var 3), 5 to Var 0.
        i.stack.cells = vec![
            Some(Term::structure(f, vec![Term::Var(2), Term::Var(3)])),
            Some(Term::Int(1)),
            Some(Term::Int(7)),
            None,
            Some(Term::structure(f, vec![Term::Var(3)])),
            Some(Term::Var(0)),
        ];
        i.escapes.push(0);
        i.release(1, 4);
        assert_eq!(i.stack.cells.len(), 4, "two moved down, one fresh cell for the unbound one");
        assert_eq!(i.stack.cells[0], Some(Term::structure(f, vec![Term::Int(7), Term::Var(3)])));
        assert_eq!(i.stack.cells[1], Some(Term::structure(f, vec![Term::Var(3)])));
        assert_eq!(i.stack.cells[2], Some(Term::Var(0)));
        assert_eq!(i.stack.cells[3], None, "the fresh cell, shared by both references");
        // The plain case: nothing refers to what goes.
        let mut j = Intention::new(2, 0);
        j.stack.cells = vec![Some(Term::Int(1)), Some(Term::Int(2)), Some(Term::Int(3))];
        j.release(0, 2);
        assert_eq!(j.stack.cells, vec![Some(Term::Int(3))]);
    }
}
