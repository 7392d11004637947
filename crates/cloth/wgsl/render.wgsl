// render: the cloth (and the obstacles) shaded with a flat normal from screen-space derivatives,
// two-sided, vertices a self contact moved this step blended to red. Vertex inputs: xyz + w (ignored),
// touched (u32). One uniform per draw: view-projection, base colour.

struct Draw {
    view_proj: mat4x4<f32>,
    front: vec4<f32>,
    back: vec4<f32>,
}

@group(0) @binding(0) var<uniform> draw: Draw;

struct Out {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) touched: f32,
}

@vertex
fn vs(@location(0) p: vec4<f32>, @location(1) touched: u32) -> Out {
    var out: Out;
    out.clip = draw.view_proj * vec4<f32>(p.xyz, 1.0);
    out.world = p.xyz;
    out.touched = f32(touched & 1u);
    return out;
}

@fragment
fn fs(in: Out, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let n = normalize(cross(dpdx(in.world), dpdy(in.world)));
    let light = normalize(vec3<f32>(0.35, 1.0, 0.55));
    let diffuse = abs(dot(n, light));
    var base = select(draw.back.rgb, draw.front.rgb, front);
    base = mix(base, vec3<f32>(0.9, 0.08, 0.05), in.touched);
    return vec4<f32>(base * (0.3 + 0.7 * diffuse), 1.0);
}
