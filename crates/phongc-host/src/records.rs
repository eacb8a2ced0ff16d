//! Lights as a dynamic shader reads them (docs/language.md, "Lights at run time"): one 96-byte record per light, the
//! layout of the manifest's `dynamic_lights.record`, written into a storage buffer (WGSL,
//! SPIR-V, MSL, HLSL) or a uniform block of fixed capacity (GLSL).

use crate::frame;

/// One light's record: six `vec4<f32>`s, in the shader's member order. The one
/// definition: phongc-plan lays out the shaders' `LightRecord` from its members
/// (`LightRecordField`, each checked against this struct's offsets) and phongc-build's
/// generated `lights` module re-exports this type and its writers.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LightRecord {
    /// xyz: where a point or spot light is, or a directional light's L; w: 1 for a light
    /// at a position, 0 for a directional one.
    pub position: [f32; 4],
    /// rgb: the ambient colour (reflected by ka).
    pub ambient: [f32; 4],
    /// rgb: the diffuse colour; w: cos(cutoff) of the cone.
    pub diffuse: [f32; 4],
    /// rgb: the specular colour; w: the cone's exponent.
    pub specular: [f32; 4],
    /// xyz: (constant, linear, quadratic) attenuation; w: the range.
    pub attenuation: [f32; 4],
    /// xyz: the cone's unit axis.
    pub spot_direction: [f32; 4],
}

/// A light's ambient, diffuse and specular colours.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightColors {
    /// GL_AMBIENT.
    pub ambient: [f64; 3],
    /// GL_DIFFUSE.
    pub diffuse: [f64; 3],
    /// GL_SPECULAR.
    pub specular: [f64; 3],
}

impl LightColors {
    /// `color = c`: diffuse and specular c, ambient black.
    pub fn single(color: [f64; 3]) -> Self {
        LightColors {
            ambient: [0.0; 3],
            diffuse: color,
            specular: color,
        }
    }

    /// The largest channel of the three colours summed: what bounds the light's term
    /// before attenuation ([`crate::range`]).
    pub fn brightest(&self) -> f64 {
        (0..3)
            .map(|i| {
                self.ambient[i].max(0.0) + self.diffuse[i].max(0.0) + self.specular[i].max(0.0)
            })
            .fold(0.0, f64::max)
    }
}

/// A spot light's cone, as the language gives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cone {
    /// The axis (any non-zero length).
    pub direction: [f64; 3],
    /// Half the cone's angle, in degrees.
    pub cutoff_degrees: f64,
    /// The falloff towards the edge.
    pub exponent: f64,
}

/// The range a record holds for a light that reaches everywhere: larger than any
/// distance in a scene (coordinates are bounded by 1e9), and finite, as every uniform is.
pub const UNBOUNDED_RANGE: f32 = f32::MAX;

fn vec4(v: [f64; 3], w: f64) -> [f32; 4] {
    [v[0] as f32, v[1] as f32, v[2] as f32, w as f32]
}

impl LightRecord {
    /// A directional light shining along `direction`.
    pub fn directional(direction: [f64; 3], colors: LightColors) -> Self {
        let (cos_cutoff, exponent) = frame::spot_cone(None);
        LightRecord {
            position: vec4(frame::to_light(direction), 0.0),
            ambient: vec4(colors.ambient, 0.0),
            diffuse: vec4(colors.diffuse, cos_cutoff),
            specular: vec4(colors.specular, exponent),
            // L is unit, so the distance the shader finds is 1: (1, 0, 0) attenuates by 1.
            attenuation: [1.0, 0.0, 0.0, UNBOUNDED_RANGE],
            spot_direction: [0.0; 4],
        }
    }

    /// A point light at `position` (a spot light with `cone`), attenuated by
    /// (constant, linear, quadratic), windowed by `range` (`None`: OpenGL's light, which
    /// reaches everywhere). Positions are in the frame the shader is given (phongc's
    /// renderers use camera-relative ones).
    pub fn point(
        position: [f64; 3],
        attenuation: [f64; 3],
        colors: LightColors,
        cone: Option<Cone>,
        range: Option<f64>,
    ) -> Self {
        let (cos_cutoff, exponent) = frame::spot_cone(cone.map(|c| (c.cutoff_degrees, c.exponent)));
        let axis = cone.map_or([0.0; 3], |c| frame::spot_axis(c.direction));
        let range = range.map_or(UNBOUNDED_RANGE, |r| {
            r.min(f64::from(UNBOUNDED_RANGE)) as f32
        });
        LightRecord {
            position: vec4(position, 1.0),
            ambient: vec4(colors.ambient, 0.0),
            diffuse: vec4(colors.diffuse, cos_cutoff),
            specular: vec4(colors.specular, exponent),
            attenuation: [
                attenuation[0] as f32,
                attenuation[1] as f32,
                attenuation[2] as f32,
                range,
            ],
            spot_direction: vec4(axis, 0.0),
        }
    }

    /// How far the light reaches; `None` for everywhere.
    pub fn range(&self) -> Option<f64> {
        let range = self.attenuation[3];
        (range < UNBOUNDED_RANGE).then_some(f64::from(range))
    }

    /// Where the light is, for a light at a position.
    pub fn location(&self) -> Option<[f64; 3]> {
        (self.position[3] != 0.0).then(|| [0, 1, 2].map(|i| f64::from(self.position[i])))
    }

    /// The light as the cluster grid sees it, at its position in the record's frame: a
    /// windowed light by its range, one without a range by its attenuation and colours.
    pub fn cluster_light(&self) -> crate::ClusterLight {
        let colors =
            [self.ambient, self.diffuse, self.specular].map(|c| [0, 1, 2].map(|i| f64::from(c[i])));
        let attenuation = [0, 1, 2].map(|i| f64::from(self.attenuation[i]));
        match (self.location(), self.range()) {
            (Some(position), Some(range)) => crate::ClusterLight::at(position, range),
            (Some(position), None) => crate::ClusterLight::fading(position, attenuation, colors),
            (None, _) => {
                let to_light = [0, 1, 2].map(|i| f64::from(self.position[i]));
                crate::ClusterLight::directional(to_light, colors)
            }
        }
    }

    /// The record's bytes, little-endian, in member order.
    pub fn to_bytes(&self) -> [u8; RECORD_SIZE] {
        let mut bytes = [0u8; RECORD_SIZE];
        let members = [
            self.position,
            self.ambient,
            self.diffuse,
            self.specular,
            self.attenuation,
            self.spot_direction,
        ];
        for (i, value) in members.iter().flatten().enumerate() {
            bytes[4 * i..4 * i + 4].copy_from_slice(&value.to_le_bytes());
        }
        bytes
    }
}

/// Bytes per record.
pub const RECORD_SIZE: usize = std::mem::size_of::<LightRecord>();

/// How many records a GLSL shader's uniform block holds (the manifest's
/// `dynamic_lights.glsl.capacity`): what fits the 16 KiB that every GL and WebGL2
/// implementation must allow a uniform block.
pub const UNIFORM_CAPACITY: usize = 16 * 1024 / RECORD_SIZE;

/// More lights than a GLSL shader's uniform block holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OverCapacity {
    /// How many lights were given.
    pub lights: usize,
    /// How many the block holds.
    pub capacity: usize,
}

impl std::fmt::Display for OverCapacity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} lights, but a GLSL shader's uniform block holds {}: use the WGSL, SPIR-V, MSL or HLSL output (a storage buffer of any length), or fewer lights",
            self.lights, self.capacity
        )
    }
}

impl std::error::Error for OverCapacity {}

/// The bytes of a storage buffer of `records` (at least one record long: a binding may
/// not be empty; the count says how many are lights).
pub fn storage_bytes(records: &[LightRecord]) -> Vec<u8> {
    let mut bytes: Vec<u8> = records.iter().flat_map(|r| r.to_bytes()).collect();
    bytes.resize(bytes.len().max(RECORD_SIZE), 0);
    bytes
}

/// The bytes of a GLSL shader's uniform block of `records`, padded to its capacity; an
/// error, not a truncation, past it.
pub fn uniform_bytes(records: &[LightRecord]) -> Result<Vec<u8>, OverCapacity> {
    if records.len() > UNIFORM_CAPACITY {
        return Err(OverCapacity {
            lights: records.len(),
            capacity: UNIFORM_CAPACITY,
        });
    }
    let mut bytes: Vec<u8> = records.iter().flat_map(|r| r.to_bytes()).collect();
    bytes.resize(UNIFORM_CAPACITY * RECORD_SIZE, 0);
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_is_96_bytes_in_member_order() {
        assert_eq!(std::mem::size_of::<LightRecord>(), RECORD_SIZE);
        let record = LightRecord::point(
            [1.0, 2.0, 3.0],
            [1.0, 0.0, 1.0],
            LightColors::single([1.0; 3]),
            None,
            Some(7.0),
        );
        let bytes = record.to_bytes();
        let float = |i: usize| f32::from_le_bytes(bytes[4 * i..4 * i + 4].try_into().unwrap());
        assert_eq!(
            [float(0), float(1), float(2), float(3)],
            [1.0, 2.0, 3.0, 1.0]
        );
        assert_eq!(float(19), 7.0, "the range is attenuation.w");
        assert_eq!(record.range(), Some(7.0));
    }

    #[test]
    fn a_directional_light_reaches_everywhere_with_unit_attenuation() {
        let record = LightRecord::directional([0.0, 0.0, -2.0], LightColors::single([1.0; 3]));
        assert_eq!(record.position, [0.0, 0.0, 1.0, 0.0]);
        assert_eq!(record.range(), None);
        let white = [[0.0; 3], [1.0; 3], [1.0; 3]];
        assert_eq!(
            record.cluster_light(),
            crate::ClusterLight::directional([0.0, 0.0, 1.0], white)
        );
        // Diffuse and specular 1: the term adds at most 2 before a coefficient.
        assert_eq!(record.cluster_light().bound_at(5.0), 2.0);
        assert_eq!(&record.attenuation[..3], &[1.0, 0.0, 0.0]);
    }

    #[test]
    fn the_uniform_block_refuses_more_than_it_holds() {
        let record = LightRecord::directional([0.0, -1.0, 0.0], LightColors::single([1.0; 3]));
        assert_eq!(UNIFORM_CAPACITY, 170);
        let full = vec![record; UNIFORM_CAPACITY];
        assert_eq!(uniform_bytes(&full).map(|b| b.len()), Ok(16_320));
        let over = vec![record; UNIFORM_CAPACITY + 1];
        assert_eq!(
            uniform_bytes(&over),
            Err(OverCapacity {
                lights: 171,
                capacity: 170
            })
        );
        assert_eq!(storage_bytes(&[]).len(), RECORD_SIZE);
    }
}
