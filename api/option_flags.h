// Option rows (planner/option_table.h) as CLI11 flags, for palletctl and
// palletbench: one flag per row with a flag name, `--<flag>` for numbers and
// choices, `--<flag>` / `--no-<flag>` for bools; the help is the row's help,
// unit and default (of the struct the caller passes). Choice flags take their
// names in any case, `_` for `-` (`multi-sided`, `MULTI_SIDED`). A flag not
// given leaves its option alone. Numbers are range-checked by whoever reads
// the result (palletd names the field; palletbench validates the struct).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/status/status.h"
#include "api/option_proto.h"
#include "planner/option_table.h"

namespace palletplan {

// "k_max" style spelling of a choice name: lower case, `_` -> `-`.
std::string ChoiceKey(std::string s);

template <typename P>
class OptionFlags {
 public:
  // Adds a flag for every row of `table` with a flag (and, with
  // `bench_aliases`, its older palletbench spellings) to `app` in `group`.
  // `api_only`: only rows with in_api. REQUIRES: called once.
  void Add(CLI::App* app, const OptionTable<P>& table, const std::string& group,
           const P& defaults = P{}, bool bench_aliases = false, bool api_only = true) {
    for (const OptionSpec<P>& o : table) {
      if (*o.flag == '\0' || (api_only && !o.in_api)) continue;
      Entry e{&o, nullptr, std::make_shared<double>(0), std::make_shared<std::string>()};
      std::string names = std::string("--") + o.flag;
      std::string help = o.help;
      if (*o.unit) help += ", " + std::string(o.unit);
      if (o.kind == OptionKind::kEnum) {
        help += ": ";
        for (size_t i = 0; i < o.choices.size(); ++i)
          help += (i ? ", " : "") + std::string(o.choices[i].flag);
      }
      help += " (default " + FlagDefault(o, defaults) + ")";
      std::vector<std::string> aliases;
      if (bench_aliases && *o.bench_aliases) aliases = Split(o.bench_aliases);
      if (o.kind == OptionKind::kBool) {
        names += ",!--no-" + std::string(o.flag);
        for (const std::string& a : aliases) names += (a.rfind("no-", 0) == 0 ? ",!--" : ",--") + a;
        e.flag_value = std::make_shared<bool>(false);
        e.opt = app->add_flag(names, *e.flag_value, help);
      } else {
        for (const std::string& a : aliases) names += ",--" + a;
        if (o.kind == OptionKind::kEnum) {
          std::vector<std::string> keys;
          for (const OptionChoice& c : o.choices) keys.push_back(c.flag);
          e.opt = app->add_option(names, *e.choice, help)
                      ->transform(CLI::IsMember(keys, ChoiceKey));
        } else if (o.kind == OptionKind::kInt) {
          e.int_value = std::make_shared<long long>(0);
          e.opt = app->add_option(names, *e.int_value, help);
        } else {
          e.opt = app->add_option(names, *e.number, help);
        }
      }
      e.opt->group(group);
      entries_.push_back(std::move(e));
    }
  }

  // Writes the flags that were given into the struct.
  void ApplyTo(P* out) const {
    for (const Entry& e : entries_)
      if (e.opt->count() > 0) e.spec->set(*out, Value(e));
  }

  // Writes the flags that were given into the option message (fields named
  // as the rows). Errors: INTERNAL on a table / proto mismatch.
  absl::Status ApplyTo(google::protobuf::Message* message) const {
    for (const Entry& e : entries_) {
      if (e.opt->count() == 0) continue;
      if (absl::Status s = WriteProtoOption(message, e.spec->name, Value(e), e.spec->choices);
          !s.ok())
        return s;
    }
    return absl::OkStatus();
  }

 private:
  struct Entry {
    const OptionSpec<P>* spec;
    CLI::Option* opt;
    std::shared_ptr<double> number;
    std::shared_ptr<std::string> choice;
    std::shared_ptr<long long> int_value = nullptr;
    std::shared_ptr<bool> flag_value = nullptr;
  };

  static double Value(const Entry& e) {
    switch (e.spec->kind) {
      case OptionKind::kBool: return *e.flag_value ? 1 : 0;
      case OptionKind::kInt: return static_cast<double>(*e.int_value);
      case OptionKind::kEnum:
        for (const OptionChoice& c : e.spec->choices)
          if (*e.choice == c.flag) return c.value;
        return 0;
      case OptionKind::kReal: break;
    }
    return *e.number;
  }

  static std::string FlagDefault(const OptionSpec<P>& o, const P& defaults) {
    if (o.kind == OptionKind::kEnum) {
      const int v = static_cast<int>(o.get(defaults));
      for (const OptionChoice& c : o.choices)
        if (c.value == v) return c.flag;
    }
    return DefaultText(o, defaults);
  }

  static std::vector<std::string> Split(const std::string& s) {
    std::vector<std::string> out;
    size_t start = 0;
    for (size_t i = 0; i <= s.size(); ++i) {
      if (i == s.size() || s[i] == ',') {
        if (i > start) out.push_back(s.substr(start, i - start));
        start = i + 1;
      }
    }
    return out;
  }

  std::vector<Entry> entries_;
};

}  // namespace palletplan
