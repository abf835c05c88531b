// dzbrief bench: the paper's analyses (Sec. V) for each method side by side,
// and how the work grows with the map.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/commands.h"
#include "cli/request_flags.h"
#include "core/diagnostics.h"
#include "core/file_io.h"
#include "core/output_folder.h"
#include "core/progress.h"
#include "render/charts.h"
#include "core/units.h"
#include "studies/map_scaling.h"
#include "studies/plan_quality.h"
#include "studies/robust_study.h"
#include "studies/load_study.h"
#include "load/load_file.h"
#include "studies/runtime_study.h"

namespace dzbrief {

namespace {

const char* kDescription =
    "Runs, for each method, in one run:\n"
    "  runtime      cost against planning budget, RUNS seeds per budget\n"
    "               -> DIR/runtime.csv, DIR/runtime.png (box plot)\n"
    "  sensitivity  success rate against wind speed (0-10 m/s) and direction and\n"
    "               against the opening heading and start point, at V = 15 m/s, L/D = 3\n"
    "               -> DIR/sensitivity.csv, DIR/sensitivity.png\n"
    "and prints solved counts and median costs per method and budget, with the\n"
    "ratio of each method to the first. With --maps, instead: how the work grows\n"
    "with the map. With --quality, instead: how close the plans of the site's\n"
    "brief grid come to the best known, at each budget. With --robust, instead:\n"
    "how much wind error the site's plans survive, and what planning for it costs.";

const char* kFooter =
    "Micro-benchmarks (propagation, collision checks, nearest neighbours) are the\n"
    "Google Benchmark binary build/bench/dzbrief_micro.\n\n"
    "exit status of bench: 0 done; 2 bad input; 4 the machine";

int runMapScalingBench(const std::string& sample_site, const Args& args) {
  auto folder = outputFolderFlag(args, "bench-maps");  // its own files: a runtime bench in the same folder keeps its own
  const TemporaryFolder scratch("dzbrief-maps");
  const std::vector<MapScalingRow> rows = runMapScaling(sample_site, scratch.path());
  const MapScalingRow& base = rows.front();
  std::string csv = "map,features,vertices,check_s,render_s,plan_s,verified\n";
  std::printf("map scaling (wall-clock; ratios to the %s map, same run)\n", base.map.c_str());
  std::printf("%-22s %9s %9s %9s %7s %9s %7s %9s %7s %s\n", "map", "features", "vertices", "check s", "ratio", "render s",
              "ratio", "plan s", "ratio", "plan");
  for (const auto& r : rows) {
    std::printf("%-22s %9zu %9zu %9.3f %6.1fx %9.3f %6.1fx %9.3f %6.1fx %s\n", r.map.c_str(), r.features, r.vertices,
                r.check_s, r.check_s / base.check_s, r.render_s, r.render_s / base.render_s, r.plan_s,
                r.plan_s / base.plan_s, r.verified ? "verified" : "NO SAFE PLAN");
    csv += fmt::format("{},{},{},{:.4f},{:.4f},{:.4f},{:d}\n", r.map, r.features, r.vertices, r.check_s, r.render_s,
                       r.plan_s, r.verified);
  }
  folder->commit({{"maps.csv", csv}});
  return kExitOk;
}

std::vector<Method> methodsFlag(const Args& args) {
  std::vector<Method> methods;
  for (const auto& name : splitList("--methods", args.get("methods").value_or("sst,sst-smooth"))) {
    auto m = methodNamed(name);
    if (!m) throw InputError("--methods: unknown method \"" + name + "\" (use " + methodNames() + ")");
    methods.push_back(*m);
  }
  return methods;
}

std::vector<double> numberListFlag(const Args& args, const std::string& name, std::vector<double> fallback) {
  const auto text = args.get(name);
  if (!text) return fallback;
  std::vector<double> out;
  for (const std::string& part : splitList("--" + name, *text)) out.push_back(parseNumber("--" + name, part));
  return out;
}

/// --threads: searches per plan, or (--quality) plans at a time.
unsigned threadsFlag(const Args& args) {
  const unsigned threads = args.count("threads").value_or(std::max(1u, std::thread::hardware_concurrency()));
  if (threads < 1 || threads > 64) throw InputError("--threads: must be from 1 to 64");
  return threads;
}

std::vector<double> budgetsFlag(const Args& args) {
  const std::vector<double> budgets = numberListFlag(args, "budgets", {1, 5});
  for (double v : budgets)
    if (!(v > 0 && v <= 600)) throw InputError("--budgets: each budget must be in (0, 600] seconds");
  return budgets;
}

void printRuntimeTable(const std::string& site_name, const RuntimeStudy& study, const RuntimeResult& r) {
  std::printf("runtime analysis on %s (%u seeds per budget)\n", site_name.c_str(), study.runs);
  std::printf("%-12s %8s %8s %12s %14s\n", "method", "budget", "solved", "median cost", "cost ratio");
  for (const auto& c : r.boxes) {
    const CostBox* ref = &c;
    for (const auto& x : r.boxes)
      if (x.method == methodName(study.methods.front()) && x.budget_s == c.budget_s) ref = &x;
    std::printf("%-12s %7.1fs %5zu/%-3u %12.3f %13.3fx\n", c.method.c_str(), c.budget_s, c.costs.size(), c.runs,
                quantile(c.costs, 0.5), quantile(c.costs, 0.5) / quantile(ref->costs, 0.5));
  }
}

void printSensitivityTable(const std::vector<std::string>& names, const SensitivityResult& r, double budget_s) {
  std::printf("\nsensitivity (V = 15 m/s, L/D = 3, %g s each): success rate by wind speed (4 directions)\n", budget_s);
  for (size_t m = 0; m < names.size(); ++m) {
    std::printf("%-12s", names[m].c_str());
    for (double x : r.by_speed[m]) std::printf(" %4.0f%%", 100 * x);
    std::printf("   (0, 2, 4, 6, 8, 10 m/s)\n");
  }
  std::printf("by wind direction (%zu speeds each)\n", r.by_speed.front().size());
  for (size_t m = 0; m < names.size(); ++m) {
    std::printf("%-12s", names[m].c_str());
    for (double x : r.by_direction[m]) std::printf(" %4.0f%%", 100 * x);
    std::printf("   (from 000, 090, 180, 270)\n");
  }
}

int runQualityBench(const std::string& site_path, const Args& args) {
  auto site = loadSiteForCommand(site_path);
  QualityStudy study;
  study.budgets_s = budgetsFlag(args);
  study.best_runs = args.count("best-runs").value_or(study.best_runs);
  if (study.best_runs > 100) throw InputError("--best-runs: must be from 0 to 100");
  study.best_time_s = args.number("best-time").value_or(study.best_time_s);
  if (!(study.best_time_s > 0 && study.best_time_s <= 600)) throw InputError("--best-time: must be in (0, 600] seconds");
  const BestKnown known = args.has("best-known") ? readBestKnown(*args.get("best-known")) : BestKnown{};
  study.brief_jobs = args.has("skip-brief") ? 0 : std::max(1u, std::thread::hardware_concurrency());
  study.jobs = threadsFlag(args);
  if (study.best_runs == 0 && known.empty())
    throw InputError("--best-runs 0 needs --best-known FILE: there is nothing else to compare with");
  auto folder = outputFolderFlag(args, "bench-quality");
  const PlanRequest base = PlanRequest::forSite(*site);
  const std::vector<BriefingCondition> grid = windGridConditions({0, 45, 90, 135, 180, 225, 270, 315},
                                                                 {knotsToMs(5), knotsToMs(10)});
  progress(fmt::format("bench: plan quality on {}, {} conditions, one search thread per plan, {} plan{} at a time; "
                       "best known from {} runs of {:g} s{}",
                       site->name, grid.size(), study.jobs, study.jobs == 1 ? "" : "s", study.best_runs,
                       study.best_time_s,
                       known.empty() ? "" : " and " + *args.get("best-known")));
  const QualityResult r = runQualityStudy(base, grid, study, known);

  std::printf("plan quality on %s: verified cost by budget (seed %u, 1 thread) against the best known\n",
              site->name.c_str(), study.seed);
  std::printf("%-16s", "condition");
  for (double b : study.budgets_s) std::printf(" %8s %7s", fmt::format("{:g} s", b).c_str(), "ratio");
  if (study.brief_jobs) std::printf(" %8s %7s", "brief", "ratio");
  std::printf(" %9s %9s\n", "best", "to 5% s");
  std::vector<std::vector<double>> ratios(study.budgets_s.size());
  std::vector<double> brief_ratios;
  std::vector<std::string> labels;
  bool any_lower_rank = false;
  auto printCost = [&](const std::optional<double>& cost, double ratio) {
    if (!cost)
      std::printf(" %8s %7s", "none", "");
    else if (std::isinf(ratio))
      std::printf(" %8.3f %7s", *cost, "alt");
    else
      std::printf(" %8.3f %6.2fx", *cost, ratio);
    any_lower_rank = any_lower_rank || std::isinf(ratio);
  };
  for (const QualityRow& row : r.rows) {
    std::printf("%-16s", row.condition.c_str());
    for (size_t b = 0; b < study.budgets_s.size(); ++b) {
      ratios[b].push_back(row.ratio(row.cost_at[b], row.landing_rank));
      printCost(row.cost_at[b], ratios[b].back());
    }
    if (study.brief_jobs) {
      brief_ratios.push_back(row.ratio(row.brief_cost, row.brief_landing_rank));
      printCost(row.brief_cost, brief_ratios.back());
    }
    std::printf(" %9s %9s\n", row.best ? fmt::format("{:.3f}", row.best->cost).c_str() : "none",
                row.seconds_to_5pct ? fmt::format("{:.2f}", *row.seconds_to_5pct).c_str() : "never");
    labels.push_back(row.condition.substr(row.condition.find('-') + 1));
  }
  if (any_lower_rank)
    std::printf("alt: the plan lands in a lower-priority landing area than the best known plan does, "
                "a miss at any cost\n");
  std::vector<std::string> series;
  auto summarise = [&](const std::string& what, const std::vector<double>& column) {
    std::vector<double> known_ratios;
    for (double x : column)
      if (!std::isnan(x)) known_ratios.push_back(x);
    const size_t within = std::count_if(known_ratios.begin(), known_ratios.end(), [](double x) { return x <= 1.05; });
    std::printf("%s: median ratio %.3f, %zu of %zu conditions within 5%% of the best known, %zu without a plan\n",
                what.c_str(), quantile(known_ratios, 0.5), within, r.rows.size(), r.rows.size() - known_ratios.size());
    series.push_back(what);
  };
  for (size_t b = 0; b < study.budgets_s.size(); ++b) summarise(fmt::format("{:g} s", study.budgets_s[b]), ratios[b]);
  if (study.brief_jobs) {
    const std::string budget = base.settings.iterations > 0 ? fmt::format("{} iterations", base.settings.iterations)
                                                            : fmt::format("{:g} s", base.settings.time_s);
    summarise(fmt::format("brief ({}, warm starts)", budget), brief_ratios);
    ratios.push_back(brief_ratios);
    std::printf("the brief: %.1f s for %zu conditions, %u at a time\n", r.brief_wall_s, r.rows.size(), study.brief_jobs);
  }
  double top = 2.0;
  for (const auto& v : ratios)
    for (double x : v)
      if (std::isfinite(x)) top = std::max(top, std::ceil(x));
  top = std::min(top, 10.0);
  for (auto& v : ratios)  // a plan into a lower rank of areas: a full bar
    for (double& x : v)
      if (std::isinf(x)) x = top;
  folder->commit({{"quality.csv", r.csv},
                  {"best-known.csv", r.best_csv},
                  {"quality.png", barChartPng("Verified cost / best known, by wind (from-speed) and budget; dashed: 5% above" +
                                                  std::string(any_lower_rank ? "; full bar: into a lower-priority area" : ""),
                                              labels, ratios, series, top,
                                              [](double x) { return fmt::format("{:g}x", x); }, 1.05)}});
  progress("bench: results in " + args.required("out"));
  return kExitOk;
}

/// The site's request, with --iterations as the budget when given.
PlanRequest benchRequest(const Site& site, const Args& args) {
  PlanRequest base = PlanRequest::forSite(site);
  if (auto v = args.count("iterations")) {
    if (*v == 0) throw InputError("--iterations: must be at least 1");
    base.settings.iterations = *v;
  }
  return base;
}

/// The brief grid of --directions by --speeds (default 0-315 by 45 at 5 and 10 kt).
std::vector<BriefingCondition> gridFromFlags(const Args& args) {
  std::vector<double> speeds_ms;
  for (double kt : numberListFlag(args, "speeds", {5, 10})) {
    if (!(kt >= 0 && kt < 40)) throw InputError(fmt::format("--speeds: {:g} kt is not a wind speed from 0 to 40 kt", kt));
    speeds_ms.push_back(knotsToMs(kt));
  }
  const std::vector<double> directions = numberListFlag(args, "directions", {0, 45, 90, 135, 180, 225, 270, 315});
  for (double d : directions)
    if (!(d >= 0 && d <= 360)) throw InputError(fmt::format("--directions: {:g} is not a compass direction", d));
  return windGridConditions(directions, speeds_ms);
}

int runLoadBench(const std::string& site_path, const Args& args) {
  auto site = loadSiteForCommand(site_path);
  const LoadSpec load = loadLoadFile(args.get("load-file").value_or("loads/fifteen-students-first.json"), *site);
  std::vector<size_t> sizes;
  for (double n : numberListFlag(args, "sizes", {2, 6, 10, 15})) {
    if (!(n >= 1 && n <= static_cast<double>(load.jumpers.size()) && n == std::floor(n)))
      throw InputError(fmt::format("--sizes: {:g} is not a load size from 1 to the {} jumpers of {}", n,
                                   load.jumpers.size(), load.file));
    sizes.push_back(static_cast<size_t>(n));
  }
  const PlanRequest base = benchRequest(*site, args);
  const std::vector<BriefingCondition> grid = gridFromFlags(args);
  auto folder = outputFolderFlag(args, "bench-load");
  const unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  progress(fmt::format("bench: loads of {} jumpers (the first of {}) on {}, {} conditions, {} at a time",
                       fmt::join(sizes, ", "), load.file, site->name, grid.size(), jobs));
  const LoadStudyResult r = runLoadStudy(base, load, sizes, grid, jobs);
  std::printf("loads on %s: every jumper planned in landing order, kept apart; each plan through both verifiers, "
              "every pair checked every 0.1 s\n",
              site->name.c_str());
  std::printf("%5s %11s %9s %13s %9s %9s %9s %12s %12s %14s %14s %10s\n", "size", "success", "refused", "moved run ok",
              "reordered", "median s", "max s", "median cost", "extra cost", "min horiz m", "min dist m", "peak MiB");
  for (size_t k = 0; k < sizes.size(); ++k) {
    std::vector<double> times, costs, extra;
    size_t ok = 0, n = 0, refused = 0, moved_ok = 0, reordered = 0;
    double min_h = std::numeric_limits<double>::infinity(), min_d = min_h;
    for (const LoadStudyRow& row : r.rows) {
      if (row.size != sizes[k]) continue;
      ++n;
      times.push_back(row.wall_s);
      refused += row.openings_refused > 0;
      moved_ok += row.moved_jump_run_verified.value_or(false);
      reordered += row.reordered;
      if (!row.verified) continue;
      ++ok;
      costs.push_back(row.total_cost);
      if (row.alone_total_cost > 0) extra.push_back(row.total_cost / row.alone_total_cost);
      min_h = std::min(min_h, row.min_horizontal_m);
      min_d = std::min(min_d, row.min_distance_m);
    }
    std::printf("%5zu %5zu of %-3zu %9zu %6zu of %-3zu %9zu %9.1f %9.1f %12.3f %11.2fx %14s %14s %10.0f\n", sizes[k], ok,
                n, refused, moved_ok, refused, reordered, quantile(times, 0.5), quantile(times, 1.0), quantile(costs, 0.5), quantile(extra, 0.5),
                std::isfinite(min_h) ? fmt::format("{:.1f}", min_h).c_str() : "-",
                std::isfinite(min_d) ? fmt::format("{:.1f}", min_d).c_str() : "-", r.peak_rss_mib[k]);
  }
  std::printf("(extra cost: the load's total bank effort over the same jumpers each planned alone, median over the "
              "conditions that verified; min horiz: the smallest distance over the ground between two canopies less "
              "than the vertical separation apart in height; refused: conditions where the jump run put an opening where "
              "the site's rules forbid flying; moved run ok: of those, how many verified when planned again with the "
              "jump run the sheet advises; reordered: conditions where priority repair's order stood)\n");
  folder->commit({{"load.csv", r.csv}});
  return kExitOk;
}

int runRobustBench(const std::string& site_path, const Args& args) {
  auto site = loadSiteForCommand(site_path);
  RobustStudy study;
  if (auto v = args.get("spec")) study.spec = namingFlag("--spec", [&] { return parseRobustSpec(*v); });
  if (study.spec.empty() || study.spec.pending())
    throw InputError("--spec: give a box to plan for, e.g. 4kt,20deg (the bench's winds are what-ifs, with no "
                     "forecast spread)");
  study.jobs = std::max(1u, std::thread::hardware_concurrency());
  const PlanRequest base = benchRequest(*site, args);
  const std::vector<BriefingCondition> grid = gridFromFlags(args);
  auto folder = outputFolderFlag(args, "bench-robust");
  progress(fmt::format("bench: robustness on {}, {} conditions, {} at a time; robust plans for {}", site->name,
                       grid.size(), study.jobs, study.spec.words()));
  const RobustStudyResult r = runRobustStudy(base, grid, study);

  std::printf("robustness on %s (pilot model following the track; every flight judged by the independent check)\n",
              site->name.c_str());
  std::printf("nominal plans surviving each box of wind error (25 winds each):\n%-16s %8s", "condition",
              "nominal");
  for (const RobustSpec& b : study.boxes) std::printf(" %10s", b.text().c_str());
  std::printf(" | robust %-10s %6s %7s %7s %s\n", study.spec.text().c_str(), "ratio", "plan s", "robust s",
              fmt::format("denser grid ({0}x{0} winds)", 2 * study.dense_steps + 1).c_str());
  std::vector<size_t> survived(study.boxes.size(), 0);
  size_t planned = 0, robust = 0, dense = 0;
  std::vector<double> ratios, nominal_s, robust_s;
  for (const RobustRow& row : r.rows) {
    std::printf("%-16s %8s", row.condition.c_str(),
                row.nominal_cost ? fmt::format("{:.3f}", *row.nominal_cost).c_str() : "none");
    for (size_t b = 0; b < row.survives.size(); ++b) {
      std::printf(" %10s", !row.nominal_cost ? "" : row.survives[b] ? "yes" : "no");
      survived[b] += row.survives[b];
    }
    nominal_s.push_back(row.nominal_s);
    if (!row.nominal_cost) {
      std::printf(" |\n");
      continue;
    }
    ++planned;
    robust_s.push_back(row.robust_s);
    if (row.robust) {
      ++robust;
      dense += row.dense_pass;
      ratios.push_back(row.robust_cost / *row.nominal_cost);
      std::printf(" | %-17.3f %5.2fx %7.2f %7.2f %s\n", row.robust_cost, ratios.back(), row.nominal_s, row.robust_s,
                  row.dense_pass ? fmt::format("pass ({} winds, {} left out)", row.dense_flights, row.dense_left_out).c_str()
                                 : ("FAIL " + row.dense_failure).c_str());
    } else {
      std::printf(" | %-17s %6s %7.2f %7.2f\n", "NOT ROBUST", "", row.nominal_s, row.robust_s);
    }
  }
  std::printf("%-16s %8s", "survived", fmt::format("{}/{}", planned, r.rows.size()).c_str());
  for (size_t b = 0; b < study.boxes.size(); ++b)
    std::printf(" %10s", fmt::format("{:.0f}%", planned ? 100.0 * survived[b] / planned : 0.0).c_str());
  std::printf("\nrobust for %s: %zu of %zu plans; %zu of those pass the denser grid; median cost ratio %s; median "
              "time %.2f s planning for the forecast, %.2f s more for the box\n",
              study.spec.text().c_str(), robust, planned, dense,
              ratios.empty() ? "none" : fmt::format("{:.2f}", quantile(ratios, 0.5)).c_str(), quantile(nominal_s, 0.5),
              quantile(robust_s, 0.5));
  folder->commit({{"robust.csv", r.csv}});
  progress("bench: results in " + args.required("out"));
  return kExitOk;
}

int runBench(const Args& args) {
  const std::string out = args.required("out");
  const std::string site_path = args.get("site").value_or("sites/paper-sample.json");
  if (args.has("maps")) return runMapScalingBench(site_path, args);
  if (args.has("quality")) return runQualityBench(site_path, args);
  if (args.has("robust")) return runRobustBench(site_path, args);
  if (args.has("load")) return runLoadBench(site_path, args);
  auto site = loadSiteForCommand(site_path);
  RuntimeStudy study;
  study.methods = methodsFlag(args);
  study.budgets_s = budgetsFlag(args);
  study.runs = args.count("runs").value_or(20);
  if (study.runs < 1 || study.runs > 1000) throw InputError("--runs: must be from 1 to 1000");
  const double sensitivity_s = args.number("sensitivity-time").value_or(1.0);
  if (!(sensitivity_s > 0 && sensitivity_s <= 600)) throw InputError("--sensitivity-time: must be in (0, 600] seconds");
  const unsigned threads = threadsFlag(args);
  auto folder = outputFolderFlag(args, "bench");
  progress(fmt::format("bench: {} search thread{} per plan, every method alike", threads, threads == 1 ? "" : "s"));

  PlanRequest base = PlanRequest::forSite(*site);
  base.settings.threads = threads;
  std::vector<std::string> names;
  for (Method m : study.methods) names.push_back(methodName(m));
  const RuntimeResult runtime = runRuntimeStudy(base, study);
  printRuntimeTable(site->name, study, runtime);
  std::vector<std::pair<std::string, std::string>> files = {
      {"runtime.csv", runtime.csv}, {"runtime.png", costBoxPlotPng(runtime.boxes, names, study.budgets_s)}};
  if (!args.has("skip-sensitivity")) {
    const SensitivityResult s = runSensitivityStudy(base, study.methods, sensitivity_s);
    printSensitivityTable(names, s, sensitivity_s);
    files.emplace_back("sensitivity.csv", s.csv);
    files.emplace_back("sensitivity.png",
                       successBarChartPng("Success rate by wind speed and direction, opening heading and start point",
                                          s.labels, s.rates, names));
  }
  folder->commit(std::move(files));
  progress("bench: results in " + out);
  return kExitOk;
}

}  // namespace

Subcommand declareBenchCommand(CLI::App& root) {
  CLI::App* app = addSubcommand(root, "bench", "The paper's runtime and sensitivity analyses, methods side by side; --maps: map scaling", kDescription, kFooter);
  addValueFlag(*app, "out", "DIR", "The output folder (required; created if needed)", "Required");
  addValueFlag(*app, "site", "SITE.json", "The site (default sites/paper-sample.json)", "Bench");
  addValueFlag(*app, "methods", "A,B", "Methods to compare (default sst,sst-smooth)", "Bench");
  addValueFlag(*app, "budgets", "S1,S2,...", "Planning budgets, seconds (default 1,5)", "Bench");
  addValueFlag(*app, "runs", "N", "Seeds per budget (default 20)", "Bench");
  addValueFlag(*app, "sensitivity-time", "SECONDS", "Budget for each sensitivity run (default 1)", "Bench");
  app->add_flag("--skip-sensitivity", "Runtime analysis only")->group("Bench");
  addValueFlag(*app, "threads", "N", "Parallel searches per plan, for every method; with --quality, plans at a time, each one "
               "search thread (default: the CPU count)", "Bench");
  app->add_flag("--maps",
                "Instead: how the work grows with the map. Site check, render and plan\n"
                "(seed 1, 2000 iterations) on the sample's map, on a 100,000-vertex\n"
                "outline and on 22,500 small volumes, with ratios to the sample -> DIR/maps.csv")
      ->group("Bench");
  app->add_flag("--quality",
                "Instead: plan quality on the site's brief grid (0-315 deg by 45, 5 and 10 kt).\n"
                "Per condition, the verified cost at each --budgets (one thread, seed 1)\n"
                "and the brief's own plan (its budget and warm starts, all cores) against\n"
                "the best known, with the ratio and the time to come within 5%\n"
                "-> DIR/quality.csv, DIR/quality.png, DIR/best-known.csv")
      ->group("Quality");
  app->add_flag("--skip-brief", "With --quality: no brief run (by default the site's own brief is run too and compared)")
      ->group("Quality");
  addValueFlag(*app, "best-runs", "N", "With --quality: long runs per condition for the best known (default 2)",
               "Quality");
  addValueFlag(*app, "best-time", "SECONDS", "With --quality: budget of each long run (default 30)", "Quality");
  addValueFlag(*app, "best-known", "FILE.csv",
               "With --quality: earlier bests (a best-known.csv this wrote) to compare with and improve on", "Quality");
  app->add_flag("--robust",
                "Instead: robustness on the site's brief grid. Per condition, whether the plan for\n"
                "the forecast survives boxes of wind error (2, 4, 6 kt and 10, 20 deg), flown by\n"
                "the pilot model; the cost and time of a plan robust for --spec, and whether\n"
                "it passes a denser grid of winds than it was planned with -> DIR/robust.csv")
      ->group("Robust");
  addValueFlag(*app, "spec", "SPEC", "With --robust: the box to plan for (default 4kt,20deg)", "Robust");
  addValueFlag(*app, "iterations", "N", "With --robust or --load: planning budget in SST iterations (default: the site's time)",
               "Robust");
  addValueFlag(*app, "directions", "D1,D2,...", "With --robust or --load: wind directions (default 0,45,...,315)",
               "Robust");
  addValueFlag(*app, "speeds", "KT1,KT2,...", "With --robust or --load: wind speeds in knots (default 5,10)", "Robust");
  app->add_flag("--load",
                "Instead: whole loads on the site's brief grid. For loads of --sizes jumpers (the\n"
                "first of --load-file), per condition: whether every jumper verifies and every pair\n"
                "keeps apart, the time, the total bank effort against each planned alone, the\n"
                "closest approach and the peak memory; loads with an opening the site refuses are\n"
                "planned again with the jump run the sheet advises -> DIR/load.csv")
      ->group("Load");
  addValueFlag(*app, "load-file", "FILE", "With --load: the load (default loads/fifteen-students-first.json)", "Load");
  addValueFlag(*app, "sizes", "N1,N2,...", "With --load: load sizes (default 2,6,10,15)", "Load");
  return {app, runBench};
}

}  // namespace dzbrief
