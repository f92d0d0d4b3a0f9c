//! The live intentions by id. Ids only grow, so a vector kept in id order finds one where its
//! id says when ids are consecutive, by binary search otherwise (a step looks its intention up
//! several times, and a B-tree search costs more); an ended intention leaves a gap, swept away
//! once gaps outnumber the live ones.

use std::ops::Index;

use super::Intention;

/// Intentions in id order; see the module documentation.
#[derive(Debug, Default)]
pub(super) struct Intentions {
    slots: Vec<(u64, Option<Intention>)>,
    live: usize,
}

impl Intentions {
    /// Adds intention `id`, which must be newer than every other.
    pub fn insert(&mut self, id: u64, intention: Intention) {
        debug_assert!(self.slots.last().is_none_or(|(last, _)| *last < id), "ids only grow");
        self.slots.push((id, Some(intention)));
        self.live += 1;
    }

    fn slot(&self, id: u64) -> Option<usize> {
        // Ids are mostly consecutive (only action tickets take ids in between) and an ended
        // intention keeps its slot until a sweep: first look where `id` would be with no gap.
        let guess = id.wrapping_sub(self.slots.first()?.0) as usize;
        if self.slots.get(guess).is_some_and(|(k, _)| *k == id) {
            return Some(guess);
        }
        self.slots.binary_search_by_key(&id, |(k, _)| *k).ok()
    }

    /// Intention `id`, if it is live.
    pub fn get(&self, id: &u64) -> Option<&Intention> {
        self.slots[self.slot(*id)?].1.as_ref()
    }

    /// Intention `id`, if it is live.
    pub fn get_mut(&mut self, id: &u64) -> Option<&mut Intention> {
        let slot = self.slot(*id)?;
        self.slots[slot].1.as_mut()
    }

    /// Intention `id`, if it is live, and where it is: [`Intentions::at_mut`] finds it there
    /// without a search, until the next insertion or removal.
    pub fn find(&self, id: u64) -> Option<(usize, &Intention)> {
        let slot = self.slot(id)?;
        Some((slot, self.slots[slot].1.as_ref()?))
    }

    /// The intention at `position` ([`Intentions::find`]), to change.
    pub fn at_mut(&mut self, position: usize) -> &mut Intention {
        self.slots[position].1.as_mut().expect("a live intention's position")
    }

    /// Whether intention `id` is live.
    pub fn contains_key(&self, id: &u64) -> bool {
        self.get(id).is_some()
    }

    /// Ends intention `id`, returning it if it was live.
    pub fn remove(&mut self, id: &u64) -> Option<Intention> {
        let slot = self.slot(*id)?;
        let removed = self.slots[slot].1.take()?;
        // (Settled first, or its event's slot in the queue would never be freed.)
        debug_assert!(removed.deferred.is_none(), "intention {id} ends with a kept plan");
        self.live -= 1;
        if self.slots.len() > 2 * self.live + 8 {
            self.slots.retain(|(_, i)| i.is_some());
        }
        Some(removed)
    }

    /// How many intentions are live.
    pub fn len(&self) -> usize {
        self.live
    }

    /// Whether no intention is live.
    pub fn is_empty(&self) -> bool {
        self.live == 0
    }

    /// The live intentions in id order.
    pub fn iter(&self) -> impl Iterator<Item = (&u64, &Intention)> {
        self.slots.iter().filter_map(|(id, i)| Some((id, i.as_ref()?)))
    }

    /// The live intentions in id order, to change.
    pub fn values_mut(&mut self) -> impl Iterator<Item = &mut Intention> {
        self.slots.iter_mut().filter_map(|(_, i)| i.as_mut())
    }

    /// The live intentions in id order.
    pub fn values(&self) -> impl Iterator<Item = &Intention> {
        self.iter().map(|(_, i)| i)
    }
}

impl Index<&u64> for Intentions {
    type Output = Intention;

    fn index(&self, id: &u64) -> &Intention {
        self.get(id).expect("a live intention")
    }
}

#[cfg(test)]
mod tests {
    use super::super::State;
    use super::*;

    fn intention() -> Intention {
        Intention { frames: Vec::new(), state: State::Runnable, deferred: None }
    }

    #[test]
    fn ended_intentions_are_gone_and_the_rest_stay_in_id_order() {
        let mut table = Intentions::default();
        for id in (1..=40).map(|i| i * 3) {
            table.insert(id, intention());
        }
        for id in (1..=40).map(|i| i * 3).filter(|id| id % 2 == 0) {
            assert!(table.remove(&id).is_some());
            assert!(table.remove(&id).is_none(), "removed once");
        }
        assert_eq!(table.len(), 20);
        assert!(table.contains_key(&3) && !table.contains_key(&6) && !table.contains_key(&4));
        let ids: Vec<u64> = table.iter().map(|(id, _)| *id).collect();
        let odd: Vec<u64> = (1..=40).map(|i| i * 3).filter(|id| id % 2 == 1).collect();
        assert_eq!(ids, odd);
        table.insert(1000, intention());
        assert!(table.get_mut(&1000).is_some());
        assert_eq!(table.values().count(), 21);
    }
}
