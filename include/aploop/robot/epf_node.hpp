#pragma once
// The FlyPi's optional denoising stage between the camera and EVO (camera ->
// EPF -> EVO, issue 12): the Edge-Preserving Filter (aploop::epf) on every
// frame of `image`, the filtered frame on `denoised` with the same stamp. With
// `enabled` false the node passes frames through untouched (the robot file
// keeps the stage in its graph, switched off, so turning it on changes one
// value and not the wiring).

#include <string>

#include "aploop/epf/options.hpp"
#include "aploop/robot/node.hpp"
#include "aploop/vo/frame_source.hpp"

namespace aploop::robot {

class EpfNode final : public Node {
 public:
  /// `filter.threads` is forced to 1: the graph's threads are the
  /// parallelism, one core per node (as the renderer).
  EpfNode(std::string name, NodeOptions options, epf::Options filter, bool enabled = true);
  [[nodiscard]] std::string kind() const override { return enabled_ ? "epf" : "epf (off)"; }
  void step(StepContext& ctx) override;
  Input<vo::Frame>& in = add_input<vo::Frame>("image");
  Output<vo::Frame>& out = add_output<vo::Frame>("denoised");
  [[nodiscard]] bool enabled() const { return enabled_; }

 private:
  epf::Options filter_;
  bool enabled_;
};

}  // namespace aploop::robot
