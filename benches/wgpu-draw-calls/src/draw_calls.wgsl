// ashlar's draw-calls scene (shaders-glsl/ch09/draw-calls.vert and .frag) in WGSL.
//
// GLSL picks the object's source and the shading with specialization constants; here each
// choice is its own entry point, so that every pipeline compiles only its own fetch:
//   vs_push     object from immediate data (push constants)     SOURCE = 0
//   vs_dynamic  object from a uniform at a dynamic offset        SOURCE = 1
//   vs_storage  object i from a storage buffer by instance index SOURCE = 2
//   fs_lit      flat colour with a fixed directional light       SHADE = 0
//   fs_id       the object's colour alone                        SHADE = 1

struct Object {
    // xy: centre (x right, y up, -1..1), zw: scale of the unit box in x and y
    place: vec4<f32>,
    color: vec4<f32>,
}

var<immediate> push: Object;
@group(0) @binding(0) var<uniform> dyn_object: Object;
@group(0) @binding(1) var<storage, read> objects: array<Object>;

struct VertexIn {
    @location(0) position: vec3<f32>, // unit box, -0.5..0.5
    @location(2) normal: vec3<f32>,
}

struct VertexOut {
    @builtin(position) position: vec4<f32>,
    @location(0) @interpolate(flat) color: vec4<f32>,
    @location(1) normal: vec3<f32>,
}

// A fixed tilt so that three faces of every box face the viewer (columns, as GLSL's mat3).
const TILT = mat3x3<f32>(
    vec3<f32>(0.7071, 0.4082, -0.5774),
    vec3<f32>(0.0, 0.8165, 0.5774),
    vec3<f32>(0.7071, -0.4082, 0.5774),
);

fn place(o: Object, v: VertexIn) -> VertexOut {
    let p = TILT * v.position;
    var out: VertexOut;
    out.normal = TILT * v.normal;
    out.color = o.color;
    // Orthographic, y up and z towards the viewer. wgpu's clip space has y up already (its
    // Vulkan backend flips it), so unlike the GLSL, y is not negated here; depth 0..1 into the
    // screen (nearer is smaller).
    let xy = o.place.xy + o.place.zw * p.xy;
    out.position = vec4<f32>(xy.x, xy.y, 0.5 - 0.4 * p.z, 1.0);
    return out;
}

@vertex
fn vs_push(v: VertexIn) -> VertexOut {
    return place(push, v);
}

@vertex
fn vs_dynamic(v: VertexIn) -> VertexOut {
    return place(dyn_object, v);
}

@vertex
fn vs_storage(v: VertexIn, @builtin(instance_index) instance: u32) -> VertexOut {
    return place(objects[instance], v);
}

@fragment
fn fs_lit(in: VertexOut) -> @location(0) vec4<f32> {
    // Light from the upper left, on the viewer's side (y up, z towards the viewer).
    let d = max(dot(normalize(in.normal), normalize(vec3<f32>(-0.4, 0.6, 0.7))), 0.0);
    return vec4<f32>(in.color.rgb * (0.35 + 0.65 * d), 1.0);
}

@fragment
fn fs_id(in: VertexOut) -> @location(0) vec4<f32> {
    return in.color;
}
