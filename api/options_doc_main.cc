// options_doc: prints the generated options tables of docs/OPTIONS.md, or
// with `--write FILE` replaces the part of FILE between the markers.
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "api/option_doc.h"

int main(int argc, char** argv) {
  const std::string tables = palletplan::OptionsMarkdown();
  if (argc == 3 && std::string(argv[1]) == "--write") {
    std::ifstream in(argv[2]);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    const size_t b = text.find(palletplan::kOptionsBegin);
    const size_t e = text.find(palletplan::kOptionsEnd);
    if (b == std::string::npos || e == std::string::npos || e < b) {
      std::cerr << argv[2] << ": markers not found\n";
      return 1;
    }
    text = text.substr(0, b + std::string(palletplan::kOptionsBegin).size()) + "\n" + tables +
           "\n" + text.substr(e);
    std::ofstream(argv[2]) << text;
    return 0;
  }
  if (argc != 1) {
    std::cerr << "usage: options_doc [--write docs/OPTIONS.md]\n";
    return 2;
  }
  std::cout << tables;
  return 0;
}
