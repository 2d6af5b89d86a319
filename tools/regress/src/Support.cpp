#include "tako/regress/Support.h"

#include "EasyFont.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <fnmatch.h>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <spawn.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace tako::regress {

// ---- child processes ----

namespace {

struct Running {
  pid_t pid;
  std::size_t index;
  std::chrono::steady_clock::time_point start;
};

// Spawns one job with its stdout and stderr redirected to files; −1 when it cannot.
pid_t spawnJob(const Job& job, std::string& error) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, job.stdoutPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, job.stderrPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<char*> argv;
  for (const std::string& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    error = job.argv[0] + ": cannot start: " + std::strerror(rc);
    return -1;
  }
  return pid;
}

}  // namespace

std::vector<JobResult> runJobs(const std::vector<Job>& jobs, int parallel,
                               const std::function<void(std::size_t, const JobResult&)>& onDone) {
  std::vector<JobResult> results(jobs.size());
  std::vector<Running> running;
  std::size_t next = 0;
  const std::size_t limit = static_cast<std::size_t>(std::max(1, parallel));
  while (next < jobs.size() || !running.empty()) {
    // Keep `limit` children busy; a job that cannot start finishes at once.
    while (next < jobs.size() && running.size() < limit) {
      std::string error;
      const pid_t pid = spawnJob(jobs[next], error);
      if (pid < 0) {
        results[next].startError = error;
        onDone(next, results[next]);
      } else {
        running.push_back({pid, next, std::chrono::steady_clock::now()});
      }
      ++next;
    }
    if (running.empty()) continue;
    int status = 0;
    const pid_t done = ::waitpid(-1, &status, 0);
    if (done < 0) break;
    auto it = std::find_if(running.begin(), running.end(), [&](const Running& r) { return r.pid == done; });
    if (it == running.end()) continue;
    JobResult& r = results[it->index];
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.wallTimeS = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->start).count();
    const std::size_t index = it->index;
    running.erase(it);
    onDone(index, r);
  }
  return results;
}

std::filesystem::path selfExecutable() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : p;
}

int localCores() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

// ---- progress ----

Progress::Progress(std::string what, std::size_t total)
    : m_what(std::move(what)), m_total(total), m_tty(::isatty(2) != 0) {
  // On a terminal the empty bar shows at once, so a long first run does not look hung.
  if (m_tty) {
    std::fprintf(stderr, "\r\033[K%s [%s] 0/%zu  started", m_what.c_str(), std::string(30, '.').c_str(), m_total);
    std::fflush(stderr);
  }
}

void Progress::step(const std::string& line) {
  ++m_done;
  if (!m_tty) {
    std::fprintf(stderr, "%s: [%zu/%zu] %s\n", m_what.c_str(), m_done, m_total, line.c_str());
    return;
  }
  // A bar of 30 cells redrawn in place, with the last finished item after it.
  const std::size_t cells = 30;
  const std::size_t filled = m_total == 0 ? cells : m_done * cells / m_total;
  std::string bar(filled, '#');
  bar += std::string(cells - filled, '.');
  std::fprintf(stderr, "\r\033[K%s [%s] %zu/%zu  %s", m_what.c_str(), bar.c_str(), m_done, m_total, line.c_str());
  std::fflush(stderr);
}

void Progress::finish() {
  if (m_tty) std::fprintf(stderr, "\r\033[K");
}

// ---- traces ----

int Trace::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

void Trace::series(int kiteIndex, const std::string& name, std::vector<double>& timesS, std::vector<double>& values) const {
  timesS.clear();
  values.clear();
  const int t = column("t_s"), k = column("kite_index"), c = column(name);
  if (t < 0 || c < 0) return;
  for (const auto& row : rows) {
    if (k >= 0 && static_cast<int>(row[static_cast<std::size_t>(k)]) != kiteIndex) continue;
    timesS.push_back(row[static_cast<std::size_t>(t)]);
    values.push_back(row[static_cast<std::size_t>(c)]);
  }
}

int Trace::kiteCount() const {
  const int k = column("kite_index");
  if (k < 0) return rows.empty() ? 0 : 1;
  int n = 0;
  for (const auto& row : rows) n = std::max(n, static_cast<int>(row[static_cast<std::size_t>(k)]) + 1);
  return n;
}

Result<Trace> readTrace(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return makeError(path.string(), "", "cannot open the trace");
  Trace trace;
  std::string line;
  if (!std::getline(in, line)) return makeError(path.string(), "", "empty trace (no header row)");
  {
    std::stringstream header(line);
    std::string cell;
    while (std::getline(header, cell, ',')) trace.columns.push_back(cell);
  }
  std::size_t lineNo = 1;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      row.push_back(end != cell.c_str() && *end == '\0' ? v : std::nan(""));
    }
    if (row.size() != trace.columns.size())
      return makeError(path.string(), "line " + std::to_string(lineNo),
                       "has " + std::to_string(row.size()) + " cells, the header has " + std::to_string(trace.columns.size()));
    trace.rows.push_back(std::move(row));
  }
  return trace;
}

std::string formatTrace(const Trace& trace, const std::vector<std::string>& columns, double intervalS, int significantDigits) {
  std::vector<int> idx;
  std::string out;
  for (const std::string& c : columns) {
    const int i = trace.column(c);
    if (i < 0) continue;
    idx.push_back(i);
    out += (out.empty() ? "" : ",") + c;
  }
  out += '\n';
  const int t = trace.column("t_s");
  char cell[64];
  for (const auto& row : trace.rows) {
    // Keep rows on the interval's grid (the times are multiples of the step, printed to 1 µs).
    if (t >= 0 && intervalS > 0.0) {
      const double k = row[static_cast<std::size_t>(t)] / intervalS;
      if (std::abs(k - std::round(k)) > 1e-4) continue;
    }
    for (std::size_t j = 0; j < idx.size(); ++j) {
      std::snprintf(cell, sizeof cell, "%.*g", significantDigits, row[static_cast<std::size_t>(idx[j])]);
      if (j != 0) out += ',';
      out += cell;
    }
    out += '\n';
  }
  return out;
}

// ---- files ----

Status writeFileAtomically(const std::filesystem::path& path, const std::string& text) {
  const auto partial = std::filesystem::path(path.string() + ".partial");
  {
    std::ofstream out(partial, std::ios::trunc | std::ios::binary);
    if (!out) return makeError(path.string(), "", "cannot open for writing");
    out << text;
    out.close();
    if (!out) return makeError(path.string(), "", "could not write the whole file");
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) return makeError(path.string(), "", "cannot replace the file: " + ec.message());
  return Status::success();
}

Result<std::string> readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return makeError(path.string(), "", "cannot open");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// ---- JSON metrics ----

namespace {
void flattenInto(const json::Json& j, const std::string& prefix, FlatJson& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) flattenInto(*it, prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) flattenInto(j[i], prefix + "[" + std::to_string(i) + "]", out);
  } else {
    out.emplace_back(prefix, j);
  }
}
}  // namespace

FlatJson flatten(const json::Json& document) {
  FlatJson out;
  flattenInto(document, "", out);
  return out;
}

std::string leafName(const std::string& key) {
  std::string leaf = key.substr(key.find_last_of('.') == std::string::npos ? 0 : key.find_last_of('.') + 1);
  const auto bracket = leaf.find('[');
  return bracket == std::string::npos ? leaf : leaf.substr(0, bracket);
}

// ---- ranges and filters ----

Result<std::vector<double>> parseRange(const std::string& text, const std::string& what, std::size_t maxPoints) {
  if (text.empty()) return makeError("", what, "empty range (expected A:B:STEP or one value)");
  std::vector<double> parts;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ':')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end == item.c_str() || *end != '\0' || !std::isfinite(v))
      return makeError("", what, "\"" + text + "\": \"" + item + "\" is not a number (expected A:B:STEP or one value)");
    parts.push_back(v);
  }
  if (parts.size() == 1) return std::vector<double>{parts[0]};
  if (parts.size() != 3) return makeError("", what, "\"" + text + "\": expected A:B:STEP or one value");
  const double a = parts[0], b = parts[1], step = parts[2];
  if (!(step > 0.0)) return makeError("", what, "\"" + text + "\": the step must be > 0");
  if (b < a) return makeError("", what, "\"" + text + "\": the range is reversed (the end is below the start); write it from low to high");
  // Points a, a+step, … up to b inclusive (with a tolerance for the step's rounding).
  const double count = std::floor((b - a) / step + 1e-9) + 1.0;
  if (count > static_cast<double>(maxPoints))
    return makeError("", what, "\"" + text + "\": " + std::to_string(static_cast<long long>(count)) + " points, at most " +
                                   std::to_string(maxPoints));
  std::vector<double> out;
  for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i) out.push_back(a + static_cast<double>(i) * step);
  return out;
}

bool matchesFilter(const std::string& name, const std::string& patterns) {
  if (patterns.empty()) return true;
  std::stringstream s(patterns);
  std::string p;
  while (std::getline(s, p, ','))
    if (!p.empty() && ::fnmatch(p.c_str(), name.c_str(), 0) == 0) return true;
  return false;
}

// ---- plots ----

namespace {

struct Canvas {
  int w, h;
  std::vector<unsigned char> rgb;
  Canvas(int width, int height) : w(width), h(height), rgb(static_cast<std::size_t>(width * height * 3), 255) {}
  void set(int x, int y, std::uint32_t c) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    const std::size_t i = static_cast<std::size_t>((y * w + x) * 3);
    rgb[i] = static_cast<unsigned char>(c >> 16);
    rgb[i + 1] = static_cast<unsigned char>(c >> 8);
    rgb[i + 2] = static_cast<unsigned char>(c);
  }
  void fill(int x0, int y0, int x1, int y1, std::uint32_t c) {
    for (int y = std::min(y0, y1); y <= std::max(y0, y1); ++y)
      for (int x = std::min(x0, x1); x <= std::max(x0, x1); ++x) set(x, y, c);
  }
  // Bresenham, two pixels thick; a dashed line skips every other 6-pixel run.
  void line(int x0, int y0, int x1, int y1, std::uint32_t c, bool dashed, int& dashCounter) {
    const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
    const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
    int err = dx + dy;
    for (;;) {
      if (!dashed || (dashCounter / 6) % 2 == 0) fill(x0, y0, x0 + 1, y0 + 1, c);
      ++dashCounter;
      if (x0 == x1 && y0 == y1) break;
      const int e2 = 2 * err;
      if (e2 >= dy) { err += dy; x0 += sx; }
      if (e2 <= dx) { err += dx; y0 += sy; }
    }
  }
  void text(const std::string& s, int x, int y, std::uint32_t c) {
    std::array<float, 4 * 2000> rects{};
    const int n = takoTextRects(s.c_str(), static_cast<float>(x), static_cast<float>(y), rects.data(), 2000);
    for (int q = 0; q < n; ++q) {
      const float* r = rects.data() + 4 * q;
      fill(static_cast<int>(r[0]), static_cast<int>(r[1]), static_cast<int>(r[2]) - 1, static_cast<int>(r[3]) - 1, c);
    }
  }
};

// "Nice" tick spacing (1, 2 or 5 × 10^n) giving about `count` ticks over [lo, hi].
double niceStep(double lo, double hi, int count) {
  const double raw = (hi - lo) / count;
  if (!(raw > 0.0)) return 1.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

std::string tickLabel(double v, double step) {
  char s[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(s, sizeof s, "%.*f", std::min(decimals, 6), std::abs(v) < step * 1e-6 ? 0.0 : v);
  return s;
}

}  // namespace

Status writePlotPng(const Plot& plot, const std::filesystem::path& path) {
  Canvas c(plot.widthPx, plot.heightPx);
  const int left = 70, right = 20, top = 28, bottom = 40;
  const int pw = c.w - left - right, ph = c.h - top - bottom;
  // Data bounds over every finite point, padded by 5 % so lines do not sit on the frame.
  const double inf = std::numeric_limits<double>::infinity();
  double xmin = inf, xmax = -inf, ymin = inf, ymax = -inf;
  for (const PlotSeries& s : plot.series)
    for (std::size_t i = 0; i < std::min(s.xs.size(), s.ys.size()); ++i) {
      if (!std::isfinite(s.xs[i]) || !std::isfinite(s.ys[i])) continue;
      xmin = std::min(xmin, s.xs[i]); xmax = std::max(xmax, s.xs[i]);
      ymin = std::min(ymin, s.ys[i]); ymax = std::max(ymax, s.ys[i]);
    }
  if (!std::isfinite(xmin)) { xmin = 0.0; xmax = 1.0; ymin = 0.0; ymax = 1.0; }
  if (xmax - xmin <= 0.0) { xmin -= 0.5; xmax += 0.5; }
  // A flat line still gets a readable axis: at least ±1e-3 of its value (or ±1e-3).
  const double minSpan = std::max(1e-3, 2e-3 * std::max(std::abs(ymin), std::abs(ymax)));
  if (ymax - ymin < minSpan) { const double m = 0.5 * (ymin + ymax); ymin = m - 0.5 * minSpan; ymax = m + 0.5 * minSpan; }
  const double pad = 0.05 * (ymax - ymin);
  ymin -= pad; ymax += pad;
  auto px = [&](double x) { return left + static_cast<int>(std::lround((x - xmin) / (xmax - xmin) * pw)); };
  auto py = [&](double y) { return top + ph - static_cast<int>(std::lround((y - ymin) / (ymax - ymin) * ph)); };

  // Grid and tick labels.
  const double xs = niceStep(xmin, xmax, 8), ys = niceStep(ymin, ymax, 6);
  for (double x = std::ceil(xmin / xs) * xs; x <= xmax + 1e-12; x += xs) {
    c.fill(px(x), top, px(x), top + ph, 0xe6e6e6);
    const std::string l = tickLabel(x, xs);
    c.text(l, px(x) - takoTextWidth(l.c_str()) / 2, top + ph + 6, 0x333333);
  }
  for (double y = std::ceil(ymin / ys) * ys; y <= ymax + 1e-12; y += ys) {
    c.fill(left, py(y), left + pw, py(y), 0xe6e6e6);
    const std::string l = tickLabel(y, ys);
    c.text(l, left - 6 - takoTextWidth(l.c_str()), py(y) - 3, 0x333333);
  }
  // Frame, title and axis labels.
  c.fill(left, top, left + pw, top, 0x000000);
  c.fill(left, top + ph, left + pw, top + ph, 0x000000);
  c.fill(left, top, left, top + ph, 0x000000);
  c.fill(left + pw, top, left + pw, top + ph, 0x000000);
  c.text(plot.title, left, 8, 0x000000);
  c.text(plot.xLabel, left + pw / 2 - takoTextWidth(plot.xLabel.c_str()) / 2, c.h - 16, 0x000000);
  c.text(plot.yLabel, 4, 8 + 10, 0x000000);

  // The lines, then the legend in the top-right corner.
  for (const PlotSeries& s : plot.series) {
    int dash = 0;
    bool havePrev = false;
    int x0 = 0, y0 = 0;
    for (std::size_t i = 0; i < std::min(s.xs.size(), s.ys.size()); ++i) {
      if (!std::isfinite(s.xs[i]) || !std::isfinite(s.ys[i])) { havePrev = false; continue; }
      const int x1 = px(s.xs[i]), y1 = py(s.ys[i]);
      if (havePrev) c.line(x0, y0, x1, y1, s.rgb, s.dashed, dash);
      if (plot.markers) c.fill(x1 - 2, y1 - 2, x1 + 2, y1 + 2, s.rgb);
      x0 = x1; y0 = y1; havePrev = true;
    }
  }
  int ly = top + 6;
  for (const PlotSeries& s : plot.series) {
    if (s.label.empty()) continue;
    const int lw = takoTextWidth(s.label.c_str());
    const int lx = left + pw - 10 - lw;
    int dash = 0;
    c.line(lx - 28, ly + 3, lx - 6, ly + 3, s.rgb, s.dashed, dash);
    c.text(s.label, lx, ly, 0x000000);
    ly += 14;
  }
  if (takoWritePng(path.c_str(), c.w, c.h, c.rgb.data()) == 0) return makeError(path.string(), "", "cannot write the PNG");
  return Status::success();
}

// ---- machine ----

json::OrderedJson machineDescription() {
  json::OrderedJson m = json::OrderedJson::object();
  std::string cpu = "unknown";
  std::ifstream info("/proc/cpuinfo");
  std::string line;
  while (std::getline(info, line)) {
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  m["cpu"] = cpu;
  m["cores"] = localCores();
  utsname u{};
  if (::uname(&u) == 0) m["kernel"] = std::string(u.sysname) + " " + u.release + " " + u.machine;
#if defined(__clang__)
  m["compiler"] = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  m["compiler"] = std::string("gcc ") + __VERSION__;
#else
  m["compiler"] = "unknown";
#endif
  m["build_type"] = TAKO_BUILD_TYPE;
  double load[3] = {0, 0, 0};
  if (::getloadavg(load, 3) == 3) m["load_average"] = json::OrderedJson::array({load[0], load[1], load[2]});
  return m;
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char s[32];
  std::strftime(s, sizeof s, "%Y-%m-%d %H:%M UTC", &tm);
  return s;
}

}  // namespace tako::regress
