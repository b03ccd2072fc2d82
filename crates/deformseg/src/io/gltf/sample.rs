//! Sampling an animation channel at a time, exactly as the glTF 2.0 specification defines
//! its interpolation modes (§3.11 and Appendix C): STEP, LINEAR (spherical linear for
//! rotations) and CUBICSPLINE (cubic Hermite, with in- and out-tangents per key, scaled by the
//! key interval). Before the first key the first value holds; after the last, the last.

/// How values between keys are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// The value of the last key at or before the time.
    Step,
    /// Linear, or spherical linear for rotations.
    Linear,
    /// Cubic Hermite spline: outputs are (in-tangent, value, out-tangent) triples.
    CubicSpline,
}

/// One channel's keys: `times` (strictly increasing, seconds) and `values` (for each key,
/// `width` components, or 3 × `width` for a cubic spline).
#[derive(Debug, Clone)]
pub struct Keys {
    /// Key times in seconds.
    pub times: Vec<f64>,
    /// Flattened key outputs.
    pub values: Vec<f64>,
    /// Components per value: 3 (translation, scale), 4 (rotation) or the morph target count.
    pub width: usize,
    /// The interpolation mode.
    pub interpolation: Interpolation,
    /// Whether values are unit quaternions (x, y, z, w).
    pub rotation: bool,
}

impl Keys {
    /// The value of key `k` (for a cubic spline, the middle element of its triple).
    fn value(&self, k: usize) -> &[f64] {
        let w = self.width;
        match self.interpolation {
            Interpolation::CubicSpline => &self.values[(3 * k + 1) * w..(3 * k + 2) * w],
            _ => &self.values[k * w..(k + 1) * w],
        }
    }

    fn in_tangent(&self, k: usize) -> &[f64] {
        &self.values[3 * k * self.width..(3 * k + 1) * self.width]
    }

    fn out_tangent(&self, k: usize) -> &[f64] {
        &self.values[(3 * k + 2) * self.width..(3 * k + 3) * self.width]
    }

    /// The channel's value at time `t`, written into `out` (`width` components).
    pub fn sample(&self, t: f64, out: &mut [f64]) {
        let last = self.times.len() - 1;
        if t <= self.times[0] || last == 0 {
            out.copy_from_slice(self.value(0));
        } else if t >= self.times[last] {
            out.copy_from_slice(self.value(last));
        } else {
            // The key interval [t_k, t_k+1) holding t.
            let k = self.times.partition_point(|&time| time <= t) - 1;
            let interval = self.times[k + 1] - self.times[k];
            let s = (t - self.times[k]) / interval;
            match self.interpolation {
                Interpolation::Step => out.copy_from_slice(self.value(k)),
                Interpolation::Linear if self.rotation => {
                    slerp(self.value(k), self.value(k + 1), s, out)
                }
                Interpolation::Linear => {
                    for ((o, a), b) in out.iter_mut().zip(self.value(k)).zip(self.value(k + 1)) {
                        *o = (1.0 - s) * a + s * b;
                    }
                }
                Interpolation::CubicSpline => self.hermite(k, s, interval, out),
            }
        }
        if self.rotation {
            normalise(out);
        }
    }

    /// p(s) = (2s³ − 3s² + 1) v_k + t_d (s³ − 2s² + s) b_k + (−2s³ + 3s²) v_k+1
    /// + t_d (s³ − s²) a_k+1, with b the out-tangents and a the in-tangents.
    fn hermite(&self, k: usize, s: f64, interval: f64, out: &mut [f64]) {
        let (s2, s3) = (s * s, s * s * s);
        let weights = [
            2.0 * s3 - 3.0 * s2 + 1.0,
            interval * (s3 - 2.0 * s2 + s),
            -2.0 * s3 + 3.0 * s2,
            interval * (s3 - s2),
        ];
        let (v0, b0, v1, a1) = (
            self.value(k),
            self.out_tangent(k),
            self.value(k + 1),
            self.in_tangent(k + 1),
        );
        for (i, o) in out.iter_mut().enumerate() {
            *o = weights[0] * v0[i] + weights[1] * b0[i] + weights[2] * v1[i] + weights[3] * a1[i];
        }
    }
}

/// Spherical linear interpolation of unit quaternions along the shorter arc, as in the
/// specification's Appendix C; nearly parallel quaternions are interpolated linearly.
pub fn slerp(a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
    let mut dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    let sign = if dot < 0.0 { -1.0 } else { 1.0 };
    dot *= sign;
    let (wa, wb) = if dot > 0.9995 {
        (1.0 - t, t)
    } else {
        let angle = dot.clamp(-1.0, 1.0).acos();
        let sine = angle.sin();
        (((1.0 - t) * angle).sin() / sine, (t * angle).sin() / sine)
    };
    for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
        *o = wa * x + wb * sign * y;
    }
}

fn normalise(q: &mut [f64]) {
    let length = q.iter().map(|c| c * c).sum::<f64>().sqrt();
    if length > 0.0 && length.is_finite() {
        q.iter_mut().for_each(|c| *c /= length);
    } else {
        q.copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys(interpolation: Interpolation, values: Vec<f64>, width: usize) -> Keys {
        Keys {
            times: vec![0.0, 1.0, 3.0],
            values,
            width,
            interpolation,
            rotation: false,
        }
    }

    #[test]
    fn step_holds_the_earlier_key() {
        let k = keys(Interpolation::Step, vec![1.0, 5.0, 9.0], 1);
        let mut out = [0.0];
        for (t, want) in [
            (-1.0, 1.0),
            (0.5, 1.0),
            (1.0, 5.0),
            (2.9, 5.0),
            (3.0, 9.0),
            (7.0, 9.0),
        ] {
            k.sample(t, &mut out);
            assert_eq!(out[0], want, "t = {t}");
        }
    }

    #[test]
    fn linear_interpolates_within_each_interval() {
        let k = keys(Interpolation::Linear, vec![1.0, 5.0, 9.0], 1);
        let mut out = [0.0];
        k.sample(0.25, &mut out);
        assert_eq!(out[0], 2.0);
        k.sample(2.0, &mut out);
        assert_eq!(out[0], 7.0);
    }

    #[test]
    fn cubic_spline_matches_the_hermite_formula_by_hand() {
        // Keys at t = 0, 1, 3 with values 0, 1, 0; out-tangent of key 0 is 2, in-tangent of
        // key 1 is −1. At s = 0.5 of [0, 1]: 0.5·0 + 1·(0.125 − 0.5 + 0.5)·2
        // + 0.5·1 + 1·(0.125 − 0.25)·(−1) = 0.25 + 0.5 + 0.125 = 0.875.
        let values = vec![9.0, 0.0, 2.0, -1.0, 1.0, 7.0, 4.0, 0.0, 4.0];
        let k = keys(Interpolation::CubicSpline, values, 1);
        let mut out = [0.0];
        k.sample(0.5, &mut out);
        assert!((out[0] - 0.875).abs() < 1e-15, "{}", out[0]);
        k.sample(1.0, &mut out);
        assert_eq!(out[0], 1.0);
    }

    #[test]
    fn slerp_takes_the_shorter_arc_at_constant_speed() {
        let half = std::f64::consts::FRAC_1_SQRT_2;
        // Identity to 90° about z; the second given with flipped sign (same rotation).
        let (a, b) = ([0.0, 0.0, 0.0, 1.0], [0.0, 0.0, -half, -half]);
        let mut out = [0.0; 4];
        slerp(&a, &b, 0.5, &mut out);
        let angle = std::f64::consts::PI / 8.0; // half of 45°
        let want = [0.0, 0.0, angle.sin(), angle.cos()];
        for (o, w) in out.iter().zip(want) {
            assert!((o - w).abs() < 1e-12, "{out:?}");
        }
    }
}
