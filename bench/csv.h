// CSV helpers of the bench tools' summary files.
#pragma once

#include <string>

namespace palletplan::bench {

// `s` as one CSV field: quoted, with quotes doubled, when it holds a comma, a
// quote or a line break (RFC 4180).
inline std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The line of an input that failed: `name,ERROR,<what>`.
inline std::string CsvErrorLine(const std::string& name, const std::string& what) {
  return CsvField(name) + ",ERROR," + CsvField(what);
}

}  // namespace palletplan::bench
