//! Uniform- and storage-block layouts read from SPIR-V (member names, types and the `Offset`
//! decorations the compiler chose), and the std140 rules (OpenGL 4.5 §7.6.2.2) to check them
//! against: 14.5's `glGetActiveUniformsiv(GL_UNIFORM_OFFSET)` done on the module itself.
use super::shader::Spirv;
use crate::error::{Error, Result};
use std::collections::HashMap;

/// A member's type, as far as block layout cares.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum BlockType {
    /// A 32-bit float, int or uint.
    Scalar,
    /// n 32-bit components, n = 2..4.
    Vector(u32),
    /// `columns` column vectors of `rows` components (column-major).
    Matrix {
        columns: u32,
        rows: u32,
    },
    /// `len` elements.
    Array(Box<BlockType>, u32),
    Struct(Vec<BlockType>),
}

impl BlockType {
    /// The GLSL spelling (`vec4`, `mat3`, `float[4]`, `struct`).
    pub fn glsl(&self) -> String {
        match self {
            BlockType::Scalar => "float".into(),
            BlockType::Vector(n) => format!("vec{n}"),
            BlockType::Matrix { columns, rows } if columns == rows => format!("mat{columns}"),
            BlockType::Matrix { columns, rows } => format!("mat{columns}x{rows}"),
            BlockType::Array(e, n) => format!("{}[{n}]", e.glsl()),
            BlockType::Struct(_) => "struct".into(),
        }
    }
}

/// One member of a block: its name, type and byte offset.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BlockMember {
    pub name: String,
    pub ty: BlockType,
    pub offset: u32,
}

/// A block bound at (set, binding).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Block {
    /// The block's type name (`Lighting`).
    pub name: String,
    pub members: Vec<BlockMember>,
}

impl Block {
    /// The offset of member `name`.
    pub fn offset_of(&self, name: &str) -> Result<u32> {
        self.members
            .iter()
            .find(|m| m.name == name)
            .map(|m| m.offset)
            .ok_or_else(|| Error::Parameter(format!("block {} has no member '{name}'", self.name)))
    }
}

fn round_up(x: u32, a: u32) -> u32 {
    x.div_ceil(a) * a
}

/// std140 base alignment and size of a type (OpenGL 4.5 §7.6.2.2, rules 1–10).
pub fn std140_align_size(t: &BlockType) -> (u32, u32) {
    match t {
        // Rule 1.
        BlockType::Scalar => (4, 4),
        // Rules 2, 3: vec2 aligns to 2N, vec3 and vec4 to 4N.
        BlockType::Vector(n) => (if *n == 2 { 8 } else { 16 }, 4 * n),
        // Rule 5: a column-major matrix is an array of its column vectors (rule 4).
        BlockType::Matrix { columns, rows } => std140_align_size(&BlockType::Array(
            Box::new(BlockType::Vector(*rows)),
            *columns,
        )),
        // Rules 4, 10: element alignment rounded up to a vec4's; the stride is that too.
        BlockType::Array(e, n) => {
            let (a, s) = std140_align_size(e);
            let align = round_up(a, 16);
            let stride = round_up(s, align);
            (align, stride * n)
        }
        // Rule 9: the largest member alignment rounded up to a vec4's; size padded to it.
        BlockType::Struct(members) => {
            let offsets = std140_offsets(members);
            let align = members
                .iter()
                .map(|m| std140_align_size(m).0)
                .fold(16, u32::max);
            let end = members
                .iter()
                .zip(&offsets)
                .map(|(m, o)| o + std140_align_size(m).1)
                .max()
                .unwrap_or(0);
            (align, round_up(end, align))
        }
    }
}

/// The std140 offsets of consecutive members.
pub fn std140_offsets(members: &[BlockType]) -> Vec<u32> {
    let mut at = 0;
    members
        .iter()
        .map(|m| {
            let (align, size) = std140_align_size(m);
            let offset = round_up(at, align);
            at = offset + size;
            offset
        })
        .collect()
}

const OP_NAME: u32 = 5;
const OP_MEMBER_NAME: u32 = 6;
const OP_TYPE_INT: u32 = 21;
const OP_TYPE_FLOAT: u32 = 22;
const OP_TYPE_VECTOR: u32 = 23;
const OP_TYPE_MATRIX: u32 = 24;
const OP_TYPE_ARRAY: u32 = 28;
const OP_TYPE_STRUCT: u32 = 30;
const OP_TYPE_POINTER: u32 = 32;
const OP_CONSTANT: u32 = 43;
const OP_VARIABLE: u32 = 59;
const OP_DECORATE: u32 = 71;
const OP_MEMBER_DECORATE: u32 = 72;
const DECORATION_BINDING: u32 = 33;
const DECORATION_SET: u32 = 34;
const DECORATION_OFFSET: u32 = 35;

enum Ty {
    Scalar,
    Vector(u32),
    Matrix(u32, u32),
    Array(u32, u32),
    Struct(Vec<u32>),
    Pointer(u32),
}

fn string(words: &[u32]) -> String {
    let bytes: Vec<u8> = words
        .iter()
        .flat_map(|w| w.to_le_bytes())
        .take_while(|&b| b != 0)
        .collect();
    String::from_utf8_lossy(&bytes).into_owned()
}

/// The layout of the block bound at (`set`, `binding`) in `spv`.
pub fn block_layout(spv: &Spirv, set: u32, binding: u32) -> Result<Block> {
    let err = |m: String| Error::Reflection {
        shader: spv.name.clone(),
        message: m,
    };
    super::reflect::check_structure(&spv.words).map_err(err)?;
    let w = &spv.words;
    let mut names: HashMap<u32, String> = HashMap::new();
    let mut member_names: HashMap<(u32, u32), String> = HashMap::new();
    let mut member_offsets: HashMap<(u32, u32), u32> = HashMap::new();
    let mut types: HashMap<u32, Ty> = HashMap::new();
    let mut constants: HashMap<u32, u32> = HashMap::new();
    let mut sets: HashMap<u32, u32> = HashMap::new();
    let mut bindings: HashMap<u32, u32> = HashMap::new();
    let mut variables: Vec<(u32, u32)> = Vec::new();
    let mut i = 5;
    while i < w.len() {
        let (count, op) = ((w[i] >> 16) as usize, w[i] & 0xffff);
        let ops = &w[i + 1..i + count];
        match (op, ops) {
            (OP_NAME, [id, rest @ ..]) => {
                names.insert(*id, string(rest));
            }
            (OP_MEMBER_NAME, [id, m, rest @ ..]) => {
                member_names.insert((*id, *m), string(rest));
            }
            (OP_TYPE_INT | OP_TYPE_FLOAT, [id, 32, ..]) => {
                types.insert(*id, Ty::Scalar);
            }
            (OP_TYPE_VECTOR, [id, _, n]) => {
                types.insert(*id, Ty::Vector(*n));
            }
            (OP_TYPE_MATRIX, [id, c, n]) => {
                types.insert(*id, Ty::Matrix(*c, *n));
            }
            (OP_TYPE_ARRAY, [id, e, len]) => {
                types.insert(*id, Ty::Array(*e, *len));
            }
            (OP_TYPE_STRUCT, [id, members @ ..]) => {
                types.insert(*id, Ty::Struct(members.to_vec()));
            }
            (OP_TYPE_POINTER, [id, _, to]) => {
                types.insert(*id, Ty::Pointer(*to));
            }
            (OP_CONSTANT, [_, id, v, ..]) => {
                constants.insert(*id, *v);
            }
            (OP_VARIABLE, [ty, id, ..]) => variables.push((*ty, *id)),
            (OP_DECORATE, [id, DECORATION_SET, v]) => {
                sets.insert(*id, *v);
            }
            (OP_DECORATE, [id, DECORATION_BINDING, v]) => {
                bindings.insert(*id, *v);
            }
            (OP_MEMBER_DECORATE, [id, m, DECORATION_OFFSET, v]) => {
                member_offsets.insert((*id, *m), *v);
            }
            _ => {}
        }
        i += count;
    }
    let (ptr, _) = variables
        .iter()
        .find(|(_, id)| sets.get(id) == Some(&set) && bindings.get(id) == Some(&binding))
        .ok_or_else(|| err(format!("no block at set {set} binding {binding}")))?;
    let Some(Ty::Pointer(block)) = types.get(ptr) else {
        return Err(err(format!("set {set} binding {binding} is not a pointer")));
    };
    fn convert(
        types: &HashMap<u32, Ty>,
        constants: &HashMap<u32, u32>,
        id: u32,
        depth: u32,
    ) -> Option<BlockType> {
        if depth > 16 {
            return None;
        }
        Some(match types.get(&id)? {
            Ty::Scalar => BlockType::Scalar,
            Ty::Vector(n) => BlockType::Vector(*n),
            Ty::Matrix(col, n) => match types.get(col)? {
                Ty::Vector(rows) => BlockType::Matrix {
                    columns: *n,
                    rows: *rows,
                },
                _ => return None,
            },
            Ty::Array(e, len) => BlockType::Array(
                Box::new(convert(types, constants, *e, depth + 1)?),
                *constants.get(len)?,
            ),
            Ty::Struct(ms) => BlockType::Struct(
                ms.iter()
                    .map(|m| convert(types, constants, *m, depth + 1))
                    .collect::<Option<Vec<_>>>()?,
            ),
            Ty::Pointer(_) => return None,
        })
    }
    let Some(Ty::Struct(members)) = types.get(block) else {
        return Err(err(format!("set {set} binding {binding} is not a block")));
    };
    let members = members
        .iter()
        .enumerate()
        .map(|(k, &ty)| {
            let k = k as u32;
            Ok(BlockMember {
                name: member_names.get(&(*block, k)).cloned().unwrap_or_default(),
                ty: convert(&types, &constants, ty, 0)
                    .ok_or_else(|| err(format!("member {k}: a type blocks cannot lay out")))?,
                offset: *member_offsets
                    .get(&(*block, k))
                    .ok_or_else(|| err(format!("member {k} has no Offset")))?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Block {
        name: names.get(block).cloned().unwrap_or_default(),
        members,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use BlockType::*;

    /// The worked examples of std140 every reference gives: a float after a vec3 packs into
    /// its fourth component, arrays and matrix columns stride a vec4, structs align to 16.
    #[test]
    fn std140_rules() {
        assert_eq!(std140_offsets(&[Vector(3), Scalar]), [0, 12]);
        assert_eq!(std140_offsets(&[Scalar, Vector(2)]), [0, 8]);
        assert_eq!(std140_offsets(&[Scalar, Vector(3)]), [0, 16]);
        assert_eq!(
            std140_offsets(&[Scalar, Array(Box::new(Scalar), 3), Scalar]),
            [0, 16, 64]
        );
        assert_eq!(
            std140_offsets(&[
                Matrix {
                    columns: 3,
                    rows: 3
                },
                Scalar
            ]),
            [0, 48]
        );
        assert_eq!(
            std140_offsets(&[Scalar, Struct(vec![Scalar]), Scalar]),
            [0, 16, 32]
        );
        // The book's Lighting block.
        assert_eq!(std140_offsets(&[Vector(4), Vector(4), Scalar]), [0, 16, 32]);
    }
}
