//! TeX to Unicode for the desktop app's text panel: the lesson texts' formulas
//! (`$\mathbf{P} = \ldots$`) as the symbols, sub- and superscripts a label can
//! show (the site renders the same formulas as MathML).

/// TeX commands that stand for one symbol or word (a data table).
const SYMBOLS: &[(&str, &str)] = &[
    ("cdot", "·"),
    ("times", "×"),
    ("le", "≤"),
    ("leq", "≤"),
    ("ge", "≥"),
    ("geq", "≥"),
    ("ne", "≠"),
    ("neq", "≠"),
    ("approx", "≈"),
    ("to", "→"),
    ("rightarrow", "→"),
    ("Rightarrow", "⇒"),
    ("infty", "∞"),
    ("pm", "±"),
    ("in", "∈"),
    ("alpha", "α"),
    ("beta", "β"),
    ("theta", "θ"),
    ("varphi", "φ"),
    ("phi", "φ"),
    ("lambda", "λ"),
    ("epsilon", "ε"),
    ("varepsilon", "ε"),
    ("pi", "π"),
    ("sum", "∑"),
    ("max", "max"),
    ("min", "min"),
    ("cos", "cos"),
    ("sin", "sin"),
    ("tan", "tan"),
    ("lVert", "‖"),
    ("rVert", "‖"),
    ("Vert", "‖"),
    ("lvert", "|"),
    ("rvert", "|"),
    ("langle", "⟨"),
    ("rangle", "⟩"),
    ("ldots", "…"),
    ("dots", "…"),
    ("cdots", "…"),
    ("mid", "|"),
    ("top", "ᵀ"),
    ("quad", "  "),
    ("qquad", "  "),
];

/// Commands whose argument is shown as it is (fonts and text).
const PASS_THROUGH: &[&str] = &["mathbf", "mathrm", "text", "mathit", "operatorname", "boldsymbol"];
/// Commands that only size delimiters.
const IGNORED: &[&str] = &["left", "right", "big", "Big"];

/// A readable Unicode rendering of the TeX subset the lesson texts use.
pub fn tex_to_unicode(tex: &str) -> String {
    let mut reader = TexReader { chars: tex.chars().collect(), i: 0 };
    let mut out = String::new();
    while let Some(&c) = reader.chars.get(reader.i) {
        reader.i += 1;
        match c {
            '\\' => out.push_str(&reader.command()),
            '^' | '_' => {
                let arg = reader.group();
                out.push_str(&script(&arg, c == '^'));
            }
            '{' | '}' | '&' => {}
            '-' => out.push('−'),
            _ => out.push(c),
        }
    }
    out
}

/// A cursor over TeX source.
struct TexReader {
    chars: Vec<char>,
    i: usize,
}

impl TexReader {
    fn peek(&self) -> Option<char> {
        self.chars.get(self.i).copied()
    }

    /// A command's name (letters after the backslash, already consumed).
    fn name(&mut self) -> String {
        let start = self.i;
        while self.peek().is_some_and(|c| c.is_ascii_alphabetic()) {
            self.i += 1;
        }
        self.chars[start..self.i].iter().collect()
    }

    /// One command, after its backslash: a symbol, a construct with arguments, or
    /// a one-character command such as `\,`.
    fn command(&mut self) -> String {
        let name = self.name();
        if name.is_empty() {
            let sym = self.peek().unwrap_or(' ');
            self.i += 1;
            return match sym {
                ',' | ';' | ' ' => " ",
                '{' => "{",
                '}' => "}",
                '|' => "‖",
                _ => "",
            }
            .into();
        }
        match name.as_str() {
            "frac" => {
                let (a, b) = (self.group(), self.group());
                let wrap = |s: String| {
                    if s.chars().count() > 1 && s.contains([' ', '+', '-', '−', '·']) {
                        format!("({s})")
                    } else {
                        s
                    }
                };
                format!("{} / {}", wrap(a), wrap(b))
            }
            "vec" => format!("{}\u{20D7}", self.group()),
            "sqrt" => format!("√({})", self.group()),
            n if PASS_THROUGH.contains(&n) => self.group(),
            n if IGNORED.contains(&n) => String::new(),
            n => SYMBOLS.iter().find(|(k, _)| *k == n).map_or("", |(_, v)| v).into(),
        }
    }

    /// One argument: a {group} or a single character / command, rendered.
    fn group(&mut self) -> String {
        while self.peek() == Some(' ') {
            self.i += 1;
        }
        match self.peek() {
            Some('{') => {
                let start = self.i + 1;
                let mut depth = 0;
                while let Some(c) = self.peek() {
                    self.i += 1;
                    depth += (c == '{') as i32 - (c == '}') as i32;
                    if depth == 0 {
                        return tex_to_unicode(&self.chars[start..self.i - 1].iter().collect::<String>());
                    }
                }
                tex_to_unicode(&self.chars[start..].iter().collect::<String>())
            }
            Some('\\') => {
                self.i += 1;
                let name = self.name();
                tex_to_unicode(&format!("\\{name}"))
            }
            Some(c) => {
                self.i += 1;
                c.to_string()
            }
            None => String::new(),
        }
    }
}

/// A super- or subscript in Unicode where every character has one, else spelled out.
fn script(s: &str, sup: bool) -> String {
    let map = |c: char| -> Option<char> {
        let (plain, up, down) = ("0123456789+-=()niTt", "⁰¹²³⁴⁵⁶⁷⁸⁹⁺⁻⁼⁽⁾ⁿⁱᵀᵗ", "₀₁₂₃₄₅₆₇₈₉₊₋₌₍₎ₙᵢ  ");
        let k = plain.chars().position(|p| p == c)?;
        let m = if sup { up.chars().nth(k)? } else { down.chars().nth(k)? };
        (m != ' ').then_some(m)
    };
    match s.chars().map(map).collect::<Option<String>>() {
        Some(mapped) => mapped,
        None if sup => format!("^({s})"),
        None => format!("_{s}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formulas_become_readable() {
        assert_eq!(tex_to_unicode(r"B = L + (A - L)\,t"), "B = L + (A − L) t");
        assert_eq!(tex_to_unicode(r"t = -\frac{N \cdot L}{N \cdot (A - L)}"), "t = −(N · L) / (N · (A − L))");
        assert_eq!(tex_to_unicode(r"M = (P \cdot L) I - L P^T"), "M = (P · L) I − L Pᵀ");
        assert_eq!(tex_to_unicode(r"N^2 \times 4"), "N² × 4");
        assert_eq!(tex_to_unicode(r"h_1 + h_2"), "h₁ + h₂");
    }
}
