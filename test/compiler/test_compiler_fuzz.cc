// A short random-mutation run of the compiler over the project's own behavior files: every mutant gets a
// result (compiled, or errors with a place), never a crash or a hang.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "compiler/behavior_compiler.h"

namespace hmpc {
namespace {

std::string Mutate(const std::string& text, std::mt19937* random) {
  std::string s = text;
  std::uniform_int_distribution<int> op(0, 7);
  auto at = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n == 0 ? 0 : n - 1)(*random); };
  static const char* const kTokens[] = {"{", "}", "[", "]", ":", ": ", "- ", ",", "&a ", "*a", "\t", "\"", "'",
                                        "!!binary ", "? ", "|", ">", "#", "\n  ", "\x00", "\xff", "...", "---\n",
                                        "&a [*a]", "<<: *a"};
  const int mutations = 1 + static_cast<int>(at(4));
  for (int k = 0; k < mutations && !s.empty(); k++) {
    switch (op(*random)) {
      case 0: s[at(s.size())] = static_cast<char>(at(256)); break;                      // any byte
      case 1: s[at(s.size())] = static_cast<char>(' ' + at(95)); break;                 // a printable byte
      case 2: {                                                                         // delete a range
        const size_t start = at(s.size());
        s.erase(start, at(40));
        break;
      }
      case 3: {                                                                         // a YAML token
        const std::string token = kTokens[at(sizeof(kTokens) / sizeof(kTokens[0]))];
        s.insert(at(s.size()), token.empty() ? std::string(1, '\0') : token);
        break;
      }
      case 4: {                                                                         // duplicate a line
        const size_t start = s.rfind('\n', at(s.size()));
        const size_t begin = start == std::string::npos ? 0 : start + 1;
        const size_t end = s.find('\n', begin);
        const std::string line = s.substr(begin, end == std::string::npos ? std::string::npos : end - begin + 1);
        s.insert(begin, line);
        break;
      }
      case 5: s.resize(at(s.size())); break;                                            // truncate
      case 6: {                                                                         // swap two characters
        const size_t a = at(s.size()), b = at(s.size());
        std::swap(s[a], s[b]);
        break;
      }
      default: {                                                                        // change a number
        const size_t digit = s.find_first_of("0123456789", at(s.size()));
        if (digit != std::string::npos) s[digit] = static_cast<char>('0' + at(10));
        break;
      }
    }
  }
  return s;
}

}  // namespace

TEST_CASE("the compiler survives random mutations of the project's behavior files", "[compiler][fuzz]") {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(HMPC_SOURCE_DIR "/behaviors")) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  REQUIRE(!files.empty());
  std::mt19937 random(20261215);
  int compiled = 0, rejected = 0;
  const int per_file = 3000 / static_cast<int>(files.size());
  for (const std::string& file : files) {
    std::ifstream in(file);
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string original = buffer.str();
    for (int i = 0; i < per_file; i++) {
      const std::string mutant = Mutate(original, &random);
      compiler::Diagnostics diagnostics;
      compiler::CompiledBehavior behavior;
      const bool ok = compiler::CompileBehaviorText(file, mutant, &diagnostics, &behavior);
      // Either it compiled without errors, or it failed with at least one error, each with a file name.
      if (ok) {
        compiled++;
        CHECK(diagnostics.error_count() == 0);
      } else {
        rejected++;
        REQUIRE(diagnostics.error_count() > 0);
        for (const compiler::Diagnostic& d : diagnostics.all()) {
          CHECK(d.location.file == file);
          CHECK_FALSE(d.message.empty());
        }
      }
    }
  }
  INFO("compiled " << compiled << ", rejected " << rejected);
  CHECK(rejected > compiled);  // most mutants are broken, and were caught
  // Some survive (a changed number, a comment): the compiler's accepting path is exercised on mutants too, and a
  // mutator that only ever broke the files would show here.
  CHECK(compiled > 0);
}

}  // namespace hmpc
