#pragma once
// What a proximity query costs (internal to geometry): the refusal of a link shape whose cloud
// queries no control rate can afford, with one query timed (queryCost, the rate check, is public:
// irk/geometry/proximity.hpp).

#include "irk/geometry/proximity.hpp"

namespace irk::geometry {

/// `mesh` measures a cloud through FCL's octree, hundreds of milliseconds a query on thousands of
/// voxels (a run of seconds would take hours, and a camera's map grows): with `geometry` kExactMeshes
/// and a point-cloud obstacle, throws InputError naming the key, the cloud, its voxels and the cost
/// of one query at the neutral configuration, timed here (none when that cloud is still empty).
void refuseMeshesAgainstClouds(Proximity& proximity, const RobotModel& model, LinkGeometry geometry);

}  // namespace irk::geometry
