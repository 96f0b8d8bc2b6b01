#include "aploop/vo/window_options.hpp"

#include "aploop/core/validate.hpp"

namespace aploop::vo {

std::string_view to_string(Estimator e) { return e == Estimator::window ? "window" : "ekf"; }

std::string WindowOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.at_least("size", size, 2)
      .positive("min_parallax_deg", min_parallax_deg)
      .in_range("min_tracked_fraction", min_tracked_fraction, 0.0, 1.0)
      .positive("max_interval_s", max_interval_s)
      .non_negative("min_interval_s", min_interval_s)
      .check(min_interval_s < max_interval_s, "min_interval_s", min_interval_s,
             "< max_interval_s (" + std::to_string(max_interval_s) + ")")
      .positive("bearing_sigma_rad", bearing_sigma_rad)
      .positive("huber_sigmas", huber_sigmas)
      .positive("outlier_sigmas", outlier_sigmas)
      .at_least("iterations", iterations, 1)
      .positive("initial_trust_region", initial_trust_region)
      .at_least("init_keyframes", init_keyframes, 3)
      .non_negative("init_min_s", init_min_s)
      .positive("init_agreement", init_agreement)
      .at_least("init_agreement_attempts", init_agreement_attempts, 2)
      .positive("init_gravity_tolerance", init_gravity_tolerance)
      .non_negative("init_max_scale_sigma", init_max_scale_sigma)
      .positive("gauge_sigma", gauge_sigma)
      .positive("gyro_bias_sigma", gyro_bias_sigma)
      .positive("accel_bias_sigma", accel_bias_sigma)
      .nested(init.validate(v.child("init")))
      .nested(noise.validate(v.child("noise")));
  return v.message();
}

}  // namespace aploop::vo
