#include "api/option_flags.h"

#include <cctype>

namespace palletplan {

std::string ChoiceKey(std::string s) {
  for (char& c : s)
    c = c == '_' ? '-' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace palletplan
