//! The module being built: its types, uniform globals, named constants and helpers.

use crate::builder::FunctionBuilder;
use crate::guards;
use crate::types::Types;
use naga::Type;
use naga::{
    AddressSpace, Constant, Expression, Function, GlobalVariable, Handle, Literal,
    MemoryDecorations, Module, ResourceBinding, Span,
};
use phongc_plan::{Binding, BindingKind, BindingRef, Interface, MemberRef};

fn resource(
    module: &mut Module,
    binding: &Binding,
    space: AddressSpace,
    ty: Handle<Type>,
) -> Handle<GlobalVariable> {
    module.global_variables.append(
        GlobalVariable {
            name: Some(binding.name.to_string()),
            space,
            binding: Some(ResourceBinding {
                group: binding.group,
                binding: binding.binding,
            }),
            ty,
            init: None,
            memory_decorations: MemoryDecorations::empty(),
        },
        Span::UNDEFINED,
    )
}

pub(crate) struct ModuleContext {
    pub module: Module,
    pub types: Types,
    /// One global per binding of the interface, in the interface's order, so a
    /// [`BindingRef`] indexes it.
    globals: Vec<Handle<GlobalVariable>>,
    /// Built on first use, so a shader that normalizes nothing does not carry it.
    safe_normalize: Option<Handle<Function>>,
}

impl ModuleContext {
    /// The uniform global holding `member` and the member's index in its struct.
    pub fn member(&self, member: MemberRef) -> (Handle<GlobalVariable>, u32) {
        (self.globals[member.binding().index()], member.index())
    }

    /// The global declared for `binding`.
    pub fn binding(&self, binding: BindingRef) -> Handle<GlobalVariable> {
        self.globals[binding.index()]
    }

    /// Declares every binding of `interface`.
    pub fn for_interface(interface: &Interface) -> Self {
        let mut module = Module::default();
        let types = Types::new(&mut module.types);
        let globals = interface
            .bindings
            .iter()
            .map(|binding| match &binding.kind {
                BindingKind::Uniform(layout) => {
                    let ty = types.uniform_struct(&mut module.types, layout);
                    resource(&mut module, binding, AddressSpace::Uniform, ty)
                }
                BindingKind::Sampler => {
                    let ty = types.sampler(&mut module.types);
                    resource(&mut module, binding, AddressSpace::Handle, ty)
                }
                BindingKind::Texture(_) => {
                    let ty = types.texture_2d(&mut module.types);
                    resource(&mut module, binding, AddressSpace::Handle, ty)
                }
            })
            .collect();
        ModuleContext {
            module,
            types,
            globals,
            safe_normalize: None,
        }
    }

    /// `safe_normalize`, declared the first time it is asked for (before its callers, as
    /// naga requires, since callers are appended when they are finished).
    pub fn safe_normalize(&mut self) -> Handle<Function> {
        match self.safe_normalize {
            Some(f) => f,
            None => {
                let f = build_safe_normalize(&mut self.module, self.types);
                self.safe_normalize = Some(f);
                f
            }
        }
    }

    /// A named module-scope `f32` constant.
    pub fn scalar_constant(&mut self, name: &str, value: f32) -> Handle<Constant> {
        scalar_constant(&mut self.module, self.types, name, value)
    }

    /// A named module-scope `vec3<f32>` constant.
    pub fn vec3_constant(&mut self, name: &str, value: [f32; 3]) -> Handle<Constant> {
        if let Some(h) = existing(&self.module, name) {
            return h;
        }
        let components = value
            .iter()
            .map(|&v| literal(&mut self.module, v))
            .collect();
        let init = self.module.global_expressions.append(
            Expression::Compose {
                ty: self.types.vec3,
                components,
            },
            Span::UNDEFINED,
        );
        self.module.constants.append(
            Constant {
                name: Some(name.to_string()),
                ty: self.types.vec3,
                init,
            },
            Span::UNDEFINED,
        )
    }
}

fn literal(module: &mut Module, value: f32) -> Handle<Expression> {
    module
        .global_expressions
        .append(Expression::Literal(Literal::F32(value)), Span::UNDEFINED)
}

fn existing(module: &Module, name: &str) -> Option<Handle<Constant>> {
    module
        .constants
        .iter()
        .find(|(_, c)| c.name.as_deref() == Some(name))
        .map(|(h, _)| h)
}

/// A named `f32` constant, declared once per module however often it is asked for.
fn scalar_constant(module: &mut Module, types: Types, name: &str, value: f32) -> Handle<Constant> {
    if let Some(h) = existing(module, name) {
        return h;
    }
    let init = literal(module, value);
    module.constants.append(
        Constant {
            name: Some(name.to_string()),
            ty: types.f32,
            init,
        },
        Span::UNDEFINED,
    )
}

/// `fn safe_normalize(v: vec3<f32>) -> vec3<f32>`: see [`guards`].
fn build_safe_normalize(module: &mut Module, t: Types) -> Handle<Function> {
    use naga::BinaryOperator as Op;
    use naga::MathFunction as M;
    let min = scalar_constant(module, t, "MIN_COMPONENT", guards::MIN_COMPONENT);
    let max = scalar_constant(module, t, "MAX_FINITE", guards::MAX_COMPONENT);
    let mut f = FunctionBuilder::new("safe_normalize");
    let v = f.argument("v", t.vec3, None);
    f.set_result(t.vec3, None);
    let a = f.math1(M::Abs, v);
    let (ax, ay, az) = (f.component(a, 0), f.component(a, 1), f.component(a, 2));
    let m = f.math2(M::Max, ax, ay);
    let m = f.math2(M::Max, m, az);
    let m = f.name(m, "largest");
    let (min, max) = (f.constant(min), f.constant(max));
    let above = f.binary(Op::GreaterEqual, m, min);
    // Each component is compared, not the largest: which operand `max` returns for a NaN
    // is undefined in SPIR-V (lavapipe drops it). An ordered comparison with NaN is
    // false, so a NaN component makes the vector unusable on every driver.
    let max = f.splat3(max);
    let each_below = f.binary(Op::LessEqual, a, max);
    let below = f.append(naga::Expression::Relational {
        fun: naga::RelationalFunction::All,
        argument: each_below,
    });
    let usable = f.binary(Op::LogicalAnd, above, below);
    let usable = f.name(usable, "usable");
    let one = f.float(1.0);
    let divisor = f.select(usable, m, one);
    let one = f.float(1.0);
    let inverse = f.div(one, divisor);
    let scaled = f.mul(v, inverse);
    let scaled = f.name(scaled, "scaled");
    let length2 = f.dot(scaled, scaled);
    let inverse_length = f.math1(M::InverseSqrt, length2);
    let unit = f.mul(scaled, inverse_length);
    let zero = f.float(0.0);
    let zero = f.splat3(zero);
    let result = f.select(usable, unit, zero);
    let function = f.finish_returning(result);
    module.functions.append(function, Span::UNDEFINED)
}
