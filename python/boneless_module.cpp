// Python bindings (pybind11 + NumPy): `import boneless`.
//   boneless.Rig.load(path) / rig.save(path); rig.vertex_count, rig.marker_names,
//   rig.rest_positions, rig.triangles
//   rig.decode(targets: float[F, M, 3], valid: bool[F, M] | None, threads=0) -> float32[F, V, 3]
//       frames decoded in order by one decoder (warm start from the previous frame, as in playback)
//   boneless.read_c3d(path) / read_bvh(path) -> (labels, points float32[F, N, 3], valid bool[F, N], rate)
//       (the reader's warnings, e.g. a truncated file, issued as Python UserWarnings)
//   boneless.read_mesh(path) -> (positions float32[V, 3], triangles uint32[T, 3])
//   boneless.bake(mesh_path, markers: {name: vertex} | marker-map path, opt_fraction=0.03) -> Rig
//   boneless.Clip(rig_path, clip_path, fps=0, frames="A:B", threads=0): the retargeted, decoded clip as
//       `boneless export` plays it: frame_count, rate, targets(i) -> (float32[M, 3], bool[M]) (frames
//       whose markers are all valid), positions(i)
//       warnings: the reader's and the clip's warnings (also issued as Python UserWarnings)
//   boneless.export(rig_path, clip_path, output, fps=0, keys=0, step=False, frames="", threads=0) -> frames written
//       (the clip's warnings issued as UserWarnings, as the CLI prints them)
// Errors raise boneless.InputError with the same one-line message the CLI prints.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstring>
#include <memory>
#include <thread>

#include "core/error.h"
#include "meshio/marker_map.h"
#include "meshio/mesh_io.h"
#include "mocap_io/bvh_stream.h"
#include "mocap_io/c3d_stream.h"
#include "mocap_io/marker_stream.h"
#include "pipeline/clip_source.h"
#include "pipeline/export.h"
#include "pipeline/playback.h"
#include "solver/decoder.h"
#include "solver/rig.h"
#include "solver/rig_file.h"

namespace py = pybind11;
using namespace boneless;

namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

FloatArray vec3_array(std::span<const Vec3f> v, std::size_t frames = 0) {
  FloatArray out = frames ? FloatArray({frames, v.size() / frames, std::size_t(3)}) : FloatArray({v.size(), std::size_t(3)});
  std::memcpy(out.mutable_data(), v.data(), v.size() * sizeof(Vec3f));
  return out;
}

// Each of a reader's or the clip's warnings (e.g. a truncated C3D) as a Python UserWarning; an
// exception raised by a warnings filter ("error") propagates.
void warn_all(const std::vector<std::string>& warnings, const std::string& prefix = "") {
  for (const auto& w : warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, (prefix + w).c_str(), 1) != 0) throw py::error_already_set();
}

py::tuple read_stream(const std::filesystem::path& path) {
  std::unique_ptr<mocap::MarkerStream> s = mocap::open_marker_stream(path);
  const std::size_t F = std::size_t(s->frame_count()), N = s->marker_count();
  FloatArray points({F, N, std::size_t(3)});
  py::array_t<bool> valid({F, N});
  float* p = points.mutable_data();
  bool* v = valid.mutable_data();
  mocap::MarkerFrame frame;
  {
    py::gil_scoped_release release;
    for (std::size_t f = 0; f < F; ++f) {
      s->read(std::int64_t(f), frame);
      std::memcpy(p + f * N * 3, frame.positions.data(), N * sizeof(Vec3f));
      for (std::size_t k = 0; k < N; ++k) v[f * N + k] = frame.valid[k] != 0;
    }
  }
  if (auto* c3d = dynamic_cast<const mocap::C3dMarkerStream*>(s.get())) warn_all(c3d->reader().info().warnings, path.filename().string() + ": ");
  if (auto* bvh = dynamic_cast<const mocap::BvhMarkerStream*>(s.get())) warn_all(bvh->reader().info().warnings, path.filename().string() + ": ");
  return py::make_tuple(s->labels(), points, valid, s->rate());
}

struct PyRig {
  std::shared_ptr<const solver::Rig> rig;
};

FloatArray decode(const PyRig& r, FloatArray targets, std::optional<py::array_t<bool, py::array::c_style | py::array::forcecast>> valid,
                  unsigned threads, double soft_misfit) {
  const solver::Rig& rig = *r.rig;
  const std::size_t M = rig.marker_count();
  if (targets.ndim() != 3 || std::size_t(targets.shape(1)) != M || targets.shape(2) != 3)
    throw InputError("decode", "targets", "expected an array of shape [frames, " + std::to_string(M) + ", 3]");
  const std::size_t F = std::size_t(targets.shape(0));
  if (valid && (valid->ndim() != 2 || std::size_t(valid->shape(0)) != F || std::size_t(valid->shape(1)) != M))
    throw InputError("decode", "valid", "expected an array of shape [" + std::to_string(F) + ", " + std::to_string(M) + "]");
  const std::size_t V = rig.mesh.vertex_count();
  FloatArray out({F, V, std::size_t(3)});
  const float* t = targets.data();
  const bool* ok = valid ? valid->data() : nullptr;
  float* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    solver::DecoderSettings settings;
    settings.threads = threads ? threads : std::max(1u, std::thread::hardware_concurrency());
    settings.soft_misfit = soft_misfit;
    solver::Decoder decoder(r.rig, settings);
    std::vector<Vec3f> frame_targets(M);
    std::vector<std::uint8_t> frame_valid;
    for (std::size_t f = 0; f < F; ++f) {
      std::memcpy(frame_targets.data(), t + f * M * 3, M * sizeof(Vec3f));
      frame_valid.clear();
      if (ok)
        for (std::size_t k = 0; k < M; ++k) frame_valid.push_back(ok[f * M + k] ? 1 : 0);
      decoder.decode(frame_targets, frame_valid);
      std::memcpy(o + f * V * 3, decoder.positions().data(), V * sizeof(Vec3f));
    }
  }
  return out;
}

PyRig bake(const std::filesystem::path& mesh_path, const py::object& markers, double opt_fraction) {
  const Mesh mesh = read_mesh(mesh_path);
  std::vector<MarkerBinding> bindings;
  if (py::isinstance<py::dict>(markers)) {
    for (auto item : markers.cast<py::dict>())
      bindings.push_back({item.first.cast<std::string>(), item.second.cast<std::uint32_t>()});
  } else {
    bindings = read_marker_map(markers.cast<std::filesystem::path>(), mesh.vertex_count()).markers;
  }
  solver::BakeOptions options;
  options.opt_fraction = opt_fraction;
  py::gil_scoped_release release;
  return PyRig{std::make_shared<const solver::Rig>(solver::bake_rig(mesh, bindings, options, mesh_path.string()))};
}

class PyClip {
 public:
  PyClip(const std::filesystem::path& rig, const std::filesystem::path& clip, double fps, const std::string& frames,
         unsigned threads) {
    pipeline::PlaybackRequest request;
    request.rig = rig;
    request.clip = clip;
    request.fps = fps;
    request.frames = frames;
    request.threads = threads;
    clip_ = clip.string();
    request.upright = false;  // model space, as `boneless export` writes it
    request.print_warnings = false;  // Python warnings instead (warn_all)
    source_ = pipeline::make_clip_source(request);
    warn_all(source_->warnings());
  }
  const std::vector<std::string>& warnings() const { return source_->warnings(); }
  double soft_misfit() const { return source_->soft_misfit(); }
  std::size_t frame_count() const { return source_->frame_count(); }
  double rate() const { return source_->frame_rate(); }
  // The frame's marker targets as the decoder received them. The clip source hands out the held
  // (valid) targets only, so a frame with an invalid marker cannot say which is which: refused.
  py::tuple targets(std::size_t i) {
    produce(i);
    const std::size_t m = source_->rig().marker_count();
    if (frame_.markers.size() != m)
      throw InputError(clip_, "frame " + std::to_string(i),
                       std::to_string(m - frame_.markers.size()) + " marker(s) invalid in this frame: targets() needs all valid");
    py::array_t<bool> valid(std::vector<py::ssize_t>{py::ssize_t(m)});
    for (std::size_t k = 0; k < m; ++k) valid.mutable_data()[k] = true;
    return py::make_tuple(vec3_array(frame_.markers), valid);
  }
  FloatArray positions(std::size_t i) {
    produce(i);
    return vec3_array(frame_.positions);
  }

 private:
  void produce(std::size_t i) {
    if (i >= source_->frame_count()) throw py::index_error("frame " + std::to_string(i) + " of " + std::to_string(frame_count()));
    if (i != produced_) {
      py::gil_scoped_release release;
      source_->produce(i, frame_);
      produced_ = i;
    }
  }
  std::unique_ptr<pipeline::ClipSource> source_;
  std::string clip_;
  runtime::SourceFrame frame_;
  std::size_t produced_ = std::size_t(-1);
};

}  // namespace

PYBIND11_MODULE(boneless, m) {
  m.doc() = "boneless: skeleton-free, mocap-driven animation of scanned characters";
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    }
  });

  py::class_<PyRig>(m, "Rig")
      .def_static("load", [](const std::filesystem::path& p) { return PyRig{std::make_shared<const solver::Rig>(solver::load_rig(p))}; },
                  py::arg("path"), "Loads a .rig file (boneless.InputError when it is missing or corrupt).")
      .def("save", [](const PyRig& r, const std::filesystem::path& p) { solver::save_rig(*r.rig, p); }, py::arg("path"))
      .def_property_readonly("vertex_count", [](const PyRig& r) { return r.rig->mesh.vertex_count(); })
      .def_property_readonly("marker_names", [](const PyRig& r) {
        std::vector<std::string> names;
        for (const MarkerBinding& m : r.rig->markers) names.push_back(m.name);
        return names;
      })
      .def_property_readonly("marker_vertices", [](const PyRig& r) { return r.rig->marker_vertices(); })
      .def_property_readonly("rest_positions", [](const PyRig& r) { return vec3_array(r.rig->mesh.positions); })
      .def_property_readonly("triangles", [](const PyRig& r) {
        py::array_t<std::uint32_t> t({r.rig->mesh.triangle_count(), std::size_t(3)});
        std::memcpy(t.mutable_data(), r.rig->mesh.triangles.data(), r.rig->mesh.triangle_count() * 12);
        return t;
      })
      .def("decode", &decode, py::arg("targets"), py::arg("valid") = py::none(), py::arg("threads") = 0u,
           py::arg("soft_misfit") = 0.0,
           "Decodes frames [F, M, 3] of marker targets (model space, rig marker order) into [F, V, 3] vertex "
           "positions, in order, warm-starting each frame from the previous one. soft_misfit: markers give way "
           "beyond this fraction of the diagonal (Clip.soft_misfit reproduces a clip's playback).");

  m.def("read_c3d", [](const std::filesystem::path& p) {
        if (p.extension() != ".c3d" && p.extension() != ".C3D") throw InputError(p.string(), "", "not a .c3d file");
        return read_stream(p);
      }, py::arg("path"), "(labels, points[F, N, 3] in file units, valid[F, N], rate)");
  m.def("read_bvh", [](const std::filesystem::path& p) {
        if (p.extension() != ".bvh" && p.extension() != ".BVH") throw InputError(p.string(), "", "not a .bvh file");
        return read_stream(p);
      }, py::arg("path"), "(joint labels, joint positions[F, J, 3] in file units, valid[F, J], rate)");
  m.def("read_mesh", [](const std::filesystem::path& p) {
        const Mesh mesh = read_mesh(p);
        py::array_t<std::uint32_t> t({mesh.triangle_count(), std::size_t(3)});
        std::memcpy(t.mutable_data(), mesh.triangles.data(), mesh.triangle_count() * 12);
        return py::make_tuple(vec3_array(mesh.positions), t);
      }, py::arg("path"));
  m.def("bake", &bake, py::arg("mesh"), py::arg("markers"), py::arg("opt_fraction") = 0.03,
        "Bakes a rig from a mesh file and markers ({name: vertex} or a marker-map file).");
  py::class_<PyClip>(m, "Clip")
      .def(py::init<std::filesystem::path, std::filesystem::path, double, std::string, unsigned>(), py::arg("rig"),
           py::arg("clip"), py::arg("fps") = 0.0, py::arg("frames") = "", py::arg("threads") = 0u)
      .def_property_readonly("frame_count", &PyClip::frame_count)
      .def_property_readonly("rate", &PyClip::rate)
      .def_property_readonly("warnings", &PyClip::warnings)
      .def_property_readonly("soft_misfit", &PyClip::soft_misfit)
      .def("targets", &PyClip::targets, py::arg("frame"))
      .def("positions", &PyClip::positions, py::arg("frame"));
  m.def("export", [](const std::filesystem::path& rig, const std::filesystem::path& clip, const std::filesystem::path& out,
                     double fps, std::size_t keys, bool step, const std::string& frames, unsigned threads) {
        pipeline::ExportRequest request;
        request.playback.rig = rig;
        request.playback.clip = clip;
        request.playback.fps = fps;
        request.playback.frames = frames;
        request.playback.threads = threads;
        request.output = out;
        request.keys = keys;
        request.step = step;
        pipeline::ExportResult result;
        {
          py::gil_scoped_release release;
          result = pipeline::export_clip(request);
        }
        warn_all(result.warnings);
        return result.frames;
      }, py::arg("rig"), py::arg("clip"), py::arg("output"), py::arg("fps") = 0.0, py::arg("keys") = 0, py::arg("step") = false,
      py::arg("frames") = "", py::arg("threads") = 0u, "Writes the decoded clip as .pc2/.mdd/.usda/.glb (by extension), as `boneless export` does.");
}
