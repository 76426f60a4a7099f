//! The eye view: a small image ray-traced from the eye with the same
//! solvers, for the app's picture of what the eye sees.

use rayon::prelude::*;

use super::{
    Case, DVec3, MAX_IMAGE_SIZE, PI, Precision, RayError, RaySphereQuery, Solver, intersect,
    robust_normalize,
};

/// One pixel of [`render_eye_view`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EyeSample {
    /// The exam's case for this pixel's ray.
    pub case: Case,
    /// `N·L` clamped to `[0, 1]` for a hit, 0 otherwise.
    pub shade: f32,
}

/// A small ray-traced image seen from the eye.
#[derive(Clone, Debug, PartialEq)]
pub struct EyeImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height` samples, row-major, top row first.
    pub samples: Vec<EyeSample>,
}

impl EyeImage {
    /// The sample in column `x`, row `y` (row 0 at the top); `None` outside
    /// the image.
    pub fn get(&self, x: u32, y: u32) -> Option<EyeSample> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let index = y as usize * self.width as usize + x as usize;
        self.samples.get(index).copied()
    }
}

/// A pinhole camera's unit axes: forward, right, up.
fn camera_axes(direction: DVec3) -> (DVec3, DVec3, DVec3) {
    let forward = robust_normalize(direction).unwrap_or(DVec3::NEG_Z);
    let mut right = forward.cross(DVec3::Y);
    if right.length() < 1e-6 {
        // Looking straight up or down: the camera's up tips towards ±Z, as
        // it would when tilting a camera that looked along −Z.
        let up = if forward.y > 0.0 {
            DVec3::Z
        } else {
            DVec3::NEG_Z
        };
        right = forward.cross(up);
    }
    let right = right.try_normalize().unwrap_or(DVec3::X);
    let up = right.cross(forward).try_normalize().unwrap_or(DVec3::Y);
    (forward, right, up)
}

/// Eye view: a pinhole camera at `E` looking along `D`, with up = world +Y
/// (when `D` is parallel to Y, up tips to +Z looking up and −Z looking
/// down), vertical field of view `fov_y` radians, `width × height` pixels.
///
/// Each pixel's primary ray (through the pixel centre, unit length) is
/// intersected with the sphere by [`intersect`] with `solver` and
/// `precision`; the sample records the case and the shade `N·L`, with `N`
/// the exam's hit normal (outward from outside, inward from inside) and `L`
/// = `light` normalized, a world direction towards the light, clamped to
/// `[0, 1]`. A zero `light` shades everything 0. Rows are computed in
/// parallel; samples are row-major, top row first.
///
/// Fails with the errors of [`RaySphereQuery::validate`],
/// [`RayError::BadImageSize`] unless both sizes are in
/// `1 ..= MAX_IMAGE_SIZE`, [`RayError::BadFieldOfView`] unless
/// `0 < fov_y < π`, [`RayError::NonFinite`] for a non-finite `light`, and
/// [`RayError::NotRepresentable`] when a pixel's ray cannot be computed in
/// `precision`.
///
/// # Equation
///
/// For column `i`, row `j`: `x = (2(i + ½)/w − 1)·tan(fov/2)·w/h`,
/// `y = (1 − 2(j + ½)/h)·tan(fov/2)`, ray direction
/// `forward + x·right + y·up`, normalized.
pub fn render_eye_view(
    query: &RaySphereQuery,
    fov_y: f64,
    width: u32,
    height: u32,
    light: DVec3,
    solver: Solver,
    precision: Precision,
) -> Result<EyeImage, RayError> {
    query.validate()?;
    let sizes = 1..=MAX_IMAGE_SIZE;
    if !sizes.contains(&width) || !sizes.contains(&height) {
        return Err(RayError::BadImageSize);
    }
    if !(fov_y.is_finite() && fov_y > 0.0 && fov_y < PI) {
        return Err(RayError::BadFieldOfView { fov_y });
    }
    if !light.is_finite() {
        return Err(RayError::NonFinite {
            what: "light direction",
        });
    }
    let to_light = robust_normalize(light).unwrap_or(DVec3::ZERO);
    let (forward, right, up) = camera_axes(query.direction);
    let half_height = (fov_y * 0.5).tan();
    let half_width = half_height * f64::from(width) / f64::from(height);
    let (w, h) = (f64::from(width), f64::from(height));

    let blank = EyeSample {
        case: Case::Miss,
        shade: 0.0,
    };
    let mut samples = vec![blank; width as usize * height as usize];
    samples
        .par_chunks_mut(width as usize)
        .enumerate()
        .try_for_each(|(row, pixels)| -> Result<(), RayError> {
            let y = (1.0 - 2.0 * (row as f64 + 0.5) / h) * half_height;
            for (col, pixel) in pixels.iter_mut().enumerate() {
                let x = (2.0 * (col as f64 + 0.5) / w - 1.0) * half_width;
                let direction = robust_normalize(forward + x * right + y * up).unwrap_or(forward);
                let ray = RaySphereQuery {
                    direction,
                    ..*query
                };
                let found = intersect(&ray, solver, precision)?;
                let shade = found
                    .hit
                    .map_or(0.0, |hit| hit.normal.dot(to_light).clamp(0.0, 1.0) as f32);
                *pixel = EyeSample {
                    case: found.case,
                    shade,
                };
            }
            Ok(())
        })?;
    Ok(EyeImage {
        width,
        height,
        samples,
    })
}
