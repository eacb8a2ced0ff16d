// Written by hand: Blinn, a directional and a point light, ruby baked in, a local viewer.
// The interface is phongc's for `blinn_two_lights.ball`; the guarantees are docs/language.md's "The lighting equation" as
// phongc-lower/src/guards.rs states them.

struct Camera {
    view_proj: mat4x4<f32>,
    model: mat4x4<f32>,
    normal_matrix: mat3x3<f32>,
    eye_position: vec3<f32>,
}

struct Lights {
    ambient: vec3<f32>,
    light0_to_light: vec3<f32>,
    light0_color: vec3<f32>,
    light1_position: vec3<f32>,
    light1_color: vec3<f32>,
    light1_attenuation: vec3<f32>,
}

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
}

@group(0) @binding(0) var<uniform> camera: Camera;
@group(0) @binding(1) var<uniform> lights: Lights;

const KA = vec3(0.1745, 0.01175, 0.01175);
const KD = vec3(0.61424, 0.04136, 0.04136);
const KS = vec3(0.727811, 0.626959, 0.626959);
const N_EXP = 76.8;
const TINY = 1.17549435e-38;
const HUGE = 1e38;

// Unit vector, or zero when |v|² is not in [TINY, HUGE] (NaN included).
fn unit(v: vec3<f32>) -> vec3<f32> {
    let l2 = dot(v, v);
    return select(vec3(0.0), v * inverseSqrt(l2), l2 >= TINY & l2 <= HUGE);
}

// max(N·H, 0)^n where N·L > 0; L and V are unit or zero, so |L + V|² ≤ 4.
fn blinn(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, n_dot_l: f32) -> f32 {
    let h = l + v;
    let h2 = dot(h, h);
    let n_dot_h = saturate(dot(n, select(vec3(0.0), h * inverseSqrt(h2), h2 >= TINY)));
    return select(0.0, pow(n_dot_h, N_EXP), n_dot_l > 0.0);
}

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>) -> Varyings {
    let world = camera.model * vec4(position, 1.0);
    return Varyings(camera.view_proj * world, world.xyz, camera.normal_matrix * normal);
}

@fragment
fn fs_main(in: Varyings) -> @location(0) vec4<f32> {
    let n = unit(in.normal);
    let v = unit(camera.eye_position - in.position);
    var color = KA * lights.ambient;

    let l0 = lights.light0_to_light;
    let d0 = saturate(dot(n, l0));
    color += lights.light0_color * (KD * d0 + KS * blinn(n, l0, v, d0));

    let t = lights.light1_position - in.position;
    let d2 = dot(t, t);
    let inv = inverseSqrt(d2);
    let l1 = select(vec3(0.0), t * inv, d2 >= TINY & d2 <= HUGE);
    let k = lights.light1_attenuation;
    let denominator = k.x + k.y * (d2 * inv) + k.z * d2;
    let attenuation = select(0.0, 1.0 / max(denominator, 1.0 / 65536.0), denominator >= 0.0 & denominator <= HUGE);
    let d1 = saturate(dot(n, l1));
    color += lights.light1_color * attenuation * (KD * d1 + KS * blinn(n, l1, v, d1));
    // Clamped, NaN to 0: clamp and saturate leave NaN undefined.
    return vec4(select(vec3(0.0), min(color, vec3(1.0)), color > vec3(0.0)), 1.0);
}
