//! Folding of value expressions to typed constants.

use crate::program::{Addressing, Channel, Coefficient, Rgb, Vec3};
use phongc_front::ast::{BinaryOp, Expr, ExprKind, Ident};
use phongc_front::{Code, Diagnostic, Span, closest_match};
use std::path::Path;
use std::sync::Arc;

/// Names that construct meshes (so `rgb`-style errors can say "found a mesh").
pub(crate) const MESH_CONSTRUCTORS: &[&str] = &["sphere", "torus", "cube", "plane"];

/// A folded arithmetic value.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Value {
    Number(f64),
    Color(Rgb),
    Vector(Vec3),
    /// The mesh's vertex colour times a constant colour.
    VertexColor(Rgb),
    /// A texture times a constant colour.
    Texture(TextureRef, Rgb),
}

/// A `texture(…)` call: its file, its addressing and the channel it names, if any.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct TextureRef {
    path: Arc<Path>,
    addressing: Addressing,
    /// `texture("mask.png", red)`: the one channel a scalar map reads, and where it is
    /// named (only an alpha reads a channel other than the default).
    channel: Option<(Channel, Span)>,
}

impl TextureRef {
    fn data_map(self) -> crate::program::DataMap {
        crate::program::DataMap {
            path: self.path,
            addressing: self.addressing,
        }
    }
}

/// What an argument after `texture`'s file names.
#[derive(Clone, Copy)]
enum TextureOption {
    Addressing(Addressing),
    Channel(Channel),
}

impl Value {
    fn describe(&self) -> &'static str {
        match self {
            Value::Number(_) => "a number",
            Value::Color(_) => "a colour",
            Value::Vector(_) => "a vector",
            Value::VertexColor(_) => "the vertex colour",
            Value::Texture(..) => "a texture",
        }
    }
}

/// Evaluates expressions, pushing diagnostics for what cannot be evaluated.
pub(crate) struct Evaluator<'d> {
    pub diagnostics: &'d mut Vec<Diagnostic>,
    /// The directory `texture("…")` paths resolve against; `None` where files are not
    /// allowed (the built-in library).
    pub dir: Option<&'d Path>,
    /// The directories no file may lie outside, where the program is confined (`phongc
    /// serve`, `phongc lsp`).
    pub root: Option<&'d crate::Confinement>,
}

fn zip(a: [f64; 3], b: [f64; 3], f: impl Fn(f64, f64) -> f64) -> [f64; 3] {
    [f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2])]
}

fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    a.map(|c| c * s)
}

impl Evaluator<'_> {
    fn push(&mut self, diagnostic: Diagnostic) -> Option<Value> {
        self.diagnostics.push(diagnostic);
        None
    }

    fn type_error(&mut self, expected: &str, found: &str, expr: &Expr) -> Diagnostic {
        Diagnostic::new(
            Code::TypeMismatch,
            format!("expected {expected}, found {found}"),
            expr.span,
            format!("this is {found}"),
        )
    }

    /// Folds an arithmetic expression.
    pub fn value(&mut self, expr: &Expr) -> Option<Value> {
        match &expr.kind {
            ExprKind::Number(n) => Some(Value::Number(*n)),
            ExprKind::Name(name) if name == "vertex_color" => Some(Value::VertexColor([1.0; 3])),
            ExprKind::Name(name) => {
                let d = Diagnostic::new(
                    Code::TypeMismatch,
                    format!("expected a value, found the name `{name}`"),
                    expr.span,
                    "a name is not a value here",
                )
                .with_optional_help(
                    closest_match(name, ["vertex_color"]).map(|s| format!("did you mean `{s}`?")),
                );
                self.push(d)
            }
            ExprKind::Str(_) => {
                let d = self.type_error("a value", "a string", expr);
                self.push(d)
            }
            ExprKind::List(_) => {
                let d = self.type_error("a value", "a list", expr);
                self.push(d)
            }
            ExprKind::Tuple(items) => {
                if items.len() != 3 {
                    let d = Diagnostic::new(
                        Code::TypeMismatch,
                        format!("a vector has 3 components, this one has {}", items.len()),
                        expr.span,
                        "expected (x, y, z)",
                    );
                    return self.push(d);
                }
                let [x, y, z] = [&items[0], &items[1], &items[2]].map(|e| self.number(e));
                Some(Value::Vector([x?, y?, z?]))
            }
            ExprKind::Call { callee, args } => self.call(callee, args, expr),
            ExprKind::Negate(operand) => Some(match self.value(operand)? {
                Value::Number(n) => Value::Number(-n),
                Value::Color(c) => Value::Color(scale(c, -1.0)),
                Value::Vector(v) => Value::Vector(scale(v, -1.0)),
                Value::VertexColor(c) => Value::VertexColor(scale(c, -1.0)),
                Value::Texture(path, c) => Value::Texture(path, scale(c, -1.0)),
            }),
            ExprKind::Binary { op, lhs, rhs } => {
                let (l, r) = (self.value(lhs), self.value(rhs));
                self.binary(*op, l?, r?, expr, rhs)
            }
        }
    }

    fn call(&mut self, callee: &Ident, args: &[Expr], expr: &Expr) -> Option<Value> {
        if callee.name == "texture" {
            return self.texture(args, expr);
        }
        if callee.name != "rgb" {
            let d = if MESH_CONSTRUCTORS.contains(&callee.name.as_str()) {
                self.type_error("a value", "a mesh", expr)
            } else {
                Diagnostic::new(
                    Code::UnknownFunction,
                    format!("unknown constructor `{}`", callee.name),
                    callee.span,
                    "not a constructor",
                )
                .with_optional_help(
                    closest_match(&callee.name, ["rgb", "texture"])
                        .map(|s| format!("did you mean `{s}`?")),
                )
            };
            return self.push(d);
        }
        if args.len() != 3 {
            let d = Diagnostic::new(
                Code::WrongArgumentCount,
                format!("`rgb` takes 3 arguments, {} given", args.len()),
                expr.span,
                "expected rgb(r, g, b)",
            );
            return self.push(d);
        }
        let [r, g, b] = [&args[0], &args[1], &args[2]].map(|e| self.number(e));
        Some(Value::Color([r?, g?, b?]))
    }

    /// `texture("file.png")`, `texture("file.png", clamp)` or `texture("mask.png", red)`:
    /// the file must exist and be an image phongc decodes (its header is read here; its
    /// texels when a scene is rendered). After the file, `repeat` (the default) or `clamp`
    /// says what a UV outside [0, 1] samples, and `red`, `green`, `blue`, `alpha` or
    /// `luminance` the channel an opacity, shininess or height map reads, each at most
    /// once, in either order.
    fn texture(&mut self, args: &[Expr], expr: &Expr) -> Option<Value> {
        let Some((arg, options)) = args.split_first().filter(|_| args.len() <= 3) else {
            let d = Diagnostic::new(
                Code::WrongArgumentCount,
                format!("`texture` takes 1 to 3 arguments, {} given", args.len()),
                expr.span,
                "expected texture(\"file.png\"), texture(\"file.png\", clamp) or texture(\"mask.png\", red)",
            );
            return self.push(d);
        };
        let mut addressing = None;
        let mut channel = None;
        for option in options {
            let chosen = self.choice(
                option,
                &[
                    ("repeat", TextureOption::Addressing(Addressing::Repeat)),
                    ("clamp", TextureOption::Addressing(Addressing::ClampToEdge)),
                    ("red", TextureOption::Channel(Channel::Red)),
                    ("green", TextureOption::Channel(Channel::Green)),
                    ("blue", TextureOption::Channel(Channel::Blue)),
                    ("alpha", TextureOption::Channel(Channel::Alpha)),
                    ("luminance", TextureOption::Channel(Channel::Luminance)),
                ],
            )?;
            let twice = match chosen {
                TextureOption::Addressing(a) => addressing.replace(a).is_some(),
                TextureOption::Channel(c) => channel.replace((c, option.span)).is_some(),
            };
            if twice {
                let d = Diagnostic::new(
                    Code::ConflictingProperties,
                    "`texture` takes one addressing mode and one channel",
                    option.span,
                    "a second one",
                )
                .with_help("e.g. texture(\"mask.png\", clamp, red)");
                return self.push(d);
            }
        }
        let addressing = addressing.unwrap_or(Addressing::Repeat);
        let ExprKind::Str(name) = &arg.kind else {
            let d = self
                .type_error("a file name", "not a string", arg)
                .with_help("write the file name in quotes: texture(\"file.png\")");
            return self.push(d);
        };
        let Some(dir) = self.dir else {
            let d = Diagnostic::new(
                Code::TypeMismatch,
                "the built-in library cannot name files",
                expr.span,
                "a texture here",
            );
            return self.push(d);
        };
        let path = dir.join(name);
        if let Some(d) = crate::confine::refuse(self.root, &path, arg.span) {
            return self.push(d);
        }
        if !path.is_file() {
            let d = Diagnostic::new(
                Code::MissingFile,
                format!("texture file `{}` not found", path.display()),
                arg.span,
                "no such file",
            )
            .with_help("texture paths are relative to the `.phong` file that names them");
            return self.push(d);
        }
        // Its header, so that an image phongc cannot decode is reported here, not when a
        // scene is rendered.
        if let Err(e) = phongc_mesh::texture::texture_size(&path) {
            let d = Diagnostic::new(
                Code::MissingFile,
                format!("texture file cannot be used: {e}"),
                arg.span,
                "this file",
            )
            .with_help("phongc decodes PNG, JPEG and TGA images up to 8192 texels a side");
            return self.push(d);
        }
        Some(Value::Texture(
            TextureRef {
                path: Arc::from(path.as_path()),
                addressing,
                channel,
            },
            [1.0; 3],
        ))
    }

    fn binary(
        &mut self,
        op: BinaryOp,
        l: Value,
        r: Value,
        expr: &Expr,
        rhs: &Expr,
    ) -> Option<Value> {
        use BinaryOp::*;
        use Value::*;
        let (l_describe, r_describe) = (l.describe(), r.describe());
        let result = match (op, l, r) {
            (Div, _, Number(0.0)) => {
                let d = Diagnostic::new(
                    Code::ArithmeticError,
                    "division by zero",
                    rhs.span,
                    "this is zero",
                );
                return self.push(d);
            }
            (Add, Number(a), Number(b)) => Number(a + b),
            (Sub, Number(a), Number(b)) => Number(a - b),
            (Mul, Number(a), Number(b)) => Number(a * b),
            (Div, Number(a), Number(b)) => Number(a / b),
            (Mul, Number(s), Color(c)) | (Mul, Color(c), Number(s)) => Color(scale(c, s)),
            (Mul, Number(s), Vector(v)) | (Mul, Vector(v), Number(s)) => Vector(scale(v, s)),
            (Mul, Number(s), VertexColor(c)) | (Mul, VertexColor(c), Number(s)) => {
                VertexColor(scale(c, s))
            }
            (Mul, Color(a), VertexColor(b)) | (Mul, VertexColor(b), Color(a)) => {
                VertexColor(zip(a, b, |x, y| x * y))
            }
            (Mul, Number(s), Texture(path, c)) | (Mul, Texture(path, c), Number(s)) => {
                Texture(path, scale(c, s))
            }
            (Mul, Color(a), Texture(path, b)) | (Mul, Texture(path, b), Color(a)) => {
                Texture(path, zip(a, b, |x, y| x * y))
            }
            (Div, Texture(path, c), Number(s)) => Texture(path, scale(c, 1.0 / s)),
            (Div, Color(c), Number(s)) => Color(scale(c, 1.0 / s)),
            (Div, Vector(v), Number(s)) => Vector(scale(v, 1.0 / s)),
            (Div, VertexColor(c), Number(s)) => VertexColor(scale(c, 1.0 / s)),
            (Mul, Color(a), Color(b)) => Color(zip(a, b, |x, y| x * y)),
            (Add, Color(a), Color(b)) => Color(zip(a, b, |x, y| x + y)),
            (Sub, Color(a), Color(b)) => Color(zip(a, b, |x, y| x - y)),
            (Add, Vector(a), Vector(b)) => Vector(zip(a, b, |x, y| x + y)),
            (Sub, Vector(a), Vector(b)) => Vector(zip(a, b, |x, y| x - y)),
            _ => {
                let d = Diagnostic::new(
                    Code::TypeMismatch,
                    format!(
                        "cannot apply `{}` to {} and {}",
                        op.symbol(),
                        l_describe,
                        r_describe
                    ),
                    expr.span,
                    "unsupported operation",
                );
                return self.push(d);
            }
        };
        let finite = match result {
            Number(n) => n.is_finite(),
            Color(c) | Vector(c) | VertexColor(c) | Texture(_, c) => {
                c.iter().all(|x| x.is_finite())
            }
        };
        if !finite {
            let d = Diagnostic::new(
                Code::ArithmeticError,
                "constant expression overflows",
                expr.span,
                "the result is not a finite number",
            );
            return self.push(d);
        }
        Some(result)
    }

    /// A number.
    pub fn number(&mut self, expr: &Expr) -> Option<f64> {
        match self.value(expr)? {
            Value::Number(n) => Some(n),
            other => {
                let d = self.type_error("a number", other.describe(), expr);
                self.push(d);
                None
            }
        }
    }

    /// Reports `found` where a colour was expected; a vector gets the `rgb(…)` spelling.
    fn not_a_colour(&mut self, expected: &str, found: Value, expr: &Expr) {
        let d = self.type_error(expected, found.describe(), expr);
        let d = match found {
            Value::Vector(v) => d.with_help(format!(
                "write a colour as rgb({}, {}, {})",
                v[0], v[1], v[2]
            )),
            Value::Number(x) => d.with_help(format!(
                "a grey is rgb({x}, {x}, {x}); a number scales a colour, as in {x} * rgb(1, 1, 1)"
            )),
            _ => d,
        };
        self.diagnostics.push(d);
    }

    /// A colour (`rgb(…)`, possibly scaled); components must be ≥ 0.
    pub fn color(&mut self, expr: &Expr) -> Option<Rgb> {
        match self.value(expr)? {
            Value::Color(c) => self.non_negative(c, expr),
            other => {
                self.not_a_colour("a colour", other, expr);
                None
            }
        }
    }

    /// `normal_map("file.png")` (or with `clamp`): a tangent-space normal map.
    pub fn normal_map(&mut self, expr: &Expr) -> Option<crate::program::DataMap> {
        let ExprKind::Call { callee, args } = &expr.kind else {
            let d = self
                .type_error("a normal map", "not one", expr)
                .with_help("write normal = normal_map(\"file.png\")");
            self.diagnostics.push(d);
            return None;
        };
        if callee.name != "normal_map" {
            let d = Diagnostic::new(
                Code::UnknownFunction,
                format!("`normal` takes `normal_map(…)`, not `{}`", callee.name),
                callee.span,
                "expected normal_map",
            )
            .with_help("write normal = normal_map(\"file.png\")");
            self.diagnostics.push(d);
            return None;
        }
        match self.texture(args, expr)? {
            Value::Texture(t, _) => self.without_channel(t, "a normal map"),
            _ => None,
        }
    }

    /// `bump_map("h.png", scale)`, with `clamp` and a channel (red by default) after the
    /// scale if wanted: a height map.
    pub fn bump_map(&mut self, expr: &Expr) -> Option<crate::program::BumpMap> {
        let call = match &expr.kind {
            ExprKind::Call { callee, args } if callee.name == "bump_map" => Some(args),
            _ => None,
        };
        let Some(args) = call.filter(|a| (2..=4).contains(&a.len())) else {
            let d = Diagnostic::new(
                Code::TypeMismatch,
                "`bump` takes `bump_map(\"file.png\", scale)`",
                expr.span,
                "expected bump_map(file, scale)",
            )
            .with_help(
                "e.g. bump = bump_map(\"height.png\", 0.05), or with `, clamp` or a channel (`, luminance`) last",
            );
            self.diagnostics.push(d);
            return None;
        };
        let scale = self.number(&args[1]);
        let file: Vec<Expr> = std::iter::once(args[0].clone())
            .chain(args[2..].iter().cloned())
            .collect();
        let (map, channel) = match self.texture(&file, expr)? {
            Value::Texture(t, _) => {
                let channel = t.channel.map_or(Channel::Red, |(c, _)| c);
                (t.data_map(), channel)
            }
            _ => return None,
        };
        Some(crate::program::BumpMap {
            map,
            scale: scale?,
            channel,
        })
    }

    /// A number, or a number times `texture("m.png")` (a map read linearly, times the
    /// number; from the channel the call names, else from `default`): a shininess (red
    /// by default) or an alpha (alpha by default).
    pub fn number_or_scalar_map(
        &mut self,
        expr: &Expr,
        default: Channel,
    ) -> Option<(f64, Option<crate::program::ScalarMap>)> {
        let (n, map) = self.number_or_texture(expr)?;
        Some((
            n,
            map.map(|t| crate::program::ScalarMap {
                channel: t.channel.map_or(default, |(c, _)| c),
                map: t.data_map(),
            }),
        ))
    }

    /// The map of a data texture that reads the channels it needs (a normal or height
    /// map) or a colour map, which a call may not narrow to one: an error at the channel
    /// named, if any.
    fn without_channel(&mut self, t: TextureRef, what: &str) -> Option<crate::program::DataMap> {
        let Some((channel, span)) = t.channel else {
            return Some(t.data_map());
        };
        let d = Diagnostic::new(
            Code::TypeMismatch,
            format!(
                "{what} does not read a channel of its choosing: `{}` applies to an opacity, shininess or height map",
                channel.keyword()
            ),
            span,
            "a channel here",
        )
        .with_help(
            "remove the channel; an opacity, shininess or height map chooses one: `alpha = texture(\"mask.png\", red)`",
        );
        self.diagnostics.push(d);
        None
    }

    fn number_or_texture(&mut self, expr: &Expr) -> Option<(f64, Option<TextureRef>)> {
        match self.value(expr)? {
            Value::Number(n) => Some((n, None)),
            Value::Texture(t, [a, b, c]) if a == b && b == c => Some((a, Some(t))),
            other => {
                let d = self
                    .type_error(
                        "a number or a number times a texture",
                        other.describe(),
                        expr,
                    )
                    .with_help("e.g. 32, or 64 * texture(\"map.png\")");
                self.diagnostics.push(d);
                None
            }
        }
    }

    /// A colour or the vertex colour times a colour.
    pub fn coefficient(&mut self, expr: &Expr) -> Option<Coefficient> {
        match self.value(expr)? {
            Value::VertexColor(c) => self.non_negative(c, expr).map(Coefficient::VertexColor),
            Value::Texture(t, c) => {
                let scale = self.non_negative(c, expr)?;
                let map = self.without_channel(t, "a colour map")?;
                Some(Coefficient::Texture {
                    path: map.path,
                    scale,
                    addressing: map.addressing,
                })
            }
            Value::Color(c) => self.non_negative(c, expr).map(Coefficient::Constant),
            other => {
                self.not_a_colour("a colour, `vertex_color` or a texture", other, expr);
                None
            }
        }
    }

    fn non_negative(&mut self, c: Rgb, expr: &Expr) -> Option<Rgb> {
        if c.iter().any(|x| *x < 0.0) {
            let d = Diagnostic::new(
                Code::OutOfRange,
                "colour components must be ≥ 0",
                expr.span,
                format!("this is rgb({}, {}, {})", c[0], c[1], c[2]),
            );
            self.push(d);
            return None;
        }
        Some(c)
    }

    /// A vector `(x, y, z)`.
    pub fn vector(&mut self, expr: &Expr) -> Option<Vec3> {
        match self.value(expr)? {
            Value::Vector(v) => Some(v),
            other => {
                let d = self.type_error("a vector (x, y, z)", other.describe(), expr);
                self.push(d);
                None
            }
        }
    }

    /// A number, or a vector for per-axis values such as `scale`.
    pub fn number_or_vector(&mut self, expr: &Expr) -> Option<Vec3> {
        match self.value(expr)? {
            Value::Vector(v) => Some(v),
            Value::Number(n) => Some([n; 3]),
            other => {
                let d = self.type_error("a number or a vector", other.describe(), expr);
                self.push(d);
                None
            }
        }
    }

    /// A bare name.
    pub fn name(&mut self, expr: &Expr, what: &str) -> Option<Ident> {
        match &expr.kind {
            ExprKind::Name(name) => Some(Ident {
                name: name.clone(),
                span: expr.span,
            }),
            _ => {
                let d = Diagnostic::new(
                    Code::TypeMismatch,
                    format!("expected {what}"),
                    expr.span,
                    format!("expected {what}"),
                );
                self.push(d);
                None
            }
        }
    }

    /// One of a fixed set of named options.
    pub fn choice<T: Copy>(&mut self, expr: &Expr, options: &[(&str, T)]) -> Option<T> {
        let listing = options
            .iter()
            .map(|(n, _)| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ");
        let ident = self.name(expr, &format!("one of {listing}"))?;
        if let Some((_, value)) = options.iter().find(|(n, _)| *n == ident.name) {
            return Some(*value);
        }
        let help = closest_match(&ident.name, options.iter().map(|(n, _)| *n))
            .map(|s| format!("did you mean `{s}`?"))
            .unwrap_or_else(|| format!("expected one of {listing}"));
        self.diagnostics.push(
            Diagnostic::new(
                Code::UnknownOption,
                format!("unknown option `{}`", ident.name),
                ident.span,
                "not an option here",
            )
            .with_help(help),
        );
        None
    }

    /// A value the language writes as a keyword ([`Keyword`](crate::keywords::Keyword)).
    pub fn keyword<T: crate::keywords::Keyword>(&mut self, expr: &Expr) -> Option<T> {
        self.choice(expr, &T::table())
    }

    /// A list `[a, b, …]` of options.
    pub fn choice_list<T: Copy>(
        &mut self,
        expr: &Expr,
        options: &[(&str, T)],
    ) -> Option<Vec<(T, Expr)>> {
        let ExprKind::List(items) = &expr.kind else {
            let source = match &expr.kind {
                ExprKind::Name(name) => name.clone(),
                _ => "…".to_string(),
            };
            let d = Diagnostic::new(
                Code::TypeMismatch,
                "expected a list `[…]`",
                expr.span,
                "not a list",
            )
            .with_help(format!("write a list, even of one: [{source}]"));
            self.push(d);
            return None;
        };
        let chosen: Vec<_> = items
            .iter()
            .map(|item| self.choice(item, options).map(|v| (v, item.clone())))
            .collect();
        chosen.into_iter().collect()
    }
}
