//! Appending expressions and statements to a `naga::Function` with correct `Emit` ranges.

use naga::{
    BinaryOperator as Op, Block, Expression, Function, FunctionArgument, Handle, Literal,
    MathFunction, Span, Statement, SwizzleComponent, Type, VectorSize,
};

/// Builds one function's body: straight-line code, and `if` blocks for the uber-shader.
///
/// naga requires every expression that is not "pre-emitted" (literals, arguments, globals…)
/// to be covered by an `Emit` statement before it is used; this builder opens an emit range
/// when such an expression is appended and closes it before anything that breaks it.
/// Values computed inside an `if` block are only in scope there: results leave it through
/// local variables.
pub(crate) struct FunctionBuilder {
    function: Function,
    body: Block,
    emit_start: Option<usize>,
}

impl FunctionBuilder {
    pub fn new(name: &str) -> Self {
        FunctionBuilder {
            function: Function {
                name: Some(name.to_string()),
                ..Function::default()
            },
            body: Block::new(),
            emit_start: None,
        }
    }

    /// Declares the next argument and returns the expression that reads it.
    pub fn argument(
        &mut self,
        name: &str,
        ty: Handle<Type>,
        binding: Option<naga::Binding>,
    ) -> Handle<Expression> {
        let index = self.function.arguments.len() as u32;
        self.function.arguments.push(FunctionArgument {
            name: Some(name.to_string()),
            ty,
            binding,
        });
        self.append(Expression::FunctionArgument(index))
    }

    pub fn set_result(&mut self, ty: Handle<Type>, binding: Option<naga::Binding>) {
        self.function.result = Some(naga::FunctionResult { ty, binding });
    }

    fn flush(&mut self) {
        if let Some(start) = self.emit_start.take() {
            let range = self.function.expressions.range_from(start);
            self.body.push(Statement::Emit(range), Span::UNDEFINED);
        }
    }

    pub fn append(&mut self, expression: Expression) -> Handle<Expression> {
        if expression.needs_pre_emit() {
            self.flush();
        } else if self.emit_start.is_none() {
            self.emit_start = Some(self.function.expressions.len());
        }
        self.function
            .expressions
            .append(expression, Span::UNDEFINED)
    }

    /// Gives `value` a name, so the output declares it as a named `let`.
    pub fn name(&mut self, value: Handle<Expression>, name: &str) -> Handle<Expression> {
        self.function
            .named_expressions
            .insert(value, name.to_string());
        value
    }

    pub fn float(&mut self, value: f32) -> Handle<Expression> {
        self.append(Expression::Literal(Literal::F32(value)))
    }

    pub fn binary(
        &mut self,
        op: Op,
        left: Handle<Expression>,
        right: Handle<Expression>,
    ) -> Handle<Expression> {
        self.append(Expression::Binary { op, left, right })
    }

    pub fn add(&mut self, a: Handle<Expression>, b: Handle<Expression>) -> Handle<Expression> {
        self.binary(Op::Add, a, b)
    }

    pub fn sub(&mut self, a: Handle<Expression>, b: Handle<Expression>) -> Handle<Expression> {
        self.binary(Op::Subtract, a, b)
    }

    pub fn mul(&mut self, a: Handle<Expression>, b: Handle<Expression>) -> Handle<Expression> {
        self.binary(Op::Multiply, a, b)
    }

    pub fn div(&mut self, a: Handle<Expression>, b: Handle<Expression>) -> Handle<Expression> {
        self.binary(Op::Divide, a, b)
    }

    pub fn negate(&mut self, a: Handle<Expression>) -> Handle<Expression> {
        self.append(Expression::Unary {
            op: naga::UnaryOperator::Negate,
            expr: a,
        })
    }

    pub fn math(
        &mut self,
        fun: MathFunction,
        arg: Handle<Expression>,
        arg1: Option<Handle<Expression>>,
        arg2: Option<Handle<Expression>>,
    ) -> Handle<Expression> {
        self.append(Expression::Math {
            fun,
            arg,
            arg1,
            arg2,
            arg3: None,
        })
    }

    pub fn math1(&mut self, fun: MathFunction, a: Handle<Expression>) -> Handle<Expression> {
        self.math(fun, a, None, None)
    }

    pub fn math2(
        &mut self,
        fun: MathFunction,
        a: Handle<Expression>,
        b: Handle<Expression>,
    ) -> Handle<Expression> {
        self.math(fun, a, Some(b), None)
    }

    pub fn dot(&mut self, a: Handle<Expression>, b: Handle<Expression>) -> Handle<Expression> {
        self.math2(MathFunction::Dot, a, b)
    }

    /// `select(reject, accept, condition)`: no arithmetic on the rejected value reaches the result.
    pub fn select(
        &mut self,
        condition: Handle<Expression>,
        accept: Handle<Expression>,
        reject: Handle<Expression>,
    ) -> Handle<Expression> {
        self.append(Expression::Select {
            condition,
            accept,
            reject,
        })
    }

    pub fn splat3(&mut self, value: Handle<Expression>) -> Handle<Expression> {
        self.append(Expression::Splat {
            size: VectorSize::Tri,
            value,
        })
    }

    pub fn splat2(&mut self, value: Handle<Expression>) -> Handle<Expression> {
        self.append(Expression::Splat {
            size: VectorSize::Bi,
            value,
        })
    }

    /// The screen-space derivative of `expr` along `axis`, fine or coarse as the device
    /// chooses (WGSL's `dpdx`, `dpdy`).
    pub fn derivative(
        &mut self,
        axis: naga::DerivativeAxis,
        expr: Handle<Expression>,
    ) -> Handle<Expression> {
        self.append(Expression::Derivative {
            axis,
            ctrl: naga::DerivativeControl::None,
            expr,
        })
    }

    pub fn component(&mut self, base: Handle<Expression>, index: u32) -> Handle<Expression> {
        self.append(Expression::AccessIndex { base, index })
    }

    pub fn xyz(&mut self, vector: Handle<Expression>) -> Handle<Expression> {
        use SwizzleComponent::*;
        self.append(Expression::Swizzle {
            size: VectorSize::Tri,
            vector,
            pattern: [X, Y, Z, X],
        })
    }

    pub fn compose(
        &mut self,
        ty: Handle<Type>,
        components: Vec<Handle<Expression>>,
    ) -> Handle<Expression> {
        self.append(Expression::Compose { ty, components })
    }

    pub fn global(&mut self, global: Handle<naga::GlobalVariable>) -> Handle<Expression> {
        self.append(Expression::GlobalVariable(global))
    }

    pub fn constant(&mut self, constant: Handle<naga::Constant>) -> Handle<Expression> {
        self.append(Expression::Constant(constant))
    }

    /// Loads member `index` of a uniform struct global.
    pub fn load_member(
        &mut self,
        global: Handle<naga::GlobalVariable>,
        index: u32,
    ) -> Handle<Expression> {
        let pointer = self.global(global);
        let member = self.component(pointer, index);
        self.append(Expression::Load { pointer: member })
    }

    /// `base[index]` with a run-time index.
    pub fn access(
        &mut self,
        base: Handle<Expression>,
        index: Handle<Expression>,
    ) -> Handle<Expression> {
        self.append(Expression::Access { base, index })
    }

    pub fn load(&mut self, pointer: Handle<Expression>) -> Handle<Expression> {
        self.append(Expression::Load { pointer })
    }

    /// Stores `value` through `pointer`.
    pub fn store(&mut self, pointer: Handle<Expression>, value: Handle<Expression>) {
        self.flush();
        self.body
            .push(Statement::Store { pointer, value }, Span::UNDEFINED);
    }

    /// Declares a function-local variable and returns its pointer.
    pub fn local(&mut self, name: &str, ty: Handle<Type>) -> Handle<Expression> {
        let variable = self.function.local_variables.append(
            naga::LocalVariable {
                name: Some(name.to_string()),
                ty,
                init: None,
            },
            Span::UNDEFINED,
        );
        self.append(Expression::LocalVariable(variable))
    }

    /// `discard`: the fragment writes nothing.
    pub fn discard(&mut self) {
        self.flush();
        self.body.push(Statement::Kill, Span::UNDEFINED);
    }

    /// `if condition { accept }`: what `accept` appends goes into the block.
    pub fn if_then(&mut self, condition: Handle<Expression>, accept: impl FnOnce(&mut Self)) {
        self.if_else(condition, accept, |_| {});
    }

    /// `if condition { accept } else { reject }`.
    pub fn if_else(
        &mut self,
        condition: Handle<Expression>,
        accept: impl FnOnce(&mut Self),
        reject: impl FnOnce(&mut Self),
    ) {
        self.flush();
        let parent = std::mem::take(&mut self.body);
        accept(self);
        self.flush();
        let accept = std::mem::take(&mut self.body);
        reject(self);
        self.flush();
        let reject = std::mem::replace(&mut self.body, parent);
        self.body.push(
            Statement::If {
                condition,
                accept,
                reject,
            },
            Span::UNDEFINED,
        );
    }

    /// `var name: ty = start; loop { if name >= end { break; } body(name); name += 1; }`
    /// over `u32`s: `body` gets the builder and the index, and what it appends goes into
    /// the loop. Values leave it through local variables.
    pub fn counted_loop<S>(
        state: &mut S,
        builder: impl Fn(&mut S) -> &mut Self,
        (name, ty): (&str, Handle<Type>),
        (start, end): (Handle<Expression>, Handle<Expression>),
        body: impl FnOnce(&mut S, Handle<Expression>),
    ) {
        let f = builder(state);
        let cursor = f.local(name, ty);
        f.store(cursor, start);
        f.flush();
        let parent = std::mem::take(&mut f.body);
        let index = f.load(cursor);
        let done = f.binary(Op::GreaterEqual, index, end);
        f.flush();
        let mut exit = Block::new();
        exit.push(Statement::Break, Span::UNDEFINED);
        f.body.push(
            Statement::If {
                condition: done,
                accept: exit,
                reject: Block::new(),
            },
            Span::UNDEFINED,
        );
        body(state, index);
        let f = builder(state);
        let one = f.append(Expression::Literal(Literal::U32(1)));
        let next = f.add(index, one);
        f.store(cursor, next);
        f.flush();
        let body = std::mem::replace(&mut f.body, parent);
        f.body.push(
            Statement::Loop {
                body,
                continuing: Block::new(),
                break_if: None,
            },
            Span::UNDEFINED,
        );
    }

    /// `if condition { accept }` where `accept` works on `state`, which holds the builder
    /// (`builder` finds it): what it appends goes into the block.
    pub fn if_with<S>(
        state: &mut S,
        builder: impl Fn(&mut S) -> &mut Self,
        condition: Handle<Expression>,
        accept: impl FnOnce(&mut S),
    ) {
        let f = builder(state);
        f.flush();
        let parent = std::mem::take(&mut f.body);
        accept(state);
        let f = builder(state);
        f.flush();
        let accept = std::mem::replace(&mut f.body, parent);
        f.body.push(
            Statement::If {
                condition,
                accept,
                reject: Block::new(),
            },
            Span::UNDEFINED,
        );
    }

    /// A `u32` literal.
    pub fn uint(&mut self, value: u32) -> Handle<Expression> {
        self.append(Expression::Literal(Literal::U32(value)))
    }

    /// `u32(value)` of an `f32` (0 for negatives and NaN on every target's rules).
    pub fn uint_of(&mut self, value: Handle<Expression>) -> Handle<Expression> {
        self.append(Expression::As {
            expr: value,
            kind: naga::ScalarKind::Uint,
            convert: Some(4),
        })
    }

    pub fn finish(mut self) -> Function {
        self.flush();
        self.function.body = self.body;
        self.function
    }

    /// Calls `function` and returns its result.
    pub fn call(
        &mut self,
        function: Handle<Function>,
        arguments: Vec<Handle<Expression>>,
    ) -> Handle<Expression> {
        self.flush();
        // A call's result is produced by the `Call` statement, never by an `Emit`.
        let result = self
            .function
            .expressions
            .append(Expression::CallResult(function), Span::UNDEFINED);
        self.body.push(
            Statement::Call {
                function,
                arguments,
                result: Some(result),
            },
            Span::UNDEFINED,
        );
        result
    }

    pub fn finish_returning(mut self, value: Handle<Expression>) -> Function {
        self.flush();
        self.body
            .push(Statement::Return { value: Some(value) }, Span::UNDEFINED);
        self.finish()
    }
}
