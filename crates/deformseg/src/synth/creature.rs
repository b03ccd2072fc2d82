//! A procedural deforming mesh with known truth: a four-legged creature of tubes skinned to
//! bone chains by linear blend skinning, performing a script of distinct actions.
//!
//! The creature has a torso, a neck, a tail and four legs, each a chain of bones wrapped in a
//! tube of rings (`sides` vertices a ring, `rings_per_bone` rings a bone). Each chain starts
//! with a short stub fixed to the body, so that a rotation at the chain's root bends the tube
//! there. A vertex near a joint is blended between the two bones that meet at it, which is
//! what makes LBS tubes strain at joints and stay rigid elsewhere.
//!
//! Every action poses one part of the body: a leg bends and holds, the tail wags, the neck
//! curls, the spine arches. Between two actions the joint angles move from the old pose to
//! the new one over `transition_frames` frames (smoothstep); the first action starts from the
//! rest pose, so frame 0, the default reference, is the creature at rest. The truth boundary
//! of an action is the middle of the transition into it (frame 0 for the first action): the
//! first frame at least half-way there, i.e. whose blend weight is at least ½. Over T frames
//! of transition, from the frame that still shows the old pose (weight 0), that is frame
//! ⌈T / 2⌉ of it; a transition of one frame is a cut, and its boundary is the first frame of
//! the new pose.
//!
//! Positions are in metres; the creature stands about 1.3 m tall, its torso along +x, +y up.

use std::borrow::Cow;

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::mesh::{Positions, Topology};
use crate::sequence::{FrameSource, Sequence};
use crate::synth::noise::add_noise;
use crate::synth::smoothstep;

/// What to generate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SynthConfig {
    /// Seed of every random choice (proportions, action order, lengths, amplitudes).
    pub seed: u64,
    /// Number of actions in the script (ignored when `frames` is set).
    pub actions: usize,
    /// Shortest action, in frames.
    pub min_action_frames: usize,
    /// Longest action, in frames.
    pub max_action_frames: usize,
    /// Frames over which one pose turns into the next.
    pub transition_frames: usize,
    /// Vertices around each ring of a tube (≥ 3; ignored when `triangles` is set).
    pub sides: usize,
    /// Rings along each bone (≥ 1; ignored when `triangles` is set).
    pub rings_per_bone: usize,
    /// Exactly this many frames: actions are added until they fill it, the last one cut.
    pub frames: Option<usize>,
    /// Exactly this many triangles: the tubes are made fine enough, then the triangle list is
    /// cut to length (the vertices stay).
    pub triangles: Option<usize>,
    /// The body plan.
    pub body: BodyPlan,
    /// Standard deviation of Gaussian noise added to every vertex coordinate of every frame,
    /// in metres (0: none). Deterministic for a seed, whatever order frames are asked in.
    pub noise: f64,
    /// Frames per second: action and transition lengths are given at 30 fps and scaled.
    pub frame_rate: f64,
    /// Frames for which the first action's last pose is held (bit for bit unless `noise` is
    /// added) before the second action begins (0: none). Counted in `frames` when that is
    /// set. Makes the long segment of a capture with a long rest pose.
    pub hold_frames: usize,
    /// From the middle of each action on, its oscillations run this many times as fast (1:
    /// no change): a change of speed within one action, which is no boundary.
    pub speed_change: f64,
}

impl Default for SynthConfig {
    fn default() -> Self {
        Self {
            seed: 1,
            actions: 7,
            min_action_frames: 24,
            max_action_frames: 40,
            transition_frames: 4,
            sides: 12,
            rings_per_bone: 6,
            frames: None,
            triangles: None,
            body: BodyPlan::Quadruped,
            noise: 0.0,
            frame_rate: 30.0,
            hold_frames: 0,
            speed_change: 1.0,
        }
    }
}

/// A generated sequence, held in memory, and its truth.
#[derive(Debug, Clone)]
pub struct Synthetic {
    /// The deforming mesh.
    pub sequence: Sequence,
    /// True boundaries: the first frame of every action, 0-based, starting with 0.
    pub boundaries: Vec<usize>,
    /// The actions in time order, with their frame ranges.
    pub actions: Vec<ActionSpan>,
}

/// One action of the script.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct ActionSpan {
    /// First frame (a truth boundary).
    pub start: usize,
    /// Last frame, inclusive.
    pub end: usize,
    /// What the creature does.
    pub label: String,
}

/// What an action does to one chain: the joint angles it holds (degrees, per bone, pitch then
/// yaw), and an optional oscillation on top.
#[derive(Debug, Clone, PartialEq)]
struct ActionSpec {
    label: &'static str,
    chain: usize,
    hold: Vec<[f64; 2]>,
    wag: Option<Wag>,
}

/// An oscillation: amplitude (degrees, pitch and yaw) × sin(2π k / period − lag · joint).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Wag {
    amplitude: [f64; 2],
    period: f64,
    lag: f64,
}

/// A body: its chains and the actions it can perform.
#[derive(Debug, Clone)]
struct Body {
    chains: Vec<Chain>,
    actions: Vec<ActionSpec>,
}

/// The body plans `synth` can build.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BodyPlan {
    /// Torso, neck, tail and four legs; legs bend, the tail wags, the neck curls, the spine
    /// arches (7 actions).
    #[default]
    Quadruped,
    /// Upright torso, head, two arms and two legs; arms raise, knees bend, the torso bows,
    /// the head nods, an arm waves (7 actions).
    Biped,
    /// One long body of eight bones and a head; sections coil, the front rears up, a wave
    /// runs along the body, the head turns (6 actions).
    Serpent,
}

/// An action of the script: an index into the body's actions.
type Action = usize;

/// A chain of bones in its rest pose, and the tube around it.
#[derive(Debug, Clone)]
struct Chain {
    root: [f64; 3],
    direction: [f64; 3],
    /// Axis of "pitch" bending (perpendicular to `direction`).
    pitch_axis: [f64; 3],
    /// Axis of "yaw" bending (perpendicular to both).
    yaw_axis: [f64; 3],
    /// Bone lengths; the stub before bone 0 is half of bone 0.
    bones: Vec<f64>,
    radius: f64,
}

/// Joint angles of one chain: per bone, (pitch, yaw) in radians at the bone's first joint.
type ChainPose = Vec<[f64; 2]>;
type Pose = Vec<ChainPose>;

/// One scripted action: what, from which frame, for how long, how strongly, and the pose it
/// starts from (the previous action's last pose).
#[derive(Debug, Clone)]
struct Scripted {
    action: Action,
    start: usize,
    length: usize,
    amplitude: f64,
    from: Pose,
}

/// The creature as a [`FrameSource`] that poses each frame when asked, holding no positions:
/// any length costs the same memory.
#[derive(Debug, Clone)]
pub struct Animation {
    body: Body,
    skin: Vec<SkinVertex>,
    topology: Topology,
    script: Vec<Scripted>,
    frames: usize,
    transition: usize,
    noise: f64,
    seed: u64,
    /// The held frames: from the second action's start, this many.
    hold: Option<(usize, usize)>,
    /// The speed-up of each action's second half.
    speed_change: f64,
}

impl Animation {
    /// Builds the creature and its script.
    pub fn new(config: &SynthConfig) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        let body = match config.body {
            BodyPlan::Quadruped => quadruped(&mut rng),
            BodyPlan::Biped => biped(&mut rng),
            BodyPlan::Serpent => serpent(&mut rng),
        };
        let (sides, rings) = match config.triangles {
            Some(n) => resolution_for(n, &body.chains),
            None => (config.sides.max(3), config.rings_per_bone.max(1)),
        };
        let (mut topology, skin) = build_tubes(&body.chains, sides, rings);
        if let Some(n) = config.triangles {
            topology.triangles.truncate(n);
        }
        let rate = config.frame_rate.max(1.0) / 30.0;
        let scaled = |frames: usize| ((frames as f64 * rate).round() as usize).max(1);
        let timing = SynthConfig {
            min_action_frames: scaled(config.min_action_frames),
            max_action_frames: scaled(config.max_action_frames),
            transition_frames: scaled(config.transition_frames),
            frames: config
                .frames
                .map(|n| n.saturating_sub(config.hold_frames).max(2)),
            ..*config
        };
        let (script, scripted_frames) = build_script(&mut rng, &body, &timing);
        // The hold goes where the second action starts (or at the end of a one-action script).
        let hold = (config.hold_frames > 0).then(|| {
            let at = script.get(1).map_or(scripted_frames, |s| s.start);
            (at, config.hold_frames)
        });
        let frames = scripted_frames + config.hold_frames;
        Self {
            body,
            skin,
            topology,
            script,
            frames,
            transition: timing.transition_frames,
            noise: config.noise,
            seed: config.seed,
            hold,
            speed_change: config.speed_change,
        }
    }

    /// The scripted frame shown at `index`: the hold repeats the frame before it.
    fn scripted(&self, index: usize) -> usize {
        match self.hold {
            Some((at, length)) if index >= at && index < at + length => at.saturating_sub(1),
            Some((at, length)) if index >= at + length => index - length,
            _ => index,
        }
    }

    /// A scripted frame's index in the output, after the hold.
    fn shown(&self, scripted: usize) -> usize {
        match self.hold {
            Some((at, length)) if scripted >= at => scripted + length,
            _ => scripted,
        }
    }

    /// True boundaries: the middle of each transition (its first frame of blend weight ½ or
    /// more, ⌈T / 2⌉ frames in), 0 for the first action. An action cut so short by the end of
    /// the sequence that the middle of its transition falls past the last frame has no
    /// boundary (it is part of the one before).
    pub fn boundaries(&self) -> Vec<usize> {
        self.starting_actions()
            .map(|(boundary, _)| boundary)
            .collect()
    }

    /// Each action that starts a true segment: (its boundary, its index in the script).
    fn starting_actions(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        // The transition's frame k has weight smoothstep(k / T), from 0 at k = 0 (the old
        // pose) to 1 at k = T: weight ½ or more from k = ⌈T / 2⌉ on. (T / 2 rounded down
        // put a cut's boundary on the last frame of the old pose, one frame before the
        // change that both the paper's method and the automatic one find.)
        let half = self.transition.div_ceil(2);
        self.script
            .iter()
            .enumerate()
            .map(move |(i, s)| {
                (
                    if i == 0 {
                        0
                    } else {
                        self.shown(s.start + half)
                    },
                    i,
                )
            })
            .filter(|&(boundary, _)| boundary < self.frames)
    }

    /// The actions with their true frame ranges.
    pub fn actions(&self) -> Vec<ActionSpan> {
        let starts: Vec<(usize, usize)> = self.starting_actions().collect();
        starts
            .iter()
            .enumerate()
            .map(|(k, &(start, action))| ActionSpan {
                start,
                end: starts.get(k + 1).map_or(self.frames - 1, |&(b, _)| b - 1),
                label: self.body.actions[self.script[action].action]
                    .label
                    .to_owned(),
            })
            .collect()
    }

    /// The pose at frame `index`.
    fn pose(&self, index: usize) -> Pose {
        let index = self.scripted(index);
        let at = self.script.partition_point(|s| s.start <= index) - 1;
        let scripted = &self.script[at];
        let k = index - scripted.start;
        let phase = warped_phase(k, scripted.length, self.speed_change);
        let target = action_pose(&self.body, scripted.action, scripted.amplitude, phase);
        if k < self.transition {
            blend(
                &scripted.from,
                &target,
                smoothstep(k as f64 / self.transition as f64),
            )
        } else {
            target
        }
    }

    /// The V × 3 positions of frame `index`.
    pub fn positions(&self, index: usize) -> Positions {
        let mut positions = skin_positions(&self.body.chains, &self.skin, &self.pose(index));
        add_noise(&mut positions, self.noise, self.seed, index);
        positions
    }
}

impl FrameSource for Animation {
    fn frame_count(&self) -> usize {
        self.frames
    }

    fn topology(&self) -> &Topology {
        &self.topology
    }

    fn frame(&self, index: usize) -> crate::Result<Cow<'_, [[f64; 3]]>> {
        Ok(Cow::Owned(self.positions(index)))
    }
}

/// Generates the creature and its script, every frame in memory.
///
/// ```
/// let creature = deformseg::synth::creature(&deformseg::synth::SynthConfig::default());
/// assert_eq!(creature.boundaries[0], 0);
/// assert_eq!(creature.actions.len(), creature.boundaries.len());
/// ```
pub fn creature(config: &SynthConfig) -> Synthetic {
    let animation = Animation::new(config);
    let frames: Vec<Positions> = (0..animation.frames)
        .into_par_iter()
        .map(|i| animation.positions(i))
        .collect();
    let sequence = Sequence::new(animation.topology.clone(), frames)
        .expect("the generator builds valid frames");
    Synthetic {
        sequence,
        boundaries: animation.boundaries(),
        actions: animation.actions(),
    }
}

/// Sides and rings per bone (even) for at least `triangles` triangles: with B bones in C
/// chains, a creature has 2 · sides · Σ(rings − 1) = sides · rings_per_bone · (2B + C).
fn resolution_for(triangles: usize, chains: &[Chain]) -> (usize, usize) {
    let bones: usize = chains.iter().map(|c| c.bones.len()).sum();
    let per_unit = 2 * bones + chains.len();
    let units = triangles.div_ceil(per_unit).max(8);
    let sides = ((units as f64).sqrt().ceil() as usize).max(4);
    let rings = units.div_ceil(sides).next_multiple_of(2).max(2);
    (sides, rings)
}

/// The script's actions, each starting from its predecessor's last pose, and the frame count.
fn build_script(rng: &mut ChaCha8Rng, body: &Body, config: &SynthConfig) -> (Vec<Scripted>, usize) {
    let shortest = config.min_action_frames.max(config.transition_frames + 1);
    let longest = config.max_action_frames.max(shortest);
    let wanted = config.frames;
    let mut script: Vec<Scripted> = Vec::new();
    let mut order: Vec<Action> = Vec::new();
    let mut frames = 0;
    loop {
        let done = match wanted {
            Some(total) => frames >= total,
            None => script.len() >= config.actions.max(1),
        };
        if done {
            break;
        }
        if order.is_empty() {
            order = shuffled_round(rng, body.actions.len(), script.last().map(|s| s.action));
        }
        let action = order.pop().expect("a round is never empty");
        let length = rng.random_range(shortest..=longest);
        let amplitude = rng.random_range(0.85..1.15);
        let from = match script.last() {
            Some(previous) => action_pose(
                body,
                previous.action,
                previous.amplitude,
                warped_phase(previous.length - 1, previous.length, config.speed_change),
            ),
            None => rest_pose(&body.chains),
        };
        script.push(Scripted {
            action,
            start: frames,
            length,
            amplitude,
            from,
        });
        frames += length;
    }
    (script, wanted.unwrap_or(frames))
}

/// The body's `count` actions in a random order that does not start with `last`, so that no
/// action follows itself.
fn shuffled_round(rng: &mut ChaCha8Rng, count: usize, last: Option<Action>) -> Vec<Action> {
    let mut round: Vec<Action> = (0..count).collect();
    round.shuffle(rng);
    // Actions are popped from the end: keep the repeat away from there.
    if round.last() == last.as_ref() {
        round.swap(0, count - 1);
    }
    round
}

/// Scales a length by the creature's random proportions (±15%).
fn vary(rng: &mut ChaCha8Rng, x: f64) -> f64 {
    x * rng.random_range(0.85..1.15)
}

fn hold(label: &'static str, chain: usize, hold: Vec<[f64; 2]>) -> ActionSpec {
    ActionSpec {
        label,
        chain,
        hold,
        wag: None,
    }
}

fn quadruped(rng: &mut ChaCha8Rng) -> Body {
    let z = [0.0, 0.0, 1.0];
    let y = [0.0, 1.0, 0.0];
    let torso_bone = vary(rng, 0.55);
    let torso_radius = vary(rng, 0.22);
    let neck_bone = vary(rng, 0.2);
    let neck_radius = vary(rng, 0.09);
    let tail_bone = vary(rng, 0.2);
    let tail_radius = vary(rng, 0.06);
    let mut chains = vec![
        Chain {
            root: [-torso_bone * 1.25, 1.0, 0.0],
            direction: [1.0, 0.0, 0.0],
            pitch_axis: z,
            yaw_axis: y,
            bones: vec![torso_bone, torso_bone],
            radius: torso_radius,
        },
        Chain {
            root: [torso_bone * 1.05, 1.1, 0.0],
            direction: normalise([0.55, 0.85, 0.0]),
            pitch_axis: z,
            yaw_axis: normalise([-0.85, 0.55, 0.0]),
            bones: vec![neck_bone; 3],
            radius: neck_radius,
        },
        Chain {
            root: [-torso_bone * 1.3, 1.05, 0.0],
            direction: normalise([-0.85, 0.35, 0.0]),
            pitch_axis: z,
            yaw_axis: normalise([0.35, 0.85, 0.0]),
            bones: vec![tail_bone; 3],
            radius: tail_radius,
        },
    ];
    let leg = vary(rng, 0.4);
    for (x, side) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
        chains.push(Chain {
            root: [x * torso_bone * 0.8, 0.85, side * 0.14],
            direction: [0.0, -1.0, 0.0],
            pitch_axis: z,
            yaw_axis: [1.0, 0.0, 0.0],
            bones: vec![leg, leg],
            radius: vary(rng, 0.08),
        });
    }
    let front = vec![[-35.0, 0.0], [80.0, 0.0]];
    let rear = vec![[35.0, 0.0], [-80.0, 0.0]];
    let actions = vec![
        hold("front-left leg bends and holds", 3, front.clone()),
        hold("front-right leg bends and holds", 4, front),
        hold("rear-left leg bends and holds", 5, rear.clone()),
        hold("rear-right leg bends and holds", 6, rear),
        ActionSpec {
            label: "tail wags",
            chain: 2,
            hold: vec![[20.0, 0.0]; 3],
            wag: Some(Wag {
                amplitude: [0.0, 28.0],
                period: 16.0,
                lag: 0.6,
            }),
        },
        hold("neck curls and holds", 1, vec![[-40.0, 0.0]; 3]),
        hold("spine arches and holds", 0, vec![[0.0, 0.0], [30.0, 15.0]]),
    ];
    Body { chains, actions }
}

fn biped(rng: &mut ChaCha8Rng) -> Body {
    let (x, y, z) = ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
    let torso = vary(rng, 0.3);
    let top = 0.9 + 2.0 * torso;
    let arm = vary(rng, 0.28);
    let leg = vary(rng, 0.42);
    let torso_radius = vary(rng, 0.16);
    let head_bone = vary(rng, 0.12);
    let head_radius = vary(rng, 0.08);
    let mut chains = vec![
        Chain {
            root: [0.0, 0.9, 0.0],
            direction: y,
            pitch_axis: z,
            yaw_axis: x,
            bones: vec![torso, torso],
            radius: torso_radius,
        },
        Chain {
            root: [0.0, top + 0.04, 0.0],
            direction: y,
            pitch_axis: z,
            yaw_axis: x,
            bones: vec![head_bone; 2],
            radius: head_radius,
        },
    ];
    for side in [1.0, -1.0] {
        chains.push(Chain {
            root: [0.0, top - 0.06, side * 0.2],
            direction: [0.0, 0.0, side],
            pitch_axis: x,
            yaw_axis: y,
            bones: vec![arm, arm],
            radius: vary(rng, 0.05),
        });
    }
    for side in [1.0, -1.0] {
        chains.push(Chain {
            root: [0.0, 0.86, side * 0.1],
            direction: [0.0, -1.0, 0.0],
            pitch_axis: z,
            yaw_axis: x,
            bones: vec![leg, leg],
            radius: vary(rng, 0.07),
        });
    }
    let actions = vec![
        hold(
            "left arm raises and holds",
            2,
            vec![[60.0, 0.0], [40.0, 0.0]],
        ),
        hold(
            "right arm raises and holds",
            3,
            vec![[-60.0, 0.0], [-40.0, 0.0]],
        ),
        hold(
            "left knee bends and holds",
            4,
            vec![[-30.0, 0.0], [75.0, 0.0]],
        ),
        hold(
            "right knee bends and holds",
            5,
            vec![[-30.0, 0.0], [75.0, 0.0]],
        ),
        hold("torso bows and holds", 0, vec![[0.0, 0.0], [40.0, 0.0]]),
        ActionSpec {
            label: "head nods",
            chain: 1,
            hold: vec![[15.0, 0.0], [15.0, 0.0]],
            wag: Some(Wag {
                amplitude: [20.0, 0.0],
                period: 12.0,
                lag: 0.5,
            }),
        },
        ActionSpec {
            label: "right arm waves",
            chain: 3,
            hold: vec![[-70.0, 0.0], [-30.0, 0.0]],
            wag: Some(Wag {
                amplitude: [0.0, 30.0],
                period: 10.0,
                lag: 0.8,
            }),
        },
    ];
    Body { chains, actions }
}

fn serpent(rng: &mut ChaCha8Rng) -> Body {
    let (y, z) = ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
    let bone = vary(rng, 0.3);
    let body_radius = vary(rng, 0.09);
    let head_bone = vary(rng, 0.1);
    let head_radius = vary(rng, 0.07);
    let chains = vec![
        Chain {
            root: [-4.0 * bone, 0.15, 0.0],
            direction: [1.0, 0.0, 0.0],
            pitch_axis: z,
            yaw_axis: y,
            bones: vec![bone; 8],
            radius: body_radius,
        },
        Chain {
            root: [4.6 * bone, 0.18, 0.0],
            direction: [1.0, 0.0, 0.0],
            pitch_axis: z,
            yaw_axis: y,
            bones: vec![head_bone; 2],
            radius: head_radius,
        },
    ];
    let section = |from: usize, to: usize, angle: [f64; 2]| -> Vec<[f64; 2]> {
        (0..8)
            .map(|b| {
                if (from..to).contains(&b) {
                    angle
                } else {
                    [0.0, 0.0]
                }
            })
            .collect()
    };
    let actions = vec![
        hold(
            "rear section coils and holds",
            0,
            section(0, 3, [0.0, -40.0]),
        ),
        hold(
            "middle section coils and holds",
            0,
            section(3, 5, [0.0, 45.0]),
        ),
        hold(
            "front section coils and holds",
            0,
            section(5, 8, [0.0, 35.0]),
        ),
        hold("front rears up and holds", 0, section(5, 8, [25.0, 0.0])),
        ActionSpec {
            label: "a wave runs along the body",
            chain: 0,
            hold: vec![[0.0, 0.0]; 8],
            wag: Some(Wag {
                amplitude: [0.0, 22.0],
                period: 20.0,
                lag: 0.8,
            }),
        },
        hold("head turns and holds", 1, vec![[0.0, 40.0], [0.0, 30.0]]),
    ];
    Body { chains, actions }
}

fn rest_pose(chains: &[Chain]) -> Pose {
    chains
        .iter()
        .map(|c| vec![[0.0, 0.0]; c.bones.len()])
        .collect()
}

/// The phase, in frames at the action's first speed, `k` frames into an action of `length`
/// frames whose second half runs `speed` times as fast.
fn warped_phase(k: usize, length: usize, speed: f64) -> f64 {
    let half = (length / 2) as f64;
    let k = k as f64;
    if k <= half {
        k
    } else {
        half + (k - half) * speed
    }
}

/// The pose an action holds at phase `k` (frames after it starts, at its first speed).
fn action_pose(body: &Body, action: Action, amplitude: f64, k: f64) -> Pose {
    let spec = &body.actions[action];
    let mut pose = rest_pose(&body.chains);
    let radians = |d: f64| d.to_radians() * amplitude;
    pose[spec.chain] = spec
        .hold
        .iter()
        .enumerate()
        .map(|(joint, &[pitch, yaw])| {
            let swing = spec.wag.map_or(0.0, |w| {
                (k * std::f64::consts::TAU / w.period - w.lag * joint as f64).sin()
            });
            let [a_pitch, a_yaw] = spec.wag.map_or([0.0, 0.0], |w| w.amplitude);
            [
                radians(pitch + a_pitch * swing),
                radians(yaw + a_yaw * swing),
            ]
        })
        .collect();
    pose
}

fn blend(from: &Pose, to: &Pose, w: f64) -> Pose {
    from.iter()
        .zip(to)
        .map(|(a, b)| {
            a.iter()
                .zip(b)
                .map(|(x, y)| [x[0] + w * (y[0] - x[0]), x[1] + w * (y[1] - x[1])])
                .collect()
        })
        .collect()
}

/// Per vertex: its rest position, its chain, and up to two (bone, weight) pairs, where bone
/// `None` is the body the chain hangs from (never moves).
#[derive(Debug, Clone)]
struct SkinVertex {
    rest: [f64; 3],
    chain: usize,
    influences: [(Option<usize>, f64); 2],
}

fn build_tubes(
    chains: &[Chain],
    sides: usize,
    rings_per_bone: usize,
) -> (Topology, Vec<SkinVertex>) {
    let mut skin = Vec::new();
    let mut triangles = Vec::new();
    for (index, chain) in chains.iter().enumerate() {
        let stub = 0.5 * chain.bones[0];
        // Joint positions along the chain's length, the stub's start at 0.
        let mut joints = vec![0.0, stub];
        for &length in &chain.bones {
            joints.push(joints.last().unwrap() + length);
        }
        let total = *joints.last().unwrap();
        let rings = rings_per_bone * chain.bones.len() + rings_per_bone / 2 + 1;
        let side_a = chain.pitch_axis;
        let side_b = cross(chain.direction, side_a);
        let first = skin.len();
        for ring in 0..rings {
            let s = total * ring as f64 / (rings - 1) as f64;
            let taper = 1.0 - 0.35 * s / total;
            let centre = add(chain.root, scale(chain.direction, s));
            let influences = ring_influences(&joints, s);
            for side in 0..sides {
                let angle = std::f64::consts::TAU * side as f64 / sides as f64;
                let offset = add(scale(side_a, angle.cos()), scale(side_b, angle.sin()));
                skin.push(SkinVertex {
                    rest: add(centre, scale(offset, chain.radius * taper)),
                    chain: index,
                    influences,
                });
            }
        }
        for ring in 0..rings - 1 {
            for side in 0..sides {
                let at = |r: usize, k: usize| (first + r * sides + k % sides) as u32;
                let (a, b) = (at(ring, side), at(ring, side + 1));
                let (c, d) = (at(ring + 1, side), at(ring + 1, side + 1));
                triangles.push([a, b, d]);
                triangles.push([a, d, c]);
            }
        }
    }
    let topology = Topology {
        vertex_count: skin.len(),
        triangles,
    };
    (topology, skin)
}

/// Skinning weights at arc length `s`: the bone that holds `s`, blended with its neighbour
/// within a third of a bone of each joint.
fn ring_influences(joints: &[f64], s: f64) -> [(Option<usize>, f64); 2] {
    // Segment k of `joints` (from joints[k] to joints[k + 1]) is the stub for k = 0 (bone
    // `None`) and bone k − 1 otherwise.
    let bone_of = |segment: usize| segment.checked_sub(1);
    let segments = joints.len() - 1;
    let mut nearest = (f64::INFINITY, 1);
    for (j, &joint) in joints.iter().enumerate().take(segments).skip(1) {
        let distance = (s - joint).abs();
        if distance < nearest.0 {
            nearest = (distance, j);
        }
    }
    let (_, joint) = nearest;
    let width = (joints[joint + 1] - joints[joint]).min(joints[joint] - joints[joint - 1]) / 3.0;
    let after = smoothstep(((s - joints[joint]) / width + 1.0) * 0.5);
    [(bone_of(joint - 1), 1.0 - after), (bone_of(joint), after)]
}

/// Linear blend skinning of every vertex under `pose`.
fn skin_positions(chains: &[Chain], skin: &[SkinVertex], pose: &Pose) -> Positions {
    let transforms: Vec<Vec<BoneTransform>> = chains
        .iter()
        .zip(pose)
        .map(|(chain, angles)| chain_transforms(chain, angles))
        .collect();
    skin.iter()
        .map(|v| {
            let mut out = [0.0; 3];
            for &(bone, weight) in &v.influences {
                if weight == 0.0 {
                    continue;
                }
                let moved = match bone {
                    None => v.rest,
                    Some(b) => transforms[v.chain][b].apply(v.rest),
                };
                out = add(out, scale(moved, weight));
            }
            out
        })
        .collect()
}

/// x ↦ posed_joint + rotation · (x − rest_joint).
#[derive(Debug, Clone, Copy)]
struct BoneTransform {
    rest_joint: [f64; 3],
    posed_joint: [f64; 3],
    rotation: [[f64; 3]; 3],
}

impl BoneTransform {
    fn apply(&self, x: [f64; 3]) -> [f64; 3] {
        add(
            self.posed_joint,
            mat_vec(&self.rotation, sub(x, self.rest_joint)),
        )
    }
}

/// Forward kinematics of one chain: every bone's rotation is its parent's times its own joint
/// rotation (pitch, then yaw, about the chain's rest axes).
fn chain_transforms(chain: &Chain, angles: &[[f64; 2]]) -> Vec<BoneTransform> {
    let stub = 0.5 * chain.bones[0];
    let mut rest_joint = add(chain.root, scale(chain.direction, stub));
    let mut posed_joint = rest_joint;
    let mut rotation = IDENTITY;
    let mut out = Vec::with_capacity(chain.bones.len());
    for (&length, &[pitch, yaw]) in chain.bones.iter().zip(angles) {
        let local = mat_mul(
            &axis_angle(chain.pitch_axis, pitch),
            &axis_angle(chain.yaw_axis, yaw),
        );
        rotation = mat_mul(&rotation, &local);
        out.push(BoneTransform {
            rest_joint,
            posed_joint,
            rotation,
        });
        let bone = scale(chain.direction, length);
        rest_joint = add(rest_joint, bone);
        posed_joint = add(posed_joint, mat_vec(&rotation, bone));
    }
    out
}

const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// Rodrigues' rotation about a unit axis.
fn axis_angle(axis: [f64; 3], angle: f64) -> [[f64; 3]; 3] {
    let (s, c) = angle.sin_cos();
    let [x, y, z] = axis;
    let t = 1.0 - c;
    [
        [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
        [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
        [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
    ]
}

fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum()))
}

fn mat_vec(a: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| a[i][0] * v[0] + a[i][1] * v[1] + a[i][2] * v[2])
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn normalise(a: [f64; 3]) -> [f64; 3] {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    scale(a, 1.0 / n)
}
