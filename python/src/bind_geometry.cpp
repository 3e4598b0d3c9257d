// Obstacles of every shape with their motion, point clouds and occupancy maps as arrays, link
// capsules, and Proximity: the witnesses for a configuration and a time.

#include "common.hpp"

#include "irk/geometry/obstacles.hpp"
#include "irk/geometry/occupancy_map.hpp"
#include "irk/geometry/point_cloud.hpp"
#include "irk/geometry/proximity.hpp"
#include "irk/geometry/self_pairs.hpp"
#include "irk/geometry/shapes.hpp"
#include "irk/kinematics.hpp"
#include "irk/scenario/checks.hpp"

namespace irk::python {

namespace {

using namespace irk::geometry;

// A Proximity with a kinematics workspace of its own, so that compute() can take q.
struct PyProximity {
  PyProximity(const RobotModel& m, std::vector<Obstacle> obstacles, const ProximityOptions& options)
      : model(&m), proximity(m, std::move(obstacles), options), data(m) {}
  const RobotModel* model;
  Proximity proximity;
  KinematicsData data;
};

// Points from an N x 3 array (float64 or float32; non-finite rows are dropped and counted).
PointCloud cloudFromArray(const py::handle& points, const char* name) {
  const auto P = matrixValue(points, name, -1, 3);
  PointCloud cloud;
  cloud.points.reserve(static_cast<std::size_t>(P.rows()));
  for (Eigen::Index r = 0; r < P.rows(); ++r) {
    if (P.row(r).allFinite()) {
      cloud.points.emplace_back(P.row(r).transpose().cast<float>());
    } else {
      ++cloud.dropped;
    }
  }
  cloud.width = cloud.points.size();
  cloud.source = "<array>";
  return cloud;
}

// A PointCloud, an N x 3 array, or a file path.
PointCloud cloudArg(const py::handle& object, const char* name) {
  if (py::isinstance<PointCloud>(object)) return object.cast<PointCloud>();
  if (py::isinstance<py::str>(object) || py::hasattr(object, "__fspath__")) return readPointCloud(pathArg(object));
  return cloudFromArray(object, name);
}

py::array_t<float> pointsArray(const std::vector<Eigen::Vector3f>& points) {
  py::array_t<float> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < points.size(); ++k) {
    for (int c = 0; c < 3; ++c) a(static_cast<py::ssize_t>(k), c) = points[k][c];
  }
  return out;
}

Motion motionArg(const py::object& motion) {
  if (motion.is_none()) return Motion::fixed(Eigen::Isometry3d::Identity());
  if (py::isinstance<Motion>(motion)) return motion.cast<Motion>();
  return Motion::fixed(poseArg(motion, "motion"));  // a 4x4 pose stands for a fixed motion
}

OccupancyMapOptions mapOptions(double resolution, double max_range, InsertMode mode) {
  OccupancyMapOptions options;
  options.resolution = resolution;
  options.max_range = max_range;
  options.mode = mode;
  options.validate();
  return options;
}

// The one rule for a point-cloud obstacle from Python (Obstacle.point_cloud and .from_file).
Obstacle cloudObstacle(std::string name, const py::object& cloud, const py::object& resolution,
                       const py::object& insert, const py::object& pose, const py::object& motion) {
  if (!pose.is_none() && !motion.is_none()) {
    throw InputError(name + ": pose: a moving cloud is placed by its motion (give the pose to the Motion)");
  }
  const Eigen::Isometry3d X = pose.is_none() ? Eigen::Isometry3d::Identity() : poseArg(pose, "pose");
  std::shared_ptr<OccupancyMap> map;
  if (py::isinstance<OccupancyMap>(cloud)) {
    map = cloud.cast<std::shared_ptr<OccupancyMap>>();
  } else if ((py::isinstance<py::str>(cloud) || py::hasattr(cloud, "__fspath__")) &&
             OccupancyMap::isMapFile(pathArg(cloud))) {
    map = std::make_shared<OccupancyMap>(OccupancyMap::load(pathArg(cloud)));
  }
  const Motion moving = motionArg(motion);
  Obstacle o;
  if (map) {
    for (const auto& [key, value] : {std::pair{"resolution", &resolution}, std::pair{"insert", &insert}}) {
      if (!value->is_none()) {
        throw InputError(name + ": " + key + ": a map fixes its own resolution and has no points to insert: leave it out");
      }
    }
    o = Obstacle::fromCloud(name, map, motion.is_none() ? Motion::fixed(X) : moving);
  } else {
    const double r = resolution.is_none() ? 0.02 : resolution.cast<double>();
    const InsertMode mode = insert.is_none() ? InsertMode::kOccupiedOnly : insert.cast<InsertMode>();
    o = Obstacle::fromPoints(name, cloudArg(cloud, "cloud"), mapOptions(r, -1.0, mode), X,
                             motion.is_none() ? nullptr : &moving);
  }
  if (o.cloud->numOccupied() == 0) {
    throw InputError(name + ": no valid point (the cloud is empty, or every point is NaN or infinite)");
  }
  return o;
}

// "obstacle 'NAME': KEY: PROBLEM" for a size a scenario file would refuse (checks.hpp, its words).
void requireSize(const std::string& name, const char* key, const std::string& problem) {
  if (!problem.empty()) throw InputError("obstacle '" + name + "': " + key + ": " + problem);
}

}  // namespace

void bindGeometry(py::module_& m) {
  py::class_<Motion>(m, "Motion", "How an obstacle moves (poses of its frame in the world).")
      .def_static("fixed", [](const py::handle& pose) { return Motion::fixed(poseArg(pose, "pose")); },
                  py::arg("pose") = Eigen::Matrix4d::Identity(), "Standing still at pose (4x4).")
      .def_static(
          "constant_velocity",
          [](const py::handle& pose, const py::handle& v, const py::handle& omega) {
            return Motion::constantVelocity(poseArg(pose, "pose"), vector3Arg(v, "velocity"),
                                            vector3Arg(omega, "angular_velocity"));
          },
          py::arg("pose"), py::arg("velocity"), py::arg("angular_velocity") = Eigen::Vector3d::Zero(),
          "From pose at t = 0 with constant linear velocity (of the frame origin) and angular velocity.")
      .def_static(
          "waypoints",
          [](const std::vector<double>& times, const py::sequence& poses) {
            return Motion::waypoints(times, posesArg(poses, "poses"));
          },
          py::arg("times"), py::arg("poses"), "Through timed poses at constant twist between two of them.")
      .def("pose", [](const Motion& motion, double t) { return poseArray(motion.pose(t)); }, py::arg("t"),
           "4x4 pose at time t.")
      .def("point_velocity",
           [](const Motion& motion, const py::handle& p, double t) { return motion.pointVelocity(vector3Arg(p, "p"), t); },
           py::arg("p"), py::arg("t"), "Velocity at time t of the obstacle point that is at p then.")
      .def_property_readonly("is_static", &Motion::isStatic);

  py::enum_<ObstacleShape>(m, "ObstacleShape")
      .value("SPHERE", ObstacleShape::kSphere)
      .value("BOX", ObstacleShape::kBox)
      .value("CYLINDER", ObstacleShape::kCylinder)
      .value("CAPSULE", ObstacleShape::kCapsule)
      .value("MESH", ObstacleShape::kMesh)
      .value("POINT_CLOUD", ObstacleShape::kPointCloud);
  py::enum_<InsertMode>(m, "InsertMode", "How a cloud enters an occupancy map.")
      .value("RAY_CASTING", InsertMode::kRayCasting)
      .value("OCCUPIED_ONLY", InsertMode::kOccupiedOnly);

  py::class_<PointCloud>(m, "PointCloud", "A point cloud as its file gives it (finite points only).")
      .def(py::init([](const py::handle& points) { return cloudFromArray(points, "points"); }), py::arg("points"),
           "From an N x 3 array; rows with a NaN or an infinity are dropped (and counted).")
      .def_property_readonly("points", [](const PointCloud& c) { return pointsArray(c.points); },
                             "N x 3 float32 array (a copy).")
      .def_readonly("width", &PointCloud::width)
      .def_readonly("height", &PointCloud::height)
      .def_readonly("dropped", &PointCloud::dropped, "Points dropped for NaN or infinite coordinates.")
      .def_readonly("sensor_origin", &PointCloud::sensor_origin)
      .def_property_readonly("sensor_orientation",
                             [](const PointCloud& c) {
                               const Eigen::Quaterniond& q = c.sensor_orientation;
                               return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
                             },
                             "The viewpoint's rotation as a quaternion (w, x, y, z).")
      .def_readonly("source", &PointCloud::source)
      .def_property_readonly("organized", &PointCloud::organized)
      .def("__len__", [](const PointCloud& c) { return c.points.size(); });
  m.def("read_pcd", [](const py::object& path) { return readPcd(pathArg(path)); }, py::arg("path"),
        "Reads a PCD file (ascii, binary, binary_compressed).");
  m.def("read_ply", [](const py::object& path) { return readPly(pathArg(path)); }, py::arg("path"),
        "Reads the vertices of a PLY file (ascii or binary).");
  m.def("read_xyz", [](const py::object& path) { return readXyz(pathArg(path)); }, py::arg("path"),
        "Reads 'x y z' text, one point a line.");
  m.def("read_point_cloud", [](const py::object& path) { return readPointCloud(pathArg(path)); }, py::arg("path"),
        "Reads a cloud by its extension: .pcd, .ply, .xyz or .txt.");

  py::class_<OccupancyMap, std::shared_ptr<OccupancyMap>>(m, "OccupancyMap",
                                                          "An occupancy map (OctoMap) of voxels, from clouds or files.")
      .def(py::init([](double resolution, double max_range, InsertMode mode) {
             return std::make_shared<OccupancyMap>(mapOptions(resolution, max_range, mode));
           }),
           py::arg("resolution") = 0.02, py::arg("max_range") = -1.0, py::arg("mode") = InsertMode::kRayCasting,
           "An empty map: voxel edge (m), longest ray kept (m; < 0: all), how clouds enter it.")
      .def_static("load", [](const py::object& path) { return std::make_shared<OccupancyMap>(OccupancyMap::load(pathArg(path))); },
                  py::arg("path"), "Loads a .bt or .ot OctoMap file.")
      .def("save", [](const OccupancyMap& map, const py::object& path) { map.save(pathArg(path)); }, py::arg("path"),
           "Writes a .bt (occupancy only) or .ot (full) OctoMap file.")
      .def(
          "insert",
          [](OccupancyMap& map, const py::handle& cloud, const py::handle& pose) {
            const PointCloud c = cloudArg(cloud, "cloud");
            const Eigen::Isometry3d X = poseArg(pose, "pose");
            return map.insert(c, X);
          },
          py::arg("cloud"), py::arg("pose") = Eigen::Matrix4d::Identity(),
          "Inserts a cloud (PointCloud, N x 3 array or file) whose frame stands at pose in the world.\n"
          "Returns the number of points left out because they lie beyond the map's reach (see reach).\n"
          "A map a Proximity computes with is not to be changed meanwhile: fill a new one, then set_cloud it.")
      .def("clear", &OccupancyMap::clear, "Empties the map (for a replay that rebuilds each frame).")
      .def_property_readonly("resolution", &OccupancyMap::resolution)
      .def_property_readonly("reach", &OccupancyMap::reach,
                             "How far the map reaches from the world origin along each axis (m).")
      .def_property_readonly("num_occupied", &OccupancyMap::numOccupied)
      .def(
          "occupied_centres",
          [](const OccupancyMap& map) {
            const auto centres = map.occupiedCentres();
            py::array_t<double> out({static_cast<py::ssize_t>(centres.size()), py::ssize_t{3}});
            auto a = out.mutable_unchecked<2>();
            for (std::size_t k = 0; k < centres.size(); ++k) {
              for (int c = 0; c < 3; ++c) a(static_cast<py::ssize_t>(k), c) = centres[k][c];
            }
            return out;
          },
          "N x 3 array of the occupied voxels' centres.")
      .def("is_occupied", [](const OccupancyMap& map, const py::handle& p) { return map.isOccupied(vector3Arg(p, "p")); },
           py::arg("p"), "True when the voxel at p is known and occupied.");

  py::class_<Mesh, std::shared_ptr<Mesh>>(m, "Mesh", "A triangle mesh in metres.")
      .def(py::init([](const py::handle& vertices, const py::handle& triangles) {
             const auto V = matrixValue(vertices, "vertices", -1, 3);
             const auto F = matrixValue(triangles, "triangles", -1, 3);
             auto mesh = std::make_shared<Mesh>();
             for (Eigen::Index r = 0; r < V.rows(); ++r) mesh->vertices.emplace_back(V.row(r).transpose());
             for (Eigen::Index r = 0; r < F.rows(); ++r) {
               for (int c = 0; c < 3; ++c) {
                 const double i = F(r, c);
                 if (!(i >= 0 && i < static_cast<double>(V.rows())) || i != std::floor(i)) {
                   throw InputError("triangles[" + std::to_string(r) + "]: expected vertex indices in [0, " +
                                    std::to_string(V.rows()) + "), got " + formatNumber(i));
                 }
               }
               mesh->triangles.emplace_back(F.row(r).transpose().cast<int>());
             }
             checkMesh(*mesh);  // the check of every door (mesh files, obstacles)
             return mesh;
           }),
           py::arg("vertices"), py::arg("triangles"),
           "From an N x 3 array of vertices (m) and an M x 3 array of vertex indices.")
      .def_static("load",
                  [](const py::object& path, const py::handle& scale) {
                    return std::make_shared<Mesh>(loadMesh(pathArg(path), vector3Arg(scale, "scale")));
                  },
                  py::arg("path"), py::arg("scale") = Eigen::Vector3d::Ones(),
                  "Loads STL, OBJ, DAE, glTF, PLY... (assimp), z up as URDF has it (COLLADA as ROS reads it: "
                  "its <up_axis> not applied, its <unit> applied).")
      .def_readonly("warnings", &Mesh::warnings,
                    "What reading the file let pass, one line each naming the file (metadata assimp refused that "
                    "does not touch the geometry).")
      .def_property_readonly("vertices",
                             [](const Mesh& mesh) {
                               Eigen::MatrixX3d V(mesh.vertices.size(), 3);
                               for (std::size_t k = 0; k < mesh.vertices.size(); ++k) V.row(static_cast<Eigen::Index>(k)) = mesh.vertices[k];
                               return V;
                             })
      .def_property_readonly("triangles", [](const Mesh& mesh) {
        Eigen::MatrixX3i F(mesh.triangles.size(), 3);
        for (std::size_t k = 0; k < mesh.triangles.size(); ++k) F.row(static_cast<Eigen::Index>(k)) = mesh.triangles[k];
        return F;
      });

  py::class_<Obstacle>(m, "Obstacle",
                       "One obstacle: sphere, box, cylinder, capsule, mesh or point cloud, with its motion.\n"
                       "Make one with the static constructors; motion may be a Motion or a 4x4 pose.")
      .def_readonly("name", &Obstacle::name)
      .def_readonly("shape", &Obstacle::shape)
      .def_readonly("size", &Obstacle::size, "sphere (r); box (x, y, z); cylinder, capsule (r, length).")
      .def_readonly("motion", &Obstacle::motion)
      .def_property_readonly("cloud", [](const Obstacle& o) { return std::const_pointer_cast<OccupancyMap>(o.cloud); },
                             "The occupancy map of a point cloud (None for other shapes).")
      .def_static("sphere",
                  [](std::string name, double radius, const py::object& motion) {
                    requireSize(name, "radius", obstacleSizeProblem(radius));
                    return Obstacle::sphere(std::move(name), radius, motionArg(motion));
                  },
                  py::arg("name"), py::arg("radius"), py::arg("motion") = py::none(), "A sphere of radius (m).")
      .def_static("box",
                  [](std::string name, const py::handle& size, const py::object& motion) {
                    const Eigen::Vector3d box = vector3Arg(size, "size");
                    requireSize(name, "size", boxSizeProblem(box));
                    return Obstacle::box(std::move(name), box, motionArg(motion));
                  },
                  py::arg("name"), py::arg("size"), py::arg("motion") = py::none(), "A box of full sizes (x, y, z) (m).")
      .def_static("cylinder",
                  [](std::string name, double radius, double length, const py::object& motion) {
                    requireSize(name, "radius", obstacleSizeProblem(radius));
                    requireSize(name, "length", obstacleSizeProblem(length));
                    return Obstacle::cylinder(std::move(name), radius, length, motionArg(motion));
                  },
                  py::arg("name"), py::arg("radius"), py::arg("length"), py::arg("motion") = py::none(),
                  "A cylinder along its frame's z (m).")
      .def_static("capsule",
                  [](std::string name, double radius, double length, const py::object& motion) {
                    requireSize(name, "radius", obstacleSizeProblem(radius));
                    requireSize(name, "length", obstacleSizeProblem(length));
                    return Obstacle::capsule(std::move(name), radius, length, motionArg(motion));
                  },
                  py::arg("name"), py::arg("radius"), py::arg("length"), py::arg("motion") = py::none(),
                  "A capsule along its frame's z: the points within radius of a segment of length (m).")
      .def_static("mesh",
                  [](std::string name, const py::object& mesh, const py::object& motion) {
                    std::shared_ptr<Mesh> shared = py::isinstance<Mesh>(mesh)
                                                       ? mesh.cast<std::shared_ptr<Mesh>>()
                                                       : std::make_shared<Mesh>(loadMesh(pathArg(mesh)));
                    return Obstacle::fromMesh(std::move(name), shared, motionArg(motion));
                  },
                  py::arg("name"), py::arg("mesh"), py::arg("motion") = py::none(),
                  "mesh: a Mesh or a mesh file.")
      .def_static("point_cloud", &cloudObstacle, py::arg("name"), py::arg("cloud"), py::arg("resolution") = py::none(),
                  py::arg("insert") = py::none(), py::arg("pose") = py::none(), py::arg("motion") = py::none(),
                  "cloud: an N x 3 array, a PointCloud, a cloud file (.pcd, .ply, .xyz), an OctoMap file (.bt, .ot)\n"
                  "or an OccupancyMap. Points standing still (no motion) are voxelised in the world frame where\n"
                  "pose puts them; moving, in their own frame, carried by motion (as scenario files do).\n"
                  "resolution (default 0.02 m) and insert (default OCCUPIED_ONLY) are for points: a map has its own.\n"
                  "A map stands at pose, or moves with motion.")
      .def_static(
          "from_file",
          [](std::string name, const py::object& path, const py::object& resolution, const py::object& motion) {
            return cloudObstacle(std::move(name), py::str(pathArg(path)), resolution, py::none(), py::none(), motion);
          },
          py::arg("name"), py::arg("path"), py::arg("resolution") = py::none(), py::arg("motion") = py::none(),
          "A point-cloud obstacle from a .pcd, .ply, .xyz or OctoMap (.bt, .ot) file (point_cloud's rules).")
      .def("__repr__", [](const Obstacle& o) { return "Obstacle('" + o.name + "', " + to_string(o.shape) + ")"; });

  py::enum_<LinkGeometry>(m, "LinkGeometry", "What stands for a link in the distance queries.")
      .value("CAPSULE", LinkGeometry::kCapsule)
      .value("CAPSULES", LinkGeometry::kCapsules)
      .value("CONVEX", LinkGeometry::kConvex)
      .value("EXACT_MESHES", LinkGeometry::kExactMeshes)
      .value("CONVEX_PARTS", LinkGeometry::kConvexParts);
  py::enum_<CloudQuery>(m, "CloudQuery")
      .value("VOXEL_INDEX", CloudQuery::kVoxelIndex)
      .value("FCL_OCTREE", CloudQuery::kFclOctree)
      .value("VOXEL_TREE", CloudQuery::kVoxelTree)
      .value("VOXEL_TREE_BINARY", CloudQuery::kVoxelTreeBinary);

  optionsClass<ProximityOptions>(m, "ProximityOptions",
                                 "How the distance queries are made (default: one capsule per link, self-collision "
                                 "on, the voxel tree for clouds).")
      .def_readwrite("link_geometry", &ProximityOptions::link_geometry)
      .def_readwrite("max_capsules_per_link", &ProximityOptions::max_capsules_per_link)
      .def_readwrite("capsules_volume_ratio", &ProximityOptions::capsules_volume_ratio)
      .def_readwrite("part_tolerance", &ProximityOptions::part_tolerance,
                     "CONVEX_PARTS: how far the parts may reach outside their mesh (m).")
      .def_readwrite("query_distance", &ProximityOptions::query_distance,
                     "Pairs farther apart are not reported: set it to the controller's vpcm.reach().")
      .def_readwrite("cloud_sections", &ProximityOptions::cloud_sections)
      .def_readwrite("cloud_thinning", &ProximityOptions::cloud_thinning)
      .def_readwrite("cloud_query", &ProximityOptions::cloud_query)
      .def_readwrite("self_collision", &ProximityOptions::self_collision)
      .def_readwrite("disabled_pairs", &ProximityOptions::disabled_pairs)
      .def_readwrite("generate_disabled_pairs", &ProximityOptions::generate_disabled_pairs,
                     "With self_collision and no disabled_pairs, compute them as a scenario file without robot.srdf\n"
                     "does (generate_disabled_pairs()); False: every pair more than one joint apart is checked.")
      .def_readwrite("self_collision_distance", &ProximityOptions::self_collision_distance,
                     "Closer than this (m) is 'in collision' for the computed pairs: set it to vpcm.safety_distance.")
      .def_readwrite("default_configuration", &ProximityOptions::default_configuration,
                     "Where a pair closer than self_collision_distance is disabled as 'Default' (a scenario's\n"
                     "initial_q; empty: the neutral configuration).")
      .def("validate", &ProximityOptions::validate, "Raises InputError naming the field when a value is out of range.");
  m.def("read_srdf_disabled_pairs", [](const py::object& path) { return readSrdfDisabledPairs(pathArg(path)); },
        py::arg("path"), "The disable_collisions pairs of an SRDF file.");
  m.def(
      "generate_disabled_pairs",
      [](const RobotModel& model, const ProximityOptions& options) {
        std::vector<std::tuple<std::string, std::string, std::string>> out;
        for (const DisabledPair& p : generateDisabledPairs(model, options)) out.emplace_back(p.link1, p.link2, to_string(p.reason));
        return out;
      },
      py::arg("model"), py::arg("options") = ProximityOptions{},
      "The self-collision pairs to skip as (link1, link2, reason), reason Adjacent, Default, Always or Never:\n"
      "what a scenario without robot.srdf and a Proximity without disabled_pairs use (the same function).");

  py::class_<Capsule>(m, "Capsule", "The points within radius of the segment [a, b].")
      .def_readonly("a", &Capsule::a)
      .def_readonly("b", &Capsule::b)
      .def_readonly("radius", &Capsule::radius)
      .def("volume", &Capsule::volume, "Its volume (m^3).")
      .def("distance", [](const Capsule& c, const py::handle& p) { return c.distance(vector3Arg(p, "p")); }, py::arg("p"),
           "Signed distance from p to its surface (negative inside).");
  py::class_<LinkCapsule>(m, "LinkCapsule", "A capsule of one link (or of one part of it), in the link frame.")
      .def_readonly("link", &LinkCapsule::link)
      .def_readonly("part", &LinkCapsule::part)
      .def_readonly("parts", &LinkCapsule::parts)
      .def_readonly("capsule", &LinkCapsule::capsule)
      .def_readonly("capsule_volume", &LinkCapsule::capsule_volume)
      .def_readonly("hull_volume", &LinkCapsule::hull_volume);
  py::class_<ProximityStats>(m, "ProximityStats", "Counts of the last query: pairs tested and culled, voxels visited.")
      .def_readonly("pairs_tested", &ProximityStats::pairs_tested)
      .def_readonly("pairs_culled", &ProximityStats::pairs_culled)
      .def_readonly("voxels_visited", &ProximityStats::voxels_visited);

  py::class_<PyProximity>(m, "Proximity",
                          "Distance queries between the arm's link shapes and the obstacles (and between links),\n"
                          "as the witnesses Controller.step takes.")
      .def(py::init([](const RobotModel& model, std::vector<Obstacle> obstacles, const ProximityOptions& options) {
             return std::make_unique<PyProximity>(model, std::move(obstacles), options);
           }),
           py::arg("model"), py::arg("obstacles"), py::arg("options") = ProximityOptions{}, py::keep_alive<1, 2>(),
           "Raises InputError when a mesh of the model cannot be read, an obstacle is invalid or a disabled pair\n"
           "names an unknown link. Set options.query_distance to the controller's vpcm.reach().")
      .def(
          "compute",
          [](PyProximity& p, const py::handle& q, double t, std::vector<Witness>* out) {
            py::array_t<double, py::array::c_style> keep;
            const auto q_map = vectorArg(q, "q", p.model->numJoints(), keep);
            std::vector<Witness> fresh;
            std::vector<Witness>& witnesses = out ? *out : fresh;
            {
              py::gil_scoped_release release;
              const std::lock_guard<std::mutex> guard(objectLock(&p));  // its kinematics and caches are its own
              forwardKinematics(*p.model, p.data, q_map);
              witnesses.clear();
              p.proximity.compute(p.data, t, witnesses);
            }
            return out ? py::cast(out, py::return_value_policy::reference) : py::cast(std::move(fresh));
          },
          py::arg("q"), py::arg("t") = 0.0, py::arg("out") = nullptr,
          "The witnesses at configuration q and time t. With out (a WitnessList) it is filled in place\n"
          "and returned, so that a loop allocates nothing.")
      .def("set_cloud",
           [](PyProximity& p, int index, const std::shared_ptr<OccupancyMap>& map) {
             py::gil_scoped_release release;
             const std::lock_guard<std::mutex> guard(objectLock(&p));
             p.proximity.setCloud(index, map);
           },
           py::arg("index"), py::arg("map"), "Replaces the map of point-cloud obstacle index (a new frame).")
      .def_property_readonly("capsules", [](const PyProximity& p) { return p.proximity.capsules(); })
      .def_property_readonly("obstacles", [](const PyProximity& p) { return p.proximity.obstacles(); })
      .def_property_readonly("self_pairs", [](const PyProximity& p) { return p.proximity.selfPairs(); })
      .def_property_readonly("disabled_pairs", [](const PyProximity& p) { return p.proximity.disabledPairs(); },
                             "The pairs skipped: options.disabled_pairs, or those computed.")
      .def_property_readonly("stats", [](const PyProximity& p) { return p.proximity.stats(); });

  m.def("link_capsules", &linkCapsules, py::arg("model"), "One capsule per link that has collision geometry.");
}

}  // namespace irk::python
