//! The AgentSpeak lexer: text into [`Token`]s, each with the line and column it starts at.
//!
//! The parser (module `parser`) reads tokens, not text, so `agentspeak!` can feed it tokens
//! made from Rust's token trees instead (with Rust spans); see [`Tok`] for what both must
//! produce.

use crate::parse::{ParseError, Pos};

/// What a token is.
#[derive(Clone, Debug, PartialEq)]
pub enum Tok {
    /// A lower-case identifier: an atom, a functor, or a keyword (`not`, `if`, `mod` ...).
    Name(String),
    /// An identifier starting with an upper-case letter or `_`: a variable.
    Var(String),
    /// A quoted atom such as `'Big'`, without its quotes.
    Quoted(String),
    /// An integer.
    Int(i64),
    /// A float.
    Float(f64),
    /// A string literal, escapes resolved.
    Str(String),
    /// `.name` written without space: an internal action's name, without its dot. (Token
    /// streams without spacing information may give `.` then [`Tok::Name`] instead.)
    Internal(String),
    /// An operator or delimiter, one of [`PUNCTS`].
    Punct(&'static str),
    /// The end of the input.
    End,
}

/// A token and where it starts.
#[derive(Clone, Debug, PartialEq)]
pub struct Token<S> {
    /// The token.
    pub tok: Tok,
    /// Where it starts (a text position, or a Rust span in `agentspeak!`).
    pub span: S,
}

/// Operators and delimiters, longest first so the lexer can take the longest match.
pub const PUNCTS: &[&str] = &[
    "\\==", "=..", ":-", "<-", "<=", ">=", "==", "**", "(", ")", "[", "]", "{", "}", ",", ";", ".",
    ":", "@", "!", "?", "+", "-", "*", "/", "<", ">", "=", "&", "|", "~",
];

/// Splits `text` into tokens, ending with [`Tok::End`]. Comments (`//`, `/* */`) are skipped.
pub fn lex(text: &str) -> Result<Vec<Token<Pos>>, ParseError> {
    let mut lexer = Lexer { chars: text.chars().collect(), at: 0, pos: Pos { line: 1, column: 1 } };
    let mut tokens = Vec::new();
    loop {
        lexer.skip_space()?;
        let span = lexer.pos;
        let Some(c) = lexer.peek(0) else {
            tokens.push(Token { tok: Tok::End, span });
            return Ok(tokens);
        };
        let tok = lexer.token(c)?;
        tokens.push(Token { tok, span });
    }
}

struct Lexer {
    chars: Vec<char>,
    at: usize,
    pos: Pos,
}

impl Lexer {
    fn peek(&self, ahead: usize) -> Option<char> {
        self.chars.get(self.at + ahead).copied()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek(0)?;
        self.at += 1;
        if c == '\n' {
            self.pos = Pos { line: self.pos.line + 1, column: 1 };
        } else {
            self.pos.column += 1;
        }
        Some(c)
    }

    fn error(&self, message: impl Into<String>, at: Pos) -> ParseError {
        ParseError::new(message, at)
    }

    /// Skips white space and comments.
    fn skip_space(&mut self) -> Result<(), ParseError> {
        loop {
            match (self.peek(0), self.peek(1)) {
                (Some(c), _) if c.is_whitespace() => {
                    self.bump();
                }
                (Some('/'), Some('/')) => {
                    while self.peek(0).is_some_and(|c| c != '\n') {
                        self.bump();
                    }
                }
                (Some('/'), Some('*')) => self.block_comment()?,
                _ => return Ok(()),
            }
        }
    }

    fn block_comment(&mut self) -> Result<(), ParseError> {
        let start = self.pos;
        self.bump();
        self.bump();
        loop {
            match self.bump() {
                Some('*') if self.peek(0) == Some('/') => {
                    self.bump();
                    return Ok(());
                }
                Some(_) => {}
                None => return Err(self.error("unclosed comment (`/*` without `*/`)", start)),
            }
        }
    }

    fn token(&mut self, c: char) -> Result<Tok, ParseError> {
        match c {
            '"' => self.quoted('"').map(Tok::Str),
            '\'' => self.quoted('\'').map(Tok::Quoted),
            c if c.is_ascii_digit() => self.number(),
            c if c.is_alphabetic() || c == '_' => Ok(self.identifier()),
            '.' if self.peek(1).is_some_and(|c| c.is_lowercase()) => {
                self.bump();
                match self.identifier() {
                    Tok::Name(name) => Ok(Tok::Internal(name)),
                    _ => unreachable!("a lower-case letter starts a name"),
                }
            }
            _ => self.punct(),
        }
    }

    fn identifier(&mut self) -> Tok {
        let mut name = String::new();
        while let Some(c) = self.peek(0).filter(|c| c.is_alphanumeric() || *c == '_') {
            name.push(c);
            self.bump();
        }
        if name.starts_with(|c: char| c == '_' || c.is_uppercase()) {
            Tok::Var(name)
        } else {
            Tok::Name(name)
        }
    }

    fn punct(&mut self) -> Result<Tok, ParseError> {
        let start = self.pos;
        let matches = |p: &&&str| p.chars().enumerate().all(|(i, c)| self.peek(i) == Some(c));
        let Some(&punct) = PUNCTS.iter().find(matches) else {
            let c = self.peek(0).unwrap_or(' ');
            return Err(self.error(format!("unexpected character `{c}`"), start));
        };
        punct.chars().for_each(|_| {
            self.bump();
        });
        Ok(Tok::Punct(punct))
    }

    fn digits(&mut self, out: &mut String) {
        while let Some(c) = self.peek(0).filter(char::is_ascii_digit) {
            out.push(c);
            self.bump();
        }
    }

    /// An integer, or a float with a fraction and/or an exponent. `3.` is the integer 3 and
    /// then the `.` ending a clause.
    fn number(&mut self) -> Result<Tok, ParseError> {
        let start = self.pos;
        let mut text = String::new();
        self.digits(&mut text);
        let mut float = false;
        if self.peek(0) == Some('.') && self.peek(1).is_some_and(|c| c.is_ascii_digit()) {
            float = true;
            text.push('.');
            self.bump();
            self.digits(&mut text);
        }
        let sign = matches!(self.peek(1), Some('+' | '-'));
        let exponent_digit = self.peek(if sign { 2 } else { 1 });
        if matches!(self.peek(0), Some('e' | 'E'))
            && exponent_digit.is_some_and(|c| c.is_ascii_digit())
        {
            float = true;
            text.push('e');
            self.bump();
            if sign {
                text.extend(self.bump());
            }
            self.digits(&mut text);
        }
        let bad = || ParseError::new(format!("number `{text}` out of range"), start);
        if float {
            let x: f64 = text.parse().map_err(|_| bad())?;
            if x.is_finite() { Ok(Tok::Float(x)) } else { Err(bad()) }
        } else {
            text.parse().map(Tok::Int).map_err(|_| bad())
        }
    }

    /// A string or quoted atom; the escapes are `\n \t \r \\ \" \'`.
    fn quoted(&mut self, quote: char) -> Result<String, ParseError> {
        let start = self.pos;
        self.bump();
        let mut out = String::new();
        loop {
            let here = self.pos;
            match self.bump() {
                Some(c) if c == quote => return Ok(out),
                Some('\\') => out.push(self.escape(here)?),
                Some(c) => out.push(c),
                None => {
                    let what = if quote == '"' { "string" } else { "quoted atom" };
                    return Err(self.error(format!("unterminated {what}"), start));
                }
            }
        }
    }

    fn escape(&mut self, at: Pos) -> Result<char, ParseError> {
        match self.bump() {
            Some('n') => Ok('\n'),
            Some('t') => Ok('\t'),
            Some('r') => Ok('\r'),
            Some(c @ ('\\' | '"' | '\'')) => Ok(c),
            Some(c) => Err(self.error(format!("unknown escape `\\{c}`"), at)),
            None => Err(self.error("unterminated escape", at)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn toks(text: &str) -> Vec<Tok> {
        lex(text).unwrap().into_iter().map(|t| t.tok).collect()
    }

    fn name(s: &str) -> Tok {
        Tok::Name(s.into())
    }

    #[test]
    fn splits_operators_longest_first() {
        use Tok::Punct as P;
        assert_eq!(
            toks("X \\== Y =.. L <- a :- b<=c -+d.e. f"),
            [
                Tok::Var("X".into()),
                P("\\=="),
                Tok::Var("Y".into()),
                P("=.."),
                Tok::Var("L".into()),
                P("<-"),
                name("a"),
                P(":-"),
                name("b"),
                P("<="),
                name("c"),
                P("-"),
                P("+"),
                name("d"),
                Tok::Internal("e".into()),
                P("."),
                name("f"),
                Tok::End
            ]
        );
    }

    #[test]
    fn numbers_strings_and_comments() {
        assert_eq!(
            toks("3. 2.5 1e3 7E-2 // line\n /* block\n */ \"a\\\"b\\n\" 'Big one'"),
            [
                Tok::Int(3),
                Tok::Punct("."),
                Tok::Float(2.5),
                Tok::Float(1000.0),
                Tok::Float(0.07),
                Tok::Str("a\"b\n".into()),
                Tok::Quoted("Big one".into()),
                Tok::End
            ]
        );
    }

    #[test]
    fn tokens_know_their_line_and_column() {
        let tokens = lex("a.\n  +!go").unwrap();
        let at: Vec<(u32, u32)> = tokens.iter().map(|t| (t.span.line, t.span.column)).collect();
        assert_eq!(at, [(1, 1), (1, 2), (2, 3), (2, 4), (2, 5), (2, 7)]);
    }

    #[test]
    fn errors_say_where() {
        let err = |text: &str| lex(text).unwrap_err().to_string();
        assert_eq!(err("a.\n/* open"), "unclosed comment (`/*` without `*/`) at 2:1");
        assert_eq!(err("p(\"a\\qb\")"), "unknown escape `\\q` at 1:5");
        assert_eq!(err("p(\"ab"), "unterminated string at 1:3");
        assert_eq!(err("p(#)"), "unexpected character `#` at 1:3");
        assert_eq!(
            err("p(99999999999999999999)"),
            "number `99999999999999999999` out of range at 1:3"
        );
    }
}
