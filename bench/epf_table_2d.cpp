// epf_table_2d: the thesis's 2-D denoising table (RMSE, PSNR) regenerated on
// the 8 protocol photographs (bench/epf_protocol.hpp: Debian opencv-doc
// examples, 480x320, Gaussian sigma 5 + 4 % one-channel salt-and-pepper,
// fixed seeds), with the thesis's numbers beside ours.
//
// Rows: noisy input; reference EPF at the thesis's settings; the default EPF
// (default Options, nothing tuned); bilateral, Gaussian, median and NLM at the
// thesis's parameters AND each at its best parameters from a small sweep
// (one setting for all 8 photos, chosen by mean PSNR: an oracle in the
// peers' favour); cv::ximgproc::edgePreservingFilter (d = 10, tau = 10).
//
//   build/bench/epf_table_2d [--threads N] [--img-dir docs/img] [--no-images]
//
// Markdown goes to stdout, progress to stderr, example crops to
// <img-dir>/epf_2d_examples.png. Times are wall ms per 480x320 frame with
// N threads for every filter (OpenCV and EPF alike; default N = 1).

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/edgepreserving_filter.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/core/error.hpp"
#include "aploop/core/progress.hpp"
#include "aploop/epf/image.hpp"
#include "bench_cli.hpp"
#include "epf_protocol.hpp"

namespace {

namespace ab = aploop::bench;
using Filter = std::function<cv::Mat(const cv::Mat&)>;

struct Thesis {
  double berkeley_rmse, berkeley_psnr, coco_rmse, coco_psnr;
};
// ../shared/spec/results.md, EPF 2-D table (facts to print beside ours).
constexpr Thesis kThesisNoisy{17.95, 23.31, 17.31, 23.33};
constexpr Thesis kThesisEpf{7.06, 31.05, 7.89, 30.47};
constexpr Thesis kThesisBilateral{10.41, 27.75, 10.43, 28.01};
constexpr Thesis kThesisGaussian{14.59, 25.08, 15.69, 24.81};
constexpr Thesis kThesisMedian{14.04, 25.63, 14.91, 25.54};
constexpr Thesis kThesisNlm{11.40, 26.86, 12.28, 26.44};

struct Candidate {
  std::string params;
  Filter filter;
};

struct Row {
  std::string name;
  std::string params;
  ab::Score score;
  const Thesis* thesis = nullptr;
  bool is_peer = false;  // counts for "best peer"
};

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// Scores every candidate of a family; returns index of the best mean PSNR.
std::size_t sweep(const std::vector<ab::Photo>& photos, const std::vector<Candidate>& grid,
                  std::vector<ab::Score>& scores, aploop::Progress& progress) {
  std::size_t best = 0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    scores.push_back(ab::score_photos(photos, grid[i].filter, [&] { progress.advance(); }));
    if (scores[i].mean_psnr() > scores[best].mean_psnr()) best = i;
  }
  return best;
}

cv::Mat crop_x2(const cv::Mat& m, const cv::Rect& r) {
  cv::Mat big;
  // Nearest neighbour keeps single noisy pixels visible as they are.
  cv::resize(m(r), big, cv::Size(), 2, 2, cv::INTER_NEAREST);
  return big;
}

}  // namespace

int main(int argc, char** argv) try {
  int threads = 1;
  std::string img_dir = "docs/img";
  bool images = true;
  CLI::App app{
      "The thesis's 2-D denoising table (RMSE, PSNR) on the 8 protocol photos: the EPF and "
      "its peers, Markdown on stdout, example crops to <img-dir>/epf_2d_examples.png.",
      "epf_table_2d"};
  app.add_option("--threads", threads, "Threads for every filter (OpenCV and EPF alike)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--img-dir", img_dir, "Folder of the example figure")->capture_default_str();
  app.add_flag("--no-images{false}", images, "Write no figure");
  app.footer("example: epf_table_2d --img-dir docs/img > out/bench/epf_table_2d.md");
  if (const auto code = ab::parse_command_line(app, argc, argv)) return *code;
  cv::setNumThreads(threads);

  const auto photos = ab::load_protocol_photos();
  const int window = ab::thesis_window_2d(photos.front().original);

  aploop::epf::Options reference;
  reference.mode = aploop::epf::Mode::kReference;
  reference.window = {window};
  reference.tau = 10;
  reference.threads = threads;
  aploop::epf::Options improved;  // defaults: what a user gets without tuning
  improved.threads = threads;

  // The sweep grids (each includes the thesis's setting).
  std::vector<Candidate> median_grid, bilateral_grid, gaussian_grid, nlm_grid;
  for (int k : {3, 5}) {
    median_grid.push_back(
        {"k=" + std::to_string(k), [k](const cv::Mat& m) { return ab::peer_median(m, k); }});
  }
  for (double sc : {10.0, 20.0, 30.0, 50.0, 80.0, 110.0, 150.0, 200.0, 300.0}) {
    for (double ss : {1.0, 2.0, 3.0, 5.0}) {
      bilateral_grid.push_back({fmt("sc=%g", sc) + fmt(" ss=%g", ss), [sc, ss](const cv::Mat& m) {
                                  return ab::peer_bilateral(m, sc, ss);
                                }});
    }
  }
  for (int k : {3, 5}) {
    for (double s : {0.5, 0.8, 1.0, 1.5, 2.0}) {
      gaussian_grid.push_back({std::to_string(k) + "x" + std::to_string(k) + fmt(" s=%g", s),
                               [k, s](const cv::Mat& m) { return ab::peer_gaussian(m, s, k); }});
    }
  }
  for (float h : {3.0f, 5.0f, 7.0f, 10.0f, 12.0f, 15.0f}) {
    nlm_grid.push_back(
        {fmt("h=hc=%g", h), [h](const cv::Mat& m) { return ab::peer_nlm(m, h, h, 7, 21); }});
  }
  const std::size_t steps = photos.size() * (1 + 3 + median_grid.size() + bilateral_grid.size() +
                                             gaussian_grid.size() + nlm_grid.size());
  aploop::Progress progress("epf_table_2d", steps);
  auto tick = [&] { progress.advance(); };

  std::vector<Row> rows;
  rows.push_back({"noisy input", "",
                  ab::score_photos(
                      photos, [](const cv::Mat& m) { return m; }, tick),
                  &kThesisNoisy, false});
  cv::Mat example_reference, example_default;  // kept for the figure
  rows.push_back(
      {"reference EPF (thesis settings)", "k=" + std::to_string(window) + " tau=10",
       ab::score_photos(
           photos, [&](const cv::Mat& m) { return aploop::epf::denoise_image(m, reference); },
           tick),
       &kThesisEpf, false});
  rows.push_back(
      {"**default EPF** (improved, untuned)", "Options{}",
       ab::score_photos(
           photos, [&](const cv::Mat& m) { return aploop::epf::denoise_image(m, improved); }, tick),
       &kThesisEpf, false});

  struct Family {
    const char* name;
    std::vector<Candidate>* grid;
    std::size_t thesis_index;
    const Thesis* thesis;
  };
  const Family families[] = {
      {"bilateral", &bilateral_grid, 5 * 4 + 3, &kThesisBilateral},  // sc=110 ss=5
      {"Gaussian", &gaussian_grid, 5 + 4, &kThesisGaussian},         // 5x5 s=2
      {"median", &median_grid, 0, &kThesisMedian},                   // 3x3
      {"NLM", &nlm_grid, 2, &kThesisNlm},                            // h=7
  };
  std::vector<std::string> grid_text;
  for (const auto& f : families) {
    std::vector<ab::Score> scores;
    const std::size_t best = sweep(photos, *f.grid, scores, progress);
    rows.push_back({std::string(f.name) + " (thesis parameters)", (*f.grid)[f.thesis_index].params,
                    scores[f.thesis_index], f.thesis, true});
    rows.push_back({std::string(f.name) + " (best of sweep)", (*f.grid)[best].params, scores[best],
                    nullptr, true});
    std::string g = std::string(f.name) + ": ";
    for (std::size_t i = 0; i < f.grid->size(); ++i) {
      g += (i ? ", " : "") + (*f.grid)[i].params + fmt(" %.2f", scores[i].mean_psnr());
    }
    grid_text.push_back(g);
  }
  rows.push_back({"cv::ximgproc::edgePreservingFilter", "d=10 tau=10",
                  ab::score_photos(
                      photos,
                      [](const cv::Mat& m) {
                        cv::Mat out;
                        cv::ximgproc::edgePreservingFilter(m, out, 10, 10);
                        return out;
                      },
                      tick),
                  nullptr, true});
  progress.finish();

  // ---- the table ----
  std::printf("## 2-D denoising: 8 opencv-doc photos, 480x320, sigma 5 + 4 %% one-channel s&p\n\n");
  std::printf("Photos: ");
  for (const auto& f : ab::protocol_photo_files()) std::printf("%s ", f.c_str());
  std::printf(
      "(from %s, INTER_AREA to 480x320).\nMeans over the 8 photos (RMSE and PSNR averaged "
      "per photo); time = wall ms per frame, %d thread(s). Thesis = Berkeley / COCO.\n\n",
      ab::opencv_data_dir().c_str(), threads);
  std::printf(
      "| filter | parameters | RMSE | PSNR [dB] | thesis RMSE (B/C) | thesis PSNR (B/C) | ms/frame "
      "|\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  const Row* best_peer = nullptr;
  const Row* default_epf = &rows[2];
  for (const auto& r : rows) {
    std::string t_rmse = "—", t_psnr = "—";
    if (r.thesis) {
      t_rmse = fmt("%.2f", r.thesis->berkeley_rmse) + " / " + fmt("%.2f", r.thesis->coco_rmse);
      t_psnr = fmt("%.2f", r.thesis->berkeley_psnr) + " / " + fmt("%.2f", r.thesis->coco_psnr);
    }
    const std::string ms = &r == &rows.front() ? "—" : fmt("%.1f", r.score.mean_ms());
    std::printf("| %s | %s | %.2f | %.2f | %s | %s | %s |\n", r.name.c_str(), r.params.c_str(),
                r.score.mean_rmse(), r.score.mean_psnr(), t_rmse.c_str(), t_psnr.c_str(),
                ms.c_str());
    if (r.is_peer && (!best_peer || r.score.mean_psnr() > best_peer->score.mean_psnr())) {
      best_peer = &r;
    }
  }
  const double margin = default_epf->score.mean_psnr() - best_peer->score.mean_psnr();
  std::printf(
      "\nMargin default EPF − best peer (%s, %s): **%+.2f dB** mean PSNR (goal: ≥ +1 dB); "
      "reference EPF − best peer: %+.2f dB.\n",
      best_peer->name.c_str(), best_peer->params.c_str(), margin,
      rows[1].score.mean_psnr() - best_peer->score.mean_psnr());

  std::printf("\n### PSNR per photo [dB]\n\n| filter |");
  for (const auto& p : photos) std::printf(" %s |", p.name.c_str());
  std::printf("\n|---|");
  for (std::size_t i = 0; i < photos.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (const auto& r : rows) {
    std::printf("| %s %s |", r.name.c_str(), r.params.c_str());
    for (double v : r.score.psnr) std::printf(" %.2f |", v);
    std::printf("\n");
  }
  std::printf("\n### RMSE per photo\n\n| filter |");
  for (const auto& p : photos) std::printf(" %s |", p.name.c_str());
  std::printf("\n|---|");
  for (std::size_t i = 0; i < photos.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (const auto& r : rows) {
    std::printf("| %s %s |", r.name.c_str(), r.params.c_str());
    for (double v : r.score.rmse) std::printf(" %.2f |", v);
    std::printf("\n");
  }
  std::printf("\n### Sweep grids (parameter, mean PSNR [dB])\n\n");
  for (const auto& g : grid_text) std::printf("- %s\n", g.c_str());
  std::printf(
      "- bilateral diameter: OpenCV's rule from sigma_space (d=-1 → 2·round(1.5·ss)+1); "
      "NLM template 7, search 21; borders BORDER_REFLECT_101.\n");

  // ---- the example figure ----
  if (images) {
    // Crops where edges, texture and flat areas meet (chosen once, fixed).
    struct Crop {
      const char* photo;
      cv::Rect rect;
    };
    const Crop crops[] = {{"butterfly", {180, 100, 120, 120}},
                          {"fruits", {220, 120, 120, 120}},
                          {"building", {200, 60, 120, 120}}};
    std::vector<cv::Mat> lines;
    for (const auto& c : crops) {
      const ab::Photo* p = nullptr;
      for (const auto& q : photos) {
        if (q.name == c.photo) p = &q;
      }
      if (!p) continue;
      const cv::Mat def = aploop::epf::denoise_image(p->noisy, improved);
      const cv::Mat ref = aploop::epf::denoise_image(p->noisy, reference);
      const cv::Mat med = ab::peer_median(p->noisy, 3);
      auto tile = [&](const cv::Mat& m, const std::string& label) {
        const std::string text =
            label + (m.data == p->original.data ? "" : fmt(" %.1f dB", ab::psnr(p->original, m)));
        return ab::labelled(crop_x2(m, c.rect), text);
      };
      std::vector<cv::Mat> tiles = {tile(p->original, std::string(c.photo) + " original"),
                                    tile(p->noisy, "noisy"), tile(def, "default EPF"),
                                    tile(med, "median 3x3"), tile(ref, "reference EPF")};
      cv::Mat line;
      cv::hconcat(tiles, line);
      lines.push_back(line);
    }
    cv::Mat figure;
    cv::vconcat(lines, figure);
    const auto path = std::filesystem::path(img_dir) / "epf_2d_examples.png";
    ab::write_png(path, figure);
    std::printf("\nExample crops (2x, nearest): `%s`\n", path.c_str());
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "epf_table_2d: error: %s\n", e.what());
  return 2;
}
