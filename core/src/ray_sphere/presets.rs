//! Ready-made scenes, one per case of the exam's if-chain.

use serde::{Deserialize, Serialize};

use super::{Case, RaySphereQuery};
use glam::DVec3;

/// Ready-made scenes for the app, one per case plus the tangent and the far
/// sphere that breaks textbook `f32`. All use small integers (exact in
/// `f32`), so every solver gets exactly the case the name says, except
/// [`Preset::FarTinySphere`] in textbook `f32`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Preset {
    /// `E = (0, 0, −5)`, `D = +Z`, `C = 0`, `r = 2`: roots 3 and 7, hit at
    /// `(0, 0, −2)`.
    OutsideHit,
    /// `E = (0, 0, −1)`, `D = +Z`, `C = 0`, `r = 2`: roots −1 and 3, the ray
    /// leaves at `(0, 0, 2)`.
    InsideHit,
    /// `E = (0, 3, −5)`, `D = +Z`, `C = 0`, `r = 2`: the line passes 3 from
    /// the centre; discriminant −20.
    Miss,
    /// `E = (0, 0, 5)`, `D = +Z`, `C = 0`, `r = 2`: roots −7 and −3.
    Behind,
    /// `E = (0, 2, −5)`, `D = +Z`, `C = 0`, `r = 2`: discriminant exactly 0,
    /// double root 5, grazing at `(0, 2, 0)`.
    Tangent,
    /// `E = 0`, `D = +Z`, `C = (0, 0, 4100)`, `r = 1`: roots 4099 and 4101;
    /// textbook `f32` sees a false tangent at 4100.
    FarTinySphere,
}

impl Preset {
    /// Every preset, in menu order.
    pub const ALL: [Preset; 6] = [
        Preset::OutsideHit,
        Preset::InsideHit,
        Preset::Miss,
        Preset::Behind,
        Preset::Tangent,
        Preset::FarTinySphere,
    ];

    /// The scene.
    pub fn query(self) -> RaySphereQuery {
        let (eye, centre, radius) = match self {
            Preset::OutsideHit => (DVec3::new(0.0, 0.0, -5.0), DVec3::ZERO, 2.0),
            Preset::InsideHit => (DVec3::new(0.0, 0.0, -1.0), DVec3::ZERO, 2.0),
            Preset::Miss => (DVec3::new(0.0, 3.0, -5.0), DVec3::ZERO, 2.0),
            Preset::Behind => (DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, 2.0),
            Preset::Tangent => (DVec3::new(0.0, 2.0, -5.0), DVec3::ZERO, 2.0),
            Preset::FarTinySphere => (DVec3::ZERO, DVec3::new(0.0, 0.0, 4100.0), 1.0),
        };
        RaySphereQuery {
            eye,
            direction: DVec3::Z,
            centre,
            radius,
        }
    }

    /// A title for menus.
    pub fn title(self) -> &'static str {
        match self {
            Preset::OutsideHit => "Eye outside: the ray hits the sphere",
            Preset::InsideHit => "Eye inside the sphere",
            Preset::Miss => "The ray misses the sphere",
            Preset::Behind => "The sphere is behind the eye",
            Preset::Tangent => "The ray grazes the sphere (tangent)",
            Preset::FarTinySphere => "Far tiny sphere (4100 radii away)",
        }
    }

    /// Short name: "outside", "inside", "miss", "behind", "tangent" or
    /// "far".
    pub fn id(self) -> &'static str {
        match self {
            Preset::OutsideHit => "outside",
            Preset::InsideHit => "inside",
            Preset::Miss => "miss",
            Preset::Behind => "behind",
            Preset::Tangent => "tangent",
            Preset::FarTinySphere => "far",
        }
    }

    /// The preset with this [`Preset::id`] (ASCII case ignored).
    pub fn from_id(id: &str) -> Option<Self> {
        Preset::ALL
            .into_iter()
            .find(|p| p.id().eq_ignore_ascii_case(id))
    }

    /// The case the exact (`f64`) answer falls into.
    pub fn expected_case(self) -> Case {
        match self {
            Preset::OutsideHit | Preset::Tangent | Preset::FarTinySphere => Case::Outside,
            Preset::InsideHit => Case::Inside,
            Preset::Miss => Case::Miss,
            Preset::Behind => Case::Behind,
        }
    }
}
