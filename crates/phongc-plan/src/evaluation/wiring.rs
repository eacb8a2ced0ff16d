//! The one walk that builds a plan's interface and its evaluation together: each value a
//! term reads is declared in the interface as the evaluation takes its handle.

use super::*;

/// The members that pick a dynamic shader's list, before the lists' binding is declared.
#[derive(Clone, Copy)]
enum LightSelectionMembers {
    All,
    Cluster { grid: MemberRef, depth: MemberRef },
    Object { start: MemberRef, length: MemberRef },
}

/// `shade`'s parameters, declared in the order they are first asked for.
#[derive(Default)]
struct Parameters(Vec<ShadeInput>);

impl Parameters {
    fn get(&mut self, input: ShadeInput) -> ArgumentRef {
        let index = match self.0.iter().position(|&p| p == input) {
            Some(index) => index,
            None => {
                self.0.push(input);
                self.0.len() - 1
            }
        };
        ArgumentRef(index as u32)
    }
}

struct Wiring<'a> {
    plan: &'a Equation,
    interface: InterfaceBuilder,
    parameters: Parameters,
}

/// Declares `plan`'s interface and resolves its terms against it.
pub(crate) fn wire(plan: &Equation) -> (Interface, Evaluation) {
    let mut w = Wiring {
        plan,
        interface: InterfaceBuilder::default(),
        parameters: Parameters::default(),
    };
    w.declare_in_order();
    let position = w.interface.input(VertexAttribute::Position);
    let clip = w.clip();
    let emissive = plan.emissive.map(|c| w.source(c));
    let ambient = plan.ambient.map(|c| AmbientTerm {
        coefficient: w.source(c),
        ambient: w.lights_member(LightsField::Ambient),
    });
    let unlit = plan.unlit.map(|c| w.source(c));
    let lit = w.lit();
    let two_sided = plan.two_sided.map(|t| BackEvaluation {
        terms: t.back.map(|b| BackSources {
            emissive: b.emissive.map(|c| w.source(c)),
            ambient: b.ambient.map(|c| AmbientTerm {
                coefficient: w.source(c),
                ambient: w.lights_member(LightsField::Ambient),
            }),
            unlit: b.unlit.map(|c| w.source(c)),
            diffuse: b.diffuse.map(|c| w.source(c)),
            specular: b.specular.map(|s| w.specular(s)),
        }),
    });
    let alpha_map = plan.alpha_map().map(|a| AlphaMapRead {
        read: w.texture(TextureSlot::Alpha, a.addressing),
        channel: a.channel,
    });
    let stage = w.stage();
    let evaluation = Evaluation {
        position,
        clip,
        stage,
        emissive,
        ambient,
        unlit,
        lit,
        two_sided,
        alpha_map,
    };
    (w.interface.finish(), evaluation)
}

impl Wiring<'_> {
    /// Asks for every item in the interface's canonical order (inputs by location;
    /// camera, lights, material, sampler, textures; members in struct order; varyings and
    /// `shade`'s parameters as position, normal, colour, UV), so that resolving the terms
    /// afterwards only finds what is declared.
    fn declare_in_order(&mut self) {
        let plan = self.plan;
        let needs = [
            (plan.needs_position(), ShadeInput::WorldPosition),
            (plan.is_lit(), ShadeInput::WorldNormal),
            (plan.needs_vertex_color(), ShadeInput::VertexColor),
            (plan.needs_uv(), ShadeInput::Uv),
            (plan.normal_map.is_some(), ShadeInput::WorldTangent),
            (plan.normal_map.is_some(), ShadeInput::WorldBitangent),
        ];
        for (needed, input) in needs {
            if needed {
                self.parameters.get(input);
            }
        }
        self.interface.input(VertexAttribute::Position);
        for (needed, input) in needs {
            match (needed, input) {
                (true, ShadeInput::WorldNormal) => {
                    self.interface.input(VertexAttribute::Normal);
                }
                (true, ShadeInput::VertexColor) => {
                    self.interface.input(VertexAttribute::Color);
                }
                (true, ShadeInput::Uv) => {
                    self.interface.input(VertexAttribute::Uv);
                }
                (true, ShadeInput::WorldTangent) => {
                    self.interface.input(VertexAttribute::Tangent);
                }
                _ => {}
            }
        }
        self.clip();
        if plan.is_lit() {
            self.camera(CameraField::NormalMatrix, MemberType::Mat3x3);
        }
        if plan.normal_map.is_some() {
            self.camera(CameraField::Model, MemberType::Mat4x4);
        }
        if let Some(s) = plan.any_specular()
            && plan.reads_view()
        {
            self.view(s.viewer);
        }
        if plan.any_ambient() {
            self.lights_member(LightsField::Ambient);
        }
        for (i, &kind) in plan.lights.baked().iter().enumerate() {
            self.light(i, kind);
        }
        let dynamic = plan.lights.dynamic();
        if let Some(storage) = dynamic {
            self.dynamic_header(storage);
        }
        if plan.needs_material_uniform() {
            for field in [
                MaterialField::Emissive,
                MaterialField::Ambient,
                MaterialField::Diffuse,
                MaterialField::Specular,
            ] {
                self.material(field, MemberType::Vec3);
            }
            if let Some(s) = plan.any_specular() {
                self.exponent(s.exponent);
            }
        }
        let textures = plan.textures();
        for addressing in plan.samplers() {
            self.interface.sampler(addressing);
        }
        for slot in textures {
            self.interface.texture(slot, slot.encoding(plan.output));
        }
        if let Some(storage) = dynamic {
            self.interface.light_records(storage);
            if storage == RecordStorage::Storage {
                self.interface.light_lists();
            }
        }
        match plan.stage {
            Stage::Vertex => {
                self.interface
                    .varying(VaryingValue::Color, plan.color_interpolation);
                if plan.two_sided.is_some() {
                    self.interface
                        .varying(VaryingValue::BackColor, plan.color_interpolation);
                }
                if plan.separate_specular {
                    self.interface
                        .varying(VaryingValue::SpecularColor, plan.color_interpolation);
                    if plan.two_sided.is_some() {
                        self.interface
                            .varying(VaryingValue::BackSpecularColor, plan.color_interpolation);
                    }
                }
                for part in plan.modulated_parts() {
                    for back in [false].into_iter().chain(plan.two_sided.map(|_| true)) {
                        self.interface.varying(
                            VaryingValue::Modulated { part, back },
                            plan.color_interpolation,
                        );
                    }
                }
                if plan.passes_uv_on() {
                    self.interface
                        .varying(VaryingValue::Uv, VaryingInterpolation::Perspective);
                }
            }
            Stage::Fragment => {
                for (needed, input) in needs {
                    if needed {
                        self.interface
                            .varying(input.varying(), VaryingInterpolation::Perspective);
                    }
                }
            }
        }
    }

    fn camera(&mut self, field: CameraField, ty: MemberType) -> MemberRef {
        self.interface
            .member(Uniform::Camera, Field::Camera(field), ty)
    }

    /// The world position is computed only where something reads it.
    fn clip(&mut self) -> ClipTransform {
        if self.plan.needs_position() {
            ClipTransform::ViaWorld {
                view_proj: self.camera(CameraField::ViewProj, MemberType::Mat4x4),
                model: self.camera(CameraField::Model, MemberType::Mat4x4),
            }
        } else {
            ClipTransform::Direct {
                model_view_proj: self.camera(CameraField::ModelViewProj, MemberType::Mat4x4),
            }
        }
    }

    fn lights_member(&mut self, field: LightsField) -> MemberRef {
        self.interface
            .member(Uniform::Lights, Field::Lights(field), MemberType::Vec3)
    }

    fn light_member(&mut self, index: usize, field: LightField) -> MemberRef {
        self.light_member_of(index, field, MemberType::Vec3)
    }

    fn light_member_of(&mut self, index: usize, field: LightField, ty: MemberType) -> MemberRef {
        self.interface
            .member(Uniform::Lights, Field::light(index, field), ty)
    }

    /// Light `index`'s colours: one, or one per term the equation keeps.
    fn light_colors(&mut self, index: usize) -> LightColorRefs {
        let plan = self.plan;
        match plan.light_colors {
            LightColorForm::Single => {
                LightColorRefs::Single(self.light_member(index, LightField::Color))
            }
            LightColorForm::Separate => LightColorRefs::Separate {
                ambient: plan
                    .has_light_ambient()
                    .then(|| self.light_member(index, LightField::Ambient)),
                diffuse: plan
                    .any_diffuse()
                    .then(|| self.light_member(index, LightField::Diffuse)),
                specular: plan
                    .any_specular()
                    .is_some()
                    .then(|| self.light_member(index, LightField::Specular)),
            },
        }
    }

    fn material(&mut self, field: MaterialField, ty: MemberType) -> MemberRef {
        self.interface
            .member(Uniform::Material, Field::Material(field), ty)
    }

    fn view(&mut self, viewer: Viewer) -> View {
        match viewer {
            Viewer::Local => View::Local {
                eye: self.camera(CameraField::EyePosition, MemberType::Vec3),
                position: self.parameters.get(ShadeInput::WorldPosition),
            },
            // V is the same everywhere: computed once per frame (`frame::view_direction`).
            Viewer::Infinite => View::Infinite {
                direction: self.camera(CameraField::ViewDirection, MemberType::Vec3),
            },
        }
    }

    fn exponent(&mut self, exponent: Exponent) -> ExponentSource {
        match exponent {
            Exponent::Zero => ExponentSource::Zero,
            Exponent::Constant(n) => ExponentSource::Constant(n),
            Exponent::Uniform => {
                ExponentSource::Uniform(self.material(MaterialField::Shininess, MemberType::F32))
            }
            Exponent::Texture(slot, addressing, n, channel) => {
                ExponentSource::Texture(self.texture(slot, addressing), n, channel)
            }
        }
    }

    /// Light `index`'s members. A directional light's L (and, with an infinite viewer
    /// and the halfway form, H) is the same everywhere: computed once per frame (`frame`).
    fn light(&mut self, index: usize, kind: LightKind) -> LightEvaluation {
        match kind {
            LightKind::Directional => LightEvaluation::Directional {
                to_light: self.light_member(index, LightField::ToLight),
                halfway: self
                    .plan
                    .halfway_is_constant()
                    .then(|| self.light_member(index, LightField::Halfway)),
                colors: self.light_colors(index),
            },
            LightKind::Point { windowed } | LightKind::Spot { windowed } => {
                LightEvaluation::Point {
                    position: self.light_member(index, LightField::Position),
                    colors: self.light_colors(index),
                    attenuation: self.light_member(index, LightField::Attenuation),
                    surface: self.parameters.get(ShadeInput::WorldPosition),
                    spot: kind.is_spot().then(|| SpotCone {
                        direction: self.light_member(index, LightField::SpotDirection),
                        cos_cutoff: self.light_member_of(
                            index,
                            LightField::SpotCosCutoff,
                            MemberType::F32,
                        ),
                        exponent: self.light_member_of(
                            index,
                            LightField::SpotExponent,
                            MemberType::F32,
                        ),
                    }),
                    window: windowed
                        .then(|| self.light_member_of(index, LightField::Range, MemberType::F32)),
                }
            }
        }
    }

    /// The uniform members a dynamic shader's loop reads: the count, and what finds the
    /// list it visits (the cluster grid per pixel, the object's list per vertex).
    fn dynamic_header(&mut self, storage: RecordStorage) -> (MemberRef, LightSelectionMembers) {
        let count = self.interface.member(
            Uniform::Lights,
            Field::Lights(LightsField::LightCount),
            MemberType::F32,
        );
        let selection = match (storage, self.plan.stage) {
            (RecordStorage::Uniform, _) => LightSelectionMembers::All,
            (RecordStorage::Storage, Stage::Fragment) => LightSelectionMembers::Cluster {
                grid: self.lights_member(LightsField::ClusterGrid),
                depth: self.lights_member(LightsField::ClusterDepth),
            },
            (RecordStorage::Storage, Stage::Vertex) => LightSelectionMembers::Object {
                start: self.camera(CameraField::LightListStart, MemberType::F32),
                length: self.camera(CameraField::LightListLength, MemberType::F32),
            },
        };
        (count, selection)
    }

    /// The run-time lights' loop.
    fn dynamic(&mut self, storage: RecordStorage) -> LightEvaluation {
        let (count, members) = self.dynamic_header(storage);
        let records = self.interface.light_records(storage);
        let selection = match members {
            LightSelectionMembers::All => LightSelection::All,
            LightSelectionMembers::Cluster { grid, depth } => LightSelection::Cluster {
                lists: self.interface.light_lists(),
                view_proj: self.camera(CameraField::ViewProj, MemberType::Mat4x4),
                grid,
                depth,
            },
            LightSelectionMembers::Object { start, length } => LightSelection::Object {
                lists: self.interface.light_lists(),
                start,
                length,
            },
        };
        LightEvaluation::Dynamic(DynamicLights {
            records,
            storage,
            count,
            surface: self.parameters.get(ShadeInput::WorldPosition),
            selection,
        })
    }

    fn source(&mut self, c: Coefficient) -> Source {
        match c {
            Coefficient::Constant(v) => Source::Constant(v),
            Coefficient::Uniform(member) => {
                Source::Uniform(self.material(member.into(), MemberType::Vec3))
            }
            Coefficient::VertexColor(scale) => {
                Source::VertexColor(self.parameters.get(ShadeInput::VertexColor), scale)
            }
            Coefficient::Texture(slot, addressing, scale) => {
                Source::Texture(self.texture(slot, addressing), scale)
            }
        }
    }

    fn texture(&mut self, slot: TextureSlot, addressing: crate::Addressing) -> TextureRead {
        TextureRead {
            sampler: self.interface.sampler(addressing),
            texture: self
                .interface
                .texture(slot, slot.encoding(self.plan.output)),
            uv: self.parameters.get(ShadeInput::Uv),
        }
    }

    fn lit(&mut self) -> Option<LitEvaluation> {
        let plan = self.plan;
        if !plan.is_lit() {
            return None;
        }
        let normal = self.parameters.get(ShadeInput::WorldNormal);
        let normal_map = plan.normal_map.map(|map| NormalMapRead {
            height: map.height,
            read: self.texture(TextureSlot::Normal, map.addressing),
            tangent: self.parameters.get(ShadeInput::WorldTangent),
            bitangent: self.parameters.get(ShadeInput::WorldBitangent),
        });
        let diffuse = plan.diffuse.map(|c| self.source(c));
        let specular = plan.specular.map(|s| self.specular(s));
        let lights = match &plan.lights {
            Lights::Baked(kinds) => kinds
                .iter()
                .enumerate()
                .map(|(i, &kind)| self.light(i, kind))
                .collect(),
            Lights::Dynamic(storage) => vec![self.dynamic(*storage)],
        };
        Some(LitEvaluation {
            normal,
            normal_map,
            diffuse,
            specular,
            lights,
        })
    }

    fn specular(&mut self, s: crate::SpecularTerm) -> SpecularEvaluation {
        SpecularEvaluation {
            coefficient: self.source(s.coefficient),
            form: s.form,
            exponent: self.exponent(s.exponent),
            power: s.power,
            view: self.plan.reads_view().then(|| self.view(s.viewer)),
        }
    }

    /// How the vertex stage computes `input`.
    fn vertex_value(&mut self, input: ShadeInput) -> VertexValue {
        match input {
            ShadeInput::WorldPosition => {
                VertexValue::WorldPosition(self.camera(CameraField::Model, MemberType::Mat4x4))
            }
            ShadeInput::WorldNormal => VertexValue::WorldNormal {
                normal: self.interface.input(VertexAttribute::Normal),
                matrix: self.camera(CameraField::NormalMatrix, MemberType::Mat3x3),
                unit: self.plan.normal_map.is_some(),
            },
            ShadeInput::VertexColor => {
                VertexValue::Attribute(self.interface.input(VertexAttribute::Color))
            }
            ShadeInput::Uv => VertexValue::Attribute(self.interface.input(VertexAttribute::Uv)),
            ShadeInput::WorldTangent => VertexValue::WorldTangent {
                tangent: self.interface.input(VertexAttribute::Tangent),
                model: self.camera(CameraField::Model, MemberType::Mat4x4),
            },
            ShadeInput::WorldBitangent => VertexValue::WorldBitangent {
                normal: self.interface.input(VertexAttribute::Normal),
                tangent: self.interface.input(VertexAttribute::Tangent),
                model: self.camera(CameraField::Model, MemberType::Mat4x4),
            },
        }
    }

    /// The stage's wiring, for every parameter `shade` was given.
    fn stage(&mut self) -> StageWiring {
        let parameters = self.parameters.0.clone();
        match self.plan.stage {
            Stage::Vertex => StageWiring::Vertex {
                arguments: parameters
                    .into_iter()
                    .map(|input| (input, self.vertex_value(input)))
                    .collect(),
                color: self
                    .interface
                    .varying(VaryingValue::Color, self.plan.color_interpolation),
                back_color: self.plan.two_sided.map(|_| {
                    self.interface
                        .varying(VaryingValue::BackColor, self.plan.color_interpolation)
                }),
                specular_color: self.plan.separate_specular.then(|| {
                    let interpolation = self.plan.color_interpolation;
                    (
                        self.interface
                            .varying(VaryingValue::SpecularColor, interpolation),
                        self.plan.two_sided.map(|_| {
                            self.interface
                                .varying(VaryingValue::BackSpecularColor, interpolation)
                        }),
                    )
                }),
                modulated: self
                    .plan
                    .modulated_parts()
                    .into_iter()
                    .map(|part| {
                        let interpolation = self.plan.color_interpolation;
                        ModulatedWiring {
                            part,
                            texture: self.texture(part.slot, part.addressing),
                            color: self.interface.varying(
                                VaryingValue::Modulated { part, back: false },
                                interpolation,
                            ),
                            back_color: self.plan.two_sided.map(|_| {
                                self.interface.varying(
                                    VaryingValue::Modulated { part, back: true },
                                    interpolation,
                                )
                            }),
                        }
                    })
                    .collect(),
                uv: self.plan.passes_uv_on().then(|| {
                    self.interface
                        .varying(VaryingValue::Uv, VaryingInterpolation::Perspective)
                }),
            },
            Stage::Fragment => {
                let mut varyings = Vec::new();
                let mut arguments = Vec::new();
                for input in parameters {
                    let varying = self
                        .interface
                        .varying(input.varying(), VaryingInterpolation::Perspective);
                    varyings.push((varying, self.vertex_value(input)));
                    arguments.push((input, varying));
                }
                StageWiring::Fragment {
                    varyings,
                    arguments,
                }
            }
        }
    }
}
