// Splatting indirect illumination (16.17): the secondary lights (VPLs) the select pass picks
// from the reflective shadow map, and the block the splat and composite passes share.

struct Vpl {
    vec4 position;  // xyz world, w splat radius (0: no light)
    vec4 normal;    // xyz world
    vec4 flux;      // rgb flux of the texels it stands for
};

layout(set = 0, binding = 6) uniform Splat {
    mat4 viewProj;   // world -> camera clip
    mat4 invView;    // eye -> world
    mat4 lightViewProj;
    mat4 invLightViewProj;
    vec4 frustum;    // tanHalf.xy, image size
    vec4 light;      // xyz unit direction to the light, w irradiance E
    vec4 params;     // indirect scale, min d^2 (one stratum's area), epsilon, strata per side
    vec4 shading;    // shadow bias, PCF radius, ambient, normal offset
} splat;
#ifdef VPL_WRITER
layout(std430, set = 0, binding = 7) buffer Vpls {
    Vpl vpls[];
};
#else
layout(std430, set = 0, binding = 7) readonly buffer Vpls {
    Vpl vpls[];
};
#endif

