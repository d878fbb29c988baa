// Is a change to the Pilot a change in its success rate, or chance?
//
// A suite's success rate over N randomised trials is a sample: 182 of 200
// is anything from 86 % to 94 % at 95 % confidence (wilsonInterval).  Two
// runs of the same suite and seed run the same trials (same boxes, starts,
// goals and noise seeds), so a change is best judged trial by trial: the
// trials that succeed in one run and fail in the other.  Under "no change"
// each of them is as likely to go one way as the other; McNemar's exact
// test gives the chance of a split at least this lopsided.
//
// The trials of a run travel as DIR/trials.csv (writeReport writes it):
// comment lines "# key: value" (suite, seed, world, command), a header
// line, then one row per trial.  readTrials names the file and line of
// anything it cannot read; compareTrials refuses runs of different suites
// or seeds (their trials are not the same trials).
#pragma once

#include <string>
#include <vector>

#include "tools/eval/eval.h"

namespace hakobu::eval {

struct Interval {
  double lo = 0.0, hi = 0.0;
};
// The Wilson score interval of a success rate of k in n (95 %: z = 1.96).
Interval wilsonInterval(int k, int n, double z = 1.96);
// McNemar's exact two-sided test: b trials went one way, c the other; the
// probability of a split at least as uneven if either way is equally
// likely (1 when b + c == 0).
double mcnemarExactP(int b, int c);

// One trial as trials.csv has it.
struct TrialRow {
  int index = 0;
  std::string fault;     // "" when none
  bool success = false;
  std::string pilot_said;   // "success", "failure" or "-" (hung)
  std::string failure;      // "" on success
  double error_mm = 0.0, error_deg = 0.0, time_s = 0.0;
  int cycles = 0, contacts = 0;
  int strokes = -1;
  double stroke_err_mm = 0.0, stroke_err_deg = 0.0, stand_err_mm = 0.0, stand_err_deg = 0.0;
  std::string text;
};

struct TrialsFile {
  std::string path;
  std::string suite, world, command;
  std::uint64_t seed = 0;
  std::vector<TrialRow> rows;   // in trial order
};

// The trials.csv text of a run.
std::string trialsCsv(const SuiteResult& r, const SuiteOptions& o);
// Reads path (a trials.csv, or a report directory holding one); false and
// a message naming the file (and line) on error.
bool readTrials(const std::string& path, TrialsFile* out, std::string* error);
// The comparison of run b against run a, as text; false and a message when
// the two are not runs of the same trials.
bool compareTrials(const TrialsFile& a, const TrialsFile& b, std::string* text, std::string* error);

}  // namespace hakobu::eval
