#include "api/option_proto.h"

#include "absl/status/statusor.h"
#include "google/protobuf/descriptor.h"

namespace palletplan {

using google::protobuf::FieldDescriptor;

namespace {

absl::StatusOr<const FieldDescriptor*> Field(const google::protobuf::Message& message,
                                             const char* name) {
  const FieldDescriptor* f = message.GetDescriptor()->FindFieldByName(name);
  if (f == nullptr || f->is_repeated()) {
    return absl::InternalError(std::string("option ") + name + ": no such field in " +
                               message.GetDescriptor()->full_name());
  }
  return f;
}

}  // namespace

absl::Status ReadProtoOption(const google::protobuf::Message& message, const char* name,
                             const std::string& prefix, ProtoOptionValue* out) {
  absl::StatusOr<const FieldDescriptor*> field = Field(message, name);
  if (!field.ok()) return field.status();
  const FieldDescriptor* f = *field;
  const google::protobuf::Reflection* r = message.GetReflection();
  *out = ProtoOptionValue();
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32: out->value = r->GetInt32(message, f); break;
    case FieldDescriptor::CPPTYPE_INT64: out->value = static_cast<double>(r->GetInt64(message, f)); break;
    case FieldDescriptor::CPPTYPE_DOUBLE: out->value = r->GetDouble(message, f); break;
    case FieldDescriptor::CPPTYPE_BOOL: out->value = r->GetBool(message, f) ? 1 : 0; break;
    case FieldDescriptor::CPPTYPE_ENUM: {
      const int number = r->GetEnumValue(message, f);
      out->value = number;
      if (number == 0) return absl::OkStatus();  // UNSPECIFIED: not given
      const auto* value = f->enum_type()->FindValueByNumber(number);
      if (value == nullptr) {
        return absl::InvalidArgumentError(prefix + name + ": unknown value " +
                                          std::to_string(number));
      }
      out->enum_name = value->name();
      out->given = true;
      return absl::OkStatus();
    }
    default:
      return absl::InternalError(std::string("option ") + name + ": field type not supported");
  }
  out->given = f->has_presence() ? r->HasField(message, f) : out->value != 0;
  return absl::OkStatus();
}

absl::Status WriteProtoOption(google::protobuf::Message* message, const char* name, double value,
                              const std::vector<OptionChoice>& choices) {
  absl::StatusOr<const FieldDescriptor*> field = Field(*message, name);
  if (!field.ok()) return field.status();
  const FieldDescriptor* f = *field;
  const google::protobuf::Reflection* r = message->GetReflection();
  switch (f->cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32:
      r->SetInt32(message, f, static_cast<int32_t>(std::llround(value)));
      return absl::OkStatus();
    case FieldDescriptor::CPPTYPE_INT64:
      r->SetInt64(message, f, static_cast<int64_t>(std::llround(value)));
      return absl::OkStatus();
    case FieldDescriptor::CPPTYPE_DOUBLE: r->SetDouble(message, f, value); return absl::OkStatus();
    case FieldDescriptor::CPPTYPE_BOOL: r->SetBool(message, f, value != 0); return absl::OkStatus();
    case FieldDescriptor::CPPTYPE_ENUM:
      for (const OptionChoice& c : choices) {
        if (c.value != static_cast<int>(value)) continue;
        const auto* v = f->enum_type()->FindValueByName(c.proto_name);
        if (v == nullptr) break;
        r->SetEnumValue(message, f, v->number());
        return absl::OkStatus();
      }
      return absl::InternalError(std::string("option ") + name + ": no proto value for " +
                                 OptionNumber(value));
    default:
      return absl::InternalError(std::string("option ") + name + ": field type not supported");
  }
}

}  // namespace palletplan
