#pragma once
// drop_benchmark --render DIR: pictures of a drop. A DropRecorder watches the drop through
// DropConfig::on_step (it only reads poses, so the drop's result and hash do not change), keeps
// the poses of the frames it wants, and afterwards renders and writes them:
//   before.png       the body at the step before its first fracture
//   after_050.png .. the pieces at fixed times after it (ms in the name), same camera
//   exploded.png     the pieces of the first fracture at their rest poses, pushed away from the
//                    body's centre so the crack faces (orange) show
//   overview.png     before, the first and last after frames and exploded, 2 x 2
// and the same scenes as binary glTF (.glb) when built with tinygltf.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "drop.hpp"
#include "render.hpp"

namespace render {

struct FrameSettings {
  std::vector<double> after = {0.05, 0.2, 0.5};             ///< times after the first fracture (s)
  double explode = 0.5;                                     ///< exploded view: a piece moves by this times its centre's distance from the body's
  Settings image;                                           ///< size, lights, ...
  double azimuth_deg = 145, elevation_deg = 28;             ///< the camera (azimuth 0: from -y; 145: spot's face, from its right)
  double light_azimuth_deg = 55, light_elevation_deg = 58;  ///< the key light, azimuth from the camera's
  bool gltf = true;                                         ///< also write .glb files (when built with tinygltf)
};

struct WrittenFrames {
  std::vector<std::string> files;   ///< every file written
  std::vector<std::string> frames;  ///< frame names (before, after_050, ..., exploded)
  double render_ms = 0;             ///< mean time to render one frame (ms, wall clock)
  double render_cpu_ms = 0;         ///< the same in CPU time of the rendering thread (ms: what it takes on an idle core)
  std::string note;                 ///< e.g. frames left out because the drop ended first
  std::string error;                ///< non-empty: writing failed
};

class DropRecorder {
 public:
  explicit DropRecorder(FrameSettings settings = {}) : settings_(std::move(settings)) {}

  /// Give to DropConfig::on_step (keep the recorder alive during the drop).
  void observe(const drop::DropStep& step);

  /// Renders and writes every frame into `dir` (created if missing).
  WrittenFrames write(const std::string& dir) const;

  static bool gltf_available();

 private:
  struct Tracked {
    std::shared_ptr<const Mesh> mesh;
    Eigen::Isometry3d body_from_mesh = Eigen::Isometry3d::Identity();
    Eigen::Vector3f color = Eigen::Vector3f::Ones();
  };
  struct Frame {
    std::string name;
    std::vector<Instance> scene;
  };
  std::vector<Instance> snapshot(const fracture::World& world) const;

  FrameSettings settings_;
  std::map<fracture::BodyId, Tracked> tracked_;
  std::vector<Instance> previous_;  // the scene after the previous step
  std::vector<Frame> frames_;       // before and after frames, in order
  Frame exploded_;
  double fracture_time_ = -1;  // of the first fracture (s)
  size_t next_after_ = 0;
  double last_time_ = 0;
  int pieces_seen_ = 0;     // for the piece colours
  double body_size_ = 0.5;  // largest extent of the dropped body (m)
};

}  // namespace render
