// What the command line prints besides runs: --check results, diagnostics, lists.
#pragma once

#include <string>
#include <vector>

#include "snake/config/gait_loader.hpp"
#include "snake/config/script_loader.hpp"
#include "snake/model/robot_model.hpp"

namespace snake::app {

/// `--list-gaits`: one line per gait.
void print_gait_list(const GaitLibrary& library);

/// `--describe-gait`: description, parameters with ranges, and the pre-flight check on `robot`.
void print_gait_description(GaitSpec gait, const RobotModel& robot);
/// --describe-gait for a sequence: its parameters, phases and pre-flight; whether it passed.
bool print_sequence_description(const SequenceSpec& spec, const RobotModel& robot);

/// `--check FILE...`: diagnostics for each file, scripts and keymaps checked against `target`
/// (the run they would drive); returns 0 when all are clean, else 2.
int check_files(const std::vector<std::string>& paths, const RunTarget& target);

/// Prints diagnostics to stderr, one per line.
void print_diagnostics(const Diagnostics& diags);

}  // namespace snake::app
