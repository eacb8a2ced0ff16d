//! Uniform struct layout by WGSL's rules (`uniform` address space), which naga also applies.

/// The types a uniform member may have.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MemberType {
    /// `f32`
    F32,
    /// `vec3<f32>`
    Vec3,
    /// `vec4<f32>`
    Vec4,
    /// `mat3x3<f32>` (three 16-byte columns)
    Mat3x3,
    /// `mat4x4<f32>`
    Mat4x4,
}

impl MemberType {
    /// Size in bytes.
    pub fn size(self) -> u32 {
        match self {
            MemberType::F32 => 4,
            MemberType::Vec3 => 12,
            MemberType::Vec4 => 16,
            MemberType::Mat3x3 => 48,
            MemberType::Mat4x4 => 64,
        }
    }

    /// Alignment in bytes.
    pub fn align(self) -> u32 {
        match self {
            MemberType::F32 => 4,
            _ => 16,
        }
    }

    /// The WGSL spelling.
    pub fn wgsl(self) -> &'static str {
        match self {
            MemberType::F32 => "f32",
            MemberType::Vec3 => "vec3<f32>",
            MemberType::Vec4 => "vec4<f32>",
            MemberType::Mat3x3 => "mat3x3<f32>",
            MemberType::Mat4x4 => "mat4x4<f32>",
        }
    }
}

use crate::Field;

/// One member of a uniform struct, at its byte offset.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Member {
    /// Which member it is; its name in the generated code is `field.name()`.
    pub field: Field,
    /// Its type.
    pub ty: MemberType,
    /// Byte offset from the start of the struct.
    pub offset: u32,
}

/// A uniform struct with every member placed.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct StructLayout {
    /// The struct's type name in the generated code.
    pub type_name: String,
    /// Its members in order.
    pub members: Vec<Member>,
    /// Total size, a multiple of `align`.
    pub size: u32,
    /// The largest member alignment.
    pub align: u32,
}

fn round_up(value: u32, align: u32) -> u32 {
    value.div_ceil(align) * align
}

impl Member {
    /// Its name in the generated code.
    pub fn name(&self) -> String {
        self.field.name()
    }
}

impl StructLayout {
    /// Lays `members` out in order.
    pub fn new(type_name: &str, members: &[(Field, MemberType)]) -> Self {
        let mut offset = 0;
        let mut align = 4;
        let members = members
            .iter()
            .map(|&(field, ty)| {
                let placed = round_up(offset, ty.align());
                offset = placed + ty.size();
                align = align.max(ty.align());
                Member {
                    field,
                    ty,
                    offset: placed,
                }
            })
            .collect();
        StructLayout {
            type_name: type_name.to_string(),
            members,
            size: round_up(offset, align),
            align,
        }
    }

    /// The member `field`, with its index, if the struct has it.
    pub fn member(&self, field: Field) -> Option<(u32, &Member)> {
        self.members
            .iter()
            .enumerate()
            .find(|(_, m)| m.field == field)
            .map(|(i, m)| (i as u32, m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::MaterialField;

    #[test]
    fn vec3_then_f32_packs_into_one_slot() {
        let layout = StructLayout::new(
            "M",
            &[
                (Field::Material(MaterialField::Emissive), MemberType::Vec3),
                (Field::Material(MaterialField::Shininess), MemberType::F32),
                (Field::Material(MaterialField::Ambient), MemberType::Vec3),
            ],
        );
        let offsets: Vec<u32> = layout.members.iter().map(|m| m.offset).collect();
        assert_eq!(offsets, [0, 12, 16]);
        assert_eq!(layout.size, 32);
    }

    #[test]
    fn matrices_are_16_aligned() {
        let layout = StructLayout::new(
            "C",
            &[
                (Field::Material(MaterialField::Model), MemberType::F32),
                (
                    Field::Camera(crate::CameraField::NormalMatrix),
                    MemberType::Mat3x3,
                ),
            ],
        );
        assert_eq!(layout.members[1].offset, 16);
        assert_eq!(layout.size, 64);
    }
}
