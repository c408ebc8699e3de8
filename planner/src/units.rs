//! Length units of a shape's coordinates, and the one table that says what they mean.
//!
//! Every conversion the planner makes from a unit name — metres per unit for the physics
//! replay's scale, units per centimetre for the resolution experiment, the default sensor
//! resolution of the paper's τ rule — reads [`Units`], so a new unit is added in one place.

use serde::{Serialize, Serializer};
use std::fmt;

/// What a unit name is known to mean.
struct Known {
    name: &'static str,
    /// Metres per unit (`None`: not a metric length).
    metres: Option<f64>,
    /// Pixels per unit the paper's τ rule assumes when no resolution is given: a Kinect
    /// (`fx = 525 px`) seeing the object from 1 m gives 525 px/m; a pixel is one pixel.
    default_px: f64,
}

const KNOWN: [Known; 4] = [
    Known {
        name: "m",
        metres: Some(1.0),
        default_px: 525.0,
    },
    Known {
        name: "cm",
        metres: Some(0.01),
        default_px: 5.25,
    },
    Known {
        name: "mm",
        metres: Some(0.001),
        default_px: 0.525,
    },
    Known {
        name: "px",
        metres: None,
        default_px: 1.0,
    },
];

/// The length unit of a shape (`m`, `cm`, `mm`, `px`, `em`, `unit`, or any other name, which
/// is kept and shown but carries no scale).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Units(String);

impl Units {
    /// A unit by name (any name is accepted; only the known ones carry a scale).
    pub fn new(name: &str) -> Self {
        Self(name.to_string())
    }

    /// Metres.
    pub fn metres() -> Self {
        Self::new("m")
    }

    /// Pixels.
    pub fn pixels() -> Self {
        Self::new("px")
    }

    /// The unit's name.
    pub fn as_str(&self) -> &str {
        &self.0
    }

    fn known(&self) -> Option<&'static Known> {
        KNOWN.iter().find(|k| k.name == self.0)
    }

    /// Metres per unit, for metric units.
    pub fn metres_per_unit(&self) -> Option<f64> {
        self.known().and_then(|k| k.metres)
    }

    /// Units per centimetre, for metric units (`m` → 0.01).
    pub fn per_cm(&self) -> Option<f64> {
        self.metres_per_unit().map(|m| 0.01 / m)
    }

    /// Whether the unit is the image pixel.
    pub fn is_pixels(&self) -> bool {
        self.0 == "px"
    }

    /// The sensor resolution (pixels per unit) the paper's τ rule assumes when none is given.
    pub fn default_px_per_unit(&self) -> Option<f64> {
        self.known().map(|k| k.default_px)
    }
}

impl From<&str> for Units {
    fn from(name: &str) -> Self {
        Self::new(name)
    }
}

impl fmt::Display for Units {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl Serialize for Units {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metric_units_convert_consistently() {
        assert_eq!(Units::new("m").per_cm(), Some(0.01));
        assert_eq!(Units::new("cm").per_cm(), Some(1.0));
        assert!((Units::new("mm").per_cm().unwrap() - 10.0).abs() < 1e-12);
        assert_eq!(Units::new("px").per_cm(), None);
        assert_eq!(Units::new("em").metres_per_unit(), None);
        // The τ preset's resolution is the same sensor in every metric unit: 525 px/m.
        for u in ["m", "cm", "mm"] {
            let u = Units::new(u);
            let px_per_m = u.default_px_per_unit().unwrap() / u.metres_per_unit().unwrap();
            assert!((px_per_m - 525.0).abs() < 1e-9);
        }
        assert_eq!(Units::pixels().default_px_per_unit(), Some(1.0));
        assert_eq!(Units::new("unit").default_px_per_unit(), None);
    }
}
