use crate::Span;

/// How serious a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// The program is legal but probably not what was meant.
    Warning,
    /// The program is rejected; no output is produced.
    Error,
}

macro_rules! codes {
    ($( $variant:ident = $code:literal, $severity:ident, $summary:literal; )*) => {
        /// The stable code of every diagnostic kind; `docs/errors.md` explains each one.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Code {
            $( #[doc = $summary] $variant, )*
        }

        impl Code {
            /// Every code, in numeric order.
            pub const ALL: &'static [Code] = &[$(Code::$variant),*];

            /// The code as printed, e.g. `E0004`.
            pub fn as_str(self) -> &'static str {
                match self { $(Code::$variant => $code,)* }
            }

            /// Whether diagnostics with this code are errors or warnings.
            pub fn severity(self) -> Severity {
                match self { $(Code::$variant => Severity::$severity,)* }
            }

            /// A one-line description of the kind of problem.
            pub fn summary(self) -> &'static str {
                match self { $(Code::$variant => $summary,)* }
            }
        }
    };
}

codes! {
    UnexpectedCharacter = "E0001", Error, "a character that cannot start any token";
    Unterminated = "E0002", Error, "a block comment or string that is never closed";
    InvalidNumber = "E0003", Error, "a number literal that is malformed or not a finite f64";
    Syntax = "E0004", Error, "a token where the grammar expects something else";
    UnknownProperty = "E0005", Error, "a property name that this kind of block does not have";
    TypeMismatch = "E0006", Error, "a value of the wrong type, or an operator applied to types it does not take";
    MissingProperty = "E0007", Error, "a required property that is not set";
    DuplicateProperty = "E0008", Error, "a property set twice in one block";
    DuplicateDefinition = "E0009", Error, "two definitions with the same name";
    UnknownName = "E0010", Error, "a reference to a material that is not defined";
    InheritanceCycle = "E0011", Error, "materials that inherit from each other in a cycle";
    OutOfRange = "E0012", Error, "a value outside the range the property allows";
    ConflictingProperties = "E0013", Error, "properties that cannot be set together";
    TooManyLights = "E0014", Error, "more than 8 lights in one shader or scene";
    ArithmeticError = "E0015", Error, "a constant expression that divides by zero or overflows";
    UnknownOption = "E0016", Error, "a value that is not one of the property's options";
    UnknownBlock = "E0017", Error, "a block keyword that the language does not have here";
    UnknownFunction = "E0018", Error, "a call to a constructor the language does not have";
    WrongArgumentCount = "E0019", Error, "a constructor called with the wrong number of arguments";
    LimitExceeded = "E0020", Error, "an input beyond one of phongc's limits (size, nesting, name length, inheritance depth)";
    MissingFile = "E0021", Error, "a file the program names (a texture or a mesh) that does not exist or cannot be read";
    MalformedMesh = "E0022", Error, "an OBJ mesh file that does not parse, has non-finite or out-of-range numbers or indices, or holds no faces";
    MalformedMaterialLibrary = "E0023", Error, "an MTL material library that is missing, cannot be read or does not parse, or lacks a material the mesh uses";
    ShininessAboveRange = "W0001", Warning, "a shininess above OpenGL's 0..128 range";
    NoEffect = "W0002", Warning, "a property that has no effect on the output";
    IgnoredMeshElements = "W0003", Warning, "OBJ elements that are not drawn (polylines, points, free-form geometry, unknown statements)";
    Suspicious = "W0004", Warning, "a legal value that is probably a mistake: a field of view in radians, a lit shader without lights, an all-black material";
    MaterialLibraryNotApplied = "W0005", Warning, "what an MTL material library says that phongc reads but does not apply, or reads in one of two ways";
}

/// One labelled span in a diagnostic.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    /// What the label points at.
    pub span: Span,
    /// The text printed beside the span.
    pub message: String,
}

impl Label {
    /// A label at `span` that reads `message`.
    pub fn new(span: Span, message: impl Into<String>) -> Self {
        Label {
            span,
            message: message.into(),
        }
    }
}

/// A problem found in a program, reported rustc-style.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// The stable kind of problem.
    pub code: Code,
    /// The headline.
    pub message: String,
    /// The span the problem is at.
    pub primary: Label,
    /// Related places, e.g. the first definition of a duplicate.
    pub secondary: Vec<Label>,
    /// A suggestion for fixing it.
    pub help: Option<String>,
}

impl Diagnostic {
    /// A diagnostic of kind `code` at `span`, labelled `label`.
    pub fn new(
        code: Code,
        message: impl Into<String>,
        span: Span,
        label: impl Into<String>,
    ) -> Self {
        Diagnostic {
            code,
            message: message.into(),
            primary: Label {
                span,
                message: label.into(),
            },
            secondary: Vec::new(),
            help: None,
        }
    }

    /// Adds a help line.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// Adds a help line if there is one.
    pub fn with_optional_help(mut self, help: Option<String>) -> Self {
        self.help = help;
        self
    }

    /// Adds a secondary label.
    pub fn with_label(mut self, span: Span, message: impl Into<String>) -> Self {
        self.secondary.push(Label::new(span, message));
        self
    }

    /// Error or warning, from the code.
    pub fn severity(&self) -> Severity {
        self.code.severity()
    }

    /// The diagnostic in codespan-reporting's form, for rendering.
    pub fn to_codespan(&self) -> codespan_reporting::diagnostic::Diagnostic<crate::FileId> {
        use codespan_reporting::diagnostic as cs;
        let base = match self.severity() {
            Severity::Error => cs::Diagnostic::error(),
            Severity::Warning => cs::Diagnostic::warning(),
        };
        let mut labels = vec![
            cs::Label::primary(self.primary.span.file, self.primary.span.range())
                .with_message(&self.primary.message),
        ];
        labels.extend(
            self.secondary.iter().map(|l| {
                cs::Label::secondary(l.span.file, l.span.range()).with_message(&l.message)
            }),
        );
        let notes = self.help.iter().map(|h| format!("help: {h}")).collect();
        base.with_code(self.code.as_str())
            .with_message(&self.message)
            .with_labels(labels)
            .with_notes(notes)
    }
}
