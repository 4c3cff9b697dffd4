// Conversions between the libraries' values and Python's: images as numpy arrays without a
// copy, a strict YAML mapping as a dict, a dict as YAML text.
#pragma once

#include <string>

#include <opencv2/core.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "omnisim/config/yaml_reader.h"

namespace omnisim::python {

namespace py = pybind11;

// A numpy array over `image`'s pixels (H x W x C uint8, H x W uint16 or float32), no copy:
// `owner` keeps them alive (a Python object holding the cv::Mat); read-only when `writable` is
// false. Throws std::invalid_argument for another depth.
py::array ImageView(const cv::Mat& image, py::handle owner, bool writable);
// The same, owning the cv::Mat it is moved from (a render's output: the one copy is the GL's).
py::array ImageArray(cv::Mat image);

// Every key of `reader` as Python values (mappings as dicts, lists as lists, numbers as int or
// float, true/false as bool, other scalars as str), marking each read.
py::dict MappingToDict(config::MapReader& reader);

// `value` (a dict of str, numbers, bools, lists and dicts) as YAML text, one key per line, so
// that an error's line points into it.
std::string DictToYaml(const py::dict& value);

}  // namespace omnisim::python
