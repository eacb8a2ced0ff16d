//! OpenGL's own fixed-function lighting (GL 2.1 §2.14.1, through Mesa's compatibility
//! profile) against the CPU reference: the same scenes, lit by `glLight` and
//! `glMaterial` with spot lights, separate light colours, attenuation and the global
//! ambient, Gouraud-shaded as GL does (per vertex, halfway vector, colours clamped and
//! interpolated), two-sided lighting with a back material, the separate specular
//! colour, and translucent objects blended after the opaque ones; and GL's own texturing
//! (`GL_MODULATE`, an sRGB texture) of a real asset's JPEG map, unlit and lit per vertex
//! (with and without the separate specular colour). docs/language.md, "A tour of the language" holds phongc to
//! GL's image within one 8-bit level; the
//! comparison is away from silhouettes, where both rasterize the same triangle.
//!
//! Without a GL driver this fails with the packages to install; it never skips.

use glam::DMat4;
use glow::HasContext;
use phongc::program::{
    Coefficient, LightSource, Material, Model, Object, Scene, SpecularForm, Viewer,
};

#[path = "gl/context.rs"]
mod gl_context;
use gl_context::{Profile, context};

const SIZE: i32 = 256;

const GL_MODELVIEW: u32 = 0x1700;
const GL_PROJECTION: u32 = 0x1701;
const GL_LIGHTING: u32 = 0x0B50;
const GL_LIGHT0: u32 = 0x4000;
const GL_NORMALIZE: u32 = 0x0BA1;
const GL_AMBIENT: u32 = 0x1200;
const GL_DIFFUSE: u32 = 0x1201;
const GL_SPECULAR: u32 = 0x1202;
const GL_POSITION: u32 = 0x1203;
const GL_SPOT_DIRECTION: u32 = 0x1204;
const GL_SPOT_EXPONENT: u32 = 0x1205;
const GL_SPOT_CUTOFF: u32 = 0x1206;
const GL_CONSTANT_ATTENUATION: u32 = 0x1207;
const GL_LINEAR_ATTENUATION: u32 = 0x1208;
const GL_QUADRATIC_ATTENUATION: u32 = 0x1209;
const GL_EMISSION: u32 = 0x1600;
const GL_SHININESS: u32 = 0x1601;
const GL_LIGHT_MODEL_LOCAL_VIEWER: u32 = 0x0B51;
const GL_LIGHT_MODEL_TWO_SIDE: u32 = 0x0B52;
const GL_LIGHT_MODEL_COLOR_CONTROL: u32 = 0x81F8;
const GL_SINGLE_COLOR: i32 = 0x81F9;
const GL_SEPARATE_SPECULAR_COLOR: i32 = 0x81FA;
const GL_LIGHT_MODEL_AMBIENT: u32 = 0x0B53;
const GL_FRONT: u32 = 0x0404;
const GL_BACK: u32 = 0x0405;
const GL_SMOOTH: u32 = 0x1D01;
const GL_VERTEX_ARRAY: u32 = 0x8074;
const GL_NORMAL_ARRAY: u32 = 0x8075;
const GL_TEXTURE_COORD_ARRAY: u32 = 0x8078;
const GL_ALPHA_TEST: u32 = 0x0BC0;
const GL_GEQUAL: u32 = 0x0206;

/// The fixed-function entry points, which glow does not wrap.
struct FixedFunction {
    matrix_mode: extern "system" fn(u32),
    load_matrix: extern "system" fn(*const f64),
    light: extern "system" fn(u32, u32, *const f32),
    light_model: extern "system" fn(u32, *const f32),
    light_model_i: extern "system" fn(u32, i32),
    material: extern "system" fn(u32, u32, *const f32),
    shade_model: extern "system" fn(u32),
    enable_client_state: extern "system" fn(u32),
    vertex_pointer: extern "system" fn(i32, u32, i32, *const std::ffi::c_void),
    normal_pointer: extern "system" fn(u32, i32, *const std::ffi::c_void),
    tex_coord_pointer: extern "system" fn(i32, u32, i32, *const std::ffi::c_void),
    tex_env: extern "system" fn(u32, u32, i32),
    disable_client_state: extern "system" fn(u32),
    alpha_func: extern "system" fn(u32, f32),
}

/// The entry point `name` as a function of type `$ty`.
macro_rules! entry {
    ($gl:expr, $name:literal, $ty:ty) => {
        // SAFETY: `name` is the GL 1.x entry point of that C signature.
        unsafe { std::mem::transmute::<extern "system" fn(), $ty>($gl.entry_point($name)) }
    };
}

impl FixedFunction {
    fn load(gl: &gl_context::Gl) -> Self {
        FixedFunction {
            matrix_mode: entry!(gl, "glMatrixMode", extern "system" fn(u32)),
            load_matrix: entry!(gl, "glLoadMatrixd", extern "system" fn(*const f64)),
            light: entry!(gl, "glLightfv", extern "system" fn(u32, u32, *const f32)),
            light_model: entry!(gl, "glLightModelfv", extern "system" fn(u32, *const f32)),
            light_model_i: entry!(gl, "glLightModeli", extern "system" fn(u32, i32)),
            material: entry!(gl, "glMaterialfv", extern "system" fn(u32, u32, *const f32)),
            shade_model: entry!(gl, "glShadeModel", extern "system" fn(u32)),
            enable_client_state: entry!(gl, "glEnableClientState", extern "system" fn(u32)),
            vertex_pointer: entry!(
                gl,
                "glVertexPointer",
                extern "system" fn(i32, u32, i32, *const std::ffi::c_void)
            ),
            normal_pointer: entry!(
                gl,
                "glNormalPointer",
                extern "system" fn(u32, i32, *const std::ffi::c_void)
            ),
            tex_coord_pointer: entry!(
                gl,
                "glTexCoordPointer",
                extern "system" fn(i32, u32, i32, *const std::ffi::c_void)
            ),
            tex_env: entry!(gl, "glTexEnvi", extern "system" fn(u32, u32, i32)),
            disable_client_state: entry!(gl, "glDisableClientState", extern "system" fn(u32)),
            alpha_func: entry!(gl, "glAlphaFunc", extern "system" fn(u32, f32)),
        }
    }

    fn matrix(&self, mode: u32, m: DMat4) {
        (self.matrix_mode)(mode);
        (self.load_matrix)(m.to_cols_array().as_ptr());
    }
}

fn rgba(c: [f64; 3]) -> [f32; 4] {
    [c[0] as f32, c[1] as f32, c[2] as f32, 1.0]
}

/// Light `i` of the scene as `glLight` takes it; positions and directions are transformed
/// by the modelview matrix current at the call, here the view.
fn set_light(f: &FixedFunction, i: u32, light: &phongc::program::Light) {
    let id = GL_LIGHT0 + i;
    let colors = light.colors;
    for (name, c) in [
        (GL_AMBIENT, colors.ambient),
        (GL_DIFFUSE, colors.diffuse),
        (GL_SPECULAR, colors.specular),
    ] {
        (f.light)(id, name, rgba(c).as_ptr());
    }
    let scalar = |name: u32, v: f64| (f.light)(id, name, [v as f32].as_ptr());
    match light.source {
        // GL's position of a directional light is the direction towards it.
        LightSource::Directional { direction: d } => {
            let towards = [-d[0] as f32, -d[1] as f32, -d[2] as f32, 0.0];
            (f.light)(id, GL_POSITION, towards.as_ptr());
            scalar(GL_SPOT_CUTOFF, 180.0);
        }
        LightSource::Point {
            position,
            attenuation,
            spot,
        } => {
            let p = [
                position[0] as f32,
                position[1] as f32,
                position[2] as f32,
                1.0,
            ];
            (f.light)(id, GL_POSITION, p.as_ptr());
            scalar(GL_CONSTANT_ATTENUATION, attenuation[0]);
            scalar(GL_LINEAR_ATTENUATION, attenuation[1]);
            scalar(GL_QUADRATIC_ATTENUATION, attenuation[2]);
            match spot {
                None => scalar(GL_SPOT_CUTOFF, 180.0),
                Some(spot) => {
                    let d = spot.direction.map(|c| c as f32);
                    (f.light)(id, GL_SPOT_DIRECTION, d.as_ptr());
                    scalar(GL_SPOT_CUTOFF, spot.cutoff_degrees);
                    scalar(GL_SPOT_EXPONENT, spot.exponent);
                }
            }
        }
    }
}

fn set_material(f: &FixedFunction, face: u32, m: &Material) {
    // A map's colour: GL_MODULATE applies its texel per fragment (`modulating_texture`).
    let constant = |c: &Coefficient| match c {
        Coefficient::Constant(c) => *c,
        Coefficient::Texture { scale, .. } => *scale,
        other => panic!("the fixed-function scenes use constant coefficients, not {other:?}"),
    };
    for (name, c) in [
        (GL_EMISSION, constant(&m.emissive)),
        (GL_AMBIENT, constant(&m.ambient)),
        (GL_DIFFUSE, constant(&m.diffuse)),
        (GL_SPECULAR, constant(&m.specular)),
    ] {
        let mut c = rgba(c);
        // GL's lit alpha is the diffuse alpha.
        if name == GL_DIFFUSE {
            c[3] = m.alpha as f32;
        }
        (f.material)(face, name, c.as_ptr());
    }
    (f.material)(face, GL_SHININESS, [m.shininess as f32].as_ptr());
}

/// The texture GL_MODULATE applies to `object`, where its material has one: GL multiplies
/// the whole primary colour by the texel (and the secondary too, without separate
/// specular), so each coefficient of those terms must be that one map times a colour, or
/// zero, and no other may be a map. Panics on a material GL cannot draw so.
fn modulating_texture(object: &Object) -> Option<std::sync::Arc<std::path::Path>> {
    let m = &object.material;
    let map = |c: &Coefficient| match c {
        Coefficient::Texture {
            path, addressing, ..
        } => Some((path.clone(), *addressing)),
        _ => None,
    };
    let (path, addressing) = [&m.emissive, &m.ambient, &m.diffuse, &m.specular]
        .into_iter()
        .find_map(map)?;
    assert_eq!(addressing, phongc::program::Addressing::Repeat);
    for (c, modulated) in [
        (&m.emissive, true),
        (&m.ambient, true),
        (&m.diffuse, true),
        (&m.specular, !object.separate_specular),
    ] {
        let expressible = match (map(c), modulated) {
            (Some(other), true) => other.0 == path,
            (None, true) => *c == Coefficient::Constant([0.0; 3]),
            (other, false) => other.is_none(),
        };
        assert!(expressible, "GL_MODULATE cannot draw {c:?} of `{}`", m.name);
    }
    assert!(
        object.back_material.is_none(),
        "one material: GL has one texture"
    );
    Some(path)
}

/// Binds `path`'s image as GL's texture, modulating, as `output` reads a colour map:
/// `GL_SRGB8_ALPHA8` (decoded before filtering) for `srgb`, `GL_RGBA8` (as stored) for
/// `linear`; trilinear, repeat. First level 0 alone, so that Mesa builds the chain itself
/// and that chain is compared with phongc's texel by texel; then phongc's chain, so that
/// the image witnesses the level of detail and the filter (the texels differ where
/// rounding does).
///
/// # Safety
/// A GL context is current on this thread.
unsafe fn bind_modulating_texture(
    f: &FixedFunction,
    g: &glow::Context,
    path: &std::path::Path,
    output: phongc::program::Output,
) {
    const GL_TEXTURE_ENV: u32 = 0x2300;
    const GL_TEXTURE_ENV_MODE: u32 = 0x2200;
    const GL_MODULATE: i32 = 0x2100;
    let texture = phongc_scene::load_texture(path).expect("the map decodes");
    // SAFETY: as the caller promises.
    unsafe {
        let name = g.create_texture().unwrap();
        g.bind_texture(glow::TEXTURE_2D, Some(name));
        for (parameter, value) in [
            (glow::TEXTURE_MIN_FILTER, glow::LINEAR_MIPMAP_LINEAR),
            (glow::TEXTURE_MAG_FILTER, glow::LINEAR),
            (glow::TEXTURE_WRAP_S, glow::REPEAT),
            (glow::TEXTURE_WRAP_T, glow::REPEAT),
        ] {
            g.tex_parameter_i32(glow::TEXTURE_2D, parameter, value as i32);
        }
        // Rows from the top: the image's top row is at t = 0, where phongc's v = 0 is.
        let (format, encoding) = match output {
            phongc::program::Output::Srgb => (GL_SRGB8_ALPHA8, phongc_scene::Encoding::Srgb),
            phongc::program::Output::Linear => (glow::RGBA8 as i32, phongc_scene::Encoding::Linear),
        };
        upload_level(g, format, 0, &texture);
        g.generate_mipmap(glow::TEXTURE_2D);
        assert_same_chain(&read_back_levels(g, &texture), encoding);
        let ours = phongc_scene::mip_chain(&texture, encoding);
        for (level, image) in (0..).zip(&ours) {
            upload_level(g, format, level, image);
        }
        g.enable(glow::TEXTURE_2D);
        (f.tex_env)(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    }
}

/// Draws the triangles `indices` names from the arrays the client state points at.
///
/// # Safety
/// A GL context is current on this thread and its enabled arrays hold every index.
unsafe fn draw_triangles(g: &glow::Context, indices: &[u32]) {
    let bytes: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
    // SAFETY: the caller's.
    unsafe {
        let buffer = g.create_buffer().unwrap();
        g.bind_buffer(glow::ELEMENT_ARRAY_BUFFER, Some(buffer));
        g.buffer_data_u8_slice(glow::ELEMENT_ARRAY_BUFFER, &bytes, glow::STATIC_DRAW);
        g.draw_elements(glow::TRIANGLES, indices.len() as i32, glow::UNSIGNED_INT, 0);
    }
}

/// Draws `scene` with GL's fixed-function lighting; RGBA8 rows from the top.
fn draw(scene: &Scene) -> Vec<u8> {
    let gl = context(Profile::Compatibility);
    let f = FixedFunction::load(&gl);
    let g = &gl.gl;
    gl.framebuffer(SIZE, scene);
    let (view, projection) = gl_context::view_and_projection(scene);
    f.matrix(GL_PROJECTION, projection);
    f.matrix(GL_MODELVIEW, view);
    // SAFETY: GL calls on the current context; the arrays outlive the draws.
    unsafe {
        g.enable(GL_LIGHTING);
        g.enable(GL_NORMALIZE);
        (f.shade_model)(GL_SMOOTH);
        let local = if scene.viewer == Viewer::Local {
            1.0
        } else {
            0.0
        };
        (f.light_model)(GL_LIGHT_MODEL_LOCAL_VIEWER, [local].as_ptr());
        (f.light_model)(GL_LIGHT_MODEL_AMBIENT, rgba(scene.ambient).as_ptr());
        for (i, light) in scene.lights.iter().enumerate() {
            g.enable(GL_LIGHT0 + i as u32);
            set_light(&f, i as u32, light);
        }
        (f.enable_client_state)(GL_VERTEX_ARRAY);
        (f.enable_client_state)(GL_NORMAL_ARRAY);
        // docs/language.md's "A tour of the language" order: the opaque objects, then the translucent ones blended, in
        // scene order, writing no depth.
        let opaque = scene.objects.iter().filter(|o| !o.is_translucent());
        let translucent = scene.objects.iter().filter(|o| o.is_translucent());
        for object in opaque.chain(translucent) {
            if object.is_translucent() {
                g.enable(glow::BLEND);
                g.blend_func(glow::SRC_ALPHA, glow::ONE_MINUS_SRC_ALPHA);
                g.depth_mask(false);
            }
            // A cut-out is GL's alpha test: the fragment's alpha (the diffuse alpha
            // times, under GL_MODULATE, the texel's) against the cutoff.
            match object.material.alpha_cutoff {
                Some(c) => {
                    g.enable(GL_ALPHA_TEST);
                    (f.alpha_func)(GL_GEQUAL, c as f32);
                    let same_map = object.material.alpha_map.as_ref().is_none_or(|a| {
                        a.channel == phongc::program::Channel::Alpha
                            && modulating_texture(object).as_deref() == Some(&*a.map.path)
                    });
                    assert!(same_map, "GL's alpha is the modulating texture's own");
                }
                None => g.disable(GL_ALPHA_TEST),
            }
            assert_eq!(object.model, Model::Gouraud, "GL's lighting is per vertex");
            assert_eq!(
                object.specular,
                SpecularForm::Halfway,
                "GL's highlight is Blinn's"
            );
            // GL_LIGHT_MODEL_TWO_SIDE: back faces drawn, lit with −N in GL_BACK's material.
            let two_sided = if object.two_sided { 1.0 } else { 0.0 };
            (f.light_model)(GL_LIGHT_MODEL_TWO_SIDE, [two_sided].as_ptr());
            if object.two_sided {
                g.disable(glow::CULL_FACE);
            } else {
                g.enable(glow::CULL_FACE);
            }
            let control = if object.separate_specular {
                GL_SEPARATE_SPECULAR_COLOR
            } else {
                GL_SINGLE_COLOR
            };
            (f.light_model_i)(GL_LIGHT_MODEL_COLOR_CONTROL, control);
            set_material(&f, GL_FRONT, &object.material);
            set_material(
                &f,
                GL_BACK,
                object.back_material.as_ref().unwrap_or(&object.material),
            );
            f.matrix(GL_MODELVIEW, view * phongc_scene::object_matrix(object));
            let mesh = phongc_scene::build_mesh(&object.mesh);
            (f.vertex_pointer)(3, glow::FLOAT, 0, mesh.positions.as_ptr().cast());
            (f.normal_pointer)(glow::FLOAT, 0, mesh.normals.as_ptr().cast());
            match modulating_texture(object) {
                Some(path) => {
                    bind_modulating_texture(&f, g, &path, scene.output);
                    (f.enable_client_state)(GL_TEXTURE_COORD_ARRAY);
                    (f.tex_coord_pointer)(2, glow::FLOAT, 0, mesh.uvs.as_ptr().cast());
                }
                None => {
                    g.disable(glow::TEXTURE_2D);
                    (f.disable_client_state)(GL_TEXTURE_COORD_ARRAY);
                }
            }
            draw_triangles(g, &mesh.indices);
            assert_eq!(g.get_error(), glow::NO_ERROR, "{}", object.name);
        }
    }
    gl.read_top_down(SIZE)
}

/// Draws `scene_text`'s scene through GL's fixed function and asserts it is the
/// reference's image.
fn assert_same_image(what: &str, scene_text: &str) {
    let compilation = phongc::compile_str("ff.phong", scene_text);
    assert!(
        !compilation.has_errors(),
        "{}",
        compilation.render_diagnostics()
    );
    let scene = compilation.program().unwrap().scenes[0].clone();
    let image = draw(&scene);
    gl_context::assert_same_image(what, &image, &scene, SIZE)
}

/// A ball and a floor under a soft-edged spot (cos(cutoff)^exponent far below a level, so
/// that no vertex near the edge can round into or out of it), a directional light and a
/// point light with separate colours.
fn stage(viewer: &str) -> String {
    format!(
        "scene ff {{
            ambient = rgb(0.1, 0.08, 0.06); viewer = {viewer}
            camera {{ eye = (0, 2, 5.5); target = (0, -0.2, 0); fov = 45 }}
            light key {{
                position = (1, 4, 2); spot_direction = (-1, -4.2, -2); spot_cutoff = 40; spot_exponent = 30
                diffuse = rgb(1, 0.9, 0.8); specular = rgb(1, 1, 1); ambient = rgb(0.15, 0.05, 0.05)
                attenuation = (1, 0.05, 0.01)
            }}
            light sun  {{ direction = (-1, -1, -1); color = rgb(0.3, 0.3, 0.4) }}
            light fill {{ position = (-3, 1, 2); diffuse = rgb(0.2, 0.3, 0.2); specular = rgb(0, 0, 0.6) }}
            object ball  {{ mesh = sphere(64, 32); material = jade; model = gouraud; specular = halfway }}
            object floor {{ mesh = plane; material = white_plastic; model = gouraud; specular = halfway
                            translate = (0, -1, 0); scale = (3, 1, 3) }}
        }}"
    )
}

#[test]
fn opengl_fixed_function_lighting_gives_the_reference_image() {
    for viewer in ["infinite", "local"] {
        assert_same_image(
            &format!("GL's fixed function, {viewer} viewer"),
            &stage(viewer),
        );
    }
}

#[test]
fn opengl_two_sided_lighting_gives_the_reference_image() {
    // Leaves tilted away from the camera, so that it sees their undersides, one with a
    // back material of its own; a sphere beside them shows front faces as before.
    let scene = "scene ff {
        ambient = rgb(0.1, 0.1, 0.1); viewer = infinite
        camera { eye = (0, 1.2, 6); target = (0, 0, 0); fov = 45 }
        light sun  { direction = (0.3, -1, -0.4); color = rgb(0.8, 0.8, 0.75) }
        light lamp { position = (0.5, -2.5, 2); diffuse = rgb(0.7, 0.6, 0.5); specular = rgb(1, 1, 1) }
        object leaf  { mesh = plane; material = jade; back_material = gold; two_sided = true
                       model = gouraud; specular = halfway; translate = (-1.2, 0.2, 0); rotate = (-115, 20, 0); scale = 0.8 }
        object plain { mesh = plane; material = white_plastic; two_sided = true
                       model = gouraud; specular = halfway; translate = (0.9, 0.2, 0); rotate = (-115, -20, 0); scale = 0.8 }
        object ball  { mesh = sphere(48, 24); material = ruby; model = gouraud; specular = halfway
                       translate = (0, -1, 0); scale = 0.5 }
    }";
    assert_same_image("GL's two-sided lighting", scene);
}

#[test]
fn opengl_separate_specular_colour_gives_the_reference_image() {
    // A bright diffuse term that saturates beside a strong highlight, on a coarse sphere,
    // so that clamping and interpolating the two sums apart shows.
    let scene = |separate: bool| {
        format!(
            "scene ff {{
                ambient = rgb(0.2, 0.2, 0.2); viewer = infinite
                camera {{ eye = (0, 0.5, 3.5); target = (0, 0, 0); fov = 45 }}
                light key {{ position = (1.5, 2, 2.5); diffuse = rgb(1.6, 1.2, 0.8); specular = rgb(1, 1, 1) }}
                object ball {{ mesh = sphere(16, 8); material = gold; model = gouraud; specular = halfway
                               separate_specular = {separate} }}
            }}"
        )
    };
    assert_same_image("GL's separate specular colour", &scene(true));
    // And it is not the single colour: the images differ where the sums saturate.
    let single = phongc::compile_str("ff.phong", &scene(false));
    let separate = phongc::compile_str("ff.phong", &scene(true));
    let render = |c: &phongc::Compilation| {
        let scene = c.program().unwrap().scenes[0].clone();
        phongc_render::frame_rgba8(
            &phongc_reference::render(&scene, SIZE as u32, SIZE as u32).unwrap(),
        )
        .data
    };
    let differ = render(&single)
        .iter()
        .zip(render(&separate))
        .filter(|(a, b)| a.abs_diff(*b) > 1)
        .count();
    assert!(differ > 100, "only {differ} channels tell the two apart");
}

#[test]
fn opengl_alpha_blending_gives_the_reference_image() {
    // A translucent ball before an opaque one, and two overlapping translucent panes, the
    // later drawn over the earlier.
    let scene = "material glass : white_plastic { diffuse = rgb(0.2, 0.3, 0.5); alpha = 0.35 }
        material red_pane : red_plastic { alpha = 0.5 }
        material green_pane : green_plastic { alpha = 0.6 }
        scene ff {
            ambient = rgb(0.1, 0.1, 0.1); viewer = infinite
            camera { eye = (0, 1, 5); target = (0, 0, 0); fov = 45 }
            light sun  { direction = (-0.5, -1, -0.7); color = rgb(0.9, 0.9, 0.85) }
            object behind { mesh = sphere(48, 24); material = ruby; model = gouraud; specular = halfway
                            translate = (-0.4, 0, -1.5); scale = 0.8 }
            object glass  { mesh = sphere(48, 24); material = glass; model = gouraud; specular = halfway
                            translate = (-0.7, 0, 0.6); scale = 0.7 }
            object red    { mesh = plane; material = red_pane; model = gouraud; specular = halfway
                            translate = (0.5, 0.3, -0.5); rotate = (75, 0, 0); scale = 0.6 }
            object green  { mesh = plane; material = green_pane; model = gouraud; specular = halfway
                            translate = (1, 0.5, -0.3); rotate = (75, 0, 0); scale = 0.6 }
        }";
    assert_same_image("GL's blending", scene);
}

/// A translucent object writes no depth, so every one of its fragments blends, in
/// primitive order: where its surfaces overlap (the corpus teapot's spout and handle over
/// its body; the back and front faces of a two-sided ball) OpenGL blends each, and so
/// must the reference, not only the front-most. OpenGL is the witness, our Vulkan path a
/// second one. The reference that blended the front-most alone was 114 levels off
/// OpenGL's image here, on a fifth of its pixels.
#[test]
fn every_fragment_of_a_translucent_mesh_blends_in_primitive_order() {
    let dir = phongc_tests::repo_root().join("tests/corpus");
    let scene = "material glass : white_plastic { diffuse = rgb(0.2, 0.5, 0.9); specular = rgb(0.5, 0.5, 0.5); alpha = 0.5 }
        material amber : gold { alpha = 0.4 }
        scene ff {
            ambient = rgb(0.2, 0.2, 0.2); viewer = infinite
            camera { eye = (0.4, 1.2, 3); target = (0, 0, 0); fov = 45 }
            light sun { direction = (-0.5, -1, -0.7); color = rgb(0.9, 0.9, 0.85) }
            object floor  { mesh = plane; material = ruby; model = gouraud; specular = halfway
                            translate = (0, -0.6, 0); scale = 3 }
            object teapot { mesh = \"teapot.obj\"; material = glass; model = gouraud; specular = halfway
                            scale = 0.299405; translate = (-0.4, -0.47, 0) }
            object ball   { mesh = sphere(24, 12); material = amber; model = gouraud; specular = halfway
                            two_sided = true; translate = (0.8, 0, 0.3); scale = 0.45 }
        }";
    let scene = phongc_tests::scene_in(&dir, scene.into(), "ff");
    // GL rounds to 8 bits after every blend, the reference once: over layers of alpha a
    // the rounding adds up to under 0.5 / a levels (1.25 for the amber ball), so with the
    // half level of the lighting a pixel may be 2 levels off, as the cross-check allows.
    gl_context::assert_within(
        "GL's blending of overlapping translucent surfaces",
        &draw(&scene),
        &scene,
        SIZE,
        &phongc_render::Bound::CROSS_CHECK,
    );
    let gpu = phongc_tests::gpu();
    let check =
        phongc_render::cross_check(&gpu, &scene, SIZE as u32, SIZE as u32).expect("renders");
    assert!(
        check.failures().is_empty(),
        "Vulkan: {:?}",
        check.failures()
    );
}

/// docs/language.md, "Lights at run time": a dynamic shader (the lights read at run time, per vertex from the object's
/// list) draws what OpenGL's fixed function draws for the same lights, within a level.
#[test]
fn dynamic_lights_give_opengl_fixed_function_image() {
    let gpu = phongc_tests::gpu();
    for viewer in ["infinite", "local"] {
        let compilation = phongc::compile_str("ff.phong", &stage(viewer));
        let mut scene = compilation.program().unwrap().scenes[0].clone();
        for object in &mut scene.objects {
            object.dynamic_lights = true;
        }
        let gl = draw(&scene);
        let ours =
            phongc_render::render_gpu::<phongc_gpu::Rgba8>(&gpu, &scene, SIZE as u32, SIZE as u32)
                .unwrap()
                .image;
        let frame = phongc_reference::render(&scene, SIZE as u32, SIZE as u32).unwrap();
        let interior = phongc_render::away_from_silhouettes(&frame);
        let levels = phongc_image::compare(&ours, &gl, &interior);
        println!(
            "dynamic against GL's fixed function, {viewer} viewer: {} px, worst {} level(s)",
            levels.compared, levels.max_abs
        );
        let failures = phongc_render::judge(
            &levels,
            interior.iter().filter(|&&i| i).count(),
            None,
            &phongc_render::Bound::SAME_IMAGE,
        );
        assert!(failures.is_empty(), "{viewer}: {failures:?}");
    }
}

/// `GL_SRGB8_ALPHA8`: an sRGB-encoded texture, decoded to linear light before filtering.
const GL_SRGB8_ALPHA8: i32 = 0x8C43;

/// Uploads `texture` as level `level` of the bound texture, of internal `format`.
///
/// # Safety
/// A current context with a 2D texture bound.
unsafe fn upload_level(
    g: &glow::Context,
    format: i32,
    level: i32,
    texture: &phongc_scene::Texture,
) {
    let texels: Vec<u8> = texture.texels.iter().flatten().copied().collect();
    // SAFETY: as the caller promises.
    unsafe {
        g.tex_image_2d(
            glow::TEXTURE_2D,
            level,
            format,
            texture.width as i32,
            texture.height as i32,
            0,
            glow::RGBA,
            glow::UNSIGNED_BYTE,
            glow::PixelUnpackData::Slice(Some(&texels)),
        );
    }
}

/// The levels of the bound texture, whose level 0 is `base`, as GL holds them.
///
/// # Safety
/// A current context with a complete 2D texture bound.
unsafe fn read_back_levels(
    g: &glow::Context,
    base: &phongc_scene::Texture,
) -> Vec<phongc_scene::Texture> {
    let count = phongc_scene::mip_level_count(base.width, base.height);
    (0..count)
        .map(|level| {
            let (width, height) = ((base.width >> level).max(1), (base.height >> level).max(1));
            let mut bytes = vec![0u8; (4 * width * height) as usize];
            // SAFETY: as the caller promises; the buffer holds the level.
            unsafe {
                g.pixel_store_i32(glow::PACK_ALIGNMENT, 1);
                g.get_tex_image(
                    glow::TEXTURE_2D,
                    level as i32,
                    glow::RGBA,
                    glow::UNSIGNED_BYTE,
                    glow::PixelPackData::Slice(Some(&mut bytes)),
                );
            }
            phongc_scene::Texture {
                width,
                height,
                texels: bytes
                    .chunks_exact(4)
                    .map(|t| [t[0], t[1], t[2], t[3]])
                    .collect(),
            }
        })
        .collect()
}

/// Mesa's `glGenerateMipmap` against `phongc_scene::mip_chain`, one level at a time: each
/// of Mesa's levels against the one phongc makes from Mesa's level above it, so that
/// rounding does not compound down the chain. Each rounds a mean of four decoded texels
/// to 8 bits (Mesa through its own sRGB tables): at most 1 apart.
fn assert_same_chain(mesa: &[phongc_scene::Texture], encoding: phongc_scene::Encoding) {
    let expected = phongc_scene::mip_level_count(mesa[0].width, mesa[0].height);
    assert_eq!(mesa.len() as u32, expected, "levels");
    for level in 1..mesa.len() {
        let ours = &phongc_scene::mip_chain(&mesa[level - 1], encoding)[1];
        let m = &mesa[level];
        assert_eq!(
            (m.width, m.height),
            (ours.width, ours.height),
            "level {level}"
        );
        let worst = m
            .texels
            .iter()
            .zip(&ours.texels)
            .flat_map(|(a, b)| (0..4).map(|k| a[k].abs_diff(b[k])))
            .max()
            .unwrap_or(0);
        println!(
            "mip level {level} ({}x{}): Mesa's and phongc's texels at most {worst} apart",
            m.width, m.height
        );
        assert!(worst <= 1, "level {level}: texels {worst} apart");
    }
}

/// OpenGL's own texturing (GL 2.1 §3.8, `GL_MODULATE`) against the CPU reference: a real
/// asset (the corpus' Meshlab fuze and its JPEG label) unlit, drawn by GL with lighting
/// off, `glColor` its kd and the label modulating it, uploaded as `GL_SRGB8_ALPHA8`
/// (decoded before filtering), trilinear, repeat. Texture coordinates, the sRGB decode,
/// texel centres, the level of detail and the filter are then GL's, nobody's here; so is
/// the mip chain `glGenerateMipmap` builds, compared texel by texel with phongc's.
#[test]
fn opengl_modulated_texturing_gives_the_reference_image() {
    for output in ["linear", "srgb"] {
        modulated_texturing(output);
    }
}

/// [`opengl_modulated_texturing_gives_the_reference_image`] under scene `output`:
/// `linear` with `GL_RGBA8` and a plain framebuffer, `srgb` with `GL_SRGB8_ALPHA8` and
/// `GL_FRAMEBUFFER_SRGB`.
fn modulated_texturing(output: &str) {
    let dir = phongc_tests::repo_root().join("tests/corpus/mtl");
    let scene = phongc_tests::scene_in(
        &dir,
        format!(
            "material label : white_plastic {{ diffuse = rgb(0.9, 0.85, 0.8) * texture(\"fuze uv.jpg\") }}\n\
             scene s {{ output = {output}; camera {{ eye = (0, 0.3, 3); target = (0, 0, 0); fov = 40 }}\n\
             object fuze {{ mesh = \"fuze.obj\"; material = label; model = unlit; scale = 8; rotate = (-90, 0, 0); translate = (0, -0.893, 0) }} }}"
        ),
        "s",
    );
    let object = &scene.objects[0];
    let Coefficient::Texture { path, scale, .. } = &object.material.diffuse else {
        panic!("a textured diffuse")
    };
    let gl = context(Profile::Compatibility);
    let f = FixedFunction::load(&gl);
    let color: extern "system" fn(f32, f32, f32, f32) =
        entry!(gl, "glColor4f", extern "system" fn(f32, f32, f32, f32));
    let g = &gl.gl;
    gl.framebuffer(SIZE, &scene);
    let (view, projection) = gl_context::view_and_projection(&scene);
    f.matrix(GL_PROJECTION, projection);
    f.matrix(GL_MODELVIEW, view * phongc_scene::object_matrix(object));
    let mesh = phongc_scene::build_mesh(&object.mesh);
    // SAFETY: GL calls on the current context; the arrays outlive the draw.
    unsafe {
        bind_modulating_texture(&f, g, path, scene.output);
        let [r, gr, b] = scale.map(|c| c as f32);
        color(r, gr, b, 1.0);
        (f.enable_client_state)(GL_VERTEX_ARRAY);
        (f.enable_client_state)(GL_TEXTURE_COORD_ARRAY);
        (f.vertex_pointer)(3, glow::FLOAT, 0, mesh.positions.as_ptr().cast());
        (f.tex_coord_pointer)(2, glow::FLOAT, 0, mesh.uvs.as_ptr().cast());
        draw_triangles(g, &mesh.indices);
        assert_eq!(g.get_error(), glow::NO_ERROR);
    }
    let image = gl.read_top_down(SIZE);
    gl_context::assert_within(
        &format!("GL_MODULATE texturing of the fuze's JPEG label, output = {output}"),
        &image,
        &scene,
        SIZE,
        &texturing_bound(scene.output),
    );
}

/// What GL's texturing is held to under `output`. An sRGB texture is decoded to floats
/// before it is filtered: the same image, within a level. A `GL_RGBA8` texture (`linear`)
/// is filtered by llvmpipe in 8-bit arithmetic, each bilinear sample and the blend of two
/// levels rounded to a level, so a texel may be up to one level from the exact filter's
/// before GL rounds the colour: one level more than the same image, on the few pixels
/// where the roundings add up (the cross-check's bound: 2 levels, 99.9% within one).
fn texturing_bound(output: phongc::program::Output) -> phongc_render::Bound {
    match output {
        phongc::program::Output::Srgb => phongc_render::Bound::SAME_IMAGE,
        phongc::program::Output::Linear => phongc_render::Bound::CROSS_CHECK,
    }
}

/// OpenGL's lit texturing: the fuze's JPEG label modulating the colour GL lights per
/// vertex (`GL_MODULATE`), with the specular sum added after texturing
/// (`GL_SEPARATE_SPECULAR_COLOR`) and without (the highlight modulated too). docs/language.md's "The lighting equation"
/// per-vertex models apply a map so: the vertex stage sums the terms the map multiplies
/// apart, and the fragment multiplies them by the texel. Sampling the map per vertex
/// instead (as phongc did) blurs the label to the mesh's vertex spacing: 87 levels off.
#[test]
fn opengl_lit_modulated_texturing_gives_the_reference_image() {
    let dir = phongc_tests::repo_root().join("tests/corpus/mtl");
    let cases = [
        ("separate specular", "rgb(0.6, 0.6, 0.6)", true),
        (
            "single colour",
            "rgb(0.6, 0.6, 0.6) * texture(\"fuze uv.jpg\")",
            false,
        ),
    ];
    for ((what, specular, separate), output) in cases
        .into_iter()
        .flat_map(|case| ["linear", "srgb"].map(|output| (case, output)))
    {
        let what = format!("{what}, output = {output}");
        let scene = phongc_tests::scene_in(
            &dir,
            format!(
                "material label {{ ambient = rgb(0.25, 0.25, 0.25) * texture(\"fuze uv.jpg\"); diffuse = rgb(0.9, 0.85, 0.8) * texture(\"fuze uv.jpg\"); specular = {specular}; shininess = 30 }}\n\
                 scene s {{ output = {output}; ambient = rgb(0.2, 0.2, 0.2); camera {{ eye = (0, 0.3, 3); target = (0, 0, 0); fov = 40 }}\n\
                 light sun {{ direction = (-1, -0.6, -1); color = rgb(0.8, 0.8, 0.8) }}\n\
                 light lamp {{ position = (1.5, 1, 2.5); color = rgb(0.7, 0.65, 0.6); attenuation = (1, 0.05, 0) }}\n\
                 object fuze {{ mesh = \"fuze.obj\"; material = label; model = gouraud; specular = halfway; separate_specular = {separate}; scale = 8; rotate = (-90, 0, 0); translate = (0, -0.893, 0) }} }}"
            ),
            "s",
        );
        let image = draw(&scene);
        gl_context::assert_within(
            &format!("GL's lit GL_MODULATE of the fuze's label, {what}"),
            &image,
            &scene,
            SIZE,
            &texturing_bound(scene.output),
        );
        // And phongc's own shaders draw what the reference does.
        let gpu = phongc_tests::gpu();
        let check =
            phongc_render::cross_check(&gpu, &scene, SIZE as u32, SIZE as u32).expect("renders");
        assert!(
            check.failures().is_empty(),
            "{what}: {:?}",
            check.failures()
        );
    }
}

/// OpenGL's alpha test (`glAlphaFunc(GL_GEQUAL, 0.5)`) draws Quaternius's bush as the
/// reference draws its cut-out (docs/language.md "Cut-outs"): its RGBA leaf texture under
/// GL_MODULATE, lit per vertex, the fragments whose texel alpha is below ½ discarded and
/// the rest drawn opaque with depth written, under both outputs. Beyond the colours of
/// the pixels away from silhouettes, what GL covers must be what the reference covers
/// wherever the reference decides it: a pixel it does not mark fragile shows background in
/// both or in neither.
#[test]
fn opengl_alpha_test_draws_the_reference_cut_out() {
    let dir = phongc_tests::repo_root().join("tests/corpus/mtl/bush");
    for output in ["srgb", "linear"] {
        let scene = phongc_tests::scene_in(
            &dir,
            format!(
                "material leaves {{ ambient = 0.25 * texture(\"Leaves_TwistedTree_C.png\"); diffuse = 0.9 * texture(\"Leaves_TwistedTree_C.png\")\n\
                 specular = rgb(0.3, 0.3, 0.3); shininess = 20; alpha = texture(\"Leaves_TwistedTree_C.png\"); alpha_cutoff = 0.5 }}\n\
                 scene s {{ output = {output}; ambient = rgb(0.3, 0.3, 0.3); camera {{ eye = (0.4, 1.4, 3.4); target = (0, 0.5, 0); fov = 36 }}\n\
                 light sun {{ direction = (-0.3, -0.5, -1); color = rgb(0.9, 0.9, 0.85) }}\n\
                 object bush {{ mesh = \"Bush_Common.obj\"; material = leaves; model = gouraud; specular = halfway; separate_specular = true; two_sided = true }} }}"
            ),
            "s",
        );
        assert!(scene.objects[0].is_cutout() && !scene.objects[0].is_translucent());
        let image = draw(&scene);
        let what = format!("GL's alpha test of the bush, output = {output}");
        gl_context::assert_within(&what, &image, &scene, SIZE, &texturing_bound(scene.output));
        let frame = phongc_reference::render(&scene, SIZE as u32, SIZE as u32).unwrap();
        let background = |px: &[u8]| px[..3] == [0, 0, 0];
        let (mut decided, mut disagree, mut discarded) = (0, 0, 0);
        for (p, px) in image.chunks_exact(4).enumerate() {
            if frame.fragile[p] {
                continue;
            }
            decided += 1;
            let reference_background = frame.object[p] == phongc_reference::BACKGROUND;
            disagree += usize::from(reference_background != background(px));
            discarded += usize::from(reference_background);
        }
        println!("{what}: {disagree} of {decided} decided pixels covered by one only");
        // The quads' own area is most of the frame; what the test discarded shows through.
        assert!(
            discarded > decided / 4,
            "{what}: the alpha test discarded nothing"
        );
        assert_eq!(
            disagree, 0,
            "{what}: GL and the reference cover different pixels"
        );
    }
}
