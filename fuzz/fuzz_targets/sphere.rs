//! Sphere tessellation entry points fed arbitrary parameters: a `SphereSpec`
//! of any method and size, a budget for the planner, a radius. Validation,
//! the closed-form counts and the planner run on everything; meshes are only
//! built when the spec's own count says they are small (so the fuzzer spends
//! its time on the logic, not on allocating), or when they must be refused.
//! The error measures (`metrics`, `compare`) are left out: their quadrature
//! costs milliseconds on coarse meshes, and they take no input of their own
//! beyond the mesh.
#![no_main]

use arbitrary::Arbitrary;
use gfxlab_core::tessellation::{
    Base, Fit, MAX_TRIANGLES, Method, RADIUS_RANGE, SphereSpec, TessError, generate, plan,
    split_step,
};
use gfxlab_fuzz::Num;
use libfuzzer_sys::fuzz_target;

/// Largest mesh the fuzzer builds.
const BUILD_LIMIT: u64 = 4096;
/// Largest mesh it also splits one step further.
const SPLIT_LIMIT: u64 = 256;

/// A parameter: mostly small, sometimes any `u32`.
#[derive(Clone, Copy, Debug)]
struct Param(u32);

impl<'a> Arbitrary<'a> for Param {
    fn arbitrary(u: &mut arbitrary::Unstructured<'a>) -> arbitrary::Result<Param> {
        Ok(Param(match u.int_in_range(0u8..=3)? {
            0 | 1 => u32::from(u.int_in_range(0u8..=40)?),
            2 => u32::from(u.arbitrary::<u16>()?),
            _ => u.arbitrary()?,
        }))
    }
}

/// A budget: small, near the limit, or any `u64`.
#[derive(Clone, Copy, Debug)]
struct Budget(u64);

impl<'a> Arbitrary<'a> for Budget {
    fn arbitrary(u: &mut arbitrary::Unstructured<'a>) -> arbitrary::Result<Budget> {
        Ok(Budget(match u.int_in_range(0u8..=3)? {
            0 | 1 => u64::from(u.arbitrary::<u16>()?),
            2 => MAX_TRIANGLES.saturating_add_signed(i64::from(u.arbitrary::<i16>()?)),
            _ => u.arbitrary()?,
        }))
    }
}

#[derive(Arbitrary, Debug)]
struct Input {
    kind: u8,
    base: u8,
    first: Param,
    second: Param,
    radius: Num,
    method: u8,
    budget: Budget,
    nearest: bool,
}

fn base(b: u8) -> Base {
    Base::ALL[usize::from(b) % Base::ALL.len()]
}

fn spec_of(input: &Input) -> SphereSpec {
    let base = base(input.base);
    let (a, b) = (input.first.0, input.second.0);
    match input.kind % 5 {
        0 => SphereSpec::Split { base, level: a },
        1 => SphereSpec::Geodesic { base, frequency: a },
        2 => SphereSpec::Uv {
            rings: a,
            segments: b,
        },
        3 => SphereSpec::NormalizedCube { subdivisions: a },
        _ => SphereSpec::SpherifiedCube { subdivisions: a },
    }
}

fn check_spec(spec: &SphereSpec, radius: f32) {
    let valid = spec.validate().is_ok();
    let _ = spec.label();
    let _ = (spec.method(), spec.parameter());
    let (f, v, e) = (
        spec.triangle_count(),
        spec.vertex_count(),
        spec.edge_count(),
    );
    if !valid {
        assert_eq!((f, v, e), (0, 0, 0), "{spec:?}");
    } else if f <= 1 << 58 {
        assert!(f >= spec.method().min_triangles(), "{spec:?}: {f}");
        assert_eq!(f % 2, 0, "{spec:?}");
        // Closed genus-0 meshes: V − E + F = 2.
        assert_eq!(v + f, e + 2, "{spec:?}: V {v} E {e} F {f}");
        assert_eq!(spec.bytes_needed(), 12 * (f + v));
    }
    let must_refuse = !valid || !RADIUS_RANGE.contains(&radius) || f > MAX_TRIANGLES;
    if !(must_refuse || f <= BUILD_LIMIT) {
        return;
    }
    let built = generate(spec, radius);
    if must_refuse {
        let refusal = built.expect_err("generate must refuse this");
        if valid && RADIUS_RANGE.contains(&radius) {
            assert!(matches!(refusal, TessError::TooLarge { .. }), "{refusal:?}");
        }
        return;
    }
    let mesh = built.unwrap_or_else(|e| panic!("{spec:?} r = {radius}: {e}"));
    assert_eq!(mesh.triangle_count() as u64, f, "{spec:?}");
    assert_eq!(mesh.vertex_count() as u64, v, "{spec:?}");
    for p in &mesh.positions {
        assert!(p.is_finite(), "{spec:?}: {p}");
        let off = (f64::from(p.length()) - f64::from(radius)).abs() / f64::from(radius);
        assert!(
            off <= 1e-6,
            "{spec:?} r = {radius}: |{p}| is {off} off the sphere"
        );
    }
    let mut keys: Vec<[u32; 3]> = mesh
        .positions
        .iter()
        .map(|p| p.to_array().map(f32::to_bits))
        .collect();
    keys.sort_unstable();
    keys.dedup();
    assert_eq!(keys.len(), mesh.vertex_count(), "{spec:?}: repeated vertex");
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
        assert!(
            (b - a).cross(c - a).length() > 0.0,
            "{spec:?}: zero-area {t:?}"
        );
    }
    mesh.to_mesh().expect("a generated sphere is a valid mesh");
    if f <= SPLIT_LIMIT {
        let step = split_step(&mesh, radius).expect("a small sphere splits");
        assert_eq!(step.pushed.triangle_count() as u64, 4 * f);
        assert_eq!(step.pushed.vertex_count() as u64, v + 3 * f / 2);
        // Pushed onto the sphere, it is the next level (numbered differently).
        if let SphereSpec::Split { base, level } = *spec {
            let next = SphereSpec::Split {
                base,
                level: level + 1,
            };
            let next = generate(&next, radius).expect("the next level is small too");
            let sorted = |m: &gfxlab_core::tessellation::TriMesh| {
                let mut keys: Vec<[u32; 3]> = m
                    .positions
                    .iter()
                    .map(|p| p.to_array().map(f32::to_bits))
                    .collect();
                keys.sort_unstable();
                keys
            };
            assert_eq!(sorted(&step.pushed), sorted(&next), "{spec:?} r = {radius}");
        }
    }
}

fuzz_target!(|input: Input| {
    let radius = input.radius.f32();
    let spec = spec_of(&input);
    check_spec(&spec, radius);

    let method = Method::ALL[usize::from(input.method) % Method::ALL.len()];
    let budget = input.budget.0;
    let fit = if input.nearest {
        Fit::Nearest
    } else {
        Fit::Under
    };
    match plan(method, budget, fit) {
        Ok(planned) => {
            assert!(budget >= method.min_triangles() && budget <= MAX_TRIANGLES);
            assert_eq!(planned.method(), method);
            planned.validate().expect("a planned spec is valid");
            let f = planned.triangle_count();
            assert!(
                f >= method.min_triangles() && f <= MAX_TRIANGLES,
                "{planned:?}"
            );
            if fit == Fit::Under {
                assert!(f <= budget, "{planned:?} over the budget {budget}");
            }
            check_spec(&planned, radius);
        }
        Err(TessError::BudgetTooLarge { .. }) => assert!(budget > MAX_TRIANGLES),
        Err(TessError::BudgetTooSmall { minimum, .. }) => {
            assert!(budget < minimum && minimum == method.min_triangles());
        }
        Err(e) => panic!("unexpected planner error: {e}"),
    }
});
