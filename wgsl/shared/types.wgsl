// Shared declarations, prepended to every stage shader.
// Keep in sync with src/types.rs (sizes are checked by tests/shaders.rs).

// Frame-wide parameters: one uniform, written when the mesh or thickness changes.
struct Params {
    num_tris: u32,
    num_verts: u32,
    levels: u32,        // L = ceil(log2 k): depth of the complete tree
    virtual_len: u32,   // 2^L: slots of the padded per-level sort layout
    pos_offset: u32,    // first position, in f32 words, inside the position buffer
    pos_stride: u32,    // words between consecutive positions (3 for packed [f32; 3])
    ownership: u32,     // 1: R-triangle ownership; 0: every triangle tests all its features
    sort_pairs: u32,    // 1: canonical_order also orders the triangle pairs (they are read back)
    half_h: f32,        // box inflation h/2
    h2: f32,            // h^2, the narrow-phase acceptance threshold
    pad_rel: f32,       // extra outward rounding relative to |coordinate| (see refit)
    end_offset: u32,    // CCD: first end-of-step position, in words (stride pos_stride)
    cap_pairs: u32,
    cap_vf: u32,
    cap_ee: u32,
    cap_ccd: u32,       // records per ccd list; 0: no CCD (no swept boxes, no ccd stage)
    num_edges: u32,     // unique edges (canonical_order's edge-edge buckets)
    pad0: u32,
    pad1: u32,
    pad2: u32,
}

// Per-dispatch values, one 256-byte slot each in a prebuilt table, picked by dynamic offset.
struct PassParams {
    level: u32,      // tree level being built or refitted
    seg: u32,        // B = 2^(L - level): virtual slots per node of this level
    kk: u32,         // bitonic stage size
    j: u32,          // bitonic step distance
    mode: u32,       // sort_local: 0 = sort from fresh keys, 1 = finish a merge at stage kk
    first_node: u32, // first heap index of the level (2^level - 1)
    node_count: u32, // nodes of that level handled by this dispatch
    span: u32,       // refit chunk: levels climbed, `level` down to `level + 1 - span`;
                     // merge_global: bitonic steps taken
}

// A BVH node: 32 bytes. `rank` is the largest left-to-right leaf rank under the node, so a
// traversal from leaf r can skip subtrees holding only ranks <= r (each pair found once).
struct Node {
    lo: vec3<f32>,
    rank: u32,
    hi: vec3<f32>,
    tri: u32,        // the leaf's triangle, NONE for internal nodes
}

struct VertexFace {
    v: u32,
    f: u32,
    dist: f32,
    b0: f32,
    b1: f32,
    b2: f32,
}

struct EdgeEdge {
    a0: u32,
    a1: u32,
    b0: u32,
    b1: u32,
    dist: f32,
    s: f32,
    t: f32,
    edge: u32,          // id of edge (a0, a1): canonical_order's major key
}

// Continuous impacts (ccd): earliest time t in [0, 1] and the closest point's weights at t.
struct VertexFaceCcd {
    v: u32,
    f: u32,
    t: f32,
    b0: f32,
    b1: f32,
    b2: f32,
}

struct EdgeEdgeCcd {
    a0: u32,
    a1: u32,
    b0: u32,
    b1: u32,
    t: f32,
    s: f32,
    u: f32,
    _pad: u32,
}

// Per-obstacle values of the cloth_object stage (one uniform per obstacle).
struct ObjectParams {
    obstacle: u32,   // the obstacle's id (index in add order)
    num_tris: u32,   // its triangles (leaves of its tree)
    pos_offset: u32, // its positions' layout, as Params.pos_offset / pos_stride
    pos_stride: u32,
    cap_pairs: u32,  // capacities of the cloth_object lists (shared by every obstacle)
    cap_vf: u32,
    cap_fv: u32,
    cap_ee: u32,
    end_offset: u32, // CCD: the obstacle's first end-of-step position, in words (stride pos_stride)
    cap_ccd: u32,    // records per cloth_object_ccd list; 0: no continuous cloth-object tests
    order_counters: u32, // cloth_object_order: first of its lists' three counter slots (C_OVF or
                         // C_OVF_CCD, the caps then cap_ccd)
    _pad: u32,
}

// A (cloth triangle, obstacle triangle) candidate: indices, both ownership masks (cloth in bits
// 0..5, obstacle in 8..13) and both triangles' vertices, so the narrow phase binds no topology.
struct ObjectPair {
    tris: vec4<u32>,     // cloth triangle, obstacle triangle, masks, 0
    cloth: vec4<u32>,    // cloth triangle's vertices, 0
    obstacle: vec4<u32>, // obstacle triangle's vertices, 0
}

// Cloth vertex v within h of face f of obstacle `obstacle`; b* weights of that face's vertices.
struct ObstacleVertexFace {
    v: u32,
    obstacle: u32,
    f: u32,
    dist: f32,
    b0: f32,
    b1: f32,
    b2: f32,
    _pad: u32,
}

// Obstacle vertex v within h of cloth face f; b* weights of the cloth face's vertices.
struct ObstacleFaceVertex {
    f: u32,
    obstacle: u32,
    v: u32,
    dist: f32,
    b0: f32,
    b1: f32,
    b2: f32,
    _pad: u32,
}

// Cloth edge (a0 < a1) and obstacle edge (b0 < b1); closest points a0 + s(a1 - a0), b0 + t(b1 - b0).
struct ObstacleEdgeEdge {
    a0: u32,
    a1: u32,
    obstacle: u32,
    b0: u32,
    b1: u32,
    dist: f32,
    s: f32,
    t: f32,
}

// Continuous cloth-object impacts (cloth_object_ccd): earliest t in [0, 1], weights at t.
struct ObstacleVertexFaceCcd {
    v: u32,
    obstacle: u32,
    f: u32,
    t: f32,
    b0: f32,
    b1: f32,
    b2: f32,
    _pad: u32,
}

struct ObstacleFaceVertexCcd {
    f: u32,
    obstacle: u32,
    v: u32,
    t: f32,
    b0: f32,
    b1: f32,
    b2: f32,
    _pad: u32,
}

struct ObstacleEdgeEdgeCcd {
    a0: u32,
    a1: u32,
    obstacle: u32,
    b0: u32,
    b1: u32,
    t: f32,
    s: f32,
    u: f32,
}

const NONE: u32 = 0xffffffffu;
// counters[] slots
const C_PAIRS: u32 = 0u;
const C_VF: u32 = 1u;
const C_EE: u32 = 2u;
const C_FLAGS: u32 = 3u;
const C_VISITS: u32 = 4u;  // nodes the traversal tested: the tree's cost, for the rebuild policy
const C_OVF: u32 = 5u;     // cloth vertex - obstacle face
const C_OFV: u32 = 6u;     // cloth face - obstacle vertex
const C_OEE: u32 = 7u;     // cloth edge - obstacle edge
const C_VF_CCD: u32 = 8u;  // continuous impacts (ccd)
const C_EE_CCD: u32 = 9u;
const C_OPAIRS: u32 = 10u; // (cloth triangle, obstacle triangle) candidates, all obstacles
const C_OVF_CCD: u32 = 11u; // continuous cloth-object impacts (cloth_object_ccd)
const C_OFV_CCD: u32 = 12u;
const C_OEE_CCD: u32 = 13u;
// bits of counters[C_FLAGS]
const FLAG_NONFINITE: u32 = 1u;
const FLAG_WRAPPED: u32 = 2u;         // a record counter passed 2^32 - 1: its count is wrong
const FLAG_VISITS_WRAPPED: u32 = 4u;  // the visit counter passed 2^32 - 1
const FLAG_UNORDERED: u32 = 8u;       // canonical_order left a list out of order (see there)
const FLAG_LOOP_CUT: u32 = 16u;       // a traversal loop ended before its stack did (see traverse)

// bit of a pair's second index: the two triangles share a vertex
const ADJACENT_BIT: u32 = 0x80000000u;

// Longest segment the `rank` steps of canonical_order and cloth_object_order order (their loop
// runs once per record of the segment); a longer one is copied unordered and the host sorts
// (never on real meshes: a vertex's records number dozens).
const RANK_MAX: u32 = 8192u;

// f32 -> u32 with the same order (negative values flipped), for atomic min/max and sort keys.
fn ordered_bits(x: f32) -> u32 {
    let b = bitcast<u32>(x);
    return select(b | 0x80000000u, ~b, (b & 0x80000000u) != 0u);
}

fn from_ordered_bits(u: u32) -> f32 {
    return bitcast<f32>(select(~u, u & 0x7fffffffu, (u & 0x80000000u) != 0u));
}

fn is_finite_f32(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

// Linear workgroup id for grids folded into 2-D (dispatches are limited to 65535 per dimension).
fn linear_workgroup(wid: vec3<u32>, nwg: vec3<u32>) -> u32 {
    return wid.y * nwg.x + wid.x;
}

// Build rules shared by the per-level stages and `subtree` (one definition each).

// A centroid as node bounds in centroid_aabb's encoding: widening is a max on every component,
// the min is stored complemented, and all-zero means empty.
fn encode_bounds(c: vec3<f32>) -> array<u32, 6> {
    return array<u32, 6>(
        ~ordered_bits(c.x), ~ordered_bits(c.y), ~ordered_bits(c.z),
        ordered_bits(c.x), ordered_bits(c.y), ordered_bits(c.z));
}

// Union of two encoded bounds.
fn widen(a: array<u32, 6>, b: array<u32, 6>) -> array<u32, 6> {
    var r = a;
    for (var i = 0u; i < 6u; i++) {
        r[i] = max(a[i], b[i]);
    }
    return r;
}

// The split axis of encoded bounds: largest centroid extent, the lowest axis on ties.
fn split_axis(e: array<u32, 6>) -> u32 {
    let lo = vec3<f32>(from_ordered_bits(~e[0]), from_ordered_bits(~e[1]), from_ordered_bits(~e[2]));
    let hi = vec3<f32>(from_ordered_bits(e[3]), from_ordered_bits(e[4]), from_ordered_bits(e[5]));
    let ext = hi - lo;
    var axis = 0u;
    if (ext.y > ext.x) {
        axis = 1u;
    }
    if (ext.z > max(ext.x, ext.y)) {
        axis = 2u;
    }
    return axis;
}

// The paper's Eq. 1: triangles going left out of `count` at a node whose subtree has depth
// `lp` = L - level (the count that keeps the tree complete).
fn left_count(count: u32, lp: u32) -> u32 {
    if (4u * count < 3u * (1u << lp)) {
        return count - (1u << (lp - 2u));
    }
    return 1u << (lp - 1u);
}

// Bitonic sort of (key, triangle) slots, shared by bitonic_sort and subtree.
fn key_greater(a: vec2<u32>, b: vec2<u32>) -> bool {
    return a.x > b.x || (a.x == b.x && a.y > b.y);
}

// Index of the lower element of compare-exchange pair q at distance j.
fn pair_low(q: u32, j: u32) -> u32 {
    return ((q & ~(j - 1u)) << 1u) | (q & (j - 1u));
}

// Blocks of `seg` slots sort ascending: at the last stage (kk = seg) every pair ascends.
fn ascending(slot: u32, kk: u32, seg: u32) -> bool {
    return kk >= seg || (slot & kk) == 0u;
}
