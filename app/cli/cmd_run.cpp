// cotransport run: simulate scenarios and write their outputs.

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/analysis/grip_loads.h"
#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/render_args.h"
#include "app/cli/scenario_runs.h"
#include "app/cli/site_report.h"
#include "app/common/atomic_file.h"
#include "app/common/printable.h"
#include "app/trajectory/trajectory_json.h"

namespace cot::cli {

namespace {

void print_effects(const EffectsSummary& e, const TeamGeometry& geometry) {
  std::string names;
  for (const auto& name : e.in_force) names += (names.empty() ? "" : ", ") + name;
  std::printf("  effects         %s\n", names.c_str());
  std::printf("  prediction      %s\n", e.prediction.c_str());
  if (e.noise) {
    std::printf("  noise           mean |e_o| = %.6f m, sd [%.2e, %.2e, %.2e] m over t = %.4g..%.4g s\n",
                e.noise->error_mean_norm, e.noise->error_std.x(), e.noise->error_std.y(), e.noise->error_std.z(),
                e.noise->window_start, e.noise->window_end);
    if (e.noise->error_norm_std) std::printf("                  sd |e_o| = %.2e m\n", *e.noise->error_norm_std);
  }
  // Without a thrust limit nothing is clipped: no limit or clipped columns.
  const bool limited = geometry.thrust_limit.has_value();
  std::printf("  thrust          robot  peak |f| x, y, z (N)       %simpulse (N s)\n",
              limited ? "limit x, y, z (N)         clipped  " : "");
  for (std::size_t i = 0; i < e.robots.size(); ++i) {
    const RobotThrust& r = e.robots[i];
    std::printf("                  %5zu  %7.4f %7.4f %7.4f  ", i, r.peak_force.x(), r.peak_force.y(), r.peak_force.z());
    if (limited)
      std::printf("  %7.4f %7.4f %7.4f  %6.1f %%", geometry.thrust_limit->x(), geometry.thrust_limit->y(),
                  geometry.thrust_limit->z(), 100.0 * r.clipped_share);
    std::printf("  %9.4g\n", r.impulse);
  }
  if (e.axis_clipped_share && limited)
    std::printf("                  clipped per axis (largest over robots): x %.1f %%, y %.1f %%, z %.1f %%\n",
                100.0 * e.axis_clipped_share->x(), 100.0 * e.axis_clipped_share->y(),
                100.0 * e.axis_clipped_share->z());
  if (e.most_clipped && limited)
    std::printf("                  clipped most: robot %zu on %c, %.1f %% of its updates, %.4g s\n",
                e.most_clipped->robot, 'x' + e.most_clipped->axis, 100.0 * e.most_clipped->share,
                e.most_clipped->seconds);
  for (const auto& f : e.faults) {
    if (f.acted_at)
      std::printf("  fault           robot %zu %s from t = %.6g s\n", f.robot, f.mode.c_str(), *f.acted_at);
    else
      std::printf("  fault           robot %zu %s at t = %.6g s: after the end of the run\n", f.robot, f.mode.c_str(),
                  f.time);
  }
}

void print_loads(const LoadsSummary& loads) {
  const std::size_t busiest = most_loaded(loads);
  if (!loads.robots.empty())
    std::printf("  grip force      peak |F_i| = %.4g N (robot %zu, t = %.3f s)\n",
                loads.robots[busiest].peak_grip_force, busiest, loads.robots[busiest].peak_grip_force_time);
  std::string finals;
  for (const auto& r : loads.robots) {
    char number[32];
    std::snprintf(number, sizeof number, "%.4g", r.final_grip_force.norm());
    finals += (finals.empty() ? "" : ", ") + std::string(number);
  }
  if (!loads.robots.empty())
    std::printf("                  final |F_i| = %s N (robots 0 to %zu)\n", finals.c_str(), loads.robots.size() - 1);
  std::printf("  internal force  peak %.4g N (t = %.3f s), final %.4g N; grasp %s\n", loads.peak_internal_force,
              loads.peak_internal_force_time, loads.final_internal_force, loads.grasp_case.c_str());
}

std::string part_text(int part) { return part == kPayloadPart ? "payload" : "robot " + std::to_string(part); }

void print_obstacles(const ObstaclesSummary& o, const Trajectory& tr, const Scenario& scenario) {
  std::string list;
  for (const auto& obstacle : scenario.obstacles) {
    const bool mesh = std::holds_alternative<MeshShape>(obstacle.shape);
    list += (list.empty() ? "" : ", ") + obstacle.name + (mesh ? " (mesh, as its convex hull)" : "");
  }
  std::printf("  obstacles       %zu: %s\n", scenario.obstacles.size(), list.c_str());
  const auto name = [&](int k) { return tr.geometry.obstacles[static_cast<std::size_t>(k)].name; };
  std::printf("  clearance       least %.4f m at t = %.3f s (%s, %s)\n", o.min_clearance, o.min_clearance_time,
              part_text(o.min_clearance_pair.part).c_str(), name(o.min_clearance_pair.obstacle).c_str());
  if (o.first_contact_time)
    std::printf(
        "  contacts        first at t = %.3f s (%s on %s); %lld events, per-step peak %.4g N at t = %.3f s, "
        "impulse %.4g N s%s\n",
        *o.first_contact_time, part_text(o.first_contact_pair->part).c_str(),
        name(o.first_contact_pair->obstacle).c_str(), o.contact_events, o.peak_normal_force, o.peak_normal_force_time,
        o.contact_impulse, o.ends_in_contact ? "; ends in contact" : "");
  else
    std::printf("  contacts        none\n");
  if (!o.episodes.empty())
    std::printf("  episodes        %lld (touches under %.3g s apart joined); the largest %zu by impulse:\n",
                o.contact_episodes, kContactEpisodeGap, o.episodes.size());
  for (const auto& e : o.episodes)
    std::printf("                  %s on %s from t = %.3f s for %.4g s: impulse %.4g N s, mean force %.4g N\n",
                part_text(e.pair.part).c_str(), name(e.pair.obstacle).c_str(), e.start, e.duration, e.impulse,
                e.mean_force);
  std::printf("  outcome         %s\n", o.outcome.c_str());
}

void print_summary(const CompletedRun& run, const std::filesystem::path& trajectory_file) {
  const Summary& s = run.trajectory.summary;
  std::printf("%s: %.6g s simulated in %lld steps, %.3f s wall\n", run.scenario.name.c_str(), run.trajectory.t.back(),
              s.steps, run.wall_seconds);
  std::printf("  team            %zu robots, %s\n", run.trajectory.robot_count(),
              printable(controllers::describe(run.scenario.controller)).c_str());
  std::printf("  final error     |e_o|  = %.9f m  [%.6f, %.6f, %.6f]\n", s.final_error_norm, s.final_error.x(),
              s.final_error.y(), s.final_error.z());
  if (s.has_prediction)
    std::printf("  theory          |e_o*| = %.9f m  (|rho_o|/N; difference %.2e m)\n", s.predicted_error_norm,
                std::abs(s.final_error_norm - s.predicted_error_norm));
  if (s.tracking) {
    const TrackingSummary& t = *s.tracking;
    std::printf("  tracking        |e_o| to r(t) while it moves (%.4g s): mean %.6f m, max %.6f m (t = %.3f s)\n",
                t.moving_time, t.error_mean, t.error_max, t.error_max_time);
    std::printf("                  lag %.6f m behind r(t) at t = %.3f s (v = %.4g m/s)", t.lag, t.lag_time, t.speed);
    if (t.predicted_lag)
      std::printf("; theory%s %.6f m", run.scenario.controller.type == "pd" ? " kd*v/kp =" : "", *t.predicted_lag);
    std::printf("\n");
  }
  if (s.attitude) {
    std::printf("  attitude        final error to the reference attitude %.3g rad", s.attitude->final_error);
    if (s.attitude->predicted_final_error) std::printf(" (theory %.3g rad)", *s.attitude->predicted_final_error);
    std::printf("\n");
  }
  if (s.effects) print_effects(*s.effects, run.trajectory.geometry);
  if (s.loads) print_loads(*s.loads);
  if (s.obstacles) print_obstacles(*s.obstacles, run.trajectory, run.scenario);
  if (s.settled)
    std::printf("  settled         yes, from t = %.3f s\n", *s.settling_time);
  else
    std::printf("  settled         no\n");
  std::printf("  trajectory      %s\n", printable(trajectory_file.string()).c_str());
}

}  // namespace

int run_command(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  std::string out_dir = "out";
  RenderArgs render_args;
  bool standalone = false;
  std::string timeout_text;
  ArgParser parser("run SCENARIO.json... [options]",
                   "Simulates each scenario, writes OUT/<name>.trajectory.json and renders OUT/<name>.mp4\n"
                   "(unless --no-video), prints a summary (final payload error, the theory's prediction, grip loads,\n"
                   "whether and when it settled) and updates the folder's viewer site, OUT/index.html.\n"
                   "All scenarios are checked before any is run; a bad one exits with code 2.");
  parser.positionals(&files, 1);
  parser.option("--out", &out_dir, "DIR", "output folder (created if missing; default: out)");
  render_args.declare(parser);
  parser.flag("--standalone", &standalone,
              "also write OUT/<name>.html: viewer and run in one file that opens from disk");
  declare_timeout(parser, &timeout_text);
  if (!parser.parse(args)) return kExitOk;
  const std::optional<double> timeout = parse_timeout(timeout_text);
  check_output_folder("--out", out_dir);
  const render::RenderOptions render_options = render_args.options();

  const auto scenarios = load_scenarios(files);
  const CreatedFolder out_folder(out_dir);
  remove_stale_temporaries(out_dir);
  SiteResult site;
  for (const auto& scenario : scenarios) {
    // In a worker where the law is a plug-in: its files are written only
    // once its last call came back, and the site it updated comes back here.
    const std::string site_text = run_guarded(scenario, timeout, [&] {
      CompletedRun run = simulate_scenario(scenario);
      print_warnings(run, render_options.quiet);
      const auto trajectory_file = write_trajectory_file(out_dir, run.trajectory, run.scenario, run.mass);
      print_summary(run, trajectory_file);
      render_and_report(run.trajectory, out_dir, render_options);
      // The folder's site lists every run in it, these and earlier ones; this
      // run goes in from memory, as its file would read back (its last use).
      const SiteResult updated = update_site(out_dir, std::move(run.trajectory), run.scenario, run.mass,
                                             trajectory_file, SiteOptions{standalone});
      print_skipped(updated, render_options.quiet);
      return nlohmann::json{{"listed", updated.listed}, {"skipped", updated.skipped}}.dump();
    });
    const nlohmann::json site_json = nlohmann::json::parse(site_text);
    site =
        SiteResult{site_json.at("listed").get<std::size_t>(), site_json.at("skipped").get<std::vector<std::string>>()};
  }
  print_site(site, out_dir);
  return kExitOk;
}

}  // namespace cot::cli
