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
