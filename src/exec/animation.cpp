#include "aploop/exec/animation.hpp"

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/exec/snapshot.hpp"

namespace aploop::exec {

std::string AnimationOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.in_range("sim_fps", sim_fps, 0.1, 100.0);
  v.in_range("play_fps", play_fps, 1.0, 100.0);
  v.in_range("scale", scale, 0.1, 2.0);
  v.in_range("max_frames", max_frames, std::size_t{1}, std::size_t{100000});
  return v.message();
}

struct AnimationRecorder::Impl {
  PhysicsWorld* world = nullptr;
  const sim::TabletopWorld* original = nullptr;
  AnimationOptions options;
  cv::VideoWriter writer;
  std::size_t frames = 0;

  void add(const PhysicsWorld& w) {
    if (!writer.isOpened() || frames >= options.max_frames) return;
    writer.write(picture(w, *original, options.scale));
    ++frames;
  }
};

AnimationRecorder::AnimationRecorder(PhysicsWorld& world, const sim::TabletopWorld& original,
                                     const std::filesystem::path& path,
                                     const AnimationOptions& options)
    : impl_(std::make_unique<Impl>()) {
  require_valid(options.validate());
  impl_->world = &world;
  impl_->original = &original;
  impl_->options = options;
  const cv::Size size(static_cast<int>(std::lround(640 * options.scale)),
                      static_cast<int>(std::lround(480 * options.scale)));
  impl_->writer.open(path.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
                     options.play_fps, size);
  require(impl_->writer.isOpened(), [&] {
    return "animation " + path.string() +
           ": OpenCV cannot write H.264 MP4 here (no FFmpeg video backend)";
  });
  Impl* impl = impl_.get();
  world.set_frame_callback(1.0 / options.sim_fps, [impl](const PhysicsWorld& w) { impl->add(w); });
}

AnimationRecorder::~AnimationRecorder() {
  try {
    finish();
  } catch (...) {  // a destructor must not throw; the file is simply short
  }
}

void AnimationRecorder::capture() {
  if (impl_->world != nullptr) impl_->add(*impl_->world);
}

void AnimationRecorder::finish() {
  if (impl_->world != nullptr) impl_->world->set_frame_callback(0.0, {});
  impl_->world = nullptr;
  if (impl_->writer.isOpened()) impl_->writer.release();
}

std::size_t AnimationRecorder::frames() const { return impl_->frames; }

}  // namespace aploop::exec
