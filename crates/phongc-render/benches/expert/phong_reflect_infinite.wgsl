// Written by hand: Phong's reflect form, an infinite viewer (V per frame), one
// directional light, chrome baked in. phongc's interface for `phong_reflect_infinite.ball`.

struct Camera {
    model_view_proj: mat4x4<f32>,
    normal_matrix: mat3x3<f32>,
    view_direction: vec3<f32>,
}

struct Lights {
    ambient: vec3<f32>,
    light0_to_light: vec3<f32>,
    light0_color: vec3<f32>,
}

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
}

@group(0) @binding(0) var<uniform> camera: Camera;
@group(0) @binding(1) var<uniform> lights: Lights;

const KA = vec3(0.25, 0.25, 0.25);
const KD = vec3(0.4, 0.4, 0.4);
const KS = vec3(0.774597, 0.774597, 0.774597);

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>) -> Varyings {
    return Varyings(camera.model_view_proj * vec4(position, 1.0), camera.normal_matrix * normal);
}

@fragment
fn fs_main(in: Varyings) -> @location(0) vec4<f32> {
    let l2 = dot(in.normal, in.normal);
    let n = select(vec3(0.0), in.normal * inverseSqrt(l2), l2 >= 1.17549435e-38 & l2 <= 1e38);
    let l = lights.light0_to_light;
    let n_dot_l = saturate(dot(n, l));
    let r_dot_v = saturate(dot(reflect(-l, n), camera.view_direction));
    let highlight = select(0.0, pow(r_dot_v, 76.8), n_dot_l > 0.0);
    let color = KA * lights.ambient + lights.light0_color * (KD * n_dot_l + KS * highlight);
    // Clamped, NaN to 0: clamp and saturate leave NaN undefined.
    return vec4(select(vec3(0.0), min(color, vec3(1.0)), color > vec3(0.0)), 1.0);
}
