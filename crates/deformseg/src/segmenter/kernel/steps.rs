//! The automatic method's optional steps, by name, and its settings without them: what
//! `--auto-without` (the CLI) and `auto_without` (the Python package) leave out, for
//! ablations, and for an input where a step misleads (docs/method.md describes each step
//! under its number).
//!
//! Each step is one switch of [`KernelParams`]. The learned numbers (the penalties, the
//! transition share) are not steps. A transition share of 0 would make the settings look set
//! by hand, and a mesh of rigid parts would then lose the rotation's learned penalties
//! ([`KernelParams::for_rigid_parts`]). `--auto-penalty` and `--auto-smoothing` set those
//! numbers instead.

use super::KernelParams;

/// A step of the automatic method that can be left out; in JSON, its [`Step::name`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    /// Step 0: a mesh of rigid parts, asked for strain by default, is segmented on the
    /// rotation descriptor ([`KernelParams::rotation_for_rigid_parts`]).
    RigidParts,
    /// Step 5's second half: after the transitions are folded, boundaries that do not pay
    /// the per-segment penalty are dropped ([`KernelParams::unpaid_boundaries`]).
    Unpaid,
    /// Step 6: boundaries that pass through rest move to it
    /// ([`KernelParams::rest_placement`]). The test of rest, which chooses the pass, stays.
    Rest,
    /// Step 7: the second pass of a sequence asked for strain by default reads strain and
    /// rotation together ([`KernelParams::rotation_off_rest`]); without it, strain alone.
    SecondPassRotation,
    /// Step 7: of that second pass on strain and rotation and one on strain alone, the one
    /// whose boundaries are more strongly supported is kept
    /// ([`KernelParams::strain_when_stronger`]); without it, strain and rotation always.
    StrainWhenStronger,
    /// Step 10: clips back to back get their cuts for boundaries
    /// ([`KernelParams::clips_at_cuts`]).
    Cuts,
    /// Step 11: the second pass's boundaries in a blend between two holds move to its
    /// middle ([`KernelParams::blend_placement`]).
    Blends,
    /// Step 12: the second pass's segments that hold a pose and oscillate about it are split
    /// where the oscillation begins or ends ([`KernelParams::hold_oscillation`]).
    HoldOscillation,
    /// Step 13: the second pass's boundaries with a hold on one side only are placed as far
    /// from the hold as the sequence's blends between holds place their middles
    /// ([`KernelParams::hold_edge_placement`]).
    HoldEdges,
}

impl Step {
    /// Every step, in the order the method takes them.
    pub const ALL: [Step; 9] = [
        Step::RigidParts,
        Step::Unpaid,
        Step::Rest,
        Step::SecondPassRotation,
        Step::StrainWhenStronger,
        Step::Cuts,
        Step::Blends,
        Step::HoldOscillation,
        Step::HoldEdges,
    ];

    /// The step's name, as `--auto-without` takes it and the JSON's `auto.without` gives it.
    pub fn name(self) -> &'static str {
        match self {
            Step::RigidParts => "rigid-parts",
            Step::Unpaid => "unpaid",
            Step::Rest => "rest",
            Step::SecondPassRotation => "second-pass-rotation",
            Step::StrainWhenStronger => "strain-when-stronger",
            Step::Cuts => "cuts",
            Step::Blends => "blends",
            Step::HoldOscillation => "hold-oscillation",
            Step::HoldEdges => "hold-edges",
        }
    }

    /// The step called `name`, if any.
    ///
    /// ```
    /// use deformseg::segmenter::kernel::steps::Step;
    /// assert_eq!(Step::parse("blends"), Some(Step::Blends));
    /// assert_eq!(Step::parse("transitions"), None);
    /// ```
    pub fn parse(name: &str) -> Option<Step> {
        Step::ALL.into_iter().find(|step| step.name() == name)
    }

    /// The step called `name`, or the message that says which names there are: the one the
    /// CLI's `--auto-without` and Python's `auto_without` both give.
    ///
    /// ```
    /// use deformseg::segmenter::kernel::steps::Step;
    /// assert_eq!(Step::named("rest"), Ok(Step::Rest));
    /// assert_eq!(
    ///     Step::named("fold").unwrap_err(),
    ///     "expected one of rigid-parts, unpaid, rest, second-pass-rotation, \
    ///      strain-when-stronger, cuts, blends, hold-oscillation, hold-edges, got \"fold\""
    /// );
    /// ```
    pub fn named(name: &str) -> Result<Step, String> {
        Step::parse(name).ok_or_else(|| {
            let names: Vec<&str> = Step::ALL.iter().map(|step| step.name()).collect();
            format!("expected one of {}, got {name:?}", names.join(", "))
        })
    }
}

impl serde::Serialize for Step {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

impl KernelParams {
    /// These settings with `step` left out, every other setting as it was.
    ///
    /// ```
    /// use deformseg::segmenter::kernel::{KernelParams, steps::Step};
    /// let without = KernelParams::default().without(Step::Blends);
    /// assert!(!without.blend_placement);
    /// assert_eq!(without.left_out(), vec![Step::Blends]);
    /// assert!(KernelParams::default().left_out().is_empty());
    /// ```
    pub fn without(self, step: Step) -> Self {
        let mut params = self;
        *params.switch(step) = false;
        params
    }

    /// These settings with every one of `steps` left out (what `--auto-without` asks).
    pub fn without_all(self, steps: impl IntoIterator<Item = Step>) -> Self {
        steps.into_iter().fold(self, Self::without)
    }

    /// The steps these settings leave out, in [`Step::ALL`]'s order.
    pub fn left_out(&self) -> Vec<Step> {
        let mut params = *self;
        Step::ALL
            .into_iter()
            .filter(|&step| !*params.switch(step))
            .collect()
    }

    /// The switch of `step`.
    fn switch(&mut self, step: Step) -> &mut bool {
        match step {
            Step::RigidParts => &mut self.rotation_for_rigid_parts,
            Step::Unpaid => &mut self.unpaid_boundaries,
            Step::Rest => &mut self.rest_placement,
            Step::SecondPassRotation => &mut self.rotation_off_rest,
            Step::StrainWhenStronger => &mut self.strain_when_stronger,
            Step::Cuts => &mut self.clips_at_cuts,
            Step::Blends => &mut self.blend_placement,
            Step::HoldOscillation => &mut self.hold_oscillation,
            Step::HoldEdges => &mut self.hold_edge_placement,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_step_s_name_parses_back_to_it() {
        for step in Step::ALL {
            assert_eq!(Step::parse(step.name()), Some(step));
        }
        assert_eq!(Step::parse("Rest"), None);
    }

    #[test]
    fn leaving_out_a_step_turns_off_its_switch_alone() {
        for step in Step::ALL {
            let without = KernelParams::default().without(step);
            assert_eq!(without.left_out(), vec![step]);
            assert_eq!(without.without(step), without);
        }
        let none = KernelParams::default().without_all(Step::ALL);
        assert_eq!(none.left_out(), Step::ALL.to_vec());
    }

    #[test]
    fn a_step_s_json_is_its_name() {
        for step in Step::ALL {
            let json = serde_json::to_value(step).unwrap();
            assert_eq!(json, serde_json::Value::from(step.name()));
        }
    }

    #[test]
    fn leaving_out_steps_keeps_the_learned_numbers_for_rigid_parts() {
        // A switch is no learned number: a mesh of rigid parts still gets the rotation's.
        let without = KernelParams::default().without(Step::Blends);
        let rotation = KernelParams::default().for_rigid_parts();
        let rigid = without.for_rigid_parts();
        assert_eq!(rigid.off_rest, rotation.off_rest);
        assert_eq!(rigid.transition_ratio, rotation.transition_ratio);
        assert!(!rigid.blend_placement);
    }
}
