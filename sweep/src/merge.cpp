#include "omnisim/sweep/merge.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "omnisim/config/input_error.h"
#include "omnisim/sweep/sweep_folder.h"

namespace omnisim::sweep {
namespace {

namespace fs = std::filesystem;
using config::InputError;

// The fields of the CSV line at text[*at...], moving *at past its line end.
std::vector<std::string> CsvLine(const std::string& text, std::size_t* at) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  std::size_t i = *at;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c == '\n') {
      ++i;
      break;
    } else {
      fields.back() += c;
    }
  }
  *at = i;
  return fields;
}

struct JobMetrics {
  std::string seed;
  std::vector<std::pair<std::string, std::string>> values;  // name, text as written
};

// metrics.json as runner::MetricsJson writes it: {"scenario": "...", "seed": N, "metrics":
// {"name": value, ...}, ...}. A small reader of that shape (strings without escapes other than
// \" and \\, numbers, null), fast enough for 10,000 files.
class MetricsReader {
 public:
  MetricsReader(const std::string& text, const std::string& file) : t_(text), file_(file) {}

  JobMetrics Read() {
    JobMetrics m;
    Expect('{');
    bool first = true;
    while (!Peek('}')) {
      if (!first) Expect(',');
      first = false;
      const std::string key = String();
      Expect(':');
      if (key == "metrics") {
        Expect('{');
        bool f = true;
        while (!Peek('}')) {
          if (!f) Expect(',');
          f = false;
          std::string name = String();
          Expect(':');
          m.values.emplace_back(std::move(name), Scalar());
        }
        Expect('}');
      } else if (key == "seed") {
        m.seed = Scalar();
      } else {
        Skip();
      }
    }
    Expect('}');
    return m;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    int line = 1;
    for (std::size_t i = 0; i < at_ && i < t_.size(); ++i) line += t_[i] == '\n';
    throw InputError(file_, line, "", "not a metrics.json of omnisim run: " + what);
  }
  void Space() {
    while (at_ < t_.size() && (t_[at_] == ' ' || t_[at_] == '\n' || t_[at_] == '\t' || t_[at_] == '\r')) ++at_;
  }
  bool Peek(char c) {
    Space();
    return at_ < t_.size() && t_[at_] == c;
  }
  void Expect(char c) {
    if (!Peek(c)) Fail(std::string("expected '") + c + "'");
    ++at_;
  }
  std::string String() {
    Expect('"');
    std::string s;
    while (at_ < t_.size() && t_[at_] != '"') {
      if (t_[at_] == '\\' && at_ + 1 < t_.size()) ++at_;
      s += t_[at_++];
    }
    if (at_ >= t_.size()) Fail("a string does not end");
    ++at_;
    return s;
  }
  std::string Scalar() {
    Space();
    const std::size_t from = at_;
    while (at_ < t_.size() && t_[at_] != '\0' && std::strchr(",}] \n\t\r", t_[at_]) == nullptr) ++at_;
    if (at_ == from) Fail("expected a value");
    std::string v = t_.substr(from, at_ - from);
    return v == "null" ? std::string() : v;
  }
  // Any value (a string, a number, a list or a mapping of them).
  void Skip() {
    Space();
    if (Peek('"')) {
      String();
    } else if (Peek('[') || Peek('{')) {
      const char open = t_[at_], close = open == '[' ? ']' : '}';
      ++at_;
      bool first = true;
      while (!Peek(close)) {
        if (!first) Expect(',');
        first = false;
        if (open == '{') {
          String();
          Expect(':');
        }
        Skip();
      }
      ++at_;
    } else {
      Scalar();
    }
  }

  const std::string& t_;
  const std::string& file_;
  std::size_t at_ = 0;
};

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

// The regularized incomplete beta function I_x(a, b) (continued fraction, Numerical Recipes'
// betacf, Lentz's method).
double BetaFraction(double a, double b, double x) {
  const double tiny = 1e-300;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 300; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a - 1.0 + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + 1.0 + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < 1e-15) break;
  }
  return h;
}

double IncompleteBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaFraction(a, b, x) / a;
  return 1.0 - front * BetaFraction(b, a, 1.0 - x) / b;
}

}  // namespace

bool IsWallClockMetric(const std::string& name) {
  return name.rfind("timing.", 0) == 0 || name.find("time_ms") != std::string::npos ||
         name.find("landmarks_ms") != std::string::npos;
}

double StudentT975(int df) {
  // P(T > t) = I_{df / (df + t^2)}(df / 2, 1 / 2) / 2; solve P(T > t) = 0.025 by bisection.
  const double v = df;
  double lo = 0.0, hi = 1e4;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double upper = 0.5 * IncompleteBeta(v / 2.0, 0.5, v / (v + mid * mid));
    if (upper > 0.025) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

MergeResult MergeSweep(const std::string& dir, const MergeOptions& options) {
  const fs::path root(dir);
  const std::optional<std::string> plan = ReadWholeFile(root / "jobs.csv");
  if (!plan) throw InputError(dir, 0, "", "not a sweep folder: it has no jobs.csv (omnisim sweep writes it)");
  std::size_t at = 0;
  const std::vector<std::string> header = CsvLine(*plan, &at);
  if (header.size() < 3 || header[0] != "job" || header[1] != "cell" || header[2] != "seed") {
    throw InputError((root / "jobs.csv").string(), 1, "", "must start with the columns job,cell,seed");
  }
  const std::vector<std::string> axes(header.begin() + 3, header.end());
  std::vector<std::vector<std::string>> rows;
  int line = 1;
  while (at < plan->size()) {
    ++line;
    rows.push_back(CsvLine(*plan, &at));
    if (rows.back().size() != header.size()) {
      throw InputError((root / "jobs.csv").string(), line, "",
                       "has " + std::to_string(rows.back().size()) + " fields, the header " +
                           std::to_string(header.size()));
    }
  }

  MergeResult result;
  result.jobs = rows.size();
  std::vector<std::optional<JobMetrics>> metrics(rows.size());
  std::set<std::string> names;
  for (std::size_t j = 0; j < rows.size(); ++j) {
    const fs::path file = root / "jobs" / rows[j][0] / "out" / "metrics.json";
    const std::optional<std::string> text = ReadWholeFile(file);
    if (!text) continue;
    metrics[j] = MetricsReader(*text, file.string()).Read();
    ++result.with_output;
    for (const auto& [name, value] : metrics[j]->values) {
      if (!(options.no_wall_clock && IsWallClockMetric(name))) names.insert(name);
    }
  }
  const std::vector<std::string> columns(names.begin(), names.end());
  std::unordered_map<std::string, std::size_t> column_of;
  for (std::size_t c = 0; c < columns.size(); ++c) column_of[columns[c]] = c;
  result.metrics = columns.size();

  // sweep.csv
  std::string csv = "job,cell,seed";
  for (const std::string& a : axes) csv += "," + CsvField(a);
  csv += ",status";
  for (const std::string& c : columns) csv += "," + CsvField(c);
  csv += "\n";
  // Per cell (in order of first appearance) and metric: the finite values.
  std::vector<std::string> cell_order;
  std::map<std::string, std::size_t> cell_index;
  std::vector<std::size_t> cell_first_row;
  std::vector<std::vector<std::vector<double>>> samples;  // [cell][metric]
  for (std::size_t j = 0; j < rows.size(); ++j) {
    const std::vector<std::string>& row = rows[j];
    const auto [it, fresh] = cell_index.emplace(row[1], cell_order.size());
    if (fresh) {
      cell_order.push_back(row[1]);
      cell_first_row.push_back(j);
      samples.emplace_back(columns.size());
    }
    std::vector<std::string> values(columns.size());
    if (metrics[j]) {
      for (const auto& [name, value] : metrics[j]->values) {
        const auto c = column_of.find(name);
        if (c == column_of.end()) continue;
        values[c->second] = value;
        if (value.empty()) continue;
        char* end = nullptr;
        const double x = std::strtod(value.c_str(), &end);
        if (end != value.c_str() && std::isfinite(x)) samples[it->second][c->second].push_back(x);
      }
    }
    (csv += row[0]) += ',';
    (csv += row[1]) += ',';
    csv += metrics[j] && !metrics[j]->seed.empty() ? metrics[j]->seed : row[2];
    for (std::size_t a = 3; a < row.size(); ++a) (csv += ',') += CsvField(row[a]);
    csv += metrics[j] ? ",ok" : ",missing";
    for (const std::string& v : values) (csv += ',') += v;
    csv += '\n';
  }
  result.cells = cell_order.size();

  // summary.csv
  std::string summary = "cell";
  for (const std::string& a : axes) summary += "," + CsvField(a);
  summary += ",metric,count,mean,std,ci95_low,ci95_high,min,max\n";
  std::map<int, double> t975;
  for (std::size_t c = 0; c < cell_order.size(); ++c) {
    std::string prefix = cell_order[c];
    for (std::size_t a = 3; a < rows[cell_first_row[c]].size(); ++a) prefix += "," + CsvField(rows[cell_first_row[c]][a]);
    for (std::size_t m = 0; m < columns.size(); ++m) {
      const std::vector<double>& x = samples[c][m];
      ((((summary += prefix) += ',') += CsvField(columns[m])) += ',') += std::to_string(x.size());
      if (x.empty()) {
        summary += ",,,,,,\n";
        continue;
      }
      double sum = 0.0;
      for (double v : x) sum += v;
      const double n = static_cast<double>(x.size());
      const double mean = sum / n;
      const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
      if (x.size() == 1) {
        summary += "," + Num(mean) + ",,,," + Num(*lo) + "," + Num(*hi) + "\n";
        continue;
      }
      double ss = 0.0;
      for (double v : x) ss += (v - mean) * (v - mean);
      const double sd = std::sqrt(ss / (n - 1.0));
      const int df = static_cast<int>(x.size()) - 1;
      auto t = t975.find(df);
      if (t == t975.end()) t = t975.emplace(df, StudentT975(df)).first;
      const double half = t->second * sd / std::sqrt(n);
      summary += "," + Num(mean) + "," + Num(sd) + "," + Num(mean - half) + "," + Num(mean + half) + "," + Num(*lo) +
                 "," + Num(*hi) + "\n";
    }
  }
  WriteFileAtomically((root / "sweep.csv").string(), csv);
  WriteFileAtomically((root / "summary.csv").string(), summary);
  return result;
}

}  // namespace omnisim::sweep
