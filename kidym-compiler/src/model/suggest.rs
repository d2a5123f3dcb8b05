//! "Unknown X, did you mean Y": the one place that picks a suggestion among known names.
//!
//! A leaf module (the expression parser, the source helpers and every section's validation
//! use it), so that a suggestion is found the same way everywhere: a different case first
//! (`Rz` → `rz`), then the nearest name by edit distance.

use std::borrow::Cow;

/// Names longer than this get no edit-distance suggestion: the distance is quadratic in the
/// length, and a name this long is not a typo of a short one.
const MAX_COMPARED: usize = 64;

/// Beyond this many candidates, no edit-distance suggestion (a difference of case only).
const MAX_CANDIDATES: usize = 1000;

/// Names a listing shows; the count of the rest follows.
const MAX_LISTED: usize = 32;

/// Names in messages are cut to this many characters, so that a huge name does not flood
/// the terminal.
const MAX_SHOWN: usize = 48;

/// The closest of `candidates` to `name`, if close enough to suggest: one that differs only
/// in case, else the nearest by edit distance (ties: the first).
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    nearest(name, candidates, 1)
}

/// Like [`closest`], for names that are often one or two letters (points `K`, `E`): such a
/// name is near every other short name, so it gets a suggestion only by case.
pub fn closest_by_case_if_short<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    nearest(name, candidates, 3)
}

/// The suggestion for `name`; edit distance only for names of `shortest` characters or more.
fn nearest<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
    shortest: usize,
) -> Option<&'a str> {
    let candidates: Vec<&str> = candidates.into_iter().collect();
    if let Some(c) = candidates
        .iter()
        .find(|c| **c != name && c.eq_ignore_ascii_case(name))
    {
        return Some(c);
    }
    let n = name.chars().count();
    // among thousands of names, a near one by edit distance is a guess, and asking it for
    // each of thousands of unknown names took minutes: only the case is compared then
    if n < shortest || n > MAX_COMPARED || candidates.len() > MAX_CANDIDATES {
        return None;
    }
    candidates
        .into_iter()
        .filter_map(|c| {
            let m = c.chars().count();
            let limit = (m.max(n) / 3).max(1);
            // The distance is at least the difference in length: skip the obvious misses.
            (m <= MAX_COMPARED && m.abs_diff(n) <= limit)
                .then(|| (edit_distance(name, c), c))
                .filter(|&(d, _)| d <= limit)
        })
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

/// The help of an unknown name: "did you mean `c`? {then}" if a candidate is close,
/// otherwise `otherwise`.
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
    then: &str,
    otherwise: impl FnOnce() -> String,
) -> String {
    match closest(name, candidates) {
        Some(c) if then.is_empty() => format!("did you mean `{}`?", shown(c)),
        Some(c) => format!("did you mean `{}`? {then}", shown(c)),
        None => otherwise(),
    }
}

/// `name` as quoted in a message: cut after `MAX_SHOWN` = 48 characters.
pub fn shown(name: &str) -> Cow<'_, str> {
    match name.char_indices().nth(MAX_SHOWN) {
        None => Cow::Borrowed(name),
        Some((i, _)) => Cow::Owned(format!(
            "{}… ({} characters)",
            &name[..i],
            name.chars().count()
        )),
    }
}

/// Names for a list in a help text, each cut like [`shown`], joined by commas; at most
/// 32, then how many there are.
pub fn listing<S: AsRef<str>>(names: &[S]) -> String {
    let mut shown_names: Vec<Cow<'_, str>> = names
        .iter()
        .take(MAX_LISTED)
        .map(|n| shown(n.as_ref()))
        .collect();
    if names.len() > MAX_LISTED {
        shown_names.push(Cow::Owned(format!("… ({} in all)", names.len())));
    }
    shown_names.join(", ")
}

/// Levenshtein distance, one row at a time.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for j in 0..b.len() {
            let cur = row[j + 1];
            row[j + 1] = if ca == b[j] {
                prev
            } else {
                1 + prev.min(row[j]).min(row[j + 1])
            };
            prev = cur;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions() {
        assert_eq!(closest("lnk2", ["link1", "link2", "base"]), Some("link2"));
        assert_eq!(closest("zzzz", ["link1"]), None);
        // Case first: `Rz` is `rz`, not `tz`.
        assert_eq!(
            closest("Rz", ["tx", "ty", "tz", "rx", "ry", "rz"]),
            Some("rz")
        );
        assert_eq!(closest_by_case_if_short("k", ["e", "d"]), None);
        assert_eq!(closest_by_case_if_short("k", ["K", "d"]), Some("K"));
    }

    #[test]
    fn long_names_are_cheap_and_cut() {
        let long = "a".repeat(10_000);
        let many: Vec<String> = (0..20).map(|i| format!("{long}{i}")).collect();
        let t = std::time::Instant::now();
        assert_eq!(closest(&long, many.iter().map(String::as_str)), None);
        assert!(t.elapsed().as_secs_f64() < 1.0);
        assert!(shown(&long).len() < 80);
        assert_eq!(shown("link1"), "link1");
    }

    #[test]
    fn a_model_with_huge_names_is_answered_quickly_and_briefly() {
        let long = "b".repeat(10_000);
        let mut text = String::from("[model]\nname = \"m\"\ncoordinates = [\"q\"]\n");
        for i in 0..20 {
            text += &format!("[[body]]\nname = \"{long}{i}\"\nframe = \"rz(q)\"\nmass = 1\n");
        }
        text +=
            &format!("[[body]]\nname = \"x\"\nparent = \"{long}x\"\nframe = \"tx(1)\"\nmass = 1\n");
        let t = std::time::Instant::now();
        let err = crate::model::parse_model("m.toml", &text).unwrap_err();
        assert!(t.elapsed().as_secs_f64() < 2.0);
        let d = err
            .list
            .iter()
            .find(|d| d.message.starts_with("unknown parent"))
            .unwrap();
        let said = d.message.len() + d.help.as_ref().map_or(0, String::len);
        assert!(said < 2_000, "{said} bytes");
    }
}
