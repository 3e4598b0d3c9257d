#pragma once
/// @file
/// Which MuJoCo irk's plant runs on.

#include <string>

namespace irk {

/// The version of the MuJoCo library loaded at run time ("2.2.2").
/// @throws InputError when the library's version is not the one irk was built against.
std::string mujocoVersion();

}  // namespace irk
