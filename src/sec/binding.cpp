#include "aploop/sec/binding.hpp"

namespace aploop::sec {

int global_support(const Scene& scene) {
  for (std::size_t i = 0; i < scene.size(); ++i) {
    if (scene.present(i) && scene.is_global_support(i)) return static_cast<int>(i);
  }
  return kNone;
}

RoleValues::RoleValues(const Scene& scene, const Binding& b) {
  v_.fill(kNone);
  auto sup = [&scene](int i) { return i == kNone ? kNone : scene.support(i); };
  set(RoleRef::kMain, static_cast<int>(b.main));
  set(RoleRef::kPrimary, b.primary);
  set(RoleRef::kSecondary, b.secondary);
  set(RoleRef::kMainSupport, sup(static_cast<int>(b.main)));
  set(RoleRef::kPrimarySupport, sup(b.primary));
  set(RoleRef::kSecondarySupport, sup(b.secondary));
  set(RoleRef::kMainContent, scene.content(b.main));
  set(RoleRef::kGlobal, global_support(scene));
}

}  // namespace aploop::sec
