//! The limits phongc enforces on its input, so that no input can make it slow, deep in
//! recursion or large in memory. Each is reported as an `E0020` diagnostic.

/// The largest source file, in bytes.
pub const MAX_SOURCE_BYTES: usize = 4 << 20;

/// The deepest nesting of blocks and parenthesised expressions.
pub const MAX_NESTING: usize = 64;

/// The longest identifier, in bytes.
pub const MAX_IDENTIFIER_BYTES: usize = 256;

/// The longest shader name (a `shader` block's, or `<scene>.<object>`), in bytes: its
/// output files (`<name>.metal`, the longest extension) must fit the 255 bytes a file
/// name may have on common file systems.
pub const MAX_OUTPUT_NAME_BYTES: usize = 255 - ".metal".len();

/// The longest chain of `material a : b` inheritance.
pub const MAX_INHERITANCE_DEPTH: usize = 64;
