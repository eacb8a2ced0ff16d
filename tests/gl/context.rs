//! A current OpenGL context with no surface (Mesa's llvmpipe through EGL), shared by the
//! tests that draw through a real GL driver. Without one they fail with the packages to
//! install; they never skip.

// Each test that includes this module uses part of it.
#![allow(dead_code)]

use khronos_egl as egl;

const INSTALL: &str = "apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri";
const EGL_PLATFORM_SURFACELESS_MESA: egl::Enum = 0x31DD;
const GL_FIRST_VERTEX_CONVENTION: u32 = 0x8E4D;

/// Which kind of context.
#[derive(Clone, Copy, Debug)]
pub enum Profile {
    /// OpenGL 3.3 core, as a modern engine asks for.
    Core33,
    /// The compatibility profile, which keeps the fixed-function pipeline.
    Compatibility,
}

/// A current context and the EGL instance behind it.
pub struct Gl {
    pub gl: glow::Context,
    pub egl: egl::DynamicInstance<egl::EGL1_5>,
}

pub fn context(profile: Profile) -> Gl {
    let fail = |what: &str, e: &dyn std::fmt::Debug| -> ! {
        panic!("this test needs OpenGL through EGL ({what}: {e:?}); on Debian: {INSTALL}")
    };
    // SAFETY: loading libEGL runs its initialisers, as any GL program does.
    let lib = unsafe { egl::DynamicInstance::<egl::EGL1_5>::load_required() }
        .unwrap_or_else(|e| fail("loading libEGL.so.1", &e));
    // SAFETY: the surfaceless platform takes no native display.
    let display = unsafe {
        lib.get_platform_display(
            EGL_PLATFORM_SURFACELESS_MESA,
            egl::DEFAULT_DISPLAY,
            &[egl::ATTRIB_NONE],
        )
    }
    .unwrap_or_else(|e| fail("the surfaceless display", &e));
    lib.initialize(display)
        .unwrap_or_else(|e| fail("eglInitialize", &e));
    lib.bind_api(egl::OPENGL_API)
        .unwrap_or_else(|e| fail("eglBindAPI(OpenGL)", &e));
    let config = lib
        .choose_first_config(
            display,
            &[
                egl::RENDERABLE_TYPE,
                egl::OPENGL_BIT,
                egl::SURFACE_TYPE,
                egl::PBUFFER_BIT,
                egl::NONE,
            ],
        )
        .unwrap_or_else(|e| fail("eglChooseConfig", &e))
        .unwrap_or_else(|| fail("eglChooseConfig", &"no OpenGL config"));
    let attributes: &[egl::Int] = match profile {
        Profile::Core33 => &[
            egl::CONTEXT_MAJOR_VERSION,
            3,
            egl::CONTEXT_MINOR_VERSION,
            3,
            egl::CONTEXT_OPENGL_PROFILE_MASK,
            egl::CONTEXT_OPENGL_CORE_PROFILE_BIT,
            egl::NONE,
        ],
        Profile::Compatibility => &[
            egl::CONTEXT_OPENGL_PROFILE_MASK,
            egl::CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
            egl::NONE,
        ],
    };
    let context = lib
        .create_context(display, config, None, attributes)
        .unwrap_or_else(|e| fail(&format!("an OpenGL {profile:?} context"), &e));
    lib.make_current(display, None, None, Some(context))
        .unwrap_or_else(|e| fail("eglMakeCurrent without a surface", &e));
    // SAFETY: the context is current on this thread, and EGL returns GL entry points.
    let gl = unsafe {
        glow::Context::from_loader_function(|name| {
            lib.get_proc_address(name)
                .map_or(std::ptr::null(), |f| f as *const std::ffi::c_void)
        })
    };
    Gl { gl, egl: lib }
}

impl Gl {
    /// A GL entry point glow does not wrap.
    pub fn entry_point(&self, name: &str) -> extern "system" fn() {
        self.egl
            .get_proc_address(name)
            .unwrap_or_else(|| panic!("{name}: not exported by this GL driver"))
    }

    /// `glProvokingVertex(GL_FIRST_VERTEX_CONVENTION)`.
    pub fn provoking_vertex_first(&self) {
        let f = self.entry_point("glProvokingVertex");
        // SAFETY: glProvokingVertex's signature is `void (GLenum)`.
        let f: extern "system" fn(u32) = unsafe { std::mem::transmute(f) };
        f(GL_FIRST_VERTEX_CONVENTION);
    }

    /// A colour and depth framebuffer of `size`² for `scene` (its output: RGBA8, or sRGB
    /// with GL_FRAMEBUFFER_SRGB), bound and cleared to its background.
    pub fn framebuffer(&self, size: i32, scene: &phongc::program::Scene) {
        use glow::HasContext;
        let g = &self.gl;
        // `output = srgb`: an sRGB colour buffer, and GL_FRAMEBUFFER_SRGB so that GL
        // encodes what is written (and the clear colour) and blends in linear light.
        let srgb = scene.output == phongc::program::Output::Srgb;
        let color = if srgb {
            glow::SRGB8_ALPHA8
        } else {
            glow::RGBA8
        };
        let background = scene.background;
        // SAFETY: plain GL calls on the current context.
        unsafe {
            let framebuffer = g.create_framebuffer().unwrap();
            g.bind_framebuffer(glow::FRAMEBUFFER, Some(framebuffer));
            if srgb {
                g.enable(glow::FRAMEBUFFER_SRGB);
            } else {
                g.disable(glow::FRAMEBUFFER_SRGB);
            }
            for (attachment, format) in [
                (glow::COLOR_ATTACHMENT0, color),
                (glow::DEPTH_ATTACHMENT, glow::DEPTH_COMPONENT24),
            ] {
                let renderbuffer = g.create_renderbuffer().unwrap();
                g.bind_renderbuffer(glow::RENDERBUFFER, Some(renderbuffer));
                g.renderbuffer_storage(glow::RENDERBUFFER, format, size, size);
                g.framebuffer_renderbuffer(
                    glow::FRAMEBUFFER,
                    attachment,
                    glow::RENDERBUFFER,
                    Some(renderbuffer),
                );
            }
            assert_eq!(
                g.check_framebuffer_status(glow::FRAMEBUFFER),
                glow::FRAMEBUFFER_COMPLETE
            );
            g.viewport(0, 0, size, size);
            let [r, gr, b] = background.map(|c| c as f32);
            g.clear_color(r, gr, b, 1.0);
            g.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
            g.enable(glow::DEPTH_TEST);
            g.depth_func(glow::LESS);
            // The mesh's counter-clockwise triangles are front faces, as in GL's default.
            g.enable(glow::CULL_FACE);
            g.cull_face(glow::BACK);
            g.front_face(glow::CCW);
        }
    }

    /// The framebuffer's RGBA8 rows from the top.
    pub fn read_top_down(&self, size: i32) -> Vec<u8> {
        use glow::HasContext;
        let mut pixels = vec![0u8; (size * size * 4) as usize];
        // SAFETY: the buffer holds size² RGBA8 pixels.
        unsafe {
            self.gl.read_pixels(
                0,
                0,
                size,
                size,
                glow::RGBA,
                glow::UNSIGNED_BYTE,
                glow::PixelPackData::Slice(Some(&mut pixels)),
            );
        }
        // GL reads rows bottom-up.
        let row = (size * 4) as usize;
        pixels.chunks(row).rev().flatten().copied().collect()
    }
}

/// A GL host's own camera for `scene`: the view and glam's OpenGL projection (depth to
/// [−1, 1]) of a square image.
pub fn view_and_projection(scene: &phongc::program::Scene) -> (glam::DMat4, glam::DMat4) {
    use glam::DVec3;
    let camera = &scene.camera;
    let view = glam::dcamera::rh::view::look_at_mat4(
        DVec3::from(camera.eye),
        DVec3::from(camera.target),
        DVec3::from(camera.up),
    );
    let projection = glam::dcamera::rh::proj::opengl::perspective(
        camera.fov_degrees.to_radians(),
        1.0,
        camera.near,
        camera.far,
    );
    (view, projection)
}

/// Asserts that `image` (RGBA8 rows from the top, `size`²), drawn by OpenGL, is the CPU
/// reference's rendering of `scene` as [`phongc_render::Bound::SAME_IMAGE`] says, compared
/// away from silhouettes (where GL and the reference may rasterize another triangle: GL
/// draws no primitive ids to tell).
pub fn assert_same_image(what: &str, image: &[u8], scene: &phongc::program::Scene, size: i32) {
    assert_within(what, image, scene, size, &phongc_render::Bound::SAME_IMAGE);
}

/// [`assert_same_image`] within `bound`.
pub fn assert_within(
    what: &str,
    image: &[u8],
    scene: &phongc::program::Scene,
    size: i32,
    bound: &phongc_render::Bound,
) {
    let frame = phongc_reference::render(scene, size as u32, size as u32).unwrap();
    let reference = phongc_render::frame_rgba8(&frame);
    let interior = phongc_render::away_from_silhouettes(&frame);
    let covered = frame
        .object
        .iter()
        .filter(|&&o| o != phongc_reference::BACKGROUND)
        .count();
    let levels = phongc_image::compare(image, &reference.data, &interior);
    println!(
        "{what}: {} of {covered} covered pixels compared, worst {} level(s)",
        levels.compared, levels.max_abs
    );
    let failures = phongc_render::judge(&levels, covered, None, bound);
    assert!(failures.is_empty(), "{what}: {failures:?}");
}
