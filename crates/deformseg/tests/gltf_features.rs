//! glTF evaluation, one hand-made GLB per feature, each checked against positions worked out
//! by hand: node TRS animation through a hierarchy, each interpolation mode, skinning, morph
//! targets, quantised positions (KHR_mesh_quantization); required extensions accepted or
//! refused by name; and the errors of malformed documents, with their locations.

use deformseg::Error;
use deformseg::io::gltf::{self, GltfOptions, GltfSequence};
use deformseg::sequence::FrameSource;
use serde_json::{Value, json};

/// Builds a GLB: accessors of f32 data appended to one binary buffer.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Builder {
    /// An accessor of `values` (f32) as `kind` ("SCALAR", "VEC3", ...); returns its index.
    fn floats(&mut self, values: &[f32], kind: &str, components: usize) -> usize {
        let offset = self.bin.len();
        self.bin.extend(values.iter().flat_map(|v| v.to_le_bytes()));
        self.views
            .push(json!({"buffer": 0, "byteOffset": offset, "byteLength": values.len() * 4}));
        let mut accessor = json!({
            "bufferView": self.views.len() - 1,
            "componentType": 5126,
            "count": values.len() / components,
            "type": kind,
        });
        if kind == "VEC3" {
            let column = |a: usize| values.iter().skip(a).step_by(3).copied();
            let min: Vec<f32> = (0..3)
                .map(|a| column(a).fold(f32::INFINITY, f32::min))
                .collect();
            let max: Vec<f32> = (0..3)
                .map(|a| column(a).fold(f32::NEG_INFINITY, f32::max))
                .collect();
            accessor["min"] = json!(min);
            accessor["max"] = json!(max);
        }
        self.accessors.push(accessor);
        self.accessors.len() - 1
    }

    /// An accessor of u8 integers as `kind`.
    fn bytes(&mut self, values: &[u8], kind: &str, components: usize) -> usize {
        let offset = self.bin.len();
        self.bin.extend_from_slice(values);
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        self.views
            .push(json!({"buffer": 0, "byteOffset": offset, "byteLength": values.len()}));
        self.accessors.push(json!({
            "bufferView": self.views.len() - 1,
            "componentType": 5121,
            "count": values.len() / components,
            "type": kind,
        }));
        self.accessors.len() - 1
    }

    /// A VEC3 accessor of 8- or 16-bit integers (`component_type` 5120–5123), each element
    /// padded to 4 bytes as the specification's alignment rule asks.
    fn integer_vectors(&mut self, values: &[i32], component_type: u32, normalized: bool) -> usize {
        let size: usize = if component_type <= 5121 { 1 } else { 2 };
        let stride = (3 * size).next_multiple_of(4);
        let offset = self.bin.len();
        for element in values.chunks_exact(3) {
            for &v in element {
                let bytes = (v as i16).to_le_bytes();
                self.bin.extend_from_slice(&bytes[..size]);
            }
            self.bin.resize(self.bin.len() + stride - 3 * size, 0);
        }
        self.views.push(json!({"buffer": 0, "byteOffset": offset,
            "byteLength": self.bin.len() - offset, "byteStride": stride}));
        let column = |a: usize| values.iter().skip(a).step_by(3).copied();
        let min: Vec<i32> = (0..3).map(|a| column(a).min().unwrap()).collect();
        let max: Vec<i32> = (0..3).map(|a| column(a).max().unwrap()).collect();
        self.accessors.push(json!({
            "bufferView": self.views.len() - 1,
            "componentType": component_type,
            "normalized": normalized,
            "count": values.len() / 3,
            "type": "VEC3",
            "min": min,
            "max": max,
        }));
        self.accessors.len() - 1
    }

    /// The GLB of `document` (nodes, meshes, ...) with these buffers, views and accessors.
    fn glb(self, mut document: Value) -> Vec<u8> {
        document["asset"] = json!({"version": "2.0"});
        document["buffers"] = json!([{"byteLength": self.bin.len()}]);
        document["bufferViews"] = Value::Array(self.views);
        document["accessors"] = Value::Array(self.accessors);
        glb_bytes(&document, &self.bin)
    }
}

fn glb_bytes(document: &Value, bin: &[u8]) -> Vec<u8> {
    let mut text = serde_json::to_vec(document).unwrap();
    while text.len() % 4 != 0 {
        text.push(b' ');
    }
    let total = 12 + 8 + text.len() + 8 + bin.len();
    let mut out = Vec::new();
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(text.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&text);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(bin);
    out
}

/// The triangle (0,0,0), (1,0,0), (0,1,0).
const TRIANGLE: [f32; 9] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];

/// Frames at t = 0, 0.5, 1 s.
fn at_two_fps(bytes: &[u8]) -> GltfSequence {
    let options = GltfOptions {
        fps: 2.0,
        animation: None,
        ..GltfOptions::default()
    };
    gltf::read(bytes, &options).unwrap()
}

fn assert_close(found: &[[f64; 3]], expected: &[[f64; 3]]) {
    assert_eq!(found.len(), expected.len());
    for (f, e) in found.iter().zip(expected) {
        for a in 0..3 {
            assert!(
                (f[a] - e[a]).abs() < 1e-6,
                "found {found:?}, expected {expected:?}"
            );
        }
    }
}

/// A triangle on node 1, child of node 0, whose channel (`path`, `values`, `interpolation`)
/// is on node `target`, keys at 0 and 1 s (three for cubic splines per key).
fn animated_triangle(
    target: usize,
    path: &str,
    kind: &str,
    components: usize,
    values: &[f32],
    interpolation: &str,
) -> Vec<u8> {
    let mut b = Builder::default();
    let positions = b.floats(&TRIANGLE, "VEC3", 3);
    let times = b.floats(&[0.0, 1.0], "SCALAR", 1);
    let output = b.floats(values, kind, components);
    b.glb(json!({
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [
            {"children": [1], "translation": [0.0, 0.0, 5.0]},
            {"mesh": 0, "scale": [2.0, 2.0, 2.0]}
        ],
        "meshes": [{"primitives": [{"attributes": {"POSITION": positions}}]}],
        "animations": [{
            "name": "move",
            "samplers": [{"input": times, "output": output, "interpolation": interpolation}],
            "channels": [{"sampler": 0, "target": {"node": target, "path": path}}]
        }]
    }))
}

#[test]
fn linear_translation_of_a_parent_moves_the_child_through_the_hierarchy() {
    let bytes = animated_triangle(
        0,
        "translation",
        "VEC3",
        3,
        &[0.0, 0.0, 0.0, 4.0, 0.0, 0.0],
        "LINEAR",
    );
    let sequence = at_two_fps(&bytes);
    assert_eq!(sequence.frame_count(), 3);
    // World = T(parent) · S(child = 2): vertex v ↦ 2v + parent translation.
    assert_close(
        &sequence.frame(0).unwrap(),
        &[[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]],
    );
    assert_close(
        &sequence.frame(1).unwrap(),
        &[[2.0, 0.0, 0.0], [4.0, 0.0, 0.0], [2.0, 2.0, 0.0]],
    );
    assert_close(
        &sequence.frame(2).unwrap(),
        &[[4.0, 0.0, 0.0], [6.0, 0.0, 0.0], [4.0, 2.0, 0.0]],
    );
    assert_eq!(sequence.clips()[0].name, "move");
    assert_eq!(
        (sequence.clips()[0].first, sequence.clips()[0].last),
        (0, 2)
    );
}

#[test]
fn linear_rotation_is_spherical() {
    // 0° to 90° about z on the child (scale 2, under the parent's z = 5).
    let half = std::f32::consts::FRAC_1_SQRT_2;
    let bytes = animated_triangle(
        1,
        "rotation",
        "VEC4",
        4,
        &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, half, half],
        "LINEAR",
    );
    let sequence = at_two_fps(&bytes);
    // Halfway: 45°. (1, 0, 0) · 2 ↦ (√2, √2, 0); (0, 1, 0) · 2 ↦ (−√2, √2, 0); then z + 5.
    let r = std::f64::consts::SQRT_2;
    assert_close(
        &sequence.frame(1).unwrap(),
        &[[0.0, 0.0, 5.0], [r, r, 5.0], [-r, r, 5.0]],
    );
    assert_close(
        &sequence.frame(2).unwrap(),
        &[[0.0, 0.0, 5.0], [0.0, 2.0, 5.0], [-2.0, 0.0, 5.0]],
    );
}

#[test]
fn step_scale_holds_until_the_next_key() {
    let bytes = animated_triangle(
        1,
        "scale",
        "VEC3",
        3,
        &[1.0, 1.0, 1.0, 3.0, 3.0, 3.0],
        "STEP",
    );
    let sequence = at_two_fps(&bytes);
    assert_close(
        &sequence.frame(1).unwrap(),
        &[[0.0, 0.0, 5.0], [1.0, 0.0, 5.0], [0.0, 1.0, 5.0]],
    );
    assert_close(
        &sequence.frame(2).unwrap(),
        &[[0.0, 0.0, 5.0], [3.0, 0.0, 5.0], [0.0, 3.0, 5.0]],
    );
}

#[test]
fn cubic_spline_translation_follows_the_hermite_curve() {
    // Key 0: value (0,0,0), out-tangent (2,0,0); key 1: in-tangent (−1,0,0), value (1,0,0).
    // At s = 0.5, interval 1: x = 0.5·0 + 0.125·2 + 0.5·1 + (−0.125)·(−1) = 0.875.
    let values = [
        9.0, 9.0, 9.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, // key 0: in, value, out
        -1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 7.0, 7.0, 7.0, // key 1: in, value, out
    ];
    let bytes = animated_triangle(0, "translation", "VEC3", 3, &values, "CUBICSPLINE");
    let sequence = at_two_fps(&bytes);
    assert_close(
        &sequence.frame(1).unwrap(),
        &[[0.875, 0.0, 0.0], [2.875, 0.0, 0.0], [0.875, 2.0, 0.0]],
    );
    assert_close(
        &sequence.frame(2).unwrap(),
        &[[1.0, 0.0, 0.0], [3.0, 0.0, 0.0], [1.0, 2.0, 0.0]],
    );
}

#[test]
fn skinning_blends_joint_transforms_by_weight() {
    // Vertex 0 on joint 0, vertex 1 on joint 1, vertex 2 half and half.
    let bytes = skinned_triangle(&[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.5, 0.5, 0.0, 0.0]);
    let sequence = at_two_fps(&bytes);
    assert!(sequence.notices().is_empty(), "{:?}", sequence.notices());
    // At rest the skin reproduces the mesh (the mesh node's own translation is ignored).
    assert_close(
        &sequence.frame(0).unwrap(),
        &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
    );
    // At 1 s joint 1 moved by (0, 4, 0): vertex 1 moves by all of it, vertex 2 by half.
    assert_close(
        &sequence.frame(2).unwrap(),
        &[[0.0, 0.0, 0.0], [1.0, 4.0, 0.0], [0.0, 3.0, 0.0]],
    );
}

/// Regression: weights summing to 0.98 (a Mixamo Soldier's) were used as they are, leaving
/// vertices short of where players draw them. They are normalised, with a notice; a vertex
/// with no positive weight is an error naming it and its accessor.
#[test]
fn skin_weights_not_summing_to_one_are_normalised_and_zero_weights_refused() {
    // Vertex 1 at 0.5 on joint 1, vertex 2 at 0.25 + 0.25: the same pose as 1 and 0.5 + 0.5.
    let bytes = skinned_triangle(&[1.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.25, 0.25, 0.0, 0.0]);
    let sequence = at_two_fps(&bytes);
    assert_close(
        &sequence.frame(2).unwrap(),
        &[[0.0, 0.0, 0.0], [1.0, 4.0, 0.0], [0.0, 3.0, 0.0]],
    );
    assert_eq!(sequence.notices().len(), 1, "{:?}", sequence.notices());
    assert!(sequence.notices()[0].starts_with("2 skinned vertices"));
    let bytes = skinned_triangle(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.5, 0.0, 0.0]);
    let (location, message) = gltf_error(&bytes);
    assert_eq!(location, "mesh 0 primitive 0");
    assert!(
        message.contains("vertex 1") && message.contains("WEIGHTS accessor 2"),
        "{message}"
    );
}

/// A triangle on a two-joint skin with these WEIGHTS_0 (4 per vertex), joint 1 moving by
/// (0, 4, 0) over 1 s.
fn skinned_triangle(weight_values: &[f32]) -> Vec<u8> {
    let mut b = Builder::default();
    let positions = b.floats(&TRIANGLE, "VEC3", 3);
    let joints = b.bytes(&[0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0], "VEC4", 4);
    let weights = b.floats(weight_values, "VEC4", 4);
    // Joint 1 rests at x = 1; its inverse bind matrix undoes that.
    let inverse_bind = b.floats(
        &[
            1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, //
            1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 1.0,
        ],
        "MAT4",
        16,
    );
    let times = b.floats(&[0.0, 1.0], "SCALAR", 1);
    let moves = b.floats(&[1.0, 0.0, 0.0, 1.0, 4.0, 0.0], "VEC3", 3);
    b.glb(json!({
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [
            {"mesh": 0, "skin": 0, "translation": [100.0, 0.0, 0.0]},
            {"children": [2]},
            {"translation": [1.0, 0.0, 0.0]}
        ],
        "skins": [{"joints": [1, 2], "inverseBindMatrices": inverse_bind}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": positions, "JOINTS_0": joints, "WEIGHTS_0": weights}}]}],
        "animations": [{
            "samplers": [{"input": times, "output": moves}],
            "channels": [{"sampler": 0, "target": {"node": 2, "path": "translation"}}]
        }]
    }))
}

#[test]
fn morph_weights_add_weighted_target_displacements() {
    let mut b = Builder::default();
    let positions = b.floats(&TRIANGLE, "VEC3", 3);
    let lift = b.floats(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0], "VEC3", 3);
    let widen = b.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0], "VEC3", 3);
    let times = b.floats(&[0.0, 1.0], "SCALAR", 1);
    // Two targets: weights (0, 1) at 0 s, (1, 0) at 1 s.
    let weights = b.floats(&[0.0, 1.0, 1.0, 0.0], "SCALAR", 1);
    let bytes = b.glb(json!({
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": positions}, "targets": [{"POSITION": lift}, {"POSITION": widen}]}], "weights": [0.0, 0.0]}],
        "animations": [{
            "samplers": [{"input": times, "output": weights}],
            "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}]
        }]
    }));
    let sequence = at_two_fps(&bytes);
    assert_close(
        &sequence.frame(0).unwrap(),
        &[[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
    );
    assert_close(
        &sequence.frame(1).unwrap(),
        &[[0.0, 0.0, 0.5], [1.5, 0.0, 0.5], [0.0, 1.0, 0.5]],
    );
    assert_close(
        &sequence.frame(2).unwrap(),
        &[[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1.0]],
    );
}

#[test]
fn two_animations_are_sampled_one_after_another_as_clips() {
    let mut b = Builder::default();
    let positions = b.floats(&TRIANGLE, "VEC3", 3);
    let short = b.floats(&[0.0, 1.0], "SCALAR", 1);
    let long = b.floats(&[0.0, 2.0], "SCALAR", 1);
    let moves = b.floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0], "VEC3", 3);
    let channel = |sampler_input| {
        json!({
            "samplers": [{"input": sampler_input, "output": moves}],
            "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}]
        })
    };
    let mut first = channel(short);
    first["name"] = json!("first");
    let bytes = b.glb(json!({
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": positions}}]}],
        "animations": [first, channel(long)]
    }));
    let sequence = at_two_fps(&bytes);
    let clips: Vec<_> = sequence
        .clips()
        .iter()
        .map(|c| (c.name.as_str(), c.first, c.last))
        .collect();
    assert_eq!(clips, vec![("first", 0, 2), ("animation 1", 3, 7)]);
    let only = gltf::read(
        bytes.as_slice(),
        &GltfOptions {
            fps: 2.0,
            animation: Some("animation 1".into()),
            ..GltfOptions::default()
        },
    )
    .unwrap();
    assert_eq!(only.frame_count(), 5);
}

/// Regression: a frame rate given in the wrong unit (1e-9 for 1e9) sampled each animation
/// once and said only that the input has one frame; each animation that lasts yet is
/// sampled once is now named, with its length and the frame rate.
#[test]
fn an_animation_sampled_once_at_a_low_frame_rate_is_named_with_a_notice() {
    let bytes = animated_triangle(
        0,
        "translation",
        "VEC3",
        3,
        &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        "LINEAR",
    );
    let slow = GltfOptions {
        fps: 1e-9,
        ..GltfOptions::default()
    };
    let sequence = gltf::read(bytes.as_slice(), &slow).unwrap();
    assert_eq!(sequence.frame_count(), 1);
    assert_eq!(
        sequence.notices(),
        [
            "at 1e-9 frames per second, animation \"move\" (1.000 s) is sampled once, at its \
          start: a higher frame rate samples its motion"
        ]
    );
    assert!(at_two_fps(&bytes).notices().is_empty());
}

#[test]
fn a_document_without_animation_is_one_frame_with_a_notice() {
    let mut b = Builder::default();
    let positions = b.floats(&TRIANGLE, "VEC3", 3);
    let bytes = b.glb(json!({
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "translation": [0.0, 0.0, 1.0]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": positions}}]}]
    }));
    let sequence = at_two_fps(&bytes);
    assert_eq!(sequence.frame_count(), 1);
    assert!(sequence.notices()[0].contains("no animation"));
    assert_close(
        &sequence.frame(0).unwrap(),
        &[[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1.0]],
    );
}

#[test]
fn gltf_json_with_a_data_uri_buffer_reads_like_glb() {
    use base64::Engine as _;
    let mut b = Builder::default();
    let positions = b.floats(&TRIANGLE, "VEC3", 3);
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(&b.bin)
    );
    let document = json!({
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": b.bin.len(), "uri": uri}],
        "bufferViews": b.views,
        "accessors": b.accessors,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": positions}}]}]
    });
    let text = serde_json::to_vec(&document).unwrap();
    let sequence = gltf::read(text.as_slice(), &GltfOptions::default()).unwrap();
    assert_close(
        &sequence.frame(0).unwrap(),
        &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
    );
    assert_eq!(sequence.topology().triangles, vec![[0, 1, 2]]);
}

fn gltf_error(bytes: &[u8]) -> (String, String) {
    match gltf::read(bytes, &GltfOptions::default()) {
        Err(Error::Gltf {
            location, message, ..
        }) => (location, message),
        Err(other) => panic!("expected a glTF error, got {other}"),
        Ok(_) => panic!("expected an error"),
    }
}

#[test]
fn an_animation_targeting_a_missing_node_names_the_channel() {
    let bytes = animated_triangle(7, "translation", "VEC3", 3, &[0.0; 6], "LINEAR");
    let (location, _) = gltf_error(&bytes);
    assert!(
        location.contains("animations[0].channels[0].target.node"),
        "{location}"
    );
}

#[test]
fn an_accessor_of_the_wrong_type_names_the_accessor() {
    // A translation channel whose output accessor (2) is VEC4.
    let bytes = animated_triangle(0, "translation", "VEC4", 4, &[0.0; 8], "LINEAR");
    let (location, message) = gltf_error(&bytes);
    assert_eq!(location, "accessor 2");
    assert!(
        message.contains("animation output") && message.contains("Vec4"),
        "{message}"
    );
}

#[test]
fn an_accessor_past_its_buffer_view_names_the_accessor() {
    let mut b = Builder::default();
    let positions = b.floats(&TRIANGLE, "VEC3", 3);
    b.accessors[positions]["count"] = json!(4);
    let bytes = b.glb(json!({
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": positions}}]}]
    }));
    let (location, message) = gltf_error(&bytes);
    assert_eq!(location, "accessor 0");
    assert!(message.contains("do not fit"), "{message}");
}

#[test]
fn a_node_cycle_is_an_error_not_a_hang() {
    let mut b = Builder::default();
    let positions = b.floats(&TRIANGLE, "VEC3", 3);
    let bytes = b.glb(json!({
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "children": [1]}, {"children": [2]}, {"children": [1]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": positions}}]}]
    }));
    let (location, message) = gltf_error(&bytes);
    assert!(location.starts_with("node "), "{location}");
    assert!(
        message.contains("forest") || message.contains("cycle"),
        "{message}"
    );
}

#[test]
fn a_truncated_glb_is_an_error() {
    let bytes = animated_triangle(0, "translation", "VEC3", 3, &[0.0; 6], "LINEAR");
    for length in [0, 11, 20, bytes.len() / 2, bytes.len() - 1] {
        assert!(
            gltf::read(&bytes[..length], &GltfOptions::default()).is_err(),
            "length {length}"
        );
    }
    // Regression: a truncated GLB said only "could not completely read the object"; now the
    // byte where it falls short and what the header declared.
    for length in [11, 20, bytes.len() / 2, bytes.len() - 1] {
        match gltf::read(&bytes[..length], &GltfOptions::default()) {
            Err(Error::Binary {
                offset, message, ..
            }) => {
                assert!(message.contains("truncated"), "{length}: {message}");
                assert!(offset <= length as u64, "{length}: byte {offset}");
            }
            Err(other) => panic!("length {length}: {other}"),
            Ok(_) => panic!("length {length}: read"),
        }
    }
}

#[test]
fn a_pose_that_overflows_is_an_error_not_a_frame_of_infinities() {
    // Found by fuzzing: finite values whose product overflows gave frames of infinities and
    // NaNs. Here ten nested scales of 3e38 pass f64's range (and 0 · ∞ is NaN at vertex 0).
    let mut b = Builder::default();
    let positions = b.floats(&TRIANGLE, "VEC3", 3);
    let big = [3e38f32, 3e38, 3e38];
    let times = b.floats(&[0.0, 1.0], "SCALAR", 1);
    let scales = b.floats(&[big, big].concat(), "VEC3", 3);
    let nodes: Vec<serde_json::Value> = (0..10)
        .map(|k| {
            if k < 9 {
                json!({"children": [k + 1], "scale": big})
            } else {
                json!({"mesh": 0, "scale": big})
            }
        })
        .collect();
    let bytes = b.glb(json!({
        "scenes": [{"nodes": [0]}],
        "nodes": nodes,
        "meshes": [{"primitives": [{"attributes": {"POSITION": positions}}]}],
        "animations": [{
            "samplers": [{"input": times, "output": scales}],
            "channels": [{"sampler": 0, "target": {"node": 9, "path": "scale"}}]
        }]
    }));
    let sequence = at_two_fps(&bytes);
    match sequence.frame(0) {
        Err(Error::Gltf {
            location, message, ..
        }) => {
            assert_eq!(location, "animation 0 at 0 s");
            assert!(message.contains("vertex 0 is not finite"), "{message}");
        }
        other => panic!("expected a glTF error, got {other:?}"),
    }
}

#[test]
fn a_primitive_naming_a_missing_accessor_is_an_error_not_a_panic() {
    // Found by fuzzing: the gltf crate's own validation indexed the POSITION accessor
    // unchecked and panicked.
    let mut b = Builder::default();
    b.floats(&TRIANGLE, "VEC3", 3);
    let bytes = b.glb(json!({
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 9}}]}]
    }));
    let (location, message) = gltf_error(&bytes);
    assert_eq!(location, "meshes[0].primitives[0]");
    assert!(message.contains("accessor 9"), "{message}");
}

#[test]
fn an_unknown_animation_path_is_an_error_not_a_panic() {
    // Found by fuzzing: the gltf crate unwraps the target path, which its validation lets
    // through when it is not one of the four.
    let bytes = animated_triangle(0, "pointer", "VEC3", 3, &[0.0; 6], "LINEAR");
    let (location, message) = gltf_error(&bytes);
    assert_eq!(
        location, "animations[0].channels[0].target.path",
        "{message}"
    );
}

#[test]
fn gltf_json_with_an_external_buffer_reads_it_from_beside_the_file() {
    let mut b = Builder::default();
    let positions = b.floats(&TRIANGLE, "VEC3", 3);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("mesh data.bin"), &b.bin).unwrap();
    let document = json!({
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": b.bin.len(), "uri": "mesh%20data.bin"}],
        "bufferViews": b.views,
        "accessors": b.accessors,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "translation": [0.0, 2.0, 0.0]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": positions}}]}]
    });
    let path = dir.path().join("scene.gltf");
    std::fs::write(&path, serde_json::to_vec(&document).unwrap()).unwrap();
    let sequence = gltf::open(&path, &GltfOptions::default()).unwrap();
    assert_close(
        &sequence.frame(0).unwrap(),
        &[[0.0, 2.0, 0.0], [1.0, 2.0, 0.0], [0.0, 3.0, 0.0]],
    );
    // From a reader there is no folder to look in: the error says so.
    let bytes = std::fs::read(&path).unwrap();
    let (location, message) = gltf_error(&bytes);
    assert_eq!(location, "buffer 0");
    assert!(message.contains("external file"), "{message}");
}

/// Regression: a buffer URI naming `/dev/zero`, a FIFO or `../../dev/zero` hung the reader
/// forever. Only regular files inside the document's folder are read, and only the bytes the
/// document declares; `buffers_outside_folder` lets a trusted file reach further.
#[test]
fn external_buffers_are_read_only_from_regular_files_in_the_documents_folder() {
    let mut b = Builder::default();
    let positions = b.floats(&TRIANGLE, "VEC3", 3);
    let dir = tempfile::tempdir().unwrap();
    let inner = dir.path().join("model");
    std::fs::create_dir(&inner).unwrap();
    // The file holds more than declared: only the declared bytes are read.
    let mut padded = b.bin.clone();
    padded.extend(std::iter::repeat_n(7u8, 1000));
    std::fs::write(dir.path().join("outside.bin"), &padded).unwrap();
    std::fs::write(inner.join("inside.bin"), &padded).unwrap();
    let fifo = inner.join("pipe.bin");
    let name = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path and mode.
    assert_eq!(unsafe { libc::mkfifo(name.as_ptr(), 0o600) }, 0);
    let open = |uri: &str, outside: bool| {
        let document = json!({
            "asset": {"version": "2.0"},
            "buffers": [{"byteLength": b.bin.len(), "uri": uri}],
            "bufferViews": b.views,
            "accessors": b.accessors,
            "scenes": [{"nodes": [0]}],
            "nodes": [{"mesh": 0}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": positions}}]}]
        });
        let path = inner.join("scene.gltf");
        std::fs::write(&path, serde_json::to_vec(&document).unwrap()).unwrap();
        let options = GltfOptions {
            buffers_outside_folder: outside,
            ..GltfOptions::default()
        };
        gltf::open(&path, &options)
    };
    assert!(open("inside.bin", false).is_ok());
    for (uri, expected) in [
        ("/dev/zero", "outside the document's folder"),
        (
            "../../../../../../dev/zero",
            "outside the document's folder",
        ),
        ("../outside.bin", "outside the document's folder"),
        ("pipe.bin", "not a regular file"),
        ("http://example.invalid/a.bin", "only data: URIs"),
    ] {
        let error = open(uri, false).err().expect(uri).to_string();
        assert!(error.contains(expected), "{uri}: {error}");
        assert!(error.contains("buffer 0"), "{uri}: {error}");
    }
    // Allowed outside: a regular file is read, a device still is not.
    assert!(open("../outside.bin", true).is_ok());
    let error = open("/dev/zero", true).err().expect("a device").to_string();
    assert!(error.contains("not a regular file"), "{error}");
}

/// Two quantised triangles: SHORT positions scaled by their node (0.001), and normalised
/// UNSIGNED_BYTE positions with a normalised BYTE morph target, animated from weight 0 to 1.
fn quantised_triangles(extensions: Value) -> Vec<u8> {
    let mut b = Builder::default();
    let shorts = b.integer_vectors(&[0, 0, 0, 1000, 0, 0, 0, -1000, 0], 5122, false);
    let unsigned = b.integer_vectors(&[0, 0, 0, 255, 0, 0, 0, 255, 0], 5121, true);
    // -128 normalises to max(-128 / 127, -1) = -1; 127 to 1.
    let lift = b.integer_vectors(&[0, 0, 127, 0, 0, 127, 0, 0, -128], 5120, true);
    let times = b.floats(&[0.0, 1.0], "SCALAR", 1);
    let weights = b.floats(&[0.0, 1.0], "SCALAR", 1);
    let mut document = json!({
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [
            {"mesh": 0, "scale": [0.001, 0.001, 0.001]},
            {"mesh": 1, "translation": [0.0, 0.0, 5.0]}
        ],
        "meshes": [
            {"primitives": [{"attributes": {"POSITION": shorts}}]},
            {"primitives": [{"attributes": {"POSITION": unsigned}, "targets": [{"POSITION": lift}]}],
             "weights": [0.0]}
        ],
        "animations": [{
            "samplers": [{"input": times, "output": weights}],
            "channels": [{"sampler": 0, "target": {"node": 1, "path": "weights"}}]
        }]
    });
    for (key, value) in extensions.as_object().unwrap() {
        document[key] = value.clone();
    }
    b.glb(document)
}

#[test]
fn quantised_positions_and_displacements_are_dequantised() {
    let quantised = json!({
        "extensionsUsed": ["KHR_mesh_quantization"],
        "extensionsRequired": ["KHR_mesh_quantization"]
    });
    let sequence = at_two_fps(&quantised_triangles(quantised));
    let expected = |lift: f64| {
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 5.0 + lift],
            [1.0, 0.0, 5.0 + lift],
            [0.0, 1.0, 5.0 - lift],
        ]
    };
    assert_close(&sequence.frame(0).unwrap(), &expected(0.0));
    assert_close(&sequence.frame(1).unwrap(), &expected(0.5));
    assert_close(&sequence.frame(2).unwrap(), &expected(1.0));
}

#[test]
fn integer_positions_without_the_quantization_extension_are_refused() {
    let (location, message) = gltf_error(&quantised_triangles(json!({})));
    assert_eq!(location, "accessor 0");
    assert!(
        message.contains("POSITION") && message.contains("of float; it is Vec3 of I16"),
        "{message}"
    );
}

#[test]
fn a_required_compression_extension_is_refused_by_name() {
    let required = json!({
        "extensionsUsed": ["KHR_mesh_quantization", "KHR_draco_mesh_compression"],
        "extensionsRequired": ["KHR_mesh_quantization", "KHR_draco_mesh_compression"]
    });
    match gltf::read(&quantised_triangles(required)[..], &GltfOptions::default()) {
        Err(Error::Unsupported { message, .. }) => assert!(
            message.contains("extensionsRequired[1] is \"KHR_draco_mesh_compression\"")
                && message.contains("without mesh compression"),
            "{message}"
        ),
        Err(other) => panic!("expected an unsupported extension, got {other}"),
        Ok(_) => panic!("a Draco file must not read as positions"),
    }
}

#[test]
fn required_appearance_extensions_do_not_stop_reading() {
    let required = json!({
        "extensionsUsed": ["KHR_mesh_quantization", "KHR_materials_unlit", "KHR_texture_transform"],
        "extensionsRequired": ["KHR_materials_unlit", "KHR_mesh_quantization", "KHR_texture_transform"]
    });
    let sequence = at_two_fps(&quantised_triangles(required));
    assert_eq!(sequence.frame_count(), 3);
}

/// A rig moving along x over 1 s with three mesh nodes: `/Rig/Body` (a mesh of two triangle
/// primitives), `/Rig/Prop` (one) and an unnamed root node (one).
fn rig_with_props() -> Vec<u8> {
    let mut b = Builder::default();
    let positions = b.floats(&TRIANGLE, "VEC3", 3);
    let times = b.floats(&[0.0, 1.0], "SCALAR", 1);
    let output = b.floats(&[0.0, 0.0, 0.0, 4.0, 0.0, 0.0], "VEC3", 3);
    let triangle = json!({"attributes": {"POSITION": positions}});
    b.glb(json!({
        "scene": 0,
        "scenes": [{"nodes": [0, 3]}],
        "nodes": [
            {"name": "Rig", "children": [1, 2]},
            {"name": "Body", "mesh": 0},
            {"name": "Prop", "mesh": 1, "translation": [0.0, 0.0, 3.0]},
            {"mesh": 1, "translation": [0.0, 9.0, 0.0]}
        ],
        "meshes": [{"primitives": [triangle, triangle]}, {"primitives": [triangle]}],
        "animations": [{
            "samplers": [{"input": times, "output": output}],
            "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}]
        }]
    }))
}

fn selecting(objects: &[&str]) -> GltfOptions {
    GltfOptions {
        fps: 2.0,
        objects: objects.iter().map(|s| s.to_string()).collect(),
        ..GltfOptions::default()
    }
}

#[test]
fn object_reads_the_nodes_it_names_as_their_rows_of_the_whole_scene() {
    let bytes = rig_with_props();
    let whole = gltf::read(bytes.as_slice(), &selecting(&[])).unwrap();
    let meshes = whole.scene().meshes();
    let names: Vec<&str> = meshes.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "/Rig/Body primitive 0",
            "/Rig/Body primitive 1",
            "/Rig/Prop",
            "/node 3"
        ]
    );
    assert_eq!(
        meshes
            .iter()
            .map(|m| (m.first_vertex, m.vertices, m.first_triangle, m.triangles))
            .collect::<Vec<_>>(),
        [(0, 3, 0, 1), (3, 3, 1, 1), (6, 3, 2, 1), (9, 3, 3, 1)]
    );
    // Each selection: the rows and triangles of the whole scene it names.
    for (objects, rows) in [
        (&["Body"][..], 0..6),
        (&["/Rig"][..], 0..9),
        (&["node 3", "Prop"][..], 6..12),
    ] {
        let part = gltf::read(bytes.as_slice(), &selecting(objects)).unwrap();
        assert_eq!(part.frame_count(), 3, "{objects:?}");
        for frame in 0..3 {
            let (ours, theirs) = (part.frame(frame).unwrap(), whole.frame(frame).unwrap());
            assert_eq!(ours[..], theirs[rows.clone()], "{objects:?} frame {frame}");
        }
        let first = rows.start as u32;
        let expected: Vec<[u32; 3]> = whole.topology().triangles[rows.start / 3..rows.end / 3]
            .iter()
            .map(|t| t.map(|v| v - first))
            .collect();
        assert_eq!(part.topology().triangles, expected, "{objects:?}");
    }
    // The rig's motion reaches the body read alone.
    let body = gltf::read(bytes.as_slice(), &selecting(&["Body"])).unwrap();
    assert_close(
        &body.frame(2).unwrap()[..3],
        &[[4.0, 0.0, 0.0], [5.0, 0.0, 0.0], [4.0, 1.0, 0.0]],
    );
}

#[test]
fn an_object_naming_no_mesh_node_is_refused_with_the_meshes_there_are() {
    let bytes = rig_with_props();
    for object in ["Rigs", "/Ri", "Bod"] {
        match gltf::read(bytes.as_slice(), &selecting(&["Body", object])) {
            Err(Error::Gltf { message, .. }) => {
                assert!(message.contains(&format!("`{object}`")), "{message}");
                assert!(
                    message.contains("/Rig/Prop") && message.contains("/node 3"),
                    "{message}"
                );
            }
            other => panic!("expected {object} refused, got {:?}", other.map(|_| ())),
        }
    }
}
