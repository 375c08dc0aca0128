// libclouds.Query: clouds/query.h over numpy arrays. Points and directions come in as
// float32 (N, 3) and go to the library as its structure-of-arrays columns (the one copy,
// of the input); results are fresh arrays the library writes into directly.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <clouds/query.h>

#include "bindings.h"

namespace clouds::python {

namespace {

/// What Python holds of a query: the prepared object (immutable and thread-safe, so the GIL
/// is released while it answers).
struct PyQuery {
  std::unique_ptr<CloudQuery> query;
};

using FloatArray = nb::ndarray<nb::numpy, float>;

QueryPoints pointsOf(const Columns& c) { return {c.x, c.y, c.z}; }

nb::dict arrays(std::initializer_list<std::pair<const char*, FloatArray>> items) {
  nb::dict d;
  for (const auto& [name, a] : items) d[name] = nb::cast(a);
  return d;
}

}  // namespace

void bindQuery(nb::module_& m) {
  nb::class_<PyQuery>(m, "Query",
                      "Queries of the cloud field at points and along rays (docs/QUERY.md): points are "
                      "float32 (N, 3) arrays in world metres; every result agrees with the plate as the "
                      "C++ API's does.")
      .def(
          "__init__",
          [](PyQuery* self, const Scene& scene, nb::object textures, const std::string& isa) {
            std::shared_ptr<const TextureSet> set = texturesOr(textures, scene);
            QueryOptions options;
            options.isa = parseIsa(isa);
            std::unique_ptr<CloudQuery> q;
            {
              nb::gil_scoped_release release;
              q = std::make_unique<CloudQuery>(scene, std::move(set), options);
            }
            new (self) PyQuery{std::move(q)};
          },
          nb::arg("scene"), nb::arg("textures") = nb::none(), nb::kw_only(), nb::arg("isa") = "auto")
      .def_prop_ro("isa", [](const PyQuery& q) { return std::string(q.query->isa()); })
      .def_prop_ro("frames", [](const PyQuery& q) { return q.query->frames(); })
      .def_prop_ro("scene", [](const PyQuery& q) { return q.query->scene(); })
      .def(
          "density",
          [](const PyQuery& q, const AnyArrayStrided& points, bool detail) {
            const Columns c = columnsOf(points, "points");
            std::vector<float> out(c.size());
            {
              nb::gil_scoped_release release;
              q.query->density(pointsOf(c), out, detail ? DensityDetail::Full : DensityDetail::Base);
            }
            return ownedArray(std::move(out), {c.size()});
          },
          nb::arg("points"), nb::arg("detail") = true,
          "The shader's density at each point (detail=False: without the detail erosion), (N,).")
      .def(
          "weather",
          [](const PyQuery& q, const AnyArrayStrided& points) {
            const Columns c = columnsOf(points, "points");
            const size_t n = c.size();
            std::vector<float> coverage(n), type(n), precipitation(n), heightFraction(n);
            {
              nb::gil_scoped_release release;
              q.query->weather(pointsOf(c), {coverage, type, precipitation, heightFraction});
            }
            return arrays({{"coverage", ownedArray(std::move(coverage), {n})},
                           {"type", ownedArray(std::move(type), {n})},
                           {"precipitation", ownedArray(std::move(precipitation), {n})},
                           {"height_fraction", ownedArray(std::move(heightFraction), {n})}});
          },
          nb::arg("points"), "The weather map's values and the height fraction at each point: a dict of (N,).")
      .def(
          "transmittance",
          [](const PyQuery& q, const AnyArrayStrided& starts, const AnyArrayStrided& ends, const std::string& rule,
             int steps) {
            const Columns a = columnsOf(starts, "starts"), b = columnsOf(ends, "ends");
            if (a.size() != b.size())
              throw nb::value_error(("ends has " + std::to_string(b.size()) + " points, starts " +
                                     std::to_string(a.size())).c_str());
            SegmentRule r;
            if (rule == "converged") r = SegmentRule::Converged;
            else if (rule == "march") r = SegmentRule::March;
            else throw nb::value_error(("rule must be 'converged' or 'march', got '" + rule + "'").c_str());
            const size_t n = a.size();
            std::vector<float> t(n), tau(n), samples(n);
            {
              nb::gil_scoped_release release;
              q.query->transmittance({a.x, a.y, a.z, b.x, b.y, b.z}, {t, tau, samples}, r, steps);
            }
            return arrays({{"transmittance", ownedArray(std::move(t), {n})},
                           {"optical_depth", ownedArray(std::move(tau), {n})},
                           {"samples", ownedArray(std::move(samples), {n})}});
          },
          nb::arg("starts"), nb::arg("ends"), nb::arg("rule") = "converged", nb::arg("steps") = 256,
          "Transmittance, optical depth and density samples of each segment (rule 'converged' with "
          "`steps` samples, or 'march': the plate's own march rules): a dict of (N,).")
      .def(
          "sun_transmittance",
          [](const PyQuery& q, const AnyArrayStrided& points) {
            const Columns c = columnsOf(points, "points");
            std::vector<float> out(c.size());
            {
              nb::gil_scoped_release release;
              q.query->sunTransmittance(pointsOf(c), out);
            }
            return ownedArray(std::move(out), {c.size()});
          },
          nb::arg("points"), "The sun's transmittance through the layer from each point (the terrain's cloud shadow), (N,).")
      .def(
          "radiance",
          [](const PyQuery& q, const AnyArrayStrided& directions, std::optional<AnyArrayStrided> jitter, int frames,
             std::optional<AnyArrayStrided> depth, std::optional<AnyArrayStrided> origin) {
            const Columns d = columnsOf(directions, "directions");
            const size_t n = d.size();
            QueryRays rays;
            rays.dx = d.x, rays.dy = d.y, rays.dz = d.z;
            rays.frames = frames;
            if (jitter) rays.jitter = {floatsOf(*jitter, size_t(std::max(frames, 0)) * n, "jitter"), size_t(std::max(frames, 0)) * n};
            if (depth) rays.depth = {floatsOf(*depth, n, "depth"), n};
            if (origin) rays.origin = floatsOf(*origin, 3, "origin");
            std::vector<float> rgba(4 * n), alpha(n), distance(n), samples(n);
            {
              nb::gil_scoped_release release;
              q.query->radiance(rays, {rgba, alpha, distance, samples});
            }
            return arrays({{"rgba", ownedArray(std::move(rgba), {n, 4})},
                           {"volume_alpha", ownedArray(std::move(alpha), {n})},
                           {"cloud_distance", ownedArray(std::move(distance), {n})},
                           {"samples", ownedArray(std::move(samples), {n})}});
          },
          nb::arg("directions"), nb::arg("jitter") = nb::none(), nb::arg("frames") = 1, nb::arg("depth") = nb::none(),
          nb::arg("origin") = nb::none(),
          "The radiance of each ray from the camera (or `origin`, 3 floats): what the cloud image's pixel holds "
          "for that direction, jitter (frames x N, frame-major) and depth: a dict of rgba (N, 4), "
          "volume_alpha, cloud_distance, samples (N,).")
      .def(
          "camera_rays",
          [](const PyQuery& q, const AnyArrayStrided& px, const AnyArrayStrided& py) {
            const std::vector<int> x = intsOf(px, "px"), y = intsOf(py, "py");
            if (x.size() != y.size())
              throw nb::value_error(("py has " + std::to_string(y.size()) + " values, px " + std::to_string(x.size())).c_str());
            const size_t n = x.size(), frames = size_t(q.query->frames());
            std::vector<float> dx(n), dy(n), dz(n), jitter(frames * n);
            {
              nb::gil_scoped_release release;
              q.query->cameraRays(x, y, dx, dy, dz, jitter);
            }
            std::vector<float> directions(3 * n);
            for (size_t i = 0; i < n; ++i) directions[3 * i] = dx[i], directions[3 * i + 1] = dy[i], directions[3 * i + 2] = dz[i];
            return nb::make_tuple(ownedArray(std::move(directions), {n, 3}), ownedArray(std::move(jitter), {frames, n}));
          },
          nb::arg("px"), nb::arg("py"),
          "The plate's own rays at cloud-image pixels (px, py), row 0 = top: directions (N, 3) and the "
          "jitter of every frame (frames, N), ready for radiance(directions, jitter, frames).");
}

}  // namespace clouds::python
