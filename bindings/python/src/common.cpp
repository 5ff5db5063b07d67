#include "common.hpp"

#include <filesystem>

#include "io/errors.hpp"
#include "io/json_reader.hpp"

namespace hexmpc::python {

std::string fspath(const py::object& path) {
  return py::module_::import("os").attr("fsdecode")(path).cast<std::string>();
}

nlohmann::json to_document(const py::handle& object, const std::string& file) {
  try {
    return pyjson::to_json(object);
  } catch (
      const std::runtime_error& e) {  // pybind11_json: "to_json not implemented for this type of object: ..."
    throw io::InputError(file, "",
                         std::string("not JSON data (dict, list, str, int, float, bool, None): ") + e.what());
  }
}

io::Scenario load_scenario(const py::object& scenario, const py::object& set) {
  const bool in_memory = py::isinstance<py::dict>(scenario);
  const std::string file = in_memory ? "<dict>" : fspath(scenario);
  nlohmann::json doc = in_memory ? to_document(scenario, file) : io::read_json_file(file);
  if (py::isinstance<py::dict>(set)) {
    for (const auto& [pointer, value] : set.cast<py::dict>()) {
      io::apply_override(doc, py::str(pointer).cast<std::string>(), to_document(value, file), file);
    }
  } else if (py::isinstance<py::str>(set)) {
    io::apply_override(doc, set.cast<std::string>(), file);
  } else if (!set.is_none()) {
    for (const auto& item : set) io::apply_override(doc, py::str(item).cast<std::string>(), file);
  }
  return io::parse_scenario(
      doc, file, in_memory ? std::filesystem::current_path() : std::filesystem::path(file).parent_path());
}

void warn(const std::string& message) { py::module_::import("warnings").attr("warn")(message); }

}  // namespace hexmpc::python
