//! Reading glTF accessors with every offset, stride and count checked against the buffer
//! view and buffer that hold them, and every type checked against its use; sparse accessors
//! included. The `gltf` crate's own readers trust these numbers, so they are read here.

use std::path::Path;

use gltf::accessor::{DataType, Dimensions};

use crate::error::{Error, Result};

/// Elements an accessor without a buffer view may declare per byte of buffer data: such an
/// accessor is all zeros (plus sparse values), so its count is otherwise unbounded.
const VIEWLESS_ELEMENTS_PER_BYTE: usize = 16;

/// The buffers' bytes and the document's name, for reading accessors.
pub struct Accessors<'a> {
    /// The data of every buffer.
    pub buffers: &'a [Vec<u8>],
    /// The file, for errors.
    pub path: &'a Path,
    /// KHR_mesh_quantization is in use: positions and displacements may be integers.
    pub quantized: bool,
}

fn component_size(data_type: DataType) -> usize {
    match data_type {
        DataType::I8 | DataType::U8 => 1,
        DataType::I16 | DataType::U16 => 2,
        DataType::U32 | DataType::F32 => 4,
    }
}

impl Accessors<'_> {
    fn error(&self, accessor: &gltf::Accessor, message: String) -> Error {
        Error::Gltf {
            path: self.path.to_path_buf(),
            location: format!("accessor {}", accessor.index()),
            message,
        }
    }

    /// What a POSITION attribute may be stored as.
    pub fn position_components(&self) -> Components {
        if self.quantized {
            Components::QuantisedPosition
        } else {
            Components::Float
        }
    }

    /// What a morph target's POSITION displacements may be stored as.
    pub fn displacement_components(&self) -> Components {
        if self.quantized {
            Components::QuantisedDisplacement
        } else {
            Components::Float
        }
    }

    /// Floats of an accessor used as `role`, whose type must be one of `dimensions` and whose
    /// component types `components` allows. Flattened, element-major; the dimension is
    /// returned with them.
    pub fn floats(
        &self,
        accessor: &gltf::Accessor,
        role: &str,
        dimensions: &[Dimensions],
        components: Components,
    ) -> Result<(Vec<f32>, usize)> {
        let (data_type, normalized) = (accessor.data_type(), accessor.normalized());
        if !dimensions.contains(&accessor.dimensions()) || !components.allows(data_type, normalized)
        {
            return Err(self.error(accessor, format!(
                "used as {role}, it must be {dimensions:?} of {}; it is {:?} of {data_type:?}{}",
                components.describe(),
                accessor.dimensions(),
                if normalized { " (normalised)" } else { "" }
            )));
        }
        let width = accessor.dimensions().multiplicity();
        let raw = self.elements(accessor)?;
        let values = raw
            .chunks_exact(component_size(data_type))
            .map(|c| decode_float(c, data_type, normalized))
            .collect();
        Ok((values, width))
    }

    /// Unsigned integers of a SCALAR or VECn accessor used as `role` (indices, joints).
    pub fn integers(
        &self,
        accessor: &gltf::Accessor,
        role: &str,
        dimensions: Dimensions,
        types: &[DataType],
    ) -> Result<Vec<u32>> {
        let data_type = accessor.data_type();
        if accessor.dimensions() != dimensions || !types.contains(&data_type) {
            return Err(self.error(accessor, format!(
                "used as {role}, it must be {dimensions:?} of {types:?}; it is {:?} of {data_type:?}",
                accessor.dimensions()
            )));
        }
        let raw = self.elements(accessor)?;
        Ok(raw
            .chunks_exact(component_size(data_type))
            .map(|c| match c.len() {
                1 => u32::from(c[0]),
                2 => u32::from(u16::from_le_bytes([c[0], c[1]])),
                _ => u32::from_le_bytes([c[0], c[1], c[2], c[3]]),
            })
            .collect())
    }

    /// The accessor's elements, tightly packed (count × element size bytes), sparse values
    /// applied.
    fn elements(&self, accessor: &gltf::Accessor) -> Result<Vec<u8>> {
        let element = component_size(accessor.data_type()) * accessor.dimensions().multiplicity();
        let count = accessor.count();
        let mut packed = match accessor.view() {
            Some(view) => self.strided(accessor, &view, accessor.offset(), count, element)?,
            None => {
                let total: usize = self.buffers.iter().map(Vec::len).sum();
                if count > VIEWLESS_ELEMENTS_PER_BYTE * total + (1 << 16) {
                    return Err(self.error(accessor, format!(
                        "declares {count} elements without a buffer view, far more than the {total} bytes of buffers could describe"
                    )));
                }
                vec![0; count * element]
            }
        };
        if let Some(sparse) = accessor.sparse() {
            self.apply_sparse(accessor, &sparse, &mut packed, element)?;
        }
        Ok(packed)
    }

    /// `count` elements of `element` bytes from `view` at `offset`, with the view's stride.
    fn strided(
        &self,
        accessor: &gltf::Accessor,
        view: &gltf::buffer::View,
        offset: usize,
        count: usize,
        element: usize,
    ) -> Result<Vec<u8>> {
        let buffer = &self.buffers[view.buffer().index()];
        let view_end = view.offset().checked_add(view.length());
        if view_end.is_none_or(|end| end > buffer.len()) {
            return Err(Error::Gltf {
                path: self.path.to_path_buf(),
                location: format!("buffer view {}", view.index()),
                message: format!(
                    "bytes {}..{} lie outside buffer {} of {} bytes",
                    view.offset(),
                    view.offset().saturating_add(view.length()),
                    view.buffer().index(),
                    buffer.len()
                ),
            });
        }
        let bytes = &buffer[view.offset()..view.offset() + view.length()];
        let stride = view.stride().unwrap_or(element);
        if stride < element {
            return Err(self.error(
                accessor,
                format!(
                    "its view's stride {stride} is smaller than its element of {element} bytes"
                ),
            ));
        }
        let needed = match count {
            0 => Some(0),
            _ => (count - 1)
                .checked_mul(stride)
                .and_then(|n| n.checked_add(element))
                .and_then(|n| n.checked_add(offset)),
        };
        if needed.is_none_or(|n| n > bytes.len()) {
            return Err(self.error(accessor, format!(
                "{count} elements of {element} bytes (stride {stride}) from byte {offset} do not fit in buffer view {} of {} bytes",
                view.index(),
                bytes.len()
            )));
        }
        let mut packed = Vec::with_capacity(count * element);
        for k in 0..count {
            let start = offset + k * stride;
            packed.extend_from_slice(&bytes[start..start + element]);
        }
        Ok(packed)
    }

    fn apply_sparse(
        &self,
        accessor: &gltf::Accessor,
        sparse: &gltf::accessor::sparse::Sparse,
        packed: &mut [u8],
        element: usize,
    ) -> Result<()> {
        let indices = sparse.indices();
        let index_size = match indices.index_type() {
            gltf::accessor::sparse::IndexType::U8 => 1,
            gltf::accessor::sparse::IndexType::U16 => 2,
            gltf::accessor::sparse::IndexType::U32 => 4,
        };
        let count = sparse.count();
        let index_bytes = self.strided(
            accessor,
            &indices.view(),
            indices.offset(),
            count,
            index_size,
        )?;
        let values = sparse.values();
        let value_bytes =
            self.strided(accessor, &values.view(), values.offset(), count, element)?;
        let elements = packed.len() / element.max(1);
        for (k, index) in index_bytes.chunks_exact(index_size).enumerate() {
            let mut wide = [0u8; 4];
            wide[..index_size].copy_from_slice(index);
            let target = u32::from_le_bytes(wide) as usize;
            if target >= elements {
                return Err(self.error(
                    accessor,
                    format!(
                        "sparse index {k} is {target}, but the accessor has {elements} elements"
                    ),
                ));
            }
            packed[target * element..(target + 1) * element]
                .copy_from_slice(&value_bytes[k * element..(k + 1) * element]);
        }
        Ok(())
    }
}

/// A component as a float: normalised integers by the specification's equations
/// (`max(c / 127, -1)` and the like), other integers by value.
fn decode_float(bytes: &[u8], data_type: DataType, normalized: bool) -> f32 {
    let (value, scale, floor) = match data_type {
        DataType::F32 => return f32::from_le_bytes(bytes.try_into().expect("4 bytes")),
        DataType::U32 => return u32::from_le_bytes(bytes.try_into().expect("4 bytes")) as f32,
        DataType::U8 => (f32::from(bytes[0]), 255.0, 0.0),
        DataType::I8 => (f32::from(bytes[0] as i8), 127.0, -1.0),
        DataType::U16 => (
            f32::from(u16::from_le_bytes([bytes[0], bytes[1]])),
            65535.0,
            0.0,
        ),
        DataType::I16 => (
            f32::from(i16::from_le_bytes([bytes[0], bytes[1]])),
            32767.0,
            -1.0,
        ),
    };
    if normalized {
        (value / scale).max(floor)
    } else {
        value
    }
}

/// The component types an accessor may have for its use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Components {
    /// FLOAT only (core glTF positions, key times, translations, scales, matrices).
    Float,
    /// FLOAT or a normalised 8- or 16-bit integer (rotations, weights, skin weights).
    FloatOrNormalised,
    /// KHR_mesh_quantization's POSITION: FLOAT or any 8- or 16-bit integer, normalised or not.
    QuantisedPosition,
    /// KHR_mesh_quantization's morph target POSITION: FLOAT or a signed 8- or 16-bit integer,
    /// normalised or not.
    QuantisedDisplacement,
}

impl Components {
    fn allows(self, data_type: DataType, normalized: bool) -> bool {
        let small = matches!(
            data_type,
            DataType::I8 | DataType::U8 | DataType::I16 | DataType::U16
        );
        let signed = matches!(data_type, DataType::I8 | DataType::I16);
        data_type == DataType::F32
            || match self {
                Components::Float => false,
                Components::FloatOrNormalised => small && normalized,
                Components::QuantisedPosition => small,
                Components::QuantisedDisplacement => signed,
            }
    }

    fn describe(self) -> &'static str {
        match self {
            Components::Float => "float",
            Components::FloatOrNormalised => "float or normalised 8- or 16-bit integers",
            Components::QuantisedPosition => "float or 8- or 16-bit integers",
            Components::QuantisedDisplacement => "float or signed 8- or 16-bit integers",
        }
    }
}
