//! Where a prim sits in the world at a time: the product of its own and its ancestors'
//! `xformOp` stacks (UsdGeomXformable), as a 4 × 4 matrix in USD's row-vector convention
//! (a point is a row, `p' = p · M`, translation in the last row).

use openusd::gf::Matrix4d;
use openusd::schemas::geom::{Imageable, Xformable};
use openusd::sdf;
use openusd::usd::{Prim, SchemaBase, SchemaKind, Stage, TimeCode};

/// Any prim, seen as an Xformable: every prim may author an `xformOpOrder`, and one that
/// authors none has the identity (a Scope, a SkelRoot's plain children).
struct AnyXformable(Prim);

impl SchemaBase for AnyXformable {
    const KIND: SchemaKind = SchemaKind::ConcreteTyped;

    fn prim(&self) -> &Prim {
        &self.0
    }
}

impl Imageable for AnyXformable {}
impl Xformable for AnyXformable {}

/// The local-to-world matrix of the prim at `path` at `time`: its own transform, then its
/// parent's, up to the root or to the first prim whose `xformOpOrder` begins with
/// `!resetXformStack!` (which ignores everything above it).
pub fn local_to_world(stage: &Stage, path: &sdf::Path, time: f64) -> anyhow::Result<Matrix4d> {
    let mut matrix = Matrix4d::IDENTITY;
    for at in path.ancestors_below_root() {
        let prim = AnyXformable(stage.prim(at));
        operations(&prim)?;
        // Row vectors: the nearer prim's matrix applies first, so it stands on the left.
        matrix = matrix * prim.local_to_parent_transform(TimeCode::new(time))?;
        if prim.resets_xform_stack()? {
            break;
        }
    }
    Ok(matrix)
}

/// The times at which any transform from the prim at `path` up to the root is sampled:
/// what makes it move, for a stage that authors no time range.
pub fn sample_times(stage: &Stage, path: &sdf::Path) -> anyhow::Result<Vec<f64>> {
    let mut times = Vec::new();
    for at in path.ancestors_below_root() {
        let prim = AnyXformable(stage.prim(at));
        for operation in operations(&prim)? {
            let name = operation.trim_start_matches("!invert!");
            if name.starts_with("xformOp:") {
                times.extend(prim.prim().attribute(name).time_sample_times()?);
            }
        }
    }
    Ok(times)
}

/// The prim's `xformOpOrder`, each entry checked to name an attribute (`xformOp:…`, a
/// namespaced identifier, perhaps after `!invert!`) or be `!resetXformStack!`: openusd 0.6
/// looked an attribute up at an entry cut by a stray `}` and looped without end (found by
/// fuzzing).
fn operations(prim: &AnyXformable) -> anyhow::Result<Vec<String>> {
    let order = prim.xform_op_order()?.unwrap_or_default();
    for operation in &order {
        let name = operation.trim_start_matches("!invert!");
        let named = name.starts_with("xformOp:") && sdf::Path::is_valid_namespace_identifier(name);
        if !named && operation != "!resetXformStack!" {
            anyhow::bail!(
                "{}: xformOpOrder holds {}, which names no transform operation",
                prim.prim().path().as_str(),
                crate::io::excerpt::quoted(operation.as_bytes())
            );
        }
    }
    Ok(order)
}

/// `point` (f64) times `matrix`, as a row vector with a 1 appended.
///
/// ```
/// use deformseg::io::usd::transform::apply;
/// use openusd::gf::Matrix4d;
/// let mut shift = Matrix4d::IDENTITY;
/// shift.0[12] = 2.0;
/// assert_eq!(apply(&shift, [1.0, 1.0, 1.0]), [3.0, 1.0, 1.0]);
/// ```
pub fn apply(matrix: &Matrix4d, point: [f64; 3]) -> [f64; 3] {
    let m = &matrix.0;
    let [x, y, z] = point;
    [
        x * m[0] + y * m[4] + z * m[8] + m[12],
        x * m[1] + y * m[5] + z * m[9] + m[13],
        x * m[2] + y * m[6] + z * m[10] + m[14],
    ]
}
