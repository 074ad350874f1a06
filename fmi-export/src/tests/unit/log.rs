//! Unit tests of `log.rs`, kept out of the production file; a child module of it
//! (`#[path]`), so they reach its private items.

use super::*;

/// Keeps the last line it was given.
#[derive(Default)]
struct Last(std::cell::RefCell<Vec<u8>>);

impl LogSink for Last {
    fn emit(&self, _: &CStr, _: Status, _: &CStr, message: &CStr) {
        *self.0.borrow_mut() = message.to_bytes_with_nul().to_vec();
    }
}

/// The line the logger of a clone (the instance's) hands its callback for `args`.
fn line(args: fmt::Arguments<'_>) -> Vec<u8> {
    let last = Rc::new(Last::default());
    let log = Logger::new("x", Some(last.clone()), true).clone();
    log.emit(Status::Ok, LogCategory::Events, args);
    let bytes = last.0.borrow().clone();
    bytes
}

#[test]
fn a_line_is_the_lossless_c_string_of_its_text_at_any_length() {
    for len in [0, 1, 510, 511, 512, 513, 5000] {
        for text in ["m".repeat(len), format!("a\0{}\0", "b".repeat(len))] {
            let expected = lossless_cstring(&text);
            assert_eq!(
                line(format_args!("{text}")),
                expected.as_bytes_with_nul(),
                "{len}"
            );
            // Pieces that cross the reserved length one at a time.
            assert_eq!(
                line(format_args!(
                    "{}{}{}",
                    &text[..text.len() / 2],
                    "",
                    &text[text.len() / 2..]
                )),
                expected.as_bytes_with_nul(),
                "{len}, in pieces"
            );
        }
    }
}

#[test]
fn a_category_s_flag_is_at_its_place_in_the_list() {
    for (i, c) in LogCategory::ALL.into_iter().enumerate() {
        assert_eq!(c as usize, i, "{}", c.name());
    }
    let mut log = Logger::new("x", None, false);
    log.set_debug_logging(true, &["logStatusWarning"]).unwrap();
    assert!(log.is_enabled(LogCategory::StatusWarning));
    assert!(!log.is_enabled(LogCategory::Events));
    assert!(!log.is_enabled(LogCategory::All));
}

/// Keeps every line, and logs one line of its own through `logger` from inside its first.
#[derive(Default)]
struct Reentrant {
    logger: std::cell::RefCell<std::rc::Weak<Logger>>,
    lines: std::cell::RefCell<Vec<Vec<u8>>>,
}

impl LogSink for Reentrant {
    fn emit(&self, _: &CStr, _: Status, _: &CStr, message: &CStr) {
        self.lines.borrow_mut().push(message.to_bytes().to_vec());
        let first = self.lines.borrow().len() == 1;
        if let Some(log) = self.logger.borrow().upgrade().filter(|_| first) {
            log.emit(Status::Ok, LogCategory::Events, format_args!("inner"));
        }
    }
}

#[test]
fn a_callback_that_logs_again_gets_both_lines_whole() {
    let sink = Rc::new(Reentrant::default());
    let log = Rc::new(Logger::new("x", Some(sink.clone()), true));
    *sink.logger.borrow_mut() = Rc::downgrade(&log);
    log.emit(Status::Ok, LogCategory::Events, format_args!("outer {}", 1));
    assert_eq!(
        *sink.lines.borrow(),
        [b"outer 1".to_vec(), b"inner".to_vec()]
    );
}
