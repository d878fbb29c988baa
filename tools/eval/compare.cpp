// trials.csv and the paired comparison of two runs (compare.h).
#include "tools/eval/compare.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

namespace hakobu::eval {

namespace {

const char* const kColumns =
    "trial,fault,success,pilot_said,failure,error_mm,error_deg,time_s,cycles,contacts,strokes,stroke_err_mm,"
    "stroke_err_deg,stand_err_mm,stand_err_deg,text";
constexpr std::size_t kNumColumns = 16;

std::string quoted(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"') q += '"';
    q += ch == '\n' || ch == '\r' ? ' ' : ch;
  }
  return q + "\"";
}

// Splits one CSV line (RFC 4180 quoting, no line breaks inside fields).
bool splitCsv(const std::string& line, std::vector<std::string>* out) {
  out->clear();
  std::string cur;
  bool in_quotes = false, was_quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (in_quotes) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (ch == '"') {
        in_quotes = false;
      } else {
        cur += ch;
      }
    } else if (ch == '"' && cur.empty() && !was_quoted) {
      in_quotes = was_quoted = true;
    } else if (ch == ',') {
      out->push_back(cur);
      cur.clear();
      was_quoted = false;
    } else if (was_quoted) {
      return false;   // text after a closing quote
    } else {
      cur += ch;
    }
  }
  if (in_quotes) return false;
  out->push_back(cur);
  return true;
}

bool toInt(const std::string& s, long lo, long hi, int* out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end || errno || v < lo || v > hi) return false;
  *out = static_cast<int>(v);
  return true;
}

bool toDouble(const std::string& s, double* out) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end) return false;
  *out = v;
  return true;
}

std::string percent(double x) {
  char b[16];
  std::snprintf(b, sizeof b, "%.1f", 100.0 * x);
  return b;
}

std::string rateLine(const char* tag, const TrialsFile& f, const std::vector<const TrialRow*>& rows) {
  int k = 0;
  for (const TrialRow* t : rows) k += t->success ? 1 : 0;
  const int n = static_cast<int>(rows.size());
  const Interval ci = wilsonInterval(k, n);
  std::ostringstream o;
  o << tag << " " << f.path << ": " << k << " of " << n << ", " << percent(n ? static_cast<double>(k) / n : 0.0)
    << " % (95 % interval " << percent(ci.lo) << "-" << percent(ci.hi) << " %)\n";
  if (!f.world.empty()) o << "  world: " << f.world << "\n";
  return o.str();
}

std::string trialList(const std::vector<int>& v) {
  std::ostringstream o;
  for (std::size_t i = 0; i < v.size() && i < 40; ++i) o << " " << v[i];
  if (v.size() > 40) o << " ...";
  return o.str();
}

// The final errors trial by trial: the median of B - A and a sign test on
// which run ended nearer (ties and trials without a number left out); a
// change shows in these long before the success rate moves.  Then the
// believed push's error split, RMS over the trials that pushed in both.
std::string pairedErrors(const std::vector<const TrialRow*>& ra, const std::vector<const TrialRow*>& rb) {
  std::ostringstream o;
  const char* names[2] = {"position", "angle"};
  const char* units[2] = {"mm", "deg"};
  o << "final error, trial by trial (B - A):";
  for (int k = 0; k < 2; ++k) {
    std::vector<double> d;
    int b_nearer = 0, a_nearer = 0;
    for (std::size_t i = 0; i < ra.size(); ++i) {
      const double ea = k == 0 ? ra[i]->error_mm : ra[i]->error_deg, eb = k == 0 ? rb[i]->error_mm : rb[i]->error_deg;
      if (!std::isfinite(ea) || !std::isfinite(eb)) continue;
      d.push_back(eb - ea);
      if (eb < ea) ++b_nearer;
      else if (ea < eb) ++a_nearer;
    }
    char b[200];
    if (d.empty()) {
      std::snprintf(b, sizeof b, "%s no trial with a number in both", k ? ";" : "");
    } else {
      std::snprintf(b, sizeof b, "%s %s median %+.2f %s, B nearer in %d and A in %d of %zu (sign test p = %.3g)",
                    k ? ";" : "", names[k], percentile(d, 0.5), units[k], b_nearer, a_nearer, d.size(),
                    mcnemarExactP(b_nearer, a_nearer));
    }
    o << b;
  }
  o << "\n";
  double s[2][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}};
  int n = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    if (ra[i]->strokes < 0 || rb[i]->strokes < 0) continue;
    ++n;
    const TrialRow* t[2] = {ra[i], rb[i]};
    for (int j = 0; j < 2; ++j) {
      s[j][0] += t[j]->stroke_err_mm * t[j]->stroke_err_mm;
      s[j][1] += t[j]->stroke_err_deg * t[j]->stroke_err_deg;
      s[j][2] += t[j]->stand_err_mm * t[j]->stand_err_mm;
      s[j][3] += t[j]->stand_err_deg * t[j]->stand_err_deg;
    }
  }
  if (n > 0) {
    auto rms = [n](double v) { return std::sqrt(v / n); };
    char b[260];
    std::snprintf(b, sizeof b,
                  "the believed push's error, RMS over the %d trials that pushed in both (A -> B): strokes %.0f mm, "
                  "%.1f deg -> %.0f mm, %.1f deg; while the box stood %.0f mm, %.1f deg -> %.0f mm, %.1f deg\n",
                  n, rms(s[0][0]), rms(s[0][1]), rms(s[1][0]), rms(s[1][1]), rms(s[0][2]), rms(s[0][3]), rms(s[1][2]),
                  rms(s[1][3]));
    o << b;
  }
  return o.str();
}

}  // namespace

Interval wilsonInterval(int k, int n, double z) {
  Interval r;
  if (n <= 0) return Interval{0.0, 1.0};
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / denom;
  r.lo = std::max(0.0, centre - half);
  r.hi = std::min(1.0, centre + half);
  return r;
}

double mcnemarExactP(int b, int c) {
  const int n = b + c, k = std::min(b, c);
  if (n <= 0) return 1.0;
  // 2 * P(X <= k), X ~ Binomial(n, 1/2), summed in logs (n may be large).
  double sum = 0.0;
  const double ln2n = n * std::log(2.0);
  for (int i = 0; i <= k; ++i)
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) - ln2n);
  return std::min(1.0, 2.0 * sum);
}

std::string trialsCsv(const SuiteResult& r, const SuiteOptions& o) {
  std::ostringstream out;
  out << "# hakobu eval trials\n";
  out << "# suite: " << suiteName(r.suite) << "\n";
  out << "# seed: " << o.seed << "\n";
  out << "# world: " << r.world << "\n";
  if (!o.command.empty()) out << "# command: " << o.command << "\n";
  out << kColumns << "\n";
  for (const TrialResult& t : r.results) {
    char nums[320];
    std::snprintf(nums, sizeof nums, "%.2f,%.3f,%.2f,%d,%d,%d,%.1f,%.2f,%.1f,%.2f", t.error_mm, t.error_deg, t.time_s,
                  t.cycles, t.approach_contacts, t.strokes, t.stroke_err_mm, t.stroke_err_deg, t.stand_err_mm,
                  t.stand_err_deg);
    out << t.index << "," << quoted(t.fault) << "," << (t.success ? 1 : 0) << ","
        << (t.hung ? "-" : t.pilot_success ? "success" : "failure") << "," << quoted(t.success ? "" : t.failure) << ","
        << nums << "," << quoted(t.text) << "\n";
  }
  return out.str();
}

bool readTrials(const std::string& path_in, TrialsFile* out, std::string* error) {
  std::string path = path_in;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) path += "/trials.csv";
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open (a run's trials.csv, written by `hakobu eval --report DIR`)";
    return false;
  }
  *out = TrialsFile();
  out->path = path_in;
  std::string line;
  int line_no = 0;
  bool have_header = false, have_seed = false;
  std::map<int, int> seen;   // trial index -> line
  std::vector<std::string> f;
  auto fail = [&](const std::string& what) {
    *error = path + ":" + std::to_string(line_no) + ": " + what;
    return false;
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] == '#') {
      const std::size_t colon = line.find(": ");
      if (colon == std::string::npos) continue;
      const std::string key = line.substr(2, colon - 2), value = line.substr(colon + 2);
      if (key == "suite") {
        Suite s;
        if (!parseSuite(value, &s)) return fail("suite '" + value + "': expected goto, push, pushto or faults");
        out->suite = value;
      } else if (key == "seed") {
        char* end = nullptr;
        const unsigned long long v = std::strtoull(value.c_str(), &end, 10);
        if (value.empty() || *end) return fail("seed '" + value + "': expected a non-negative integer");
        out->seed = v;
        have_seed = true;
      } else if (key == "world") {
        out->world = value;
      } else if (key == "command") {
        out->command = value;
      }
      continue;
    }
    if (!have_header) {
      if (line != kColumns) return fail("expected the header line \"" + std::string(kColumns) + "\"");
      have_header = true;
      continue;
    }
    if (!splitCsv(line, &f)) return fail("unbalanced quotes");
    if (f.size() != kNumColumns)
      return fail(std::to_string(f.size()) + " fields, expected " + std::to_string(kNumColumns));
    TrialRow t;
    int ok_flag = 0;
    if (!toInt(f[0], 0, 100000000, &t.index)) return fail("trial '" + f[0] + "': expected a trial number");
    if (!toInt(f[2], 0, 1, &ok_flag)) return fail("success '" + f[2] + "': expected 0 or 1");
    if (f[3] != "success" && f[3] != "failure" && f[3] != "-")
      return fail("pilot_said '" + f[3] + "': expected success, failure or -");
    const char* names[] = {"error_mm", "error_deg", "time_s"};
    double* dst[] = {&t.error_mm, &t.error_deg, &t.time_s};
    for (int i = 0; i < 3; ++i)
      if (!toDouble(f[5 + i], dst[i])) return fail(std::string(names[i]) + " '" + f[5 + i] + "': expected a number");
    if (!toInt(f[8], 0, 100000000, &t.cycles)) return fail("cycles '" + f[8] + "': expected a count");
    if (!toInt(f[9], 0, 100000000, &t.contacts)) return fail("contacts '" + f[9] + "': expected a count");
    if (!toInt(f[10], -1, 100000000, &t.strokes)) return fail("strokes '" + f[10] + "': expected a count or -1");
    const char* split_names[] = {"stroke_err_mm", "stroke_err_deg", "stand_err_mm", "stand_err_deg"};
    double* split[] = {&t.stroke_err_mm, &t.stroke_err_deg, &t.stand_err_mm, &t.stand_err_deg};
    for (int i = 0; i < 4; ++i)
      if (!toDouble(f[11 + i], split[i])) return fail(std::string(split_names[i]) + " '" + f[11 + i] + "': expected a number");
    if (seen.count(t.index)) return fail("trial " + f[0] + " again (first on line " + std::to_string(seen[t.index]) + ")");
    seen[t.index] = line_no;
    t.fault = f[1];
    t.success = ok_flag == 1;
    t.pilot_said = f[3];
    t.failure = f[4];
    t.text = f[15];
    out->rows.push_back(t);
  }
  if (out->suite.empty() || !have_seed) {
    *error = path + ": no '# suite:' and '# seed:' lines: not a trials.csv of hakobu eval";
    return false;
  }
  if (!have_header) {
    *error = path + ": no header line (\"" + std::string(kColumns) + "\")";
    return false;
  }
  std::sort(out->rows.begin(), out->rows.end(), [](const TrialRow& a, const TrialRow& b) { return a.index < b.index; });
  return true;
}

bool compareTrials(const TrialsFile& a, const TrialsFile& b, std::string* text, std::string* error) {
  if (a.suite != b.suite || a.seed != b.seed) {
    *error = "not the same trials: " + a.path + " is suite " + a.suite + " seed " + std::to_string(a.seed) + ", " +
             b.path + " is suite " + b.suite + " seed " + std::to_string(b.seed) +
             " (a paired comparison needs runs of one suite and seed)";
    return false;
  }
  std::map<int, const TrialRow*> in_b;
  for (const TrialRow& t : b.rows) in_b[t.index] = &t;
  std::vector<const TrialRow*> ra, rb;
  std::vector<int> lost, gained;
  for (const TrialRow& t : a.rows) {
    const auto it = in_b.find(t.index);
    if (it == in_b.end()) continue;
    ra.push_back(&t);
    rb.push_back(it->second);
    if (t.success && !it->second->success) lost.push_back(t.index);
    if (!t.success && it->second->success) gained.push_back(t.index);
  }
  if (ra.empty()) {
    *error = "no trial in both: " + a.path + " and " + b.path + " ran different trial numbers";
    return false;
  }
  std::ostringstream o;
  o << "suite " << a.suite << ", seed " << a.seed << ": " << ra.size() << " trials in both";
  if (ra.size() != a.rows.size() || rb.size() != b.rows.size())
    o << " (of " << a.rows.size() << " and " << b.rows.size() << ")";
  o << "\n" << rateLine("A", a, ra) << rateLine("B", b, rb);
  o << "B fails where A succeeded: " << lost.size() << (lost.empty() ? "" : " trials:") << trialList(lost) << "\n";
  o << "B succeeds where A failed: " << gained.size() << (gained.empty() ? "" : " trials:") << trialList(gained) << "\n";
  const int nb = static_cast<int>(lost.size()), nc = static_cast<int>(gained.size());
  const double p = mcnemarExactP(nb, nc);
  char line[200];
  if (nb + nc == 0) {
    std::snprintf(line, sizeof line, "every trial ended the same way in both runs\n");
  } else {
    std::snprintf(line, sizeof line, "McNemar's exact test on the %d trials that differ: p = %.3g: %s\n", nb + nc, p,
                  p < 0.05 ? "a split this uneven is unlikely by chance (p < 0.05)"
                           : "a split this uneven comes by chance often; not evidence of a change");
  }
  o << line;
  o << pairedErrors(ra, rb);
  *text = o.str();
  return true;
}

}  // namespace hakobu::eval
