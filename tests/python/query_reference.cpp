// The C++ side of the Python query test (test_libclouds.py): the same queries through the
// C++ API, written as raw float32 for pytest to compare bit for bit with the module's.
//   query_reference SCENE.json POINTS.f32 OUT.f32
// POINTS.f32 holds N points, x y z interleaved; OUT.f32 receives, each N floats in this
// order: density (full), density (base), coverage, type, precipitation, height fraction,
// the sun's transmittance, and the converged transmittance and optical depth (64 steps) of
// the segments from each point to the next (the last to the first).
#include <clouds/clouds.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: query_reference SCENE.json POINTS.f32 OUT.f32\n");
    return 2;
  }
  try {
    const clouds::Scene scene = clouds::loadScene(argv[1]);
    std::ifstream in(argv[2], std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t n = bytes.size() / (3 * sizeof(float));
    std::vector<float> x(n), y(n), z(n), x1(n), y1(n), z1(n);
    for (size_t i = 0; i < n; ++i) {
      float p[3];
      std::memcpy(p, bytes.data() + 3 * sizeof(float) * i, sizeof p);
      x[i] = p[0], y[i] = p[1], z[i] = p[2];
    }
    for (size_t i = 0; i < n; ++i) x1[i] = x[(i + 1) % n], y1[i] = y[(i + 1) % n], z1[i] = z[(i + 1) % n];

    const clouds::CloudQuery q(scene, clouds::loadTextures(scene));
    std::vector<std::vector<float>> out(9, std::vector<float>(n));
    q.density({x, y, z}, out[0], clouds::DensityDetail::Full);
    q.density({x, y, z}, out[1], clouds::DensityDetail::Base);
    q.weather({x, y, z}, {out[2], out[3], out[4], out[5]});
    q.sunTransmittance({x, y, z}, out[6]);
    q.transmittance({x, y, z, x1, y1, z1}, {out[7], out[8], {}}, clouds::SegmentRule::Converged, 64);
    std::ofstream file(argv[3], std::ios::binary);
    for (const auto& v : out) file.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(float)));
    if (!file) throw clouds::Error(std::string(argv[3]) + ": cannot write");
  } catch (const clouds::Error& e) {
    std::fprintf(stderr, "query_reference: %s\n", e.what());
    return 1;
  }
  return 0;
}
