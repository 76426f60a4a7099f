//! Ray–sphere entry points fed arbitrary numbers: `intersect` for every
//! solver and precision, the batch versions, `closest_approach` and
//! `cross_section_basis`. Errors are fine; an `Ok` must hold what the
//! documentation promises (finite numbers, sorted roots, a unit normal, a
//! case that matches the roots, an orthonormal basis).
#![no_main]

use arbitrary::Arbitrary;
use gfxlab_core::ray_sphere::{
    Case, Precision, RaySphereQuery, Solver, closest_approach, cross_section_basis, intersect,
    intersect_batch_f32, intersect_batch_f64,
};
use gfxlab_fuzz::Num;
use glam::DVec3;
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct Input {
    eye: [Num; 3],
    direction: [Num; 3],
    centre: [Num; 3],
    radius: Num,
}

fn vec(v: [Num; 3]) -> DVec3 {
    DVec3::new(v[0].0, v[1].0, v[2].0)
}

fn is_unit(v: DVec3) -> bool {
    v.is_finite() && (v.length() - 1.0).abs() < 1e-9
}

fuzz_target!(|input: Input| {
    let query = RaySphereQuery {
        eye: vec(input.eye),
        direction: vec(input.direction),
        centre: vec(input.centre),
        radius: input.radius.0,
    };
    let valid = query.validate().is_ok();
    for solver in Solver::ALL {
        for precision in Precision::ALL {
            let Ok(found) = intersect(&query, solver, precision) else {
                continue;
            };
            assert!(valid, "an invalid query was answered");
            assert_eq!((found.solver, found.precision), (solver, precision));
            let q = found.quadratic;
            for x in [q.a, q.b, q.c, q.discriminant] {
                assert!(x.is_finite(), "{solver} {precision}: {q:?}");
            }
            assert!(q.a > 0.0, "{solver} {precision}: a = {}", q.a);
            assert_eq!(found.tangent, q.discriminant == 0.0);
            match found.roots {
                None => {
                    assert_eq!(found.case, Case::Miss);
                    assert!(q.discriminant < 0.0);
                }
                Some((t1, t2)) => {
                    assert!(t1.is_finite() && t2.is_finite() && t1 <= t2, "{t1} {t2}");
                    let expected = if t2 < 0.0 {
                        Case::Behind
                    } else if t1 >= 0.0 {
                        Case::Outside
                    } else {
                        Case::Inside
                    };
                    assert_eq!(found.case, expected, "{t1} {t2}");
                }
            }
            match (found.case, found.hit, found.roots) {
                (Case::Outside, Some(hit), Some((t1, _))) => assert_eq!(hit.t, t1),
                (Case::Inside, Some(hit), Some((_, t2))) => assert_eq!(hit.t, t2),
                (Case::Miss | Case::Behind, None, _) => {}
                other => panic!("case and hit disagree: {other:?}"),
            }
            if let Some(hit) = found.hit {
                assert!(hit.point.is_finite(), "{hit:?}");
                assert!(is_unit(hit.normal), "{solver} {precision}: {hit:?}");
            }
            // The batch path uses the same arithmetic, so it sees the same hit.
            let expected_t = found.hit.map(|h| h.t);
            match precision {
                Precision::F32 => {
                    let mut out = [0.0f32];
                    intersect_batch_f32(
                        &[query.eye.as_vec3()],
                        &[query.direction.as_vec3()],
                        query.centre.as_vec3(),
                        query.radius as f32,
                        solver,
                        &mut out,
                    );
                    let batch = out[0];
                    match expected_t {
                        Some(t) => assert_eq!(f64::from(batch), t, "{solver} f32 batch"),
                        None => assert_eq!(batch, f32::INFINITY, "{solver} f32 batch"),
                    }
                }
                Precision::F64 => {
                    let mut out = [0.0f64];
                    intersect_batch_f64(
                        &[query.eye],
                        &[query.direction],
                        query.centre,
                        query.radius,
                        solver,
                        &mut out,
                    );
                    match expected_t {
                        Some(t) => assert_eq!(out[0], t, "{solver} f64 batch"),
                        None => assert_eq!(out[0], f64::INFINITY, "{solver} f64 batch"),
                    }
                }
            }
        }
    }
    if let Ok((t, point, l)) = closest_approach(&query) {
        assert!(valid);
        assert!(
            t.is_finite() && point.is_finite() && l.is_finite(),
            "{t} {point} {l}"
        );
        assert!(l >= 0.0, "distance {l}");
    }
    if let Ok((u, v)) = cross_section_basis(&query) {
        assert!(valid);
        assert!(is_unit(u) && is_unit(v), "{u} {v}: {query:?}");
        assert!(u.dot(v).abs() < 1e-9, "not orthogonal: {u} {v}: {query:?}");
    }
});
