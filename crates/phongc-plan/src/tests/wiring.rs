//! The evaluation's handles against the interface, over every kind of shader: each handle
//! names the item its place in the evaluation says, and the interface declares nothing
//! that no handle reads.

use super::shader;
use crate::*;
use phongc_check::{Coefficient as C, LightKind, Material, Model};
use std::collections::BTreeSet;
use std::path::Path;

/// What the walk saw read.
#[derive(Default)]
struct Reads {
    members: BTreeSet<(usize, u32)>,
    bindings: BTreeSet<usize>,
    inputs: BTreeSet<usize>,
    varyings: BTreeSet<usize>,
    arguments: BTreeSet<usize>,
}

struct Walk<'a> {
    plan: &'a LightingPlan,
    reads: Reads,
    /// The binding each of the front material's ke, ka and ks samples: the first of kd,
    /// ka, ke and ks that names its file.
    slots: [(MaterialField, TextureSlot); 3],
}

impl Walk<'_> {
    fn member(&mut self, member: MemberRef, expected: Field) {
        let binding = &self.plan.interface().bindings[member.binding().index()];
        let layout = binding
            .layout()
            .expect("a member handle names a uniform binding");
        assert_eq!(layout.members[member.index() as usize].field, expected);
        self.reads
            .members
            .insert((member.binding().index(), member.index()));
        self.reads.bindings.insert(member.binding().index());
    }

    fn binding(&mut self, binding: BindingRef, expected: BindingKind) {
        assert_eq!(
            self.plan.interface().bindings[binding.index()].kind,
            expected
        );
        self.reads.bindings.insert(binding.index());
    }

    fn argument(&mut self, argument: ArgumentRef, expected: ShadeInput) {
        assert_eq!(
            self.plan.evaluation().parameters()[argument.index()],
            expected
        );
        self.reads.arguments.insert(argument.index());
    }

    fn input(&mut self, input: InputRef, expected: VertexAttribute) {
        assert_eq!(
            self.plan.interface().vertex_inputs[input.index()].attribute,
            expected
        );
        self.reads.inputs.insert(input.index());
    }

    fn varying(&mut self, varying: VaryingRef, expected: VaryingValue) {
        assert_eq!(
            self.plan.interface().varyings[varying.index()].value,
            expected
        );
        self.reads.varyings.insert(varying.index());
    }

    fn source(&mut self, source: Source, material: MaterialField) {
        match source {
            Source::Constant(_) => {}
            Source::Uniform(m) => self.member(m, Field::Material(material)),
            Source::VertexColor(a, _) => self.argument(a, ShadeInput::VertexColor),
            Source::Texture(read, _) => {
                let slot = self
                    .slots
                    .iter()
                    .find(|(field, _)| *field == material)
                    .map_or(TextureSlot::Diffuse, |&(_, slot)| slot);
                self.binding(
                    read.texture,
                    BindingKind::Texture(slot, slot.encoding(self.plan.equation.output)),
                );
                // The sampler of the texture's addressing (`e.png` is read clamped).
                let sampler = &self.plan.interface().bindings[read.sampler.index()];
                assert!(
                    matches!(sampler.kind, BindingKind::Sampler(_)),
                    "{sampler:?}"
                );
                self.reads.bindings.insert(read.sampler.index());
                self.argument(read.uv, ShadeInput::Uv);
            }
        }
    }

    fn vertex_value(&mut self, value: VertexValue, expected: ShadeInput) {
        match (value, expected) {
            (VertexValue::WorldPosition(model), ShadeInput::WorldPosition) => {
                self.member(model, Field::Camera(CameraField::Model));
            }
            (VertexValue::WorldNormal { normal, matrix, .. }, ShadeInput::WorldNormal) => {
                self.input(normal, VertexAttribute::Normal);
                self.member(matrix, Field::Camera(CameraField::NormalMatrix));
            }
            (VertexValue::Attribute(input), ShadeInput::VertexColor) => {
                self.input(input, VertexAttribute::Color)
            }
            (VertexValue::Attribute(input), ShadeInput::Uv) => {
                self.input(input, VertexAttribute::Uv)
            }
            (value, expected) => panic!("{expected:?} computed as {value:?}"),
        }
    }

    fn walk(&mut self) {
        let e = self.plan.evaluation();
        self.input(e.position, VertexAttribute::Position);
        match e.clip {
            ClipTransform::ViaWorld { model, view_proj } => {
                assert!(self.plan.equation.needs_position());
                self.member(model, Field::Camera(CameraField::Model));
                self.member(view_proj, Field::Camera(CameraField::ViewProj));
            }
            ClipTransform::Direct { model_view_proj } => {
                assert!(!self.plan.equation.needs_position());
                self.member(model_view_proj, Field::Camera(CameraField::ModelViewProj));
            }
        }
        match &e.stage {
            StageWiring::Vertex {
                arguments,
                color,
                back_color,
                specular_color,
                modulated,
                uv,
            } => {
                assert_eq!(
                    specular_color.is_some(),
                    self.plan.equation.separate_specular
                );
                // The UV is passed on exactly where the fragment stage reads an opacity map
                // or a modulated part's texture.
                assert_eq!(uv.is_some(), e.alpha_map.is_some() || !modulated.is_empty());
                assert_eq!(
                    modulated.iter().map(|m| m.part).collect::<Vec<_>>(),
                    self.plan.equation.modulated_parts()
                );
                for m in modulated {
                    let back = m.back_color.is_some();
                    assert_eq!(back, e.two_sided.is_some());
                    self.varying(
                        m.color,
                        VaryingValue::Modulated {
                            part: m.part,
                            back: false,
                        },
                    );
                    if let Some(b) = m.back_color {
                        self.varying(
                            b,
                            VaryingValue::Modulated {
                                part: m.part,
                                back: true,
                            },
                        );
                    }
                    self.binding(
                        m.texture.texture,
                        BindingKind::Texture(
                            m.part.slot,
                            m.part.slot.encoding(self.plan.equation.output),
                        ),
                    );
                    self.reads.bindings.insert(m.texture.sampler.index());
                    self.argument(m.texture.uv, ShadeInput::Uv);
                }
                if let Some(uv) = uv {
                    self.varying(*uv, VaryingValue::Uv);
                }
                if let Some((front, back)) = specular_color {
                    self.varying(*front, VaryingValue::SpecularColor);
                    assert_eq!(back.is_some(), e.two_sided.is_some());
                    if let Some(back) = back {
                        self.varying(*back, VaryingValue::BackSpecularColor);
                    }
                }
                for (i, &(input, value)) in arguments.iter().enumerate() {
                    assert_eq!(e.parameters()[i], input);
                    self.vertex_value(value, input);
                }
                self.varying(*color, VaryingValue::Color);
                assert_eq!(back_color.is_some(), e.two_sided.is_some());
                if let Some(back) = back_color {
                    self.varying(*back, VaryingValue::BackColor);
                }
            }
            StageWiring::Fragment {
                varyings,
                arguments,
            } => {
                for (i, &(varying, value)) in varyings.iter().enumerate() {
                    assert_eq!(varying.index(), i, "varyings are written in order");
                    let input = e.parameters()[i];
                    self.varying(varying, input.varying());
                    self.vertex_value(value, input);
                }
                for &(input, varying) in arguments {
                    self.varying(varying, input.varying());
                }
            }
        }
        if let Some(c) = e.emissive {
            self.source(c, MaterialField::Emissive);
        }
        if let Some(a) = e.ambient {
            self.source(a.coefficient, MaterialField::Ambient);
            self.member(a.ambient, Field::Lights(LightsField::Ambient));
        }
        if let Some(c) = e.unlit {
            self.source(c, MaterialField::Diffuse);
        }
        let back = e.two_sided.as_ref().and_then(|t| t.terms);
        if let Some(b) = back {
            if let Some(c) = b.emissive {
                self.source(c, MaterialField::Emissive);
            }
            if let Some(a) = b.ambient {
                self.source(a.coefficient, MaterialField::Ambient);
                self.member(a.ambient, Field::Lights(LightsField::Ambient));
            }
            if let Some(c) = b.unlit {
                self.source(c, MaterialField::Diffuse);
            }
        }
        if let Some(lit) = &e.lit {
            self.lit(lit, back);
        }
        if let Some(map) = e.alpha_map {
            self.binding(
                map.read.texture,
                BindingKind::Texture(TextureSlot::Alpha, crate::Encoding::Linear),
            );
            self.reads.bindings.insert(map.read.sampler.index());
            self.argument(map.read.uv, ShadeInput::Uv);
        }
    }

    fn lit(&mut self, lit: &LitEvaluation, back: Option<BackSources>) {
        self.argument(lit.normal, ShadeInput::WorldNormal);
        let back_diffuse = back.and_then(|b| b.diffuse);
        for c in lit.diffuse.into_iter().chain(back_diffuse) {
            self.source(c, MaterialField::Diffuse);
        }
        let back_specular = back.and_then(|b| b.specular);
        for s in lit.specular.into_iter().chain(back_specular) {
            self.source(s.coefficient, MaterialField::Specular);
            if let ExponentSource::Uniform(m) = s.exponent {
                self.member(m, Field::Material(MaterialField::Shininess));
            }
            // V counts as read only where a light's highlight computes with it.
            let computes_with_v = s.form == SpecularForm::Reflect
                || lit.lights.iter().any(|l| {
                    !matches!(
                        l,
                        LightEvaluation::Directional {
                            halfway: Some(_),
                            ..
                        }
                    )
                });
            assert_eq!(
                s.view.is_some(),
                computes_with_v,
                "V is declared where read"
            );
            match s.view {
                Some(View::Local { eye, position }) => {
                    self.member(eye, Field::Camera(CameraField::EyePosition));
                    self.argument(position, ShadeInput::WorldPosition);
                }
                Some(View::Infinite { direction }) => {
                    self.member(direction, Field::Camera(CameraField::ViewDirection))
                }
                None => {}
            }
        }
        for (i, &light) in lit.lights.iter().enumerate() {
            let field = |f| Field::light(i, f);
            match light {
                LightEvaluation::Directional {
                    to_light,
                    halfway,
                    colors,
                } => {
                    self.member(to_light, field(LightField::ToLight));
                    if let Some(h) = halfway {
                        self.member(h, field(LightField::Halfway));
                    }
                    self.colors(i, colors, lit);
                }
                LightEvaluation::Point {
                    position,
                    colors,
                    attenuation,
                    surface,
                    spot,
                    window,
                } => {
                    self.member(position, field(LightField::Position));
                    assert_eq!(
                        window.is_some(),
                        self.plan.equation.lights.baked()[i].is_windowed(),
                        "a window exactly for a windowed light"
                    );
                    if let Some(range) = window {
                        self.member(range, field(LightField::Range));
                    }
                    self.colors(i, colors, lit);
                    self.member(attenuation, field(LightField::Attenuation));
                    self.argument(surface, ShadeInput::WorldPosition);
                    assert_eq!(
                        spot.is_some(),
                        self.plan.equation.lights.baked()[i].is_spot(),
                        "a cone exactly for a spot light"
                    );
                    if let Some(cone) = spot {
                        self.member(cone.direction, field(LightField::SpotDirection));
                        self.member(cone.cos_cutoff, field(LightField::SpotCosCutoff));
                        self.member(cone.exponent, field(LightField::SpotExponent));
                    }
                }
                LightEvaluation::Dynamic(d) => {
                    let storage = self
                        .plan
                        .equation
                        .lights
                        .dynamic()
                        .expect("a loop exactly for dynamic lights");
                    assert_eq!(lit.lights.len(), 1, "one loop visits every light");
                    self.member(d.count, Field::Lights(LightsField::LightCount));
                    self.argument(d.surface, ShadeInput::WorldPosition);
                    self.binding(d.records, BindingKind::LightRecords(storage));
                    match (d.selection, storage, self.plan.equation.stage) {
                        (LightSelection::All, RecordStorage::Uniform, _) => {}
                        (
                            LightSelection::Cluster {
                                lists,
                                view_proj,
                                grid,
                                depth,
                            },
                            RecordStorage::Storage,
                            Stage::Fragment,
                        ) => {
                            self.binding(lists, BindingKind::LightLists);
                            self.member(view_proj, Field::Camera(CameraField::ViewProj));
                            self.member(grid, Field::Lights(LightsField::ClusterGrid));
                            self.member(depth, Field::Lights(LightsField::ClusterDepth));
                        }
                        (
                            LightSelection::Object {
                                lists,
                                start,
                                length,
                            },
                            RecordStorage::Storage,
                            Stage::Vertex,
                        ) => {
                            self.binding(lists, BindingKind::LightLists);
                            self.member(start, Field::Camera(CameraField::LightListStart));
                            self.member(length, Field::Camera(CameraField::LightListLength));
                        }
                        (selection, storage, stage) => {
                            panic!("{selection:?} for {storage:?} records at {stage:?}")
                        }
                    }
                }
            }
        }
    }

    /// Light `i`'s colours: one, or one for each term the equation keeps.
    fn colors(&mut self, i: usize, colors: LightColorRefs, lit: &LitEvaluation) {
        let field = |f| Field::light(i, f);
        let equation = &self.plan.equation;
        match colors {
            LightColorRefs::Single(color) => {
                assert_eq!(equation.light_colors, LightColorForm::Single);
                self.member(color, field(LightField::Color));
            }
            LightColorRefs::Separate {
                ambient,
                diffuse,
                specular,
            } => {
                assert_eq!(equation.light_colors, LightColorForm::Separate);
                let back = self
                    .plan
                    .evaluation()
                    .two_sided
                    .as_ref()
                    .and_then(|t| t.terms);
                assert_eq!(
                    ambient.is_some(),
                    self.plan.evaluation().ambient.is_some()
                        || back.is_some_and(|b| b.ambient.is_some())
                );
                assert_eq!(
                    diffuse.is_some(),
                    lit.diffuse.is_some() || back.is_some_and(|b| b.diffuse.is_some())
                );
                assert_eq!(
                    specular.is_some(),
                    lit.specular.is_some() || back.is_some_and(|b| b.specular.is_some())
                );
                for (member, f) in [
                    (ambient, LightField::Ambient),
                    (diffuse, LightField::Diffuse),
                    (specular, LightField::Specular),
                ] {
                    if let Some(member) = member {
                        self.member(member, field(f));
                    }
                }
            }
        }
    }
}

/// A constant (0), the vertex colour (1), `t.png` (2), `a.png` (3) or `e.png` (4, read
/// clamped to its edge) times `rgb`.
fn coefficient(kind: usize, rgb: [f64; 3]) -> C {
    let texture = |file: &str| C::Texture {
        path: Path::new(file).into(),
        scale: rgb,
        addressing: if file == "e.png" {
            Addressing::ClampToEdge
        } else {
            Addressing::Repeat
        },
    };
    match kind {
        0 => C::Constant(rgb),
        1 => C::VertexColor(rgb),
        2 => texture("t.png"),
        3 => texture("a.png"),
        _ => texture("e.png"),
    }
}

/// Baked materials with every source for ke, ka, kd and ks (textures of one file and of
/// several), zero and non-zero terms, and n = 0; and `None`, the uniform material.
fn materials() -> Vec<Option<Material>> {
    let mut materials = vec![None];
    for ambient in 0..4 {
        for diffuse in 0..3 {
            for (specular, shininess) in [
                (coefficient(0, [0.0; 3]), 0.0),
                (coefficient(0, [0.5; 3]), 0.0),
                (coefficient(0, [0.5; 3]), 32.0),
                (coefficient(2, [0.5; 3]), 32.0),
                (coefficient(4, [0.5; 3]), 32.0),
            ] {
                for (e, emissive) in [
                    coefficient(0, [0.0; 3]),
                    coefficient(0, [0.1; 3]),
                    coefficient(1, [0.1; 3]),
                    coefficient(4, [0.1; 3]),
                ]
                .into_iter()
                .enumerate()
                {
                    // An opacity map on some, of each channel: every model reads it per
                    // fragment.
                    let alpha_map = (e % 2 == 1).then(|| phongc_check::ScalarMap {
                        map: phongc_check::DataMap {
                            path: Path::new("d.png").into(),
                            addressing: Addressing::Repeat,
                        },
                        channel: phongc_check::Channel::ALL
                            [(ambient + diffuse) % phongc_check::Channel::ALL.len()],
                    });
                    materials.push(Some(Material {
                        name: "m".into(),
                        builtin: false,
                        emissive,
                        ambient: coefficient(ambient, [0.2; 3]),
                        diffuse: coefficient(diffuse, [0.7; 3]),
                        specular: specular.clone(),
                        shininess,
                        alpha: 1.0,
                        normal_map: None,
                        shininess_map: None,
                        bump_map: None,
                        // Half the opacity-mapped materials are cut-outs.
                        alpha_cutoff: alpha_map
                            .as_ref()
                            .filter(|_| (ambient + diffuse) % 2 == 0)
                            .map(|_| 0.5),
                        alpha_map,
                    }));
                }
            }
        }
    }
    materials
}

/// A back material with a textured kd, a vertex-coloured ka and its own n, so that its
/// terms read what the fronts' may not.
fn back_material() -> Material {
    Material {
        name: "back".into(),
        builtin: false,
        emissive: phongc_check::Coefficient::Constant([0.05; 3]),
        ambient: coefficient(1, [0.1; 3]),
        diffuse: coefficient(2, [0.6; 3]),
        specular: phongc_check::Coefficient::Constant([0.3; 3]),
        shininess: 8.0,
        alpha: 1.0,
        normal_map: None,
        shininess_map: None,
        bump_map: None,
        alpha_map: None,
        alpha_cutoff: None,
    }
}

/// The binding each of ke, ka and ks of `material` should sample, written from the rule
/// (the first of kd, ka, ke, ks naming the same file).
fn expected_slots(material: Option<&Material>) -> [(MaterialField, TextureSlot); 3] {
    let path = |c: &C| match c {
        C::Texture { path, .. } => Some(path.clone()),
        _ => None,
    };
    let slot = |field: MaterialField, own: TextureSlot| {
        let Some(m) = material else {
            return (field, own);
        };
        let coefficients = [
            (&m.diffuse, TextureSlot::Diffuse),
            (&m.ambient, TextureSlot::Ambient),
            (&m.emissive, TextureSlot::Emissive),
            (&m.specular, TextureSlot::Specular),
        ];
        let mine = coefficients
            .iter()
            .find(|(_, s)| *s == own)
            .and_then(|(c, _)| path(c));
        let first = coefficients
            .iter()
            .find(|(c, _)| mine.is_some() && path(c) == mine)
            .map_or(own, |&(_, s)| s);
        (field, first)
    };
    [
        slot(MaterialField::Ambient, TextureSlot::Ambient),
        slot(MaterialField::Emissive, TextureSlot::Emissive),
        slot(MaterialField::Specular, TextureSlot::Specular),
    ]
}

#[test]
fn every_handle_names_its_item_and_every_declared_item_is_read() {
    use LightKind::Directional as D;
    const P: LightKind = LightKind::POINT;
    const S: LightKind = LightKind::SPOT;
    const PW: LightKind = LightKind::Point { windowed: true };
    const SW: LightKind = LightKind::Spot { windowed: true };
    let mut plans = 0;
    for model in [
        Model::Flat,
        Model::Gouraud,
        Model::Phong,
        Model::Blinn,
        Model::Unlit,
    ] {
        for material in materials() {
            for lights in [
                Some(vec![]),
                Some(vec![D]),
                Some(vec![P]),
                Some(vec![S]),
                Some(vec![D, P, D]),
                Some(vec![S, D, P]),
                Some(vec![PW, P, SW, S]),
                // Dynamic, in both storages.
                None,
            ] {
                for viewer in [Viewer::Local, Viewer::Infinite] {
                    for form in [SpecularForm::Reflect, SpecularForm::Halfway] {
                        for colors in [LightColorForm::Single, LightColorForm::Separate] {
                            // One-sided; two-sided with the front material; and (baked
                            // fronts only) with a back material of other terms.
                            let backs: Vec<Option<Option<Material>>> = match &material {
                                None => vec![None, Some(None)],
                                Some(_) => vec![None, Some(None), Some(Some(back_material()))],
                            };
                            for back in backs {
                                let mut s = shader(
                                    model,
                                    material.clone(),
                                    lights.clone().unwrap_or_default(),
                                    viewer,
                                );
                                if lights.is_none() {
                                    s.lights = phongc_check::LightSet::Dynamic;
                                }
                                s.specular = form;
                                s.light_colors = colors;
                                s.two_sided = back.is_some();
                                s.back_material = back.flatten();
                                // Separate specular where it matters, to walk its varyings.
                                s.separate_specular =
                                    model == Model::Gouraud && colors == LightColorForm::Separate;
                                let storages: &[RecordStorage] = match lights {
                                    Some(_) => &[RecordStorage::Storage],
                                    None => &[RecordStorage::Storage, RecordStorage::Uniform],
                                };
                                for &storage in storages {
                                    let plan = plan_with(&s, storage);
                                    let mut walk = Walk {
                                        plan: &plan,
                                        reads: Reads::default(),
                                        slots: expected_slots(material.as_ref()),
                                    };
                                    walk.walk();
                                    assert_declared_is_read(&plan, &walk.reads);
                                    plans += 1;
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    assert!(plans > 30000, "{plans} plans");
}

fn assert_declared_is_read(plan: &LightingPlan, reads: &Reads) {
    let interface = plan.interface();
    let context = || format!("{:?}", plan.equation);
    assert_eq!(
        reads.inputs,
        (0..interface.vertex_inputs.len()).collect(),
        "inputs of {}",
        context()
    );
    assert_eq!(
        reads.varyings,
        (0..interface.varyings.len()).collect(),
        "varyings of {}",
        context()
    );
    assert_eq!(
        reads.bindings,
        (0..interface.bindings.len()).collect(),
        "bindings of {}",
        context()
    );
    assert_eq!(
        reads.arguments,
        (0..plan.evaluation().parameters().len()).collect(),
        "parameters of {}",
        context()
    );
    for (b, binding) in interface.bindings.iter().enumerate() {
        let Some(layout) = binding.layout() else {
            continue;
        };
        for (i, member) in layout.members.iter().enumerate() {
            // The material uniform holds all four colours even where a term is zero, so
            // one layout serves every material of the variant.
            let always_declared = matches!(member.field, Field::Material(_));
            assert!(
                always_declared || reads.members.contains(&(b, i as u32)),
                "{:?} is declared but not read in {}",
                member.field,
                context()
            );
        }
    }
}
