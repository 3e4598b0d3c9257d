#pragma once
/// @file
/// The 3-D viewer of a run: `view.html`, one self-contained page (three.js and uPlot bundled in,
/// the run's data embedded) that opens from disk in a browser, with no server and no network.
///
/// A run is shown at frames: every k-th control step, k chosen so that frames are at least
/// kViewFramePeriod apart and a method has at most kMaxViewFrames of them (docs/viewer.md).

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "irk/geometry/occupancy_map.hpp"
#include "irk/geometry/proximity.hpp"
#include "irk/sim.hpp"

namespace irk {

struct Scenario;
struct CameraFrameLog;

/// The least time between two frames of the viewer (s): 50 frames a second of simulated time.
inline constexpr double kViewFramePeriod = 0.02;
/// The most frames of one method in the viewer.
inline constexpr std::int64_t kMaxViewFrames = 3000;
/// The most witness pairs a frame shows (the nearest).
inline constexpr int kMaxViewWitnesses = 24;
/// The most distinct replay maps a page holds, and the most voxels over all of them: beyond, a
/// frame shows the last map kept, and the page and the command's output say from when.
inline constexpr std::size_t kMaxViewClouds = 400;
inline constexpr std::size_t kMaxViewCloudPoints = 1'500'000;

/// False when irk was built without the viewer (no Node.js at build time): no view.html is written.
bool viewerAvailable();
/// The bytes of the viewer's script and style that every page holds (0 without the viewer).
std::size_t viewerBundleBytes();

/// The step stride of the frames of a run of `steps` control steps at `dt`.
std::int64_t viewStride(std::int64_t steps, double dt);

/// Gathers, while the methods run, what the viewer shows at each frame: the state, the nearest
/// witnesses, the links whose rows bind, and the live map of a replay. Each of the scenario's
/// methods has its own slot, so that methods may run on threads of their own (one thread a
/// method at a time); `live_cloud` is for methods that run one after another.
class ViewRecorder {
 public:
  /// `live_cloud`, when given, returns the map a replay currently feeds the controller.
  ViewRecorder(const Scenario& scenario, std::int64_t steps_per_method,
               std::function<std::shared_ptr<const geometry::OccupancyMap>()> live_cloud = nullptr);

  /// `inner` for method number `method` (in the scenario's order), which also lets the recorder
  /// see each step's witnesses.
  WitnessProvider wrap(WitnessProvider inner, std::size_t method);
  /// What the MuJoCo plant says at a row's time: arm–obstacle pairs penetrating, and the clearance
  /// it measures (+inf when no pair is within its reach).
  struct PhysicsNow {
    int contacts = 0;
    double clearance = std::numeric_limits<double>::infinity();
  };
  /// A logged row of method number `method` (kept when it falls on a frame), with what the physics
  /// says then (a run with the MuJoCo plant): a frame holds the most contacts and the least
  /// clearance of its step and the steps after it up to the next frame.
  void add(std::size_t method, const LogRow& row, const PhysicsNow* physics = nullptr);

  struct Frame {
    double t = 0.0;
    Eigen::VectorXd q;
    Eigen::Vector3f p_desired, p_actual;
    float position_error = 0, orientation_error = 0, sigma_min = 0, min_distance = 0;
    std::uint8_t rung = 0;
    std::vector<std::uint8_t> binding_links;
    std::vector<float> witnesses;  ///< 8 per pair: link point, obstacle point, distance, link.
    int cloud = -1;                ///< Index into clouds(), −1 when not a replay.
    std::uint8_t contacts = 0;  ///< The physics' arm–obstacle pairs penetrating (most over the frame's steps, ≤ 255).
    float physics_clearance = std::numeric_limits<float>::infinity();  ///< Least over the frame's steps (m).
  };
  struct Method {
    std::string name;
    std::vector<Frame> frames;
    std::int64_t step = 0;                          ///< Rows seen.
    const std::vector<Witness>* witnesses = nullptr;  ///< This step's, from the wrapped provider.
    bool physics = false;                             ///< Its rows came with what the physics says.
  };
  /// Every method of the scenario, in its order (a method that did not run has no frames).
  const std::vector<Method>& methods() const { return methods_; }
  const std::vector<std::shared_ptr<const geometry::OccupancyMap>>& clouds() const { return clouds_; }
  std::int64_t stride() const { return stride_; }
  /// Replay maps not kept (over kMaxViewClouds or kMaxViewCloudPoints), and the time of the first.
  std::int64_t droppedClouds() const { return dropped_clouds_; }
  double firstDroppedCloud() const { return first_dropped_cloud_; }

 private:
  const Scenario& scenario_;
  std::int64_t stride_ = 1;
  std::function<std::shared_ptr<const geometry::OccupancyMap>()> live_cloud_;
  std::vector<Method> methods_;
  std::vector<std::shared_ptr<const geometry::OccupancyMap>> clouds_;
  std::shared_ptr<const geometry::OccupancyMap> last_seen_;
  std::size_t cloud_points_ = 0;
  std::int64_t dropped_clouds_ = 0;
  double first_dropped_cloud_ = 0.0;
};

/// What a view file holds.
struct ViewFile {
  std::uintmax_t bytes = 0;
  std::int64_t frames = 0;  ///< Per method.
  std::int64_t stride = 1;  ///< Control steps per frame.
  std::vector<std::string> notes;  ///< What could not be drawn as written (a visual mesh not found).
};

/// What a run's page shows besides the recorder's frames. Each member may be null.
struct ViewExtras {
  /// The run's summary.json: each method's `physics` object (a run with the MuJoCo plant) is shown.
  const nlohmann::json* summary = nullptr;
  /// What each method's depth camera gave, in the scenario's order of methods (nullopt: that
  /// method had no camera). The page draws each frame's points, pose and frustum.
  const std::vector<std::optional<CameraFrameLog>>* camera_logs = nullptr;
};

/// Writes the viewer of a recorded run to `path`.
/// @throws InputError when a mesh of the model cannot be read; std::runtime_error when the disk
///         refuses the write.
ViewFile writeRunView(const Scenario& scenario, const ViewRecorder& recorder, const std::filesystem::path& path,
                      const ViewExtras& extras = {});

/// The viewer page of one configuration `q` of `model`: its visual shapes, the collision shapes of
/// `proximity.link_geometry` and the link frames (`irk inspect --html`). `notes` gets what could not
/// be drawn as written.
/// @throws InputError when a mesh of the model cannot be read.
std::string inspectViewPage(const RobotModel& model, const Eigen::VectorXd& q, const geometry::ProximityOptions& proximity,
                            const std::string& title, std::vector<std::string>& notes);

/// Text that every page holds (so that irk knows a view.html as its own).
inline constexpr const char* kViewMarker = "\"format\": \"irk-view 1\"";

}  // namespace irk
