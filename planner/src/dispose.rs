//! Freeing large values off the caller's thread.
//!
//! A ground task of a million actions, or one whose compiled constraints
//! copied megabytes of formulas into every action, takes a second or more to
//! free. When a limit has stopped the run, that second is an overrun of the
//! limit; so the pipeline hands such values to a short-lived thread and
//! returns at once. In a process that exits right after, the thread dies
//! with it (the operating system reclaims the memory wholesale).

/// Drops `value` on a new thread (in place if no thread can be started).
pub fn in_background<T: Send + 'static>(value: T) {
    // On failure `spawn` drops the closure, and `value` with it, here.
    let _ = std::thread::Builder::new()
        .name("tplan-free".into())
        .spawn(move || drop(value));
}

#[cfg(test)]
mod tests {
    use super::in_background;
    use std::sync::mpsc;

    struct Signals(mpsc::Sender<std::thread::ThreadId>);

    impl Drop for Signals {
        fn drop(&mut self) {
            let _ = self.0.send(std::thread::current().id());
        }
    }

    #[test]
    fn the_value_is_dropped_on_another_thread() {
        let (tx, rx) = mpsc::channel();
        in_background(Signals(tx));
        let dropped_on = rx.recv().expect("the value is dropped");
        assert_ne!(dropped_on, std::thread::current().id());
    }
}
