//! The uniform layouts phongc reports (manifest.json, host structs) are the layouts naga
//! computes itself: each struct is written as WGSL text and laid out by naga's WGSL front
//! end, independently of phongc's layout code, and every offset and size must agree.

use naga::TypeInner;

#[test]
fn reported_layouts_equal_the_layouts_naga_computes_from_wgsl() {
    let text = "shader a { material = ruby; model = blinn; lights = [directional, point]; viewer = local }\n\
                shader b { model = gouraud; lights = [point, point, directional]; viewer = infinite }\n\
                shader c { model = unlit }\n";
    let compilation = phongc::compile_str("layout.phong", text);
    let mut checked = 0;
    for shader in compilation.shaders().unwrap() {
        for binding in &shader.plan.interface().bindings {
            let Some(layout) = binding.layout() else {
                continue;
            };
            let members: Vec<String> = layout
                .members
                .iter()
                .map(|m| format!("{}: {}", m.name(), m.ty.wgsl()))
                .collect();
            let wgsl = format!(
                "struct {} {{ {} }}\n@group(0) @binding(0) var<uniform> u: {};\n",
                layout.type_name,
                members.join(", "),
                layout.type_name
            );
            let module = naga::front::wgsl::parse_str(&wgsl).unwrap();
            let (_, ty) = module
                .types
                .iter()
                .find(|(_, t)| t.name.as_deref() == Some(layout.type_name.as_str()))
                .unwrap();
            let TypeInner::Struct { members, span } = &ty.inner else {
                panic!("not a struct")
            };
            assert_eq!(
                *span,
                layout.size,
                "{} size in {}",
                layout.type_name,
                shader.name()
            );
            for (ours, theirs) in layout.members.iter().zip(members) {
                assert_eq!(
                    ours.offset,
                    theirs.offset,
                    "{}.{} in {}",
                    layout.type_name,
                    ours.name(),
                    shader.name()
                );
                checked += 1;
            }
            // The generated module declares the same struct with the same offsets.
            let offsets = |inner: &TypeInner| match inner {
                TypeInner::Struct { members, span } => Some((
                    members
                        .iter()
                        .map(|m| (m.name.clone(), m.offset))
                        .collect::<Vec<_>>(),
                    *span,
                )),
                _ => None,
            };
            let generated = shader
                .validated
                .module
                .types
                .iter()
                .find(|(_, t)| t.name.as_deref() == Some(layout.type_name.as_str()))
                .and_then(|(_, t)| offsets(&t.inner));
            assert_eq!(
                generated,
                offsets(&ty.inner),
                "{} in {}",
                layout.type_name,
                shader.name()
            );
        }
    }
    assert!(checked > 20, "only {checked} members compared");
}
