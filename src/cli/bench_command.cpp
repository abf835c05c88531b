// dzbrief bench: the paper's analyses (Sec. V) for each method side by side,
// in one run, so that the figures compare like with like on a noisy machine.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>

#include "cli/commands.h"
#include "core/diagnostics.h"
#include "core/file_io.h"
#include "core/output_folder.h"
#include "studies/map_scaling.h"
#include "core/units.h"
#include "planner/landing_planner.h"
#include "render/canvas.h"

namespace dzbrief {

namespace {

const char* kBenchHelp = R"(usage: dzbrief bench [--site sites/paper-sample.json] --out DIR [options]

Runs, for each method, in one run:
  runtime      cost against planning budget, RUNS seeds per budget
               -> DIR/runtime.csv, DIR/runtime.png (box plot)
  sensitivity  success rate against wind speed (0-10 m/s) and direction and
               against the opening heading and start point, at V = 15 m/s, L/D = 3
               -> DIR/sensitivity.csv, DIR/sensitivity.png
and prints solved counts and median costs per method and budget, with the
ratio of each method to the first.

options:
  --methods A,B         methods to compare (default sst,sst-smooth)
  --budgets S1,S2,...   planning budgets, seconds (default 1,5)
  --runs N              seeds per budget (default 20)
  --sensitivity-time S  budget for each sensitivity run (default 1)
  --skip-sensitivity    runtime analysis only
  --threads N           parallel searches per plan, for every method
                        (default: the CPU count; see dzbrief plan --help)
  --maps                instead: how the work grows with the map. Site check,
                        render and plan (seed 1, 2000 iterations) on the
                        sample's map, on a 100,000-vertex outline and on
                        22,500 small volumes, with ratios to the sample
                        -> DIR/maps.csv
Micro-benchmarks (propagation, collision checks, nearest neighbours) are the
Google Benchmark binary build/bench/dzbrief_micro.
)";

std::vector<std::string> splitList(const std::string& flag, const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  if (out.empty()) throw InputError("--" + flag + ": give a comma-separated list");
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  double pos = q * (v.size() - 1);
  size_t i = static_cast<size_t>(pos);
  return i + 1 < v.size() ? v[i] + (v[i + 1] - v[i]) * (pos - i) : v[i];
}

const Rgb colours[] = {{0.85, 0.35, 0.1}, {0.15, 0.45, 0.8}, {0.2, 0.6, 0.3}, {0.5, 0.3, 0.7}};

void drawLegend(cairo_t* cr, const std::vector<std::string>& methods, double x, double y) {
  for (size_t m = 0; m < methods.size(); ++m) {
    setColour(cr, colours[m % 4]);
    cairo_rectangle(cr, x + 20 + m * 200, y, 24, 16);
    cairo_fill(cr);
    setColour(cr, {0.1, 0.1, 0.1});
    drawText(cr, x + 52 + m * 200, y - 2, methods[m], 15);
  }
}

struct Cell {
  std::string method;
  double budget;
  std::vector<double> costs;  // verified runs only
  unsigned runs = 0;
};

std::string boxPlot(const std::vector<Cell>& cells, const std::vector<std::string>& methods,
                    const std::vector<double>& budgets) {
  const int W = 1200, H = 700;
  return renderPng(W, H, [&](cairo_t* cr) {
    setColour(cr, {0.1, 0.1, 0.1});
    drawText(cr, 20, 10, "Verified plan cost against planning budget (paper Fig. 6 style)", 24, true);
    double px = 90, py = 60, pw = W - 120, ph = H - 140;
    double vmax = 0;
    for (const auto& c : cells)
      for (double v : c.costs) vmax = std::max(vmax, v);
    double top = std::log10(std::max(vmax, 1.0) * 1.5), bottom = -1.0;  // log scale 0.1 ..
    auto Y = [&](double v) { return py + ph - (std::log10(std::max(v, 0.1)) - bottom) / (top - bottom) * ph; };
    for (double v : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0}) {
      if (std::log10(v) > top) break;
      cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
      cairo_move_to(cr, px, Y(v));
      cairo_line_to(cr, px + pw, Y(v));
      cairo_stroke(cr);
      setColour(cr, {0.2, 0.2, 0.2});
      char buf[16];
      std::snprintf(buf, sizeof buf, "%g", v);
      drawText(cr, px - 8, Y(v) - 8, buf, 13, false, Align::kRight);
    }
    drawText(cr, 10, py + ph / 2, "cost\nrad\u00b2 s", 13);
    double group = pw / budgets.size(), box = group / (methods.size() + 1);
    for (size_t b = 0; b < budgets.size(); ++b) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g s", budgets[b]);
      setColour(cr, {0.1, 0.1, 0.1});
      drawText(cr, px + group * (b + 0.5), py + ph + 8, buf, 15, true, Align::kCentre);
      for (size_t m = 0; m < methods.size(); ++m) {
        const Cell* c = nullptr;
        for (const auto& cell : cells)
          if (cell.method == methods[m] && cell.budget == budgets[b]) c = &cell;
        if (!c || c->costs.empty()) continue;
        double x = px + group * b + box * (m + 0.5), w = box * 0.7;
        double q1 = quantile(c->costs, 0.25), q2 = quantile(c->costs, 0.5), q3 = quantile(c->costs, 0.75);
        double lo = *std::min_element(c->costs.begin(), c->costs.end());
        double hi = *std::max_element(c->costs.begin(), c->costs.end());
        setColour(cr, colours[m % 4], 0.35);
        cairo_rectangle(cr, x, Y(q3), w, Y(q1) - Y(q3));
        cairo_fill(cr);
        setColour(cr, colours[m % 4]);
        cairo_set_line_width(cr, 2);
        cairo_rectangle(cr, x, Y(q3), w, Y(q1) - Y(q3));
        cairo_move_to(cr, x, Y(q2));
        cairo_line_to(cr, x + w, Y(q2));
        cairo_move_to(cr, x + w / 2, Y(q3));
        cairo_line_to(cr, x + w / 2, Y(hi));
        cairo_move_to(cr, x + w / 2, Y(q1));
        cairo_line_to(cr, x + w / 2, Y(lo));
        cairo_stroke(cr);
        std::snprintf(buf, sizeof buf, "%u/%u", static_cast<unsigned>(c->costs.size()), c->runs);
        drawText(cr, x + w / 2, py + ph + 30, buf, 12, false, Align::kCentre);
      }
    }
    drawLegend(cr, methods, px, H - 40);
  });
}

std::string barChart(const std::string& title, const std::vector<std::string>& labels,
                     const std::vector<std::vector<double>>& rates, const std::vector<std::string>& methods) {
  const int W = std::max<int>(1200, 90 * static_cast<int>(labels.size()) + 110), H = 520;
  return renderPng(W, H, [&](cairo_t* cr) {
    setColour(cr, {0.1, 0.1, 0.1});
    drawText(cr, 20, 10, title, 22, true);
    double px = 80, py = 60, pw = W - 110, ph = H - 170;
    for (int p = 0; p <= 100; p += 25) {
      double y = py + ph - p / 100.0 * ph;
      cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
      cairo_move_to(cr, px, y);
      cairo_line_to(cr, px + pw, y);
      cairo_stroke(cr);
      setColour(cr, {0.2, 0.2, 0.2});
      drawText(cr, px - 8, y - 8, std::to_string(p) + "%", 13, false, Align::kRight);
    }
    double group = pw / labels.size(), bar = group / (methods.size() + 1);
    for (size_t i = 0; i < labels.size(); ++i) {
      setColour(cr, {0.1, 0.1, 0.1});
      drawText(cr, px + group * i, py + ph + 8, labels[i], 13, false, Align::kCentre, group);
      for (size_t m = 0; m < methods.size(); ++m) {
        double r = rates[m][i];
        setColour(cr, colours[m % 4]);
        cairo_rectangle(cr, px + group * i + bar * (m + 0.5), py + ph - r * ph, bar * 0.8, r * ph);
        cairo_fill(cr);
      }
    }
    drawLegend(cr, methods, px, H - 40);
  });
}

int mapScalingBench(const std::string& sample_site, const std::string& out) {
  OutputFolder folder(out, "bench-maps");  // its own files: a runtime bench in the same folder keeps its own
  std::string scratch = (std::filesystem::temp_directory_path() / "dzbrief-maps-XXXXXX").string();
  if (!::mkdtemp(scratch.data())) throw EnvironmentError("bench --maps: cannot make a scratch folder");
  std::vector<MapScalingRow> rows;
  try {
    rows = runMapScaling(sample_site, scratch);
  } catch (...) {
    std::filesystem::remove_all(scratch);
    throw;
  }
  std::filesystem::remove_all(scratch);
  const MapScalingRow& base = rows.front();
  std::string csv = "map,features,vertices,check_s,render_s,plan_s,verified\n";
  std::printf("map scaling (wall-clock; ratios to the %s map, same run)\n", base.map.c_str());
  std::printf("%-22s %9s %9s %9s %7s %9s %7s %9s %7s %s\n", "map", "features", "vertices", "check s", "ratio", "render s",
              "ratio", "plan s", "ratio", "plan");
  for (const auto& r : rows) {
    std::printf("%-22s %9zu %9zu %9.3f %6.1fx %9.3f %6.1fx %9.3f %6.1fx %s\n", r.map.c_str(), r.features, r.vertices,
                r.check_s, r.check_s / base.check_s, r.render_s, r.render_s / base.render_s, r.plan_s,
                r.plan_s / base.plan_s, r.verified ? "verified" : "NO SAFE PLAN");
    char row[256];
    std::snprintf(row, sizeof row, "%s,%zu,%zu,%.4f,%.4f,%.4f,%d\n", r.map.c_str(), r.features, r.vertices, r.check_s,
                  r.render_s, r.plan_s, r.verified ? 1 : 0);
    csv += row;
  }
  folder.commit({{"maps.csv", csv}});
  return kExitOk;
}

}  // namespace

int benchCommand(const std::vector<std::string>& argv) {
  Args args(argv, {{"site"}, {"out"}, {"methods"}, {"budgets"}, {"runs"}, {"sensitivity-time"},
                   {"skip-sensitivity", false}, {"threads"}, {"maps", false}, {"help", false}});
  if (args.has("help")) {
    std::fputs(kBenchHelp, stdout);
    return kExitOk;
  }
  const std::string out = args.required("out", "bench", "DIR");
  if (args.has("maps")) return mapScalingBench(args.get("site").value_or("sites/paper-sample.json"), out);
  auto site = loadSiteOrThrow(args.get("site").value_or("sites/paper-sample.json"));
  std::vector<std::string> methods = splitList("methods", args.get("methods").value_or("sst,sst-smooth"));
  for (const auto& m : methods)
    if (!isKnownMethod(m)) throw InputError("--methods: unknown method \"" + m + "\"");
  std::vector<double> budgets;
  for (const auto& b : splitList("budgets", args.get("budgets").value_or("1,5"))) {
    double v = parseNumber("--budgets", b);
    if (!(v > 0 && v <= 600)) throw InputError("--budgets: each budget must be in (0, 600] seconds");
    budgets.push_back(v);
  }
  unsigned runs = args.count("runs").value_or(20);
  if (runs < 1 || runs > 1000) throw InputError("--runs: must be from 1 to 1000");
  double sens_time = args.number("sensitivity-time").value_or(1.0);
  if (!(sens_time > 0 && sens_time <= 600)) throw InputError("--sensitivity-time: must be in (0, 600] seconds");
  unsigned threads = args.count("threads").value_or(std::max(1u, std::thread::hardware_concurrency()));
  if (threads < 1 || threads > 64) throw InputError("--threads: must be from 1 to 64");
  OutputFolder folder(out, "bench");
  std::fprintf(stderr, "bench: %u search thread%s per plan, every method alike\n", threads, threads == 1 ? "" : "s");
  namespace fs = std::filesystem;

  PlanInputs base = PlanInputs::forSite(*site);
  base.settings.iterations = 0;
  base.settings.threads = threads;

  // Runtime: cost against budget.
  std::vector<Cell> cells;
  std::string csv = "method,budget_s,seed,verified,cost,planning_time_s,iterations\n";
  for (double budget : budgets)
    for (const auto& method : methods) {
      Cell cell{method, budget, {}, runs};
      for (unsigned seed = 1; seed <= runs; ++seed) {
        PlanInputs in = base;
        in.settings.method = method;
        in.settings.time_s = budget;
        in.settings.seed = seed;
        PlanOutcome o = planLanding(in);
        if (o.verified) cell.costs.push_back(o.plan.cost);
        char row[200];
        std::snprintf(row, sizeof row, "%s,%g,%u,%d,%.6f,%.3f,%u\n", method.c_str(), budget, seed, o.verified ? 1 : 0,
                      o.verified ? o.plan.cost : NAN, o.search.planning_time_s, o.search.iterations);
        csv += row;
      }
      std::fprintf(stderr, "bench: %-10s %5.1f s budget: %2zu/%u solved, median cost %.3f\n", method.c_str(), budget,
                   cell.costs.size(), runs, median(cell.costs));
      cells.push_back(cell);
    }
  std::printf("runtime analysis on %s (%u seeds per budget)\n", site->name.c_str(), runs);
  std::printf("%-12s %8s %8s %12s %14s\n", "method", "budget", "solved", "median cost", "cost ratio");
  for (const auto& c : cells) {
    const Cell* ref = nullptr;
    for (const auto& r : cells)
      if (r.method == methods.front() && r.budget == c.budget) ref = &r;
    std::printf("%-12s %7.1fs %5zu/%-3u %12.3f %13.3fx\n", c.method.c_str(), c.budget, c.costs.size(), c.runs,
                median(c.costs), median(c.costs) / median(ref->costs));
  }
  std::vector<std::pair<std::string, std::string>> files;
  files.emplace_back("runtime.csv", csv);
  files.emplace_back("runtime.png", boxPlot(cells, methods, budgets));

  if (!args.has("skip-sensitivity")) {
    // Sensitivity: V = 15 m/s, L/D = 3 as in the paper's Sec. V-C.
    PlanInputs s = base;
    s.canopy.airspeed_ms = 15.0;
    s.canopy.glide_ratio = 3.0;
    s.settings.time_s = sens_time;
    std::string scsv = "method,factor,value,seed,verified,cost\n";
    std::vector<std::string> speed_labels, heading_labels;
    std::vector<std::vector<double>> speed_rates(methods.size()), heading_rates(methods.size());
    const double dirs[] = {0, 90, 180, 270};
    const double starts[][2] = {{-1500, 500}, {-1000, -1000}, {1000, 1000}, {0, 1400}};
    // The same runs, grouped by wind direction and by start point too.
    std::vector<std::vector<int>> by_dir(methods.size(), std::vector<int>(4)), by_start(by_dir);
    for (double ws = 0; ws <= 10.0 + 1e-9; ws += 2.0) {
      speed_labels.push_back(std::to_string(static_cast<int>(ws)) + " m/s");
      for (size_t m = 0; m < methods.size(); ++m) {
        int ok = 0;
        for (size_t d = 0; d < 4; ++d) {
          PlanInputs in = s;
          in.settings.method = methods[m];
          in.settings.seed = static_cast<unsigned>(d + 1);
          in.wind = WindProfile(WindVector::fromDirection(degToRad(dirs[d]), ws));
          PlanOutcome o = planLanding(in);
          ok += o.verified;
          by_dir[m][d] += o.verified;
          char row[160];
          std::snprintf(row, sizeof row, "%s,wind_from_%03.0f_ms,%g,%zu,%d,%.6f\n", methods[m].c_str(), dirs[d], ws,
                        d + 1, o.verified ? 1 : 0, o.verified ? o.plan.cost : NAN);
          scsv += row;
        }
        speed_rates[m].push_back(ok / 4.0);
      }
    }
    const double speeds = static_cast<double>(speed_labels.size());
    for (double hdg = 0; hdg < 360; hdg += 90) {
      heading_labels.push_back("opening\nheading " + std::to_string(static_cast<int>(hdg)) + "\u00b0");
      for (size_t m = 0; m < methods.size(); ++m) {
        int ok = 0;
        for (int p = 0; p < 4; ++p) {
          PlanInputs in = s;
          in.settings.method = methods[m];
          in.settings.seed = static_cast<unsigned>(p + 1);
          in.wind = WindProfile(WindVector{-3, -3});
          in.start = {starts[p][0], starts[p][1], 1000.0, degToRad(hdg), 0.0};
          PlanOutcome o = planLanding(in);
          ok += o.verified;
          by_start[m][p] += o.verified;
          char row[160];
          std::snprintf(row, sizeof row, "%s,start_%.0f_%.0f_heading,%g,%d,%d,%.6f\n", methods[m].c_str(), starts[p][0],
                        starts[p][1], hdg, p + 1, o.verified ? 1 : 0, o.verified ? o.plan.cost : NAN);
          scsv += row;
        }
        heading_rates[m].push_back(ok / 4.0);
      }
    }
    std::printf("\nsensitivity (V = 15 m/s, L/D = 3, %g s each): success rate by wind speed (4 directions)\n", sens_time);
    for (size_t m = 0; m < methods.size(); ++m) {
      std::printf("%-12s", methods[m].c_str());
      for (double r : speed_rates[m]) std::printf(" %4.0f%%", 100 * r);
      std::printf("   (0, 2, 4, 6, 8, 10 m/s)\n");
    }
    std::printf("by wind direction (%.0f speeds each)\n", speeds);
    for (size_t m = 0; m < methods.size(); ++m) {
      std::printf("%-12s", methods[m].c_str());
      for (int n : by_dir[m]) std::printf(" %4.0f%%", 100.0 * n / speeds);
      std::printf("   (from 000, 090, 180, 270)\n");
    }
    std::vector<std::string> labels = speed_labels;
    labels.insert(labels.end(), heading_labels.begin(), heading_labels.end());
    for (double d : dirs) {
      char text[48];
      std::snprintf(text, sizeof text, "wind from\n%03.0f\u00b0", d);
      labels.push_back(text);
    }
    for (const auto& st : starts)
      labels.push_back("start\n" + std::to_string(static_cast<int>(st[0])) + " N\n" + std::to_string(static_cast<int>(st[1])) + " E");
    std::vector<std::vector<double>> rates(methods.size());
    for (size_t m = 0; m < methods.size(); ++m) {
      rates[m] = speed_rates[m];
      rates[m].insert(rates[m].end(), heading_rates[m].begin(), heading_rates[m].end());
      for (int n : by_dir[m]) rates[m].push_back(n / speeds);
      for (int n : by_start[m]) rates[m].push_back(n / 4.0);
    }
    files.emplace_back("sensitivity.csv", scsv);
    files.emplace_back("sensitivity.png",
              barChart("Success rate by wind speed and direction, opening heading and start point", labels,
                       rates, methods));
  }
  folder.commit(std::move(files));
  std::fprintf(stderr, "bench: results in %s\n", out.c_str());
  return kExitOk;
}

}  // namespace dzbrief
