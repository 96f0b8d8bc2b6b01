// aploop eval: trajectory metrics of an estimate against ground truth.
#include <iostream>
#include <memory>

#include "aploop/core/error.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/eval/metrics.hpp"
#include "aploop/eval/report.hpp"
#include "aploop/eval/trajectory.hpp"
#include "command.hpp"

namespace aploop::cli::cmd_eval {
namespace {

struct EvalArgs {
  std::string gt, est, align = "se3", out;
  double max_dt = 0.02, offset = 0.0;
  bool overwrite = false;
};

void setup_eval(CLI::App& app, aploop::cli::Context& ctx) {
  auto args = std::make_shared<EvalArgs>();
  auto* cmd =
      app.add_subcommand("eval", "Evaluate a trajectory against ground truth (ATE, RPE, drift)");
  cmd->footer(
      "Ground truth and estimate may be TUM files (t x y z qx qy qz qw, seconds), EuRoC\n"
      "ground-truth CSVs or EuRoC dataset folders.\n"
      "Example: aploop eval --gt out/indoor --est out/indoor/groundtruth.tum --align sim3 --out "
      "out/eval");
  cmd->add_option("--gt", args->gt, "Ground truth: TUM file, EuRoC CSV or dataset folder")
      ->required();
  cmd->add_option("--est", args->est, "Estimate: TUM file or EuRoC CSV")->required();
  cmd->add_option("--align", args->align, "Alignment: se3, sim3 (monocular), posyaw (VIO) or none")
      ->capture_default_str();
  cmd->add_option("--max-dt", args->max_dt, "Time association tolerance [s]")
      ->capture_default_str();
  cmd->add_option("--offset", args->offset, "Added to the estimate's stamps [s]")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Write summary.json, summary.md and PNG plots here");
  cmd->add_flag("--overwrite", args->overwrite, "Replace an --out folder that aploop wrote");
  cmd->callback([args, &ctx]() {
    aploop::eval::EvalOptions options;
    options.alignment = aploop::eval::parse_alignment(args->align);
    options.max_time_difference = args->max_dt;
    options.time_offset = args->offset;
    aploop::require_valid(options.validate());
    const aploop::OutputRules rules{{args->gt, args->est}, args->overwrite};
    if (!args->out.empty()) aploop::check_output_folder(args->out, rules);  // before the work
    const auto gt = aploop::eval::read_trajectory(args->gt);
    const auto est = aploop::eval::read_trajectory(args->est);
    aploop::eval::EvalResult result;
    try {
      result = aploop::eval::evaluate(gt, est, options);
    } catch (const aploop::Error& e) {
      // What the data cannot give (a scale from a point): name the estimate.
      throw aploop::Error(args->est + ": " + e.what());
    }
    if (result.status != aploop::eval::EvalStatus::ok) {
      std::cerr << "aploop eval: " << result.message << "\n";
      ctx.exit_code = aploop::cli::kExitNegative;
      return;
    }
    std::cout << aploop::eval::format_summary(result);
    if (!args->out.empty()) {
      aploop::eval::write_report_folder(result, args->out, rules);
      std::cout << "wrote " << args->out
                << "/{summary.json,summary.md,top_view.png,error_over_distance.png}\n";
    }
  });
}

}  // namespace

APLOOP_COMMAND("eval", setup_eval);

}  // namespace aploop::cli::cmd_eval
