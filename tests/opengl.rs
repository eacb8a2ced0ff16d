//! The generated GLSL 330 drawn by a plain OpenGL 3.3 core program, as a GL engine would:
//! a real context (Mesa's llvmpipe through EGL, surfaceless), the program linked from
//! `phongc build`'s `.vert`/`.frag`, attributes, uniform blocks and their bindings found
//! only by the names in `manifest.json`, and the host's own GL projection
//! (glam's `rh::proj::opengl::perspective`, depth to [−1, 1]). The image must match the CPU reference within
//! one 8-bit level away from silhouettes, for Gouraud, flat and Blinn; with textures
//! uploaded in the format each binding's `texel_format` names (`GL_RGBA16F` half floats,
//! or `GL_SRGB8_ALPHA8`) under both outputs (an `srgb` scene drawn with
//! `GL_FRAMEBUFFER_SRGB`); and a cut-out, whose GLSL discards.
//!
//! Without a GL driver this fails with the packages to install; it never skips.

use glam::{DMat4, DVec3};
use glow::HasContext;
use phongc::plan::{BindingKind, CameraField, Field};
use phongc::program::Scene;
use serde_json::Value;

const SIZE: i32 = 256;

#[path = "gl/context.rs"]
mod gl_context;
use gl_context::{Gl, Profile, context};

impl Gl {
    fn shader(&self, kind: u32, source: &str) -> glow::Shader {
        let gl = &self.gl;
        // SAFETY: plain GL calls on the current context.
        unsafe {
            let shader = gl.create_shader(kind).expect("a shader object");
            gl.shader_source(shader, source);
            gl.compile_shader(shader);
            assert!(
                gl.get_shader_compile_status(shader),
                "{}\n{source}",
                gl.get_shader_info_log(shader)
            );
            shader
        }
    }
}

/// The host's own projection: OpenGL's, depth to [−1, 1].
fn gl_view_projection(scene: &Scene) -> DMat4 {
    let (view, projection) = gl_context::view_and_projection(scene);
    projection * view
}

fn mat4_bytes(m: DMat4) -> Vec<u8> {
    m.as_mat4()
        .to_cols_array()
        .iter()
        .flat_map(|f| f.to_le_bytes())
        .collect()
}

/// Which vertex of a triangle GL takes flat varyings from, and what the host does about it.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Host {
    /// `glProvokingVertex(GL_FIRST_VERTEX_CONVENTION)`, as a desktop GL 3.2+ host can.
    FirstVertex,
    /// GL's default, the last vertex, as in OpenGL ES and WebGL2 (which cannot change it),
    /// with each triangle drawn (b, c, a) where the manifest says `provoking_vertex: first`.
    LastVertexReordered,
    /// The last vertex, with the mesh drawn as given: what a host that ignores the
    /// manifest gets.
    LastVertexAsGiven,
}

/// Draws `scene_name` of `file` through GL and returns RGBA8 rows from the top, with the
/// scene.
fn draw(file: &str, scene_name: &str) -> (Vec<u8>, Scene) {
    draw_as(file, scene_name, Host::FirstVertex)
}

fn draw_as(file: &str, scene_name: &str, host: Host) -> (Vec<u8>, Scene) {
    let path = phongc_tests::repo_root().join("shaders").join(file);
    let compilation = phongc::compile(phongc::load_sources(&[path]).unwrap());
    let program = compilation.program().unwrap();
    let scene = program
        .scenes
        .iter()
        .find(|s| s.name == scene_name)
        .unwrap()
        .clone();
    let shaders = phongc::compile_scene(&scene).unwrap();
    let options = phongc::BuildOptions::new(phongc::Targets::only(&[phongc::Target::Glsl]))
        .glsl(phongc::GlslVersion::V330);
    let files = compilation.build_outputs(&options).unwrap();
    let text = |name: &str| {
        let file = files.iter().find(|f| f.name == name).expect(name);
        String::from_utf8(file.bytes.clone()).unwrap()
    };
    let manifest: Value = serde_json::from_str(&text("manifest.json")).unwrap();
    assert_eq!(manifest["glsl_clip_space"], "opengl");

    let gl = context(Profile::Core33);
    let g = &gl.gl;
    gl.framebuffer(SIZE, &scene);
    // SAFETY: GL calls on the current context, with buffers that outlive the draws.
    unsafe {
        if host == Host::FirstVertex {
            gl.provoking_vertex_first();
        }

        for (object, shader) in scene.objects.iter().zip(&shaders) {
            // A host finds an object's record by its name, and its files in the record.
            let name = shader.name();
            let entry = manifest["shaders"]
                .as_array()
                .unwrap()
                .iter()
                .find(|e| e["name"] == name)
                .unwrap();
            let file = |extension: &str| {
                let files = entry["files"].as_array().unwrap().iter();
                let mut names = files.filter_map(|f| f["name"].as_str());
                names.find(|n| n.ends_with(extension)).unwrap().to_string()
            };
            let program = g.create_program().unwrap();
            for (kind, extension) in [
                (glow::VERTEX_SHADER, "vert"),
                (glow::FRAGMENT_SHADER, "frag"),
            ] {
                let s = gl.shader(kind, &text(&file(&format!(".{extension}"))));
                g.attach_shader(program, s);
            }
            g.link_program(program);
            assert!(
                g.get_program_link_status(program),
                "{}",
                g.get_program_info_log(program)
            );
            g.use_program(Some(program));

            // Vertex inputs, found by their GLSL names.
            let mesh = phongc_scene::build_mesh(&object.mesh);
            let vao = g.create_vertex_array().unwrap();
            g.bind_vertex_array(Some(vao));
            for input in entry["vertex_inputs"].as_array().unwrap() {
                let glsl = input["glsl_name"].as_str().unwrap();
                let location = g
                    .get_attrib_location(program, glsl)
                    .unwrap_or_else(|| panic!("{name}: no attribute {glsl}"));
                let (bytes, components): (Vec<u8>, i32) = match input["name"].as_str().unwrap() {
                    "position" => (bytemuck_f32(mesh.positions.iter().flatten()), 3),
                    "normal" => (bytemuck_f32(mesh.normals.iter().flatten()), 3),
                    "color" => (bytemuck_f32(mesh.colors.iter().flatten()), 3),
                    "uv" => (bytemuck_f32(mesh.uvs.iter().flatten()), 2),
                    other => panic!("{name}: unknown input {other}"),
                };
                let buffer = g.create_buffer().unwrap();
                g.bind_buffer(glow::ARRAY_BUFFER, Some(buffer));
                g.buffer_data_u8_slice(glow::ARRAY_BUFFER, &bytes, glow::STATIC_DRAW);
                g.enable_vertex_attrib_array(location);
                g.vertex_attrib_pointer_f32(location, components, glow::FLOAT, false, 0, 0);
            }
            let reorder = host == Host::LastVertexReordered && entry["provoking_vertex"] == "first";
            let order: Vec<u32> = if reorder {
                mesh.indices
                    .chunks_exact(3)
                    .flat_map(|t| [t[1], t[2], t[0]])
                    .collect()
            } else {
                mesh.indices.clone()
            };
            let indices: Vec<u8> = order.iter().flat_map(|i| i.to_le_bytes()).collect();
            let index_buffer = g.create_buffer().unwrap();
            g.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(index_buffer));
            g.buffer_data_u8_slice(glow::ELEMENT_ARRAY_BUFFER, &indices, glow::STATIC_DRAW);

            // Uniform blocks, found by their GLSL names, at a unit per binding. The
            // bytes are the renderer's (camera-relative) with the host's GL projection
            // written over the clip-space matrices.
            let interface = shader.plan.interface();
            let mut uniforms =
                phongc_gpu::uniform_buffers(&scene, object, interface, SIZE as u32, SIZE as u32);
            // A dynamic shader's GLSL reads every light from a uniform block of records
            // (the manifest's `dynamic_lights.glsl`); its other blocks are the manifest's
            // layouts up to `light_count`, so the same bytes serve.
            if let Some(dynamic) = entry.get("dynamic_lights") {
                let records: Vec<_> = scene
                    .lights
                    .iter()
                    .map(|l| phongc_gpu::lights::light_record(l, DVec3::from(scene.camera.eye)))
                    .collect();
                assert_eq!(dynamic["glsl"]["capacity"], phongc_host::UNIFORM_CAPACITY);
                let number = dynamic["records_binding"].as_u64().unwrap() as u32;
                uniforms.push((number, phongc_host::uniform_bytes(&records).unwrap()));
            }
            // A two-sided shader's back faces are drawn (the manifest's `two_sided`).
            if entry["two_sided"] == true {
                g.disable(glow::CULL_FACE);
            } else {
                g.enable(glow::CULL_FACE);
            }
            let mut unit = 0;
            for (record, binding) in entry["bindings"]
                .as_array()
                .unwrap()
                .iter()
                .zip(&interface.bindings)
            {
                if let BindingKind::Texture(slot, _) = binding.kind {
                    bind_texture(g, record, slot, object, unit);
                    unit += 1;
                }
            }
            let eye = DVec3::from(scene.camera.eye);
            let model = phongc_scene::object_matrix(object);
            let clip = gl_view_projection(&scene);
            for binding in &interface.bindings {
                let layout = match &binding.kind {
                    BindingKind::Uniform(layout) => layout,
                    BindingKind::LightRecords(_)
                    | BindingKind::LightLists
                    | BindingKind::Texture(..)
                    | BindingKind::Sampler(_) => continue,
                };
                let bytes = &mut uniforms
                    .iter_mut()
                    .find(|(b, _)| *b == binding.binding)
                    .unwrap()
                    .1;
                for member in &layout.members {
                    let matrix = match member.field {
                        Field::Camera(CameraField::ViewProj) => {
                            Some(clip * DMat4::from_translation(eye))
                        }
                        Field::Camera(CameraField::ModelViewProj) => Some(clip * model),
                        _ => None,
                    };
                    if let Some(m) = matrix {
                        let at = member.offset as usize;
                        bytes[at..at + 64].copy_from_slice(&mat4_bytes(m));
                    }
                }
            }
            for record in entry["bindings"].as_array().unwrap() {
                // A binding no GLSL stage declares (a dynamic shader's lists), and the
                // textures, bound above.
                if record["glsl"]["vertex"].is_null() && record["glsl"]["fragment"].is_null()
                    || record["kind"] == "texture"
                    || record["kind"] == "sampler"
                {
                    continue;
                }
                let number = record["binding"].as_u64().unwrap() as u32;
                let bytes = &uniforms.iter().find(|(b, _)| *b == number).unwrap().1;
                let buffer = g.create_buffer().unwrap();
                g.bind_buffer(glow::UNIFORM_BUFFER, Some(buffer));
                g.buffer_data_u8_slice(glow::UNIFORM_BUFFER, bytes, glow::STATIC_DRAW);
                g.bind_buffer_base(glow::UNIFORM_BUFFER, number, Some(buffer));
                for stage in ["vertex", "fragment"] {
                    if let Some(block) = record["glsl"][stage].as_str() {
                        let index = g
                            .get_uniform_block_index(program, block)
                            .unwrap_or_else(|| panic!("{name}: no uniform block {block}"));
                        g.uniform_block_binding(program, index, number);
                    }
                }
            }
            g.draw_elements(
                glow::TRIANGLES,
                mesh.indices.len() as i32,
                glow::UNSIGNED_INT,
                0,
            );
            assert_eq!(g.get_error(), glow::NO_ERROR, "{name}");
        }
    }
    (gl.read_top_down(SIZE), scene)
}

/// Uploads `object`'s texture for `slot` (white where the material has none) at texture
/// unit `unit` as the manifest's binding `record` says: its mip chain in the
/// `texel_format` named (`rgba16float`: `GL_RGBA16F` half floats; `rgba8unorm-srgb`:
/// `GL_SRGB8_ALPHA8`, decoded by GL before filtering), trilinear, repeating or clamped as
/// the material's map is; and points the combined sampler the GLSL declares, by its
/// manifest name, at the unit.
///
/// # Safety
/// A GL context is current on this thread, with the object's program in use.
unsafe fn bind_texture(
    g: &glow::Context,
    record: &Value,
    slot: phongc::plan::TextureSlot,
    object: &phongc::program::Object,
    unit: u32,
) {
    let texture = match slot.file(&object.material) {
        Some(path) => phongc_scene::load_texture(path).expect("the map decodes"),
        None => phongc_scene::Texture {
            width: 1,
            height: 1,
            texels: vec![[255; 4]],
        },
    };
    let (encoding, format) = match record["texel_format"].as_str() {
        Some("rgba16float") => (phongc_scene::Encoding::Linear, glow::RGBA16F),
        Some("rgba8unorm-srgb") => (phongc_scene::Encoding::Srgb, glow::SRGB8_ALPHA8),
        other => panic!("a texel format a GL host knows: {other:?}"),
    };
    let wrap = match slot.addressing(&object.material) {
        phongc::program::Addressing::Repeat => glow::REPEAT,
        phongc::program::Addressing::ClampToEdge => glow::CLAMP_TO_EDGE,
    };
    let levels = phongc_scene::mip_chain(&texture, encoding);
    // SAFETY: as the caller promises; each level's bytes hold its texels.
    unsafe {
        g.active_texture(glow::TEXTURE0 + unit);
        let name = g.create_texture().unwrap();
        g.bind_texture(glow::TEXTURE_2D, Some(name));
        for (level, image) in (0..).zip(&levels) {
            let (kind, bytes): (u32, Vec<u8>) = match encoding {
                phongc_scene::Encoding::Srgb => (glow::UNSIGNED_BYTE, image.texels.concat()),
                phongc_scene::Encoding::Linear => (
                    glow::HALF_FLOAT,
                    phongc_host::texture::half_float_texels(image)
                        .iter()
                        .flat_map(|h| h.to_le_bytes())
                        .collect(),
                ),
            };
            g.tex_image_2d(
                glow::TEXTURE_2D,
                level,
                format as i32,
                image.width as i32,
                image.height as i32,
                0,
                glow::RGBA,
                kind,
                glow::PixelUnpackData::Slice(Some(&bytes)),
            );
        }
        for (parameter, value) in [
            (glow::TEXTURE_MIN_FILTER, glow::LINEAR_MIPMAP_LINEAR),
            (glow::TEXTURE_MAG_FILTER, glow::LINEAR),
            (glow::TEXTURE_WRAP_S, wrap),
            (glow::TEXTURE_WRAP_T, wrap),
            (glow::TEXTURE_MAX_LEVEL, levels.len() as u32 - 1),
        ] {
            g.tex_parameter_i32(glow::TEXTURE_2D, parameter, value as i32);
        }
        let program = g.get_parameter_i32(glow::CURRENT_PROGRAM) as u32;
        let program = glow::NativeProgram(std::num::NonZeroU32::new(program).unwrap());
        for stage in ["vertex", "fragment"] {
            if let Some(sampler) = record["glsl"][stage].as_str()
                && let Some(location) = g.get_uniform_location(program, sampler)
            {
                g.uniform_1_i32(Some(&location), unit as i32);
            }
        }
    }
}

fn bytemuck_f32<'a>(values: impl Iterator<Item = &'a f32>) -> Vec<u8> {
    values.flat_map(|f| f.to_le_bytes()).collect()
}

fn check(file: &str, scene_name: &str) {
    let (image, scene) = draw(file, scene_name);
    gl_context::assert_same_image(scene_name, &image, &scene, SIZE);
}

#[test]
fn an_opengl_host_binding_by_manifest_names_matches_the_cpu_reference() {
    for (file, scene) in [
        ("examples/gouraud.phong", "gouraud_demo"),
        ("examples/flat.phong", "flat_demo"),
        ("examples/blinn.phong", "blinn_demo"),
        // 24 run-time lights, every one visited from the records' uniform block.
        ("scenes/lanterns.phong", "lanterns"),
        // Colour maps read as stored, and decoded under `output = srgb`; a cut-out.
        ("scenes/textured.phong", "textured"),
        ("scenes/textured.phong", "textured_srgb"),
        ("scenes/cutout.phong", "cutout"),
    ] {
        check(file, scene);
    }
}

/// docs/language.md, "What a generated shader expects" on a host that takes flat varyings from the last vertex, as OpenGL ES and
/// WebGL2 do: drawing each triangle (b, c, a) where the manifest says
/// `provoking_vertex: first` gives the reference's image; the mesh drawn as given does not.
#[test]
fn a_last_vertex_host_reordering_by_the_manifest_matches_the_cpu_reference() {
    let (image, scene) = draw_as(
        "examples/flat.phong",
        "flat_demo",
        Host::LastVertexReordered,
    );
    gl_context::assert_same_image("flat, last vertex, reordered", &image, &scene, SIZE);
    let (unordered, _) = draw_as("examples/flat.phong", "flat_demo", Host::LastVertexAsGiven);
    let differ = unordered
        .chunks(4)
        .zip(image.chunks(4))
        .filter(|(a, b)| a.iter().zip(b.iter()).any(|(x, y)| x.abs_diff(*y) > 1))
        .count();
    assert!(
        differ > 1000,
        "only {differ} pixels change without the reordering"
    );
}
