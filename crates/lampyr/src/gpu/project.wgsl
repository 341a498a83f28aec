// Item buffers of projection solids (hemicube, cubic tetrahedron), drawn on the graphics card.
//
// Each draw renders every triangle of the scene into one face of one solid: a viewport of the
// batch's atlas. The clip position of a corner p (relative to the scene's origin, as the eye is) is
// (X·d, Y·d, near, W·d) with d = p − eye: W·d is the distance w along the face's axis, so that the
// depth near/w is the CPU rasteriser's 1/w up to the constant near, and nearer is larger.

struct FaceView {
    x: vec4<f32>,
    y: vec4<f32>,
    w: vec4<f32>,
    // xyz: the eye; w: the near distance.
    eye: vec4<f32>,
};

@group(0) @binding(0) var<uniform> view: FaceView;

struct Corner {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat) id: u32,
};

const BACK: u32 = 0x80000000u;

@vertex
fn corner(@location(0) position: vec3<f32>, @location(1) id: u32) -> Corner {
    let d = position - view.eye.xyz;
    var out: Corner;
    out.clip = vec4<f32>(dot(view.x.xyz, d), dot(view.y.xyz, d), view.eye.w, dot(view.w.xyz, d));
    out.id = id;
    return out;
}

@fragment
fn item(corner: Corner, @builtin(front_facing) front: bool) -> @location(0) u32 {
    return select(corner.id | BACK, corner.id, front);
}
