// aploop noise: corrupts an image with the thesis's noise model, so a
// denoiser can be judged against the clean original (aploop denoise image
// --reference).
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "aploop/core/error.hpp"
#include "aploop/core/image_io.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/epf/noise_model.hpp"
#include "command.hpp"

namespace aploop::cli::cmd_noise {
namespace {

void setup(CLI::App& app, Context& /*ctx*/) {
  static std::string in, out;
  static epf::NoiseModel model;
  auto* cmd = app.add_subcommand(
      "noise", "Add Gaussian and salt-and-pepper noise to an image (the thesis's protocol)");
  cmd->add_option("IN", in, "clean image")->required();
  cmd->add_option("OUT", out, "noisy image (use a lossless format such as PNG)")->required();
  // Checked by NoiseModel::validate (CLI11's range checks let NaN through).
  cmd->add_option("--sigma", model.sigma, "Gaussian sigma per channel (5)");
  cmd->add_option("--impulses", model.impulses,
                  "fraction of pixels with one channel set to 0 or max (0.04)");
  cmd->add_option("--seed", model.seed, "random seed (1)");
  cmd->footer(
      "Example:\n  aploop noise photo.png noisy.png --sigma 5 --impulses 0.04\n"
      "  aploop denoise image noisy.png clean.png --reference photo.png");
  cmd->callback([] {
    require_valid(model.validate());
    const OutputRules rules{{in}, false};
    check_output_file(out, rules);  // before the work: an input is never overwritten
    const cv::Mat image = read_image(in, cv::IMREAD_UNCHANGED);
    epf::NoiseModel m = model;
    m.high = image.depth() == CV_16U ? 65535.0 : image.depth() == CV_8U ? 255.0 : 1.0;
    const cv::Mat noisy = epf::add_noise(image, m);
    write_image(out, noisy, {}, rules);
    std::cerr << out << ": PSNR " << epf::psnr(image, noisy) << " dB against " << in << "\n";
  });
}

}  // namespace

APLOOP_COMMAND("noise", setup);

}  // namespace aploop::cli::cmd_noise
