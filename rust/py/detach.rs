//! Running the core with the GIL released, and stopping it on Ctrl-C.
//!
//! Python handles a signal only on its main thread, between bytecodes: a long call
//! into the core would hold Ctrl-C until it returned. So a long call runs on a worker
//! thread under a [`Token`], while the calling thread waits with the GIL released and
//! looks at Python's signals every [`POLL`]; when a handler raises (KeyboardInterrupt),
//! the token is cancelled, the core stops at its next check, and the call raises.

use crate::cancel::Token;
use crate::error::Error;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

/// How often a waiting call looks at Python's signals.
const POLL: Duration = Duration::from_millis(50);

/// Maps of at least this many cells are planned on a worker thread (smaller ones end
/// within milliseconds, and a thread would cost them more than it saves).
pub const LONG_FROM_CELLS: usize = 1 << 20;

/// Runs `work` with the GIL released: on this thread when `long` is false, else on a
/// worker thread that Ctrl-C cancels.
///
/// # Errors
/// The work's error, or the exception a signal handler raised.
pub fn detach<T: Send>(
    py: Python<'_>,
    long: bool,
    work: impl FnOnce() -> Result<T, Error> + Send,
) -> PyResult<T> {
    if !long {
        return Ok(py.detach(work)?);
    }
    let token = Token::new();
    let (sender, receiver) = mpsc::channel();
    std::thread::scope(|threads| {
        threads.spawn(|| {
            // The receiver is gone only when the call already returned.
            let _ = sender.send(token.scope(work));
        });
        let mut receiver = receiver;
        loop {
            let (received, back) = py.detach(move || (receiver.recv_timeout(POLL), receiver));
            receiver = back;
            match received {
                Ok(result) => return result.map_err(PyErr::from),
                Err(RecvTimeoutError::Timeout) => {
                    if let Err(signal) = py.check_signals() {
                        token.cancel();
                        // The core stops at its next check; its result is dropped.
                        let _ = py.detach(move || receiver.recv());
                        return Err(signal);
                    }
                }
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(PyRuntimeError::new_err(
                        "the core's worker thread ended without a result",
                    ))
                }
            }
        }
    })
}
