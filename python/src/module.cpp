// The compiled part of the Python package `irk` (irk._irk). irk/__init__.py re-exports it.

#include "common.hpp"

#include <memory>
#include <unordered_map>

#include "irk/errors.hpp"

namespace irk::python {

std::string pathArg(const py::handle& object) {
  // os.fspath gives a str or, for a bytes path, bytes: both cast to the path's bytes.
  return py::module_::import("os").attr("fspath")(object).cast<std::string>();
}

std::mutex& objectLock(const void* object) {
  // One mutex per address ever locked: a later object at the same address takes over the mutex of
  // the dead one, so the table is as large as the most such objects alive at once.
  static std::mutex table_lock;
  static std::unordered_map<const void*, std::unique_ptr<std::mutex>> table;
  const std::lock_guard<std::mutex> guard(table_lock);
  auto& lock = table[object];
  if (!lock) lock = std::make_unique<std::mutex>();
  return *lock;
}

std::vector<std::string> pathListArg(const py::handle& paths) {
  if (paths.is_none()) return {};
  if (py::isinstance<py::str>(paths) || py::isinstance<py::bytes>(paths) || py::hasattr(paths, "__fspath__")) {
    return {pathArg(paths)};
  }
  std::vector<std::string> out;
  for (const py::handle& p : paths) out.push_back(pathArg(p));
  return out;
}

void raiseKeyboardInterrupt(const std::string& message) {
  PyErr_Clear();
  PyErr_SetString(PyExc_KeyboardInterrupt, message.c_str());
  throw py::error_already_set();
}

int linkArg(const RobotModel& model, const py::handle& object, const char* name) {
  const int count = static_cast<int>(model.links().size());
  if (py::isinstance<py::str>(object)) return model.requireLink(object.cast<std::string>());
  if (py::isinstance<py::bool_>(object) || !py::isinstance<py::int_>(object)) {
    throw InputError(std::string(name) + ": expected a link name or index, got " +
                     std::string(py::str(py::type::handle_of(object).attr("__name__"))));
  }
  const long long index = object.cast<long long>();
  if (index < -count || index >= count) {
    throw InputError(std::string(name) + ": expected a link index in [-" + std::to_string(count) + ", " +
                     std::to_string(count) + "), got " + std::to_string(index));
  }
  return static_cast<int>(index < 0 ? index + count : index);
}

}  // namespace irk::python

PYBIND11_MODULE(_irk, m) {
  namespace py = pybind11;
  m.doc() =
      "irk: inverse redundant kinematics for robot arms, one quadratic program per control cycle.\n\n"
      "Load a robot (RobotModel.from_urdf), make a Controller, and call step() in your own loop with\n"
      "the obstacle witnesses of a Proximity; or load a scenario file and run its methods.";
  // InputError is a ValueError carrying the C++ message exactly (file, key, line and value).
  py::register_exception<irk::InputError>(m, "InputError", PyExc_ValueError);
  m.attr("InputError").attr("__doc__") =
      "Bad input: a malformed file, a wrong size or dtype, a NaN, contradicting limits. The message is the\n"
      "C++ library's, naming the file (or argument), the key, the line and the value.";
  irk::python::bindModel(m);
  irk::python::bindControl(m);
  irk::python::bindGeometry(m);
  irk::python::bindPlant(m);  // before the scenario, whose camera and self_filter are the plant's types
  irk::python::bindScenario(m);
  irk::python::bindTune(m);
  irk::python::bindChart(m);
}
