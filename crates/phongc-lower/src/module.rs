//! The module being built: its types, uniform globals, named constants and helpers.

use crate::types::Types;
use naga::Type;
use naga::{
    AddressSpace, Constant, Expression, GlobalVariable, Handle, Literal, MemoryDecorations, Module,
    ResourceBinding, Span,
};
use phongc_plan::{Binding, BindingKind, BindingRef, Interface, MemberRef, RecordStorage};

fn read_only_storage() -> AddressSpace {
    AddressSpace::Storage {
        access: naga::StorageAccess::LOAD,
    }
}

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
                BindingKind::Sampler(_) => {
                    let ty = types.sampler(&mut module.types);
                    resource(&mut module, binding, AddressSpace::Handle, ty)
                }
                BindingKind::Texture(..) => {
                    let ty = types.texture_2d(&mut module.types);
                    resource(&mut module, binding, AddressSpace::Handle, ty)
                }
                BindingKind::LightRecords(storage) => {
                    let layout = phongc_plan::light_record_layout();
                    let record = types.uniform_struct(&mut module.types, &layout);
                    match storage {
                        RecordStorage::Storage => {
                            let ty = types.array(&mut module.types, record, None, layout.size);
                            resource(&mut module, binding, read_only_storage(), ty)
                        }
                        RecordStorage::Uniform => {
                            let capacity = phongc_plan::UNIFORM_RECORD_CAPACITY;
                            let array =
                                types.array(&mut module.types, record, Some(capacity), layout.size);
                            let ty = module.types.insert(
                                Type {
                                    name: Some("LightRecords".to_string()),
                                    inner: naga::TypeInner::Struct {
                                        members: vec![naga::StructMember {
                                            name: Some("records".to_string()),
                                            ty: array,
                                            binding: None,
                                            offset: 0,
                                        }],
                                        span: capacity * layout.size,
                                    },
                                },
                                Span::UNDEFINED,
                            );
                            resource(&mut module, binding, AddressSpace::Uniform, ty)
                        }
                    }
                }
                BindingKind::LightLists => {
                    let uint = types.uint(&mut module.types);
                    let ty = types.array(&mut module.types, uint, None, 4);
                    resource(&mut module, binding, read_only_storage(), ty)
                }
            })
            .collect();
        ModuleContext {
            module,
            types,
            globals,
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
