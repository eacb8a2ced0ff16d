//! What a whole program adds beside its shaders: every material's constants, and the
//! run-time lights' record for its dynamic shaders.

use super::*;

/// Every material's coefficients, one constant each, named in upper case.
pub(super) fn materials_module(out: &mut String, materials: &[phongc::program::Material]) {
    use phongc::program::Coefficient as C;
    // A user material shadows a built-in one of its name: the last one counts.
    let mut named: Vec<(String, &phongc::program::Material)> = Vec::new();
    for m in materials {
        named.retain(|(_, earlier)| earlier.name != m.name);
        named.push((String::new(), m));
    }
    let mut taken = phongc::UniqueNames::new();
    for (constant, m) in &mut named {
        *constant = taken.claim(&m.name.to_uppercase());
    }
    let rgb = |c: [f64; 3]| format!("[{:?}, {:?}, {:?}]", c[0] as f32, c[1] as f32, c[2] as f32);
    let texture = |c: &C| match c {
        C::Texture { path, .. } => format!("Some({:?})", path.display().to_string()),
        _ => "None".to_string(),
    };
    out.push_str(MATERIAL_TYPE);
    for (constant, m) in named {
        let _ = writeln!(
            out,
            "    /// `{}`{}.",
            m.name,
            if m.builtin { " (built in)" } else { "" }
        );
        let _ = writeln!(
            out,
            "    pub const {constant}: Coefficients = Coefficients {{ emissive: {}, ambient: {}, diffuse: {}, specular: {}, shininess: {:?}, alpha: {:?}, emissive_texture: {}, ambient_texture: {}, diffuse_texture: {}, specular_texture: {}, vertex_color: {} }};",
            rgb(m.emissive.factor()),
            rgb(m.ambient.factor()),
            rgb(m.diffuse.factor()),
            rgb(m.specular.factor()),
            m.shininess as f32,
            m.alpha as f32,
            texture(&m.emissive),
            texture(&m.ambient),
            texture(&m.diffuse),
            texture(&m.specular),
            [&m.emissive, &m.ambient, &m.diffuse, &m.specular]
                .iter()
                .any(|c| matches!(c, C::VertexColor(_))),
        );
    }
    let _ = writeln!(out, "}}");
}

pub(super) const MATERIAL_TYPE: &str = r#"
/// Every material of the program, the built-in library's included, for the shaders whose
/// coefficients come from their `Material` uniform (`Material::new(m.emissive, m.ambient,
/// m.diffuse, m.specular, m.shininess)` where its members are these).
#[allow(dead_code, clippy::all)]
pub mod materials {
    /// A material's coefficients, in f32 as the shaders take them.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Coefficients {
        /// ke (times `emissive_texture` or the vertex colour, where it has one).
        pub emissive: [f32; 3],
        /// ka (times `ambient_texture` or the vertex colour, where it has one).
        pub ambient: [f32; 3],
        /// kd (times `diffuse_texture` or the vertex colour, where it has one).
        pub diffuse: [f32; 3],
        /// ks (times `specular_texture` or the vertex colour, where it has one).
        pub specular: [f32; 3],
        /// n.
        pub shininess: f32,
        /// The output alpha.
        pub alpha: f32,
        /// ke's texture: the image's path as the program resolved it (relative to the
        /// working directory of the build).
        pub emissive_texture: Option<&'static str>,
        /// ka's texture.
        pub ambient_texture: Option<&'static str>,
        /// kd's texture.
        pub diffuse_texture: Option<&'static str>,
        /// ks's texture.
        pub specular_texture: Option<&'static str>,
        /// Whether a coefficient is the vertex colour times its constant.
        pub vertex_color: bool,
    }
    impl Coefficients {
        /// What a uniform-material shader's `Material` block takes of them
        /// (`blocks::MaterialBlock::from_values`).
        pub const fn values(&self) -> super::blocks::MaterialValues {
            super::blocks::MaterialValues {
                emissive: self.emissive,
                ambient: self.ambient,
                diffuse: self.diffuse,
                specular: self.specular,
                shininess: self.shininess,
            }
        }
    }
"#;

/// The run-time lights' record and its writers, for a program with dynamic shaders:
/// phongc-host's, re-exported, with the shaders' layout of it checked at compile time.
pub(super) fn light_records(out: &mut String) {
    let layout = phongc::plan::light_record_layout();
    let _ = writeln!(
        out,
        "\n/// The run-time lights of the dynamic shaders below (docs/language.md, Lights at run time): one record per light,\n\
         /// in a read-only storage buffer (WGSL, SPIR-V, MSL, HLSL) or, for GLSL, a uniform block\n\
         /// of [`lights::GLSL_CAPACITY`]. The record and its writers are `phongc_host`'s (a crate\n\
         /// whose program has dynamic shaders depends on phongc-host), so the records\n\
         /// `LightRecord::{{directional, point}}` build are uploaded as they are, and\n\
         /// `phongc_host::ClusterGrid` builds the per-cluster lists."
    );
    let _ = writeln!(out, "#[allow(dead_code, clippy::all)]");
    let _ = writeln!(out, "pub mod lights {{");
    let _ = writeln!(
        out,
        "    pub use phongc_host::{{LightRecord, OverCapacity, RECORD_SIZE, UNBOUNDED_RANGE, storage_bytes, uniform_bytes}};"
    );
    let constants = [
        (
            "How many records a GLSL shader's uniform block holds (16 KiB).",
            format!(
                "GLSL_CAPACITY: usize = {}",
                phongc::plan::UNIFORM_RECORD_CAPACITY
            ),
        ),
        (
            "The records' binding, in every target.",
            format!(
                "RECORDS_BINDING: u32 = {}",
                phongc::plan::LIGHT_RECORDS_BINDING
            ),
        ),
        (
            "The `u32` lists' binding (storage targets only): cluster offsets then light \
             indices, then each per-vertex object's list.",
            format!("LISTS_BINDING: u32 = {}", phongc::plan::LIGHT_LISTS_BINDING),
        ),
    ];
    for (doc, item) in constants {
        let _ = writeln!(out, "    /// {doc}");
        let _ = writeln!(out, "    pub const {item};");
    }
    // The shaders were generated for this layout: a phongc-host whose record differs
    // does not compile.
    let _ = writeln!(
        out,
        "    const _: () = assert!(RECORD_SIZE == {} && GLSL_CAPACITY == phongc_host::UNIFORM_CAPACITY);",
        layout.size
    );
    super::blocks::offset_asserts(out, "LightRecord", &layout);
    let _ = writeln!(out, "}}");
}

/// The host helper for flat shaders on hosts whose flat varyings take the last vertex.
pub(super) const LAST_VERTEX_ORDER: &str = "
/// Each triangle (a, b, c) of the triangle list `indices` as (b, c, a). A flat shader is lit
/// at each triangle's first vertex (its `PROVOKING_VERTEX`); a host whose flat varyings
/// take the last one (OpenGL ES and WebGL2, which have no `glProvokingVertex`, and
/// OpenGL's default) draws these indices instead.
#[allow(dead_code)]
pub fn last_vertex_order(indices: &[u32]) -> Vec<u32> {
    indices.chunks_exact(3).flat_map(|t| [t[1], t[2], t[0]]).collect()
}

/// A 3×3 matrix's columns (glam's `Mat3::to_cols_array_2d()`) as a `mat3x3<f32>` member
/// takes them: each column padded to 16 bytes (`normal_matrix`).
#[allow(dead_code)]
pub const fn mat3_columns(c: [[f32; 3]; 3]) -> [[f32; 4]; 3] {
    [
        [c[0][0], c[0][1], c[0][2], 0.0],
        [c[1][0], c[1][1], c[1][2], 0.0],
        [c[2][0], c[2][1], c[2][2], 0.0],
    ]
}
";
