//! Lesson text in the desktop app: Markdown (pulldown-cmark) drawn with egui, and
//! the lessons' TeX formulas made readable as Unicode. (The site typesets the same
//! formulas as MathML at build time.)

use pulldown_cmark::{Event, HeadingLevel, Options, Parser, Tag, TagEnd};

pub fn options() -> Options {
    Options::ENABLE_MATH | Options::ENABLE_TABLES | Options::ENABLE_STRIKETHROUGH
}

/// A readable Unicode rendering of the TeX subset the lesson texts use.
pub fn tex_to_unicode(tex: &str) -> String {
    let mut out = String::new();
    let chars: Vec<char> = tex.chars().collect();
    let mut i = 0;
    // Read one argument: a {group} or a single character / command.
    fn group(chars: &[char], i: &mut usize) -> String {
        while *i < chars.len() && chars[*i] == ' ' {
            *i += 1;
        }
        if *i < chars.len() && chars[*i] == '{' {
            let mut depth = 0;
            let start = *i + 1;
            while *i < chars.len() {
                match chars[*i] {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            *i += 1;
                            return tex_to_unicode(&chars[start..*i - 1].iter().collect::<String>());
                        }
                    }
                    _ => {}
                }
                *i += 1;
            }
            tex_to_unicode(&chars[start..].iter().collect::<String>())
        } else if *i < chars.len() {
            let c = chars[*i];
            *i += 1;
            if c == '\\' {
                let start = *i;
                while *i < chars.len() && chars[*i].is_ascii_alphabetic() {
                    *i += 1;
                }
                tex_to_unicode(&format!("\\{}", chars[start..*i].iter().collect::<String>()))
            } else {
                c.to_string()
            }
        } else {
            String::new()
        }
    }
    let script = |s: &str, sup: bool| -> String {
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
    };
    while i < chars.len() {
        let c = chars[i];
        match c {
            '\\' => {
                let start = i + 1;
                i += 1;
                while i < chars.len() && chars[i].is_ascii_alphabetic() {
                    i += 1;
                }
                let name: String = chars[start..i].iter().collect();
                if name.is_empty() {
                    // \, \; \! \{ \} \|
                    let sym = chars.get(i).copied().unwrap_or(' ');
                    i += 1;
                    out.push_str(match sym {
                        ',' | ';' | ' ' => " ",
                        '!' => "",
                        '{' => "{",
                        '}' => "}",
                        '|' => "‖",
                        _ => "",
                    });
                    continue;
                }
                match name.as_str() {
                    "frac" => {
                        let (a, b) = (group(&chars, &mut i), group(&chars, &mut i));
                        let wrap = |s: String| if s.chars().count() > 1 && s.contains([' ', '+', '-', '−', '·']) { format!("({s})") } else { s };
                        out.push_str(&format!("{} / {}", wrap(a), wrap(b)));
                    }
                    "mathbf" | "mathrm" | "text" | "mathit" | "operatorname" | "boldsymbol" => out.push_str(&group(&chars, &mut i)),
                    "vec" => {
                        out.push_str(&group(&chars, &mut i));
                        out.push('\u{20D7}');
                    }
                    "sqrt" => out.push_str(&format!("√({})", group(&chars, &mut i))),
                    "left" | "right" | "big" | "Big" => {}
                    other => out.push_str(match other {
                        "cdot" => "·",
                        "times" => "×",
                        "le" | "leq" => "≤",
                        "ge" | "geq" => "≥",
                        "ne" | "neq" => "≠",
                        "approx" => "≈",
                        "to" | "rightarrow" => "→",
                        "Rightarrow" => "⇒",
                        "infty" => "∞",
                        "pm" => "±",
                        "in" => "∈",
                        "alpha" => "α",
                        "beta" => "β",
                        "theta" => "θ",
                        "varphi" | "phi" => "φ",
                        "lambda" => "λ",
                        "epsilon" | "varepsilon" => "ε",
                        "pi" => "π",
                        "sum" => "∑",
                        "max" => "max",
                        "min" => "min",
                        "cos" => "cos",
                        "sin" => "sin",
                        "tan" => "tan",
                        "lVert" | "rVert" | "Vert" => "‖",
                        "lvert" | "rvert" => "|",
                        "langle" => "⟨",
                        "rangle" => "⟩",
                        "ldots" | "dots" | "cdots" => "…",
                        "mid" => "|",
                        "top" => "ᵀ",
                        "quad" | "qquad" => "  ",
                        _ => "",
                    }),
                }
            }
            '^' | '_' => {
                i += 1;
                let arg = group(&chars, &mut i);
                out.push_str(&script(&arg, c == '^'));
            }
            '{' | '}' => i += 1,
            '-' => {
                out.push('−');
                i += 1;
            }
            '&' => i += 1,
            _ => {
                out.push(c);
                i += 1;
            }
        }
    }
    out
}

/// Draw a Markdown document.
pub fn markdown_ui(ui: &mut egui::Ui, text: &str) {
    let style = ui.style().clone();
    let body = egui::TextStyle::Body.resolve(&style);
    let mono = egui::TextStyle::Monospace.resolve(&style);
    let color = ui.visuals().text_color();
    let strong_color = ui.visuals().strong_text_color();
    let mut job = egui::text::LayoutJob::default();
    let (mut bold, mut italic, mut heading, mut in_code) = (0, 0, None::<HeadingLevel>, false);
    // One entry per open list: the next number of an ordered list, None for bullets.
    let mut lists: Vec<Option<u64>> = Vec::new();
    let mut table_row: Vec<String> = Vec::new();
    let mut table: Vec<Vec<String>> = Vec::new();
    let mut in_table = false;
    let mut in_image = false;
    let mut cell = String::new();

    let flush = |ui: &mut egui::Ui, job: &mut egui::text::LayoutJob| {
        if !job.text.is_empty() {
            let mut j = std::mem::take(job);
            j.wrap.max_width = ui.available_width();
            ui.label(j);
        }
    };
    let format = |bold: i32, italic: i32, heading: Option<HeadingLevel>, code: bool| {
        let mut f = egui::TextFormat { font_id: if code { mono.clone() } else { body.clone() }, color, ..Default::default() };
        if let Some(level) = heading {
            f.font_id.size *= match level {
                HeadingLevel::H1 => 1.6,
                HeadingLevel::H2 => 1.3,
                _ => 1.12,
            };
            f.color = strong_color;
        }
        if bold > 0 {
            f.color = strong_color;
        }
        f.italics = italic > 0;
        f
    };

    for event in Parser::new_ext(text, options()) {
        match event {
            Event::Start(Tag::Heading { level, .. }) => {
                flush(ui, &mut job);
                ui.add_space(if level == HeadingLevel::H1 { 2.0 } else { 8.0 });
                heading = Some(level);
            }
            Event::End(TagEnd::Heading(_)) => {
                flush(ui, &mut job);
                heading = None;
            }
            Event::Start(Tag::Paragraph) => {}
            Event::End(TagEnd::Paragraph) => {
                flush(ui, &mut job);
                ui.add_space(4.0);
            }
            Event::Start(Tag::Strong) => bold += 1,
            Event::End(TagEnd::Strong) => bold -= 1,
            Event::Start(Tag::Emphasis) => italic += 1,
            Event::End(TagEnd::Emphasis) => italic -= 1,
            Event::Start(Tag::List(start)) => {
                flush(ui, &mut job);
                lists.push(start);
            }
            Event::End(TagEnd::List(_)) => {
                flush(ui, &mut job);
                lists.pop();
                ui.add_space(4.0);
            }
            Event::Start(Tag::Item) => {
                flush(ui, &mut job);
                let indent = "    ".repeat(lists.len().saturating_sub(1));
                let marker = match lists.last_mut() {
                    Some(Some(n)) => {
                        *n += 1;
                        format!("{}.", *n - 1)
                    }
                    _ => "•".to_string(),
                };
                job.append(&format!("{indent}{marker}  "), 0.0, format(0, 0, None, false));
            }
            Event::End(TagEnd::Item) => flush(ui, &mut job),
            Event::Start(Tag::CodeBlock(_)) => {
                flush(ui, &mut job);
                in_code = true;
            }
            Event::End(TagEnd::CodeBlock) => {
                flush(ui, &mut job);
                in_code = false;
            }
            Event::Start(Tag::Table(_)) => {
                flush(ui, &mut job);
                in_table = true;
                table.clear();
            }
            Event::End(TagEnd::Table) => {
                in_table = false;
                egui::Grid::new(ui.next_auto_id()).striped(true).show(ui, |ui| {
                    for (r, row) in table.iter().enumerate() {
                        for c in row {
                            if r == 0 {
                                ui.strong(c);
                            } else {
                                ui.label(c);
                            }
                        }
                        ui.end_row();
                    }
                });
                ui.add_space(6.0);
            }
            Event::Start(Tag::TableHead) | Event::Start(Tag::TableRow) => table_row.clear(),
            Event::End(TagEnd::TableHead) | Event::End(TagEnd::TableRow) => table.push(std::mem::take(&mut table_row)),
            Event::Start(Tag::TableCell) => cell.clear(),
            Event::End(TagEnd::TableCell) => table_row.push(std::mem::take(&mut cell)),
            Event::Text(t) if in_image => job.append(&t, 0.0, format(0, 1, None, false)),
            Event::Text(t) if in_table => cell.push_str(&t),
            Event::Code(t) if in_table => cell.push_str(&t),
            Event::InlineMath(t) if in_table => cell.push_str(&tex_to_unicode(&t)),
            Event::Text(t) => job.append(&t, 0.0, format(bold, italic, heading, in_code)),
            Event::Code(t) => job.append(&t, 0.0, format(bold, italic, heading, true)),
            Event::InlineMath(t) => job.append(&tex_to_unicode(&t), 0.0, format(bold, 1, heading, false)),
            Event::DisplayMath(t) => {
                flush(ui, &mut job);
                let mut f = format(0, 1, None, false);
                f.font_id.size *= 1.08;
                f.color = strong_color;
                let mut j = egui::text::LayoutJob::single_section(tex_to_unicode(t.trim()), f);
                j.halign = egui::Align::Center;
                j.wrap.max_width = ui.available_width();
                ui.vertical_centered(|ui| ui.label(j));
                ui.add_space(4.0);
            }
            // Figures are SVG for the site; the app names them instead.
            Event::Start(Tag::Image { .. }) => {
                flush(ui, &mut job);
                in_image = true;
            }
            Event::End(TagEnd::Image) => {
                in_image = false;
                flush(ui, &mut job);
            }
            Event::SoftBreak => job.append(" ", 0.0, format(bold, italic, heading, in_code)),
            Event::HardBreak => job.append("\n", 0.0, format(bold, italic, heading, in_code)),
            Event::Rule => {
                flush(ui, &mut job);
                ui.separator();
            }
            _ => {}
        }
    }
    flush(ui, &mut job);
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
