#include "aploop/epf/array.hpp"

namespace aploop::epf {

std::string Array::describe() const {
  std::string s;
  for (std::size_t d = 0; d < shape.size(); ++d) {
    if (d) s += "x";
    s += std::to_string(shape[d]);
  }
  return s + " samples, " + std::to_string(channels) + " channel" + (channels == 1 ? "" : "s");
}

}  // namespace aploop::epf
