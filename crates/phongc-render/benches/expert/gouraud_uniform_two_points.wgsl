// Written by hand: Gouraud, the material in a uniform, two point lights, a local viewer.
// phongc's interface for the declared shader `gouraud_uniform`.

struct Camera {
    view_proj: mat4x4<f32>,
    model: mat4x4<f32>,
    normal_matrix: mat3x3<f32>,
    eye_position: vec3<f32>,
}

struct Lights {
    ambient: vec3<f32>,
    light0_position: vec3<f32>,
    light0_color: vec3<f32>,
    light0_attenuation: vec3<f32>,
    light1_position: vec3<f32>,
    light1_color: vec3<f32>,
    light1_attenuation: vec3<f32>,
}

struct Material {
    emissive: vec3<f32>,
    ambient: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    shininess: f32,
}

struct Varyings {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
}

@group(0) @binding(0) var<uniform> camera: Camera;
@group(0) @binding(1) var<uniform> lights: Lights;
@group(0) @binding(2) var<uniform> material: Material;

const TINY = 1.17549435e-38;
const HUGE = 1e38;

// One point light's diffuse + specular term at p with unit-or-zero n and v.
fn point(p: vec3<f32>, n: vec3<f32>, v: vec3<f32>, position: vec3<f32>, color: vec3<f32>, k: vec3<f32>) -> vec3<f32> {
    let t = position - p;
    let d2 = dot(t, t);
    let inv = inverseSqrt(d2);
    let l = select(vec3(0.0), t * inv, d2 >= TINY & d2 <= HUGE);
    let denominator = k.x + k.y * (d2 * inv) + k.z * d2;
    let attenuation = select(0.0, 1.0 / max(denominator, 1.0 / 65536.0), denominator >= 0.0 & denominator <= HUGE);
    let n_dot_l = saturate(dot(n, l));
    let r_dot_v = saturate(dot(reflect(-l, n), v));
    let shininess = material.shininess;
    let highlight = select(0.0, select(pow(r_dot_v, shininess), 1.0, shininess <= 0.0), n_dot_l > 0.0);
    return color * attenuation * (material.diffuse * n_dot_l + material.specular * highlight);
}

@vertex
fn vs_main(@location(0) position: vec3<f32>, @location(1) normal: vec3<f32>) -> Varyings {
    let world = camera.model * vec4(position, 1.0);
    let p = world.xyz;
    let m = camera.normal_matrix * normal;
    let m2 = dot(m, m);
    let n = select(vec3(0.0), m * inverseSqrt(m2), m2 >= TINY & m2 <= HUGE);
    let e = camera.eye_position - p;
    let e2 = dot(e, e);
    let v = select(vec3(0.0), e * inverseSqrt(e2), e2 >= TINY & e2 <= HUGE);
    let color = material.emissive + material.ambient * lights.ambient
        + point(p, n, v, lights.light0_position, lights.light0_color, lights.light0_attenuation)
        + point(p, n, v, lights.light1_position, lights.light1_color, lights.light1_attenuation);
    // Clamped, NaN to 0: clamp and saturate leave NaN undefined.
    return Varyings(camera.view_proj * world, select(vec3(0.0), min(color, vec3(1.0)), color > vec3(0.0)));
}

@fragment
fn fs_main(in: Varyings) -> @location(0) vec4<f32> {
    // Interpolation can leave [0, 1] on slivers; docs/language.md, "The lighting equation" clamps the output.
    return vec4(saturate(in.color), 1.0);
}
