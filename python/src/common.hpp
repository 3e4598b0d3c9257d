#pragma once
// What every file of the Python module shares: the opaque witness list (passed to step() without a
// conversion), the argument helpers and the parts of the module, one file each.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <mutex>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "irk/errors.hpp"
#include "irk/model.hpp"
#include "irk/option_ranges.hpp"
#include "irk/vpcm.hpp"

PYBIND11_MAKE_OPAQUE(std::vector<irk::Witness>)

namespace irk::python {

/// The lock of one C++ object whose method runs without the GIL (a controller, a map, a proximity):
/// two Python threads that share the object take turns instead of racing; two objects never share a
/// lock. Take it after releasing the GIL (never the other way round).
std::mutex& objectLock(const void* object);

/// A path from a str or an os.PathLike (bytes paths are taken as they are).
std::string pathArg(const py::handle& object);

/// One path or several (a str or os.PathLike, or an iterable of them); None: none.
std::vector<std::string> pathListArg(const py::handle& paths);

/// Raises KeyboardInterrupt with `message` in place of the pending one (what a stopped run kept).
[[noreturn]] void raiseKeyboardInterrupt(const std::string& message);

// Ctrl-C polling for C++ work that runs without the GIL: every 1024 calls, the GIL is taken for a
// moment to ask the interpreter whether a signal came.
struct SignalPoll {
  bool signalled = false;
  std::int64_t polls = 0;
  bool operator()() {
    if ((++polls & 1023) != 0) return signalled;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) signalled = true;
    return signalled;
  }
};

/// A link of `model` by index (negative counts from the end, as Python does) or by name.
/// @throws InputError naming `name` for an index out of range or an unknown link.
int linkArg(const RobotModel& model, const py::handle& object, const char* name = "link");

// `Options(**fields)`: each keyword sets the field of that name; another name is an InputError
// naming it and listing the fields.
template <class T>
T fromKeywords(const py::kwargs& kwargs) {
  py::object object = py::cast(T{});
  const py::object type = py::type::of(object);
  const py::object property = py::module_::import("builtins").attr("property");
  auto isField = [&](const std::string& name) {
    return name.rfind('_', 0) != 0 && py::hasattr(type, name.c_str()) &&
           py::isinstance(type.attr(name.c_str()), property);
  };
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    if (!isField(name)) {
      std::string fields;
      for (const py::handle& attribute : type.attr("__dict__").attr("keys")()) {
        const std::string a = py::str(attribute);
        if (isField(a)) fields += (fields.empty() ? "" : ", ") + a;
      }
      throw InputError(std::string(py::str(type.attr("__name__"))) + ": unknown field '" + name + "' (fields: " +
                       fields + ")");
    }
    object.attr(name.c_str()) = value;
  }
  return object.cast<T>();
}

/// A number field of the one range table (irk/option_ranges.hpp) as a property: a value outside the
/// range is an InputError at assignment, in the words of validate() and the scenario file
/// ("ControllerOptions.dt: expected a value in [1e-05, 0.1], got 10"); the docstring gives both.
template <class T>
py::class_<T>& rangedField(py::class_<T>& cls, double T::*field, const OptionRange& range) {
  const std::string name = range.name;
  const std::string doc = "In [" + formatNumber(range.lo) + ", " + formatNumber(range.hi) + "] (" + range.file_key +
                          " in a scenario file).";
  return cls.def_property(
      name.substr(name.find('.') + 1).c_str(), [field](const T& object) { return object.*field; },
      [field, &range](T& object, double value) {
        range.check(value);
        object.*field = value;
      },
      doc.c_str());
}

/// A class of options: constructed from keywords (fromKeywords), copyable with copy.copy.
template <class T>
py::class_<T> optionsClass(py::module_& m, const char* name, const char* doc) {
  py::class_<T> cls(m, name, doc);
  cls.def(py::init([](const py::kwargs& kwargs) { return fromKeywords<T>(kwargs); }),
          "Defaults, with the fields given as keywords set (an unknown one is an InputError).");
  cls.def("__copy__", [](const T& self) { return T(self); });
  cls.def("__deepcopy__", [](const T& self, const py::dict&) { return T(self); }, py::arg("memo"));
  return cls;
}

void bindModel(py::module_& m);     // bind_model.cpp: joints, links, RobotModel, Kinematics
void bindControl(py::module_& m);   // bind_control.cpp: options, trajectories, witnesses, controllers
void bindGeometry(py::module_& m);  // bind_geometry.cpp: obstacles, clouds, maps, Proximity
void bindScenario(py::module_& m);  // bind_scenario.cpp: scenario files, runs, parameter files
void bindTune(py::module_& m);      // bind_tune.cpp: irk tune's fit and the runs of its evaluations
void bindChart(py::module_& m);     // bind_chart.cpp: the line charts of the figures (irk campaign report)
void bindPlant(py::module_& m);     // bind_plant.cpp: the MuJoCo plant

}  // namespace irk::python
