//! The handful of types every generated module uses.

use naga::{Handle, Scalar, Span, StructMember, Type, TypeInner, UniqueArena, VectorSize};
use phongc_plan::{MemberType, StructLayout, VertexFormat};

/// Handles of the basic types, inserted once per module.
#[derive(Clone, Copy)]
pub(crate) struct Types {
    pub f32: Handle<Type>,
    pub vec2: Handle<Type>,
    pub vec3: Handle<Type>,
    pub vec4: Handle<Type>,
    pub mat3: Handle<Type>,
    pub mat4: Handle<Type>,
}

fn insert(types: &mut UniqueArena<Type>, inner: TypeInner) -> Handle<Type> {
    types.insert(Type { name: None, inner }, Span::UNDEFINED)
}

impl Types {
    pub fn new(types: &mut UniqueArena<Type>) -> Self {
        let matrix = |size| TypeInner::Matrix {
            columns: size,
            rows: size,
            scalar: Scalar::F32,
        };
        Types {
            f32: insert(types, TypeInner::Scalar(Scalar::F32)),
            vec2: insert(
                types,
                TypeInner::Vector {
                    size: VectorSize::Bi,
                    scalar: Scalar::F32,
                },
            ),
            vec3: insert(
                types,
                TypeInner::Vector {
                    size: VectorSize::Tri,
                    scalar: Scalar::F32,
                },
            ),
            vec4: insert(
                types,
                TypeInner::Vector {
                    size: VectorSize::Quad,
                    scalar: Scalar::F32,
                },
            ),
            mat3: insert(types, matrix(VectorSize::Tri)),
            mat4: insert(types, matrix(VectorSize::Quad)),
        }
    }

    pub fn member(&self, ty: MemberType) -> Handle<Type> {
        match ty {
            MemberType::F32 => self.f32,
            MemberType::Vec3 => self.vec3,
            MemberType::Vec4 => self.vec4,
            MemberType::Mat3x3 => self.mat3,
            MemberType::Mat4x4 => self.mat4,
        }
    }

    /// The type of a vertex input or varying of `format`.
    pub fn vector(&self, format: VertexFormat) -> Handle<Type> {
        match format {
            VertexFormat::Float32x2 => self.vec2,
            VertexFormat::Float32x3 => self.vec3,
            VertexFormat::Float32x4 => self.vec4,
        }
    }

    /// `texture_2d<f32>`.
    pub fn texture_2d(&self, types: &mut UniqueArena<Type>) -> Handle<Type> {
        insert(
            types,
            TypeInner::Image {
                dim: naga::ImageDimension::D2,
                arrayed: false,
                class: naga::ImageClass::Sampled {
                    kind: naga::ScalarKind::Float,
                    multi: false,
                },
            },
        )
    }

    /// `bool`, inserted only by the shaders that use it (two-sided ones), so that every
    /// other module's type arena is as it was.
    pub fn boolean(&self, types: &mut UniqueArena<Type>) -> Handle<Type> {
        insert(types, TypeInner::Scalar(Scalar::BOOL))
    }

    /// `u32`, inserted only by the shaders that use it (dynamic lights).
    pub fn uint(&self, types: &mut UniqueArena<Type>) -> Handle<Type> {
        insert(types, TypeInner::Scalar(Scalar::U32))
    }

    /// `array<element>` (`count` None: sized at run time) with `stride`.
    pub fn array(
        &self,
        types: &mut UniqueArena<Type>,
        element: Handle<Type>,
        count: Option<u32>,
        stride: u32,
    ) -> Handle<Type> {
        let size = match count.and_then(std::num::NonZeroU32::new) {
            Some(n) => naga::ArraySize::Constant(n),
            None => naga::ArraySize::Dynamic,
        };
        insert(
            types,
            TypeInner::Array {
                base: element,
                size,
                stride,
            },
        )
    }

    /// A filtering `sampler`.
    pub fn sampler(&self, types: &mut UniqueArena<Type>) -> Handle<Type> {
        insert(types, TypeInner::Sampler { comparison: false })
    }

    /// The struct type of a uniform, with the plan's offsets.
    pub fn uniform_struct(
        &self,
        types: &mut UniqueArena<Type>,
        layout: &StructLayout,
    ) -> Handle<Type> {
        let members = layout
            .members
            .iter()
            .map(|m| StructMember {
                name: Some(m.name()),
                ty: self.member(m.ty),
                binding: None,
                offset: m.offset,
            })
            .collect();
        types.insert(
            Type {
                name: Some(layout.type_name.clone()),
                inner: TypeInner::Struct {
                    members,
                    span: layout.size,
                },
            },
            Span::UNDEFINED,
        )
    }
}
