#include "common.hpp"

#include <filesystem>

#include "io/errors.hpp"
#include "io/resource_limits.hpp"

namespace hexmpc::python {

std::string fspath(const py::object& path) {
  return py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
}

std::vector<std::string> overrides(const py::object& set) {
  std::vector<std::string> out;
  if (set.is_none()) return out;
  if (py::isinstance<py::str>(set)) return {set.cast<std::string>()};
  if (py::isinstance<py::dict>(set)) {
    for (const auto& [pointer, value] : set.cast<py::dict>()) {
      out.push_back(py::str(pointer).cast<std::string>() + "=" + pyjson::to_json(value).dump());
    }
    return out;
  }
  for (const auto& item : set) out.push_back(py::str(item).cast<std::string>());
  return out;
}

io::Scenario load_scenario(const py::object& scenario, const py::object& set) {
  const std::vector<std::string> sets = overrides(set);
  if (py::isinstance<py::dict>(scenario)) {
    return io::load_scenario(pyjson::to_json(scenario), "<dict>", std::filesystem::current_path(), sets);
  }
  return io::load_scenario(std::filesystem::path(fspath(scenario)), sets);
}

void check_limits(const io::Scenario& s, bool trace, bool allow_large) {
  const std::string refused = io::check_run(s, io::estimate_run(s, trace), {}, allow_large);
  if (!refused.empty()) throw io::InputError(s.source, "", "refused: " + refused);
}

void warn(const std::string& message) { py::module_::import("warnings").attr("warn")(message); }

py::array strided_view(const double* data, py::ssize_t count, py::ssize_t stride, const py::handle& owner) {
  py::array a(py::dtype::of<double>(), {count}, {stride * static_cast<py::ssize_t>(sizeof(double))}, data, owner);
  a.attr("flags").attr("writeable") = false;
  return a;
}

}  // namespace hexmpc::python
