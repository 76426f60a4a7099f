// gfxlab viewport shaders: meshes (with a constant-width wireframe overlay),
// screen-space lines and round points. Lighting is done in linear space and
// the result is encoded to sRGB here, because egui samples the Rgba8Unorm
// target as gamma-encoded colour.

struct Globals {
    clip_from_world: mat4x4<f32>,
    eye: vec4<f32>,
    // Unit vector toward the key light (world space).
    light_dir: vec4<f32>,
    // width, height, 1/width, 1/height in pixels.
    viewport: vec4<f32>,
};

struct MeshParams {
    // Linear RGB of the wireframe; alpha 0 turns the overlay off.
    wire_color: vec4<f32>,
    // x: wire width (px), y: surface opacity, z: 1 when the surface is drawn.
    params: vec4<f32>,
    // x: material (0 lit, 1 zebra, 2 curvature, 3 normals),
    // y: zebra stripes across half a turn / curvature scale, zw: unused.
    material: vec4<f32>,
    // Linear RGBA of a mesh drawn from shared vertices (vs_mesh_shared),
    // whose vertices carry no colour.
    base_color: vec4<f32>,
};

const MATERIAL_ZEBRA: f32 = 1.0;
const MATERIAL_CURVATURE: f32 = 2.0;

@group(0) @binding(0) var<uniform> globals: Globals;
@group(1) @binding(0) var<uniform> mesh: MeshParams;

fn encode_srgb(linear: vec3<f32>) -> vec3<f32> {
    let c = clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0));
    let lo = c * 12.92;
    let hi = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

fn decode_srgb(encoded: vec3<f32>) -> vec3<f32> {
    let c = clamp(encoded, vec3<f32>(0.0), vec3<f32>(1.0));
    let lo = c / 12.92;
    let hi = pow((c + 0.055) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, c <= vec3<f32>(0.04045));
}

// ---------------------------------------------------------------- meshes

struct MeshIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
    @location(3) bary: vec3<f32>,
    // 1 for a fan diagonal that the wireframe must not show, per opposite corner.
    @location(4) hide: vec3<f32>,
};

struct MeshOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
    @location(3) bary: vec3<f32>,
    @location(4) hide: vec3<f32>,
};

@vertex
fn vs_mesh(in: MeshIn) -> MeshOut {
    var out: MeshOut;
    out.clip = globals.clip_from_world * vec4<f32>(in.position, 1.0);
    out.world = in.position;
    out.normal = in.normal;
    out.color = in.color;
    out.bary = in.bary;
    out.hide = in.hide;
    return out;
}

// A large mesh drawn from shared vertices and an index buffer: position
// and normal only (24 bytes a vertex), one colour for the whole mesh, and
// no wireframe (no barycentrics per corner; the wire colour's alpha is 0).
struct SharedIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

@vertex
fn vs_mesh_shared(in: SharedIn) -> MeshOut {
    var out: MeshOut;
    out.clip = globals.clip_from_world * vec4<f32>(in.position, 1.0);
    out.world = in.position;
    out.normal = in.normal;
    out.color = mesh.base_color;
    out.bary = vec3<f32>(1.0);
    out.hide = vec3<f32>(1.0);
    return out;
}

@fragment
fn fs_mesh(in: MeshOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    // Derivatives first, in uniform control flow.
    let bary_px = fwidth(in.bary);

    var n = in.normal;
    let len = length(n);
    if len > 1e-12 {
        n = n / len;
    } else {
        n = normalize(globals.eye.xyz - in.world + vec3<f32>(1e-9));
    }
    var base = in.color.rgb;
    if !front {
        n = -n;
        // Back faces (the inside of a closed surface) are tinted so they read as "inside".
        base = base * vec3<f32>(0.55, 0.6, 0.8);
    }
    let l = globals.light_dir.xyz;
    let v = normalize(globals.eye.xyz - in.world + vec3<f32>(1e-9));
    let diffuse = max(dot(n, l), 0.0);
    let h = normalize(l + v);
    let specular = pow(max(dot(n, h), 0.0), 48.0) * 0.2;
    // Soft fill from the camera so faces turned from the key light stay readable.
    let fill = max(dot(n, v), 0.0) * 0.25;
    var rgb = base * (0.12 + 0.68 * diffuse + fill) + vec3<f32>(specular);

    // Materials for judging smoothness. Their derivatives are taken here, in
    // uniform control flow (the material is a uniform).
    let material = mesh.material.x;
    if material > 0.5 {
        // The stored normal (not flipped toward the viewer), unit length.
        let stored = in.normal / max(len, 1e-12);
        // Reflection lines: the reflected view direction's angle around the
        // world X axis picks a line light; sin() makes whole-turn-continuous
        // bands when `stripes` is a whole number.
        let r = reflect(-v, n);
        let wave = sin(atan2(r.y, r.z) * mesh.material.y);
        let wave_px = max(fwidth(wave), 1e-6);
        // Curvature estimate: how fast the unit normal turns per unit of
        // surface distance, both measured across one pixel.
        let normal_px = length(fwidth(stored));
        let world_px = length(fwidth(in.world));
        if material < MATERIAL_ZEBRA + 0.5 {
            let light = smoothstep(-wave_px, wave_px, wave);
            rgb = mix(vec3<f32>(0.015), vec3<f32>(0.85), light);
        } else if material < MATERIAL_CURVATURE + 0.5 {
            var k = 0.0;
            if world_px > 1e-20 {
                k = normal_px / world_px;
            }
            let t = clamp(k * mesh.material.y, 0.0, 1.0) * 3.0;
            let blue = vec3<f32>(0.02, 0.08, 0.85);
            let green = vec3<f32>(0.03, 0.6, 0.06);
            let yellow = vec3<f32>(0.9, 0.78, 0.02);
            let red = vec3<f32>(0.8, 0.03, 0.02);
            var ramp = mix(blue, green, clamp(t, 0.0, 1.0));
            ramp = mix(ramp, yellow, clamp(t - 1.0, 0.0, 1.0));
            ramp = mix(ramp, red, clamp(t - 2.0, 0.0, 1.0));
            rgb = ramp * (0.55 + 0.35 * diffuse + fill);
        } else {
            rgb = decode_srgb(0.5 * stored + vec3<f32>(0.5));
        }
    }

    var alpha = in.color.a * mesh.params.y;
    if mesh.params.z < 0.5 {
        rgb = vec3<f32>(0.0);
        alpha = 0.0;
    }

    if mesh.wire_color.a > 0.0 {
        let d = (in.bary + in.hide * 1e4) / max(bary_px, vec3<f32>(1e-7));
        let dist = min(d.x, min(d.y, d.z));
        let half_width = mesh.params.x * 0.5;
        let cover = (1.0 - smoothstep(half_width - 0.5, half_width + 0.5, dist)) * mesh.wire_color.a;
        rgb = mix(rgb, mesh.wire_color.rgb, cover);
        alpha = max(alpha, cover);
    }
    if alpha <= 0.002 {
        discard;
    }
    return vec4<f32>(encode_srgb(rgb), alpha);
}

// ---------------------------------------------------------------- lines

struct LineIn {
    @location(0) p0: vec3<f32>,
    @location(1) p1: vec3<f32>,
    @location(2) color: vec4<f32>,
    // x: width (px), y: dash (px, 0 = solid), z: gap (px), w: unused.
    @location(3) params: vec4<f32>,
};

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
    // Pixels along the line, times the clip w, and the clip w: their
    // perspective-correct quotient is the screen-linear distance along the
    // line (WebGL2's GLSL has no noperspective qualifier).
    @location(1) along_w: vec2<f32>,
    @location(2) @interpolate(flat, either) dash: vec2<f32>,
};

fn quad_corner(index: u32) -> vec2<f32> {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(0.0, -1.0),
        vec2<f32>(1.0, -1.0),
        vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, -1.0),
        vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, 1.0),
    );
    return corners[index % 6u];
}

// Pulls geometry drawn on a surface (edges, normals) slightly toward the eye.
const DEPTH_PULL: f32 = 2e-4;

@vertex
fn vs_line(@builtin(vertex_index) vertex: u32, in: LineIn) -> LineOut {
    var out: LineOut;
    out.color = in.color;
    out.dash = in.params.yz;
    var c0 = globals.clip_from_world * vec4<f32>(in.p0, 1.0);
    var c1 = globals.clip_from_world * vec4<f32>(in.p1, 1.0);
    if c0.z < 0.0 && c1.z < 0.0 {
        // Wholly behind the near plane.
        out.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
        out.along_w = vec2<f32>(0.0, 1.0);
        return out;
    }
    if c0.z < 0.0 {
        c0 = mix(c0, c1, c0.z / (c0.z - c1.z));
    }
    if c1.z < 0.0 {
        c1 = mix(c1, c0, c1.z / (c1.z - c0.z));
    }
    let half_size = globals.viewport.xy * 0.5;
    let s0 = c0.xy / c0.w * half_size;
    let s1 = c1.xy / c1.w * half_size;
    let length_px = length(s1 - s0);
    var dir = vec2<f32>(1.0, 0.0);
    if length_px > 1e-6 {
        dir = (s1 - s0) / length_px;
    }
    let normal = vec2<f32>(-dir.y, dir.x);
    let corner = quad_corner(vertex);
    let half_width = in.params.x * 0.5;
    var c = select(c0, c1, corner.x > 0.5);
    let offset_px = normal * corner.y * half_width + dir * (corner.x * 2.0 - 1.0) * half_width;
    c = vec4<f32>(c.xy + offset_px / half_size * c.w, c.z - DEPTH_PULL * c.w, c.w);
    out.clip = c;
    let along_px = corner.x * length_px + (corner.x * 2.0 - 1.0) * half_width;
    out.along_w = vec2<f32>(along_px * c.w, c.w);
    return out;
}

@fragment
fn fs_line(in: LineOut) -> @location(0) vec4<f32> {
    let period = in.dash.x + in.dash.y;
    if in.dash.x > 0.0 && period > 0.0 {
        let along_px = in.along_w.x / in.along_w.y;
        let phase = along_px - floor(along_px / period) * period;
        if phase > in.dash.x {
            discard;
        }
    }
    return vec4<f32>(encode_srgb(in.color.rgb), in.color.a);
}

// ---------------------------------------------------------------- points

struct PointIn {
    @location(0) position: vec3<f32>,
    @location(1) color: vec4<f32>,
    // x: radius (px).
    @location(2) params: vec4<f32>,
};

struct PointOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
    @location(1) offset_px: vec2<f32>,
    @location(2) @interpolate(flat, either) radius_px: f32,
};

@vertex
fn vs_point(@builtin(vertex_index) vertex: u32, in: PointIn) -> PointOut {
    var out: PointOut;
    out.color = in.color;
    out.radius_px = in.params.x;
    let c = globals.clip_from_world * vec4<f32>(in.position, 1.0);
    if c.z < 0.0 {
        out.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
        out.offset_px = vec2<f32>(0.0);
        return out;
    }
    let corner = quad_corner(vertex);
    let square = vec2<f32>(corner.x * 2.0 - 1.0, corner.y);
    let extent = in.params.x + 1.0;
    let half_size = globals.viewport.xy * 0.5;
    out.offset_px = square * extent;
    out.clip = vec4<f32>(c.xy + out.offset_px / half_size * c.w, c.z - 2.0 * DEPTH_PULL * c.w, c.w);
    return out;
}

@fragment
fn fs_point(in: PointOut) -> @location(0) vec4<f32> {
    let r = length(in.offset_px);
    if r > in.radius_px {
        discard;
    }
    // A thin dark rim keeps light points visible on light surfaces.
    let rim = smoothstep(in.radius_px - 2.0, in.radius_px - 1.0, r);
    let rgb = mix(in.color.rgb, in.color.rgb * 0.25, rim);
    return vec4<f32>(encode_srgb(rgb), in.color.a);
}
