//! Cancellation of long computations: a flag the caller may raise (Ctrl-C in Python)
//! while the core works, polled between CA steps, wave batches, plans and control
//! periods, so a cancelled call ends promptly.
//!
//! The flag of the current computation is kept per thread: [`Token::scope`] makes a
//! token current on the calling thread for a closure, and code that spreads work over
//! threads hands the current token on ([`current`]).

use crate::error::Error;
use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

thread_local! {
    static CURRENT: RefCell<Option<Token>> = const { RefCell::new(None) };
}

/// A cancellation flag shared by the threads of one computation.
#[derive(Clone, Debug, Default)]
pub struct Token(Arc<AtomicBool>);

impl Token {
    /// A token not yet cancelled.
    pub fn new() -> Token {
        Token::default()
    }

    /// Asks the computation to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether the computation was asked to stop.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    /// Runs `work` with this token current on this thread (the previous one restored
    /// after).
    pub fn scope<R>(&self, work: impl FnOnce() -> R) -> R {
        let previous = CURRENT.with(|current| current.replace(Some(self.clone())));
        let result = work();
        CURRENT.with(|current| *current.borrow_mut() = previous);
        result
    }
}

/// The token current on this thread, to hand on to worker threads.
pub fn current() -> Option<Token> {
    CURRENT.with(|current| current.borrow().clone())
}

/// Whether the current computation was asked to stop (false outside any scope).
#[inline]
pub fn requested() -> bool {
    CURRENT.with(|current| current.borrow().as_ref().is_some_and(Token::is_cancelled))
}

/// `Err(Error::Cancelled)` once the current computation was asked to stop.
///
/// # Errors
/// [`Error::Cancelled`].
#[inline]
pub fn check() -> Result<(), Error> {
    if requested() {
        Err(Error::Cancelled)
    } else {
        Ok(())
    }
}

/// Runs `work` with `token` current when there is one.
pub fn within<R>(token: Option<&Token>, work: impl FnOnce() -> R) -> R {
    match token {
        Some(token) => token.scope(work),
        None => work(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cancelled_scope_reports_it_and_the_outside_does_not() {
        let token = Token::new();
        assert!(!requested());
        token.scope(|| {
            assert!(check().is_ok());
            token.cancel();
            assert_eq!(check(), Err(Error::Cancelled));
            let handed = current();
            std::thread::scope(|threads| {
                threads.spawn(|| within(handed.as_ref(), || assert!(requested())));
            });
        });
        assert!(!requested());
    }
}
