//! The event queue. Each event stays where it was put, in a slot of its own, and the queue
//! orders the slots: an event taken off the front for a plan kept on its intention
//! (`deferred.rs`) stays in its slot, the kept plan's goal is written over it when its turn
//! comes, and the slot is queued again. An event is large (128 bytes) and a kept plan would
//! otherwise copy one out of the queue, into the intention, out again and back into the
//! queue at every step.

use std::collections::VecDeque;

use super::Event;

/// Pending events, oldest first; see the module documentation.
#[derive(Debug, Default)]
pub(super) struct Events {
    /// The queued events' slots, in queue order.
    order: VecDeque<u32>,
    /// Every slot: a queued event, a kept one ([`Place`]), or `None` when free.
    slots: Vec<Option<Event>>,
    /// The free slots, reused last freed first.
    free: Vec<u32>,
}

/// The slot of an event taken off the queue and kept ([`Events::take_front`]), until it is
/// queued again ([`Events::requeue`]) or released ([`Events::release`]). Not `Clone`: one
/// owner, the kept plan, for each kept slot.
#[derive(Debug)]
pub(super) struct Place(u32);

impl Events {
    /// How many events are queued.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// Whether no event is queued.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// Queues `event` last.
    #[inline(always)]
    pub fn push_back(&mut self, event: Event) {
        let Place(at) = self.keep(event);
        self.order.push_back(at);
    }

    /// Puts `event` in a slot, unqueued: a kept event.
    #[inline(always)]
    pub fn keep(&mut self, event: Event) -> Place {
        match self.free.pop() {
            Some(at) => {
                // (The slot is empty: matched, not assigned over, so no drop glue runs.)
                match &mut self.slots[at as usize] {
                    slot @ None => *slot = Some(event),
                    Some(old) => *old = event,
                }
                Place(at)
            }
            None => {
                self.slots.push(Some(event));
                Place(self.slots.len() as u32 - 1)
            }
        }
    }

    /// Takes the oldest event off the queue.
    #[inline(always)]
    pub fn pop_front(&mut self) -> Option<Event> {
        let place = self.take_front()?;
        Some(self.release(place))
    }

    /// The oldest event.
    pub fn front(&self) -> Option<&Event> {
        self.slots[*self.order.front()? as usize].as_ref()
    }

    /// The oldest event, to change.
    pub fn front_mut(&mut self) -> Option<&mut Event> {
        self.slots[*self.order.front()? as usize].as_mut()
    }

    /// Takes the oldest event off the queue and keeps it in its slot.
    pub fn take_front(&mut self) -> Option<Place> {
        self.order.pop_front().map(Place)
    }

    /// The kept event at `place`.
    pub fn at(&self, place: &Place) -> &Event {
        self.slots[place.0 as usize].as_ref().expect("a kept event")
    }

    /// The kept event at `place`, to change.
    pub fn at_mut(&mut self, place: &Place) -> &mut Event {
        self.slots[place.0 as usize].as_mut().expect("a kept event")
    }

    /// Queues the kept event at `place` last.
    pub fn requeue(&mut self, place: Place) {
        self.order.push_back(place.0);
    }

    /// Takes the kept event at `place` out of its slot, which is freed.
    #[inline(always)]
    pub fn release(&mut self, place: Place) -> Event {
        let event = self.slots[place.0 as usize].take().expect("a kept event");
        self.free.push(place.0);
        event
    }

    /// Moves the oldest event to the back of the queue.
    pub fn rotate_front_to_back(&mut self) {
        // Alone, the usual loop's event is already at the back.
        if self.order.len() > 1
            && let Some(at) = self.order.pop_front()
        {
            self.order.push_back(at);
        }
    }

    /// Moves the `i`th event in queue order to the front.
    pub fn move_to_front(&mut self, i: usize) {
        if let Some(at) = self.order.remove(i) {
            self.order.push_front(at);
        }
    }

    /// The queued events, oldest first.
    pub fn iter(&self) -> impl Iterator<Item = &Event> {
        let slots = &self.slots;
        self.order.iter().map(|at| slots[*at as usize].as_ref().expect("a queued event"))
    }

    /// Keeps only the queued events `keep` says to keep (it may change them), in order.
    pub fn retain_mut(&mut self, mut keep: impl FnMut(&mut Event) -> bool) {
        let (slots, free) = (&mut self.slots, &mut self.free);
        self.order.retain(|at| {
            let slot = &mut slots[*at as usize];
            let kept = keep(slot.as_mut().expect("a queued event"));
            if !kept {
                *slot = None;
                free.push(*at);
            }
            kept
        });
    }
}

#[cfg(test)]
mod tests {
    use std::num::NonZeroU64;

    use profeta_syntax::{TriggerKind, TriggerOp};

    use super::*;
    use crate::symbol::Sym;
    use crate::term::{Args, Formula};

    fn event(n: u32) -> Event {
        Event {
            op: TriggerOp::Add,
            kind: TriggerKind::Achieve,
            atom: Formula { functor: Sym(n), args: Args::new() },
            links: Box::new([]),
            intention: NonZeroU64::new(n as u64),
            result: None,
            annots: None,
            first_plan: None,
        }
    }

    fn functors(events: &Events) -> Vec<u32> {
        events.iter().map(|e| e.atom.functor.0).collect()
    }

    /// Kept, requeued, moved, retained and released events come out in the order a plain
    /// queue of events would give them, and free slots are used again.
    #[test]
    fn events_keep_queue_order_wherever_they_are_kept() {
        let mut events = Events::default();
        (1..=4).for_each(|n| events.push_back(event(n)));
        let kept = events.take_front().expect("four queued");
        assert_eq!(events.at(&kept).atom.functor.0, 1);
        assert_eq!(functors(&events), [2, 3, 4]);
        events.at_mut(&kept).atom.functor = Sym(5);
        events.requeue(kept);
        assert_eq!(functors(&events), [2, 3, 4, 5]);
        events.move_to_front(2);
        events.rotate_front_to_back();
        assert_eq!(functors(&events), [2, 3, 5, 4]);
        events.retain_mut(|e| e.atom.functor.0 % 2 == 1);
        assert_eq!(functors(&events), [3, 5]);
        assert_eq!(events.pop_front().map(|e| e.atom.functor.0), Some(3));
        let slots = events.slots.len();
        (6..=8).for_each(|n| events.push_back(event(n)));
        assert_eq!(events.slots.len(), slots, "three slots freed, three used again");
        assert_eq!(functors(&events), [5, 6, 7, 8]);
        let kept = events.take_front().expect("queued");
        assert_eq!(events.release(kept).atom.functor.0, 5);
        assert_eq!((events.len(), events.front().map(|e| e.atom.functor.0)), (3, Some(6)));
    }

    /// Ten thousand operations drawn by a seeded generator, against a plain queue of events
    /// (a kept event is out of the queue until it is queued again, last): the same events in
    /// the same order after each, and never more slots than events at the peak.
    #[test]
    fn events_behave_as_a_plain_queue_under_any_sequence() {
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut draw = |n: u64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed % n
        };
        let (mut events, mut model) = (Events::default(), std::collections::VecDeque::new());
        let mut kept: Vec<(Place, u32)> = Vec::new();
        let (mut next, mut peak) = (0, 0);
        for _ in 0..10_000 {
            match draw(8) {
                0..=2 => {
                    next += 1;
                    events.push_back(event(next));
                    model.push_back(next);
                }
                3 => assert_eq!(events.pop_front().map(|e| e.atom.functor.0), model.pop_front()),
                4 => {
                    if let Some(place) = events.take_front() {
                        let n = model.pop_front().expect("the same length");
                        assert_eq!(events.at(&place).atom.functor.0, n);
                        kept.push((place, n));
                    }
                }
                5 if !kept.is_empty() => {
                    let (place, n) = kept.swap_remove(draw(kept.len() as u64) as usize);
                    if draw(2) == 0 {
                        events.requeue(place);
                        model.push_back(n);
                    } else {
                        assert_eq!(events.release(place).atom.functor.0, n);
                    }
                }
                6 if !model.is_empty() => {
                    let i = draw(model.len() as u64) as usize;
                    events.move_to_front(i);
                    let n = model.remove(i).expect("in range");
                    model.push_front(n);
                }
                7 => {
                    let odd = draw(2) == 0;
                    events.retain_mut(|e| {
                        (e.atom.functor.0 % 2 == 1) == odd || e.atom.functor.0 % 3 == 0
                    });
                    model.retain(|n| (n % 2 == 1) == odd || n % 3 == 0);
                }
                _ => {
                    events.rotate_front_to_back();
                    model.rotate_left(model.len().min(1));
                }
            }
            assert_eq!(functors(&events), Vec::from(model.clone()));
            assert_eq!(events.len(), model.len());
            peak = peak.max(model.len() + kept.len());
            assert!(
                events.slots.len() <= peak,
                "{} slots for at most {peak} events",
                events.slots.len()
            );
            let free = events.free.len();
            assert_eq!(
                events.slots.len(),
                model.len() + kept.len() + free,
                "every slot accounted for"
            );
        }
    }
}
