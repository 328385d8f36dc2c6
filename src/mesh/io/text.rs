//! Whitespace-separated tokens of a text file with their line numbers (1-based), read as bytes
//! so that comments in any encoding pass.

pub(super) struct Tokens<'a> {
    data: &'a [u8],
    pos: usize,
    pos_line: usize,
    /// Line of the token returned last.
    token_line: usize,
}

impl<'a> Tokens<'a> {
    pub fn new(data: &'a [u8], first_line: usize) -> Self {
        Tokens {
            data,
            pos: 0,
            pos_line: first_line,
            token_line: first_line,
        }
    }

    /// Line of the last token, or of the end of the data once the tokens are exhausted.
    pub fn line(&self) -> usize {
        self.token_line
    }

    /// Line of the next token (the end of the data when there is none), without consuming it.
    pub fn next_line(&mut self) -> usize {
        self.skip_whitespace();
        self.pos_line
    }

    fn skip_whitespace(&mut self) {
        while let Some(&b) = self.data.get(self.pos) {
            if !b.is_ascii_whitespace() {
                break;
            }
            if b == b'\n' {
                self.pos_line += 1;
            }
            self.pos += 1;
        }
    }

    /// Skips the rest of the current line.
    pub fn skip_line(&mut self) {
        match self.data[self.pos..].iter().position(|&b| b == b'\n') {
            Some(k) => {
                self.pos += k + 1;
                self.pos_line += 1;
            }
            None => self.pos = self.data.len(),
        }
    }
}

impl<'a> Iterator for Tokens<'a> {
    type Item = &'a [u8];

    fn next(&mut self) -> Option<&'a [u8]> {
        self.skip_whitespace();
        self.token_line = self.pos_line;
        if self.pos >= self.data.len() {
            return None;
        }
        let start = self.pos;
        let len = self.data[start..]
            .iter()
            .position(|b| b.is_ascii_whitespace())
            .unwrap_or(self.data.len() - start);
        self.pos += len;
        Some(&self.data[start..start + len])
    }
}

/// Splits one line into whitespace-separated tokens.
pub(super) fn words(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|b| b.is_ascii_whitespace()).filter(|w| !w.is_empty())
}

/// A token as text for messages, shortened to 40 characters, harmless on a terminal: control
/// characters (an escape sequence from a garbage file would recolour it or move the cursor) as
/// `\u{..}`, bytes that are not UTF-8 as `\xNN`.
pub(super) fn shown(token: &[u8]) -> String {
    let mut pieces = Vec::new();
    for chunk in token.utf8_chunks() {
        for c in chunk.valid().chars() {
            pieces.push(if c.is_control() {
                c.escape_unicode().to_string()
            } else {
                c.to_string()
            });
        }
        pieces.extend(chunk.invalid().iter().map(|b| format!("\\x{b:02x}")));
    }
    let mut out: String = pieces.iter().take(40).map(String::as_str).collect();
    if pieces.len() > 40 {
        out += "...";
    }
    out
}

pub(super) fn parse_f64(token: &[u8]) -> Option<f64> {
    std::str::from_utf8(token).ok()?.parse().ok()
}

pub(super) fn parse_i64(token: &[u8]) -> Option<i64> {
    std::str::from_utf8(token).ok()?.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_carry_their_line() {
        let mut t = Tokens::new(b"a b\n\n  c # x\r\nd", 1);
        let got: Vec<(String, usize)> = std::iter::from_fn(|| t.next().map(|w| (shown(w), t.line()))).collect();
        let want = [("a", 1), ("b", 1), ("c", 3), ("#", 3), ("x", 3), ("d", 4)];
        assert_eq!(got, want.map(|(w, l)| (w.to_string(), l)));
    }

    #[test]
    fn messages_show_control_and_broken_bytes_as_escapes() {
        assert_eq!(shown(b"0\x1b[31mRED"), "0\\u{1b}[31mRED");
        assert_eq!(shown(b"a\xff\xfeb"), "a\\xff\\xfeb");
        assert_eq!(shown("h\u{e9}llo".as_bytes()), "h\u{e9}llo", "text stays text");
        let long = shown(&[b'\x07'; 100]);
        assert!(long.ends_with("...") && long.matches("\\u{7}").count() == 40, "{long}");
    }

    #[test]
    fn skip_line_moves_to_the_next_line() {
        let mut t = Tokens::new(b"solid my part\nfacet", 1);
        assert_eq!(t.next(), Some(&b"solid"[..]));
        t.skip_line();
        assert_eq!(t.next(), Some(&b"facet"[..]));
        assert_eq!(t.line(), 2);
    }
}
