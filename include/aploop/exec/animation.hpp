#pragma once
// A short animation of one run (issue 11, "CLI and outputs"): while the
// physics world steps, a frame every `1 / sim_fps` simulated seconds,
// rendered as the keyframe pictures are (snapshot(), sim's ray-cast camera,
// scaled down), written as it comes to an MP4 file (H.264, `avc1`) through
// OpenCV's FFmpeg video backend, which works headless. Nothing is kept in
// memory but the frame being written.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "aploop/exec/physics_world.hpp"
#include "aploop/sim/tabletop_world.hpp"

namespace aploop::exec {

struct AnimationOptions {
  double sim_fps = 5.0;           ///< frames per simulated second
  double play_fps = 10.0;         ///< frames per second of the film (2x real time by default)
  double scale = 0.5;             ///< of the 640x480 keyframe pictures
  std::size_t max_frames = 1200;  ///< later frames are dropped (a run that never ends)
  std::string validate(std::string_view owner = "animation") const;
};

class AnimationRecorder {
 public:
  /// Opens `path` (.mp4) and films `world` from now on; Error when the
  /// video writer cannot be opened. `original` is the world description the
  /// physics was built from (for snapshot()); both must outlive the recorder.
  AnimationRecorder(PhysicsWorld& world, const sim::TabletopWorld& original,
                    const std::filesystem::path& path, const AnimationOptions& options = {});
  /// Stops filming (the world's frame callback is cleared) and closes the file.
  ~AnimationRecorder();
  AnimationRecorder(const AnimationRecorder&) = delete;
  AnimationRecorder& operator=(const AnimationRecorder&) = delete;

  /// Adds the world as it is now (the first and the last frame of a run).
  void capture();
  /// Closes the file; frames() is final. Called by the destructor too.
  void finish();
  [[nodiscard]] std::size_t frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aploop::exec
