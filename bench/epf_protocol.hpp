#pragma once
// The thesis's EPF experiment protocols (../shared/spec/epf.md), shared by the
// bench/ programs so that every table is measured on exactly the same data:
//  - 2-D: 8 photographs from Debian's opencv-doc examples, resized to 480x320,
//    Gaussian noise sigma 5 on every channel + salt-and-pepper on one random
//    channel of 4 % of the pixels, fixed seed per image;
//  - 1-D: three 1000-sample signals x three noises, fixed seeds per trial;
//  - metrics: RMSE over all channels and samples, PSNR = 20 log10(max(original)/RMSE);
//  - 1-D peers (Gaussian, bilateral, median) with mirrored borders. The 2-D
//    peers are OpenCV's own filters (cv::GaussianBlur, cv::bilateralFilter,
//    cv::medianBlur, cv::fastNlMeansDenoisingColored), see peer_* below.
//
// Random numbers: std::mt19937 is fully specified by the standard, the
// std::*_distribution classes are not; so the uniform and normal variates
// are derived here from raw mt19937 output (Box-Muller) and the data are
// identical with every standard library.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <opencv2/core/mat.hpp>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace aploop::bench {

// ---------------------------------------------------------------- random ---

/// Uniform in [0, 1) from one mt19937 draw.
double uniform01(std::mt19937& rng);
/// Standard normal variate (Box-Muller on two mt19937 draws, no caching so a
/// draw consumes a fixed number of engine outputs).
double normal01(std::mt19937& rng);
/// Uniform integer in [0, n) (n > 0), unbiased (rejection).
std::uint32_t uniform_index(std::mt19937& rng, std::uint32_t n);
/// `count` distinct indices in [0, n), in increasing order (partial Fisher-Yates).
std::vector<std::uint32_t> choose_distinct(std::mt19937& rng, std::uint32_t n, std::uint32_t count);

// -------------------------------------------------------------------- 2-D ---

inline constexpr int kPhotoWidth = 480;
inline constexpr int kPhotoHeight = 320;
inline constexpr double kNoiseSigma2d = 5.0;        ///< Gaussian noise per channel.
inline constexpr double kImpulseFraction2d = 0.04;  ///< Pixels with one salt/pepper channel.

/// Folder of the opencv-doc example images; $APLOOP_OPENCV_DATA overrides it.
std::filesystem::path opencv_data_dir();

/// The 8 protocol photographs (file names in the opencv-doc data folder).
const std::vector<std::string>& protocol_photo_files();

struct Photo {
  std::string name;    ///< File name without extension, e.g. "baboon".
  cv::Mat original;    ///< CV_8UC3 (BGR), 480x320.
  cv::Mat noisy;       ///< original + protocol noise, CV_8UC3.
  std::uint32_t seed;  ///< Seed of the noise.
};

/// Loads, resizes (INTER_AREA) and corrupts the 8 photos. Throws aploop::Error
/// naming the file if one cannot be read (install the opencv-doc package).
/// Other sizes than 480x320 are for the speed programs (same seeds).
std::vector<Photo> load_protocol_photos(cv::Size size = {kPhotoWidth, kPhotoHeight});

/// The 2-D noise model: Gaussian sigma on every channel of every pixel (result
/// rounded and saturated to 8 bit), then exactly round(fraction * pixels)
/// distinct pixels get one random channel set to 0 or 255 (equally likely).
cv::Mat add_protocol_noise(const cv::Mat& image8, std::uint32_t seed, double sigma = kNoiseSigma2d,
                           double impulse_fraction = kImpulseFraction2d);

/// RMSE over all channels and pixels (any depth, same size and type).
double rmse(const cv::Mat& original, const cv::Mat& filtered);
/// 20 log10(max(original) / RMSE); +inf when identical.
double psnr(const cv::Mat& original, const cv::Mat& filtered);

/// EPF window of the thesis's 2-D protocol: image size / 150, at least 10.
int thesis_window_2d(const cv::Mat& image);

// 2-D peers at the thesis's settings (the spec's "Experiment protocols").
// OpenCV's implementations are used for 2-D on purpose: they are what a
// reader would compare against, and they are well optimised.
cv::Mat peer_gaussian(const cv::Mat& in, double sigma = 2.0, int ksize = 5);
/// d = -1 lets OpenCV derive the diameter from sigma_space (2*round(1.5 s)+1).
cv::Mat peer_bilateral(const cv::Mat& in, double sigma_colour = 110, double sigma_space = 5,
                       int d = -1);
cv::Mat peer_median(const cv::Mat& in, int ksize = 3);
#if APLOOP_HAVE_OPENCV_PHOTO
/// Needs OpenCV's optional photo module (bench/epf.cmake).
cv::Mat peer_nlm(const cv::Mat& in, float h = 7, float h_colour = 7, int template_size = 7,
                 int search_size = 21);
#endif

// -------------------------------------------------------------------- 1-D ---

enum class Signal1d { kAlternating, kSawtooth, kSinusoid };
enum class Noise1d { kGauss, kSaltPepper, kBoth };

inline constexpr std::size_t kSignalLength = 1000;
inline constexpr double kNoiseSigma1d = 10.0;
inline constexpr double kImpulseFraction1d = 0.05;

/// Amplitudes and impulse levels of one 1-D signal. The thesis gives none;
/// the values in signal_spec() are chosen so that the un-denoised rows match
/// its "No denoising" rows (see bench/epf_table_1d.cpp and docs/benchmarks.md).
struct SignalSpec {
  const char* name;
  double low;           ///< Signal minimum (alternating: f_min).
  double high;          ///< Signal maximum (alternating: f_max).
  double impulse_low;   ///< Pepper value.
  double impulse_high;  ///< Salt value.
};
const SignalSpec& signal_spec(Signal1d signal);
const char* noise_name(Noise1d noise);

/// The clean signal: alternating line (switches between low and high every
/// 100 samples), sawtooth x - floor_100(x) scaled to [low, high) (period 100),
/// sinusoid sin(2 pi x / 250) scaled to [low, high].
std::vector<double> make_signal(Signal1d signal, std::size_t n = kSignalLength);

/// Gaussian sigma (kGauss, kBoth) on every sample, then (kSaltPepper, kBoth)
/// exactly round(fraction * n) distinct samples set to impulse_low or
/// impulse_high (equally likely). No clipping: the 1-D data are real-valued.
std::vector<double> add_noise_1d(std::span<const double> clean, Signal1d signal, Noise1d noise,
                                 std::mt19937& rng, double sigma = kNoiseSigma1d,
                                 double impulse_fraction = kImpulseFraction1d);

double rmse(std::span<const double> original, std::span<const double> filtered);
double psnr(std::span<const double> original, std::span<const double> filtered);

/// Mirrored index for borders: reflect without repeating the edge sample
/// (... c b | a b c ... | ... x y z | y x ...), OpenCV's BORDER_REFLECT_101.
std::ptrdiff_t mirror_index(std::ptrdiff_t i, std::ptrdiff_t n);

// 1-D peers at the thesis's settings, written out here (OpenCV's filters are
// 2-D; a 1 x n Mat would work but hides the border rule and the bilateral
// window). All use mirror_index() at the borders.
/// Normalised Gaussian kernel of `ksize` taps (odd) and `sigma`.
std::vector<double> peer_gaussian_1d(std::span<const double> x, int ksize = 7, double sigma = 3);
/// Bilateral: weight exp(-r^2/(2 s_s^2)) * exp(-(x_r - x_0)^2/(2 s_c^2)) over
/// |r| <= radius; radius < 0 = OpenCV's rule round(1.5 * sigma_space).
std::vector<double> peer_bilateral_1d(std::span<const double> x, double sigma_colour = 30,
                                      double sigma_space = 30, int radius = -1);
/// Running median of `ksize` samples (odd).
std::vector<double> peer_median_1d(std::span<const double> x, int ksize = 9);

// ------------------------------------------------------------- scoring ---

/// Per-photo RMSE, PSNR and wall time of one filter on the protocol photos.
struct Score {
  std::vector<double> rmse, psnr, ms;
  [[nodiscard]] double mean_rmse() const;
  [[nodiscard]] double mean_psnr() const;
  [[nodiscard]] double mean_ms() const;
};

/// Runs `filter` on every photo's noisy image and scores it against the
/// original; `on_done` (may be empty) is called after each photo.
Score score_photos(const std::vector<Photo>& photos,
                   const std::function<cv::Mat(const cv::Mat&)>& filter,
                   const std::function<void()>& on_done = {});

// ------------------------------------------------------------- figures ---

/// Writes a PNG atomically (aploop::write_atomically), creating the folder.
void write_png(const std::filesystem::path& path, const cv::Mat& image);

/// `image` (8-bit, 1 or 3 channels) as BGR with `text` on a white strip above.
cv::Mat labelled(const cv::Mat& image, const std::string& text, int strip = 28);

// ------------------------------------------------------------------ timing ---

// Wall time: aploop::Stopwatch (aploop/core/stopwatch.hpp).

/// Process CPU time in ms (all threads): on the shared machine wall time
/// includes waiting for a core, CPU time does not.
double process_cpu_ms();

/// Arithmetic mean (0 for an empty vector). Medians: aploop::median.
double mean_of(const std::vector<double>& values);

}  // namespace aploop::bench
