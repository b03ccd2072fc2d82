//! Alembic's transforms (the `AbcGeom_Xform_v3` schema): a list of operations, each a code
//! byte (its kind in the high four bits), and one sample of numbers for all of them.
//!
//! Matrices follow Imath, as Alembic does: points are row vectors (p′ = p · M), the
//! translation is the last row, and an object's matrix is its own transform times its
//! parent's. The operations compose so that the last is applied to a point first: a
//! translate, rotate, scale list scales, then rotates, then translates. Angles are degrees.

/// A 4 × 4 matrix for row vectors: `matrix[row][column]`, the translation in row 3.
pub type Matrix = [[f64; 4]; 4];

/// The identity.
pub const IDENTITY: Matrix = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// One transform operation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Operation {
    /// x, y, z factors.
    Scale,
    /// x, y, z.
    Translate,
    /// An axis (x, y, z) and an angle in degrees.
    Rotate,
    /// 16 numbers, row by row.
    Matrix,
    /// An angle in degrees about x.
    RotateX,
    /// An angle in degrees about y.
    RotateY,
    /// An angle in degrees about z.
    RotateZ,
}

impl Operation {
    /// The operation whose code is `code` (kind in the high four bits; the low four are a
    /// hint for applications, such as "this translate is a pivot").
    pub fn from_code(code: u8) -> Option<Self> {
        Some(match code >> 4 {
            0 => Self::Scale,
            1 => Self::Translate,
            2 => Self::Rotate,
            3 => Self::Matrix,
            4 => Self::RotateX,
            5 => Self::RotateY,
            6 => Self::RotateZ,
            _ => return None,
        })
    }

    /// How many numbers of a sample the operation takes.
    pub fn value_count(self) -> usize {
        match self {
            Self::Scale | Self::Translate => 3,
            Self::Rotate => 4,
            Self::Matrix => 16,
            Self::RotateX | Self::RotateY | Self::RotateZ => 1,
        }
    }

    /// The operation's matrix, from its `values` (exactly [`Self::value_count`] of them).
    fn matrix(self, values: &[f64]) -> Matrix {
        let mut matrix = IDENTITY;
        match self {
            Self::Scale => (0..3).for_each(|i| matrix[i][i] = values[i]),
            Self::Translate => matrix[3][..3].copy_from_slice(&values[..3]),
            Self::Rotate => matrix = rotation([values[0], values[1], values[2]], values[3]),
            Self::Matrix => {
                for (row, chunk) in matrix.iter_mut().zip(values.chunks_exact(4)) {
                    row.copy_from_slice(chunk);
                }
            }
            Self::RotateX => matrix = rotation([1.0, 0.0, 0.0], values[0]),
            Self::RotateY => matrix = rotation([0.0, 1.0, 0.0], values[0]),
            Self::RotateZ => matrix = rotation([0.0, 0.0, 1.0], values[0]),
        }
        matrix
    }
}

/// The right-handed rotation by `degrees` about `axis` (normalised here; a zero axis is no
/// rotation), for row vectors.
fn rotation(axis: [f64; 3], degrees: f64) -> Matrix {
    let length = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
    if length == 0.0 {
        return IDENTITY;
    }
    let [x, y, z] = axis.map(|a| a / length);
    let (sine, cosine) = degrees.to_radians().sin_cos();
    let t = 1.0 - cosine;
    [
        [
            x * x * t + cosine,
            x * y * t + z * sine,
            x * z * t - y * sine,
            0.0,
        ],
        [
            x * y * t - z * sine,
            y * y * t + cosine,
            y * z * t + x * sine,
            0.0,
        ],
        [
            x * z * t + y * sine,
            y * z * t - x * sine,
            z * z * t + cosine,
            0.0,
        ],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// The matrix of `operations` with their `values` (as many as they take, in order).
pub fn local_matrix(operations: &[Operation], values: &[f64]) -> Matrix {
    let mut matrix = IDENTITY;
    let mut start = 0;
    for operation in operations {
        let end = start + operation.value_count();
        matrix = multiply(&operation.matrix(&values[start..end]), &matrix);
        start = end;
    }
    matrix
}

/// `a · b`.
pub fn multiply(a: &Matrix, b: &Matrix) -> Matrix {
    let mut product = [[0.0; 4]; 4];
    for (row, a_row) in product.iter_mut().zip(a) {
        for (column, entry) in row.iter_mut().enumerate() {
            *entry = (0..4).map(|k| a_row[k] * b[k][column]).sum();
        }
    }
    product
}

/// `point · matrix`, divided by its w when the matrix is projective.
pub fn apply(point: [f64; 3], matrix: &Matrix) -> [f64; 3] {
    let row = [point[0], point[1], point[2], 1.0];
    let image: [f64; 4] =
        std::array::from_fn(|column| (0..4).map(|k| row[k] * matrix[k][column]).sum());
    if image[3] == 1.0 || image[3] == 0.0 {
        [image[0], image[1], image[2]]
    } else {
        [
            image[0] / image[3],
            image[1] / image[3],
            image[2] / image[3],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn a_quarter_turn_about_z_takes_x_to_y() {
        let turn = local_matrix(&[Operation::RotateZ], &[90.0]);
        assert!(close(apply([1.0, 0.0, 0.0], &turn), [0.0, 1.0, 0.0]));
        let about_axis = local_matrix(&[Operation::Rotate], &[0.0, 0.0, 2.0, 90.0]);
        assert!(close(apply([1.0, 0.0, 0.0], &about_axis), [0.0, 1.0, 0.0]));
    }

    #[test]
    fn translate_rotate_scale_scales_first_and_translates_last() {
        let operations = [Operation::Translate, Operation::RotateZ, Operation::Scale];
        let values = [1.0, 2.0, 3.0, 90.0, 2.0, 2.0, 2.0];
        let matrix = local_matrix(&operations, &values);
        assert!(close(apply([1.0, 0.0, 0.0], &matrix), [1.0, 4.0, 3.0]));
    }

    #[test]
    fn a_matrix_operation_is_read_row_by_row_with_its_translation_last() {
        let mut values = [0.0; 16];
        for (i, row) in IDENTITY.iter().enumerate() {
            values[i * 4..i * 4 + 4].copy_from_slice(row);
        }
        values[12..15].copy_from_slice(&[5.0, 6.0, 7.0]);
        let matrix = local_matrix(&[Operation::Matrix], &values);
        assert!(close(apply([1.0, 1.0, 1.0], &matrix), [6.0, 7.0, 8.0]));
    }

    #[test]
    fn a_child_moves_with_its_parent() {
        let child = local_matrix(&[Operation::Translate], &[1.0, 0.0, 0.0]);
        let parent = local_matrix(&[Operation::RotateZ], &[90.0]);
        let world = multiply(&child, &parent);
        assert!(close(apply([0.0, 0.0, 0.0], &world), [0.0, 1.0, 0.0]));
    }
}
