//! A background thread that computes only the newest request.
//!
//! A topic whose meshes take a while to build hands each request to a
//! [`LatestWorker`]: one long-lived thread per worker, so a user dragging a
//! slider through twelve budgets starts one build, not twelve. Requests that
//! a newer one replaced before the thread reached them are skipped, a build
//! that a newer request (or [`LatestWorker::cancel`]) overtakes is told so
//! through its `cancelled` callback and should stop at its next check, and
//! its result, if any, is thrown away.
//!
//! In the browser there are no threads: the same interface builds the newest
//! request on the UI thread when it is polled (one frame), so the topics run
//! unchanged there.

#[cfg(target_arch = "wasm32")]
pub use single_thread::LatestWorker;
#[cfg(not(target_arch = "wasm32"))]
pub use threaded::LatestWorker;

#[cfg(not(target_arch = "wasm32"))]
mod threaded {
    use std::sync::Arc;
    use std::sync::atomic::{AtomicU64, Ordering};
    use std::sync::mpsc;

    /// One request: its number, what to build, and whom to wake when done.
    struct Request<Req> {
        id: u64,
        what: Req,
        repaint: Option<egui::Context>,
    }

    /// See the module documentation.
    pub struct LatestWorker<Req, Res> {
        requests: mpsc::Sender<Request<Req>>,
        results: mpsc::Receiver<(u64, Res)>,
        /// The number of the newest request; a build whose number differs is
        /// cancelled.
        latest: Arc<AtomicU64>,
        /// The request whose result is still awaited.
        pending: Option<u64>,
        /// How many builds the thread has started (skipped requests not counted).
        started: Arc<AtomicU64>,
    }

    impl<Req: Send + 'static, Res: Send + 'static> LatestWorker<Req, Res> {
        /// Starts the thread. `work` builds a request; it should call
        /// `cancelled()` between its stages and return early when it says true
        /// (whatever it returns then is dropped).
        pub fn new(
            name: &str,
            work: impl Fn(Req, &dyn Fn() -> bool) -> Res + Send + 'static,
        ) -> Self {
            let (requests, inbox) = mpsc::channel::<Request<Req>>();
            let (outbox, results) = mpsc::channel();
            let latest = Arc::new(AtomicU64::new(0));
            let started = Arc::new(AtomicU64::new(0));
            let (thread_latest, thread_started) = (Arc::clone(&latest), Arc::clone(&started));
            // If the thread cannot be started, the closure and its receiver are
            // dropped and `submit` reports it.
            let _spawned = std::thread::Builder::new()
                .name(name.to_owned())
                .spawn(move || {
                    // Ends when the worker (its sender) is dropped.
                    while let Ok(mut next) = inbox.recv() {
                        // Only the newest of what has queued up is worth building.
                        while let Ok(newer) = inbox.try_recv() {
                            next = newer;
                        }
                        let id = next.id;
                        let cancelled = || thread_latest.load(Ordering::Acquire) != id;
                        if cancelled() {
                            continue;
                        }
                        thread_started.fetch_add(1, Ordering::Relaxed);
                        let result = work(next.what, &cancelled);
                        if cancelled() {
                            continue;
                        }
                        if outbox.send((id, result)).is_err() {
                            break;
                        }
                        if let Some(ctx) = next.repaint {
                            ctx.request_repaint();
                        }
                    }
                });
            Self {
                requests,
                results,
                latest,
                pending: None,
                started,
            }
        }

        /// Asks for `request` to be built, replacing (and cancelling) any request
        /// still in progress. `repaint` is woken when the result is ready.
        ///
        /// # Errors
        /// When the thread could not be started or has stopped (the system
        /// refused a thread, or a build panicked); nothing is pending then.
        pub fn submit(
            &mut self,
            request: Req,
            repaint: Option<&egui::Context>,
        ) -> Result<(), String> {
            let id = self.latest.fetch_add(1, Ordering::AcqRel) + 1;
            let sent = self.requests.send(Request {
                id,
                what: request,
                repaint: repaint.cloned(),
            });
            if sent.is_err() {
                self.pending = None;
                return Err("the background thread that builds meshes is not running".to_owned());
            }
            self.pending = Some(id);
            Ok(())
        }

        /// The result of the newest request, once it is ready (results of
        /// replaced requests are discarded), or an error when the thread stopped
        /// before answering (a build panicked).
        pub fn poll(&mut self) -> Option<Result<Res, String>> {
            let pending = self.pending?;
            loop {
                match self.results.try_recv() {
                    Ok((id, result)) if id == pending => {
                        self.pending = None;
                        return Some(Ok(result));
                    }
                    Ok(_) => {}
                    Err(mpsc::TryRecvError::Empty) => return None,
                    Err(mpsc::TryRecvError::Disconnected) => {
                        self.pending = None;
                        return Some(Err(
                            "the background thread that builds meshes stopped unexpectedly"
                                .to_owned(),
                        ));
                    }
                }
            }
        }

        /// Stops the build in progress (at its next check) and forgets it.
        pub fn cancel(&mut self) {
            if self.pending.take().is_some() {
                self.latest.fetch_add(1, Ordering::AcqRel);
            }
        }

        /// True while a result is awaited.
        pub fn is_busy(&self) -> bool {
            self.pending.is_some()
        }

        /// How many builds the thread has started so far; requests replaced
        /// before it reached them are not counted.
        pub fn builds_started(&self) -> u64 {
            self.started.load(Ordering::Relaxed)
        }
    }

    impl<Req, Res> Drop for LatestWorker<Req, Res> {
        fn drop(&mut self) {
            // Whatever runs now is told to stop; the thread ends with the channel.
            self.latest.fetch_add(1, Ordering::AcqRel);
        }
    }
}

#[cfg(target_arch = "wasm32")]
mod single_thread {
    /// What builds a request, told (never, here) when to stop.
    type Work<Req, Res> = dyn Fn(Req, &dyn Fn() -> bool) -> Res;

    /// See the module documentation: the browser's single-threaded worker.
    pub struct LatestWorker<Req, Res> {
        work: Box<Work<Req, Res>>,
        /// The newest request, built at the next poll.
        pending: Option<Req>,
        started: u64,
    }

    impl<Req: 'static, Res: 'static> LatestWorker<Req, Res> {
        pub fn new(_name: &str, work: impl Fn(Req, &dyn Fn() -> bool) -> Res + 'static) -> Self {
            Self {
                work: Box::new(work),
                pending: None,
                started: 0,
            }
        }

        /// Keeps `request` for the next poll, replacing any not yet built.
        ///
        /// # Errors
        /// Never in the browser; the signature is the threaded worker's.
        pub fn submit(
            &mut self,
            request: Req,
            repaint: Option<&egui::Context>,
        ) -> Result<(), String> {
            self.pending = Some(request);
            if let Some(ctx) = repaint {
                ctx.request_repaint();
            }
            Ok(())
        }

        /// Builds the newest request now and returns its result.
        pub fn poll(&mut self) -> Option<Result<Res, String>> {
            let request = self.pending.take()?;
            self.started += 1;
            Some(Ok((self.work)(request, &|| false)))
        }

        pub fn cancel(&mut self) {
            self.pending = None;
        }

        pub fn is_busy(&self) -> bool {
            self.pending.is_some()
        }

        pub fn builds_started(&self) -> u64 {
            self.started
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::{Duration, Instant};

    use super::*;

    /// Polls until the worker answers (the test fails after 30 s rather than hang).
    fn wait<Req: Send + 'static, Res: Send + 'static>(w: &mut LatestWorker<Req, Res>) -> Res {
        let start = Instant::now();
        loop {
            if let Some(result) = w.poll() {
                return result.expect("the thread runs");
            }
            assert!(start.elapsed() < Duration::from_secs(30), "no answer");
            std::thread::sleep(Duration::from_millis(1));
        }
    }

    #[test]
    fn only_the_newest_of_queued_requests_is_built() {
        // The first build waits until released, so the next ten queue up.
        let release = Arc::new(AtomicBool::new(false));
        let gate = Arc::clone(&release);
        let mut worker = LatestWorker::new("test", move |n: u32, cancelled| {
            while n == 0 && !gate.load(Ordering::Acquire) && !cancelled() {
                std::thread::sleep(Duration::from_millis(1));
            }
            n * 10
        });
        worker.submit(0, None).expect("running");
        while worker.builds_started() == 0 {
            std::thread::sleep(Duration::from_millis(1));
        }
        for n in 1..=10 {
            worker.submit(n, None).expect("running");
        }
        release.store(true, Ordering::Release);
        assert_eq!(wait(&mut worker), 100);
        assert!(!worker.is_busy());
        // The first build and the newest, none of the nine in between.
        assert_eq!(worker.builds_started(), 2);
    }

    #[test]
    fn a_cancelled_build_is_told_and_its_result_dropped() {
        let (told, saw) = (
            Arc::new(AtomicBool::new(false)),
            Arc::new(AtomicBool::new(false)),
        );
        let (t, s) = (Arc::clone(&told), Arc::clone(&saw));
        let mut worker = LatestWorker::new("test", move |n: u32, cancelled| {
            if n == 1 {
                s.store(true, Ordering::Release);
                while !cancelled() {
                    std::thread::sleep(Duration::from_millis(1));
                }
                t.store(true, Ordering::Release);
            }
            n
        });
        worker.submit(1, None).expect("running");
        while !saw.load(Ordering::Acquire) {
            std::thread::sleep(Duration::from_millis(1));
        }
        worker.cancel();
        assert!(!worker.is_busy());
        let start = Instant::now();
        while !told.load(Ordering::Acquire) {
            assert!(start.elapsed() < Duration::from_secs(30), "never told");
            std::thread::sleep(Duration::from_millis(1));
        }
        // The worker still serves new requests.
        worker.submit(2, None).expect("running");
        assert_eq!(wait(&mut worker), 2);
    }
}
