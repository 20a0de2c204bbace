// The fuzz corpus replayed: every regression input of tests/corpus/<target>/ (each one a past crash, hang or
// over-allocation) and every seed of fuzz/seeds/<target>/ goes through the fuzz target's own reader call
// (fuzz/fuzz_targets.cpp) and must either succeed or throw tinopt::Error; the ASan run of scripts/test.sh
// turns any memory error on the way into a failure.
#include <gtest/gtest.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "fuzz_targets.h"
#include "test_util.h"

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// "" when the input is handled (read, or refused with tinopt::Error); else what went wrong.
std::string replay(const tinopt::fuzz::Target& target, const fs::path& file) {
  const std::string bytes = tinopt::test::read_file(file.string());
  try {
    target.run(bytes);
  } catch (const tinopt::Error&) {
  } catch (const std::exception& e) {
    return file.string() + ": not a tinopt::Error: " + e.what();
  } catch (...) {
    return file.string() + ": threw something that is not an exception";
  }
  return "";
}

const fs::path kSource = TINOPT_SOURCE_DIR;

TEST(FuzzCorpus, EveryFolderNamesATarget) {
  for (const fs::path& root : {kSource / "tests/corpus", kSource / "fuzz/seeds"}) {
    ASSERT_TRUE(fs::is_directory(root)) << root;
    for (const fs::directory_entry& e : fs::directory_iterator(root)) {
      if (!e.is_directory()) continue;
      const std::string name = e.path().filename().string();
      const auto& all = tinopt::fuzz::targets();
      EXPECT_TRUE(std::any_of(all.begin(), all.end(), [&](const auto& t) { return t.name == name; }))
          << e.path() << " is not the name of a fuzz target";
    }
  }
}

TEST(FuzzCorpus, EveryInputIsReadOrRefusedWithAnError) {
  for (const tinopt::fuzz::Target& target : tinopt::fuzz::targets()) {
    SCOPED_TRACE(std::string(target.name));
    std::vector<fs::path> inputs = files_in(kSource / "tests/corpus" / target.name);
    const std::vector<fs::path> seeds = files_in(kSource / "fuzz/seeds" / target.name);
    inputs.insert(inputs.end(), seeds.begin(), seeds.end());
    EXPECT_FALSE(seeds.empty()) << "no seeds for fuzz_" << target.name;
    for (const fs::path& file : inputs) EXPECT_EQ(replay(target, file), "");
  }
}

// The seeds are meant to be valid files, so that the fuzzer starts from inputs that reach deep code.
TEST(FuzzCorpus, SeedsAreValidInputs) {
  for (const tinopt::fuzz::Target& target : tinopt::fuzz::targets()) {
    for (const fs::path& file : files_in(kSource / "fuzz/seeds" / target.name)) {
      const std::string bytes = tinopt::test::read_file(file.string());
      try {
        target.run(bytes);
      } catch (const tinopt::Error& e) {
        const bool meant_bad = file.filename().string().find("bad") != std::string::npos;
        EXPECT_TRUE(meant_bad) << file << ": " << e.what();
      }
    }
  }
}

}  // namespace
