#pragma once
// NumPy arguments for the bindings: float64 arrays pass without a copy (an Eigen::Map on their
// buffer), other real dtypes and sequences are converted once; a wrong shape or dtype is an
// irk.InputError naming the argument and the size expected.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "irk/errors.hpp"

namespace irk::python {

namespace py = pybind11;

/// A float64 C-contiguous array holding `object` (the same buffer when it already is one).
/// @throws InputError naming `name` for a dtype that is not a real number (bool, complex, text).
py::array_t<double, py::array::c_style> realArray(const py::handle& object, const char* name);

/// A vector of `size` numbers (any size when size < 0) on the buffer of `keep`, which must outlive
/// it. @throws InputError "NAME: expected an array of SIZE numbers, got shape (..)".
Eigen::Map<const Eigen::VectorXd> vectorArg(const py::handle& object, const char* name, Eigen::Index size,
                                            py::array_t<double, py::array::c_style>& keep);

/// A copy of a vector argument (for options that keep it).
Eigen::VectorXd vectorValue(const py::handle& object, const char* name, Eigen::Index size = -1);

/// A 3-vector argument.
Eigen::Vector3d vector3Arg(const py::handle& object, const char* name);

/// A rows x cols matrix argument (cols fixed, any rows when rows < 0), copied.
Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> matrixValue(const py::handle& object,
                                                                                  const char* name,
                                                                                  Eigen::Index rows,
                                                                                  Eigen::Index cols);

/// A 4x4 homogeneous transform: the last row must be 0 0 0 1 and the rotation orthonormal (to 1e-6).
Eigen::Isometry3d poseArg(const py::handle& object, const char* name);

/// A sequence of 4x4 transforms (errors name NAME[k]).
std::vector<Eigen::Isometry3d> posesArg(const py::sequence& poses, const char* name);

/// The 4x4 array of a pose.
py::array_t<double> poseArray(const Eigen::Isometry3d& pose);

/// "(2, 3)" for an array's shape.
std::string shapeText(const py::array& array);

}  // namespace irk::python
