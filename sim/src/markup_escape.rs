//! Escaping text for XML and HTML attribute values and element content, shared with the FMU's
//! `modelDescription.xml` writer (which includes this file by path).

/// `s` with `&`, `<`, `>` and `"` replaced by their entities.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::escape;

    #[test]
    fn the_four_markup_characters_become_entities() {
        assert_eq!(escape(r#"a<b & "c">"#), "a&lt;b &amp; &quot;c&quot;&gt;");
        assert_eq!(escape("m/s"), "m/s");
    }
}
