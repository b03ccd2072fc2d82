//! A sequence written as a USD stage, for `deformseg convert OUT.usda`: what Blender,
//! Houdini and USD viewers open as an animated mesh.
//!
//! The stage holds one Xform `/Sequence` and under it one Mesh `/Sequence/Mesh`: its
//! triangles as `faceVertexCounts` (3 each) and `faceVertexIndices`, its points
//! (`point3f[]`, float32, as USD tools expect) sampled at every frame, frame k at time code
//! k; `startTimeCode` 0, `endTimeCode` M − 1, `timeCodesPerSecond` the frame rate,
//! `metersPerUnit` 1 and `upAxis` Y (the input's units and axis are not known; a Z-up input
//! opens turned, as a Z-up OBJ does in a Y-up tool). Written
//! by openusd's text writer from its layer data, which holds every frame: M × V × 12 bytes,
//! checked against the memory budget before it is built.
//!
//! Text only: openusd 0.6's binary writer emits crate version 0.12.0, and Blender 5.0.1
//! imports such a `.usdc` as an empty stage, without a word (session 42); its `.usda` it
//! imports as written.

use std::io::Write;

use openusd::gf::Vec3f;
use openusd::sdf::{self, ChildrenKey, FieldKey, SpecType, Specifier, Value};

use crate::error::{Error, Result};
use crate::sequence::FrameSource;

/// Writes `source`'s frames to `out` as a `.usda` stage of one mesh at `frame_rate` frames
/// a second.
pub fn write(mut out: impl Write, source: &dyn FrameSource, frame_rate: f64) -> Result<()> {
    check_memory(source)?;
    let data = stage_data(source, frame_rate)?;
    openusd::usda::TextWriter::write(&data, &mut out).map_err(|error| Error::Usd {
        path: "<output>".into(),
        location: "the stage".to_owned(),
        message: format!("cannot be written: {error:#}"),
    })
}

/// Refuses a sequence whose frames, held as float32 to be written, would pass the budget.
fn check_memory(source: &dyn FrameSource) -> Result<()> {
    let (frames, vertices) = (source.frame_count(), source.topology().vertex_count);
    crate::params::check_within(
        crate::params::default_memory_budget(),
        format!("a USD stage of {frames} frames × {vertices} vertices, built whole"),
        (frames as u128) * (vertices as u128) * 12,
        "convert to .pc2, .mdd or .npz, which are written a frame at a time",
    )
}

/// The layer: the root's metadata, the Xform, the Mesh and its three attributes.
fn stage_data(source: &dyn FrameSource, frame_rate: f64) -> Result<sdf::Data> {
    let path = |text: &str| sdf::path(text).expect("a valid prim path");
    let mut data = sdf::Data::new();
    let root = data.create_spec(sdf::Path::abs_root(), SpecType::PseudoRoot);
    root.add(ChildrenKey::PrimChildren, tokens(&["Sequence"]));
    root.add(FieldKey::DefaultPrim, Value::Token("Sequence".into()));
    root.add(FieldKey::StartTimeCode, Value::Double(0.0));
    let last = source.frame_count().saturating_sub(1);
    root.add(FieldKey::EndTimeCode, Value::Double(last as f64));
    root.add(FieldKey::TimeCodesPerSecond, Value::Double(frame_rate));
    // Unauthored, USD takes centimetres; deformseg's inputs are mostly in metres (glTF's,
    // Blender's), and Y up (glTF's, OBJ's, Alembic's): a USD stage's own axis is not kept.
    root.add("metersPerUnit", Value::Double(1.0));
    root.add("upAxis", Value::Token("Y".into()));
    root.add(
        FieldKey::Documentation,
        Value::String("Written by deformseg".into()),
    );
    let group = data.create_spec(path("/Sequence"), SpecType::Prim);
    group.add(FieldKey::Specifier, Value::Specifier(Specifier::Def));
    group.add(FieldKey::TypeName, Value::Token("Xform".into()));
    group.add(ChildrenKey::PrimChildren, tokens(&["Mesh"]));
    let mesh = path("/Sequence/Mesh");
    let spec = data.create_spec(mesh.clone(), SpecType::Prim);
    spec.add(FieldKey::Specifier, Value::Specifier(Specifier::Def));
    spec.add(FieldKey::TypeName, Value::Token("Mesh".into()));
    let names = ["faceVertexCounts", "faceVertexIndices", "points"];
    spec.add(ChildrenKey::PropertyChildren, tokens(&names));
    let triangles = &source.topology().triangles;
    let counts = Value::IntVec(vec![3; triangles.len()]);
    let corners = Value::IntVec(triangles.iter().flatten().map(|&i| i as i32).collect());
    attribute(
        &mut data,
        &mesh,
        "faceVertexCounts",
        "int[]",
        FieldKey::Default,
        counts,
    );
    attribute(
        &mut data,
        &mesh,
        "faceVertexIndices",
        "int[]",
        FieldKey::Default,
        corners,
    );
    let mut samples = Vec::with_capacity(source.frame_count());
    for index in 0..source.frame_count() {
        let frame = source.frame(index).map_err(|e| e.in_frame(index))?;
        let points = frame
            .iter()
            .map(|p| Vec3f {
                x: p[0] as f32,
                y: p[1] as f32,
                z: p[2] as f32,
            })
            .collect();
        samples.push((index as f64, Value::Vec3fVec(points)));
    }
    let samples = Value::TimeSamples(samples);
    attribute(
        &mut data,
        &mesh,
        "points",
        "point3f[]",
        FieldKey::TimeSamples,
        samples,
    );
    Ok(data)
}

/// A token array.
fn tokens(names: &[&str]) -> Value {
    Value::TokenVec(names.iter().map(|&n| n.into()).collect())
}

/// Adds the attribute `name` of type `type_name` to the prim at `prim`, its `field` (its
/// default or its time samples) holding `value`.
fn attribute(
    data: &mut sdf::Data,
    prim: &sdf::Path,
    name: &str,
    type_name: &str,
    field: FieldKey,
    value: Value,
) {
    let path = prim.append_property(name).expect("a valid property name");
    let spec = data.create_spec(path, SpecType::Attribute);
    spec.add(FieldKey::TypeName, Value::Token(type_name.into()));
    spec.add(field, value);
}
