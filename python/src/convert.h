// Conversions between Python objects and beamguide's value types: numpy arrays
// to and from cv::Mat (no copy where the layout allows), dicts to YAML nodes
// (the detectors' and renderers' Params are read from YAML), measurements and
// truths to dicts.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "beamguide/vision/image_frame.h"
#include "beamguide/vision/spot_measurement.h"

namespace beamguide::python {

namespace py = pybind11;

// A dict / list / scalar (None: a null node) as YAML. Throws ConfigError
// naming `where` for a value YAML cannot hold.
YAML::Node ToYaml(const py::handle& obj, const std::string& where);

// A 2-D uint8 / uint16 array as a frame that views the array's memory (the
// caller keeps the array alive while the frame is used). A float32 / float64
// array is rounded to uint16 ADU (a copy): its values must be finite and in
// [0, 65535], and a frame whose values all lie in [0, 1] is refused as
// normalised. bit_depth <= 0: 8 for uint8, 16 otherwise.
vision::ImageFrame FrameFromArray(const py::array& array, int bit_depth, const std::string& where);

// A cv::Mat (CV_8UC1, CV_16UC1, CV_64FC1) as a numpy array sharing its buffer.
py::array ArrayFromMat(const cv::Mat& mat);

py::dict MeasurementDict(const vision::SpotMeasurement& m);
py::dict TruthDict(const vision::SpotTruth& t);

}  // namespace beamguide::python
