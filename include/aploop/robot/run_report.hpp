#pragma once
// The run summary of `aploop robot run`: per node steps, CPU time and share
// of one core, deadline misses and latency p50/p99 (from the node's recorded
// stamps), per edge the drops, and every fault. As a text table and as JSON.

#include <string>
#include <vector>

#include "aploop/robot/run_summary.hpp"

namespace aploop::robot {

/// A fixed-width table, one node per line, then edges with drops and faults.
std::string format_run_summary(const RunSummary& summary);
/// From the moment a frame is available to the graph (the camera node's
/// record: exposure + readout, or the simulator's rendering) to the first
/// motor command computed from it, per frame: what a robot with a real
/// camera adds after the camera itself. Pairs the first `camera` node's and
/// the first `motors` node's records by stamp; empty without both.
std::vector<double> frame_to_motor_latencies(const RunSummary& summary);
/// One stage of the exposure -> motor command latency: from the record of
/// one node to the next one's on the camera's path (camera, epf, evo,
/// evo_ekf, motors, by kind; those without records are skipped), per frame
/// that reached both, paired by its exposure stamp. The first stage is
/// "exposure -> camera" (the camera node's own record).
struct LatencyStage {
  std::string from, to;  ///< Node names ("exposure" for the first stage).
  std::vector<double> seconds;
};
std::vector<LatencyStage> latency_stages(const RunSummary& summary);
/// One line per injected fault (`--faults`): "injected: imu-nan at 4 s ->
/// <source> at <t> s: <what>; ..." with the faults reported from its time
/// until the next injection (the detection and the safe reaction), or "->
/// nothing reported". Empty without injected faults.
std::string format_injected_faults(const RunSummary& summary);
/// One line: "faults: N (H handled, F fatal); first: <source>: <what>" (also
/// in flight.txt, so a flight's figures say when a safe reaction shaped them).
std::string format_fault_count(const RunSummary& summary);
/// The same figures as JSON ("format": "aploop-robot-run 1").
std::string run_summary_json(const RunSummary& summary);

}  // namespace aploop::robot
