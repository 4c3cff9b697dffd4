#include "convert.h"

#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include <pybind11/stl.h>

namespace omnisim::python {

py::array ImageView(const cv::Mat& image, py::handle owner, bool writable) {
  py::dtype dtype;
  switch (image.depth()) {
    case CV_8U: dtype = py::dtype::of<std::uint8_t>(); break;
    case CV_16U: dtype = py::dtype::of<std::uint16_t>(); break;
    case CV_32F: dtype = py::dtype::of<float>(); break;
    default: throw std::invalid_argument("ImageView: an image of depth " + std::to_string(image.depth()));
  }
  std::vector<py::ssize_t> shape = {image.rows, image.cols};
  std::vector<py::ssize_t> strides = {static_cast<py::ssize_t>(image.step[0]),
                                      static_cast<py::ssize_t>(image.elemSize())};
  if (image.channels() > 1) {
    shape.push_back(image.channels());
    strides.push_back(static_cast<py::ssize_t>(image.elemSize1()));
  }
  py::array out(dtype, shape, strides, image.data, owner);
  if (!writable) py::detail::array_proxy(out.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return out;
}

py::array ImageArray(cv::Mat image) {
  auto holder = std::make_unique<cv::Mat>(std::move(image));
  const cv::Mat& mat = *holder;
  py::capsule owner(holder.get(), [](void* p) { delete static_cast<cv::Mat*>(p); });
  holder.release();
  return ImageView(mat, owner, true);
}

namespace {

py::object ScalarValue(config::MapReader& reader, const std::string& key) {
  const std::string text = reader.String(key);
  if (text == "true" || text == "false") return py::bool_(reader.Bool(key));
  try {
    return py::int_(reader.Integer(key));
  } catch (const config::InputError&) {
  }
  try {
    return py::float_(reader.Number(key));
  } catch (const config::InputError&) {
  }
  return py::str(text);
}

py::object ListValue(config::MapReader& reader, const std::string& key) {
  try {
    py::list out;
    for (config::MapReader& element : reader.MapList(key)) out.append(MappingToDict(element));
    return std::move(out);
  } catch (const config::InputError&) {
  }
  try {
    return py::cast(reader.NumberList(key, 0, std::numeric_limits<std::size_t>::max()));
  } catch (const config::InputError&) {
  }
  try {
    return py::cast(reader.NumberLists(key, 0, std::numeric_limits<std::size_t>::max()));
  } catch (const config::InputError&) {
  }
  try {
    return py::cast(reader.StringList(key));
  } catch (const config::InputError&) {
  }
  throw reader.Error(key, "a stage parameter list holds numbers, strings, lists of numbers or "
                          "mappings, one kind per list");
}

}  // namespace

py::dict MappingToDict(config::MapReader& reader) {
  py::dict out;
  for (const std::string& key : reader.Keys()) {
    if (reader.IsMap(key)) {
      config::MapReader section = reader.Map(key);
      out[py::str(key)] = MappingToDict(section);
    } else if (reader.IsList(key)) {
      out[py::str(key)] = ListValue(reader, key);
    } else {
      out[py::str(key)] = ScalarValue(reader, key);
    }
  }
  return out;
}

std::string DictToYaml(const py::dict& value) {
  const py::cpp_function plain([](py::handle o) -> py::object {
    if (py::hasattr(o, "tolist")) return o.attr("tolist")();  // numpy arrays and scalars
    throw py::type_error("Scenario.from_dict: a value of type " +
                         py::str(o.get_type().attr("__name__")).cast<std::string>() +
                         " (use str, int, float, bool, list or dict)");
  });
  return py::module_::import("json")
      .attr("dumps")(value, py::arg("indent") = 1, py::arg("allow_nan") = false,
                     py::arg("default") = plain)
      .cast<std::string>();
}

}  // namespace omnisim::python
