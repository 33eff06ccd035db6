//! Why a running motion should not go on now: frozen (a pause, a `suspend`: it goes on later) or killed (an
//! abort: it ends). A program has one; each motion of it has its own, under the program's, so that
//! pausing the program freezes whatever it moves.

use super::supervisor::Verdict;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use tokio::sync::watch;

#[derive(Debug)]
pub(super) struct Brakes {
    frozen: AtomicBool,
    killed: AtomicBool,
    /// The brakes of what this motion belongs to (a program's motion: the program's).
    outer: Option<Arc<Brakes>>,
    /// Told at every freeze, thaw and kill, here or outside (shared with the outer brakes), so that a line
    /// brakes in the instant that killed it instead of at its next tick, and a frozen one goes on at once.
    changes: Arc<watch::Sender<()>>,
}

impl Default for Brakes {
    fn default() -> Self {
        Self {
            frozen: AtomicBool::new(false),
            killed: AtomicBool::new(false),
            outer: None,
            changes: Arc::new(watch::Sender::new(())),
        }
    }
}

impl Brakes {
    /// Brakes under `outer`'s: frozen or killed whenever those are, too.
    pub fn under(outer: Arc<Brakes>) -> Self {
        Self {
            changes: outer.changes.clone(),
            outer: Some(outer),
            ..Self::default()
        }
    }

    pub fn freeze(&self, frozen: bool) {
        self.frozen.store(frozen, Ordering::SeqCst);
        self.changes.send_replace(());
    }

    pub fn kill(&self) {
        self.killed.store(true, Ordering::SeqCst);
        self.changes.send_replace(());
    }

    /// Resolves at the next freeze, thaw or kill after this call (of these brakes or the outer ones).
    pub fn changes(&self) -> watch::Receiver<()> {
        self.changes.subscribe()
    }

    pub fn frozen(&self) -> bool {
        self.frozen.load(Ordering::SeqCst) || self.outer.as_ref().is_some_and(|outer| outer.frozen())
    }

    pub fn killed(&self) -> bool {
        self.killed.load(Ordering::SeqCst) || self.outer.as_ref().is_some_and(|outer| outer.killed())
    }

    /// What a streaming line asks at every tick.
    pub fn verdict(&self) -> Verdict {
        if self.frozen() || self.killed() {
            Verdict::Brake
        } else {
            Verdict::Go
        }
    }

    /// Waits while frozen: true when the motion may go on, false once killed or at the emergency stop.
    pub async fn until_free(&self, stops: &mut watch::Receiver<u64>) -> bool {
        // Subscribed before looking, so a thaw between the look and the wait is not missed.
        let mut changes = self.changes();
        loop {
            if self.killed() {
                return false;
            }
            if !self.frozen() {
                return true;
            }
            tokio::select! {
                biased;
                _ = stops.changed() => return false,
                _ = changes.changed() => {}
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn a_motion_under_a_paused_program_brakes_and_goes_on_when_the_program_resumes() {
        let program = Arc::new(Brakes::default());
        let motion = Brakes::under(program.clone());
        assert!(matches!(motion.verdict(), Verdict::Go));
        program.freeze(true);
        assert!(motion.frozen() && matches!(motion.verdict(), Verdict::Brake));
        program.freeze(false);
        assert!(matches!(motion.verdict(), Verdict::Go));
        // Its own freeze (a `suspend`) holds whatever the program does.
        motion.freeze(true);
        assert!(!program.frozen() && motion.frozen());
        program.kill();
        assert!(motion.killed() && !Brakes::under(Arc::new(Brakes::default())).killed());
    }

    #[tokio::test]
    async fn until_free_returns_at_a_thaw_a_kill_or_the_emergency_stop() {
        let (stop, mut stops) = watch::channel(0u64);
        let brakes = Arc::new(Brakes::default());
        assert!(brakes.until_free(&mut stops).await, "not frozen: goes on at once");
        brakes.freeze(true);
        let thaw = {
            let brakes = brakes.clone();
            tokio::spawn(async move {
                tokio::time::sleep(Duration::from_millis(30)).await;
                brakes.freeze(false);
            })
        };
        assert!(brakes.until_free(&mut stops).await, "thawed");
        thaw.await.unwrap();
        brakes.freeze(true);
        stop.send_modify(|generation| *generation += 1);
        assert!(!brakes.until_free(&mut stops).await, "the emergency stop ends the wait");
        brakes.kill();
        assert!(!brakes.until_free(&mut stops).await, "killed");
    }

    #[tokio::test]
    async fn a_streaming_line_hears_its_programs_abort_at_once_not_at_its_next_tick() {
        let program = Arc::new(Brakes::default());
        let motion = Brakes::under(program.clone());
        let mut changes = motion.changes();
        assert!(
            tokio::time::timeout(Duration::from_millis(20), changes.changed())
                .await
                .is_err(),
            "nothing happened yet"
        );
        let abort = {
            let program = program.clone();
            tokio::spawn(async move {
                tokio::time::sleep(Duration::from_millis(10)).await;
                program.kill();
            })
        };
        // The program's kill reaches the receiver its motion's line waits on.
        tokio::time::timeout(Duration::from_secs(1), changes.changed())
            .await
            .expect("the abort wakes the line")
            .expect("the brakes live");
        assert!(matches!(motion.verdict(), Verdict::Brake));
        abort.await.unwrap();
    }
}
