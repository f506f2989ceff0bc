//! Up axes. Internally Y is up; files are Y up (OBJ) or Z up (STL, PLY, 3MF).
//!
//! Turning Z up into Y up is a rotation about X, never a swap: a swap would mirror the print.

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// The axis that points up in a file: Y by default, as in OBJ and the internal frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UpAxis {
    #[default]
    Y,
    Z,
}

impl UpAxis {
    /// A point of the file, in the internal Y-up frame.
    ///
    /// ```
    /// use glam::DVec3;
    /// use printready_core::mesh::axes::UpAxis;
    /// assert_eq!(UpAxis::Z.to_internal(DVec3::new(1.0, 2.0, 3.0)), DVec3::new(1.0, 3.0, -2.0));
    /// ```
    pub fn to_internal(self, p: DVec3) -> DVec3 {
        match self {
            UpAxis::Y => p,
            UpAxis::Z => DVec3::new(p.x, p.z, -p.y),
        }
    }

    /// A point of the internal frame, in the file's axes (the inverse of [`UpAxis::to_internal`]).
    pub fn to_file(self, p: DVec3) -> DVec3 {
        match self {
            UpAxis::Y => p,
            UpAxis::Z => DVec3::new(p.x, -p.z, p.y),
        }
    }

    /// An axis-aligned box of the internal frame, `(lo, hi)`, in the file's axes.
    pub fn to_file_box(self, (lo, hi): (DVec3, DVec3)) -> (DVec3, DVec3) {
        let (a, b) = (self.to_file(lo), self.to_file(hi));
        (a.min(b), a.max(b))
    }
}

impl std::str::FromStr for UpAxis {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "y" => Ok(UpAxis::Y),
            "z" => Ok(UpAxis::Z),
            other => Err(format!("unknown up axis '{other}': use y or z")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn z_up_round_trip_is_a_rotation() {
        let p = DVec3::new(1.5, -2.0, 7.25);
        assert_eq!(UpAxis::Z.to_file(UpAxis::Z.to_internal(p)), p);
        // A rotation keeps handedness: the cross product of turned axes is the turned cross product.
        let (x, y) = (UpAxis::Z.to_internal(DVec3::X), UpAxis::Z.to_internal(DVec3::Y));
        assert_eq!(x.cross(y), UpAxis::Z.to_internal(DVec3::Z));
        // File Z becomes internal Y.
        assert_eq!(UpAxis::Z.to_internal(DVec3::Z), DVec3::Y);
    }
}
