#include "aploop/exec/faults.hpp"

#include <charconv>
#include <cmath>
#include <numbers>

#include "aploop/core/error.hpp"
#include "aploop/core/text.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::exec {

std::string FaultRates::validate(std::string_view owner) const {
  Validator v(owner);
  v.in_range("slip", slip, 0.0, 1.0);
  v.in_range("push", push, 0.0, 1.0);
  v.in_range("dropout", dropout, 0.0, 1.0);
  v.in_range("spurious", spurious, 0.0, 1.0);
  v.in_range("cut_miss", cut_miss, 0.0, 1.0);
  v.in_range("cut_fail", cut_fail, 0.0, 1.0);
  return v.message();
}

FaultRates parse_faults(std::string_view text) {
  FaultRates r;
  if (text.empty() || text == "none") return r;
  for (const auto field : split_fields(text, ',')) {
    const auto eq = field.find('=');
    require(eq != std::string_view::npos, [&] {
      return "--faults: '" + printable(field) +
             "' is not NAME=RATE (names: slip, push, dropout, "
             "spurious, cut-miss, cut-fail, all)";
    });
    const std::string_view name = field.substr(0, eq);
    const std::string_view value = field.substr(eq + 1);
    double rate = 0.0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), rate);
    require(ec == std::errc() && end == value.data() + value.size() && std::isfinite(rate) &&
                rate >= 0.0 && rate <= 1.0,
            [&] { return "--faults: rate of '" + printable(name) + "' must be in [0, 1]"; });
    if (name == "slip") {
      r.slip = rate;
    } else if (name == "push") {
      r.push = rate;
    } else if (name == "dropout") {
      r.dropout = rate;
    } else if (name == "spurious") {
      r.spurious = rate;
    } else if (name == "cut-miss") {
      r.cut_miss = rate;
    } else if (name == "cut-fail") {
      r.cut_fail = rate;
    } else if (name == "all") {
      r = {rate, rate, rate, rate, rate, rate};
    } else {
      throw Error("--faults: unknown fault '" + printable(name) +
                  "' (names: slip, push, dropout, spurious, cut-miss, cut-fail, all)");
    }
  }
  return r;
}

std::string to_string(const FaultRates& r) {
  std::string out;
  const auto add = [&](const char* name, double rate) {
    if (rate <= 0.0) return;
    if (!out.empty()) out += ",";
    out += std::string(name) + "=" + format_number(rate);
  };
  add("slip", r.slip);
  add("push", r.push);
  add("dropout", r.dropout);
  add("spurious", r.spurious);
  add("cut-miss", r.cut_miss);
  add("cut-fail", r.cut_fail);
  return out.empty() ? "none" : out;
}

FaultCounts& FaultCounts::operator+=(const FaultCounts& o) {
  slip += o.slip;
  knife_drop += o.knife_drop;
  push += o.push;
  dropout += o.dropout;
  spurious += o.spurious;
  cut_miss += o.cut_miss;
  cut_fail += o.cut_fail;
  return *this;
}

std::string to_string(const FaultCounts& c) {
  std::string out;
  const auto add = [&](const char* name, int n) {
    if (n <= 0) return;
    if (!out.empty()) out += ", ";
    out += std::string(name) + " " + std::to_string(n);
  };
  add("slip", c.slip);
  add("knife-drop", c.knife_drop);
  add("push", c.push);
  add("dropout", c.dropout);
  add("spurious", c.spurious);
  add("cut-miss", c.cut_miss);
  add("cut-fail", c.cut_fail);
  return out.empty() ? "none" : out;
}

FaultInjector::FaultInjector(const FaultRates& rates, std::uint64_t seed)
    : rates_(rates), rng_(seed) {
  require_valid(rates.validate());
}

bool FaultInjector::draw(double rate) {
  // Always consume a number, so one fault's rate does not shift the others'
  // draws: runs with different rates stay comparable seed by seed.
  const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng_);
  return u < rate;
}

double FaultInjector::draw_slip() {
  const bool slip = draw(rates_.slip);
  const double where = std::uniform_real_distribution<double>(0.2, 0.8)(rng_);
  return slip ? where : -1.0;
}

CutFault FaultInjector::draw_cut() {
  CutFault f;
  f.miss = draw(rates_.cut_miss);
  f.fail = draw(rates_.cut_fail);
  return f;
}

std::string FaultInjector::maybe_push(PhysicsWorld& world) {
  const bool push = draw(rates_.push);
  std::vector<std::string> free;
  for (const auto& b : world.bodies()) {
    if (!b.fixed) free.push_back(b.name);
  }
  const auto pick =
      std::uniform_int_distribution<std::size_t>(0, free.empty() ? 0 : free.size() - 1)(rng_);
  const double angle = std::uniform_real_distribution<double>(0.0, 2.0 * std::numbers::pi)(rng_);
  const double speed = std::uniform_real_distribution<double>(0.2, 0.5)(rng_);
  if (!push || free.empty()) return "";
  world.set_velocity(free[pick], speed * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0));
  ++struck_.push;
  return "push: '" + free[pick] + "' at " + format_number(std::round(speed * 100) / 100) + " m/s";
}

std::string FaultInjector::corrupt(Observation& o) {
  const bool dropout = draw(rates_.dropout);
  const bool spurious = draw(rates_.spurious);
  sec::Scene& s = o.scene;
  std::vector<std::size_t> present;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.present(i) && !s.is_global_support(i)) present.push_back(i);
  }
  const auto a = std::uniform_int_distribution<std::size_t>(0, 1 << 20)(rng_);
  const auto b = std::uniform_int_distribution<std::size_t>(0, 1 << 20)(rng_);
  std::string what;
  if (dropout && !present.empty()) {
    const std::size_t i = present[a % present.size()];
    // Whatever rested on the missed object is re-supported by the table in
    // the corrupted view, so the scene stays a valid scene.
    s.set_present(i, false);
    for (std::size_t j = 0; j < s.size(); ++j) {
      if (s.present(j) && s.support(j) == static_cast<int>(i)) {
        for (std::size_t t = 0; t < s.size(); ++t) {
          if (s.is_global_support(t)) {
            s.set_support(j, static_cast<int>(t));
            s.set_rel(j, t, sec::Rel::kT);
          }
        }
      }
    }
    what = "dropout: '" + s.name(i) + "' not seen";
    ++struck_.dropout;
  }
  if (spurious && present.size() >= 2) {
    const std::size_t i = present[a % present.size()];
    std::size_t j = present[b % present.size()];
    if (j == i) j = present[(b + 1) % present.size()];
    if (s.present(i) && s.present(j) && !s.touching(i, j)) {
      s.set_rel(i, j, sec::Rel::kT);
      if (!what.empty()) what += "; ";
      what += "spurious: '" + s.name(i) + "'-'" + s.name(j) + "'";
      ++struck_.spurious;
    }
  }
  return what;
}

}  // namespace aploop::exec
