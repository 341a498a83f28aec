// The delta form factor weighting of a batch of item buffers, on the graphics card.
//
// `gather`: each covered pixel adds its weight to its solid's accumulator of the triangle (and side)
// it sees. Weights are 64-bit fixed point (units of 2^-60) split into two 32-bit words, added with
// the carry by hand: integer sums do not depend on the order of the additions, so the result is
// the same on every run and every device. The first pixel to reach an accumulator appends it to
// the list of touched ones.
// `prepare`: the dispatch size of `compact` from the number of touched accumulators.
// `compact`: each touched accumulator is written out as (slot, low word, high word) and cleared.

struct Params {
    tile_width: u32,
    tile_height: u32,
    tiles_across: u32,
    tiles: u32,
    // Accumulators per solid: the triangles, twice when both sides count.
    keys: u32,
    triangles: u32,
    sided: u32,
    capacity: u32,
};

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var items: texture_2d<u32>;
// Per pixel of a tile: (low, high) words of its weight.
@group(0) @binding(2) var<storage, read> weights: array<vec2<u32>>;
// Per slot (solid × key): low word, high word, pixel count.
@group(0) @binding(3) var<storage, read_write> sums: array<atomic<u32>>;
@group(0) @binding(4) var<storage, read_write> touched: array<u32>;
// [0]: touched accumulators; [1..4]: the indirect dispatch of `compact`.
@group(0) @binding(5) var<storage, read_write> counter: array<atomic<u32>>;
@group(0) @binding(6) var<storage, read_write> entries: array<u32>;

const EMPTY: u32 = 0xffffffffu;
const BACK: u32 = 0x80000000u;
const GROUP: u32 = 256u;

@compute @workgroup_size(256)
fn gather(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let i = gid.x + gid.y * groups.x * GROUP;
    let tile_pixels = params.tile_width * params.tile_height;
    if i >= params.tiles * tile_pixels {
        return;
    }
    let tile = i / tile_pixels;
    let p = i % tile_pixels;
    let x = (tile % params.tiles_across) * params.tile_width + p % params.tile_width;
    let y = (tile / params.tiles_across) * params.tile_height + p / params.tile_width;
    let item = textureLoad(items, vec2<u32>(x, y), 0).x;
    if item == EMPTY {
        return;
    }
    let back = (item & BACK) != 0u;
    if back && params.sided == 0u {
        return;
    }
    let w = weights[p];
    if w.x == 0u && w.y == 0u {
        return;
    }
    var key = item & ~BACK;
    if back {
        key += params.triangles;
    }
    let slot = tile * params.keys + key;
    let old = atomicAdd(&sums[3u * slot], w.x);
    let carry = select(0u, 1u, old > EMPTY - w.x);
    if w.y + carry != 0u {
        atomicAdd(&sums[3u * slot + 1u], w.y + carry);
    }
    if atomicAdd(&sums[3u * slot + 2u], 1u) == 0u {
        let e = atomicAdd(&counter[0], 1u);
        if e < params.capacity {
            touched[e] = slot;
        }
    }
}

@compute @workgroup_size(1)
fn prepare() {
    let n = min(atomicLoad(&counter[0]), params.capacity);
    atomicStore(&counter[1], (n + GROUP - 1u) / GROUP);
    atomicStore(&counter[2], 1u);
    atomicStore(&counter[3], 1u);
}

@compute @workgroup_size(256)
fn compact(@builtin(global_invocation_id) gid: vec3<u32>) {
    let e = gid.x;
    if e >= min(atomicLoad(&counter[0]), params.capacity) {
        return;
    }
    let slot = touched[e];
    entries[3u * e] = slot;
    entries[3u * e + 1u] = atomicLoad(&sums[3u * slot]);
    entries[3u * e + 2u] = atomicLoad(&sums[3u * slot + 1u]);
    atomicStore(&sums[3u * slot], 0u);
    atomicStore(&sums[3u * slot + 1u], 0u);
    atomicStore(&sums[3u * slot + 2u], 0u);
}
