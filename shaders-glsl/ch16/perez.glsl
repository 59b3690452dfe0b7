// Sec. 16.8: the Perez all-weather sky model, GLSL twin of renderer::effects::sky (same
// constants; z is up). perez_sky_rgb(T, view, sun) is the book's vertex shader (16.12)-(16.15)
// followed by its fragment shader ((16.19), Yxy -> XYZ -> linear RGB, clamped).
#ifndef PEREZ_GLSL
#define PEREZ_GLSL

const float PEREZ_PI = 3.14159265358979;

// (16.14)-(16.15). x_z, y_z: (T^2, T, 1) M (thetaS^3, thetaS^2, thetaS, 1); the equation's
// 0.00166 (the book's shader has 0.00165).
vec3 perez_zenith(float t, float theta_s) {
    float chi = (4.0 / 9.0 - t / 120.0) * (PEREZ_PI - 2.0 * theta_s);
    vec4 th = vec4(theta_s * theta_s * theta_s, theta_s * theta_s, theta_s, 1.0);
    vec3 tt = vec3(t * t, t, 1.0);
    float Y = (4.0453 * t - 4.9710) * tan(chi) - 0.2155 * t + 2.4192;
    float x = tt.x * dot(vec4(0.00166, -0.00375, 0.00209, 0.0), th)
            + tt.y * dot(vec4(-0.02903, 0.06377, -0.03202, 0.00394), th)
            + dot(vec4(0.11693, -0.21196, 0.06052, 0.25886), th);
    float y = tt.x * dot(vec4(0.00275, -0.0061, 0.00317, 0.0), th)
            + tt.y * dot(vec4(-0.04214, 0.0897, -0.04153, 0.00516), th)
            + dot(vec4(0.15346, -0.26756, 0.0667, 0.26688), th);
    return vec3(Y, x, y);
}

// (16.12) for Y, x and y with (16.16)-(16.18) at the shader's precision.
vec3 perez_func(float t, float cos_theta, float cos_gamma) {
    float gamma = acos(clamp(cos_gamma, -1.0, 1.0));
    float c2 = cos_gamma * cos_gamma;
    vec3 A = vec3(0.17872, -0.01925, -0.01669) * t + vec3(-1.46303, -0.25922, -0.26078);
    vec3 B = vec3(-0.35540, -0.06651, -0.09495) * t + vec3(0.42749, 0.00081, 0.00921);
    vec3 C = vec3(-0.02266, -0.00041, -0.00792) * t + vec3(5.32505, 0.21247, 0.21023);
    vec3 D = vec3(0.12064, -0.06409, -0.04405) * t + vec3(-2.57705, -0.89887, -1.65369);
    vec3 E = vec3(-0.06696, -0.00325, -0.01092) * t + vec3(0.37027, 0.04517, 0.05291);
    return (1.0 + A * exp(B / cos_theta)) * (1.0 + C * exp(D * gamma) + E * c2);
}

// (16.13) as the book's vertex shader: cos(theta) = max(v.z, 0) + 0.05, Y faded by
// smoothstep(0, 0.1, cos(thetaS)).
vec3 perez_sky_yxy(float t, vec3 v, vec3 l) {
    float cos_theta_s = clamp(l.z, -1.0, 1.0);
    vec3 z = perez_zenith(t, acos(cos_theta_s));
    vec3 yxy = z * perez_func(t, max(v.z, 0.0) + 0.05, dot(l, v))
             / perez_func(t, 1.0, cos_theta_s);
    yxy.x *= smoothstep(0.0, 0.1, cos_theta_s);
    return yxy;
}

// The book's fragment shader: (16.19), Yxy -> XYZ -> linear RGB (ch. 6's (6.5) rows; the
// listing's 0.055684 is a transposition of 0.055648), clamped to [0, 1].
vec3 perez_yxy_to_rgb(vec3 yxy) {
    float Y = 1.0 - exp(-yxy.x / 25.0);
    float ratio = Y / yxy.z;
    vec3 xyz = vec3(yxy.y * ratio, Y, ratio - yxy.y * ratio - Y);
    vec3 rgb = vec3(dot(vec3(3.240479, -1.53715, -0.49853), xyz),
                    dot(vec3(-0.969256, 1.875991, 0.041556), xyz),
                    dot(vec3(0.055648, -0.204043, 1.057311), xyz));
    return clamp(rgb, 0.0, 1.0);
}

vec3 perez_sky_rgb(float t, vec3 view, vec3 sun) {
    return perez_yxy_to_rgb(perez_sky_yxy(t, normalize(view), normalize(sun)));
}

#endif
