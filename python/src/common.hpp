#pragma once
// What every file of the Python module shares: the opaque witness list (passed to step() without a
// conversion), the argument helpers and the parts of the module, one file each.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "arrays.hpp"
#include "irk/model.hpp"
#include "irk/vpcm.hpp"

PYBIND11_MAKE_OPAQUE(std::vector<irk::Witness>)

namespace irk::python {

/// A path from a str or an os.PathLike (bytes paths are taken as they are).
std::string pathArg(const py::handle& object);

/// A link of `model` by index (negative counts from the end, as Python does) or by name.
/// @throws InputError naming `name` for an index out of range or an unknown link.
int linkArg(const RobotModel& model, const py::handle& object, const char* name = "link");

void bindModel(py::module_& m);     // bind_model.cpp: joints, links, RobotModel, Kinematics
void bindControl(py::module_& m);   // bind_control.cpp: options, trajectories, witnesses, controllers
void bindGeometry(py::module_& m);  // bind_geometry.cpp: obstacles, clouds, maps, Proximity
void bindScenario(py::module_& m);  // bind_scenario.cpp: scenario files, runs, parameter files

}  // namespace irk::python
