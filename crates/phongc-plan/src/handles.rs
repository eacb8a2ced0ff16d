//! Handles into a plan's [`Interface`], and the builder that declares the interface and
//! mints them.
//!
//! As with naga's `Handle<T>`, a handle is an index that only its arena's owner can make:
//! the plan declares a binding, member, input or varying and receives the handle in the
//! same step, so a handle always names something the interface declares. The lowering
//! follows handles and never searches the interface, so it has no "not found" case to
//! assert against.

use crate::fields::Field;
use crate::interface::{
    Binding, BindingKind, CAMERA_BINDING, CLAMP_SAMPLER_BINDING, GROUP, Interface,
    LIGHT_LISTS_BINDING, LIGHT_RECORDS_BINDING, LIGHTS_BINDING, MATERIAL_BINDING, RecordStorage,
    SAMPLER_BINDING, Varying, VaryingInterpolation, VaryingValue, VertexAttribute, VertexInput,
};
use crate::layout::{MemberType, StructLayout};
use crate::{Addressing, TextureSlot};

/// One of [`Interface::bindings`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BindingRef(u32);

impl BindingRef {
    /// Its position in [`Interface::bindings`].
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A member of one of the interface's uniform bindings.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct MemberRef {
    binding: BindingRef,
    index: u32,
}

impl MemberRef {
    /// The uniform binding it is a member of.
    pub fn binding(self) -> BindingRef {
        self.binding
    }

    /// Its index among that struct's members.
    pub fn index(self) -> u32 {
        self.index
    }
}

/// One of [`Interface::vertex_inputs`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct InputRef(u32);

impl InputRef {
    /// Its position in [`Interface::vertex_inputs`].
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One of [`Interface::varyings`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct VaryingRef(u32);

impl VaryingRef {
    /// Its position in [`Interface::varyings`] (and so in the vertex output after the clip
    /// position).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// The three uniform structs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Uniform {
    Camera,
    Lights,
    Material,
}

impl Uniform {
    fn binding(self) -> u32 {
        match self {
            Uniform::Camera => CAMERA_BINDING,
            Uniform::Lights => LIGHTS_BINDING,
            Uniform::Material => MATERIAL_BINDING,
        }
    }

    fn names(self) -> (&'static str, &'static str) {
        match self {
            Uniform::Camera => ("camera", "Camera"),
            Uniform::Lights => ("lights", "Lights"),
            Uniform::Material => ("material", "Material"),
        }
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Declared {
    Uniform(Uniform),
    Sampler(Addressing),
    Texture(TextureSlot, crate::Encoding),
    LightRecords(RecordStorage),
    LightLists,
}

/// A binding and, for a uniform, its members so far (empty for the others).
type DeclaredBinding = (Declared, Vec<(Field, MemberType)>);

/// Declares an interface item by item, each at most once: asking again for something
/// declared returns its handle. Items appear in the order they are first asked for, so
/// the plan asks in the interface's canonical order before it resolves the terms.
#[derive(Default)]
pub(crate) struct InterfaceBuilder {
    inputs: Vec<VertexAttribute>,
    varyings: Vec<(VaryingValue, VaryingInterpolation)>,
    bindings: Vec<DeclaredBinding>,
}

impl InterfaceBuilder {
    pub fn input(&mut self, attribute: VertexAttribute) -> InputRef {
        InputRef(position_or_push(&mut self.inputs, attribute, |&a| {
            a == attribute
        }))
    }

    pub fn varying(
        &mut self,
        value: VaryingValue,
        interpolation: VaryingInterpolation,
    ) -> VaryingRef {
        VaryingRef(position_or_push(
            &mut self.varyings,
            (value, interpolation),
            |&(v, _)| v == value,
        ))
    }

    pub fn member(&mut self, uniform: Uniform, field: Field, ty: MemberType) -> MemberRef {
        let binding = self.binding(Declared::Uniform(uniform));
        let members = &mut self.bindings[binding as usize].1;
        let index = position_or_push(members, (field, ty), |&(f, _)| f == field);
        MemberRef {
            binding: BindingRef(binding),
            index,
        }
    }

    pub fn sampler(&mut self, addressing: Addressing) -> BindingRef {
        BindingRef(self.binding(Declared::Sampler(addressing)))
    }

    pub fn texture(&mut self, slot: TextureSlot, encoding: crate::Encoding) -> BindingRef {
        BindingRef(self.binding(Declared::Texture(slot, encoding)))
    }

    pub fn light_records(&mut self, storage: RecordStorage) -> BindingRef {
        BindingRef(self.binding(Declared::LightRecords(storage)))
    }

    pub fn light_lists(&mut self) -> BindingRef {
        BindingRef(self.binding(Declared::LightLists))
    }

    fn binding(&mut self, declared: Declared) -> u32 {
        position_or_push(&mut self.bindings, (declared, Vec::new()), |(d, _)| {
            *d == declared
        })
    }

    /// The interface, with every uniform laid out.
    pub fn finish(self) -> Interface {
        let bindings = self
            .bindings
            .into_iter()
            .map(|(declared, members)| match declared {
                Declared::Uniform(uniform) => {
                    let (name, type_name) = uniform.names();
                    Binding {
                        group: GROUP,
                        binding: uniform.binding(),
                        name,
                        kind: BindingKind::Uniform(StructLayout::new(type_name, &members)),
                    }
                }
                Declared::Sampler(addressing) => Binding {
                    group: GROUP,
                    binding: match addressing {
                        Addressing::Repeat => SAMPLER_BINDING,
                        Addressing::ClampToEdge => CLAMP_SAMPLER_BINDING,
                    },
                    name: match addressing {
                        Addressing::Repeat => "texture_sampler",
                        Addressing::ClampToEdge => "clamp_sampler",
                    },
                    kind: BindingKind::Sampler(addressing),
                },
                Declared::Texture(slot, encoding) => Binding {
                    group: GROUP,
                    binding: slot.binding(),
                    name: slot.binding_name(),
                    kind: BindingKind::Texture(slot, encoding),
                },
                Declared::LightRecords(storage) => Binding {
                    group: GROUP,
                    binding: LIGHT_RECORDS_BINDING,
                    name: "light_records",
                    kind: BindingKind::LightRecords(storage),
                },
                Declared::LightLists => Binding {
                    group: GROUP,
                    binding: LIGHT_LISTS_BINDING,
                    name: "light_lists",
                    kind: BindingKind::LightLists,
                },
            })
            .collect();
        Interface {
            vertex_inputs: self.inputs.into_iter().map(VertexInput::of).collect(),
            varyings: self
                .varyings
                .into_iter()
                .enumerate()
                .map(|(i, (value, interpolation))| Varying::at(i as u32, value, interpolation))
                .collect(),
            bindings,
        }
    }
}

/// The position of the first item matching `is`, pushing `item` first if there is none.
fn position_or_push<T>(items: &mut Vec<T>, item: T, is: impl Fn(&T) -> bool) -> u32 {
    let index = match items.iter().position(is) {
        Some(index) => index,
        None => {
            items.push(item);
            items.len() - 1
        }
    };
    index as u32
}
