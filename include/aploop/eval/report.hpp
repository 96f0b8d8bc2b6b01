#pragma once
// Evaluation outputs: the printed summary, summary.json (keys ate_rmse_m,
// final_displacement_m, path_length_m, drift_percent, scale, ...), a Markdown
// table, and PNG plots drawn with OpenCV (top view of both trajectories,
// error over distance).

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

#include "aploop/core/output.hpp"
#include "aploop/eval/metrics.hpp"

namespace aploop::eval {

std::string format_summary(const EvalResult& result);
std::string format_markdown(const EvalResult& result);
std::string format_json(const EvalResult& result);

cv::Mat plot_top_view(const EvalResult& result, int width = 800, int height = 800);
cv::Mat plot_error_over_distance(const EvalResult& result, int width = 900, int height = 450);

/// Writes summary.json, summary.md, top_view.png, error_over_distance.png
/// into the existing folder `dir`, for a caller that stages the folder
/// itself (StagedFolder::path(), as `vo run` does).
void write_report(const EvalResult& result, const std::filesystem::path& dir);

/// The same files as the folder `dir` of their own, all or nothing (a
/// StagedFolder: `rules` name the inputs and whether an earlier report may
/// be replaced).
void write_report_folder(const EvalResult& result, const std::filesystem::path& dir,
                         const OutputRules& rules = {});

}  // namespace aploop::eval
