// The cloud shader of SHADER.md in reference mode, as a GLSL 4.30 compute shader: the port
// that GPU developers read next to the original HLSL and that `cloudcheck` is proven on.
//
// It is written the way a real port is written: the GPU's own texture filtering (texture
// units, fixed-point weights), its own exp, pow, sin and normalize, float32 everywhere but the
// shell intersection. It does NOT use libclouds' polynomials or its float filtering, so that
// the difference to the reference is the true floor of a correct GPU port.
//
// The host (apps/cloudgpu/gl_port.cpp) prepends `#version 430 core`, one `#define PASS_MARCH`
// or `#define PASS_UPSCALE`, the `#define BUG_*` of a porting-mistake variant, and the uniform
// block `ShaderUniforms u` generated from libclouds' own field list (clouds/gpu_port.h): every
// constant of the scene comes from the reference's derivation, none is derived here.
//
// Variants (a define each; bench/README.md, "GPU port", gives what each does to the plate):
//   BUG_HG_4PI            HG normalised by 1/(4 pi) instead of the original's * pi/4
//   BUG_MIP_DRIVER        textureLod with the raw lod: the driver's tie rule picks the level
//   BUG_TYPE_LERP_CLAMPED the cloud-type lerp's 2*type clamped to [0, 1]
//   BUG_BLUE_NOISE_V_DOWN the blue noise read with v growing downward
//   BUG_WEATHER_REPEAT    the weather map sampled with repeat instead of mirrored repeat
//   BUG_POWDER_SIGN       the powder term's cosine with the wrong sign
//   BUG_HALF_TEXEL        a half-texel offset in the weather lookup
//   BUG_CURL_SWIZZLE      the curl offset applied as (r, g, b) instead of (r, b, g)
//   BUG_STEPS_UNLERPED    the step count not lerped by rd.y
//   BUG_LINEAR_OUTPUT     the colour linearised (pow 2.2) as a linear-space engine would
//   BUG_CONE_UNSCALED     the light-cone offsets not scaled by (k + 1)
//   BUG_HEIGHT_RECOMPUTED the height fraction recomputed after the back-up (the quirk "fixed")

layout(local_size_x = 8, local_size_y = 8) in;

// ---- textures (samplers bound by the host with SHADER.md 2's states) ----
layout(binding = 0) uniform sampler3D shapeTex;       // repeat, bilinear within a level, nearest level
layout(binding = 1) uniform sampler3D detailTex;      // the same
layout(binding = 2) uniform sampler2D weatherTex;     // mirrored repeat, bilinear
layout(binding = 3) uniform sampler2D curlTex;        // repeat, bilinear
layout(binding = 4) uniform sampler2D blueNoiseTex;   // repeat, bilinear
layout(binding = 5) uniform sampler2D altoTex;        // repeat, bilinear
layout(binding = 6) uniform sampler2D weatherRepeat;  // the weather map with repeat (BUG_WEATHER_REPEAT)
layout(binding = 7) uniform sampler2D accumulated;    // PASS_UPSCALE: the frame sums, clamp to edge, bilinear
layout(binding = 8) uniform sampler2D accumulatedAux; // PASS_UPSCALE: (volume alpha sum, first hit, samples sum)

// ---- per plate / per frame (plain uniforms) ----
uniform vec3 camRight, camUp, camForward;  // clouds::PortFrame
uniform float tanHalfFov, aspect;          // the PLATE's aspect
uniform ivec2 cloudSize;                   // floor(w/ds), floor(h/ds)
uniform ivec2 plateSize;
uniform int jitterMode;                    // 0 off, 1 white, 2 blue
uniform int frameIndex;                    // 0 writes the sums, later frames add
uniform int frameCount;
uniform vec3 frameJitter;                  // blue-noise offset (x, y), white-noise tau
uniform int shapeLevels, detailLevels;
uniform float depthSky;                    // 100 * far_plane: no terrain in this port

layout(binding = 0, rgba32f) uniform image2D sumImage;  // premultiplied RGBA, summed over frames
layout(binding = 1, rgba32f) uniform image2D auxImage;  // (volume alpha sum, first hit min, samples sum, 0)
layout(binding = 2, rgba32f) uniform image2D plateRgba; // PASS_UPSCALE output
layout(binding = 3, rgba32f) uniform image2D plateAux;  // (volume alpha, cloud distance, samples, 0)

// ---- HLSL vocabulary ----
float saturate(float x) { return clamp(x, 0.0, 1.0); }  // NaN -> 0 on GPUs (min/max take the number)
vec3 saturate(vec3 x) { return clamp(x, 0.0, 1.0); }
vec4 saturate(vec4 x) { return clamp(x, 0.0, 1.0); }
float remap(float v, float a, float b, float c, float d) { return c + (v - a) / (b - a) * (d - c); }
// HLSL's smoothstep; GLSL's own is undefined for e0 >= e1, which the unclamped type lerp reaches
float smoothstepH(float e0, float e1, float x) {
  float t = saturate((x - e0) / (e1 - e0));
  return t * t * (3.0 - 2.0 * t);
}

#ifdef PASS_MARCH

// ---- geometry (SHADER.md 3) ----
// The shader's float quadratic (clouds.sphere_intersection "gpu-float").
vec3 sphereHitFloat(vec3 ro, vec3 rd, float radius) {
  vec3 l = ro - u.planetCenter;
  float b = 2.0 * dot(rd, l);
  float c = dot(l, l) - radius * radius;
  float D = b * b - 4.0 * c;
  float sq = sqrt(max(D, 0.0));
  float q = b > 0.0 ? -0.5 * (b + sq) : -0.5 * (b - sq);
  float h1 = q, h2 = c / q;
  float t0 = min(h1, h2), t1 = max(h1, h2);
  float t = t0 < 0.0 ? t1 : t0;
  bool behind = t < 0.0;
  bool tangent = abs(D) - 0.00005 <= 0.0;
  if (tangent) t = -0.5 * b;
  if (D < 0.0 || (behind && !tangent)) t = 0.0;
  return ro + rd * t;
}

// The default "robust" form: the quadratic's constant term from altitude differences, in
// double, so that the distance stays right at planet scale (docs/DECISIONS.md, "Shell intersections").
float shellDistance(vec3 rd, double alt) {
  double R = double(u.sphereSize);
  dvec3 q = dvec3(u.cameraPos) - dvec3(u.zeroPoint);
  dvec3 d = dvec3(rd);
  double a = d.x * d.x + d.y * d.y + d.z * d.z;
  double bh = d.x * q.x + d.y * (q.y + R) + d.z * q.z;
  double c = q.x * q.x + q.z * q.z + (q.y - alt) * (2.0 * R + q.y + alt);
  double D = 4.0 * (bh * bh - a * c);
  if (D < 0.0) return 0.0;
  double s = sqrt(0.25 * D);
  double qq = bh > 0.0 ? -(bh + s) : -(bh - s);
  double r0 = qq / a, r1 = c / qq;
  double t0 = min(r0, r1), t1 = max(r0, r1);
  double t = t0 < 0.0 ? t1 : t0;
  if (t < 0.0) t = 0.0;
  if (abs(D) - 0.00005 <= 0.0) t = -bh / a;
  return float(t);
}

vec3 shellHit(vec3 ro, vec3 rd, float radius, double alt) {
  if (u.gpuFloatIntersection != 0) return sphereHitFloat(ro, rd, radius);
  return ro + rd * shellDistance(rd, alt);
}

// ---- weather and density (SHADER.md 4) ----
float heightFraction(vec3 p) {
  return saturate((distance(p, u.planetCenter) - (u.sphereSize + u.cloudHeightMin)) / u.thickness);
}

vec3 sampleWeather(vec3 p) {
  vec2 uv = (p.xz + u.coverageWindOffset) * u.weatherScale;
#ifdef BUG_HALF_TEXEL
  uv += 0.5 / vec2(textureSize(weatherTex, 0));
#endif
#ifdef BUG_WEATHER_REPEAT
  vec3 w = textureLod(weatherRepeat, uv, 0.0).rgb;
#else
  vec3 w = textureLod(weatherTex, uv, 0.0).rgb;
#endif
  return vec3(saturate(w.r - u.coverage), w.g, w.b);
}

// tex3Dlod's level: floor(lod + 0.5) clamped to the chain, computed here and passed as an
// integer, because OpenGL rounds a tie (the cone's 0.5 and 1.5) down.
float mipLevel(float lod, int levels) {
#ifdef BUG_MIP_DRIVER
  return lod;
#else
  return float(clamp(int(floor(lod + 0.5)), 0, levels - 1));
#endif
}

float cloudTypeGradient(float type, float h) {
  float t1 = type * 2.0;  // unclamped in the original (quirk kept)
#ifdef BUG_TYPE_LERP_CLAMPED
  t1 = saturate(t1);
#endif
  float t2 = saturate((type - 0.5) * 2.0);
  vec4 g = mix(mix(u.gradientLow, u.gradientMed, t1), u.gradientHigh, t2);
  return smoothstepH(g.x, g.y, h) - smoothstepH(g.z, g.w, h);
}

float cloudDensity(vec3 p, float h, vec3 W, float lod, bool detail) {
  vec3 q = p + u.windOffset;
  q = q + (u.windDirection * h) * 700.0;  // shear
  float s;
  if (u.debugNoLowFreq != 0) {
    s = remap(0.7, u.lowFreqMin, u.lowFreqMax, 0.0, 1.0);
  } else {
    float shape = textureLod(shapeTex, q * u.scale, mipLevel(lod, shapeLevels)).r;
    s = remap(shape * pow(1.2 - h, 0.1), u.lowFreqMin, u.lowFreqMax, 0.0, 1.0);
  }
  s *= cloudTypeGradient(W.g, h);
  s = saturate(remap(s, saturate(h / W.r), 1.0, 0.0, 1.0)) * W.r;
  if (u.debugNoHighFreq != 0) {
    s = remap(s, 0.2, 1.0, 0.0, 1.0);
  } else if (s > 0.0 && detail) {
    if (u.debugNoCurl == 0) {
      vec3 c = textureLod(curlTex, p.xz * u.curlDistortScale, 0.0).rgb * 2.0 - 1.0;
#ifdef BUG_CURL_SWIZZLE
      q += (c * h) * u.curlDistortAmount;
#else
      q += (vec3(c.r, c.b, c.g) * h) * u.curlDistortAmount;
#endif
    }
    float n = textureLod(detailTex, q * u.detailScale, mipLevel(lod, detailLevels)).r;
    float m = mix(1.0 - n, n, saturate(h * 10.0));
    s = remap(s, m * u.highFreqModifier, 1.0, 0.0, 1.0);
  }
  return max(s * u.sampleMultiplier, 0.0);
}

// ---- light (SHADER.md 5) ----
float beer(float x) {
  float d = -x * u.density;
  return max(exp(d), 0.7 * exp(d * 0.5));
}

float henyeyGreenstein(float c, float g) {
  float g2 = g * g;
  if (u.convergent != 0)  // the stable form of the convergent mode
    return ((1.0 - g) * (1.0 + g)) / pow((1.0 - g) * (1.0 - g) + (2.0 * g) * (1.0 - c), 1.5) / 4.0 * 3.1415;
#ifdef BUG_HG_4PI
  return (1.0 - g2) / pow(1.0 + g2 - 2.0 * g * c, 1.5) / (4.0 * 3.14159265);
#else
  return (1.0 - g2) / pow(1.0 + g2 - 2.0 * g * c, 1.5) / 4.0 * 3.1415;  // sic: * pi/4
#endif
}

float phaseMax(float c) { return max(henyeyGreenstein(c, u.gForward), henyeyGreenstein(c, u.gBackward)); }

float powder(float x, float c) {
#ifdef BUG_POWDER_SIGN
  return mix(1.0, 1.0 - exp(-2.0 * x), saturate(0.5 + 0.5 * c));
#else
  return mix(1.0, 1.0 - exp(-2.0 * x), saturate(0.5 - 0.5 * c));
#endif
}

float lightEnergy(float x, float c, float d) { return 2.0 * beer(x) * powder(d, c) * (phaseMax(c) * 0.07 + 0.8); }

float hashSin(float n) { return 2.0 * fract(sin(n) * 43758.5453123) - 1.0; }

const vec3 kCone[5] = vec3[5](vec3(-0.6, -0.8, -0.2), vec3(1.0, -0.3, 0.0), vec3(-0.7, 0.0, 0.7),
                              vec3(-0.2, 0.6, -0.8), vec3(0.4, 0.3, 0.9));

vec3 lightCone(vec3 p, float cosAngle, float d, float lod, inout float samples) {
  vec3 L = u.sunDir;
  float acc = 0.0;
  for (int k = 0; k < 5; ++k) {
    p += L * u.lightStepLength;
    vec3 dir = u.randomUnitSphere != 0 ? normalize(vec3(hashSin(p.x), hashSin(p.y), hashSin(p.z))) : kCone[k];
#ifdef BUG_CONE_UNSCALED
    vec3 o = (dir * u.lightStepLength) * u.lightConeRadius;
#else
    vec3 o = ((dir * u.lightStepLength) * u.lightConeRadius) * float(k + 1);
#endif
    vec3 x = p + o;
    vec3 W = sampleWeather(x);
    acc += cloudDensity(x, heightFraction(x), W, lod + float(k) * 0.5, true) * (W.b + 1.0);
  }
  samples += 6.0;
  if (u.slowLighting != 0) {
    p += L * (24.0 * u.lightStepLength);
    vec3 W = sampleWeather(p);
    acc += cloudDensity(p, heightFraction(p), W, lod, true) * 2.0;
    for (int j = 0; j < 23; ++j) {
      p += L * (4.25 * u.lightStepLength);
      W = sampleWeather(p);
      if (W.r > 0.05) {
        acc += cloudDensity(p, heightFraction(p), W, lod, true);
        samples += 1.0;
      }
    }
  } else {
    p += L * (32.0 * u.lightStepLength);
    vec3 W = sampleWeather(p);
    acc += cloudDensity(p, heightFraction(p), W, lod + 2.0, false) * (W.b + 1.0) * 3.0;
  }
  return lightEnergy(acc, cosAngle, d) * u.sunColor;
}

// ---- the march (SHADER.md 4) ----
vec4 raymarch(vec3 ro, vec3 pos, vec3 v, float steps, float depth, float cosAngle, inout float firstHit,
              inout float samples) {
  vec4 res = vec4(0.0);
  float big = u.bigSteps != 0 ? 3.0 : 1.0;
  float zeroCount = 0.0, stepLength = big, i = 0.0;
  float stepLen = length(v);
  vec3 lastDirect = vec3(0.0);
  while (true) {
    if (!(i < steps) || distance(ro, pos) >= depth || res.a >= u.earlyTermination) break;
    float h = heightFraction(pos);
    if (u.allowInClouds != 0 && (pos.y < u.zeroPoint.y || h < 0.0 || h > 1.0)) break;
    vec3 W = sampleWeather(pos);
    if (W.r <= 0.1) {  // pos moves by the old stepLength, i by the new one
      pos += v * stepLength;
      zeroCount += 1.0;
      stepLength = zeroCount > 10.0 ? big : 1.0;
      i += stepLength;
      continue;
    }
    float d = saturate(cloudDensity(pos, h, W, 0.0, true));
    samples += 1.0;
    if (d > 0.0) {
      zeroCount = 0.0;
      if (stepLength > 1.0) {  // came in with a big step: back up
        float delta = stepLength - 1.0;
        i -= delta;
        pos -= v * delta;
#ifdef BUG_HEIGHT_RECOMPUTED
        h = heightFraction(pos);
#endif
        W = sampleWeather(pos);
        d = saturate(cloudDensity(pos, h, W, 0.0, true));  // h not recomputed (quirk)
        samples += 1.0;
      }
      firstHit = min(firstHit, distance(ro, pos));
      float t = 1.0 - res.a;
      float a = d;
      if (u.convergent != 0) a = 1.0 - exp(-(d * u.sigmaPerDensity) * stepLen);
      vec3 direct = lastDirect;
      if (!(u.lightCutoff > 0.0 && t < u.lightCutoff)) {
        direct = lightCone(pos, cosAngle, d, 0.0, samples) * u.sunLightFactor;
        lastDirect = direct;
      }
      vec3 ambient = mix(u.cloudBaseColor, u.cloudTopColor, h) * u.ambientLightFactor;
      vec4 particle = vec4((direct + ambient) * a, a);
      res = t * particle + res;
    } else {
      zeroCount += 1.0;
    }
    stepLength = zeroCount > 10.0 ? big : 1.0;
    pos += v * stepLength;
    i += stepLength;
  }
  return res;
}

// ---- the high 2D layer (SHADER.md 6) ----
vec4 highClouds(vec3 ro, vec3 rd, float depth, float cosAngle) {
  vec3 p = shellHit(ro, rd, u.sphereSize + u.cloudHeightMax + 3000.0, double(u.cloudHeightMax) + 3000.0);
  float dist = distance(ro, p);
  if (!(dist < depth && p.y > u.zeroPoint.y && dist > 0.0)) return vec4(0.0);
  vec2 xz = p.xz + u.highCloudsWindOffset;
  float alto = textureLod(altoTex, xz * u.highCloudsScale, 0.0).r * 2.0;
  float cov = saturate(textureLod(weatherTex, xz * u.coverageHighScale, 0.0).r - u.coverageHigh);
  alto = remap(alto, 1.0 - cov, 1.0, 0.0, 1.0) * cov;
  vec3 direct = phaseMax(cosAngle) * u.sunColor * (u.sunLightFactor * 0.2);
  vec3 ambient = u.cloudTopColor * (u.ambientLightFactor * 1.5);
  return saturate(vec4(min(ambient + direct, vec3(0.7)) * alto, alto));
}

// The original's rand() with HLSL's fmod (truncating): 2 frac(sin(fmod(dot(uv, k), 3.14)) 43758.5453) - 1.
float whiteJitter(vec2 uv, float tau) {
  vec2 x = uv + vec2(2.0, 3.0) * tau;
  float dt = x.x * 12.9898 + x.y * 78.233;
  float sn = dt - 3.14 * trunc(dt / 3.14);
  return 2.0 * fract(sin(sn) * 43758.5453) - 1.0;
}

vec4 over(vec4 top, vec4 bottom) { return bottom * (1.0 - top.a) + top; }

void main() {
  ivec2 pix = ivec2(gl_GlobalInvocationID.xy);
  if (pix.x >= cloudSize.x || pix.y >= cloudSize.y) return;
  // pixel centre, v up (row 0 of the images is the TOP row of the plate)
  float U = (float(pix.x) + 0.5) / float(cloudSize.x);
  float V = 1.0 - (float(pix.y) + 0.5) / float(cloudSize.y);
  vec3 rd = normalize(camRight * ((2.0 * U - 1.0) * tanHalfFov * aspect) + camUp * ((2.0 * V - 1.0) * tanHalfFov) +
                      camForward);
  vec3 ro = u.cameraPos;
  float depth = depthSky;

  vec4 result = vec4(0.0);
  float volumeAlpha = 0.0, firstHit = depthSky, samples = 0.0;
  float rIn = u.sphereSize + u.cloudHeightMin, rOut = u.sphereSize + u.cloudHeightMax;
  float camDist = distance(u.cameraPos, u.planetCenter);
  vec3 rs = ro, re = ro;
  bool live = true, above = false;
  if (u.allowInClouds == 0 || camDist < rIn) {
    rs = shellHit(ro, rd, rIn, double(u.cloudHeightMin));
    live = !(rs.y < u.zeroPoint.y);  // below the horizon: the whole result is 0
    re = shellHit(ro, rd, rOut, double(u.cloudHeightMax));
  } else if (camDist > rOut) {
    rs = shellHit(ro, rd, rOut, double(u.cloudHeightMax));
    re = rs + rd * u.farPlane;
    above = true;
  } else {
    re = ro + rd * u.farPlane;
  }

  if (live) {
#ifdef BUG_STEPS_UNLERPED
    float steps = u.steps;
#else
    float steps = mix(u.steps, u.steps * 0.5, rd.y);
#endif
    float stepSize = distance(re, rs) / steps;
    float j = 0.0;
    if (jitterMode == 1) {
      j = whiteJitter(vec2(U, V), frameJitter.z);
    } else if (jitterMode == 2) {
#ifdef BUG_BLUE_NOISE_V_DOWN
      float vb = 1.0 - V;
#else
      float vb = V;
#endif
      vec2 bn = vec2(textureSize(blueNoiseTex, 0));
      vec2 uv = vec2(((U + frameJitter.x) * float(cloudSize.x)) * (1.0 / bn.x),
                     ((vb + frameJitter.y) * float(cloudSize.y)) * (1.0 / bn.y));
      j = textureLod(blueNoiseTex, uv, 0.0).r * 2.0 - 1.0;
    }
    rs += ((rd * stepSize) * j) * (3.0 * 0.75);
    float cosAngle = dot(rd, u.sunDir);
    vec4 high = highClouds(ro, rd, depth, cosAngle);
    vec4 vol = raymarch(ro, rs, rd * stepSize, steps, depth, cosAngle, firstHit, samples);
    result = above ? over(high, vol) : over(vol, high);
    volumeAlpha = vol.a;
  }
#ifdef BUG_LINEAR_OUTPUT
  result.rgb = pow(result.rgb, vec3(2.2));
#endif

  if (frameIndex == 0) {
    imageStore(sumImage, pix, result);
    imageStore(auxImage, pix, vec4(volumeAlpha, firstHit, samples, 0.0));
  } else {
    vec4 aux = imageLoad(auxImage, pix);
    imageStore(sumImage, pix, imageLoad(sumImage, pix) + result);
    imageStore(auxImage, pix, vec4(aux.x + volumeAlpha, min(aux.y, firstHit), aux.z + samples, 0.0));
  }
}

#endif  // PASS_MARCH

#ifdef PASS_UPSCALE

// The frame mean at the plate's resolution: RGBA and volume alpha bilinear with clamp to edge
// (the texture unit's own filter, at texel centres), distance and samples nearest
// (x * s / d); an exact copy when the sizes match.
void main() {
  ivec2 pix = ivec2(gl_GlobalInvocationID.xy);
  if (pix.x >= plateSize.x || pix.y >= plateSize.y) return;
  float inv = 1.0 / float(frameCount);
  vec4 rgba;
  float alpha;
  ivec2 nearest = min(cloudSize - 1, (pix * cloudSize) / plateSize);
  vec4 auxNearest = texelFetch(accumulatedAux, nearest, 0);
  if (cloudSize == plateSize) {
    rgba = texelFetch(accumulated, pix, 0);
    alpha = auxNearest.x;
  } else {
    vec2 uv = (vec2(pix) + 0.5) / vec2(plateSize);
    rgba = textureLod(accumulated, uv, 0.0);
    alpha = textureLod(accumulatedAux, uv, 0.0).x;
  }
  imageStore(plateRgba, pix, rgba * inv);
  imageStore(plateAux, pix, vec4(alpha * inv, auxNearest.y, auxNearest.z * inv, 0.0));
}

#endif  // PASS_UPSCALE
