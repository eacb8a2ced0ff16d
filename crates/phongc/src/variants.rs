//! Which shaders share code: the one grouping that compiling, `build` and the CLI use.

use phongc_plan::LightingPlan;
use std::collections::HashMap;

/// The distinct variants among a sequence of shaders: shaders whose plans have the same
/// variant key share one module and one set of texts. Variants are numbered in order of
/// first use, so everything derived from them is deterministic.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Variants {
    /// Each variant's key, by variant number.
    keys: Vec<String>,
    /// Each shader's variant number, by shader position.
    of_shader: Vec<usize>,
    /// Each variant's first and last shader position.
    uses: Vec<(usize, usize)>,
}

impl Variants {
    /// The variants of `plans`, in their order.
    pub fn of<'a>(plans: impl IntoIterator<Item = &'a LightingPlan>) -> Variants {
        Variants::from_keys(plans.into_iter().map(LightingPlan::variant_key))
    }

    /// The variants of shaders with these variant keys, in their order.
    pub fn from_keys(keys: impl IntoIterator<Item = String>) -> Variants {
        let mut variants = Variants::default();
        let mut numbers: HashMap<String, usize> = HashMap::new();
        for (i, key) in keys.into_iter().enumerate() {
            let v = match numbers.get(&key) {
                Some(&v) => {
                    variants.uses[v].1 = i;
                    v
                }
                None => {
                    let v = variants.keys.len();
                    numbers.insert(key.clone(), v);
                    variants.keys.push(key);
                    variants.uses.push((i, i));
                    v
                }
            };
            variants.of_shader.push(v);
        }
        variants
    }

    /// Variant `variant`'s key.
    pub fn key(&self, variant: usize) -> &str {
        &self.keys[variant]
    }

    /// How many distinct variants there are.
    pub fn len(&self) -> usize {
        self.keys.len()
    }

    /// Whether there are no shaders.
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    /// How many shaders there are.
    pub fn shader_count(&self) -> usize {
        self.of_shader.len()
    }

    /// The variant number of the shader at `shader`.
    pub fn of_shader(&self, shader: usize) -> usize {
        self.of_shader[shader]
    }

    /// Whether the shader at `shader` is the first of its variant (the one whose module
    /// the others reuse).
    pub fn is_first_use(&self, shader: usize) -> bool {
        self.uses[self.of_shader[shader]].0 == shader
    }

    /// Whether the shader at `shader` is the last of its variant (after which its module
    /// and texts are no longer needed).
    pub fn is_last_use(&self, shader: usize) -> bool {
        self.uses[self.of_shader[shader]].1 == shader
    }

    /// The position of the first shader of the variant of the shader at `shader`.
    pub fn first_use(&self, shader: usize) -> usize {
        self.uses[self.of_shader[shader]].0
    }

    /// Each variant's key with the positions of its shaders, in order of first use.
    pub fn groups(&self) -> Vec<(&str, Vec<usize>)> {
        let mut groups: Vec<(&str, Vec<usize>)> =
            self.keys.iter().map(|k| (k.as_str(), Vec::new())).collect();
        for (i, &v) in self.of_shader.iter().enumerate() {
            groups[v].1.push(i);
        }
        groups
    }
}

#[cfg(test)]
mod tests {
    use super::Variants;

    #[test]
    fn variants_are_numbered_by_first_use_with_their_first_and_last_shader() {
        let v = Variants::from_keys(["b", "a", "b", "c", "a"].map(String::from));
        assert_eq!((v.len(), v.shader_count()), (3, 5));
        assert_eq!(
            (0..5).map(|i| v.of_shader(i)).collect::<Vec<_>>(),
            [0, 1, 0, 2, 1]
        );
        let firsts: Vec<bool> = (0..5).map(|i| v.is_first_use(i)).collect();
        let lasts: Vec<bool> = (0..5).map(|i| v.is_last_use(i)).collect();
        assert_eq!(firsts, [true, true, false, true, false]);
        assert_eq!(lasts, [false, false, true, true, true]);
        assert_eq!(v.first_use(4), 1);
        assert_eq!(
            v.groups(),
            [("b", vec![0, 2]), ("a", vec![1, 4]), ("c", vec![3])]
        );
    }
}
