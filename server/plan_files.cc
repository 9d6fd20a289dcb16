#include "server/plan_files.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/util/json_util.h"
#include "google/protobuf/struct.pb.h"
#include "planner/status.h"
#include "server/convert.h"

namespace palletplan {
namespace {

absl::StatusOr<std::string> ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return absl::NotFoundError(absl::StrCat(path, ": cannot open: ", std::strerror(errno)));
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) return absl::DataLossError(absl::StrCat(path, ": read error"));
  return buf.str();
}

// Prefixes the message of a non-OK status with "<path>: ".
absl::Status InFile(const std::string& path, const absl::Status& s) {
  if (s.ok()) return s;
  return absl::Status(s.code(), absl::StrCat(path, ": ", s.message()));
}

// ParseJson, with unknown fields ignored or not.
absl::Status Parse(absl::string_view json, absl::string_view source, bool ignore_unknown,
                   google::protobuf::Message* message) {
  message->Clear();
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = ignore_unknown;
  const auto status = google::protobuf::util::JsonStringToMessage(
      google::protobuf::StringPiece(json.data(), json.size()), message, options);
  if (!status.ok()) {
    // Protobuf's text: "<path>: <what>", the path empty at the root, and for
    // syntax errors a copy of the line with a caret below it: one line kept.
    std::string what(status.message());
    what = what.substr(0, what.find('\n'));
    if (absl::StartsWith(what, ": ")) what = what.substr(2);
    return absl::InvalidArgumentError(absl::StrCat(
        source, ": not a valid ", message->GetDescriptor()->full_name(), " (JSON): ", what));
  }
  return absl::OkStatus();
}

// How deeply arrays and objects nest in the JSON `text` (strings, in double
// or single quotes as protobuf allows, skipped).
int NestingDepth(absl::string_view text) {
  int depth = 0, deepest = 0;
  char quote = 0;  // the open string's quote, 0 outside strings
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quote != 0) {
      if (c == '\\') ++i;
      else if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

// Deeper than this, a foreign plan is rejected before it is read as a Struct
// (protobuf's Struct reader slows down with the square of the depth).
constexpr int kMaxForeignDepth = 100;

// The field of `d` named `key` (its proto or its JSON name), or nullptr.
const google::protobuf::FieldDescriptor* FieldNamed(const google::protobuf::Descriptor& d,
                                                    const std::string& key) {
  if (const auto* f = d.FindFieldByName(key)) return f;
  for (int i = 0; i < d.field_count(); ++i)
    if (d.field(i)->json_name() == key) return d.field(i);
  return nullptr;
}

// Removes from the JSON object `o` every key that names no field of `d`, in
// nested messages too, and adds the removed keys' paths to `removed` (array
// elements as [*]). Map fields and well-known types keep their own JSON and
// are left as they are.
void DropUnknownKeys(google::protobuf::Struct& o, const google::protobuf::Descriptor& d,
                     const std::string& path, std::set<std::string>& removed) {
  auto& fields = *o.mutable_fields();
  for (auto it = fields.begin(); it != fields.end();) {
    const google::protobuf::FieldDescriptor* f = FieldNamed(d, it->first);
    const std::string here = path.empty() ? it->first : absl::StrCat(path, ".", it->first);
    if (f == nullptr) {
      removed.insert(here);
      it = fields.erase(it);
      continue;
    }
    const google::protobuf::Descriptor* m = f->message_type();
    if (m != nullptr && !f->is_map() && !absl::StartsWith(m->full_name(), "google.protobuf.")) {
      google::protobuf::Value& v = it->second;
      if (v.has_struct_value()) DropUnknownKeys(*v.mutable_struct_value(), *m, here, removed);
      if (v.has_list_value()) {
        for (google::protobuf::Value& e : *v.mutable_list_value()->mutable_values())
          if (e.has_struct_value())
            DropUnknownKeys(*e.mutable_struct_value(), *m, here + "[*]", removed);
      }
    }
    ++it;
  }
}

}  // namespace

absl::Status ParseJson(absl::string_view json, absl::string_view source,
                       google::protobuf::Message* message) {
  return Parse(json, source, /*ignore_unknown=*/false, message);
}

absl::StatusOr<std::string> ReadForeignPlanFile(const std::string& path, v1::Plan* plan) {
  ASSIGN_OR_RETURN(std::string text, ReadWholeFile(path));
  const absl::Status strict = Parse(text, path, /*ignore_unknown=*/false, plan);
  if (strict.ok()) return std::string();
  if (!absl::StrContains(strict.message(), "Cannot find field")) return strict;
  // Protobuf's lenient mode would also drop a misspelt enum value, so the
  // unknown keys are removed first (on the file read by protobuf's own
  // parser, as a Struct) and what is left is read strictly.
  const std::string& plan_type = plan->GetDescriptor()->full_name();
  if (NestingDepth(text) > kMaxForeignDepth) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a valid ", plan_type,
                                                   " (JSON): nested deeper than ",
                                                   kMaxForeignDepth, " levels"));
  }
  google::protobuf::Struct json;
  if (const absl::Status s = Parse(text, path, /*ignore_unknown=*/false, &json); !s.ok()) {
    // The error as a plan's, not a Struct's.
    const std::string& struct_type = json.GetDescriptor()->full_name();
    return absl::Status(s.code(), absl::StrReplaceAll(s.message(), {{struct_type, plan_type}}));
  }
  std::set<std::string> removed;
  DropUnknownKeys(json, *plan->GetDescriptor(), "", removed);
  std::string cleaned;
  if (const auto s = google::protobuf::util::MessageToJsonString(json, &cleaned); !s.ok()) {
    return absl::InternalError(absl::StrCat(path, ": ", s.message().as_string()));
  }
  RETURN_IF_ERROR(Parse(cleaned, path, /*ignore_unknown=*/false, plan));
  return absl::StrJoin(removed, ", ");
}

std::string ToJson(const google::protobuf::Message& message, bool pretty) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = pretty;
  options.always_print_primitive_fields = true;
  options.preserve_proto_field_names = true;
  std::string out;
  // Printing a well-formed message cannot fail.
  (void)google::protobuf::util::MessageToJsonString(message, &out, options);
  return out;
}

absl::Status ReadJsonFile(const std::string& path, google::protobuf::Message* message) {
  ASSIGN_OR_RETURN(std::string text, ReadWholeFile(path));
  return ParseJson(text, path, message);
}

absl::Status WriteJsonFile(const std::string& path, const google::protobuf::Message& message) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      return absl::PermissionDeniedError(
          absl::StrCat(tmp, ": cannot create: ", std::strerror(errno)));
    }
    out << ToJson(message) << '\n';
    out.flush();
    if (!out) return absl::DataLossError(absl::StrCat(tmp, ": write error"));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    return absl::PermissionDeniedError(
        absl::StrCat(path, ": cannot write: ", std::strerror(err)));
  }
  return absl::OkStatus();
}

absl::StatusOr<v1::PlanPalletRequest> ReadPlanRequestFile(const std::string& path) {
  v1::PlanPalletRequest request;
  RETURN_IF_ERROR(ReadJsonFile(path, &request));
  return request;
}

absl::StatusOr<RawOrder> ReadOrderFile(const std::string& path) {
  ASSIGN_OR_RETURN(v1::PlanPalletRequest request, ReadPlanRequestFile(path));
  return FromProto(request);
}

absl::StatusOr<Plan> ReadPlanFile(const std::string& path, const Order& order) {
  v1::Plan plan;
  RETURN_IF_ERROR(ReadJsonFile(path, &plan));
  absl::StatusOr<Plan> out = FromProto(plan, order);
  if (!out.ok()) return InFile(path, out.status());
  return out;
}

absl::StatusOr<physics::StabilityReport> ReadPlanReport(const std::string& path) {
  v1::Plan plan;
  RETURN_IF_ERROR(ReadJsonFile(path, &plan));
  return FromProto(plan.verification());
}

absl::Status WritePlanFile(const std::string& path, const Plan& plan,
                           const physics::StabilityReport& report) {
  return WriteJsonFile(path, ToProto(plan, report));
}

}  // namespace palletplan
