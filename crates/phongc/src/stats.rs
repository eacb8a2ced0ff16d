//! The size of a shader's fragment stage, for comparing specialised shaders with the
//! uber-shader: SPIR-V instructions and naga IR expressions.

use crate::Error;
use naga::{Block, Function, Handle, Module, ShaderStage, Statement};
use phongc_emit::Validated;

/// How big one stage's code is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StageSize {
    /// SPIR-V instructions inside function bodies (`OpFunction` … `OpFunctionEnd`) of the
    /// stage's module alone: the code a driver compiles, not the declarations.
    pub spirv_instructions: usize,
    /// naga IR expressions in the entry point and every function it calls (each once).
    pub naga_expressions: usize,
}

const OP_FUNCTION: u32 = 54;
const OP_FUNCTION_END: u32 = 56;

/// Counts the instructions of SPIR-V `words` that lie inside function definitions: the
/// code, not the declarations.
pub fn spirv_function_instructions(words: &[u32]) -> usize {
    let (mut at, mut count, mut inside) = (5, 0, false);
    while at < words.len() {
        let (length, opcode) = ((words[at] >> 16) as usize, words[at] & 0xffff);
        if opcode == OP_FUNCTION {
            inside = true;
        }
        if inside {
            count += 1;
        }
        if opcode == OP_FUNCTION_END {
            inside = false;
        }
        at += length.max(1);
    }
    count
}

fn calls(block: &Block, out: &mut Vec<Handle<Function>>) {
    for statement in block.iter() {
        match statement {
            Statement::Call { function, .. } => out.push(*function),
            Statement::Block(inner) => calls(inner, out),
            Statement::If { accept, reject, .. } => {
                calls(accept, out);
                calls(reject, out);
            }
            Statement::Loop {
                body, continuing, ..
            } => {
                calls(body, out);
                calls(continuing, out);
            }
            Statement::Switch { cases, .. } => {
                for case in cases {
                    calls(&case.body, out);
                }
            }
            _ => {}
        }
    }
}

/// Expressions of `entry` and of every function reachable from it.
fn reachable_expressions(module: &Module, entry: &Function) -> usize {
    let mut seen: Vec<Handle<Function>> = Vec::new();
    let mut pending = Vec::new();
    calls(&entry.body, &mut pending);
    let mut total = entry.expressions.len();
    while let Some(handle) = pending.pop() {
        if seen.contains(&handle) {
            continue;
        }
        seen.push(handle);
        let function = &module.functions[handle];
        total += function.expressions.len();
        calls(&function.body, &mut pending);
    }
    total
}

/// The size of `validated`'s fragment stage (`fs_main`).
pub(crate) fn fragment_size(validated: &Validated, name: &str) -> Result<StageSize, Error> {
    let internal = |source| Error::internal(name, source);
    let words = phongc_emit::write_spirv_stage(
        validated,
        ShaderStage::Fragment,
        phongc_lower::FRAGMENT_ENTRY,
    )
    .map_err(internal)?;
    let entry = validated
        .module
        .entry_points
        .iter()
        .find(|e| e.name == phongc_lower::FRAGMENT_ENTRY);
    Ok(StageSize {
        spirv_instructions: spirv_function_instructions(&words),
        naga_expressions: entry
            .map_or(0, |e| reachable_expressions(&validated.module, &e.function)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_only_instructions_between_function_and_function_end() {
        // Header (5 words), OpCapability (2 words), then OpFunction (5), OpLabel (2),
        // OpReturn (1), OpFunctionEnd (1).
        let words = [
            0x0723_0203,
            0x0001_0000,
            0,
            10,
            0,
            (2 << 16) | 17,
            1,
            (5 << 16) | OP_FUNCTION,
            1,
            2,
            0,
            3,
            (2 << 16) | 248,
            4,
            (1 << 16) | 253,
            (1 << 16) | OP_FUNCTION_END,
        ];
        assert_eq!(spirv_function_instructions(&words), 4);
    }
}
