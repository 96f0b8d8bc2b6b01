#include "aploop/robot/epf_node.hpp"

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/epf/image.hpp"

namespace aploop::robot {

EpfNode::EpfNode(std::string name, NodeOptions options, epf::Options filter, bool enabled)
    : Node(std::move(name), options), filter_(std::move(filter)), enabled_(enabled) {
  filter_.threads = 1;
  require_valid(filter_.validate(this->name()));
}

void EpfNode::step(StepContext& ctx) {
  // Latest-only, as EVO: a slow filter skips frames rather than lag.
  if (auto f = in.take_latest()) {
    if (enabled_) f->value.grey = epf::denoise_image(f->value.grey, filter_);
    ctx.record_latency(f->stamp);  // exposure -> filtered (a stage of the latency breakdown)
    out.publish(f->stamp, std::move(f->value));
  }
}

}  // namespace aploop::robot
