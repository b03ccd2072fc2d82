//! The labelled corpus that methods are developed and validated on, in two disjoint splits.
//!
//! Four families, each sequence generated with its truth:
//!
//! - **creatures** ([`crate::synth::creature()`]): three body plans; transitions from cuts (1
//!   frame) to 1 s, speed changes within actions, vertex noise of 0–1 mm, 24–120 fps;
//! - **faces** ([`crate::synth::face`]): expressions ramping up and down without holds, up to
//!   1,500 frames and 40 segments, with and without overlap;
//! - **characters** ([`crate::synth::crossfade`]): the shared RobotExpressive and Fox glTF
//!   characters, their clips crossfaded over 0.2–0.5 s in a shuffled order (Fox's one take
//!   cut into survey, walk and run first);
//! - **robot clips**: RobotExpressive's 14 clips back to back, no crossfade, against their
//!   first frames (rigid parts: what the rotation descriptor is for): in file order for
//!   validation, in three shuffled orders for development (added in session 10, for the
//!   cuts of [`crate::segmenter::kernel::cuts`]).
//!
//! The development split uses seeds 1–99 and one set of scripts; the validation split seeds
//! 1001 and up, other scripts (other transition, frame-rate, noise and speed combinations,
//! other expression counts) and the robot's clips in their file's order.
//! Parameters are chosen on development only; validation figures are the ones reported.
//! [`wider_development`] has more sequences of the development side (seeds 11–30 for the
//! robot's and Fox's orders, 200–259 for creatures, 200–231 for faces), in neither split, to
//! check a choice on.

use std::path::Path;

use crate::error::Result;
use crate::io::gltf::{self, GltfOptions};
use crate::sequence::FrameSource;
use crate::synth::crossfade::{Crossfade, CrossfadeConfig};
use crate::synth::face::{Face, FaceConfig};
use crate::synth::{Animation, BodyPlan, SynthConfig};

/// The corpus's families, the columns of its tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// Tube creatures performing actions.
    Creatures,
    /// Face-like ramps.
    Faces,
    /// Skinned glTF characters, crossfaded clips.
    Characters,
    /// RobotExpressive's clips back to back.
    RobotClips,
}

impl Family {
    /// Every family, in table order.
    pub const ALL: [Family; 4] = [
        Family::Creatures,
        Family::Faces,
        Family::Characters,
        Family::RobotClips,
    ];

    /// The family's name in tables.
    pub fn name(self) -> &'static str {
        match self {
            Family::Creatures => "creatures",
            Family::Faces => "faces",
            Family::Characters => "characters",
            Family::RobotClips => "robot clips",
        }
    }
}

/// Development (parameters are chosen here) or validation (figures are reported here).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Split {
    /// Where parameters are chosen.
    Development,
    /// Where they are measured.
    Validation,
}

/// How a sequence of the corpus is made.
#[derive(Debug, Clone, PartialEq)]
pub enum Generator {
    /// A creature.
    Creature(SynthConfig),
    /// A face.
    Face(FaceConfig),
    /// A shared glTF file (relative to `../shared/data`), its clips crossfaded; a file of one
    /// take is first cut into clips at the given times (seconds).
    Crossfade(&'static str, CrossfadeConfig, &'static [f64]),
    /// A shared glTF file's clips back to back at 30 fps, truth at their first frames.
    Clips(&'static str),
}

/// One labelled sequence of the corpus.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// A short description.
    pub name: String,
    /// Its family.
    pub family: Family,
    /// Its split.
    pub split: Split,
    /// How to make it.
    pub generator: Generator,
}

/// A sequence ready to segment, with its truth.
pub struct Opened {
    /// The frames.
    pub source: Box<dyn FrameSource + Send + Sync>,
    /// True boundaries, from 0.
    pub truth: Vec<usize>,
}

impl Entry {
    /// Whether it reads the shared data.
    pub fn needs_shared(&self) -> bool {
        matches!(
            self.generator,
            Generator::Crossfade(..) | Generator::Clips(..)
        )
    }

    /// Makes the sequence; `None` when it needs `shared` (`../shared/data`) and that is
    /// absent.
    pub fn open(&self, shared: &Path) -> Result<Option<Opened>> {
        Ok(Some(match &self.generator {
            Generator::Creature(config) => {
                let animation = Animation::new(config);
                let truth = animation.boundaries();
                Opened {
                    source: Box::new(animation),
                    truth,
                }
            }
            Generator::Face(config) => {
                let face = Face::new(config);
                let truth = face.boundaries();
                Opened {
                    source: Box::new(face),
                    truth,
                }
            }
            Generator::Crossfade(file, config, cuts) => {
                let path = shared.join(file);
                if !path.is_file() {
                    return Ok(None);
                }
                let crossfade = Crossfade::open(&path, config, cuts)?;
                let truth = crossfade.boundaries();
                Opened {
                    source: Box::new(crossfade),
                    truth,
                }
            }
            Generator::Clips(file) => {
                let path = shared.join(file);
                if !path.is_file() {
                    return Ok(None);
                }
                let sequence = gltf::open(&path, &GltfOptions::default())?;
                let truth = sequence.clips().iter().map(|c| c.first).collect();
                Opened {
                    source: Box::new(sequence),
                    truth,
                }
            }
        }))
    }
}

/// Every entry of both splits.
///
/// ```
/// use deformseg::evaluation::corpus::{corpus, Split};
/// let all = corpus();
/// assert!(all.iter().any(|e| e.split == Split::Development));
/// assert!(all.iter().any(|e| e.split == Split::Validation));
/// ```
pub fn corpus() -> Vec<Entry> {
    let mut entries = Vec::new();
    for split in [Split::Development, Split::Validation] {
        entries.extend(creatures(split));
        entries.extend(faces(split));
        entries.extend(characters(split));
    }
    entries.extend(shuffled_robot_clips());
    entries.push(Entry {
        name: "RobotExpressive, 14 clips back to back".to_owned(),
        family: Family::RobotClips,
        split: Split::Validation,
        generator: Generator::Clips(ROBOT),
    });
    entries
}

/// Development's robot clips: RobotExpressive's clips back to back (no crossfade, each
/// played once), in the order of seeds 1–3.
fn shuffled_robot_clips() -> Vec<Entry> {
    (1..=3)
        .map(|seed| robot_clips_in_order(seed, 30.0))
        .collect()
}

/// RobotExpressive's clips back to back (no crossfade, each played once) in the order of
/// `seed`, sampled at `fps`, on the development side.
fn robot_clips_in_order(seed: u64, fps: f64) -> Entry {
    Entry {
        name: format!(
            "RobotExpressive clips back to back, shuffled, seed {seed}{}",
            rate_suffix(fps)
        ),
        family: Family::RobotClips,
        split: Split::Development,
        generator: Generator::Crossfade(
            ROBOT,
            CrossfadeConfig {
                seed,
                min_crossfade_seconds: 0.0,
                max_crossfade_seconds: 0.0,
                min_clip_seconds: 0.0,
                fps,
            },
            &[],
        ),
    }
}

/// What a name says of a frame rate other than the corpus's 30 fps (nothing at 30).
fn rate_suffix(fps: f64) -> String {
    if fps == 30.0 {
        String::new()
    } else {
        format!(", {fps} fps")
    }
}

const ROBOT: &str = "gltf/RobotExpressive.glb";
const FOX: &str = "gltf/Fox.glb";

/// Fox's one take cut into its three behaviours (survey, walk, run) where its motion speed
/// changes (frames 214 and 324 at 30 fps, `../shared/README.md`).
const FOX_CUTS: &[f64] = &[214.0 / 30.0, 324.0 / 30.0];

/// Per split, 24 creatures: three bodies × eight seeds, each seed with its own transition,
/// frame rate, noise and speed change (the two splits combine them differently).
fn creatures(split: Split) -> Vec<Entry> {
    let transitions = [1, 4, 8, 15, 30];
    let rates = [24.0, 30.0, 60.0, 120.0];
    let noises = [0.0, 0.0005, 0.001];
    let speeds = [1.0, 1.5, 0.6];
    let (first_seed, shift) = match split {
        Split::Development => (1, 0),
        Split::Validation => (1001, 2),
    };
    let mut out = Vec::new();
    for (b, body) in [BodyPlan::Quadruped, BodyPlan::Biped, BodyPlan::Serpent]
        .into_iter()
        .enumerate()
    {
        for i in 0..8 {
            let seed = first_seed + (b * 8 + i) as u64;
            let pick = i + b + shift;
            let config = SynthConfig {
                seed,
                body,
                transition_frames: transitions[pick % transitions.len()],
                frame_rate: rates[(pick / 2 + shift) % rates.len()],
                noise: noises[(pick + i / 3) % noises.len()],
                speed_change: speeds[(pick / 3) % speeds.len()],
                sides: 8,
                rings_per_bone: 3,
                ..SynthConfig::default()
            };
            out.push(creature_entry(config, split));
        }
    }
    out
}

/// The corpus entry of the creature `config` makes.
fn creature_entry(config: SynthConfig, split: Split) -> Entry {
    Entry {
        name: format!(
            "{:?} seed {}, transition {}, {} fps, noise {} mm, speed ×{}",
            config.body,
            config.seed,
            config.transition_frames,
            config.frame_rate,
            config.noise * 1e3,
            config.speed_change
        ),
        family: Family::Creatures,
        split,
        generator: Generator::Creature(config),
    }
}

/// Per split, eight faces of 600–1,500 frames at 30 or 60 fps.
fn faces(split: Split) -> Vec<Entry> {
    let first_seed = match split {
        Split::Development => 1,
        Split::Validation => 1001,
    };
    let shift = usize::from(split == Split::Validation);
    (0..8)
        .map(|i| {
            let long = (i + shift) % 4 == 0;
            let config = FaceConfig {
                seed: first_seed + i as u64,
                frames: if long {
                    1500
                } else {
                    600 + 100 * ((i + shift) % 4)
                },
                shapes: 6 + (i + shift) % 5,
                overlap_frames: [0, 2, 4][(i + shift) % 3],
                frame_rate: if (i + shift) % 3 == 2 { 60.0 } else { 30.0 },
                noise: if (i + shift) % 2 == 1 { 0.0002 } else { 0.0 },
                resolution: 14,
                ..FaceConfig::default()
            };
            face_entry(config, split)
        })
        .collect()
}

/// The corpus entry of the face `config`, on `split`'s side.
fn face_entry(config: FaceConfig, split: Split) -> Entry {
    Entry {
        name: format!(
            "face seed {}, {} frames, {} shapes, overlap {}, {} fps, noise {} mm{}",
            config.seed,
            config.frames,
            config.shapes,
            config.overlap_frames,
            config.frame_rate,
            config.noise * 1e3,
            if config.resolution == 14 {
                String::new()
            } else {
                format!(", grid {}", config.resolution)
            }
        ),
        family: Family::Faces,
        split,
        generator: Generator::Face(config),
    }
}

/// Per split, RobotExpressive crossfaded in three orders and Fox in two.
fn characters(split: Split) -> Vec<Entry> {
    let first_seed = match split {
        Split::Development => 1,
        Split::Validation => 1001,
    };
    [(ROBOT, 0), (ROBOT, 1), (ROBOT, 2), (FOX, 3), (FOX, 4)]
        .into_iter()
        .map(|(file, i)| crossfaded(file, first_seed + i, split, 30.0))
        .collect()
}

/// The shared character `file` (RobotExpressive or Fox) crossfaded in the order of `seed`,
/// sampled at `fps`.
fn crossfaded(file: &'static str, seed: u64, split: Split, fps: f64) -> Entry {
    let config = CrossfadeConfig {
        seed,
        fps,
        ..CrossfadeConfig::default()
    };
    let character = if file == ROBOT {
        "RobotExpressive"
    } else {
        "Fox"
    };
    Entry {
        name: format!("{character} crossfaded, seed {seed}{}", rate_suffix(fps)),
        family: Family::Characters,
        split,
        generator: Generator::Crossfade(file, config, if file == FOX { FOX_CUTS } else { &[] }),
    }
}

/// 32 development-side faces (seeds 200–231), in neither split: each grid of 10, 14, 20 and
/// 28 vertices a side with each vertex noise of 0, 0.1, 0.2 and 0.4 mm and each frame rate
/// of 30 and 60 fps, the overlap, the number of shapes and the length in turn.
fn wider_faces() -> Vec<Entry> {
    let mut out = Vec::new();
    for (g, resolution) in [10, 14, 20, 28].into_iter().enumerate() {
        for (n, noise) in [0.0, 0.0001, 0.0002, 0.0004].into_iter().enumerate() {
            for (r, frame_rate) in [30.0, 60.0].into_iter().enumerate() {
                let config = FaceConfig {
                    seed: 200 + out.len() as u64,
                    frames: 600 + 150 * ((g + n + r) % 5),
                    shapes: 6 + (g + 2 * n + r) % 5,
                    overlap_frames: [0, 2, 4][(g + n + r) % 3],
                    frame_rate,
                    noise,
                    resolution,
                    ..FaceConfig::default()
                };
                out.push(face_entry(config, Split::Development));
            }
        }
    }
    out
}

/// More development-side sequences, in neither split of [`corpus`]: what a choice made on
/// the development split can be checked on before validation is run, where the corpus's
/// few sequences of a kind (three crossfaded robots) make a gain of one sequence look like
/// a rule. 60 creatures (seeds 200–259: each body plan with each transition of 1, 4, 8, 15
/// and 30 frames at 30 fps and each frame rate of 24, 30, 60 and 120 fps, the noise and the
/// speed change in turn), 32 faces (`wider_faces`: grids of 10–28 vertices a side,
/// vertex noise of 0–0.4 mm, 30 and 60 fps), RobotExpressive in 20 more clip orders (seeds 11–30),
/// crossfaded and back to back at 30 fps, the first 10 of them at 60 fps too, and Fox
/// crossfaded in 20 more orders of its three behaviours (seeds 11–30, 30 fps; the
/// development split's two orders both happened to pass, session 25). `cargo run --release
/// -p deformseg --example wider_development` scores the automatic method on them
/// (docs/method.md, session 22).
///
/// ```
/// use deformseg::evaluation::corpus::{corpus, wider_development};
/// let wider = wider_development();
/// assert_eq!(wider.len(), 172);
/// assert!(wider.iter().all(|e| corpus().iter().all(|c| c.name != e.name)));
/// ```
pub fn wider_development() -> Vec<Entry> {
    let mut out = Vec::new();
    let mut seed = 200;
    let bodies = [BodyPlan::Quadruped, BodyPlan::Biped, BodyPlan::Serpent];
    for (b, body) in bodies.into_iter().enumerate() {
        for (t, transition_frames) in [1, 4, 8, 15, 30].into_iter().enumerate() {
            for (r, frame_rate) in [24.0, 30.0, 60.0, 120.0].into_iter().enumerate() {
                let config = SynthConfig {
                    seed,
                    body,
                    transition_frames,
                    frame_rate,
                    noise: [0.0, 0.0005, 0.001][(b + t + r) % 3],
                    speed_change: [1.0, 1.5, 0.6][(b + 2 * t + r) % 3],
                    sides: 8,
                    rings_per_bone: 3,
                    ..SynthConfig::default()
                };
                out.push(creature_entry(config, Split::Development));
                seed += 1;
            }
        }
    }
    out.extend(wider_faces());
    out.extend((11..=30).map(|seed| crossfaded(ROBOT, seed, Split::Development, 30.0)));
    out.extend((11..=30).map(|seed| robot_clips_in_order(seed, 30.0)));
    // The penalty per segment is in frames: the same orders at twice the frame rate.
    out.extend((11..=20).map(|seed| crossfaded(ROBOT, seed, Split::Development, 60.0)));
    out.extend((11..=20).map(|seed| robot_clips_in_order(seed, 60.0)));
    out.extend((11..=30).map(|seed| crossfaded(FOX, seed, Split::Development, 30.0)));
    out
}
