//! The snapshot comparison still catches what matters: a one-pixel line
//! moved by a pixel, a label's text changed, a colour changed. Each change
//! is made to a recorded picture (`ray_preset_outside.png`: the ray topic's
//! central area, 610 × 675 pixels) and compared
//! with the picture as recorded, under the same options as every test, and
//! under the tolerance for other rasterisers. And the recorded pictures
//! stay small enough to keep in the repository.

use gfxlab_tests::{OTHER_RASTERISER, Tolerance, compare, snapshot_options};

/// The reference, copied to a folder of the calling test's own (`test`
/// names it: the tests of this file run at once in one process) so no
/// recorded picture is ever written.
fn reference(test: &str) -> (image::RgbaImage, egui_kittest::SnapshotOptions) {
    let recorded = gfxlab_tests::snapshot_dir().join("ray_preset_outside.png");
    let image = image::open(&recorded)
        .expect("the recorded picture")
        .to_rgba8();
    let dir = std::env::temp_dir().join(format!("gfxlab-honest-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp folder");
    image.save(dir.join("honest.png")).expect("copy");
    (image, snapshot_options().output_path(dir))
}

fn differs(changed: &image::RgbaImage, options: &egui_kittest::SnapshotOptions) -> bool {
    egui_kittest::try_image_snapshot_options(changed, "honest", options).is_err()
}

#[test]
fn a_changed_frame_fails_the_comparison() {
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some() {
        // Recording writes whatever it is given; there is nothing to check.
        return;
    }
    let (image, options) = reference("changed");
    assert!(!differs(&image, &options), "the same picture passes");

    // The ray's line in the cross-section (the row at y = 255 across the
    // view, orange) moved down one pixel.
    let mut moved = image.clone();
    assert_eq!(
        image.get_pixel(50, 255).0,
        [255, 170, 60, 255],
        "the ray's line"
    );
    for x in 2..300 {
        let above = *image.get_pixel(x, 255);
        moved.put_pixel(x, 256, above);
        moved.put_pixel(x, 255, *image.get_pixel(x, 254));
    }
    assert!(differs(&moved, &options), "a line moved by a pixel");
    assert!(
        !within(&image, &moved),
        "a line moved by a pixel, other rasteriser"
    );

    // A label's text changed: the "t1 = 3" label's pixels blanked.
    let mut relabelled = image.clone();
    let background = *image.get_pixel(5, 35);
    for y in 233..247 {
        for x in 152..190 {
            relabelled.put_pixel(x, y, background);
        }
    }
    assert!(differs(&relabelled, &options), "a label changed");
    assert!(
        !within(&image, &relabelled),
        "a label changed, other rasteriser"
    );

    // A colour changed slightly: the sphere's fill one step bluer.
    let recoloured = bluer(&image, 1);
    assert!(
        differs(&recoloured, &options),
        "a colour changed by one step"
    );
    // Off the reference rasteriser one step is within the tolerance for a
    // few scattered pixels (other rasterisers round that much), but not on
    // a whole region (1,500 pixels, over three times the 411 it allows
    // here); three
    // steps are beyond it anywhere.
    assert!(
        !within(&image, &recoloured),
        "a region one step off, other rasteriser"
    );
    assert!(
        !within(&image, &bluer(&image, 3)),
        "a colour changed by three steps"
    );
}

/// `image` with a 30 × 50 region of the sphere's fill `steps` bluer.
fn bluer(image: &image::RgbaImage, steps: u8) -> image::RgbaImage {
    let mut changed = image.clone();
    for y in 225..275 {
        for x in 60..90 {
            let p = changed.get_pixel_mut(x, y);
            p.0[2] = p.0[2].saturating_add(steps);
        }
    }
    changed
}

fn within(recorded: &image::RgbaImage, frame: &image::RgbaImage) -> bool {
    compare(recorded, frame, OTHER_RASTERISER).is_ok()
}

#[test]
fn the_other_rasteriser_tolerance_is_what_was_measured() {
    let (image, _) = reference("tolerance");
    assert_eq!(compare(&image, &image, Tolerance::Exact), Ok(()));
    // What Mesa 25.0.7's lavapipe did to the reference pictures at most:
    // 192 pixels of 700,000 off by one level (here in a 610 × 675
    // picture, the same share), passes; twice the pixels allowed does not.
    let (w, h) = image.dimensions();
    let of = u64::from(w) * u64::from(h);
    let scatter = |count: u64, by: u8| {
        let mut changed = image.clone();
        for k in 0..count {
            let i = (k * 7919) % of;
            let p = changed.get_pixel_mut((i % u64::from(w)) as u32, (i / u64::from(w)) as u32);
            p.0[1] = if p.0[1] >= by {
                p.0[1] - by
            } else {
                p.0[1] + by
            };
        }
        changed
    };
    let measured = of * 192 / 700_000;
    assert!(within(&image, &scatter(measured, 1)));
    assert!(within(&image, &scatter(measured, 2)));
    assert!(
        !within(&image, &scatter(2 * of / 1_000, 1)),
        "beyond 1,000 a million"
    );
    assert_eq!(
        compare(&image, &scatter(10, 5), OTHER_RASTERISER),
        Err(gfxlab_tests::Difference {
            pixels: 10,
            beyond: 10,
            largest: 5,
            of,
        })
    );
}

/// The recorded pictures together stay under 10 MB (tests/README.md says
/// how: each test pictures what it is about, in a window no larger than it
/// needs). Only the pictures count, not a failed run's diff images.
#[test]
fn the_recorded_pictures_stay_under_10_mb() {
    const LIMIT: u64 = 10_000_000;
    let mut total = 0;
    let mut count = 0;
    for entry in std::fs::read_dir(gfxlab_tests::snapshot_dir()).expect("tests/snapshots") {
        let path = entry.expect("a folder entry").path();
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default();
        let written_by_a_run = [".diff.png", ".new.png", ".old.png"]
            .iter()
            .any(|end| name.ends_with(end));
        let picture = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("png"));
        if picture && !written_by_a_run {
            total += std::fs::metadata(&path).expect("its size").len();
            count += 1;
        }
    }
    assert!(count > 50, "only {count} pictures found");
    assert!(
        total < LIMIT,
        "the {count} recorded pictures take {total} bytes, over {LIMIT}: crop the new \
         ones to what their test is about (gfxlab_tests::snapshot_region)"
    );
}
