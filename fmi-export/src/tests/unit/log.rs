//! Unit tests of `log.rs`, kept out of the production file; a child module of it
//! (`#[path]`), so they reach its private items.

use super::*;

fn line(args: fmt::Arguments<'_>) -> Vec<u8> {
    let mut b = LineBuffer::new();
    fmt::Write::write_fmt(&mut b, args).unwrap();
    b.as_c_str().to_bytes_with_nul().to_vec()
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
            // Pieces that cross the stack's end one at a time.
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
