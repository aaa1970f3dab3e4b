//! The error model of the simulated robot, and the small seeded generator it draws from.
//!
//! Three kinds of error, after the classic split of odometry errors into systematic
//! and non-systematic ones (Borenstein and Feng's UMBmark):
//!
//! - **systematic**: each wheel's true radius and the true axle length differ from the
//!   nominal ones the odometry uses. They are drawn once per run, as
//!   `nominal · (1 + σ · N(0, 1))`, so a seed stands for one robot with its own
//!   calibration error;
//! - **random wheel slip**: every stretch `s` a wheel rolls moves its contact point by
//!   `s + ε` with `ε ~ N(0, k² · |s|)`, so the slip's variance grows linearly with the
//!   distance travelled (Chong and Kleeman's model of non-systematic error);
//! - **camera**: the overhead camera that locates the robot for a replan measures its
//!   position with `N(0, σ²)` error per axis and its heading with `N(0, σ²)` error.
//!
//! The numbers of the presets are chosen defaults, not measurements: they give an
//! e-puck-sized robot a drift of centimetres over a few metres, which is what makes
//! replanning matter. [`Noise::NONE`] is the ideal robot.
//!
//! On top of the random model, [`Slip`] events inject a known disturbance at a given
//! time (a kick, a slippery patch), for tests and what-if runs.

use crate::error::Error;

/// Parameters of the error model; every value is a standard deviation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Noise {
    /// `k` of the random wheel slip, in √m: after a wheel rolled `d` metres its slip has
    /// a standard deviation of `k · √d` metres.
    pub slip: f64,
    /// Relative standard deviation of each wheel's true radius (0.0025 is 0.25 %).
    pub wheel_radius: f64,
    /// Relative standard deviation of the true axle length.
    pub axle: f64,
    /// Standard deviation of the camera's position fix along each axis, metres.
    pub camera_position: f64,
    /// Standard deviation of the camera's heading fix, radians.
    pub camera_heading: f64,
}

impl Noise {
    /// The ideal robot: no slip, exact wheels and axle, an exact camera.
    pub const NONE: Noise = Noise {
        slip: 0.0,
        wheel_radius: 0.0,
        axle: 0.0,
        camera_position: 0.0,
        camera_heading: 0.0,
    };

    /// The default model (`medium`): slip k = 0.002 √m (2 mm after a metre), wheel radii
    /// 0.25 % (±0.05 mm on the e-puck's 20.5 mm), axle 1 % (the width of a tyre's contact
    /// patch makes the e-puck's 52 mm uncertain by about a millimetre), camera 2 mm and
    /// 1°. Chosen defaults, not measured.
    pub const MEDIUM: Noise = Noise {
        slip: 0.002,
        wheel_radius: 0.0025,
        axle: 0.01,
        camera_position: 0.002,
        camera_heading: std::f64::consts::PI / 180.0,
    };

    /// The names of the presets, mildest first.
    pub const PRESETS: [&'static str; 4] = ["none", "low", "medium", "high"];

    /// A preset by name: `none`, `low` (half of `medium`), `medium` (the default) or
    /// `high` (twice `medium`).
    ///
    /// # Errors
    /// [`Error::Parameter`] for another name.
    pub fn preset(name: &str) -> Result<Noise, Error> {
        let factor = match name.trim().to_ascii_lowercase().as_str() {
            "none" => 0.0,
            "low" => 0.5,
            "medium" | "default" => 1.0,
            "high" => 2.0,
            _ => {
                return Err(Error::Parameter(format!(
                    "unknown noise model {name:?}; valid models: {}",
                    Noise::PRESETS.join(", ")
                )))
            }
        };
        Ok(Noise::MEDIUM.scaled(factor))
    }

    /// Every deviation times `factor`.
    pub fn scaled(self, factor: f64) -> Noise {
        Noise {
            slip: self.slip * factor,
            wheel_radius: self.wheel_radius * factor,
            axle: self.axle * factor,
            camera_position: self.camera_position * factor,
            camera_heading: self.camera_heading * factor,
        }
    }

    /// Checks that every deviation is finite, not negative, and the relative ones below
    /// 0.2 (a wheel 20 % off is a different robot).
    ///
    /// # Errors
    /// [`Error::Parameter`] naming the bad value.
    pub fn validate(&self) -> Result<(), Error> {
        let values = [
            ("slip", self.slip, f64::INFINITY),
            ("wheel radius error", self.wheel_radius, 0.2),
            ("axle error", self.axle, 0.2),
            ("camera position error", self.camera_position, f64::INFINITY),
            ("camera heading error", self.camera_heading, f64::INFINITY),
        ];
        for (name, value, limit) in values {
            if !(value.is_finite() && value >= 0.0 && value < limit) {
                return Err(Error::Parameter(format!(
                    "{name} must be a finite standard deviation, at least 0{}, not {value}",
                    if limit.is_finite() {
                        format!(" and below {limit}")
                    } else {
                        String::new()
                    }
                )));
            }
        }
        Ok(())
    }
}

impl Default for Noise {
    fn default() -> Self {
        Noise::MEDIUM
    }
}

/// A disturbance injected at a known time: the robot's true pose jumps by
/// `(dx, dy, dtheta)` (map frame, metres and radians) while its encoders notice nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slip {
    /// Simulated time, seconds; applied at the first control step at or after it.
    pub time: f64,
    /// Shift along x (the columns), metres.
    pub dx: f64,
    /// Shift along y (the rows, downwards in the map image), metres.
    pub dy: f64,
    /// Turn, radians, from +x towards +y.
    pub dtheta: f64,
}

/// xoshiro256++ seeded through SplitMix64: small, fast, and the same stream on every
/// platform for a seed.
#[derive(Clone, Debug)]
pub struct Rng {
    state: [u64; 4],
}

impl Rng {
    /// The generator of `seed`.
    pub fn new(seed: u64) -> Rng {
        let mut mix = seed;
        let mut next = || {
            mix = mix.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = mix;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        };
        Rng {
            state: [next(), next(), next(), next()],
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.state;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// A uniform number in `(0, 1)`: never 0, so its logarithm is finite.
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal number (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let radius = (-2.0 * self.uniform().ln()).sqrt();
        let angle = std::f64::consts::TAU * self.uniform();
        radius * angle.cos()
    }
}

/// Independent streams of one seed, so that changing one kind of error leaves the draws
/// of the others as they were.
#[derive(Clone, Debug)]
pub struct Streams {
    /// Wheel radii and axle.
    pub robot: Rng,
    /// Wheel slip.
    pub slip: Rng,
    /// Camera fixes.
    pub camera: Rng,
}

impl Streams {
    /// The streams of `seed`.
    pub fn new(seed: u64) -> Streams {
        Streams {
            robot: Rng::new(seed ^ 0x0000_0000_0000_0001),
            slip: Rng::new(seed ^ 0x5151_5151_0000_0002),
            camera: Rng::new(seed ^ 0xCA3E_7A00_0000_0003),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_seed_gives_the_same_stream() {
        let (mut a, mut b) = (Rng::new(7), Rng::new(7));
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        assert_ne!(Rng::new(7).next_u64(), Rng::new(8).next_u64());
    }

    #[test]
    fn normal_numbers_have_unit_spread() {
        let mut rng = Rng::new(1);
        let count = 200_000;
        let draws: Vec<f64> = (0..count).map(|_| rng.normal()).collect();
        let mean = draws.iter().sum::<f64>() / count as f64;
        let variance = draws.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / count as f64;
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((variance - 1.0).abs() < 0.01, "{variance}");
        let uniform: Vec<f64> = (0..1000).map(|_| rng.uniform()).collect();
        assert!(uniform.iter().all(|&u| u > 0.0 && u < 1.0));
    }

    #[test]
    fn presets_scale_the_medium_model() {
        assert_eq!(Noise::preset("none").unwrap(), Noise::NONE);
        assert_eq!(Noise::preset("Medium").unwrap(), Noise::MEDIUM);
        assert_eq!(Noise::preset("high").unwrap().slip, 0.004);
        assert!(Noise::preset("wild")
            .unwrap_err()
            .to_string()
            .contains("none, low"));
        let bad = Noise {
            axle: 0.5,
            ..Noise::MEDIUM
        };
        assert!(bad.validate().is_err());
        assert!(Noise::MEDIUM.validate().is_ok());
    }
}
