//! Orbit camera: yaw and pitch about a target, Y always up.
//!
//! Pitch is clamped short of the poles, so the view never flips and the
//! look-at basis never degenerates (no NaN however the user drags).

use gfxlab_core::Aabb;
use glam::{Mat4, Vec2, Vec3, camera::rh};

/// Highest pitch, a little short of straight up/down (radians).
const PITCH_LIMIT: f32 = 1.55;
const MIN_DISTANCE: f32 = 1e-3;
const MAX_DISTANCE: f32 = 1e6;

/// A ray in world space (origin and unit direction).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldRay {
    pub origin: Vec3,
    pub direction: Vec3,
}

impl WorldRay {
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.direction
    }

    /// Where the ray meets the plane through `point` with `normal`, if in front.
    pub fn hit_plane(&self, point: Vec3, normal: Vec3) -> Option<Vec3> {
        let denom = self.direction.dot(normal);
        if denom.abs() < 1e-8 {
            return None;
        }
        let t = (point - self.origin).dot(normal) / denom;
        (t.is_finite() && t >= 0.0).then(|| self.at(t))
    }
}

#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrbitCamera {
    pub target: Vec3,
    /// Rotation about +Y (radians); 0 looks along −Z.
    pub yaw: f32,
    /// Elevation above the XZ plane (radians), within ±`PITCH_LIMIT`.
    pub pitch: f32,
    pub distance: f32,
    /// Vertical field of view (radians).
    pub fov_y: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self {
            target: Vec3::ZERO,
            yaw: 0.6,
            pitch: 0.45,
            distance: 5.0,
            fov_y: 40f32.to_radians(),
        }
    }
}

impl OrbitCamera {
    /// Unit vector from the target toward the eye.
    pub fn backward(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        Vec3::new(sy * cp, sp, cy * cp)
    }

    pub fn eye(&self) -> Vec3 {
        self.target + self.distance * self.backward()
    }

    /// Camera right and up vectors in world space.
    pub fn right_up(&self) -> (Vec3, Vec3) {
        let back = self.backward();
        let right = Vec3::Y.cross(back).normalize_or_zero();
        let up = back.cross(right);
        (right, up)
    }

    pub fn view_from_world(&self) -> Mat4 {
        rh::view::look_at_mat4(self.eye(), self.target, Vec3::Y)
    }

    /// Near and far planes scaled with the distance, so small and large scenes both fit.
    pub fn near_far(&self) -> (f32, f32) {
        (self.distance * 0.01, self.distance * 100.0)
    }

    /// Clip from view for wgpu's 0..1 depth.
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        let (near, far) = self.near_far();
        rh::proj::directx::perspective(self.fov_y, aspect.max(1e-3), near, far)
    }

    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        self.clip_from_view(aspect) * self.view_from_world()
    }

    /// Rotate by a drag of `delta` pixels.
    pub fn orbit(&mut self, delta: Vec2) {
        const RADIANS_PER_PIXEL: f32 = 0.01;
        if !delta.is_finite() {
            return;
        }
        self.yaw = (self.yaw - delta.x * RADIANS_PER_PIXEL).rem_euclid(std::f32::consts::TAU);
        self.pitch = (self.pitch + delta.y * RADIANS_PER_PIXEL).clamp(-PITCH_LIMIT, PITCH_LIMIT);
    }

    /// Move the target so the scene follows a drag of `delta` pixels in a
    /// viewport `height_px` tall.
    pub fn pan(&mut self, delta: Vec2, height_px: f32) {
        if !delta.is_finite() || height_px <= 0.0 {
            return;
        }
        let world_per_px = 2.0 * self.distance * (self.fov_y * 0.5).tan() / height_px;
        let (right, up) = self.right_up();
        self.target += (-delta.x * right + delta.y * up) * world_per_px;
        self.distance = self.distance.max(Self::distance_floor(self.target));
    }

    /// Zoom by `factor` (< 1 moves closer), keeping `toward` (a point on the
    /// focal plane under the cursor) fixed on screen.
    pub fn zoom_toward(&mut self, factor: f32, toward: Option<Vec3>) {
        if !factor.is_finite() || factor <= 0.0 {
            return;
        }
        let new_distance = (self.distance * factor)
            .clamp(MIN_DISTANCE, MAX_DISTANCE)
            .max(Self::distance_floor(self.target));
        let applied = new_distance / self.distance;
        if let Some(point) = toward.filter(|p| p.is_finite()) {
            self.target += (point - self.target) * (1.0 - applied);
        }
        self.distance = new_distance;
    }

    /// Keep the orientation; move so the box fills the view.
    pub fn frame(&mut self, bounds: &Aabb, aspect: f32) {
        self.frame_sphere(bounds.center(), bounds.radius(), aspect);
    }

    /// Keep the orientation; move so a ball of `radius` about `centre` fills
    /// the view of width/height `aspect` (the narrower field of view decides).
    pub fn frame_sphere(&mut self, centre: Vec3, radius: f32, aspect: f32) {
        let radius = radius.max(1e-3);
        if !radius.is_finite() || !centre.is_finite() {
            return;
        }
        let half_vertical = self.fov_y * 0.5;
        let half_horizontal = (half_vertical.tan() * aspect.clamp(1e-3, 1e3)).atan();
        let half = half_vertical.min(half_horizontal);
        self.target = centre;
        self.distance = (radius / half.sin() * 1.1)
            .clamp(MIN_DISTANCE, MAX_DISTANCE)
            .max(Self::distance_floor(centre));
    }

    /// The default orientation, framed on the ball (centre, radius).
    pub fn reset(&mut self, ball: Option<(Vec3, f32)>, aspect: f32) {
        *self = Self::default();
        if let Some((centre, radius)) = ball {
            self.frame_sphere(centre, radius, aspect);
        }
    }

    /// The world-space ray through a pixel position (`uv` in 0..1 across the
    /// viewport, origin top-left).
    pub fn ray_through(&self, uv: Vec2, aspect: f32) -> WorldRay {
        let ndc = Vec2::new(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0);
        let tan = (self.fov_y * 0.5).tan();
        let (right, up) = self.right_up();
        let forward = -self.backward();
        let direction =
            (forward + right * ndc.x * tan * aspect + up * ndc.y * tan).normalize_or_zero();
        WorldRay {
            origin: self.eye(),
            direction,
        }
    }

    /// Replace non-finite or out-of-range values (e.g. from a corrupt saved
    /// state) with defaults.
    #[must_use]
    pub fn sanitized(self) -> Self {
        let d = Self::default();
        let sane = Self {
            target: if self.target.is_finite() {
                self.target
            } else {
                d.target
            },
            yaw: if self.yaw.is_finite() {
                self.yaw
            } else {
                d.yaw
            },
            pitch: if self.pitch.is_finite() {
                self.pitch.clamp(-PITCH_LIMIT, PITCH_LIMIT)
            } else {
                d.pitch
            },
            distance: if self.distance.is_finite() {
                self.distance.clamp(MIN_DISTANCE, MAX_DISTANCE)
            } else {
                d.distance
            },
            fov_y: if self.fov_y.is_finite() && (0.1..3.0).contains(&self.fov_y) {
                self.fov_y
            } else {
                d.fov_y
            },
        };
        Self {
            distance: sane.distance.max(Self::distance_floor(sane.target)),
            ..sane
        }
    }

    /// The smallest distance at which the eye stays apart from the target in
    /// f32 (far from the origin a tiny distance rounds the eye onto the
    /// target and the view matrix becomes NaN).
    fn distance_floor(target: Vec3) -> f32 {
        target.abs().max_element() * 1e-5
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orbit_never_flips_or_goes_nan_at_the_poles() {
        let mut camera = OrbitCamera::default();
        for _ in 0..1000 {
            camera.orbit(Vec2::new(3.0, 50.0));
            let view = camera.view_from_world();
            assert!(view.is_finite());
            let (_, up) = camera.right_up();
            assert!(up.y > 0.0, "camera up must stay above the horizon: {up}");
        }
        assert!((camera.pitch - PITCH_LIMIT).abs() < 1e-6);
        for _ in 0..1000 {
            camera.orbit(Vec2::new(-7.0, -50.0));
        }
        assert!((camera.pitch + PITCH_LIMIT).abs() < 1e-6);
        assert!(camera.view_from_world().is_finite());
    }

    #[test]
    fn centre_ray_points_at_the_target() {
        let camera = OrbitCamera::default();
        let ray = camera.ray_through(Vec2::splat(0.5), 1.6);
        let to_target = (camera.target - ray.origin).normalize();
        assert!(ray.direction.dot(to_target) > 0.999_99);
    }

    #[test]
    fn projected_ray_points_land_on_their_pixel() {
        let camera = OrbitCamera::default();
        let aspect = 1.5;
        let clip_from_world = camera.clip_from_world(aspect);
        let uv = Vec2::new(0.2, 0.7);
        let ray = camera.ray_through(uv, aspect);
        let p = clip_from_world.project_point3(ray.at(3.0));
        let back = Vec2::new((p.x + 1.0) * 0.5, (1.0 - p.y) * 0.5);
        assert!((back - uv).length() < 1e-4, "{back} vs {uv}");
    }

    #[test]
    fn zoom_toward_keeps_the_point_under_the_cursor() {
        let mut camera = OrbitCamera::default();
        let aspect = 1.0;
        let uv = Vec2::new(0.8, 0.3);
        let ray = camera.ray_through(uv, aspect);
        let point = ray
            .hit_plane(camera.target, camera.backward())
            .expect("ray meets the focal plane");
        camera.zoom_toward(0.5, Some(point));
        let p = camera.clip_from_world(aspect).project_point3(point);
        let back = Vec2::new((p.x + 1.0) * 0.5, (1.0 - p.y) * 0.5);
        assert!((back - uv).length() < 1e-4, "{back} vs {uv}");
    }

    #[test]
    fn frame_fits_the_box() {
        let mut camera = OrbitCamera::default();
        let bounds = Aabb {
            min: Vec3::splat(9.0),
            max: Vec3::splat(11.0),
        };
        camera.frame(&bounds, 1.5);
        assert_eq!(camera.target, Vec3::splat(10.0));
        let radius = bounds.radius();
        assert!(camera.distance * (camera.fov_y * 0.5).sin() >= radius);
        // A tall, narrow view backs off further: the horizontal field decides.
        let wide = camera.distance;
        camera.frame(&bounds, 0.5);
        let half_horizontal = ((camera.fov_y * 0.5).tan() * 0.5).atan();
        assert!(camera.distance > wide);
        assert!(camera.distance * half_horizontal.sin() >= radius);
    }

    #[test]
    fn a_tiny_ball_or_a_pan_far_from_the_origin_keeps_the_view_finite() {
        // A mesh collapsed to a point far out (radius 0) is framed with the
        // eye still apart from the target in f32.
        let far = Vec3::new(10_504.871, 49.442_825, 322.391_5);
        let mut camera = OrbitCamera {
            pitch: -1.55,
            yaw: 4.721_289,
            ..OrbitCamera::default()
        };
        camera.frame_sphere(far, 0.0, 0.4);
        for aspect in [0.5, 1.0, 2.0] {
            assert!(camera.clip_from_world(aspect).is_finite(), "{camera:?}");
        }
        // Zoomed right in near the origin, looking almost straight down,
        // then panned far out.
        let mut camera = OrbitCamera {
            distance: 1e-3,
            pitch: -1.55,
            ..OrbitCamera::default()
        };
        for _ in 0..200 {
            camera.pan(Vec2::new(1e6, 0.0), 100.0);
        }
        assert!(camera.target.length() > 1e3, "{camera:?}");
        assert!(camera.clip_from_world(1.0).is_finite(), "{camera:?}");
    }

    #[test]
    fn sanitized_replaces_garbage() {
        let camera = OrbitCamera {
            target: Vec3::NAN,
            yaw: f32::INFINITY,
            pitch: 10.0,
            distance: -1.0,
            fov_y: f32::NAN,
        }
        .sanitized();
        assert!(camera.view_from_world().is_finite());
        assert!(camera.pitch <= PITCH_LIMIT);
        assert!(camera.distance > 0.0);
    }
}
