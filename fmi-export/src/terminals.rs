//! `terminalsAndIcons/` (FMI 2.0.4, in the FMI 3.0 format): terminals that group variables into
//! plugs a tool can connect at once, the FMU's icon and an icon per terminal — all written from
//! the variable table, so a terminal cannot name a variable the FMU lacks.
//!
//! A terminal is placed on the left edge of the icon when its members are inputs of the model
//! and on the right when they are outputs (all members of a terminal go one way); the icon draws
//! each terminal where the XML puts it, in its colour, wired to the block's centre. The PNG bytes
//! depend on nothing but the table and the groups, so rebuilding gives the same archive.

use super::model::FmuModel;
use super::png;
use super::variables::Causality;
use super::xml::format_real;
use quick_xml::escape::escape;

/// A terminal: variables a tool should connect together, matched by name (`plug`).
#[derive(Debug, Clone, Copy)]
pub struct TerminalGroup {
    pub name: &'static str,
    pub description: &'static str,
    /// variable names, which are also the member names
    pub members: &'static [&'static str],
    /// RGB, for the icon and the default connection colour
    pub color: [u8; 3],
}

/// The coordinate system of the icon and the terminals: −100…100 both ways, y up.
const EXTENT: f64 = 100.0;
/// Terminal squares' side, in the same units.
const TERMINAL: f64 = 16.0;
/// Icon size in pixels: one pixel per unit.
const PIXELS: u32 = 200;

struct Placed<'a> {
    group: &'a TerminalGroup,
    /// (x1, y1, x2, y2)
    rect: [f64; 4],
}

/// Each group with its place; `Err` names a member the table lacks or a group whose members
/// are not all inputs or all outputs.
fn place<M: FmuModel>(groups: &[TerminalGroup]) -> Result<Vec<Placed<'_>>, String> {
    let id = M::INFO.model_identifier;
    let mut sides: Vec<(&TerminalGroup, bool)> = Vec::new();
    for g in groups {
        let mut input = None;
        for m in g.members {
            let var = M::VARIABLES
                .iter()
                .find(|v| v.name == *m)
                .ok_or_else(|| format!("{id}: terminal {}: no variable {m}", g.name))?;
            let is_input = match var.causality {
                Causality::Input => true,
                Causality::Output => false,
                other => {
                    return Err(format!(
                        "{id}: terminal {}: {m} is a {} variable, not an input or output",
                        g.name,
                        other.xml_name()
                    ))
                }
            };
            if input.is_some_and(|i| i != is_input) {
                return Err(format!(
                    "{id}: terminal {} mixes inputs and outputs ({m})",
                    g.name
                ));
            }
            input = Some(is_input);
        }
        let input = input.ok_or_else(|| format!("{id}: terminal {} is empty", g.name))?;
        sides.push((g, input));
    }
    let mut placed = Vec::new();
    for side in [true, false] {
        let on_side: Vec<_> = sides.iter().filter(|(_, i)| *i == side).collect();
        let n = on_side.len() as f64;
        for (k, (g, _)) in on_side.iter().enumerate() {
            let y = EXTENT - 2.0 * EXTENT * (k as f64 + 1.0) / (n + 1.0);
            let x1 = if side { -EXTENT } else { EXTENT - TERMINAL };
            placed.push(Placed {
                group: g,
                rect: [x1, y - TERMINAL / 2.0, x1 + TERMINAL, y + TERMINAL / 2.0],
            });
        }
    }
    Ok(placed)
}

/// terminalsAndIcons.xml.
fn xml(placed: &[Placed]) -> String {
    let e = format_real(EXTENT);
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    s.push_str("<fmiTerminalsAndIcons fmiVersion=\"3.0\">\n");
    s.push_str("  <GraphicalRepresentation>\n");
    s.push_str(&format!(
        "    <CoordinateSystem x1=\"-{e}\" y1=\"-{e}\" x2=\"{e}\" y2=\"{e}\" \
         suggestedScalingFactorTo_mm=\"0.1\"/>\n"
    ));
    s.push_str(&format!(
        "    <Icon x1=\"-{e}\" y1=\"-{e}\" x2=\"{e}\" y2=\"{e}\"/>\n"
    ));
    s.push_str("  </GraphicalRepresentation>\n  <Terminals>\n");
    for p in placed {
        let g = p.group;
        s.push_str(&format!(
            "    <Terminal name=\"{}\" matchingRule=\"plug\" description=\"{}\">\n",
            escape(g.name),
            escape(g.description)
        ));
        for m in g.members {
            s.push_str(&format!(
                "      <TerminalMemberVariable variableName=\"{0}\" memberName=\"{0}\" \
                 variableKind=\"signal\"/>\n",
                escape(*m)
            ));
        }
        let [x1, y1, x2, y2] = p.rect.map(format_real);
        let [r, gr, b] = g.color;
        s.push_str(&format!(
            "      <TerminalGraphicalRepresentation defaultConnectionColor=\"{r} {gr} {b}\" \
             defaultConnectionStrokeSize=\"1\" x1=\"{x1}\" y1=\"{y1}\" x2=\"{x2}\" y2=\"{y2}\" \
             iconBaseName=\"{}\"/>\n",
            escape(g.name)
        ));
        s.push_str("    </Terminal>\n");
    }
    s.push_str("  </Terminals>\n</fmiTerminalsAndIcons>\n");
    s
}

struct Canvas {
    size: u32,
    rgba: Vec<u8>,
}

impl Canvas {
    fn new(size: u32, fill: [u8; 4]) -> Canvas {
        Canvas {
            size,
            rgba: fill.repeat((size * size) as usize),
        }
    }

    fn put(&mut self, x: i64, y: i64, c: [u8; 4]) {
        let n = i64::from(self.size);
        if (0..n).contains(&x) && (0..n).contains(&y) {
            let i = ((y * n + x) * 4) as usize;
            self.rgba[i..i + 4].copy_from_slice(&c);
        }
    }

    /// Model coordinates to a pixel (y up to rows down).
    fn pixel(&self, x: f64, y: f64) -> (i64, i64) {
        let scale = f64::from(self.size) / (2.0 * EXTENT);
        (
            ((x + EXTENT) * scale).round() as i64,
            ((EXTENT - y) * scale).round() as i64,
        )
    }

    fn rect(&mut self, [x1, y1, x2, y2]: [f64; 4], c: [u8; 4]) {
        let (a, b) = self.pixel(x1, y2);
        let (d, e) = self.pixel(x2, y1);
        for y in b..e {
            for x in a..d {
                self.put(x, y, c);
            }
        }
    }

    /// A line `width` pixels wide (integer steps along the longer axis).
    fn line(&mut self, from: (f64, f64), to: (f64, f64), width: i64, c: [u8; 4]) {
        let (x0, y0) = self.pixel(from.0, from.1);
        let (x1, y1) = self.pixel(to.0, to.1);
        let steps = (x1 - x0).abs().max((y1 - y0).abs()).max(1);
        for k in 0..=steps {
            let x = x0 + (x1 - x0) * k / steps;
            let y = y0 + (y1 - y0) * k / steps;
            for dy in -(width / 2)..=(width / 2) {
                for dx in -(width / 2)..=(width / 2) {
                    self.put(x + dx, y + dy, c);
                }
            }
        }
    }
}

fn opaque([r, g, b]: [u8; 3]) -> [u8; 4] {
    [r, g, b, 255]
}

/// icon.png: the block, and each terminal where the XML places it, wired to the centre.
fn icon(placed: &[Placed]) -> Vec<u8> {
    let mut c = Canvas::new(PIXELS, [0, 0, 0, 0]);
    let inner = EXTENT - TERMINAL / 2.0;
    c.rect([-inner, -inner, inner, inner], [60, 60, 70, 255]);
    let border = inner - 4.0;
    c.rect([-border, -border, border, border], [245, 245, 240, 255]);
    c.rect([-20.0, -20.0, 20.0, 20.0], [60, 60, 70, 255]);
    for p in placed {
        let [x1, y1, x2, y2] = p.rect;
        let centre = ((x1 + x2) / 2.0, (y1 + y2) / 2.0);
        c.line(centre, (0.0, 0.0), 5, opaque(p.group.color));
    }
    c.rect([-14.0, -14.0, 14.0, 14.0], [245, 245, 240, 255]);
    for p in placed {
        c.rect(p.rect, opaque(p.group.color));
    }
    png::encode_rgba(c.size, c.size, &c.rgba)
}

/// A terminal's own icon (`<iconBaseName>.png`): a square of its colour.
fn terminal_icon(group: &TerminalGroup) -> Vec<u8> {
    let mut c = Canvas::new(16, opaque(group.color));
    for k in 0..16 {
        for (x, y) in [(k, 0), (k, 15), (0, k), (15, k)] {
            c.put(x, y, [60, 60, 70, 255]);
        }
    }
    png::encode_rgba(c.size, c.size, &c.rgba)
}

/// The files of `terminalsAndIcons/` for `M` with `groups`: (path in the archive, bytes).
pub fn terminals_and_icons<M: FmuModel>(
    groups: &[TerminalGroup],
) -> Result<Vec<(String, Vec<u8>)>, String> {
    let placed = place::<M>(groups)?;
    let mut files = vec![
        (
            "terminalsAndIcons/terminalsAndIcons.xml".to_string(),
            xml(&placed).into_bytes(),
        ),
        ("terminalsAndIcons/icon.png".to_string(), icon(&placed)),
    ];
    for g in groups {
        files.push((
            format!("terminalsAndIcons/{}.png", g.name),
            terminal_icon(g),
        ));
    }
    Ok(files)
}
