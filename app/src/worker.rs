//! A background build that computes only the newest request.
//!
//! A topic whose meshes take a while to build hands each request to a
//! [`LatestWorker`]. A build is an `async` block that calls
//! [`Checkpoint::pause`] between its stages (a level, the measures) and
//! returns early when that says it was overtaken: a user dragging a slider
//! through twelve budgets starts one build, not twelve, and its result, if
//! any, is thrown away.
//!
//! On the desktop each worker is one long-lived thread that runs a build to
//! its end; `pause` only asks whether a newer request (or
//! [`LatestWorker::cancel`]) came. In the browser there are no threads: the
//! build runs on the page's thread, a slice of each frame, and `pause` is
//! where it gives the frame back, so the page keeps drawing (progress and
//! Cancel included) while a big level is built. Cancelling there drops the
//! build at its pause.

#[cfg(not(target_arch = "wasm32"))]
pub use threaded::{Checkpoint, LatestWorker};

#[cfg(target_arch = "wasm32")]
pub use single_thread::{Checkpoint, LatestWorker};

#[cfg(not(target_arch = "wasm32"))]
mod threaded {
    use std::future::Future;
    use std::sync::atomic::{AtomicU64, Ordering};
    use std::sync::{Arc, Condvar, Mutex, PoisonError, mpsc};

    /// One request: its number, what to build, and whom to wake when done.
    struct Request<Req> {
        id: u64,
        what: Req,
        repaint: Option<egui::Context>,
    }

    /// See the module documentation: a build's view of whether it is still
    /// wanted.
    pub struct Checkpoint {
        latest: Arc<AtomicU64>,
        id: u64,
    }

    impl Checkpoint {
        /// True when a newer request or a cancel overtook this build; it
        /// should stop and return (whatever it returns then is dropped).
        pub fn pause(&self) -> impl Future<Output = bool> + use<> {
            std::future::ready(self.latest.load(Ordering::Acquire) != self.id)
        }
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
        /// While true the thread starts nothing: requests queue up (see
        /// [`LatestWorker::hold`]).
        held: Arc<(Mutex<bool>, Condvar)>,
    }

    impl<Req: Send + 'static, Res: Send + 'static> LatestWorker<Req, Res> {
        /// Starts the thread. `work` makes the build of a request (see the
        /// module documentation); the thread runs it to its end.
        pub fn new<F: Future<Output = Res> + 'static>(
            name: &str,
            work: impl Fn(Req, Checkpoint) -> F + Send + 'static,
        ) -> Self {
            let (requests, inbox) = mpsc::channel::<Request<Req>>();
            let (outbox, results) = mpsc::channel();
            let latest = Arc::new(AtomicU64::new(0));
            let started = Arc::new(AtomicU64::new(0));
            let held = Arc::new((Mutex::new(false), Condvar::new()));
            let (thread_latest, thread_started, thread_held) =
                (Arc::clone(&latest), Arc::clone(&started), Arc::clone(&held));
            // If the thread cannot be started, the closure and its receiver are
            // dropped and `submit` reports it.
            let _spawned = std::thread::Builder::new()
                .name(name.to_owned())
                .spawn(move || {
                    // Ends when the worker (its sender) is dropped.
                    while let Ok(mut next) = inbox.recv() {
                        let (lock, released) = &*thread_held;
                        drop(
                            released
                                .wait_while(
                                    lock.lock().unwrap_or_else(PoisonError::into_inner),
                                    |held| *held,
                                )
                                .unwrap_or_else(PoisonError::into_inner),
                        );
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
                        let checkpoint = Checkpoint {
                            latest: Arc::clone(&thread_latest),
                            id,
                        };
                        let result = pollster::block_on(work(next.what, checkpoint));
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
                held,
            }
        }

        /// Holds the thread before its next build (`true`), so requests
        /// queue up, or lets it go on (`false`), when it builds only the
        /// newest of them. For tests that need a slow build at any speed.
        pub fn hold(&mut self, held: bool) {
            let (lock, released) = &*self.held;
            *lock.lock().unwrap_or_else(PoisonError::into_inner) = held;
            released.notify_all();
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
            let (lock, released) = &*self.held;
            *lock.lock().unwrap_or_else(PoisonError::into_inner) = false;
            released.notify_all();
        }
    }
}

/// The browser's worker (also built for the tests on the desktop, where it
/// runs the same way on the calling thread).
#[cfg(any(target_arch = "wasm32", test))]
mod single_thread {
    use std::future::Future;
    use std::pin::Pin;
    use std::task::{Context, Poll, Waker};

    use web_time::{Duration, Instant};

    /// How much of a frame a build may take before it gives the frame back
    /// (at its next pause): about half a frame at 60 per second.
    pub const SLICE: Duration = Duration::from_millis(8);

    type Build<Res> = Pin<Box<dyn Future<Output = Res>>>;
    type Work<Req, Res> = dyn Fn(Req, Checkpoint) -> Build<Res>;

    /// See the module documentation: where a build gives the frame back.
    pub struct Checkpoint(());

    impl Checkpoint {
        /// Gives the rest of the frame back; the build goes on at the next
        /// frame. Always false here: a cancelled build is dropped at its
        /// pause instead of being told.
        #[cfg_attr(
            not(target_arch = "wasm32"),
            expect(clippy::unused_self, reason = "the threaded checkpoint's signature")
        )]
        pub fn pause(&self) -> impl Future<Output = bool> + use<> {
            YieldOnce(false)
        }
    }

    /// Pending once (the build's slice may end there), then ready.
    struct YieldOnce(bool);

    impl Future for YieldOnce {
        type Output = bool;

        fn poll(mut self: Pin<&mut Self>, _: &mut Context<'_>) -> Poll<bool> {
            if self.0 {
                Poll::Ready(false)
            } else {
                self.0 = true;
                Poll::Pending
            }
        }
    }

    /// See the module documentation: the single-threaded worker.
    pub struct LatestWorker<Req, Res> {
        work: Box<Work<Req, Res>>,
        /// The newest request's build, resumed at each poll.
        pending: Option<Build<Res>>,
        /// The pending build has had a slice already.
        begun: bool,
        /// Woken to go on with the build in the next frame.
        repaint: Option<egui::Context>,
        started: u64,
        /// See [`LatestWorker::hold`]: no slice runs while true.
        held: bool,
    }

    impl<Req: 'static, Res: 'static> LatestWorker<Req, Res> {
        pub fn new<F: Future<Output = Res> + 'static>(
            _name: &str,
            work: impl Fn(Req, Checkpoint) -> F + 'static,
        ) -> Self {
            Self {
                work: Box::new(move |request, checkpoint| Box::pin(work(request, checkpoint))),
                pending: None,
                begun: false,
                repaint: None,
                started: 0,
                held: false,
            }
        }

        /// Holds the build (no slice runs while `true`), as the threaded
        /// worker's `hold`.
        pub fn hold(&mut self, held: bool) {
            self.held = held;
        }

        /// Starts building `request` at the next poll, dropping any build
        /// not finished.
        ///
        /// # Errors
        /// Never here; the signature is the threaded worker's.
        #[cfg_attr(
            not(target_arch = "wasm32"),
            expect(clippy::unnecessary_wraps, reason = "the threaded worker's signature")
        )]
        pub fn submit(
            &mut self,
            request: Req,
            repaint: Option<&egui::Context>,
        ) -> Result<(), String> {
            self.pending = Some((self.work)(request, Checkpoint(())));
            self.begun = false;
            self.repaint = repaint.cloned();
            if let Some(ctx) = repaint {
                ctx.request_repaint();
            }
            Ok(())
        }

        /// Goes on with the build for a slice of this frame; its result
        /// once it is finished.
        pub fn poll(&mut self) -> Option<Result<Res, String>> {
            if self.held {
                return None;
            }
            let build = self.pending.as_mut()?;
            if !self.begun {
                self.begun = true;
                self.started += 1;
            }
            let until = Instant::now() + SLICE;
            let mut context = Context::from_waker(Waker::noop());
            loop {
                if let Poll::Ready(result) = build.as_mut().poll(&mut context) {
                    self.pending = None;
                    return Some(Ok(result));
                }
                if Instant::now() >= until {
                    if let Some(ctx) = &self.repaint {
                        ctx.request_repaint();
                    }
                    return None;
                }
            }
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
        let mut worker = LatestWorker::new("test", move |n: u32, checkpoint| {
            let gate = Arc::clone(&gate);
            async move {
                while n == 0 && !gate.load(Ordering::Acquire) && !checkpoint.pause().await {
                    std::thread::sleep(Duration::from_millis(1));
                }
                n * 10
            }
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
    fn a_held_worker_builds_only_the_newest_once_let_go() {
        let mut worker = LatestWorker::new("test", |n: u32, _checkpoint| async move { n * 10 });
        worker.hold(true);
        for n in 1..=10 {
            worker.submit(n, None).expect("running");
        }
        std::thread::sleep(Duration::from_millis(20));
        assert_eq!(worker.builds_started(), 0);
        worker.hold(false);
        assert_eq!(wait(&mut worker), 100);
        assert_eq!(worker.builds_started(), 1);
    }

    #[test]
    fn a_cancelled_build_is_told_and_its_result_dropped() {
        let (told, saw) = (
            Arc::new(AtomicBool::new(false)),
            Arc::new(AtomicBool::new(false)),
        );
        let (t, s) = (Arc::clone(&told), Arc::clone(&saw));
        let mut worker = LatestWorker::new("test", move |n: u32, checkpoint| {
            let (s, t) = (Arc::clone(&s), Arc::clone(&t));
            async move {
                if n == 1 {
                    s.store(true, Ordering::Release);
                    while !checkpoint.pause().await {
                        std::thread::sleep(Duration::from_millis(1));
                    }
                    t.store(true, Ordering::Release);
                }
                n
            }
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

    /// The browser's worker, run here on the test's thread.
    mod single_thread {
        use std::cell::Cell;
        use std::rc::Rc;
        use std::time::Duration;

        use super::super::single_thread::{LatestWorker, SLICE};

        /// A build of `stages` stages, each longer than a slice, counting
        /// the stages it finished.
        fn staged(done: &Rc<Cell<u32>>) -> LatestWorker<u32, u32> {
            let done = Rc::clone(done);
            LatestWorker::new("test", move |stages: u32, checkpoint| {
                let done = Rc::clone(&done);
                async move {
                    for _ in 0..stages {
                        std::thread::sleep(SLICE + Duration::from_millis(2));
                        done.set(done.get() + 1);
                        if checkpoint.pause().await {
                            return 0;
                        }
                    }
                    stages * 10
                }
            })
        }

        #[test]
        fn a_build_goes_on_one_slice_per_poll_and_then_answers() {
            let done = Rc::new(Cell::new(0));
            let mut worker = staged(&done);
            worker.submit(3, None).expect("always");
            assert_eq!(done.get(), 0, "nothing runs before the first poll");
            for stage in 1..=3 {
                assert!(
                    worker.poll().is_none(),
                    "stage {stage} gives the frame back"
                );
                assert_eq!(done.get(), stage);
                assert!(worker.is_busy());
            }
            assert_eq!(worker.poll().map(|r| r.expect("answers")), Some(30));
            assert!(!worker.is_busy());
            assert!(worker.poll().is_none());
            assert_eq!(worker.builds_started(), 1);
        }

        #[test]
        fn a_held_worker_runs_no_slice_until_let_go() {
            let done = Rc::new(Cell::new(0));
            let mut worker = staged(&done);
            worker.hold(true);
            worker.submit(1, None).expect("always");
            assert!(worker.poll().is_none());
            assert_eq!((done.get(), worker.builds_started()), (0, 0));
            worker.hold(false);
            assert!(worker.poll().is_none());
            assert_eq!(worker.poll().map(|r| r.expect("answers")), Some(10));
            assert_eq!(worker.builds_started(), 1);
        }

        #[test]
        fn a_newer_request_or_a_cancel_drops_the_build_at_its_pause() {
            let done = Rc::new(Cell::new(0));
            let mut worker = staged(&done);
            worker.submit(5, None).expect("always");
            assert!(worker.poll().is_none());
            assert_eq!(done.get(), 1);
            // Replaced: the first build never runs again, the second starts
            // from its beginning.
            worker.submit(1, None).expect("always");
            assert!(worker.poll().is_none());
            assert_eq!(done.get(), 2);
            assert_eq!(worker.poll().map(|r| r.expect("answers")), Some(10));
            assert_eq!(done.get(), 2);
            // Cancelled: nothing more runs and nothing is pending.
            worker.submit(4, None).expect("always");
            assert!(worker.poll().is_none());
            worker.cancel();
            assert!(!worker.is_busy());
            assert!(worker.poll().is_none());
            assert_eq!(done.get(), 3);
            // Requests replaced before their first slice are not counted.
            worker.submit(2, None).expect("always");
            worker.submit(1, None).expect("always");
            assert_eq!(worker.poll().map(|r| r.expect("answers")), None);
            assert_eq!(worker.poll().map(|r| r.expect("answers")), Some(10));
            assert_eq!(worker.builds_started(), 4);
        }
    }
}
