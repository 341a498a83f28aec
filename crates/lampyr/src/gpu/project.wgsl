// Item buffers of projection solids (hemicube, cubic tetrahedron), drawn on the graphics card.
//
// Each draw renders every triangle of the scene into one face of one solid: a viewport of the
// batch's atlas. The clip position of a corner p (relative to the scene's origin, as the eye is) is
// (X·d, Y·d, near, W·d) with d = p − eye: W·d is the distance w along the face's axis, and the
// constant z = near clips what is nearer than near. The depth written is w itself over the far
// distance, interpolated per pixel: w is linear in space, so its perspective-correct interpolant
// is exact at the pixel centre, and its precision is uniform, about 6e-8 of the far distance.
// (Hardware depth would be near/w, which OpenGL's remapping of z from [−1, 1] reduces to an
// absolute precision of 6e-8 on values of order near/w: relative errors of per cent.)
//
// A triangle whose plane passes within `near` of the eye is seen edge-on and covers nothing (the
// CPU finds its determinant zero, or culls it in the tangent plane); drawn, the rounding of its
// corners would smear it over the horizon's pixels, the more the nearer it comes to the eye (the
// patch's own triangle, its coplanar neighbours). So it is dropped, by the same test at its three
// corners: its unit normal and the offset n·p of its plane are attributes of each corner.

struct FaceView {
    // xyz: the row; x.w: 1 / the far distance.
    x: vec4<f32>,
    y: vec4<f32>,
    w: vec4<f32>,
    // xyz: the eye; w: the near distance.
    eye: vec4<f32>,
};

@group(0) @binding(0) var<uniform> view: FaceView;

struct Corner {
    @builtin(position) clip: vec4<f32>,
    // The triangle's id, with BACK set where the eye is behind its plane.
    @location(0) @interpolate(flat) item: u32,
    // The distance along the face's axis over the far distance.
    @location(1) depth: f32,
};

const BACK: u32 = 0x80000000u;

@vertex
fn corner(
    @location(0) position: vec3<f32>,
    @location(1) id: u32,
    @location(2) plane: vec4<f32>,
) -> Corner {
    let d = position - view.eye.xyz;
    var out: Corner;
    let w = dot(view.w.xyz, d);
    out.clip = vec4<f32>(dot(view.x.xyz, d), dot(view.y.xyz, d), view.eye.w, w);
    out.depth = w * view.x.w;
    let height = dot(plane.xyz, view.eye.xyz) - plane.w;
    if abs(height) <= view.eye.w {
        out.clip = vec4<f32>(0.0, 0.0, -1.0, 1.0); // outside the depth range: clipped
    }
    // The side seen, from the eye's side of the plane as on the CPU: the winding on the screen
    // can turn over where the rasteriser snaps the corners of a triangle smaller than a pixel.
    out.item = select(id | BACK, id, height > 0.0);
    return out;
}

struct Pixel {
    @location(0) item: u32,
    @builtin(frag_depth) depth: f32,
};

@fragment
fn item(corner: Corner) -> Pixel {
    var out: Pixel;
    out.item = corner.item;
    out.depth = clamp(corner.depth, 0.0, 1.0);
    return out;
}
