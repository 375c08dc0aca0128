// Derived uniforms, step curve, sun and wind (SHADER.md 1.1-1.5).
//
// Computed in float32 like the original's C# script, so the values match what Unity
// handed the shader; angles go through double only for sin/cos (accurate, then rounded).
#include "kernel/uniforms.h"

#include "kernel/gpu_math.h"

#include <algorithm>
#include <cmath>

namespace clouds::kernel {

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

float sinDeg(float d) { return float(std::sin(double(d) * kDegToRad)); }
float cosDeg(float d) { return float(std::cos(double(d) * kDegToRad)); }

Vec3<float> toVec3(const Float3& a) { return {a[0], a[1], a[2]}; }
Vec4<float> toVec4(const std::array<float, 4>& a) { return {a[0], a[1], a[2], a[3]}; }

struct CurveKey {
  float time, value, inSlope, outSlope;
};
// Unity AnimationCurve keys of the original's step-density adjustment (in = out slope).
constexpr CurveKey kStepCurve[] = {
    {-0.0012444332f, 2.48885f, -11.911563f, -11.911563f},
    {0.2500767f, 1.0782424f, -0.5240349f, -0.5240349f},
    {0.49958354f, 0.9970559f, -0.208904f, -0.208904f},
    {0.9988698f, 0.9138626f, -0.08610645f, -0.08610645f},
};

}  // namespace

float stepDensityCurve(float t) {
  constexpr int n = sizeof(kStepCurve) / sizeof(kStepCurve[0]);
  if (!(t > kStepCurve[0].time)) return kStepCurve[0].value;  // clamped (NaN too)
  if (t >= kStepCurve[n - 1].time) return kStepCurve[n - 1].value;
  int k = 0;
  while (t > kStepCurve[k + 1].time) ++k;
  const CurveKey& a = kStepCurve[k];
  const CurveKey& b = kStepCurve[k + 1];
  float dt = b.time - a.time;
  float s = (t - a.time) / dt;
  float s2 = s * s, s3 = s2 * s;
  // cubic Hermite basis
  float h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  return h00 * a.value + h10 * dt * a.outSlope + h01 * b.value + h11 * dt * b.inSlope;
}

Vec3<float> sunDirection(float elevationDeg, float azimuthDeg) {
  float ce = cosDeg(elevationDeg), se = sinDeg(elevationDeg);
  float ca = cosDeg(azimuthDeg), sa = sinDeg(azimuthDeg);
  return {-sa * ce, se, -ca * ce};
}

ShaderUniforms computeUniforms(const Scene& scene) {
  const CloudParams& c = scene.clouds;
  ShaderUniforms u{};
  u.cameraPos = toVec3(scene.camera.position);
  u.zeroPoint = {0.f, 0.f, 0.f};
  u.sphereSize = c.planet_radius;
  u.planetCenter = {0.f, -c.planet_radius, 0.f};
  u.cloudHeightMin = c.cloud_start_height;
  u.cloudHeightMax = c.cloud_start_height + c.cloud_thickness;
  u.thickness = c.cloud_thickness;
  u.farPlane = scene.camera.far_plane;

  float noiseScale = 0.00001f + c.scale * 0.0004f;
  u.scale = noiseScale;
  u.detailScale = c.detail_scale * noiseScale;
  u.curlDistortScale = c.curl_distort_scale * noiseScale;
  u.curlDistortAmount = 150.f + c.curl_distort_amount;
  u.weatherScale = c.weather_scale * 0.00025f;
  u.lowFreqMin = c.low_freq_min;
  u.lowFreqMax = c.low_freq_max;
  u.highFreqModifier = c.high_freq_modifier;
  u.coverage = 1.f - c.coverage;
  u.coverageHigh = 1.f - c.coverage_high;
  u.coverageHighScale = c.high_coverage_scale * c.weather_scale * 0.001f;
  u.highCloudsScale = c.high_clouds_scale * 0.002f;
  const bool convergent = c.integration == Integration::Convergent;
  // the step curve compensates the reference's per-step alpha; convergent needs none
  u.sampleMultiplier = c.cloud_sample_multiplier *
                       (c.adjust_density && !convergent ? stepDensityCurve(float(c.steps) / 256.f) : 1.f);
  u.gradientLow = toVec4(c.gradient_low);
  u.gradientMed = toVec4(c.gradient_med);
  u.gradientHigh = toVec4(c.gradient_high);

  // Wind at time t (1.5)
  const float t = scene.time_s, gm = c.global_multiplier;
  u.windDirection = {cosDeg(c.wind_direction), -0.25f, sinDeg(c.wind_direction)};
  u.windOffset = u.windDirection * (c.wind_speed * gm * t);
  float half = 0.5f / u.weatherScale;
  float cw = c.coverage_wind_speed * gm * t;
  u.coverageWindOffset = {half + cw * cosDeg(c.coverage_wind_direction), half + cw * sinDeg(c.coverage_wind_direction)};
  float hw = c.high_clouds_wind_speed * gm * t;
  u.highCloudsWindOffset = {1500.f + hw * cosDeg(c.high_clouds_wind_direction),
                            -900.f + hw * sinDeg(c.high_clouds_wind_direction)};

  // Sun (1.4)
  u.sunDir = sunDirection(scene.sun.elevation_deg, scene.sun.azimuth_deg);
  const float e = scene.sun.elevation_deg;
  float ramp = e >= 0.f ? 1.f : (e >= -30.f ? (e + 30.f) / 30.f : 0.f);
  u.cloudBaseColor = toVec3(c.cloud_base_color);
  u.cloudTopColor = toVec3(c.cloud_top_color);
  u.gForward = c.hg_g_forward;
  if (e >= 0.f) {
    u.sunColor = toVec3(c.high_sun_color);
    u.sunLightFactor = c.sun_light_factor;
    u.ambientLightFactor = c.ambient_light_factor;
    u.gBackward = -c.hg_g_backward;
  } else {
    Vec3<float> lo = toVec3(c.low_sun_color), hi = toVec3(c.high_sun_color);
    float r2 = ramp * ramp;
    u.sunColor = {lerp(lo.x, hi.x, r2), lerp(lo.y, hi.y, r2), lerp(lo.z, hi.z, r2)};
    u.sunLightFactor = c.sun_light_factor * ramp;
    u.ambientLightFactor = std::fmax(0.02f, c.ambient_light_factor * ramp);
    u.gBackward = -c.hg_g_backward * ramp * ramp * ramp;
  }
  u.lightStepLength = c.light_step_length;
  u.lightConeRadius = c.light_cone_radius;
  u.density = c.density;

  u.steps = float(c.steps);
  u.allowInClouds = c.allow_in_clouds;
  u.randomUnitSphere = c.random_unit_sphere;
  u.slowLighting = c.slow_lighting;
  u.debugNoLowFreq = c.debug_no_low_freq;
  u.debugNoHighFreq = c.debug_no_high_freq;
  u.debugNoCurl = c.debug_no_curl;
  u.gpuFloatIntersection = c.sphere_intersection == SphereIntersection::GpuFloat;
  u.convergent = convergent;
  u.bigSteps = c.big_steps;
  u.earlyTermination = c.early_termination;
  u.lightCutoff = c.light_cutoff;
  // Convergent extinction: a sample density d is sigma = d / L per metre with L the
  // reference's vertical step at its default 128 steps (thickness / 64), so that the two
  // modes agree to first order at the original's settings.
  u.sigmaPerDensity = 64.f / c.cloud_thickness;
  if (convergent) {  // the stable HG form needs |g| < 1
    u.gForward = std::clamp(u.gForward, -0.9999f, 0.9999f);
    u.gBackward = std::clamp(u.gBackward, -0.9999f, 0.9999f);
  }
  return u;
}

}  // namespace clouds::kernel
