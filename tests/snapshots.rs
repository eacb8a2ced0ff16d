//! Snapshots of the generated WGSL for the example shaders: any change to the generated
//! code shows up as a reviewable diff.

use phongc_tests::repo_root;

fn wgsl_of(name: &str) -> String {
    let path = repo_root().join("shaders/examples/shaders.phong");
    let sources = phongc::load_sources(&[path]).expect("shaders/examples/shaders.phong");
    let compilation = phongc::compile(sources);
    assert!(
        !compilation.has_errors(),
        "{}",
        compilation.render_diagnostics()
    );
    let shaders = compilation.shaders().expect("the examples compile");
    let shader = shaders
        .iter()
        .find(|s| s.name() == name)
        .unwrap_or_else(|| panic!("no shader `{name}` in the examples"));
    shader.wgsl().expect("WGSL")
}

macro_rules! snapshot_tests {
    ($($name:ident),*) => {
        $( #[test] fn $name() { insta::assert_snapshot!(stringify!($name), wgsl_of(stringify!($name))); } )*
    };
}

snapshot_tests!(
    ruby_blinn,
    any_gouraud,
    fixed_function,
    gold_flat,
    glowing_ruby_phong,
    emerald_unlit
);
