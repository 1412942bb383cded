// SPDX-License-Identifier: BSD-3-Clause
// The fuzz targets in the regular test suite: every target runs over its committed corpus
// (fuzz/corpus/<target>/: seeds and the inputs of past findings) and over deterministic mutations
// of it (bit flips, interesting bytes, cuts, repeats, long numbers), so a parser change that
// breaks the contract fails here, under g++ and its sanitizers, without libFuzzer.
#include <gtest/gtest.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "fuzz_target.hpp"

namespace vkvio::fuzz {
namespace {
namespace fs = std::filesystem;

constexpr int kMutantsPerInput = 400;

using Bytes = std::vector<uint8_t>;

Bytes read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// One mutation of `input`, chosen by `rng`; the selector byte of multi-file targets is kept most
/// of the time so that each file of the target gets mutants.
Bytes mutate(Bytes input, std::mt19937& rng) {
  static const std::vector<std::string> kTokens = {"0",
                                                   "-",
                                                   ".",
                                                   ",",
                                                   "e",
                                                   "\n",
                                                   "#",
                                                   " ",
                                                   "\"",
                                                   "{",
                                                   "}",
                                                   "[",
                                                   "]",
                                                   ":",
                                                   "nan",
                                                   "inf",
                                                   "-1",
                                                   "9223372036854775807",
                                                   "-9223372036854775808",
                                                   "99999999999999999999",
                                                   "1e308",
                                                   "0.5",
                                                   "1403715273.262142976"};
  auto pos = [&](std::size_t size) {
    return size == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, size - 1)(rng);
  };
  const std::size_t first = input.size() > 1 ? 1 : 0;  // keep the selector byte
  switch (std::uniform_int_distribution<int>(0, 5)(rng)) {
    case 0:  // flip a bit
      if (!input.empty()) input[first + pos(input.size() - first)] ^= static_cast<uint8_t>(1u << pos(8));
      break;
    case 1: {  // insert a token
      const std::string& token = kTokens[pos(kTokens.size())];
      input.insert(input.begin() + static_cast<std::ptrdiff_t>(first + pos(input.size() - first + 1)), token.begin(),
                   token.end());
      break;
    }
    case 2: {  // overwrite a span with a token
      const std::string& token = kTokens[pos(kTokens.size())];
      const std::size_t at = first + pos(input.size() - first + 1);
      for (std::size_t i = 0; i < token.size() && at + i < input.size(); ++i)
        input[at + i] = static_cast<uint8_t>(token[i]);
      break;
    }
    case 3: {  // delete a span
      if (input.size() <= first) break;
      const std::size_t at = first + pos(input.size() - first);
      const std::size_t n = std::min<std::size_t>(input.size() - at, 1 + pos(16));
      input.erase(input.begin() + static_cast<std::ptrdiff_t>(at), input.begin() + static_cast<std::ptrdiff_t>(at + n));
      break;
    }
    case 4: {  // repeat a span
      if (input.size() <= first) break;
      const std::size_t at = first + pos(input.size() - first);
      const std::size_t n = std::min<std::size_t>(input.size() - at, 1 + pos(64));
      const Bytes span(input.begin() + static_cast<std::ptrdiff_t>(at),
                       input.begin() + static_cast<std::ptrdiff_t>(at + n));
      input.insert(input.begin() + static_cast<std::ptrdiff_t>(at), span.begin(), span.end());
      break;
    }
    default:  // truncate
      input.resize(first + pos(input.size() - first + 1));
      break;
  }
  return input;
}

/// Runs the target; a contract violation or any escaping exception fails the test naming the input.
void run_one(const Target& target, const Bytes& input, const std::string& label) {
  try {
    target.run(std::span<const uint8_t>(input.data(), input.size()));
  } catch (const std::exception& error) {
    ADD_FAILURE() << target.name << " on " << label << ": " << error.what();
  } catch (...) {
    ADD_FAILURE() << target.name << " on " << label << ": an exception that is not std::exception";
  }
}

}  // namespace

void PrintTo(const Target& target, std::ostream* os) { *os << target.name; }

namespace {

class FuzzReplay : public ::testing::TestWithParam<Target> {};

TEST_P(FuzzReplay, CorpusAndMutantsKeepTheContract) {
  const Target& target = GetParam();
  const fs::path corpus = fs::path(VKVIO_FUZZ_CORPUS_DIR) / target.name;
  ASSERT_TRUE(fs::is_directory(corpus)) << corpus << ": every target needs seeds";
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(corpus)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());  // the mutants are the same on every run
  ASSERT_FALSE(files.empty()) << corpus << ": every target needs seeds";
  std::mt19937 rng(20261218);
  for (const fs::path& file : files) {
    const Bytes seed = read_bytes(file);
    run_one(target, seed, file.filename().string());
    for (int i = 0; i < kMutantsPerInput; ++i) {
      Bytes mutant = seed;  // one to three stacked mutations
      for (int n = std::uniform_int_distribution<int>(1, 3)(rng); n > 0; --n) mutant = mutate(std::move(mutant), rng);
      run_one(target, mutant, file.filename().string() + " mutant " + std::to_string(i));
      if (HasFailure()) return;  // the first finding is enough to read
    }
  }
}

std::string target_name(const ::testing::TestParamInfo<Target>& info) { return info.param.name; }

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay, ::testing::ValuesIn(registered_targets()), target_name);

}  // namespace
}  // namespace vkvio::fuzz
