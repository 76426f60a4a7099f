use super::precision::sweep_query;
use super::*;
use proptest::prelude::*;

const COMBOS: [(Solver, Precision); 4] = [
    (Solver::Textbook, Precision::F32),
    (Solver::Textbook, Precision::F64),
    (Solver::Stable, Precision::F32),
    (Solver::Stable, Precision::F64),
];

/// Asserts that two numbers are equal within `eps`, printing the difference.
#[track_caller]
fn assert_close(actual: f64, expected: f64, eps: f64) {
    let diff = actual - expected;
    assert!(
        diff.abs() <= eps,
        "expected {expected}, got {actual} (difference {diff}, tolerance {eps})"
    );
}

/// Asserts that two vectors are equal within `eps` in every coordinate.
#[track_caller]
fn assert_vec_close(actual: DVec3, expected: DVec3, eps: f64) {
    let diff = actual - expected;
    assert!(
        diff.abs().max_element() <= eps,
        "expected {expected:?}, got {actual:?} (difference {diff:?}, tolerance {eps})"
    );
}

fn query(eye: [f64; 3], direction: [f64; 3], centre: [f64; 3], radius: f64) -> RaySphereQuery {
    RaySphereQuery {
        eye: DVec3::from_array(eye),
        direction: DVec3::from_array(direction),
        centre: DVec3::from_array(centre),
        radius,
    }
}

/// Every float in an intersection is finite and the normal is unit length.
#[track_caller]
fn assert_sane(i: &Intersection) {
    let q = i.quadratic;
    assert!(
        [q.a, q.b, q.c, q.discriminant]
            .iter()
            .all(|x| x.is_finite()),
        "{i:?}"
    );
    if let Some((t1, t2)) = i.roots {
        assert!(t1.is_finite() && t2.is_finite() && t1 <= t2, "{i:?}");
    }
    assert_eq!(i.roots.is_none(), i.case == Case::Miss, "{i:?}");
    assert_eq!(
        i.hit.is_some(),
        matches!(i.case, Case::Outside | Case::Inside),
        "{i:?}"
    );
    if let Some(hit) = i.hit {
        assert!(hit.t >= 0.0 && hit.point.is_finite(), "{i:?}");
        assert_close(hit.normal.length(), 1.0, 1e-12);
    }
}

// --- The four cases and the tangent ---------------------------------------

#[test]
fn presets_give_their_case_with_every_solver_and_precision() {
    let expected_roots = [
        (Preset::OutsideHit, Some((3.0, 7.0))),
        (Preset::InsideHit, Some((-1.0, 3.0))),
        (Preset::Miss, None),
        (Preset::Behind, Some((-7.0, -3.0))),
        (Preset::Tangent, Some((5.0, 5.0))),
    ];
    for (preset, roots) in expected_roots {
        for (solver, precision) in COMBOS {
            let i = intersect(&preset.query(), solver, precision).unwrap();
            let what = format!("{preset:?} {solver} {precision}: {i:?}");
            assert_sane(&i);
            assert_eq!(i.case, preset.expected_case(), "{what}");
            assert_eq!(i.roots, roots, "{what}");
            assert_eq!(i.tangent, preset == Preset::Tangent, "{what}");
            assert_eq!((i.solver, i.precision), (solver, precision));
            assert_eq!(i.quadratic.a, 1.0, "{what}");
        }
    }
}

#[test]
fn discriminants_match_the_exam_numbers() {
    // Both formulas give the same exact values on these integer scenes.
    for solver in Solver::ALL {
        let d = |p: Preset| {
            intersect(&p.query(), solver, Precision::F64)
                .unwrap()
                .quadratic
        };
        assert_eq!(
            d(Preset::OutsideHit),
            Quadratic {
                a: 1.0,
                b: -10.0,
                c: 21.0,
                discriminant: 16.0
            }
        );
        assert_eq!(d(Preset::Miss).discriminant, -20.0);
        assert_eq!(d(Preset::Tangent).discriminant, 0.0);
        assert_eq!(d(Preset::Behind).b, 10.0);
    }
}

#[test]
fn hits_and_normals_of_the_presets() {
    for (solver, precision) in COMBOS {
        let hit = |p: Preset| intersect(&p.query(), solver, precision).unwrap().hit;
        // Outside: hit the front at t1 = 3, outward normal towards the eye.
        let h = hit(Preset::OutsideHit).unwrap();
        assert_eq!(h.t, 3.0);
        assert_eq!(h.point, DVec3::new(0.0, 0.0, -2.0));
        assert_eq!(h.normal, DVec3::NEG_Z);
        // Inside: leave at t2 = 3, inward normal C − P, also towards the eye.
        let h = hit(Preset::InsideHit).unwrap();
        assert_eq!(h.t, 3.0);
        assert_eq!(h.point, DVec3::new(0.0, 0.0, 2.0));
        assert_eq!(h.normal, DVec3::NEG_Z);
        // Tangent: a grazing hit, normal perpendicular to the ray.
        let h = hit(Preset::Tangent).unwrap();
        assert_eq!(h.t, 5.0);
        assert_eq!(h.point, DVec3::new(0.0, 2.0, 0.0));
        assert_eq!(h.normal, DVec3::Y);
        assert_eq!(hit(Preset::Miss), None);
        assert_eq!(hit(Preset::Behind), None);
    }
}

#[test]
fn tangent_behind_the_eye_is_behind() {
    let q = query([0.0, 2.0, 5.0], [0.0, 0.0, 1.0], [0.0; 3], 2.0);
    for (solver, precision) in COMBOS {
        let i = intersect(&q, solver, precision).unwrap();
        assert!(i.tangent);
        assert_eq!(i.case, Case::Behind);
        assert_eq!(i.roots, Some((-5.0, -5.0)));
        assert_eq!(i.hit, None);
    }
}

#[test]
fn non_unit_direction_scales_t_and_keeps_the_point() {
    let base = Preset::OutsideHit.query();
    for (solver, precision) in COMBOS {
        for k in [2.0, 0.5, 8.0, 0.125] {
            let q = RaySphereQuery {
                direction: base.direction * k,
                ..base
            };
            let i = intersect(&q, solver, precision).unwrap();
            assert_eq!(i.roots, Some((3.0 / k, 7.0 / k)));
            let h = i.hit.unwrap();
            assert_eq!(h.point, DVec3::new(0.0, 0.0, -2.0));
            assert_eq!(h.normal, DVec3::NEG_Z);
        }
    }
    // An oblique direction: t·|D| and the point do not depend on |D|.
    let unit = query([1.0, 2.0, -9.0], [0.1, -0.2, 1.0], [0.5, 1.0, 0.0], 3.0);
    let reference = intersect(&unit, Solver::Stable, Precision::F64)
        .unwrap()
        .hit
        .unwrap();
    for k in [3.0, 0.01, 1e4] {
        let q = RaySphereQuery {
            direction: unit.direction * k,
            ..unit
        };
        for solver in Solver::ALL {
            let h = intersect(&q, solver, Precision::F64).unwrap().hit.unwrap();
            assert_close(h.t * k, reference.t, 1e-12 * reference.t);
            assert_vec_close(h.point, reference.point, 1e-12);
            assert_vec_close(h.normal, reference.normal, 1e-12);
        }
    }
}

#[test]
fn eye_on_the_surface_pointing_in_hits_at_zero_from_outside() {
    // E on the sphere, looking through it: c = 0, roots 0 and 4, so
    // 0 ≤ t1 (rule 3): Outside, hit at t = 0 (the eye itself), outward normal.
    let q = query([0.0, 0.0, -2.0], [0.0, 0.0, 1.0], [0.0; 3], 2.0);
    for (solver, precision) in COMBOS {
        let i = intersect(&q, solver, precision).unwrap();
        assert_eq!(i.quadratic.c, 0.0);
        assert_eq!(i.roots, Some((0.0, 4.0)));
        assert_eq!(i.case, Case::Outside);
        let h = i.hit.unwrap();
        assert_eq!((h.t, h.point, h.normal), (0.0, q.eye, DVec3::NEG_Z));
        assert!(h.normal.dot(q.direction) < 0.0);
    }
}

#[test]
fn eye_on_the_surface_pointing_out_leaves_at_zero_from_inside() {
    // E on the sphere, looking away: roots −4 and 0, so t1 < 0 ≤ t2 (rule 4):
    // Inside, hit at t2 = 0 (the eye), inward normal C − P.
    let q = query([0.0, 0.0, -2.0], [0.0, 0.0, -1.0], [0.0; 3], 2.0);
    for (solver, precision) in COMBOS {
        let i = intersect(&q, solver, precision).unwrap();
        assert_eq!(i.roots, Some((-4.0, 0.0)));
        // −0 from c/q is reported as +0.
        assert!(i.roots.unwrap().1.is_sign_positive());
        assert_eq!(i.case, Case::Inside);
        let h = i.hit.unwrap();
        assert_eq!((h.t, h.point, h.normal), (0.0, q.eye, DVec3::Z));
        assert!(h.normal.dot(q.direction) < 0.0);
    }
}

#[test]
fn eye_on_the_surface_looking_along_it_is_a_tangent_at_zero() {
    // b = 0 and disc = 0: the stable solver's q is 0 and must not divide by it.
    let q = query([0.0, 2.0, 0.0], [0.0, 0.0, 1.0], [0.0; 3], 2.0);
    for (solver, precision) in COMBOS {
        let i = intersect(&q, solver, precision).unwrap();
        assert_sane(&i);
        assert!(i.tangent);
        assert_eq!(i.roots, Some((0.0, 0.0)));
        assert_eq!(i.case, Case::Outside);
        assert_eq!(i.hit.unwrap().normal, DVec3::Y);
    }
}

// --- Invalid input ----------------------------------------------------------

#[test]
fn every_non_finite_field_is_named() {
    let base = Preset::OutsideHit.query();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for axis in 0..3 {
            let with = |v: DVec3| {
                let mut a = v.to_array();
                a[axis] = bad;
                DVec3::from_array(a)
            };
            let cases = [
                (
                    RaySphereQuery {
                        eye: with(base.eye),
                        ..base
                    },
                    "eye point",
                ),
                (
                    RaySphereQuery {
                        direction: with(base.direction),
                        ..base
                    },
                    "direction",
                ),
                (
                    RaySphereQuery {
                        centre: with(base.centre),
                        ..base
                    },
                    "centre",
                ),
                (
                    RaySphereQuery {
                        radius: bad,
                        ..base
                    },
                    "radius",
                ),
            ];
            for (q, what) in cases {
                let expected = Err(RayError::NonFinite { what });
                assert_eq!(q.validate(), expected);
                for (solver, precision) in COMBOS {
                    assert_eq!(intersect(&q, solver, precision).map(|_| ()), expected);
                }
                assert_eq!(closest_approach(&q).map(|_| ()), expected);
                assert_eq!(cross_section_basis(&q).map(|_| ()), expected);
                let image =
                    render_eye_view(&q, 1.0, 4, 4, DVec3::ONE, Solver::Stable, Precision::F64);
                assert_eq!(image.map(|_| ()), expected);
            }
        }
    }
}

#[test]
fn zero_direction_and_bad_radius_are_refused() {
    let base = Preset::OutsideHit.query();
    let zero = RaySphereQuery {
        direction: DVec3::ZERO,
        ..base
    };
    let negative_zero = RaySphereQuery {
        direction: DVec3::new(-0.0, 0.0, -0.0),
        ..base
    };
    for q in [zero, negative_zero] {
        assert_eq!(q.validate(), Err(RayError::ZeroDirection));
        for (solver, precision) in COMBOS {
            assert_eq!(
                intersect(&q, solver, precision).err(),
                Some(RayError::ZeroDirection)
            );
        }
        assert_eq!(closest_approach(&q).err(), Some(RayError::ZeroDirection));
        assert_eq!(cross_section_basis(&q).err(), Some(RayError::ZeroDirection));
    }
    for radius in [0.0, -0.0, -1.0, -1e300] {
        let q = RaySphereQuery { radius, ..base };
        let expected = RayError::NonPositiveRadius { radius };
        assert_eq!(q.validate(), Err(expected));
        for (solver, precision) in COMBOS {
            assert_eq!(intersect(&q, solver, precision).err(), Some(expected));
        }
    }
    // The order of checks: non-finite first, then the direction, then r.
    let all_bad = RaySphereQuery {
        eye: DVec3::ZERO,
        direction: DVec3::ZERO,
        centre: DVec3::ZERO,
        radius: -1.0,
    };
    assert_eq!(all_bad.validate(), Err(RayError::ZeroDirection));
}

#[test]
fn numbers_beyond_the_precision_are_an_error_not_nan() {
    let not32 = Err(RayError::NotRepresentable {
        precision: Precision::F32,
    });
    let not64 = Err(RayError::NotRepresentable {
        precision: Precision::F64,
    });
    let cases = [
        // Beyond f32's range (about 3.4e38): rounds to infinity.
        (
            query([1e39, 0.0, 0.0], [0.0, 0.0, 1.0], [1e39, 0.0, 5.0], 1.0),
            not32,
            false,
        ),
        // D·D underflows to 0 in f32.
        (
            query([0.0; 3], [0.0, 0.0, 1e-30], [0.0, 0.0, 5.0], 1.0),
            not32,
            false,
        ),
        // A radius that rounds to 0 in f32.
        (
            query([0.0; 3], [0.0, 0.0, 1.0], [0.0, 0.0, 5.0], 1e-50),
            not32,
            false,
        ),
        // b² overflows in f32.
        (
            query([0.0; 3], [0.0, 0.0, 1e19], [0.0, 0.0, 1e19], 1.0),
            not32,
            false,
        ),
        // D·D overflows even in f64.
        (
            query([0.0; 3], [0.0, 0.0, 1e200], [0.0, 0.0, 5.0], 1.0),
            not32,
            true,
        ),
        // E − C overflows in f64.
        (
            query(
                [0.0, 0.0, -1.7e308],
                [0.0, 0.0, 1.0],
                [0.0, 0.0, 1.7e308],
                1.0,
            ),
            not32,
            true,
        ),
    ];
    for (q, expected32, fails64) in cases {
        assert_eq!(q.validate(), Ok(()));
        for solver in Solver::ALL {
            assert_eq!(
                intersect(&q, solver, Precision::F32).map(|_| ()),
                expected32,
                "{q:?}"
            );
            let wide = intersect(&q, solver, Precision::F64);
            if fails64 {
                assert_eq!(wide.map(|_| ()), not64, "{q:?}");
            } else {
                assert_sane(&wide.unwrap());
            }
        }
    }
}

#[test]
fn error_messages_are_plain_words() {
    assert_eq!(
        RayError::NonFinite { what: "eye point" }.to_string(),
        "the eye point contains a value that is not a finite number (NaN or infinity)"
    );
    assert_eq!(
        RayError::ZeroDirection.to_string(),
        "the ray direction is the zero vector, so the ray does not point anywhere"
    );
    assert_eq!(
        RayError::NonPositiveRadius { radius: -2.5 }.to_string(),
        "the sphere's radius must be greater than 0 (got -2.5)"
    );
    assert_eq!(
        RayError::BadFieldOfView { fov_y: PI }.to_string(),
        "the vertical field of view must be more than 0 and less than 180 degrees (got 180 degrees)"
    );
    assert!(
        RayError::NotRepresentable {
            precision: Precision::F32
        }
        .to_string()
        .contains("in f32:")
    );
    assert!(RayError::BadImageSize.to_string().contains("4096"));
}

// --- The far tiny sphere ------------------------------------------------------

#[test]
fn far_sphere_breaks_textbook_f32_but_not_stable_f32() {
    let q = Preset::FarTinySphere.query();
    // Textbook f32: c = 4100² − 1 = 16 809 999 rounds to 16 810 000 (f32 holds
    // only even integers there), so b² − 4ac = 0: a false tangent at 4100.
    let textbook = intersect(&q, Solver::Textbook, Precision::F32).unwrap();
    assert!(
        textbook.tangent || textbook.case == Case::Miss,
        "{textbook:?}"
    );
    assert_eq!(textbook.quadratic.discriminant, 0.0);
    assert_eq!(textbook.roots, Some((4100.0, 4100.0)));
    // The false hit lands on the centre itself; the normal falls back to −D.
    assert_sane(&textbook);
    assert_eq!(textbook.hit.unwrap().normal, DVec3::NEG_Z);

    // Stable f32: the discriminant 4a(r² − l²) = 4(a·r² − |f × D|²) = 4
    // keeps r (f × D is exactly 0 here). The roots are near 4100 where one
    // f32 step is 2⁻¹¹ ≈ 4.9e-4; t1 = c/q inherits the rounding of c (error
    // 1/4101 ≈ 2.4e-4) plus half a step from the division. 2e-3 (four steps)
    // is a safe bound, and still 500 times smaller than the root separation
    // of 2.
    let stable = intersect(&q, Solver::Stable, Precision::F32).unwrap();
    assert!(!stable.tangent);
    assert_eq!(stable.case, Case::Outside);
    assert_eq!(stable.quadratic.discriminant, 4.0);
    let (t1, t2) = stable.roots.unwrap();
    assert_close(t1, 4099.0, 2e-3);
    assert_close(t2, 4101.0, 2e-3);
    assert_close(stable.hit.unwrap().point.z, 4099.0, 2e-3);

    // In f64 both solvers are exact here.
    for solver in Solver::ALL {
        let i = intersect(&q, solver, Precision::F64).unwrap();
        assert_eq!(i.roots, Some((4099.0, 4101.0)));
        assert_eq!(i.case, Case::Outside);
        assert_eq!(i.hit.unwrap().normal, DVec3::NEG_Z);
    }
}

#[test]
fn breakdown_distance_is_just_above_4096() {
    let d = textbook_f32_breakdown_distance();
    assert!((4000.0..=4200.0).contains(&d), "{d}");
    // Exactly the first f32 above 4096.
    assert_eq!(d, 4096.0 + 2f64.powi(-11));
    assert_eq!(d, f64::from(4096f32.next_up()));
    let at = |d: f64| intersect(&sweep_query(d), Solver::Textbook, Precision::F32).unwrap();
    assert_eq!(at(4096.0).roots, Some((4095.0, 4097.0)));
    assert!(at(d).tangent);
}

#[test]
fn precision_sweep_at_1e3_and_1e4() {
    let s = precision_sweep(&[1e3, 1e4]);
    assert_eq!(s.len(), 2);
    let near = s[0];
    assert_eq!(near.distance_radii, 1e3);
    for e in [near.textbook_f32, near.stable_f32, near.textbook_f64] {
        assert!(e.unwrap() < 1e-6, "{near:?}");
    }
    assert_eq!(near.textbook_f32_case, Case::Outside);
    assert!(!near.textbook_f32_tangent);

    let far = s[1];
    assert!(far.textbook_f32.is_none_or(|e| e > 1e-4), "{far:?}");
    assert!(far.stable_f32.unwrap() < 1e-6, "{far:?}");
    assert!(far.textbook_f64.unwrap() < 1e-12, "{far:?}");
    assert!(far.textbook_f32_tangent || far.textbook_f32_case == Case::Miss);
}

#[test]
fn precision_sweep_survives_odd_distances() {
    let s = precision_sweep(&[f64::NAN, f64::INFINITY, 1.0, 0.0, -10.0, 1e300]);
    assert_eq!(s.len(), 6);
    for bad in &s[..2] {
        assert_eq!(
            (bad.textbook_f32, bad.stable_f32, bad.textbook_f64),
            (None, None, None)
        );
        assert_eq!(bad.textbook_f32_case, Case::Miss);
    }
    // d = 1: the eye is on the sphere, reference t1 = 0: absolute error.
    assert_eq!(s[2].stable_f32, Some(0.0));
    // d = 0: eye at the centre, Inside.
    assert_eq!(s[3].textbook_f32_case, Case::Inside);
    // d = −10: behind; the errors are still defined.
    assert_eq!(s[4].textbook_f32_case, Case::Behind);
    assert_eq!(s[4].textbook_f64, Some(0.0));
    // 1e300 overflows f32 and even f64's b²: no panic, no NaN.
    for e in [s[5].textbook_f32, s[5].stable_f32, s[5].textbook_f64]
        .into_iter()
        .flatten()
    {
        assert!(e.is_finite());
    }
    assert!(precision_sweep(&[]).is_empty());
}

// --- Batch paths --------------------------------------------------------------

#[test]
fn batch_matches_intersect() {
    let queries: Vec<RaySphereQuery> = Preset::ALL
        .iter()
        .map(|p| p.query())
        .chain([
            query([0.0, 0.0, -2.0], [0.0, 0.0, -1.0], [0.0; 3], 2.0),
            query([0.3, -1.0, 4.0], [0.5, 0.2, -1.0], [0.0, 0.0, 0.0], 1.5),
        ])
        .collect();
    let expected = |q: &RaySphereQuery, solver, precision| {
        intersect(
            &RaySphereQuery {
                centre: DVec3::ZERO,
                radius: 2.0,
                ..*q
            },
            solver,
            precision,
        )
        .unwrap()
        .hit
        .map_or(f64::INFINITY, |h| h.t)
    };
    for solver in Solver::ALL {
        // One sphere per batch: use the presets' rays against C = 0, r = 2.
        let o32: Vec<Vec3> = queries.iter().map(|q| q.eye.as_vec3()).collect();
        let d32: Vec<Vec3> = queries.iter().map(|q| q.direction.as_vec3()).collect();
        let mut out32 = vec![0.0f32; queries.len()];
        intersect_batch_f32(&o32, &d32, Vec3::ZERO, 2.0, solver, &mut out32);
        let o64: Vec<DVec3> = queries.iter().map(|q| q.eye).collect();
        let d64: Vec<DVec3> = queries.iter().map(|q| q.direction).collect();
        let mut out64 = vec![0.0f64; queries.len()];
        intersect_batch_f64(&o64, &d64, DVec3::ZERO, 2.0, solver, &mut out64);
        for (i, q) in queries.iter().enumerate() {
            let q32 = RaySphereQuery {
                eye: o32[i].as_dvec3(),
                direction: d32[i].as_dvec3(),
                ..*q
            };
            assert_eq!(
                f64::from(out32[i]),
                expected(&q32, solver, Precision::F32),
                "{q:?}"
            );
            assert_eq!(out64[i], expected(q, solver, Precision::F64), "{q:?}");
        }
    }
}

/// A small deterministic generator (xorshift), as in the benchmark.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    fn vec(&mut self, scale: f64) -> DVec3 {
        DVec3::new(self.unit(), self.unit(), self.unit()) * scale
    }
}

/// Rays like the benchmark's (about half hit), rays that graze the sphere,
/// eyes on and inside the sphere, and the special cases (`b = 0`,
/// `disc = 0`), all exact in `f32`, against `C`, `r`.
fn batch_rays(centre: DVec3, radius: f64) -> (Vec<DVec3>, Vec<DVec3>) {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut origins = Vec::new();
    let mut directions = Vec::new();
    let mut push = |o: DVec3, d: DVec3| {
        origins.push(o.as_vec3().as_dvec3());
        directions.push(d.as_vec3().as_dvec3());
    };
    for _ in 0..20_000 {
        let o = centre + rng.vec(5.0 * radius);
        push(o, centre + rng.vec(1.5 * radius) - o);
    }
    for _ in 0..5_000 {
        // Aim at a point just off the silhouette: l ≈ r.
        let o = centre + rng.vec(4.0 * radius);
        let to_c = centre - o;
        let side = to_c.any_orthonormal_vector() * radius * (1.0 + 1e-4 * rng.unit());
        push(o, (to_c + side) * (1.0 + rng.unit().abs()));
        // Eye inside or on the sphere, any direction.
        let inside = centre + rng.vec(radius).clamp_length_max(radius);
        push(inside, rng.vec(3.0));
    }
    let r = radius;
    for (o, d) in [
        ([0.0, r, 0.0], [0.0, 0.0, 1.0]),  // on the surface, along it: q = 0
        ([0.0, r, -5.0], [0.0, 0.0, 1.0]), // tangent
        ([0.0, 0.0, -r], [0.0, 0.0, 1.0]), // on the surface, looking in
        ([0.0, 0.0, -r], [0.0, 0.0, -1.0]), // on the surface, looking out
        ([0.0, 0.0, 0.0], [1.0, 2.0, 3.0]), // at the centre
        ([0.0, 0.0, 5.0], [0.0, 0.0, 1.0]), // behind
        ([0.0, 3.0 * r, 0.0], [1.0, 0.0, 0.0]), // miss, b = 0
    ] {
        push(centre + DVec3::from_array(o), DVec3::from_array(d));
    }
    (origins, directions)
}

#[test]
fn batch_is_bit_for_bit_intersect_on_many_rays() {
    for (centre, radius) in [(DVec3::ZERO, 1.0), (DVec3::new(3.0, -2.0, 7.5), 2.5)] {
        let (origins, directions) = batch_rays(centre, radius);
        let o32: Vec<Vec3> = origins.iter().map(|v| v.as_vec3()).collect();
        let d32: Vec<Vec3> = directions.iter().map(|v| v.as_vec3()).collect();
        let mut out32 = vec![0.0f32; origins.len()];
        let mut out64 = vec![0.0f64; origins.len()];
        for solver in Solver::ALL {
            let c32 = centre.as_vec3();
            intersect_batch_f32(&o32, &d32, c32, radius as f32, solver, &mut out32);
            intersect_batch_f64(&origins, &directions, centre, radius, solver, &mut out64);
            let mut hits = 0;
            for (i, (&eye, &direction)) in origins.iter().zip(&directions).enumerate() {
                let q = RaySphereQuery {
                    eye,
                    direction,
                    centre,
                    radius,
                };
                let t = |precision| {
                    intersect(&q, solver, precision)
                        .unwrap()
                        .hit
                        .map_or(f64::INFINITY, |h| h.t)
                };
                let expected32 = t(Precision::F32);
                let expected64 = t(Precision::F64);
                assert_eq!(f64::from(out32[i]), expected32, "{solver} f32 {q:?}");
                assert_eq!(out64[i], expected64, "{solver} f64 {q:?}");
                hits += usize::from(expected64.is_finite());
            }
            // A good mix of hits and misses.
            let n = origins.len();
            assert!(hits > n / 3 && hits < 3 * n / 4, "{hits} of {n}");
        }
    }
}

#[test]
fn batch_handles_lengths_and_bad_rays() {
    let origins = [Vec3::new(0.0, 0.0, -5.0); 3];
    let directions = [Vec3::Z, Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 1.0)];
    for solver in Solver::ALL {
        let mut out = [-1.0f32; 5];
        intersect_batch_f32(&origins, &directions, Vec3::ZERO, 2.0, solver, &mut out);
        assert_eq!(out, [3.0, f32::INFINITY, f32::INFINITY, -1.0, -1.0]);
        let mut short = [-1.0f32; 1];
        intersect_batch_f32(&origins, &directions, Vec3::ZERO, 2.0, solver, &mut short);
        assert_eq!(short, [3.0]);
        let mut out = [-1.0f32; 3];
        intersect_batch_f32(
            &origins[..2],
            &directions,
            Vec3::ZERO,
            2.0,
            solver,
            &mut out,
        );
        assert_eq!(out, [3.0, f32::INFINITY, -1.0]);
        // Zero and NaN radius: no hit, no NaN.
        let mut out = [0.0f32; 3];
        intersect_batch_f32(
            &origins,
            &directions,
            Vec3::ZERO,
            f32::NAN,
            solver,
            &mut out,
        );
        assert_eq!(out, [f32::INFINITY; 3]);

        let o64 = [DVec3::new(0.0, 0.0, -5.0); 2];
        let d64 = [DVec3::Z, DVec3::new(0.0, f64::INFINITY, 1.0)];
        let mut out = [0.0f64; 2];
        intersect_batch_f64(&o64, &d64, DVec3::ZERO, 2.0, solver, &mut out);
        assert_eq!(out, [3.0, f64::INFINITY]);
        intersect_batch_f64(&[], &[], DVec3::ZERO, 2.0, solver, &mut out);
    }
}

// --- Views --------------------------------------------------------------------

#[test]
fn closest_approach_and_cross_section() {
    let q = query([0.0, 3.0, -5.0], [0.0, 0.0, 2.0], [0.0; 3], 2.0);
    let (t, point, l) = closest_approach(&q).unwrap();
    assert_eq!((t, point, l), (2.5, DVec3::new(0.0, 3.0, 0.0), 3.0));
    assert_eq!(cross_section_basis(&q).unwrap(), (DVec3::Z, DVec3::Y));

    // Behind the eye: negative t.
    let behind = Preset::Behind.query();
    assert_eq!(closest_approach(&behind).unwrap().0, -5.0);

    // Oblique: the foot is perpendicular and l agrees with the solver's.
    let q = query([1.0, 2.0, -9.0], [0.1, -0.2, 1.0], [0.5, 1.0, 0.0], 3.0);
    let (t, point, l) = closest_approach(&q).unwrap();
    assert_vec_close(point, q.eye + t * q.direction, 1e-12);
    assert_close((point - q.centre).dot(q.direction), 0.0, 1e-12);
    assert_close((point - q.centre).length(), l, 1e-12);
    let disc = intersect(&q, Solver::Stable, Precision::F64)
        .unwrap()
        .quadratic
        .discriminant;
    let a = q.direction.length_squared();
    assert_close(disc, 4.0 * a * (q.radius * q.radius - l * l), 1e-12);
    let (u, v) = cross_section_basis(&q).unwrap();
    assert_close(u.length(), 1.0, 1e-15);
    assert_close(v.length(), 1.0, 1e-15);
    assert_close(u.dot(v), 0.0, 1e-15);
    // The eye lies in the plane spanned by u and v through C.
    let f = q.eye - q.centre;
    assert_close(f.dot(u.cross(v)), 0.0, 1e-12);
    assert!(f.dot(v) > 0.0);
}

#[test]
fn cross_section_through_the_centre_uses_a_fixed_axis() {
    let cases = [
        (DVec3::Z, DVec3::Y),
        (DVec3::NEG_Z, DVec3::Y),
        (DVec3::X, DVec3::Y),
        (DVec3::Y, DVec3::X),
        (DVec3::NEG_Y, DVec3::X),
    ];
    for (direction, expected_v) in cases {
        let q = RaySphereQuery {
            eye: -5.0 * direction,
            direction,
            centre: DVec3::ZERO,
            radius: 1.0,
        };
        let (u, v) = cross_section_basis(&q).unwrap();
        assert_eq!((u, v), (direction, expected_v), "{q:?}");
    }
    // Eye at the centre, oblique direction.
    let q = query([0.0; 3], [1.0, 1.0, 1.0], [0.0; 3], 1.0);
    let (u, v) = cross_section_basis(&q).unwrap();
    assert_close(u.dot(v), 0.0, 1e-15);
    assert_close(v.length(), 1.0, 1e-15);
    // Passing 1e-12 radii from the centre counts as through it.
    let q = query([1e-12, 0.0, -5.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0);
    assert_eq!(cross_section_basis(&q).unwrap().1, DVec3::Y);
}

#[test]
fn eye_inside_sees_only_inside() {
    let q = query([0.2, -0.3, 0.1], [1.0, 2.0, -0.5], [0.0; 3], 2.0);
    for (solver, precision) in COMBOS {
        let image = render_eye_view(&q, 1.2, 17, 11, DVec3::ONE, solver, precision).unwrap();
        assert_eq!(
            (image.width, image.height, image.samples.len()),
            (17, 11, 187)
        );
        assert!(image.samples.iter().all(|s| s.case == Case::Inside));
        assert!(image.samples.iter().all(|s| (0.0..=1.0).contains(&s.shade)));
    }
}

#[test]
fn eye_outside_sees_the_small_sphere_in_the_middle() {
    let q = query([0.0, 0.0, -10.0], [0.0, 0.0, 1.0], [0.0; 3], 1.0);
    for (solver, precision) in COMBOS {
        let image = render_eye_view(
            &q,
            60f64.to_radians(),
            33,
            33,
            DVec3::NEG_Z,
            solver,
            precision,
        )
        .unwrap();
        let centre = image.get(16, 16).unwrap();
        assert_eq!(centre.case, Case::Outside);
        // The light shines from the eye's side: the centre faces it.
        assert_close(f64::from(centre.shade), 1.0, 1e-6);
        for (x, y) in [(0, 0), (32, 0), (0, 32), (32, 32)] {
            assert_eq!(
                image.get(x, y).unwrap(),
                EyeSample {
                    case: Case::Miss,
                    shade: 0.0
                }
            );
        }
        assert_eq!(image.get(33, 0), None);
    }
}

#[test]
fn eye_view_orientation_top_row_first_and_right_is_minus_x() {
    // Looking along +Z with Y up, the image's right is world −X.
    let up = query([0.0, 0.0, -10.0], [0.0, 0.0, 1.0], [0.0, 3.0, 0.0], 1.0);
    let right = query([0.0, 0.0, -10.0], [0.0, 0.0, 1.0], [-3.0, 0.0, 0.0], 1.0);
    let hits = |q: &RaySphereQuery| {
        let image = render_eye_view(
            q,
            60f64.to_radians(),
            41,
            41,
            DVec3::ONE,
            Solver::Stable,
            Precision::F64,
        )
        .unwrap();
        let mut cells = Vec::new();
        for y in 0..41 {
            for x in 0..41 {
                if image.get(x, y).unwrap().case == Case::Outside {
                    cells.push((x, y));
                }
            }
        }
        cells
    };
    let up_hits = hits(&up);
    assert!(!up_hits.is_empty());
    assert!(
        up_hits
            .iter()
            .all(|&(x, y)| y < 20 && (15..=25).contains(&x))
    );
    let right_hits = hits(&right);
    assert!(!right_hits.is_empty());
    assert!(
        right_hits
            .iter()
            .all(|&(x, y)| x > 20 && (15..=25).contains(&y))
    );
}

#[test]
fn eye_view_looking_straight_up_or_down_is_fine() {
    for direction in [DVec3::Y, DVec3::NEG_Y] {
        let q = RaySphereQuery {
            eye: -10.0 * direction,
            direction,
            centre: DVec3::ZERO,
            radius: 1.0,
        };
        let image =
            render_eye_view(&q, 0.5, 9, 9, DVec3::ONE, Solver::Textbook, Precision::F32).unwrap();
        assert_eq!(image.get(4, 4).unwrap().case, Case::Outside);
        assert!(image.samples.iter().all(|s| s.shade.is_finite()));
    }
}

#[test]
fn eye_view_refuses_bad_settings() {
    let q = Preset::OutsideHit.query();
    let render = |fov, w, h, light| {
        render_eye_view(&q, fov, w, h, light, Solver::Stable, Precision::F64).map(|_| ())
    };
    for (w, h) in [(0, 10), (10, 0), (4097, 10), (10, 4097)] {
        assert_eq!(render(1.0, w, h, DVec3::ONE), Err(RayError::BadImageSize));
    }
    for fov in [0.0, -1.0, PI, 4.0, f64::NAN, f64::INFINITY] {
        let got = render(fov, 4, 4, DVec3::ONE);
        assert!(matches!(got, Err(RayError::BadFieldOfView { .. })), "{fov}");
    }
    assert_eq!(
        render(1.0, 4, 4, DVec3::new(0.0, f64::NAN, 0.0)),
        Err(RayError::NonFinite {
            what: "light direction"
        })
    );
    // A zero light is allowed: everything is black.
    let image =
        render_eye_view(&q, 1.0, 5, 5, DVec3::ZERO, Solver::Stable, Precision::F64).unwrap();
    assert!(image.samples.iter().all(|s| s.shade == 0.0));
    assert_eq!(image.get(2, 2).unwrap().case, Case::Outside);
    // A wide-angle view close to 180° still works in f32.
    assert!(render(PI - 1e-9, 8, 8, DVec3::ONE).is_ok());
    assert!(
        render_eye_view(
            &q,
            PI - 1e-9,
            8,
            8,
            DVec3::ONE,
            Solver::Stable,
            Precision::F32
        )
        .is_ok()
    );
}

#[test]
fn eye_view_at_app_size() {
    let q = Preset::FarTinySphere.query();
    let image = render_eye_view(
        &q,
        0.01,
        320,
        240,
        DVec3::NEG_Z,
        Solver::Textbook,
        Precision::F32,
    )
    .unwrap();
    assert_eq!(image.samples.len(), 320 * 240);
}

// --- Names, presets and serde ---------------------------------------------------

#[test]
fn ids_round_trip() {
    for s in Solver::ALL {
        assert_eq!(Solver::from_id(s.id()), Some(s));
        assert_eq!(s.to_string(), s.id());
    }
    for p in Precision::ALL {
        assert_eq!(Precision::from_id(p.id()), Some(p));
        assert_eq!(p.to_string(), p.id());
    }
    for p in Preset::ALL {
        assert_eq!(Preset::from_id(p.id()), Some(p));
        assert!(!p.title().is_empty());
        assert_eq!(p.query().validate(), Ok(()));
    }
    assert_eq!(Solver::from_id("STABLE"), Some(Solver::Stable));
    assert_eq!(Solver::from_id("fast"), None);
    assert_eq!(Precision::from_id("f16"), None);
    let ids: Vec<&str> = Case::ALL.iter().map(|c| c.id()).collect();
    assert_eq!(ids, ["miss", "behind", "outside", "inside"]);
    for c in Case::ALL {
        assert!(c.describe().ends_with('.'));
    }
    let ids: Vec<&str> = Preset::ALL.iter().map(|p| p.id()).collect();
    assert_eq!(
        ids,
        ["outside", "inside", "miss", "behind", "tangent", "far"]
    );
}

#[test]
fn query_serde_round_trip() {
    let q = Preset::Tangent.query();
    let json = serde_json::to_string(&q).unwrap();
    let back: RaySphereQuery = serde_json::from_str(&json).unwrap();
    assert_eq!(back, q);
    let i = intersect(&q, Solver::Stable, Precision::F32).unwrap();
    let json = serde_json::to_string(&i).unwrap();
    assert!(json.contains("\"case\":\"Outside\""), "{json}");
    assert!(json.contains("\"tangent\":true"), "{json}");
}

// --- Properties -------------------------------------------------------------

fn vec_in(range: std::ops::Range<f64>) -> impl Strategy<Value = DVec3> {
    (range.clone(), range.clone(), range).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

fn reasonable_query() -> impl Strategy<Value = RaySphereQuery> {
    (
        vec_in(-100.0..100.0),
        vec_in(-10.0..10.0),
        vec_in(-100.0..100.0),
        0.1..50.0f64,
    )
        .prop_filter("direction not too short", |(_, d, _, _)| d.length() > 0.1)
        .prop_map(|(eye, direction, centre, radius)| RaySphereQuery {
            eye,
            direction,
            centre,
            radius,
        })
}

/// Queries that aim close to the sphere, so hits are common.
fn aimed_query() -> impl Strategy<Value = RaySphereQuery> {
    (reasonable_query(), vec_in(-1.0..1.0)).prop_map(|(q, jitter)| {
        let target = q.centre + jitter * q.radius * 1.2;
        let direction = (target - q.eye).normalize_or(DVec3::Z) * q.direction.length();
        RaySphereQuery { direction, ..q }
    })
}

fn any_query() -> impl Strategy<Value = RaySphereQuery> {
    let v = || (any::<f64>(), any::<f64>(), any::<f64>()).prop_map(|(x, y, z)| DVec3::new(x, y, z));
    (v(), v(), v(), any::<f64>()).prop_map(|(eye, direction, centre, radius)| RaySphereQuery {
        eye,
        direction,
        centre,
        radius,
    })
}

/// Checks the f64 properties of one query.
fn check_f64_agreement(q: &RaySphereQuery) -> Result<(), TestCaseError> {
    let text = intersect(q, Solver::Textbook, Precision::F64).unwrap();
    let stab = intersect(q, Solver::Stable, Precision::F64).unwrap();
    for i in [&text, &stab] {
        assert_sane(i);
    }
    let qd = text.quadratic;
    // Near tangency the case legitimately depends on rounding: skip when the
    // discriminant is within a relative 1e-6 of zero (compared with the
    // size of the terms it is made of).
    let terms = qd.b * qd.b + (4.0 * qd.a * qd.c).abs();
    if qd.discriminant.abs() <= 1e-6 * terms || stab.quadratic.discriminant.abs() <= 1e-6 * terms {
        return Ok(());
    }
    prop_assert_eq!(text.case, stab.case);
    // Both discriminants are 4a(r² − l²); textbook loses ~eps·terms.
    prop_assert!((qd.discriminant - stab.quadratic.discriminant).abs() <= 1e-12 * terms);
    if let (Some((a1, a2)), Some((b1, b2))) = (text.roots, stab.roots) {
        let scale = b1.abs() + b2.abs();
        prop_assert!((a1 - b1).abs() <= 1e-9 * scale, "{a1} vs {b1}");
        prop_assert!((a2 - b2).abs() <= 1e-9 * scale, "{a2} vs {b2}");
    }
    let scale = (q.eye - q.centre).length() + q.radius;
    let d_hat = q.direction.normalize();
    for i in [&text, &stab] {
        if let Some(hit) = i.hit {
            let off = ((hit.point - q.centre).length() - q.radius).abs();
            prop_assert!(
                off <= 1e-9 * scale,
                "{:?} is {off} off the sphere",
                hit.point
            );
            prop_assert!((hit.normal.length() - 1.0).abs() <= 1e-12);
            // Outside: entering, D·(P − C) < 0 with N = P − C. Inside:
            // leaving, D·(P − C) > 0 with N = C − P. Both face the eye.
            prop_assert!(hit.normal.dot(d_hat) < 0.0, "{:?}", i);
            let radial = (hit.point - q.centre) / q.radius;
            let expected = if i.case == Case::Outside {
                radial
            } else {
                -radial
            };
            prop_assert!((hit.normal - expected).length() <= 1e-6);
        }
    }
    Ok(())
}

proptest! {
    #[test]
    fn textbook_and_stable_agree_in_f64(q in reasonable_query()) {
        check_f64_agreement(&q)?;
    }

    #[test]
    fn textbook_and_stable_agree_on_aimed_rays(q in aimed_query()) {
        check_f64_agreement(&q)?;
    }

    #[test]
    fn f32_results_are_sane(q in aimed_query()) {
        for solver in Solver::ALL {
            let i = intersect(&q, solver, Precision::F32).unwrap();
            assert_sane(&i);
            if let Some(hit) = i.hit {
                prop_assert!(hit.normal.dot(q.direction) <= 1e-3 * q.direction.length());
            }
        }
    }

    #[test]
    fn any_input_gives_an_error_or_finite_numbers(q in any_query()) {
        for (solver, precision) in COMBOS {
            if let Ok(i) = intersect(&q, solver, precision) {
                assert_sane(&i);
            }
        }
        if let Ok((t, p, l)) = closest_approach(&q) {
            prop_assert!(t.is_finite() && p.is_finite() && l.is_finite());
        }
        if let Ok((u, v)) = cross_section_basis(&q) {
            prop_assert!((u.length() - 1.0).abs() < 1e-12 && (v.length() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn cross_section_basis_is_orthonormal(q in reasonable_query()) {
        let (u, v) = cross_section_basis(&q).unwrap();
        prop_assert!((u.length() - 1.0).abs() < 1e-12);
        prop_assert!((v.length() - 1.0).abs() < 1e-12);
        prop_assert!(u.dot(v).abs() < 1e-12);
        prop_assert!((q.eye - q.centre).dot(u.cross(v)).abs() < 1e-9 * (q.eye - q.centre).length());
    }

    #[test]
    fn batch_agrees_with_intersect(q in aimed_query()) {
        for solver in Solver::ALL {
            let mut out = [0.0f64];
            intersect_batch_f64(&[q.eye], &[q.direction], q.centre, q.radius, solver, &mut out);
            let expected = intersect(&q, solver, Precision::F64).unwrap().hit.map_or(f64::INFINITY, |h| h.t);
            prop_assert_eq!(out[0], expected);
            // f32: intersect rounds the query to f32 itself.
            let mut out = [0.0f32];
            let (eye, dir, centre) = (q.eye.as_vec3(), q.direction.as_vec3(), q.centre.as_vec3());
            intersect_batch_f32(&[eye], &[dir], centre, q.radius as f32, solver, &mut out);
            let expected = intersect(&q, solver, Precision::F32).unwrap().hit.map_or(f64::INFINITY, |h| h.t);
            prop_assert_eq!(f64::from(out[0]), expected);
        }
    }
}
