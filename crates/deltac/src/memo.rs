//! A thread-safe memo: each key's value is computed once, by the first caller; callers of
//! the same key wait for it instead of computing it again. Failures are not stored (the
//! next caller tries again), so errors need not be cloneable. A memo holds at most its
//! bound of keys: the key that would pass it empties the memo first (a value being computed
//! is still handed to its waiting callers), so a long session's memory stays bounded.

use std::collections::HashMap;
use std::hash::Hash;
use std::sync::{Arc, Mutex, PoisonError};

/// Values by key, each behind its own lock.
#[derive(Debug)]
pub(crate) struct Memo<K, V> {
    cells: Mutex<HashMap<K, Arc<Mutex<Option<V>>>>>,
    bound: usize,
}

impl<K, V> Default for Memo<K, V> {
    fn default() -> Self {
        Memo::bounded(usize::MAX)
    }
}

impl<K, V> Memo<K, V> {
    /// An empty memo of at most `bound` keys (at least one).
    pub(crate) fn bounded(bound: usize) -> Self {
        Memo {
            cells: Mutex::new(HashMap::new()),
            bound: bound.max(1),
        }
    }

    /// Forgets every value.
    pub(crate) fn clear(&self) {
        self.cells
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .clear();
    }
}

impl<K: Hash + Eq, V: Clone> Memo<K, V> {
    /// The value of `key`, computed by `make` if no earlier call stored it.
    pub(crate) fn get_or_try<E>(
        &self,
        key: K,
        make: impl FnOnce() -> Result<V, E>,
    ) -> Result<V, E> {
        let cell = {
            let mut cells = self.cells.lock().unwrap_or_else(PoisonError::into_inner);
            if cells.len() >= self.bound && !cells.contains_key(&key) {
                cells.clear();
            }
            Arc::clone(cells.entry(key).or_default())
        };
        let mut slot = cell.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(v) = slot.as_ref() {
            return Ok(v.clone());
        }
        let v = make()?;
        *slot = Some(v.clone());
        Ok(v)
    }

    /// How many keys hold a value.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        let cells = self.cells.lock().unwrap_or_else(PoisonError::into_inner);
        cells
            .values()
            .filter(|c| c.lock().map(|s| s.is_some()).unwrap_or(false))
            .count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn each_key_is_computed_once_across_threads_and_failures_are_retried() {
        let memo: Memo<u32, u32> = Memo::default();
        let calls = AtomicUsize::new(0);
        std::thread::scope(|s| {
            for _ in 0..8 {
                s.spawn(|| {
                    for k in 0..16u32 {
                        let v = memo
                            .get_or_try(k, || {
                                calls.fetch_add(1, Ordering::SeqCst);
                                Ok::<_, ()>(k * k)
                            })
                            .unwrap();
                        assert_eq!(v, k * k);
                    }
                });
            }
        });
        assert_eq!(calls.load(Ordering::SeqCst), 16);
        assert_eq!(memo.len(), 16);
        assert_eq!(memo.get_or_try(99, || Err::<u32, _>("no")), Err("no"));
        assert_eq!(memo.get_or_try(99, || Ok::<_, &str>(1)), Ok(1));
        memo.clear();
        assert_eq!(memo.len(), 0);
    }

    #[test]
    fn a_bounded_memo_never_holds_more_than_its_bound() {
        let memo: Memo<u32, u32> = Memo::bounded(3);
        let calls = AtomicUsize::new(0);
        for k in (0..10u32).chain(0..10) {
            let v = memo.get_or_try(k, || {
                calls.fetch_add(1, Ordering::SeqCst);
                Ok::<_, ()>(k + 1)
            });
            assert_eq!(v, Ok(k + 1));
            assert!(memo.len() <= 3, "{} keys after key {k}", memo.len());
        }
        // Every key came back after it was emptied out: computed again, the same value.
        assert_eq!(calls.load(Ordering::SeqCst), 20);
        // A key still held is not computed again.
        assert_eq!(memo.get_or_try(9, || Err::<u32, _>(())), Ok(10));
    }
}
