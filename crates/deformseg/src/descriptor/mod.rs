//! Descriptors: what is measured per triangle and frame, and its normalisation.
//!
//! - [`strain`]: the paper's descriptor, each triangle's principal strain against the
//!   reference frame (§3.1);
//! - [`rotation`]: each triangle's rotation relative to the mesh's best-fit rotation, which
//!   sees parts that turn rigidly (beyond the paper);
//! - [`normalise`]: the Gaussian normalisation of eq. (1), which turns a descriptor into the
//!   frame vectors s̄ that [`crate::dissimilarity`] compares;
//! - [`rigid_parts`]: whether a mesh's strain sees its motion at all, or it moves as rigid
//!   parts;
//! - [`smoothed_frames`]: each frame's vertex positions averaged over the mesh, which takes
//!   vertex noise away before the automatic method's first pass measures its descriptors;
//! - [`frame_speed`]: how fast each frame's mesh moves, rigid motion taken away
//!   ([`rigid_alignment`]), where the automatic method looks for the middle of a blend.
//!
//! A new descriptor is a module here that yields a fixed number of values per triangle and
//! frame ([`Kind::values_per_triangle`]: 1 for strain, 3 for the rotation vector) and a
//! [`Kind`] entry; [`Descriptor`] lists the combinations a user can ask for. Every kind is
//! normalised by eq. (1) with its own δ, and the kinds' values of a frame are laid side by
//! side in its frame vector (M frames × N · [`Descriptor::values_per_triangle`], in
//! [`strain::StrainMatrix`]; a kind's values of one frame are triangle-major).

use serde::Serialize;

pub mod frame_speed;
pub mod normalise;
pub mod rigid_alignment;
pub mod rigid_parts;
pub mod rotation;
pub mod smoothed_frames;
pub mod strain;
pub(crate) mod vector3;

/// One kind of per-triangle value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// The paper's strain ([`strain`]), dimensionless.
    Strain,
    /// The rotation relative to the mesh's best fit ([`rotation`]), as its rotation vector
    /// (axis × angle, three components in radians).
    Rotation,
}

impl Kind {
    /// The name used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Strain => "strain",
            Kind::Rotation => "rotation",
        }
    }

    /// Each triangle's size of this kind, from one frame's values of it (N times
    /// [`Self::values_per_triangle`]): the strain itself, or the rotation vector's norm (the
    /// angle).
    ///
    /// ```
    /// use deformseg::descriptor::Kind;
    /// assert_eq!(Kind::Rotation.magnitudes(&[3.0, 0.0, 4.0, 0.0, 0.0, 0.0]), vec![5.0, 0.0]);
    /// assert_eq!(Kind::Strain.magnitudes(&[0.5, 0.25]), vec![0.5, 0.25]);
    /// ```
    pub fn magnitudes(self, values: &[f32]) -> Vec<f32> {
        values
            .chunks_exact(self.values_per_triangle())
            .map(|v| v.iter().map(|c| c * c).sum::<f32>().sqrt())
            .collect()
    }

    /// How many values this kind has per triangle and frame: 1 for strain, 3 for the
    /// rotation vector.
    pub fn values_per_triangle(self) -> usize {
        match self {
            Kind::Strain => 1,
            Kind::Rotation => rotation::VALUES_PER_TRIANGLE,
        }
    }
}

/// What is measured per triangle and frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Descriptor {
    /// The paper's strain alone (default).
    #[default]
    Strain,
    /// The rotation vector alone.
    Rotation,
    /// Strain and rotation, each normalised by eq. (1) with its own δ.
    StrainAndRotation,
}

impl Descriptor {
    /// The kinds, in the order their values sit in a frame vector.
    pub fn kinds(self) -> &'static [Kind] {
        match self {
            Descriptor::Strain => &[Kind::Strain],
            Descriptor::Rotation => &[Kind::Rotation],
            Descriptor::StrainAndRotation => &[Kind::Strain, Kind::Rotation],
        }
    }

    /// Values per triangle and frame over all kinds: a frame vector holds N times this.
    ///
    /// ```
    /// use deformseg::descriptor::Descriptor;
    /// assert_eq!(Descriptor::Strain.values_per_triangle(), 1);
    /// assert_eq!(Descriptor::StrainAndRotation.values_per_triangle(), 4);
    /// ```
    pub fn values_per_triangle(self) -> usize {
        self.kinds().iter().map(|k| k.values_per_triangle()).sum()
    }

    /// The name used on the command line and in JSON: `strain`, `rotation` or
    /// `strain+rotation`.
    ///
    /// ```
    /// use deformseg::descriptor::Descriptor;
    /// assert_eq!(Descriptor::StrainAndRotation.name(), "strain+rotation");
    /// assert_eq!(Descriptor::parse("rotation"), Some(Descriptor::Rotation));
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Descriptor::Strain => "strain",
            Descriptor::Rotation => "rotation",
            Descriptor::StrainAndRotation => "strain+rotation",
        }
    }

    /// The descriptor named `name` ([`Self::name`]).
    pub fn parse(name: &str) -> Option<Self> {
        [
            Descriptor::Strain,
            Descriptor::Rotation,
            Descriptor::StrainAndRotation,
        ]
        .into_iter()
        .find(|d| d.name() == name)
    }
}

impl Serialize for Descriptor {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}
