//! What a shader does not need is not in it, checked on the validated naga module the
//! targets are written from: which uniform members its code reads, which math functions
//! it calls, which statements it has.

use naga::{Expression, MathFunction, Module, Statement, TypeInner};
use phongc::plan::VertexAttribute;
use std::collections::BTreeSet;

fn only_shader(text: &str) -> phongc::CompiledShader {
    let compilation = phongc::compile_str("p.phong", text);
    assert!(
        !compilation.has_errors(),
        "{}",
        compilation.render_diagnostics()
    );
    compilation.shaders().unwrap().remove(0)
}

fn functions(module: &Module) -> impl Iterator<Item = &naga::Function> {
    module
        .functions
        .iter()
        .map(|(_, f)| f)
        .chain(module.entry_points.iter().map(|e| &e.function))
}

/// How many times the module's code calls `fun`.
fn math_calls(module: &Module, fun: MathFunction) -> usize {
    functions(module)
        .flat_map(|f| f.expressions.iter())
        .filter(|(_, e)| matches!(e, Expression::Math { fun: f, .. } if *f == fun))
        .count()
}

/// The members of the uniform struct called `struct_name` that the code reads.
fn members_read(module: &Module, struct_name: &str) -> BTreeSet<String> {
    let mut read = BTreeSet::new();
    for f in functions(module) {
        for (_, e) in f.expressions.iter() {
            let Expression::AccessIndex { base, index } = *e else {
                continue;
            };
            let Expression::GlobalVariable(g) = f.expressions[base] else {
                continue;
            };
            let ty = &module.types[module.global_variables[g].ty];
            if let TypeInner::Struct { members, .. } = &ty.inner
                && ty.name.as_deref() == Some(struct_name)
            {
                read.extend(members[index as usize].name.clone());
            }
        }
    }
    read
}

fn has_loop(block: &naga::Block) -> bool {
    block.iter().any(|s| match s {
        Statement::Loop { .. } => true,
        Statement::Block(b) => has_loop(b),
        Statement::If { accept, reject, .. } => has_loop(accept) || has_loop(reject),
        Statement::Switch { cases, .. } => cases.iter().any(|c| has_loop(&c.body)),
        _ => false,
    })
}

/// The names of `shader`'s varyings, in order.
fn varying_names(shader: &phongc::CompiledShader) -> Vec<&'static str> {
    shader
        .plan
        .interface()
        .varyings
        .iter()
        .map(|v| v.name)
        .collect()
}

fn set(names: &[&str]) -> BTreeSet<String> {
    names.iter().map(|n| n.to_string()).collect()
}

#[test]
fn a_diffuse_only_directional_shader_has_no_pow_no_view_vector_and_no_eye_uniform() {
    let matte = only_shader(
        "material matte { diffuse = rgb(0.5, 0.4, 0.3) }\n\
         shader s { material = matte; model = phong; lights = [directional] }",
    );
    let module = &matte.validated.module;
    assert_eq!(math_calls(module, MathFunction::Pow), 0);
    // No eye position or view direction read: there is no view vector to compute.
    assert_eq!(
        members_read(module, "Camera"),
        set(&["model_view_proj", "normal_matrix"])
    );
    // L is the host's; no ambient (ka = 0), no attenuation, no material uniform.
    assert_eq!(
        members_read(module, "Lights"),
        set(&["light0_color", "light0_to_light"])
    );
    assert!(matte.plan.interface().binding(2).is_none());
    // Only the normal is passed on: no world position without a point light or a viewer.
    let varyings = varying_names(&matte);
    assert_eq!(varyings, ["world_normal"]);

    // The same shader with a highlight reads the eye and calls pow: the checks above see
    // what a specular term adds.
    let shiny = only_shader(
        "material shiny { diffuse = rgb(0.5, 0.4, 0.3); specular = rgb(1, 1, 1); shininess = 32 }\n\
         shader s { material = shiny; model = phong; lights = [directional] }",
    );
    let module = &shiny.validated.module;
    assert_eq!(math_calls(module, MathFunction::Pow), 1);
    assert!(members_read(module, "Camera").contains("eye_position"));
}

#[test]
fn an_unlit_shader_declares_no_normal_and_no_lights() {
    let shader = only_shader("shader s { material = emerald; model = unlit }");
    let module = &shader.validated.module;
    // One matrix to clip space: nothing reads the world position.
    assert_eq!(members_read(module, "Camera"), set(&["model_view_proj"]));
    assert!(members_read(module, "Lights").is_empty());
    assert!(shader.plan.interface().binding(1).is_none());
    let inputs: Vec<&str> = shader
        .plan
        .interface()
        .vertex_inputs
        .iter()
        .map(|v| v.name)
        .collect();
    assert_eq!(inputs, ["position"]);
    assert_eq!(
        math_calls(module, MathFunction::Dot),
        0,
        "no lighting at all"
    );
}

#[test]
fn vertex_colours_are_read_only_where_a_coefficient_uses_them() {
    let plain = only_shader("shader s { material = ruby; model = gouraud; lights = [point] }");
    assert!(!plain.plan.interface().has_input(VertexAttribute::Color));
    let tinted = only_shader(
        "material t : ruby { diffuse = 0.5 * vertex_color }\nshader s { material = t; model = gouraud; lights = [point] }",
    );
    assert!(tinted.plan.interface().has_input(VertexAttribute::Color));
    assert!(tinted.wgsl().unwrap().contains("@location(2) color"));
}

#[test]
fn lights_are_specialised_by_kind_with_no_loop() {
    let shader = only_shader(
        "shader s { material = ruby; model = blinn; lights = [point, directional, point] }",
    );
    let module = &shader.validated.module;
    // Each light reads exactly its kind's fields, unrolled: no loop over light slots.
    assert_eq!(
        members_read(module, "Lights"),
        set(&[
            "ambient",
            "light0_attenuation",
            "light0_color",
            "light0_position",
            "light1_color",
            "light1_to_light",
            "light2_attenuation",
            "light2_color",
            "light2_position",
        ])
    );
    assert!(!functions(module).any(|f| has_loop(&f.body)));
    // One highlight per light.
    assert_eq!(math_calls(module, MathFunction::Pow), 3);
}

#[test]
fn equal_variants_are_compiled_once_and_share_their_module() {
    // 24 objects, 24 materials: one variant per material; and two objects of one material.
    let names: Vec<String> = phongc::compile_str("x.phong", "")
        .program()
        .unwrap()
        .materials
        .iter()
        .map(|m| m.name.clone())
        .collect();
    let mut text = String::from("scene s {\n light sun { direction = (0, 0, -1) }\n");
    for (i, m) in names.iter().enumerate() {
        text += &format!(" object o{i} {{ mesh = cube; material = {m}; model = phong }}\n");
    }
    text += " object again { mesh = sphere(8, 4); material = ruby; model = phong }\n}\n";
    text += "shader u1 { model = gouraud; lights = [point] }\nshader u2 { model = gouraud; lights = [point] }\n";
    let shaders = phongc::compile_str("v.phong", &text).shaders().unwrap();
    let variants = phongc::Variants::of(shaders.iter().map(|s| &s.plan));
    assert_eq!(shaders.len(), 27);
    assert_eq!(
        variants.len(),
        25,
        "24 materials + one uniform-driven variant"
    );
    let find = |n: &str| shaders.iter().find(|s| s.name() == n).unwrap();
    let ruby = names.iter().position(|m| m == "ruby").unwrap();
    assert!(std::sync::Arc::ptr_eq(
        &find(&format!("s.o{ruby}")).validated,
        &find("s.again").validated
    ));
    assert!(std::sync::Arc::ptr_eq(
        &find("u1").validated,
        &find("u2").validated
    ));
}

#[test]
fn per_frame_constants_are_not_recomputed_per_pixel() {
    // Directional light, infinite viewer, halfway: L, V and H all come from the host.
    let shader = only_shader(
        "shader s { material = ruby; model = blinn; lights = [directional]; viewer = infinite }",
    );
    let module = &shader.validated.module;
    assert_eq!(
        math_calls(module, MathFunction::InverseSqrt),
        1,
        "N's normalization only"
    );
    assert_eq!(
        members_read(module, "Lights"),
        set(&[
            "ambient",
            "light0_color",
            "light0_halfway",
            "light0_to_light"
        ])
    );
    // No light computes with V, so it is neither declared nor read.
    assert_eq!(
        members_declared(module, "Camera"),
        set(&["model_view_proj", "normal_matrix"])
    );
    // With a local viewer, V and H depend on the position and are computed per pixel.
    let local = only_shader(
        "shader s { material = ruby; model = blinn; lights = [directional]; viewer = local }",
    );
    let module = &local.validated.module;
    assert!(!members_declared(module, "Lights").contains("light0_halfway"));
    assert!(members_read(module, "Lights").contains("light0_to_light"));
    assert_eq!(
        math_calls(module, MathFunction::InverseSqrt),
        3,
        "N, V and H are normalized"
    );
}

#[test]
fn uvs_samplers_and_textures_are_declared_only_where_a_coefficient_is_textured() {
    let file = phongc_tests::repo_root().join("shaders/scenes/textured.phong");
    let compilation = phongc::compile(phongc::load_sources(std::slice::from_ref(&file)).unwrap());
    let shaders = compilation.shaders().unwrap();
    let shader = |name: &str| shaders.iter().find(|s| s.name() == name).unwrap();
    let kinds = |s: &phongc::CompiledShader| -> Vec<(u32, &'static str)> {
        let i = &s.plan.interface();
        i.bindings
            .iter()
            .map(|b| (b.binding, b.kind.name()))
            .collect()
    };
    // `banded` textures ambient and diffuse with one file: one texture, sampled once, one
    // sampler, UVs passed on.
    let globe = shader("textured.globe");
    assert_eq!(
        kinds(globe),
        [
            (0, "uniform"),
            (1, "uniform"),
            (3, "sampler"),
            (4, "texture")
        ]
    );
    assert!(globe.plan.interface().has_input(VertexAttribute::Uv));
    assert!(
        globe
            .plan
            .interface()
            .varying(phongc::plan::VaryingValue::Uv)
            .is_some()
    );
    // Per fragment: at the level of detail of the fragment's own derivatives (trilinear).
    let wgsl = globe.wgsl().unwrap();
    assert_eq!(wgsl.matches("textureSample(").count(), 1, "{wgsl}");
    assert!(!wgsl.contains("textureSampleLevel("), "{wgsl}");
    // Two files: two textures, each sampled once.
    let two = phongc::compile(vec![phongc::Source {
        name: "two_files.phong".into(),
        dir: file.parent().unwrap().to_path_buf(),
        text: "material m { ambient = texture(\"bands.png\"); \
         diffuse = texture(\"../../crates/phongc-example-engine/shaders/bands.png\") }\n\
         shader s { material = m; model = phong; lights = [point] }"
            .to_string(),
    }]);
    let two = &two.shaders().unwrap()[0];
    assert_eq!(
        kinds(two),
        [
            (0, "uniform"),
            (1, "uniform"),
            (3, "sampler"),
            (4, "texture"),
            (5, "texture")
        ]
    );
    let wgsl = two.wgsl().unwrap();
    assert_eq!(wgsl.matches("textureSample(").count(), 2, "{wgsl}");
    // `banded_matte` textures only the diffuse; lit per vertex (Gouraud), with the texture
    // applied per fragment (GL_MODULATE): the vertex stage sums the diffuse terms apart, in
    // a varying of their own, samples nothing, and passes the UV on; the fragment stage
    // samples the map once, at its own level of detail.
    let bead = shader("textured.bead");
    assert_eq!(
        kinds(bead),
        [
            (0, "uniform"),
            (1, "uniform"),
            (3, "sampler"),
            (4, "texture")
        ]
    );
    assert!(bead.plan.interface().has_input(VertexAttribute::Uv));
    let varyings = varying_names(bead);
    assert_eq!(varyings, ["color", "diffuse_texture_part", "uv"]);
    let wgsl = bead.wgsl().unwrap();
    assert_eq!(wgsl.matches("textureSample(").count(), 1, "{wgsl}");
    assert!(!wgsl.contains("textureSampleLevel("), "{wgsl}");
    // The plain part has no diffuse term, and the diffuse part reads no view vector.
    let function = |name: &str| {
        let start = wgsl.find(&format!("fn {name}(")).unwrap();
        let end = wgsl[start..].find("\n}\n").unwrap();
        wgsl[start..start + end].to_string()
    };
    assert!(!function("shade").contains("DIFFUSE"), "{wgsl}");
    let part = function("shade_diffuse_texture_part");
    assert!(part.contains("DIFFUSE_SCALE"), "{part}");
    assert!(
        !part.contains("eye_position") && !part.contains("AMBIENT"),
        "{part}"
    );
    // With an opacity map as well, the same UV is passed on once and both maps are read
    // per fragment.
    let masked = phongc::compile(vec![phongc::Source {
        name: "masked.phong".into(),
        dir: file.parent().unwrap().to_path_buf(),
        text:
            "material m { diffuse = texture(\"bands.png\"); alpha = texture(\"bands.png\", red) }\n\
         shader s { material = m; model = gouraud; lights = [point] }"
                .to_string(),
    }]);
    let masked = &masked.shaders().unwrap()[0];
    let interface = masked.plan.interface();
    assert_eq!(
        interface.varyings.iter().filter(|v| v.name == "uv").count(),
        1
    );
    let wgsl = masked.wgsl().unwrap();
    assert_eq!(wgsl.matches("textureSample(").count(), 2, "{wgsl}");
    assert!(!wgsl.contains("textureSampleLevel("), "{wgsl}");
    // A Gouraud shader without maps passes neither a UV nor a part on.
    let plain = only_shader("shader s { material = ruby; model = gouraud; lights = [point] }");
    let names = varying_names(&plain);
    assert_eq!(names, ["color"]);
    // Without a texture: no UV, no sampler, no texture.
    let plain = only_shader("shader s { material = ruby; model = phong; lights = [point] }");
    assert!(!plain.plan.interface().has_input(VertexAttribute::Uv));
    let text = plain.wgsl().unwrap();
    for absent in ["sampler", "texture", "uv"] {
        assert!(!text.contains(absent), "`{absent}` in:\n{text}");
    }
}

#[test]
fn squaring_and_schlick_powers_emit_no_pow() {
    let power = |form: &str, n: &str| {
        let text = format!(
            "material m {{ diffuse = rgb(0.5, 0.5, 0.5); specular = rgb(1, 1, 1); shininess = {n} }}\n\
             shader s {{ material = m; model = phong; lights = [directional]; power = {form} }}"
        );
        only_shader(&text).wgsl().unwrap()
    };
    assert!(power("exact", "32").contains("pow("));
    // x³² is five squarings; x¹⁰ = x⁸ · x² is three squarings and one product.
    let squared = power("squaring", "32");
    assert!(!squared.contains("pow("), "{squared}");
    let squared_10 = power("squaring", "10");
    assert!(!squared_10.contains("pow("), "{squared_10}");
    let schlick = power("schlick", "32");
    assert!(!schlick.contains("pow("), "{schlick}");
    assert!(schlick.contains(" / "), "{schlick}");
    // Without a baked material n is a uniform, so squaring is an error.
    let compilation = phongc::compile_str(
        "p.phong",
        "shader s { model = phong; lights = [point]; power = squaring }",
    );
    assert!(compilation.has_errors());
}

/// The members of the uniform struct called `struct_name` that the module declares.
fn members_declared(module: &Module, struct_name: &str) -> BTreeSet<String> {
    module
        .types
        .iter()
        .filter(|(_, ty)| ty.name.as_deref() == Some(struct_name))
        .flat_map(|(_, ty)| match &ty.inner {
            TypeInner::Struct { members, .. } => members.clone(),
            _ => Vec::new(),
        })
        .filter_map(|m| m.name)
        .collect()
}

#[test]
fn a_point_light_beside_constant_halfway_vectors_reads_the_view_direction() {
    // The directional light's H is a uniform, but the point light computes its H from V.
    let shader = only_shader(
        "shader s { material = ruby; model = gouraud; specular = halfway; viewer = infinite;\n\
         lights = [directional, point] }",
    );
    let module = &shader.validated.module;
    assert!(members_read(module, "Lights").contains("light0_halfway"));
    assert!(!members_declared(module, "Lights").contains("light1_halfway"));
    assert!(members_read(module, "Camera").contains("view_direction"));
    assert_eq!(
        members_declared(module, "Camera"),
        members_read(module, "Camera")
    );
}

#[test]
fn a_spot_light_reads_its_cone_and_no_other_light_does() {
    let shader = only_shader(
        "shader s { material = ruby; model = phong; lights = [spot, point, directional] }",
    );
    let module = &shader.validated.module;
    let read = members_read(module, "Lights");
    for cone in ["spot_direction", "spot_cos_cutoff", "spot_exponent"] {
        assert!(read.contains(&format!("light0_{cone}")), "{read:?}");
        for other in ["light1", "light2"] {
            assert!(!read.contains(&format!("{other}_{cone}")), "{read:?}");
        }
    }
    // The cone's pow and the three highlights.
    assert_eq!(math_calls(module, MathFunction::Pow), 4);
    // Without a spot light, no cone anywhere: the declarations, the code, the text.
    let point = only_shader(
        "shader s { material = ruby; model = phong; lights = [point, point, directional] }",
    );
    let declared = members_declared(&point.validated.module, "Lights");
    assert!(!declared.iter().any(|m| m.contains("spot")), "{declared:?}");
    assert_eq!(math_calls(&point.validated.module, MathFunction::Pow), 3);
    assert!(!point.wgsl().unwrap().contains("spot"));
}

#[test]
fn separate_light_colours_are_read_only_for_the_terms_kept() {
    // All three terms: ambient, diffuse and specular colours per light, no `color`.
    let all = only_shader(
        "shader s { material = ruby; model = phong; lights = [point]; light_colors = separate }",
    );
    let read = members_read(&all.validated.module, "Lights");
    assert_eq!(
        read,
        set(&[
            "ambient",
            "light0_ambient",
            "light0_attenuation",
            "light0_diffuse",
            "light0_position",
            "light0_specular",
        ])
    );
    // No specular term (black ks), no ambient term (black ka): neither colour.
    let matte = only_shader(
        "material matte { diffuse = rgb(0.5, 0.5, 0.5) }\n\
         shader s { material = matte; model = phong; lights = [directional]; light_colors = separate }",
    );
    assert_eq!(
        members_declared(&matte.validated.module, "Lights"),
        set(&["light0_diffuse", "light0_to_light"])
    );
    // One colour, as before the feature: `color` alone.
    let single = only_shader("shader s { material = ruby; model = phong; lights = [point] }");
    let declared = members_declared(&single.validated.module, "Lights");
    assert!(declared.contains("light0_color"), "{declared:?}");
    assert!(
        !declared
            .iter()
            .any(|m| m.ends_with("_diffuse") || m.ends_with("_specular")),
        "{declared:?}"
    );
}

#[test]
fn a_one_sided_shader_reads_no_facing_and_a_two_sided_one_selects_only_what_differs() {
    let one = only_shader("shader s { material = ruby; model = phong; lights = [point] }");
    assert!(!one.wgsl().unwrap().contains("front_facing"));
    // The same material on both sides: only N is chosen by the face.
    let same = only_shader(
        "shader s { material = ruby; model = phong; lights = [point]; two_sided = true }",
    );
    let wgsl = same.wgsl().unwrap();
    assert!(wgsl.contains("@builtin(front_facing)"), "{wgsl}");
    assert!(!wgsl.contains("BACK_"), "{wgsl}");
    assert_eq!(
        selects(&same.validated.module, "shade"),
        selects(&one.validated.module, "shade") + 1
    );
    // A back material of other colours: its constants, chosen by the face.
    let other = only_shader(
        "shader s { material = ruby; model = phong; lights = [point]; two_sided = true; back_material = jade }",
    );
    let wgsl = other.wgsl().unwrap();
    assert!(
        wgsl.contains("BACK_DIFFUSE") && wgsl.contains("BACK_SPECULAR"),
        "{wgsl}"
    );
    // Per vertex: each vertex lit for both faces, a second varying, no facing in `shade`'s
    // callers beyond the two calls.
    let gouraud = only_shader(
        "shader s { material = ruby; model = gouraud; lights = [point]; two_sided = true }",
    );
    let wgsl = gouraud.wgsl().unwrap();
    assert!(wgsl.contains("back_color"), "{wgsl}");
    assert_eq!(wgsl.matches("shade(").count(), 1 + 2, "{wgsl}");
}

/// How many `select`s function `name` has.
fn selects(module: &Module, name: &str) -> usize {
    module
        .functions
        .iter()
        .find(|(_, f)| f.name.as_deref() == Some(name))
        .map(|(_, f)| {
            f.expressions
                .iter()
                .filter(|(_, e)| matches!(e, Expression::Select { .. }))
                .count()
        })
        .unwrap_or(0)
}

#[test]
fn separate_specular_adds_a_specular_sum_only_where_it_changes_the_result() {
    let plain = only_shader("shader s { material = ruby; model = gouraud; lights = [point] }");
    assert!(!plain.wgsl().unwrap().contains("specular_color"));
    let separate = only_shader(
        "shader s { material = ruby; model = gouraud; lights = [point]; separate_specular = true }",
    );
    let wgsl = separate.wgsl().unwrap();
    assert!(
        wgsl.contains("specular_color") && wgsl.contains("fn shade_specular"),
        "{wgsl}"
    );
    // No specular term, nothing to keep apart: the plain shader.
    let matte = |extra: &str| {
        only_shader(&format!(
            "material matte {{ diffuse = rgb(0.5, 0.5, 0.5) }}\n\
             shader s {{ material = matte; model = gouraud; lights = [point]{extra} }}"
        ))
        .wgsl()
        .unwrap()
    };
    assert_eq!(matte("; separate_specular = true"), matte(""));
}

#[test]
fn only_a_translucent_material_writes_an_alpha_below_one() {
    let opaque = only_shader("shader s { material = ruby; model = phong; lights = [point] }");
    assert!(!opaque.wgsl().unwrap().contains("ALPHA"));
    let glass = only_shader(
        "material glass : ruby { alpha = 0.4 }\n\
         shader s { material = glass; model = phong; lights = [point] }",
    );
    let wgsl = glass.wgsl().unwrap();
    assert!(wgsl.contains("const ALPHA: f32 = 0.4f;"), "{wgsl}");
    assert!(!wgsl.contains("BACK_ALPHA"), "{wgsl}");
    // Two-sided with a back material of another alpha: chosen by the face.
    let sided = only_shader(
        "material glass : ruby { alpha = 0.4 }\n\
         shader s { material = glass; model = phong; lights = [point]; two_sided = true; back_material = jade }",
    );
    assert!(sided.wgsl().unwrap().contains("BACK_ALPHA"));
}
