use super::*;
use crate::parse;

/// Parses `text`, which must hold no error.
fn reparse(text: &str) -> File {
    let mut diagnostics = Vec::new();
    let file = parse(0, text, &mut diagnostics);
    assert!(diagnostics.is_empty(), "{text}\n{diagnostics:?}");
    file
}

/// The value of a constant expression, as the checker folds it.
fn value(e: &Expr) -> f64 {
    match &e.kind {
        ExprKind::Number(n) => *n,
        ExprKind::Negate(x) => -value(x),
        ExprKind::Binary { op, lhs, rhs } => {
            let (a, b) = (value(lhs), value(rhs));
            match op {
                BinaryOp::Add => a + b,
                BinaryOp::Sub => a - b,
                BinaryOp::Mul => a * b,
                BinaryOp::Div => a / b,
            }
        }
        _ => panic!("not arithmetic"),
    }
}

fn property(file: &File) -> &Expr {
    match &file.blocks[0].entries[0] {
        Entry::Property(p) => &p.value,
        Entry::Block(_) => panic!("a property"),
    }
}

#[test]
fn a_material_prints_as_a_person_writes_it() {
    let block = Block::new(BlockKind::Material, Some("leaf"))
        .with(
            "diffuse",
            Expr::binary(
                BinaryOp::Mul,
                Expr::rgb([0.5, 1.0, 0.25]),
                Expr::call("texture", vec![Expr::string("leaf.png")]),
            ),
        )
        .with("shininess", Expr::number(12.8))
        .with("alpha_cutoff", Expr::number(0.5));
    let mut printer = Printer::new();
    printer.comment("from leaf.mtl\n\nkept beside it");
    printer.block(&block).unwrap();
    assert_eq!(
        printer.finish(),
        "// from leaf.mtl\n//\n// kept beside it\nmaterial leaf {\n    diffuse = rgb(0.5, 1.0, 0.25) * texture(\"leaf.png\")\n    shininess = 12.8\n    alpha_cutoff = 0.5\n}\n"
    );
}

#[test]
fn nested_blocks_and_every_kind_of_value_read_back_the_same() {
    let scene = Block::new(BlockKind::Scene, Some("s"))
        .with("ambient", Expr::rgb([0.2, 0.2, 0.2]))
        .nest(Block::new(BlockKind::Camera, None).with("eye", Expr::vector([0.0, -2.0, 5.0])))
        .nest(
            Block::new(BlockKind::Object, Some("ball"))
                .with(
                    "mesh",
                    Expr::call("sphere", vec![Expr::number(48.0), Expr::number(24.0)]),
                )
                .with(
                    "lights",
                    Expr::list(vec![Expr::name("point"), Expr::name("spot")]),
                )
                .with("two_sided", Expr::boolean(true)),
        );
    let mut child = Block::new(BlockKind::Material, Some("ruby2"));
    child.parent = Some(Ident::new("ruby"));
    let file = File {
        blocks: vec![child, scene],
    };
    let text = print(&file).unwrap();
    assert_eq!(print(&reparse(&text)).unwrap(), text);
    assert!(
        text.starts_with("material ruby2 : ruby {\n}\n\nscene s {\n"),
        "{text}"
    );
    assert!(
        text.contains("\n    camera {\n        eye = (0.0, -2.0, 5.0)\n    }\n"),
        "{text}"
    );
}

#[test]
fn numbers_keep_every_digit_and_their_sign() {
    for n in [
        0.1,
        1.0 / 3.0,
        1e-300,
        5e-324,
        1.7976931348623157e308,
        128.0,
        -0.0,
        -2.5,
        0.614_24,
    ] {
        let file = File {
            blocks: vec![Block::new(BlockKind::Material, Some("m")).with("x", Expr::number(n))],
        };
        let text = print(&file).unwrap();
        let back = value(property(&reparse(&text)));
        assert_eq!(back.to_bits(), n.to_bits(), "{n:?} printed as {text}");
    }
}

/// A small linear congruential generator: the trees differ run to run only if the code does.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self, below: u64) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 33) % below
    }

    fn expr(&mut self, depth: u32) -> Expr {
        let ops = [BinaryOp::Add, BinaryOp::Sub, BinaryOp::Mul, BinaryOp::Div];
        match if depth == 0 { 0 } else { self.next(4) } {
            0 => {
                let n = self.next(2000) as f64 / 7.0 - 100.0;
                Expr::number(n)
            }
            1 => Expr::synthetic(ExprKind::Negate(Box::new(self.expr(depth - 1)))),
            _ => {
                let op = ops[self.next(4) as usize];
                Expr::binary(op, self.expr(depth - 1), self.expr(depth - 1))
            }
        }
    }
}

#[test]
fn arithmetic_reads_back_with_its_value_and_its_shape() {
    let mut random = Lcg(0x5eed);
    for _ in 0..2000 {
        let e = random.expr(5);
        let file = File {
            blocks: vec![Block::new(BlockKind::Material, Some("m")).with("x", e.clone())],
        };
        let text = print(&file).unwrap();
        let parsed = reparse(&text);
        let (want, got) = (value(&e), value(property(&parsed)));
        assert!(
            want.to_bits() == got.to_bits() || (want.is_nan() && got.is_nan()),
            "{text}: {want} != {got}"
        );
        assert_eq!(print(&parsed).unwrap(), text, "printing is a fixpoint");
    }
}

#[test]
fn what_the_language_cannot_write_is_refused_whole() {
    let refused = |value: Expr| {
        let mut printer = Printer::new();
        let err = printer.block(&Block::new(BlockKind::Material, Some("m")).with("x", value));
        (err.err(), printer.finish())
    };
    assert_eq!(
        refused(Expr::string("a\"b.png")),
        (Some(PrintError::Text("a\"b.png".into())), String::new())
    );
    assert_eq!(
        refused(Expr::string("a\nb")).0,
        Some(PrintError::Text("a\nb".into()))
    );
    assert_eq!(
        refused(Expr::number(f64::NAN))
            .0
            .map(|e| matches!(e, PrintError::Number(_))),
        Some(true)
    );
    assert_eq!(
        refused(Expr::number(f64::INFINITY)).0,
        Some(PrintError::Number(f64::INFINITY))
    );
    assert_eq!(
        refused(Expr::name("two words")).0,
        Some(PrintError::Name("two words".into()))
    );
    assert_eq!(
        refused(Expr::name("1st")).0,
        Some(PrintError::Name("1st".into()))
    );
    assert_eq!(
        refused(Expr::synthetic(ExprKind::Tuple(vec![Expr::number(1.0)]))).0,
        Some(PrintError::ShortTuple)
    );
    let long = "n".repeat(MAX_IDENTIFIER_BYTES + 1);
    assert_eq!(
        Printer::new().block(&Block::new(BlockKind::Material, Some(&long))),
        Err(PrintError::Name(long))
    );
}
