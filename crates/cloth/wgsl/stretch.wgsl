// stretch: one colour of distance constraints (stretch edges, and the bending constraints that
// join a vertex to the one two steps along its grid line), projected Gauss-Seidel style. No two
// constraints of a colour share a vertex, so threads never race and the result is the same on
// every run. Inputs: params, colour (first, count; a dynamic-offset slot per colour), cons.
// In/out: pos. One thread per constraint of the colour. (No step parameters: binding 0 unused.)

struct Colour {
    first: u32,
    count: u32,
    _a: u32,
    _b: u32,
}

// i, j: vertices; rest length; stiffness in (0, 1].
struct Constraint {
    i: u32,
    j: u32,
    rest: f32,
    stiffness: f32,
}

@group(0) @binding(1) var<uniform> colour: Colour;
@group(0) @binding(2) var<storage, read_write> pos: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read> cons: array<Constraint>;

@compute @workgroup_size(64)
fn stretch(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let stride = stride_of(groups);
    for (var k = index_of(gid, groups); k < colour.count; k += stride) {
        let c = cons[colour.first + k];
        let xi = pos[c.i];
        let xj = pos[c.j];
        let wsum = xi.w + xj.w;
        let d = xj.xyz - xi.xyz;
        let len = length(d);
        if wsum <= 0.0 || len <= 0.0 {
            continue;
        }
        let corr = d * (c.stiffness * (len - c.rest) / (wsum * len));
        pos[c.i] = vec4<f32>(xi.xyz + corr * xi.w, xi.w);
        pos[c.j] = vec4<f32>(xj.xyz - corr * xj.w, xj.w);
    }
}
