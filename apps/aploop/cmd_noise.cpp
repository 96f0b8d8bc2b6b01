// aploop noise: corrupts an image with the thesis's noise model, so a
// denoiser can be judged against the clean original (aploop denoise image
// --reference).
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "aploop/core/error.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/epf/noise_model.hpp"
#include "command.hpp"

namespace aploop::cli {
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
    const cv::Mat image = cv::imread(in, cv::IMREAD_UNCHANGED);
    if (image.empty()) throw Error(in + ": cannot read as an image");
    epf::NoiseModel m = model;
    m.high = image.depth() == CV_16U ? 65535.0 : image.depth() == CV_8U ? 255.0 : 1.0;
    const cv::Mat noisy = epf::add_noise(image, m);
    write_atomically(out, [&](const std::filesystem::path& tmp) {
      if (!cv::imwrite(tmp.string(), noisy)) throw Error(out + ": cannot write image");
    });
    std::cerr << out << ": PSNR " << epf::psnr(image, noisy) << " dB against " << in << "\n";
  });
}

}  // namespace

APLOOP_COMMAND("noise", setup);

}  // namespace aploop::cli
