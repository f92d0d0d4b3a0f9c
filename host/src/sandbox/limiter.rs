//! What one strategy's store may allocate: linear memory counted over all its memories
//! together (wasmtime's `StoreLimits` caps each memory on its own), table elements, and how
//! many instances, tables and memories its component may create.

use wasmtime::ResourceLimiter;

/// The error a refused growth traps with, so that a fault can name the limit.
#[derive(Debug)]
pub struct MemoryCapReached {
    /// The cap, in bytes.
    pub cap: usize,
}

impl std::fmt::Display for MemoryCapReached {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "memory growth over the cap of {} bytes", self.cap)
    }
}

impl std::error::Error for MemoryCapReached {}

/// The allocation limits of one strategy instance.
#[derive(Debug)]
pub struct StrategyLimiter {
    /// Bytes of linear memory all the instance's memories may hold together.
    memory_cap: usize,
    /// Bytes they hold now.
    memory_held: usize,
    /// Elements one table may grow to.
    table_elements: usize,
}

impl StrategyLimiter {
    /// At most `memory_cap` bytes of linear memory in all.
    pub fn new(memory_cap: usize) -> StrategyLimiter {
        StrategyLimiter { memory_cap, memory_held: 0, table_elements: 1 << 16 }
    }
}

impl ResourceLimiter for StrategyLimiter {
    fn memory_growing(
        &mut self,
        current: usize,
        desired: usize,
        maximum: Option<usize>,
    ) -> wasmtime::Result<bool> {
        if maximum.is_some_and(|max| desired > max) {
            return Ok(false);
        }
        let held = self.memory_held - current.min(self.memory_held) + desired;
        if held > self.memory_cap {
            // A trap, not a failed `memory.grow`: Rust guests abort on a failed allocation
            // anyway, and the trap lets the fault name the limit.
            return Err(MemoryCapReached { cap: self.memory_cap }.into());
        }
        self.memory_held = held;
        Ok(true)
    }

    fn table_growing(
        &mut self,
        _current: usize,
        desired: usize,
        maximum: Option<usize>,
    ) -> wasmtime::Result<bool> {
        Ok(desired <= self.table_elements && maximum.is_none_or(|max| desired <= max))
    }

    fn instances(&self) -> usize {
        16
    }

    fn tables(&self) -> usize {
        16
    }

    fn memories(&self) -> usize {
        // A Rust guest has one; the component's glue may add one.
        2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memories_share_one_cap() {
        let mut limiter = StrategyLimiter::new(100);
        assert!(limiter.memory_growing(0, 60, None).unwrap(), "first memory");
        let second = limiter.memory_growing(0, 50, None).unwrap_err();
        assert!(second.downcast_ref::<MemoryCapReached>().is_some());
        assert!(limiter.memory_growing(0, 40, None).unwrap(), "60 + 40 fits");
        assert!(limiter.memory_growing(60, 61, None).is_err(), "one more byte does not");
    }

    #[test]
    fn a_memorys_own_maximum_is_a_plain_refusal() {
        let mut limiter = StrategyLimiter::new(100);
        assert!(!limiter.memory_growing(0, 50, Some(10)).unwrap());
        assert!(limiter.memory_growing(0, 100, None).unwrap(), "the refusal held nothing");
    }
}
