#include "arrays.hpp"

#include <cmath>

namespace irk::python {

std::string shapeText(const py::array& array) {
  std::string text = "(";
  for (py::ssize_t k = 0; k < array.ndim(); ++k) {
    text += (k ? ", " : "") + std::to_string(array.shape(k));
  }
  return text + (array.ndim() == 1 ? ",)" : ")");
}

py::array_t<double, py::array::c_style> realArray(const py::handle& object, const char* name) {
  using Array = py::array_t<double, py::array::c_style>;
  if (py::isinstance<Array>(object)) return py::reinterpret_borrow<Array>(object);
  py::array any;
  try {
    any = py::array::ensure(object);
  } catch (const py::error_already_set&) {
  }
  if (!any) {
    throw InputError(std::string(name) + ": expected an array of numbers, got " +
                     std::string(py::str(py::type::handle_of(object).attr("__name__"))));
  }
  const char kind = any.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw InputError(std::string(name) + ": expected an array of real numbers (float64), got dtype " +
                     std::string(py::str(any.dtype())));
  }
  return Array::ensure(any);
}

Eigen::Map<const Eigen::VectorXd> vectorArg(const py::handle& object, const char* name, Eigen::Index size,
                                            py::array_t<double, py::array::c_style>& keep) {
  // The fast path of the control loop: a 1-D float64 array of the right size, contiguous and
  // aligned, read in place (no dtype object is made to compare with).
  using py::detail::npy_api;
  const npy_api& api = npy_api::get();
  if (api.PyArray_Check_(object.ptr())) {
    const auto* a = py::detail::array_proxy(object.ptr());
    const int flags = npy_api::NPY_ARRAY_C_CONTIGUOUS_ | npy_api::NPY_ARRAY_ALIGNED_;
    if (a->nd == 1 && (a->flags & flags) == flags && py::detail::array_descriptor_proxy(a->descr)->type_num == npy_api::NPY_DOUBLE_ &&
        py::detail::array_descriptor_proxy(a->descr)->byteorder != '>' && (size < 0 || a->dimensions[0] == size)) {
      return {reinterpret_cast<const double*>(a->data), static_cast<Eigen::Index>(a->dimensions[0])};
    }
  }
  keep = realArray(object, name);
  if (keep.ndim() != 1 || (size >= 0 && keep.shape(0) != size)) {
    throw InputError(std::string(name) + ": expected an array of " +
                     (size >= 0 ? std::to_string(size) + " numbers" : std::string("numbers (1-D)")) + ", got shape " +
                     shapeText(keep));
  }
  return {keep.data(), static_cast<Eigen::Index>(keep.shape(0))};
}

Eigen::VectorXd vectorValue(const py::handle& object, const char* name, Eigen::Index size) {
  py::array_t<double, py::array::c_style> keep;
  return vectorArg(object, name, size, keep);
}

Eigen::Vector3d vector3Arg(const py::handle& object, const char* name) {
  py::array_t<double, py::array::c_style> keep;
  return vectorArg(object, name, 3, keep);
}

Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> matrixValue(const py::handle& object,
                                                                                  const char* name,
                                                                                  Eigen::Index rows,
                                                                                  Eigen::Index cols) {
  const auto array = realArray(object, name);
  if (array.ndim() != 2 || (rows >= 0 && array.shape(0) != rows) || array.shape(1) != cols) {
    throw InputError(std::string(name) + ": expected an array of shape (" +
                     (rows >= 0 ? std::to_string(rows) : std::string("N")) + ", " + std::to_string(cols) +
                     "), got shape " + shapeText(array));
  }
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const Matrix>(array.data(), array.shape(0), array.shape(1));
}

Eigen::Isometry3d poseArg(const py::handle& object, const char* name) {
  const auto M = matrixValue(object, name, 4, 4);
  if (!M.allFinite()) throw InputError(std::string(name) + ": expected finite numbers, got a NaN or an infinity");
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 0.0) {
    throw InputError(std::string(name) + ": expected a homogeneous transform (last row 0 0 0 1)");
  }
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > 1e-6 || R.determinant() < 0) {
    throw InputError(std::string(name) + ": the rotation (upper-left 3x3) is not orthonormal with determinant 1 (|R'R - I| = " +
                     formatNumber(off) + ")");
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = R;
  pose.translation() = M.topRightCorner<3, 1>();
  return pose;
}

std::vector<Eigen::Isometry3d> posesArg(const py::sequence& poses, const char* name) {
  std::vector<Eigen::Isometry3d> out;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    out.push_back(poseArg(poses[k], (std::string(name) + "[" + std::to_string(k) + "]").c_str()));
  }
  return out;
}

py::array_t<double> poseArray(const Eigen::Isometry3d& pose) {
  py::array_t<double> out({4, 4});
  auto a = out.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) a(r, c) = pose.matrix()(r, c);
  }
  return out;
}

}  // namespace irk::python
