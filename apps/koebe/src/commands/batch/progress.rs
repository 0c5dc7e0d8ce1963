//! What `koebe batch` shows while it runs: on a terminal an `indicatif` bar (jobs done of all,
//! failed, running, ETA) with a line for every failure printed above it; otherwise one plain log
//! line per finished job (`[K/N] ok 0.42 s disk face.obj (ETA 12 s)`), as a scheduler's log file
//! wants them.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use koebe_batch::{Event, Row, Status};
use std::collections::HashSet;
use std::io::Write;
use std::time::Instant;

/// The bar's layout: elapsed time, the bar, jobs done of all, the message (failed and running
/// counts, [`Display::message`]) and the estimated time left.
const BAR_TEMPLATE: &str = "[{elapsed_precise}] {wide_bar} {pos}/{len} done, {msg}, ETA {eta}";

/// Where the progress goes.
enum Sink {
    /// A progress bar (drawn where its target says), made when the number of jobs is known.
    Bar {
        target: Option<ProgressDrawTarget>,
        bar: Option<ProgressBar>,
    },
    /// Plain lines.
    Lines(Box<dyn Write>),
}

/// The progress of a run.
pub(super) struct Display {
    sink: Sink,
    jobs: usize,
    finished: usize,
    failed: usize,
    running: HashSet<usize>,
    start: Instant,
}

impl Display {
    /// A bar on standard error when it is a terminal, plain lines on it otherwise.
    pub(super) fn on_stderr() -> Self {
        use std::io::IsTerminal;
        if std::io::stderr().is_terminal() {
            Self::bar(ProgressDrawTarget::stderr())
        } else {
            Self::lines(Box::new(std::io::stderr()))
        }
    }

    /// A progress bar drawn to `target`.
    pub(super) fn bar(target: ProgressDrawTarget) -> Self {
        Self::with(Sink::Bar {
            target: Some(target),
            bar: None,
        })
    }

    /// Plain lines written to `out`.
    pub(super) fn lines(out: Box<dyn Write>) -> Self {
        Self::with(Sink::Lines(out))
    }

    fn with(sink: Sink) -> Self {
        Display {
            sink,
            jobs: 0,
            finished: 0,
            failed: 0,
            running: HashSet::new(),
            start: Instant::now(),
        }
    }

    /// Takes in one event of the run.
    pub(super) fn show(&mut self, event: Event<'_>) {
        match event {
            Event::Planned { jobs } => self.planned(jobs),
            Event::Started { entry } => self.started(entry.position),
            Event::Progress { .. } => {}
            Event::Finished { row } => self.finished(row),
        }
    }

    /// The run has `jobs` jobs.
    fn planned(&mut self, jobs: usize) {
        self.jobs = jobs;
        match &mut self.sink {
            Sink::Bar { target, bar } => {
                let made = ProgressBar::with_draw_target(
                    Some(jobs as u64),
                    target.take().unwrap_or_else(ProgressDrawTarget::stderr),
                );
                if let Ok(style) = ProgressStyle::with_template(BAR_TEMPLATE) {
                    made.set_style(style);
                }
                *bar = Some(made);
            }
            Sink::Lines(out) => {
                let _ = writeln!(out, "koebe batch: {jobs} jobs");
            }
        }
        self.update();
    }

    /// The job at `position` in the manifest started.
    fn started(&mut self, position: usize) {
        self.running.insert(position);
        self.update();
    }

    /// A job ended (or was skipped).
    fn finished(&mut self, row: &Row) {
        self.running.remove(&row.position);
        self.finished += 1;
        if row.status == Status::Failed {
            self.failed += 1;
        }
        let line = finished_line(row);
        match &mut self.sink {
            Sink::Bar { bar: Some(bar), .. } => {
                if row.status == Status::Failed {
                    bar.println(line);
                }
                bar.inc(1);
            }
            Sink::Bar { bar: None, .. } => {}
            Sink::Lines(out) => {
                let elapsed = self.start.elapsed().as_secs_f64();
                let left = self.jobs.saturating_sub(self.finished);
                let eta = elapsed / self.finished as f64 * left as f64;
                let _ = writeln!(
                    out,
                    "[{}/{}] {line} (ETA {eta:.0} s)",
                    self.finished, self.jobs
                );
            }
        }
        self.update();
    }

    /// The bar's message: how many jobs failed and how many are running.
    fn message(&self) -> String {
        format!("{} failed, {} running", self.failed, self.running.len())
    }

    fn update(&self) {
        if let Sink::Bar { bar: Some(bar), .. } = &self.sink {
            bar.set_message(self.message());
        }
    }

    /// Ends the bar (drawn complete) or flushes the lines.
    pub(super) fn finish(&mut self) {
        match &mut self.sink {
            Sink::Bar { bar: Some(bar), .. } => bar.finish(),
            Sink::Bar { bar: None, .. } => {}
            Sink::Lines(out) => {
                let _ = out.flush();
            }
        }
    }
}

/// One line for a finished job: status, seconds, command and input, and the error if it failed.
fn finished_line(row: &Row) -> String {
    let status = match row.status {
        Status::Ok => "ok",
        Status::Failed => "FAILED",
        Status::Skipped => "skipped",
    };
    let mut line = format!(
        "{status} {:.2} s {} {}",
        row.seconds, row.command, row.input
    );
    if let Some(error) = &row.error {
        line.push_str(": ");
        line.push_str(error);
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;
    use indicatif::TermLike;
    use serde_json::Value;
    use std::sync::{Arc, Mutex};

    fn row(position: usize, status: Status, error: Option<&str>) -> Row {
        Row {
            input: format!("m{position}.obj"),
            command: "disk".to_string(),
            status,
            seconds: 0.25,
            error: error.map(str::to_string),
            outputs: Default::default(),
            report: Value::Null,
            position,
            id: format!("{position:016x}"),
        }
    }

    /// A terminal that keeps every line written to it.
    #[derive(Debug, Clone, Default)]
    struct Recorder(Arc<Mutex<Vec<String>>>);

    impl TermLike for Recorder {
        fn width(&self) -> u16 {
            100
        }
        fn move_cursor_up(&self, _: usize) -> std::io::Result<()> {
            Ok(())
        }
        fn move_cursor_down(&self, _: usize) -> std::io::Result<()> {
            Ok(())
        }
        fn move_cursor_right(&self, _: usize) -> std::io::Result<()> {
            Ok(())
        }
        fn move_cursor_left(&self, _: usize) -> std::io::Result<()> {
            Ok(())
        }
        fn write_line(&self, s: &str) -> std::io::Result<()> {
            self.0.lock().unwrap().push(s.to_string());
            Ok(())
        }
        fn write_str(&self, s: &str) -> std::io::Result<()> {
            self.write_line(s)
        }
        fn clear_line(&self) -> std::io::Result<()> {
            Ok(())
        }
        fn flush(&self) -> std::io::Result<()> {
            Ok(())
        }
    }

    /// Plain lines into a shared buffer.
    #[derive(Clone, Default)]
    struct Buffer(Arc<Mutex<Vec<u8>>>);

    impl Write for Buffer {
        fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
            self.0.lock().unwrap().extend_from_slice(bytes);
            Ok(bytes.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn the_bar_counts_done_failed_and_running_jobs_with_an_eta() {
        let term = Recorder::default();
        let mut display = Display::bar(ProgressDrawTarget::term_like(Box::new(term.clone())));
        display.planned(3);
        display.started(0);
        display.started(1);
        let bar = |d: &Display| match &d.sink {
            Sink::Bar { bar: Some(bar), .. } => bar.clone(),
            _ => panic!("no bar"),
        };
        assert_eq!(bar(&display).message(), "0 failed, 2 running");
        display.finished(&row(1, Status::Failed, Some("not a disk")));
        assert_eq!(bar(&display).position(), 1);
        assert_eq!(bar(&display).length(), Some(3));
        assert_eq!(bar(&display).message(), "1 failed, 1 running");
        display.started(2);
        display.finished(&row(0, Status::Ok, None));
        display.finished(&row(2, Status::Skipped, None));
        assert_eq!(bar(&display).message(), "1 failed, 0 running");
        display.finish();
        let written = term.0.lock().unwrap().clone();
        // The failure is printed above the bar with its message; the last bar drawn is complete.
        assert!(
            written
                .iter()
                .any(|l| l == "FAILED 0.25 s disk m1.obj: not a disk"),
            "{written:?}"
        );
        let last = written.iter().rev().find(|l| l.contains("done")).unwrap();
        assert!(
            last.contains("3/3 done, 1 failed, 0 running, ETA 0s"),
            "{last}"
        );
        assert!(last.starts_with("[00:00:0"), "{last}");
    }

    #[test]
    fn without_a_terminal_every_finished_job_is_one_plain_line() {
        let buffer = Buffer::default();
        let mut display = Display::lines(Box::new(buffer.clone()));
        display.planned(2);
        display.started(0);
        display.started(1);
        display.finished(&row(1, Status::Failed, Some("genus 1")));
        display.finished(&row(0, Status::Ok, None));
        display.finish();
        let text = String::from_utf8(buffer.0.lock().unwrap().clone()).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3, "{text}");
        assert_eq!(lines[0], "koebe batch: 2 jobs");
        assert!(
            lines[1].starts_with("[1/2] FAILED 0.25 s disk m1.obj: genus 1 (ETA "),
            "{}",
            lines[1]
        );
        assert_eq!(lines[2], "[2/2] ok 0.25 s disk m0.obj (ETA 0 s)");
        // No control characters: a log file reads cleanly.
        assert!(!text.contains('\u{1b}') && !text.contains('\r'));
    }
}
