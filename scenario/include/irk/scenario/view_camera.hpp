#pragma once
/// @file
/// What a run's depth camera saw, as the viewer draws it: each logged frame's points (those the
/// controller kept, and those the self-filter removed), the camera's pose and its frustum.
///
/// A page's size stays bounded: a logged frame holds at most kCameraLogPoints points of each kind
/// (irk/plant/camera_witnesses.hpp), and a page at most kMaxViewCameraPoints over every method's
/// frames (a frame counting kViewCameraFrameCost points besides its own); a run of more keeps every
/// k-th camera frame of each method (cameraFrameStride) and the page says so.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "irk/plant/camera_witnesses.hpp"

namespace irk {

/// The most camera points (kept and self-filtered, every method) a page holds.
inline constexpr std::size_t kMaxViewCameraPoints = 1'000'000;
/// What a camera frame's time, pose and counts take in the page, in points (12 bytes each).
inline constexpr std::size_t kViewCameraFrameCost = 5;
/// The most bytes the camera data adds to a page: base64 (4/3) of float32 points.
inline constexpr std::uintmax_t kMaxViewCameraBytes = kMaxViewCameraPoints * 12 * 4 / 3;

/// The least k such that every k-th frame of each log (the first included) keeps the page within
/// kMaxViewCameraPoints (1 when everything fits).
std::size_t cameraFrameStride(const std::vector<std::optional<CameraFrameLog>>& logs);

/// One method's camera for the page (docs/viewer.md, "The data inside"): the camera's resolution,
/// field of view and range, and for every `every`-th frame of `log` (from the first) its time,
/// whether its map was used, the camera's pose, the counts of the frame (points seen, removed by the
/// self-filter, beyond the map) and its logged points, kept ones first.
nlohmann::json cameraViewData(const CameraFrameLog& log, std::size_t every = 1);

}  // namespace irk
