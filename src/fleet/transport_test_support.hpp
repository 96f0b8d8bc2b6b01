#pragma once
// Test helpers of the transport tests: a DDS domain and topic prefix of this
// test process, so that tests run in parallel by ctest (one process each)
// neither see nor disturb each other's topics.

#include <unistd.h>

#include <string>

namespace aploop::fleet::testing {

/// A domain in [1, 200] from the process id (ctest runs one test per process).
inline int test_domain() { return 1 + static_cast<int>(::getpid() % 200); }

/// "/t<pid>": a namespace no other test process uses, even on a shared domain.
inline std::string test_namespace() { return "/t" + std::to_string(::getpid()); }

}  // namespace aploop::fleet::testing
