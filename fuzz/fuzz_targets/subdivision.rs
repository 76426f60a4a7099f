//! Subdivision of arbitrary small meshes: up to 12 vertices with any `f32`
//! coordinates, up to 10 faces of 3 to 6 corners with any indices, either
//! scheme, any tension and any rule preset (or a custom entry with arbitrary
//! weights), one or two levels. Invalid meshes and parameters must give
//! typed errors; valid ones must subdivide to finite positions with the
//! documented counts.
//!
//! The meshes are small surfaces (a polygon, grids, the cube, fans around a
//! vertex of valence 2 to 9, the tetrahedron and octahedron) with their
//! vertices moved and their faces flipped, changed or dropped by the
//! fuzzer's choice, or faces of arbitrary corners.
#![no_main]

use arbitrary::{Arbitrary, Unstructured};
use gfxlab_core::Mesh;
use gfxlab_core::io::{MAX_COORDINATE, pair_triangles};
use gfxlab_core::subdivision::{
    Counts, MAX_FACES, Params, Preset, RuleSet, Scheme, Stencil, TABLE_VALENCES, ValenceRule,
    check_size, faces_after, prepare, subdivide, subdivide_levels,
};
use gfxlab_fuzz::Num;
use glam::Vec3;
use libfuzzer_sys::fuzz_target;

#[derive(Debug)]
struct Input {
    positions: Vec<Vec3>,
    faces: Vec<Vec<u32>>,
    catmull_clark: bool,
    tension: f64,
    rules: RuleSet,
    levels: u32,
    any_levels: u32,
    pair_first: bool,
}

/// A coordinate: any `f32` bit pattern now and then, otherwise a small
/// grid value or a scaled number, so that real surfaces come up often.
fn coordinate(u: &mut Unstructured<'_>) -> arbitrary::Result<f32> {
    Ok(match u.int_in_range(0u8..=7)? {
        0 => f32::from_bits(u.arbitrary()?),
        1 => Num::arbitrary(u)?.f32(),
        _ => f32::from(u.int_in_range(-3i8..=3)?),
    })
}

/// A stencil weight: usually a multiple of 1/8 in −2 … 2 (inside the
/// accepted range), sometimes any number (mostly refused).
fn weight(u: &mut Unstructured<'_>) -> arbitrary::Result<f64> {
    Ok(if u.ratio(1u8, 16)? {
        Num::arbitrary(u)?.0
    } else {
        f64::from(u.int_in_range(-16i8..=16)?) / 8.0
    })
}

fn weights(u: &mut Unstructured<'_>, v: usize) -> arbitrary::Result<Vec<f64>> {
    // Usually the right length, sometimes not (which must be refused).
    let len = if u.ratio(1u8, 8)? {
        u.int_in_range(0..=v + 2)?
    } else {
        v
    };
    (0..len).map(|_| weight(u)).collect()
}

fn stencil(u: &mut Unstructured<'_>, v: usize) -> arbitrary::Result<Stencil> {
    Ok(Stencil {
        centre: weight(u)?,
        q: weights(u, v)?,
        r: weights(u, v)?,
    })
}

/// A small surface to start from: most random face lists are not surfaces
/// (an unused vertex, a flipped face or an edge with three faces is refused
/// at once), so the fuzzer mostly mutates these.
fn template(u: &mut Unstructured<'_>) -> arbitrary::Result<(Vec<Vec3>, Vec<Vec<u32>>)> {
    let ring = |n: u32, r: f32| -> Vec<Vec3> {
        (0..n)
            .map(|i| {
                let a = std::f32::consts::TAU * i as f32 / n as f32;
                Vec3::new(r * a.cos(), r * a.sin(), 0.0)
            })
            .collect()
    };
    Ok(match u.int_in_range(0u8..=6)? {
        // One polygon.
        0 => {
            let n = u.int_in_range(3..=6u32)?;
            (ring(n, 1.0), vec![(0..n).collect()])
        }
        // A grid of a × b quads, at most 12 vertices.
        1 => {
            let (a, b) = *u.choose(&[(1u32, 1u32), (1, 2), (1, 3), (1, 5), (2, 2), (2, 3)])?;
            let positions = (0..=b)
                .flat_map(|j| (0..=a).map(move |i| Vec3::new(i as f32, j as f32, 0.0)))
                .collect();
            let at = |i: u32, j: u32| j * (a + 1) + i;
            let faces = (0..b)
                .flat_map(|j| {
                    (0..a)
                        .map(move |i| vec![at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)])
                })
                .collect();
            (positions, faces)
        }
        // The cube.
        2 => {
            let positions = (0..8)
                .map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32))
                .collect();
            let faces = vec![
                vec![0, 2, 3, 1],
                vec![4, 5, 7, 6],
                vec![0, 1, 5, 4],
                vec![2, 6, 7, 3],
                vec![0, 4, 6, 2],
                vec![1, 3, 7, 5],
            ];
            (positions, faces)
        }
        // Triangles around one vertex of valence k (open or closed by a cap).
        3 => {
            let k = u.int_in_range(3..=9u32)?;
            let mut positions = vec![Vec3::new(0.0, 0.0, 1.0)];
            positions.extend(ring(k, 1.0));
            let mut faces: Vec<Vec<u32>> =
                (0..k).map(|i| vec![0, 1 + i, 1 + (i + 1) % k]).collect();
            if k <= 6 && u.arbitrary()? {
                faces.push((1..=k).rev().collect());
            }
            (positions, faces)
        }
        // Quads around one vertex of valence k.
        4 => {
            let k = u.int_in_range(2..=5u32)?;
            let mut positions = vec![Vec3::ZERO];
            positions.extend(ring(2 * k, 1.0));
            let faces = (0..k)
                .map(|i| vec![0, 1 + 2 * i, 2 + 2 * i, 1 + (2 * i + 2) % (2 * k)])
                .collect();
            (positions, faces)
        }
        // Tetrahedron and octahedron.
        5 => {
            if u.arbitrary()? {
                let positions = vec![
                    Vec3::new(1.0, 1.0, 1.0),
                    Vec3::new(1.0, -1.0, -1.0),
                    Vec3::new(-1.0, 1.0, -1.0),
                    Vec3::new(-1.0, -1.0, 1.0),
                ];
                let faces = vec![vec![0, 1, 2], vec![0, 3, 1], vec![0, 2, 3], vec![1, 3, 2]];
                (positions, faces)
            } else {
                let positions = vec![
                    Vec3::X,
                    Vec3::NEG_X,
                    Vec3::Y,
                    Vec3::NEG_Y,
                    Vec3::Z,
                    Vec3::NEG_Z,
                ];
                let faces = vec![
                    vec![0, 2, 4],
                    vec![2, 1, 4],
                    vec![1, 3, 4],
                    vec![3, 0, 4],
                    vec![2, 0, 5],
                    vec![1, 2, 5],
                    vec![3, 1, 5],
                    vec![0, 3, 5],
                ];
                (positions, faces)
            }
        }
        // Anything: up to 12 vertices, 10 faces of 3 to 6 arbitrary corners.
        _ => {
            let vertex_count = u.int_in_range(0..=12usize)?;
            let positions = (0..vertex_count)
                .map(|_| Ok(Vec3::new(coordinate(u)?, coordinate(u)?, coordinate(u)?)))
                .collect::<arbitrary::Result<_>>()?;
            let face_count = u.int_in_range(0..=10usize)?;
            let mut faces = Vec::with_capacity(face_count);
            for _ in 0..face_count {
                let corners = u.int_in_range(3..=6usize)?;
                let face = (0..corners)
                    .map(|_| index(u))
                    .collect::<arbitrary::Result<_>>()?;
                faces.push(face);
            }
            (positions, faces)
        }
    })
}

/// A vertex index: usually one of the first 12, rarely anything.
fn index(u: &mut Unstructured<'_>) -> arbitrary::Result<u32> {
    Ok(if u.ratio(1u8, 32)? {
        u.arbitrary()?
    } else {
        u32::from(u.int_in_range(0u8..=12)?)
    })
}

/// Drops the vertices no face uses and renumbers the rest (indices out of
/// range are kept as they are, for `Mesh::new` to refuse).
fn compact(positions: &mut Vec<Vec3>, faces: &mut [Vec<u32>]) {
    let mut new_index = vec![u32::MAX; positions.len()];
    let mut kept = Vec::new();
    for face in faces.iter_mut() {
        for i in face.iter_mut() {
            if let Some(slot) = new_index.get_mut(*i as usize) {
                if *slot == u32::MAX {
                    *slot = kept.len() as u32;
                    kept.push(positions[*i as usize]);
                }
                *i = *slot;
            }
        }
    }
    *positions = kept;
}

impl<'a> Arbitrary<'a> for Input {
    fn arbitrary(u: &mut Unstructured<'a>) -> arbitrary::Result<Input> {
        let (mut positions, mut faces) = template(u)?;
        // Move the vertices: a little, anywhere, or not at all.
        for p in &mut positions {
            match u.int_in_range(0u8..=3)? {
                0 => {}
                1 => *p += Vec3::new(coordinate(u)?, coordinate(u)?, coordinate(u)?) / 8.0,
                2 => *p = Vec3::new(coordinate(u)?, coordinate(u)?, coordinate(u)?),
                _ => *p *= Num::arbitrary(u)?.f32(),
            }
        }
        // A few changes to the faces: flip one, change a corner, drop one.
        for _ in 0..u.int_in_range(0..=2u8)? {
            let Some(f) = (!faces.is_empty())
                .then(|| u.choose_index(faces.len()))
                .transpose()?
            else {
                break;
            };
            match u.int_in_range(0u8..=2)? {
                0 => faces[f].reverse(),
                1 => {
                    let c = u.choose_index(faces[f].len())?;
                    faces[f][c] = index(u)?;
                }
                _ => {
                    faces.remove(f);
                }
            }
        }
        if u.ratio(7u8, 8)? {
            compact(&mut positions, &mut faces);
        }
        let tension = match u.int_in_range(0u8..=3)? {
            0 => Num::arbitrary(u)?.0,
            _ => f64::from(u.int_in_range(0u8..=16)?) / 64.0,
        };
        let base = match u.int_in_range(0u8..=2)? {
            0 => Preset::Exam,
            1 => Preset::Kobbelt {
                omega: if u.arbitrary()? {
                    Num::arbitrary(u)?.0
                } else {
                    f64::from(u.int_in_range(0u8..=8)?)
                },
            },
            _ => Preset::Opposite,
        };
        let mut rules = RuleSet::preset(base);
        if u.ratio(1u8, 3)? {
            let v = if u.ratio(1u8, 16)? {
                usize::from(u.arbitrary::<u8>()?)
            } else {
                *u.choose(&TABLE_VALENCES)?
            };
            let rule = ValenceRule {
                straight: stencil(u, v)?,
                diagonal: stencil(u, v)?,
            };
            rules.entries.insert(v, rule);
        }
        Ok(Input {
            positions,
            faces,
            catmull_clark: u.arbitrary()?,
            tension,
            rules,
            levels: u.int_in_range(1..=2)?,
            any_levels: u.arbitrary()?,
            pair_first: u.arbitrary()?,
        })
    }
}

fuzz_target!(|input: Input| {
    let Ok(mesh) = Mesh::new(input.positions, input.faces) else {
        return;
    };
    // The app pairs a file's triangles into quads before subdividing.
    let mesh = if input.pair_first {
        pair_triangles(&mesh).mesh
    } else {
        mesh
    };
    let scheme = if input.catmull_clark {
        Scheme::CatmullClark
    } else {
        Scheme::Interpolating
    };
    let params = Params {
        scheme,
        tension: input.tension,
        rules: input.rules,
    };
    let Ok(prepared) = prepare(&mesh, scheme) else {
        return;
    };
    let base = &prepared.mesh;
    if scheme == Scheme::Interpolating {
        assert!(base.is_all_quads());
    }
    // Any number of levels is answered by the size check, not by trying.
    let any = input.any_levels;
    let faces = faces_after(base, any);
    match check_size(base, any) {
        Ok(n) => assert!(n == faces && n <= MAX_FACES),
        Err(_) => assert!(faces > MAX_FACES),
    }

    let levels = input.levels;
    let valid = params.validate().is_ok();
    let finite_input = mesh
        .positions()
        .iter()
        .all(|p| p.abs().max_element() <= MAX_COORDINATE);
    let result = subdivide_levels(base, &params, levels, &mut |_| true);
    let whole = subdivide(&mesh, &params, levels);
    if !valid {
        assert!(
            result.is_err() && whole.is_err(),
            "invalid parameters were used"
        );
        return;
    }
    let meshes = result.expect("valid parameters on a prepared mesh subdivide");
    assert_eq!(meshes.len(), levels as usize + 1);
    let finest = meshes.last().expect("levels");
    assert_eq!(finest.face_count() as u64, faces_after(base, levels));
    for pair in meshes.windows(2) {
        let (coarse, fine) = (&pair[0], &pair[1]);
        let coarse_faces = if scheme == Scheme::Interpolating && !coarse.is_all_quads() {
            continue;
        } else {
            coarse.face_count()
        };
        assert_eq!(
            fine.vertex_count(),
            coarse.vertex_count() + coarse.edge_count() + coarse_faces
        );
        assert_eq!(fine.face_count(), coarse.half_edge_count());
        assert!(fine.is_all_quads());
    }
    let _ = Counts::of(finest);
    if finite_input {
        for p in finest.positions() {
            assert!(p.is_finite(), "{scheme:?}: a position became {p}");
        }
        let whole = whole.unwrap_or_else(|e| panic!("{scheme:?}: {e}"));
        assert_eq!(whole.mesh.positions(), finest.positions());
        assert_eq!(whole.split, prepared.split);
    }
});
