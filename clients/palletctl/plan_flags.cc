#include "clients/palletctl/plan_flags.h"

#include <cctype>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace palletplan::palletctl {
namespace {

namespace v1 = palletplan::v1;

// Binds option `name` to a fresh value; `apply` is called with the message
// and the value when the option was given.
template <typename T, typename Msg>
std::function<void(Msg*)> Bind(CLI::App* app, const std::string& name, const std::string& help,
                               const std::string& group, std::function<void(Msg*, T)> set) {
  auto value = std::make_shared<T>();
  CLI::Option* opt = app->add_option(name, *value, help)->group(group);
  return [opt, value, set](Msg* msg) {
    if (opt->count() > 0) set(msg, *value);
  };
}

// A --name / --no-name pair bound to an optional bool field.
template <typename Msg>
std::function<void(Msg*)> BindBool(CLI::App* app, const std::string& name,
                                   const std::string& help, const std::string& group,
                                   std::function<void(Msg*, bool)> set) {
  auto value = std::make_shared<bool>(false);
  CLI::Option* opt =
      app->add_flag("--" + name + ",!--no-" + name, *value, help)->group(group);
  return [opt, value, set](Msg* msg) {
    if (opt->count() > 0) set(msg, *value);
  };
}

// Option `name` taking one of the names of `choices`, in any case and with
// `_` for `-` (`multi-sided`, `MULTI_SIDED`); `set` is called with the
// matching value when the option was given (CLI11 rejects any other name).
std::string ChoiceKey(std::string s) {
  for (char& c : s) c = c == '_' ? '-' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

template <typename Msg, typename E>
std::function<void(Msg*)> BindChoice(CLI::App* app, const std::string& name,
                                     const std::string& help, const std::string& group,
                                     std::vector<std::pair<std::string, E>> choices,
                                     std::function<void(Msg*, E)> set) {
  auto value = std::make_shared<std::string>();
  std::vector<std::string> names;
  for (const auto& [n, v] : choices) names.push_back(n);
  CLI::Option* opt = app->add_option(name, *value, help)
                         ->transform(CLI::IsMember(names, ChoiceKey))
                         ->group(group);
  return [opt, value, choices = std::move(choices), set](Msg* msg) {
    if (opt->count() == 0) return;
    for (const auto& [n, v] : choices)
      if (n == *value) set(msg, v);
  };
}

constexpr char kPlanner[] = "Planner options (override the order file's options)";
constexpr char kReplay[] = "Replay options (physics verification)";

template <typename Msg>
void AddReplayFlags(CLI::App* app, std::vector<std::function<void(Msg*)>>* out,
                    std::function<v1::ReplayOptions*(Msg*)> get) {
  auto real = [&](const std::string& flag, const std::string& help,
                  void (v1::ReplayOptions::*setter)(double)) {
    out->push_back(Bind<double, Msg>(app, flag, help, kReplay, [get, setter](Msg* m, double v) {
      (get(m)->*setter)(v);
    }));
  };
  real("--friction", "contact friction coefficient (default 0.5)",
       &v1::ReplayOptions::set_friction);
  real("--time-step", "fixed time step, s (default 0 = automatic)",
       &v1::ReplayOptions::set_time_step_s);
  out->push_back(Bind<int, Msg>(app, "--solver-iterations", "solver iterations (default 20)",
                                kReplay, [get](Msg* m, int v) {
                                  get(m)->set_solver_iterations(v);
                                }));
  real("--settle-per-box", "settling time after each box, s (default 0.25)",
       &v1::ReplayOptions::set_settle_per_box_s);
  real("--final-settle", "settling time of the finished load, s (default 2)",
       &v1::ReplayOptions::set_final_settle_s);
  real("--max-displacement", "verdict threshold, mm (default 10)",
       &v1::ReplayOptions::set_max_displacement_mm);
  real("--max-rotation", "verdict threshold, degrees (default 2)",
       &v1::ReplayOptions::set_max_rotation_deg);
  out->push_back(BindBool<Msg>(app, "transport-test",
                               "run / skip the transport test (default: run)", kReplay,
                               [get](Msg* m, bool v) { get(m)->set_transport_test(v); }));
  real("--transport-max-g", "highest horizontal acceleration tried, g (default 0.5)",
       &v1::ReplayOptions::set_transport_max_g);
  real("--transport-step-g", "step between acceleration levels, g (default 0.05)",
       &v1::ReplayOptions::set_transport_step_g);
  real("--transport-hold", "time each level is held, s (default 1)",
       &v1::ReplayOptions::set_transport_hold_s);
}

}  // namespace

void PlanFlags::AddTo(CLI::App* app) {
  using Opts = v1::PlanOptions;
  auto integer = [&](const std::string& flag, const std::string& help,
                     void (Opts::*setter)(int32_t)) {
    appliers_.push_back(Bind<int, Opts>(app, flag, help, kPlanner, [setter](Opts* o, int v) {
      (o->*setter)(v);
    }));
  };
  auto real = [&](const std::string& flag, const std::string& help,
                  void (Opts::*setter)(double)) {
    appliers_.push_back(Bind<double, Opts>(app, flag, help, kPlanner,
                                           [setter](Opts* o, double v) { (o->*setter)(v); }));
  };
  integer("--k-max", "largest k of the sweep (default 25)", &Opts::set_k_max);
  integer("--k-step", "step of the k sweep (default 5)", &Opts::set_k_step);
  integer("--k-fixed", "run only this k, no sweep (default 0 = sweep)", &Opts::set_k_fixed);
  integer("--resolution", "grid resolution, mm per cell (default 10)", &Opts::set_resolution_mm);
  integer("--height-tolerance", "heights within this count as one level, mm (default 10)",
          &Opts::set_height_tolerance_mm);
  real("--w-base-supports", "weight of the base-supports criterion (default 1)",
       &Opts::set_w_base_supports);
  real("--w-sides-supported", "weight of the sides-supported criterion (default 1)",
       &Opts::set_w_sides_supported);
  real("--w-surface-support", "weight of the surface-support criterion (default 1)",
       &Opts::set_w_surface_support);
  real("--w-base-height", "weight of the base-height criterion (default 1)",
       &Opts::set_w_base_height);
  real("--w-volume", "weight of the volume criterion (default 1)", &Opts::set_w_volume);
  real("--base-support-min-fraction",
       "share of the base a box below must carry to count as a support (default 0.25)",
       &Opts::set_base_support_min_fraction);
  real("--w-density", "weight of stack density in the global score (default 1)",
       &Opts::set_w_density);
  real("--support-divisor", "divisor of avg box support in the global score (default 2.5)",
       &Opts::set_support_divisor);
  real("--com-margin", "statics margin past the centre of mass, fraction of a side (default 0.05)",
       &Opts::set_com_margin_fraction);
  real("--min-base-support", "minimum supported share of a base (default 0)",
       &Opts::set_min_base_support_fraction);
  real("--time-limit", "planning time limit, s; best plan so far after it (default 0 = none)",
       &Opts::set_time_limit_s);
  appliers_.push_back(BindBool<Opts>(app, "verify",
                                     "run / skip the physics replay (default: run)", kPlanner,
                                     [](Opts* o, bool v) { o->set_verify(v); }));
  appliers_.push_back(BindBool<Opts>(
      app, "replan-unstable",
      "re-plan with stricter statics when the replay says UNSTABLE (default: on)", kPlanner,
      [](Opts* o, bool v) { o->set_replan_unstable(v); }));

  appliers_.push_back(BindChoice<Opts, v1::RobotModel>(
      app, "--robot",
      "robot model of the loading sequence: one-sided (default), multi-sided, top-front",
      kPlanner,
      {{"one-sided", v1::ROBOT_ONE_SIDED},
       {"multi-sided", v1::ROBOT_MULTI_SIDED},
       {"top-front", v1::ROBOT_TOP_FRONT}},
      [](Opts* o, v1::RobotModel v) { o->set_robot_model(v); }));
  appliers_.push_back(BindChoice<Opts, v1::DensityBounds>(
      app, "--density-bounds",
      "what the global score's density is measured against: stack (default, the stack's "
      "bounding box) or pallet (pallet footprint x stack height)",
      kPlanner, {{"stack", v1::DENSITY_BOUNDS_STACK}, {"pallet", v1::DENSITY_BOUNDS_PALLET}},
      [](Opts* o, v1::DensityBounds v) { o->set_density_bounds(v); }));
  appliers_.push_back(BindChoice<Opts, v1::LocalCandidates>(
      app, "--local-candidates",
      "children of a search state: per-state (default, the k best drops of all drop maps) or "
      "per-map (the k best of every drop map)",
      kPlanner,
      {{"per-state", v1::LOCAL_CANDIDATES_PER_STATE}, {"per-map", v1::LOCAL_CANDIDATES_PER_MAP}},
      [](Opts* o, v1::LocalCandidates v) { o->set_local_candidates(v); }));
  appliers_.push_back(BindChoice<Opts, v1::SweepChoice>(
      app, "--sweep-choice",
      "which run of the k sweep is the plan: score (default, the best global score) or volume "
      "(the most box volume)",
      kPlanner, {{"score", v1::SWEEP_CHOICE_GLOBAL_SCORE}, {"volume", v1::SWEEP_CHOICE_VOLUME}},
      [](Opts* o, v1::SweepChoice v) { o->set_sweep_choice(v); }));

  appliers_.push_back(BindBool<Opts>(
      app, "robot-constraint",
      "robot-packability for --robot as a hard constraint on drops (default: off)", kPlanner,
      [](Opts* o, bool v) { o->set_robot_constraint(v); }));

  AddReplayFlags<Opts>(app, &appliers_, [](Opts* o) { return o->mutable_replay(); });
}

void PlanFlags::ApplyTo(v1::PlanOptions* options) const {
  for (const auto& apply : appliers_) apply(options);
}

void PlanFlags::AddReplayTo(CLI::App* app) {
  AddReplayFlags<v1::ReplayOptions>(app, &replay_appliers_,
                                          [](v1::ReplayOptions* r) { return r; });
}

void PlanFlags::ApplyReplayTo(v1::ReplayOptions* replay) const {
  for (const auto& apply : replay_appliers_) apply(replay);
}

}  // namespace palletplan::palletctl
