// beamguide.open_frames: datasets, image folders / globs and videos as an
// iterator of (image array, record dict).
#include <pybind11/stl.h>

#include <memory>

#include "beamguide/common/config_reader.h"
#include "beamguide/data/frame_source.h"
#include "bindings.h"
#include "convert.h"

namespace beamguide::python {
namespace {

class PyFrames {
 public:
  PyFrames(const std::string& path, bool skip_bad_frames) {
    data::ReadOptions options;
    options.skip_bad_frames = skip_bad_frames;
    source_ = data::OpenFrameSource(path, options);
  }

  py::dict Info() const {
    const data::SourceInfo& i = source_->info();
    py::dict d;
    d["kind"] = i.kind;
    d["path"] = i.path;
    d["frames"] = i.frames;
    d["width_px"] = i.manifest.width_px;
    d["height_px"] = i.manifest.height_px;
    d["bit_depth"] = i.manifest.bit_depth;
    d["has_truth"] = i.manifest.has_truth;
    d["complete"] = i.manifest.complete;
    d["gain_e_per_adu"] = i.manifest.gain_e_per_adu;
    d["black_level_adu"] = i.manifest.black_level_adu;
    d["read_noise_e"] = i.manifest.read_noise_e;
    d["extra_columns"] = i.manifest.extra_columns;
    d["manifest_yaml"] = i.manifest.ToYaml();
    return d;
  }

  py::tuple Next() {
    data::FrameRecord rec;
    bool more = false;
    {
      py::gil_scoped_release release;
      more = source_->Next(rec);
    }
    if (!more) throw py::stop_iteration();
    py::dict d;
    d["index"] = rec.frame.index;
    d["time_s"] = rec.frame.time_s;
    d["bit_depth"] = rec.frame.bit_depth;
    d["file"] = rec.file;
    d["condition"] = rec.condition;
    d["line"] = rec.line;
    d["truth"] = rec.has_truth ? py::object(TruthDict(rec.truth)) : py::object(py::none());
    py::dict extras;
    const auto& names = source_->info().manifest.extra_columns;
    for (std::size_t k = 0; k < names.size() && k < rec.extras.size(); ++k) extras[names[k].c_str()] = rec.extras[k];
    d["extras"] = extras;
    return py::make_tuple(ArrayFromMat(rec.frame.image), d);
  }

  std::int64_t skipped() const { return source_->skipped(); }

 private:
  std::unique_ptr<data::FrameSource> source_;
};

}  // namespace

void BindData(py::module_& m) {
  py::class_<PyFrames>(m, "Frames",
                       "Frames of a dataset folder, an image folder or glob, a single image or a video.\n"
                       "Iterating gives (image, record) with record's time_s, file, truth (dict or None), extras.")
      .def(py::init<const std::string&, bool>(), py::arg("path"), py::arg("skip_bad_frames") = false)
      .def_property_readonly("info", &PyFrames::Info)
      .def_property_readonly("skipped", &PyFrames::skipped)
      .def("__iter__", [](PyFrames& self) -> PyFrames& { return self; })
      .def("__next__", &PyFrames::Next);
}

}  // namespace beamguide::python
